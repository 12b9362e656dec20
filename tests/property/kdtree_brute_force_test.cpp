// The exact mode finds the brute-force closest hit, on many random scenes,
// trees and rays, the degenerate ones included.
#include <gtest/gtest.h>

#include <scenetree/structures/kdtree.hpp>
#include <scenetree/trace/trace.hpp>

#include "support/random_scene.hpp"

namespace scenetree {
namespace {

std::vector<Vec2> special_points(const Scene& scene, const KdTree& tree) {
  std::vector<Vec2> points;
  for (const SceneObject& o : scene.objects) {
    const Rect b = bounds(o.shape);
    points.push_back(b.min);
    points.push_back(b.max);
    points.push_back({b.min.x, b.max.y});
    points.push_back(b.center());
  }
  for (const KdTree::Node& n : tree.nodes()) {
    points.push_back(n.cell.min);
    points.push_back(n.cell.max);
    if (!n.is_leaf()) {
      // A point on the cut, and the cut's ends.
      const Vec2 c = n.cell.center();
      points.push_back(n.axis == 0 ? Vec2{n.at, c.y} : Vec2{c.x, n.at});
      points.push_back(n.axis == 0 ? Vec2{n.at, n.cell.min.y} : Vec2{n.cell.min.x, n.at});
    }
  }
  return points;
}

KdBuildOptions random_options(testing::SceneGenerator& gen) {
  KdBuildOptions options;
  options.max_depth = gen.integer(0, 9);
  options.max_objects = gen.integer(0, 3);
  options.split = static_cast<KdSplitRule>(gen.integer(0, 2));
  return options;
}

TEST(KdTreeProperty, ExactModeMatchesBruteForce) {
  testing::SceneGenerator gen(20261214);
  int rays = 0;
  int hits = 0;
  for (int scene_index = 0; scene_index < 250; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 14));
    const KdBuildOptions options = random_options(gen);
    const KdTree tree = KdTree::build(scene, options);
    const std::vector<Vec2> specials = special_points(scene, tree);
    for (int k = 0; k < 48; ++k) {
      const Ray ray = gen.ray(scene, specials);
      const BruteForceHit truth = brute_force_closest_hit(scene, ray);
      for (bool mailbox : {false, true}) {
        const TraversalResult r =
            tree.traverse(scene, ray, {.mode = TraversalMode::exact, .mailbox = mailbox});
        ASSERT_EQ(r.hit.hit(), truth.object >= 0)
            << "scene " << scene_index << " ray " << k << " origin (" << ray.origin.x << ", "
            << ray.origin.y << ") dir (" << ray.direction.x << ", " << ray.direction.y << ")";
        // Equal t, up to rounding where two bodies meet the ray in the
        // same point (a tie that floating point breaks either way).
        if (truth.object >= 0) {
          ASSERT_NEAR(r.hit.t, truth.t, 1e-9 * std::max(1.0, truth.t))
              << "scene " << scene_index << " ray " << k;
        }
      }
      ++rays;
      hits += truth.object >= 0;
    }
  }
  EXPECT_GE(rays, 10000);
  EXPECT_GT(hits, rays / 4);  // the test means something only if rays hit
}

TEST(KdTreeProperty, TracedAndUntracedRunsAgree) {
  testing::SceneGenerator gen(7);
  for (int scene_index = 0; scene_index < 60; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 10));
    const KdTree tree = KdTree::build(scene, random_options(gen));
    const std::vector<Vec2> specials = special_points(scene, tree);
    for (int k = 0; k < 20; ++k) {
      const Ray ray = gen.ray(scene, specials);
      for (TraversalMode mode : {TraversalMode::lecture, TraversalMode::exact}) {
        for (bool mailbox : {false, true}) {
          const TraversalOptions options{mode, mailbox};
          const TraversalResult plain = tree.traverse(scene, ray, options);
          const Trace trace = record_trace(tree, StructureKind::kdtree, scene, ray, options);
          ASSERT_EQ(plain.hit.object, trace.result.object);
          ASSERT_EQ(plain.hit.t, trace.result.t);
          EXPECT_EQ(plain.stats.object_tests, trace.stats.object_tests);
          EXPECT_EQ(plain.stats.leaves_visited, trace.stats.leaves_visited);
          // Every step but done records a stack; start and done frame the trace.
          ASSERT_GE(trace.steps.size(), 2u);
          EXPECT_EQ(trace.steps.front().action, StepAction::start);
          EXPECT_EQ(trace.steps.back().action, StepAction::done);
          for (std::size_t i = 0; i < trace.steps.size(); ++i) {
            EXPECT_EQ(trace.steps[i].index, static_cast<int>(i));
            EXPECT_FALSE(trace.steps[i].caption.en.empty());
            EXPECT_FALSE(trace.steps[i].caption.cs.empty());
          }
        }
      }
    }
  }
}

TEST(KdTreeProperty, LectureModeNeverBeatsTheTruth) {
  // The lecture's rule may stop too early, never find something nearer than
  // the closest hit; when it stops at a hit inside the leaf's cell it is right.
  testing::SceneGenerator gen(99);
  int wrong = 0;
  for (int scene_index = 0; scene_index < 150; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(2, 12));
    const KdTree tree = KdTree::build(scene, random_options(gen));
    const std::vector<Vec2> specials = special_points(scene, tree);
    for (int k = 0; k < 30; ++k) {
      const Ray ray = gen.ray(scene, specials);
      const BruteForceHit truth = brute_force_closest_hit(scene, ray);
      const TraversalResult lecture = tree.traverse(scene, ray, {.mode = TraversalMode::lecture});
      // It may even miss, when the ray only touches a body at a cut it
      // does not cross (along a cut, or on one at its origin).
      if (!lecture.hit.hit()) continue;
      ASSERT_GE(truth.object, 0);
      EXPECT_GE(lecture.hit.t, truth.t);
      wrong += lecture.hit.t > truth.t;
    }
  }
  EXPECT_GT(wrong, 0) << "random scenes should show the lecture rule going wrong at least once";
}

TEST(KdTreeProperty, EveryObjectIsInEveryLeafItReaches) {
  testing::SceneGenerator gen(3);
  for (int scene_index = 0; scene_index < 100; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 12));
    const KdTree tree = KdTree::build(scene, random_options(gen));
    for (const KdTree::Node& n : tree.nodes()) {
      if (!n.is_leaf()) continue;
      std::vector<bool> listed(scene.objects.size(), false);
      for (int k = 0; k < n.count; ++k) listed[tree.object_refs()[n.first + k]] = true;
      for (std::size_t o = 0; o < scene.objects.size(); ++o)
        EXPECT_EQ(listed[o], overlaps_cell(scene.objects[o].shape, n.cell));
    }
  }
}

}  // namespace
}  // namespace scenetree
