// The quadtree's exact traversal and point location equal brute force on
// many random scenes, rays and points, the degenerate ones included.
#include <gtest/gtest.h>

#include <scenetree/structures/quadtree.hpp>
#include <scenetree/trace/trace.hpp>

#include "support/random_scene.hpp"

namespace scenetree {
namespace {

std::vector<Vec2> special_points(const Scene& scene, const QuadTree& tree) {
  std::vector<Vec2> points;
  for (const SceneObject& o : scene.objects) {
    const Rect b = bounds(o.shape);
    points.insert(points.end(), {b.min, b.max, {b.min.x, b.max.y}, b.center()});
  }
  for (const QuadTree::Node& n : tree.nodes()) {
    const Vec2 c = n.cell.center();
    points.insert(points.end(),
                  {n.cell.min, n.cell.max, c, {c.x, n.cell.min.y}, {n.cell.min.x, c.y}});
  }
  return points;
}

QuadBuildOptions random_options(testing::SceneGenerator& gen) {
  return {.max_depth = gen.integer(0, 7), .max_objects = gen.integer(0, 3)};
}

TEST(QuadTreeProperty, ExactModeMatchesBruteForce) {
  testing::SceneGenerator gen(31337);
  int rays = 0;
  int hits = 0;
  for (int scene_index = 0; scene_index < 250; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 14));
    const QuadTree tree = QuadTree::build(scene, random_options(gen));
    const std::vector<Vec2> specials = special_points(scene, tree);
    for (int k = 0; k < 48; ++k) {
      const Ray ray = gen.ray(scene, specials);
      const BruteForceHit truth = brute_force_closest_hit(scene, ray);
      for (bool mailbox : {false, true}) {
        const TraversalResult r =
            tree.traverse(scene, ray, {.mode = TraversalMode::exact, .mailbox = mailbox});
        ASSERT_EQ(r.hit.hit(), truth.object >= 0) << "scene " << scene_index << " ray " << k;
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
  EXPECT_GT(hits, rays / 4);
}

TEST(QuadTreeProperty, PointLocationMatchesBruteForce) {
  testing::SceneGenerator gen(4242);
  int points = 0;
  int inside = 0;
  for (int scene_index = 0; scene_index < 200; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 12));
    const QuadTree tree = QuadTree::build(scene, random_options(gen));
    const std::vector<Vec2> specials = special_points(scene, tree);
    for (int k = 0; k < 60; ++k) {
      const Vec2 p = k % 2 ? specials[gen.integer(0, static_cast<int>(specials.size()) - 1)]
                           : Vec2{gen.coordinate(scene.bounds.min.x, scene.bounds.max.x, false),
                                  gen.coordinate(scene.bounds.min.y, scene.bounds.max.y, false)};
      std::vector<int> expected;
      for (std::size_t o = 0; o < scene.objects.size(); ++o)
        if (contains(scene.objects[o].shape, p)) expected.push_back(static_cast<int>(o));
      const PointQueryResult r = tree.locate(scene, p);
      ASSERT_EQ(r.objects, expected)
          << "scene " << scene_index << " point (" << p.x << ", " << p.y << ")";
      EXPECT_FALSE(r.leaves.empty());
      ++points;
      inside += !expected.empty();
    }
  }
  EXPECT_GE(points, 10000);
  EXPECT_GT(inside, points / 10);
}

TEST(QuadTreeProperty, TracedAndUntracedRunsAgree) {
  testing::SceneGenerator gen(5);
  for (int scene_index = 0; scene_index < 60; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 10));
    const QuadTree tree = QuadTree::build(scene, random_options(gen));
    const std::vector<Vec2> specials = special_points(scene, tree);
    for (int k = 0; k < 20; ++k) {
      const Ray ray = gen.ray(scene, specials);
      for (TraversalMode mode : {TraversalMode::lecture, TraversalMode::exact}) {
        const TraversalOptions options{mode, k % 2 == 0};
        const TraversalResult plain = tree.traverse(scene, ray, options);
        const Trace trace = record_trace(tree, StructureKind::quadtree, scene, ray, options);
        ASSERT_EQ(plain.hit.object, trace.result.object);
        ASSERT_EQ(plain.hit.t, trace.result.t);
        EXPECT_EQ(plain.stats.object_tests, trace.stats.object_tests);
        for (const TraceStep& s : trace.steps) {
          EXPECT_FALSE(s.caption.en.empty());
          EXPECT_FALSE(s.caption.cs.empty());
          if (s.action != StepAction::inner) continue;
          // Front to back: the children are entered in order, the first on top.
          for (std::size_t c = 1; c < s.crossed.size(); ++c)
            EXPECT_LE(s.crossed[c - 1].interval.t_enter, s.crossed[c].interval.t_enter);
          if (!s.crossed.empty()) {
            EXPECT_EQ(s.stack.back(), s.crossed.front().child);
          }
        }
      }
    }
  }
}

TEST(QuadTreeProperty, LeavesHoldExactlyTheObjectsThatReachIn) {
  testing::SceneGenerator gen(8);
  for (int scene_index = 0; scene_index < 100; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 12));
    const QuadTree tree = QuadTree::build(scene, random_options(gen));
    for (const QuadTree::Node& n : tree.nodes()) {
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
