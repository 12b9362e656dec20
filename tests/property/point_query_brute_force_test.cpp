// Point location on the node model equals brute force for every structure:
// random scenes, random points and points on corners, cuts and cell edges.
// For the BVH it also equals the structure's own lecture query, box for box.
#include <gtest/gtest.h>

#include <vector>

#include <scenetree/core/point_query.hpp>
#include <scenetree/structures/bvh.hpp>
#include <scenetree/structures/grid.hpp>
#include <scenetree/structures/kdtree.hpp>
#include <scenetree/structures/quadtree.hpp>

#include "support/random_scene.hpp"

namespace scenetree {
namespace {

std::vector<int> brute_force(const Scene& scene, Vec2 p) {
  std::vector<int> expected;
  for (std::size_t o = 0; o < scene.objects.size(); ++o)
    if (contains(scene.objects[o].shape, p)) expected.push_back(static_cast<int>(o));
  return expected;
}

// Corners of every cell and of every object's bounds: the degenerate points.
std::vector<Vec2> special_points(const Scene& scene, const TreeModel& model) {
  std::vector<Vec2> points;
  for (const TreeNode& n : model.nodes) {
    points.push_back(n.cell.min);
    points.push_back(n.cell.max);
    points.push_back({n.cell.min.x, n.cell.max.y});
    points.push_back(n.cell.center());
  }
  for (const SceneObject& o : scene.objects) {
    const Rect b = bounds(o.shape);
    points.push_back(b.min);
    points.push_back(b.max);
    points.push_back(b.center());
  }
  return points;
}

TEST(PointQueryProperty, EveryStructureEqualsBruteForce) {
  testing::SceneGenerator gen(777);
  int points = 0;
  int inside = 0;
  for (int scene_index = 0; scene_index < 120; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 12));
    std::vector<TreeModel> models;
    models.push_back(KdTree::build(scene, {.max_depth = gen.integer(0, 6),
                                           .max_objects = gen.integer(0, 2),
                                           .split = KdSplitRule::median})
                         .to_model(scene));
    models.push_back(
        QuadTree::build(scene, {.max_depth = gen.integer(0, 5), .max_objects = 1}).to_model(scene));
    models.push_back(
        Grid::build(scene, {.nx = gen.integer(1, 6), .ny = gen.integer(1, 6)}).to_model(scene));
    const Bvh bvh = Bvh::build(
        scene, {.method = scene_index % 2 ? BvhBuildMethod::sah : BvhBuildMethod::bottom_up});
    models.push_back(bvh.to_model(scene));
    for (const TreeModel& model : models) {
      const std::vector<Vec2> specials = special_points(scene, model);
      for (int k = 0; k < 24; ++k) {
        Vec2 p = k % 2 ? specials[gen.integer(0, static_cast<int>(specials.size()) - 1)]
                       : Vec2{gen.coordinate(scene.bounds.min.x, scene.bounds.max.x, k % 4 == 0),
                              gen.coordinate(scene.bounds.min.y, scene.bounds.max.y, k % 4 == 0)};
        // The subdivisions cover the scene's bounds only; a BVH every body.
        if (model.structure != StructureKind::bvh && !scene.bounds.contains(p)) continue;
        const TreePointQuery r = locate_point(model, scene, p);
        ASSERT_EQ(r.objects, brute_force(scene, p))
            << to_string(model.structure) << " scene " << scene_index << " point (" << p.x << ", "
            << p.y << ")";
        if (model.structure != StructureKind::bvh) {
          EXPECT_FALSE(r.leaves.empty()) << to_string(model.structure);
        } else {
          const BvhPointQuery own = bvh.locate(scene, p);
          EXPECT_EQ(r.objects, own.objects);
          EXPECT_EQ(r.nodes_entered, own.nodes_entered);
        }
        ++points;
        inside += !r.objects.empty();
      }
    }
  }
  EXPECT_GE(points, 10000);
  EXPECT_GT(inside, points / 10);
}

}  // namespace
}  // namespace scenetree
