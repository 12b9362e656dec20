// The circle hierarchy and the OBB tree: their exact traversal and point
// query equal brute force on many random scenes, rays and points (the
// degenerate ones included); the leaves' volumes cover every body's edges;
// nodes have the children the lecture says (2 to 4, 2); traced and untraced runs agree;
// a tree read back from its model answers the same.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <scenetree/core/point_query.hpp>
#include <scenetree/structures/volume_tree.hpp>
#include <scenetree/trace/trace.hpp>

#include "support/random_scene.hpp"

namespace scenetree {
namespace {

std::vector<Vec2> special_points(const Scene& scene, const VolumeTree& tree) {
  std::vector<Vec2> points;
  for (const SceneObject& o : scene.objects) {
    for (const Segment& e : outline_edges(o.shape)) {
      points.push_back(e.a);
      points.push_back((e.a + e.b) * 0.5);
    }
  }
  for (const VolumeTree::Node& n : tree.nodes()) {
    points.insert(points.end(), {n.box.min, n.box.max, n.box.center()});
    if (tree.kind() == VolumeTreeKind::circle)
      points.push_back(n.circle.center + Vec2{n.circle.radius, 0});
    else
      for (const Vec2 c : n.obb.corners()) points.push_back(c);
  }
  return points;
}

VolumeTreeBuildOptions random_options(testing::SceneGenerator& gen) {
  VolumeTreeBuildOptions options;
  options.leaf_edges = gen.integer(2, 6);
  options.max_depth = gen.integer(1, 8);
  return options;
}

void expect_exact_matches_brute_force(VolumeTreeKind kind, unsigned seed) {
  testing::SceneGenerator gen(seed);
  int rays = 0;
  int hits = 0;
  for (int scene_index = 0; scene_index < 220; ++scene_index) {
    const int count = scene_index % 10 == 9 ? gen.integer(15, 40) : gen.integer(1, 8);
    const Scene scene = gen.scene(count);
    const VolumeTree tree = VolumeTree::build(scene, kind, random_options(gen));
    const VolumeTree read = VolumeTree::from_model(tree.to_model(scene), scene);
    const std::vector<Vec2> specials = special_points(scene, tree);
    for (int k = 0; k < 48; ++k) {
      const Ray ray = gen.ray(scene, specials);
      const BruteForceHit truth = brute_force_closest_hit(scene, ray);
      for (bool mailbox : {false, true}) {
        const TraversalOptions options{.mode = TraversalMode::exact, .mailbox = mailbox};
        const TraversalResult r = tree.traverse(scene, ray, options);
        ASSERT_EQ(r.hit.hit(), truth.object >= 0)
            << "scene " << scene_index << " ray " << k << " origin (" << ray.origin.x << ", "
            << ray.origin.y << ") dir (" << ray.direction.x << ", " << ray.direction.y << ")";
        if (truth.object >= 0) {
          ASSERT_NEAR(r.hit.t, truth.t, 1e-9 * std::max(1.0, truth.t))
              << "scene " << scene_index << " ray " << k;
        }
        const TraversalResult again = read.traverse(scene, ray, options);
        ASSERT_EQ(again.hit.object, r.hit.object);
        ASSERT_EQ(again.hit.t, r.hit.t);
      }
      if (k % 8 == 0) {
        const Trace trace = record_trace(tree, tree.structure(), scene, ray, {});
        const TraversalResult plain = tree.traverse(scene, ray, {});
        ASSERT_EQ(trace.result.object, plain.hit.object);
        ASSERT_EQ(trace.result.t, plain.hit.t);
        ASSERT_EQ(trace.stats.object_tests, plain.stats.object_tests);
        ASSERT_EQ(trace.stats.inner_visited, plain.stats.inner_visited);
        for (const TraceStep& step : trace.steps) ASSERT_FALSE(step.caption.en.empty());
      }
      ++rays;
      hits += truth.object >= 0;
    }
  }
  EXPECT_GE(rays, 10000);
  EXPECT_GT(hits, rays / 4);
}

TEST(VolumeTreeProperty, CircleTreeExactModeMatchesBruteForce) {
  expect_exact_matches_brute_force(VolumeTreeKind::circle, 20260801);
}
TEST(VolumeTreeProperty, ObbTreeExactModeMatchesBruteForce) {
  expect_exact_matches_brute_force(VolumeTreeKind::obb, 20260802);
}

TEST(VolumeTreeProperty, PointQueryMatchesBruteForce) {
  testing::SceneGenerator gen(4712);
  int points = 0;
  int inside = 0;
  for (int scene_index = 0; scene_index < 240; ++scene_index) {
    const VolumeTreeKind kind = scene_index % 2 ? VolumeTreeKind::obb : VolumeTreeKind::circle;
    const Scene scene = gen.scene(gen.integer(1, 10));
    const VolumeTree tree = VolumeTree::build(scene, kind, random_options(gen));
    const TreeModel model = tree.to_model(scene);
    const std::vector<Vec2> specials = special_points(scene, tree);
    for (int k = 0; k < 44; ++k) {
      const Rect b = scene.bounds;
      const Vec2 p = k % 2 ? specials[gen.integer(0, static_cast<int>(specials.size()) - 1)]
                           : Vec2{gen.coordinate(b.min.x - 1, b.max.x + 1, k % 4 == 0),
                                  gen.coordinate(b.min.y - 1, b.max.y + 1, k % 4 == 0)};
      std::vector<int> expected;
      for (std::size_t o = 0; o < scene.objects.size(); ++o)
        if (contains(scene.objects[o].shape, p)) expected.push_back(static_cast<int>(o));
      const TreePointQuery r = locate_point(model, scene, p);
      ASSERT_EQ(r.objects, expected)
          << "scene " << scene_index << " point (" << p.x << ", " << p.y << ")";
      // Only nodes whose volume holds the point are entered.
      for (const int node : r.nodes_entered)
        ASSERT_TRUE(tree.holds(node, p) || node_holds(model.nodes[node], p));
      ++points;
      inside += !expected.empty();
    }
  }
  EXPECT_GE(points, 10000);
  EXPECT_GT(inside, points / 10);
}

// The leaves of a body cover its edges (what makes the traversal exact), and
// the nodes have the children the lecture says: 2 to 4 in the circle
// hierarchy (1 to 4 allowed), 2 in the OBB tree.
TEST(VolumeTreeProperty, LeavesCoverEveryEdgeAndNodesHaveTheirChildren) {
  testing::SceneGenerator gen(99);
  std::array<int, 5> children_seen{};
  for (int scene_index = 0; scene_index < 300; ++scene_index) {
    const VolumeTreeKind kind = scene_index % 2 ? VolumeTreeKind::obb : VolumeTreeKind::circle;
    const Scene scene = gen.scene(gen.integer(1, 6));
    const VolumeTreeBuildOptions options = random_options(gen);
    const VolumeTree tree = VolumeTree::build(scene, kind, options);
    const auto& nodes = tree.nodes();
    std::vector<std::vector<int>> leaves_of(scene.objects.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const VolumeTree::Node& n = nodes[i];
      if (n.is_leaf()) {
        ASSERT_GE(n.objects.front(), 0);
        // The lecture's stop rule (or the depth limit, or nothing left to split).
        ASSERT_TRUE(n.edges < options.leaf_edges || n.depth >= options.max_depth || n.edges <= 1 ||
                    (n.box.width() == 0 && n.box.height() == 0))
            << "leaf " << i;
        leaves_of[static_cast<std::size_t>(n.objects.front())].push_back(static_cast<int>(i));
        continue;
      }
      if (i == 0 && n.body < 0) {
        ASSERT_EQ(n.children.size(), scene.objects.size());
        continue;
      }
      ASSERT_GE(n.edges, options.leaf_edges);
      if (kind == VolumeTreeKind::circle) {
        ASSERT_GE(n.children.size(), 1u);
        ASSERT_LE(n.children.size(), 4u);
        ++children_seen[n.children.size()];
      } else {
        ASSERT_EQ(n.children.size(), 2u);
      }
      for (const int c : n.children)
        ASSERT_EQ(nodes[static_cast<std::size_t>(c)].parent, static_cast<int>(i));
    }
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
      ASSERT_FALSE(leaves_of[o].empty());
      for (const Segment& e : outline_edges(scene.objects[o].shape)) {
        for (int s = 0; s <= 16; ++s) {
          const Vec2 p = e.a + (e.b - e.a) * (s / 16.0);
          const bool covered = std::any_of(leaves_of[o].begin(), leaves_of[o].end(),
                                           [&](int leaf) { return tree.holds(leaf, p); });
          ASSERT_TRUE(covered) << "scene " << scene_index << " object " << o << " point (" << p.x
                               << ", " << p.y << ")";
        }
      }
    }
  }
  // A node's box is the tight AABB of its part, so its part reaches both
  // halves of the box on each axis that has length: 2 to 4 children, never
  // 1 (the lecture's "2 to 8" in 3D). Random bodies give each of 2, 3, 4.
  EXPECT_EQ(children_seen[1], 0);
  for (int k = 2; k <= 4; ++k) EXPECT_GT(children_seen[static_cast<std::size_t>(k)], 0) << k;
}

// The rectangle BVH bounded by each volume (`--volume`): the same nodes,
// every volume holds the bodies below it, and the traversal equals brute
// force; a tree read back from its model answers the same.
TEST(VolumeTreeProperty, BvhOfEveryVolumeMatchesBruteForce) {
  testing::SceneGenerator gen(20260803);
  int rays = 0;
  int hits = 0;
  const VolumeTreeKind kinds[] = {VolumeTreeKind::aabb, VolumeTreeKind::circle, VolumeTreeKind::obb,
                                  VolumeTreeKind::kdop8};
  for (int scene_index = 0; scene_index < 240; ++scene_index) {
    const VolumeTreeKind kind = kinds[scene_index % 4];
    const Scene scene = gen.scene(scene_index % 10 == 9 ? gen.integer(20, 60) : gen.integer(1, 12));
    BvhBuildOptions options;
    options.method = static_cast<BvhBuildMethod>(gen.integer(0, 2));
    options.max_objects = gen.integer(1, 3);
    const Bvh bvh = Bvh::build(scene, options);
    const VolumeTree tree = VolumeTree::from_bvh(bvh, scene, kind);
    ASSERT_EQ(tree.nodes().size(), bvh.nodes().size());
    const TreeModel model = tree.to_model(scene);
    const VolumeTree read =
        kind == VolumeTreeKind::aabb ? tree : VolumeTree::from_model(model, scene);
    // Every volume holds every body below it (points on its outline).
    for (std::size_t i = 0; i < tree.nodes().size(); ++i) {
      std::vector<int> pending{static_cast<int>(i)};
      while (!pending.empty()) {
        const VolumeTree::Node& n = tree.nodes()[static_cast<std::size_t>(pending.back())];
        pending.pop_back();
        pending.insert(pending.end(), n.children.begin(), n.children.end());
        for (const int o : n.objects) {
          const Shape& shape = scene.objects[static_cast<std::size_t>(o)].shape;
          std::vector<Vec2> points = outline_points(shape);
          if (const auto* c = std::get_if<Circle>(&shape)) {
            points.clear();
            for (int k = 0; k < 32; ++k)
              points.push_back(c->center +
                               Vec2{std::cos(k * 0.19635), std::sin(k * 0.19635)} * c->radius);
          }
          for (const Vec2 p : points)
            ASSERT_TRUE(tree.holds(static_cast<int>(i), p))
                << to_string(kind) << " scene " << scene_index << " node " << i;
        }
      }
    }
    std::vector<Vec2> specials;
    for (const SceneObject& o : scene.objects)
      for (const Vec2 p : outline_points(o.shape)) specials.push_back(p);
    for (int k = 0; k < 44; ++k) {
      const Ray ray = gen.ray(scene, specials);
      const BruteForceHit truth = brute_force_closest_hit(scene, ray);
      const TraversalResult r = tree.traverse(scene, ray, {});
      ASSERT_EQ(r.hit.hit(), truth.object >= 0)
          << to_string(kind) << " scene " << scene_index << " ray " << k;
      if (truth.object >= 0) {
        ASSERT_NEAR(r.hit.t, truth.t, 1e-9 * std::max(1.0, truth.t));
      }
      const TraversalResult again = read.traverse(scene, ray, {});
      ASSERT_EQ(again.hit.object, r.hit.object);
      ASSERT_EQ(again.hit.t, r.hit.t);
      if (kind == VolumeTreeKind::aabb) {
        // Bounded by its own boxes it is the BVH: the same steps.
        const TraversalResult boxes = bvh.traverse(scene, ray, {});
        ASSERT_EQ(boxes.stats.inner_visited, r.stats.inner_visited);
        ASSERT_EQ(boxes.stats.object_tests, r.stats.object_tests);
      }
      ++rays;
      hits += truth.object >= 0;
    }
  }
  EXPECT_GE(rays, 10000);
  EXPECT_GT(hits, rays / 4);
}

}  // namespace
}  // namespace scenetree
