// Point location on the common node model, for every structure: descend
// into each node whose cell (a BVH: its box; a BSP tree: its convex region)
// holds the point, boundary included, and test the bodies of the leaves
// reached. For a BVH this is the lecture's query: "if the point is near A,
// test A and BCD, not B, C and D". A circle or OBB hierarchy: a node's volume
// is tested; a body root that holds the point tests its body and counts
// among the `leaves` (its hierarchy covers the body's edges, not its inside).
#pragma once

#include <vector>

#include <scenetree/core/geometry.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>

namespace scenetree {

struct TreePointQuery {
  std::vector<int> nodes_tested;   ///< every node whose cell was tested, in the order of the tests
  std::vector<int> nodes_entered;  ///< those whose cell holds the point, in the same order
  std::vector<int> leaves;         ///< the leaves entered
  std::vector<int> objects;  ///< indices into Scene::objects that contain the point, ascending
  int object_tests = 0;      ///< each body tested once, even when several leaves hold it
};

/// Whether a node's closed cell holds p (its region for a BSP node).
bool node_holds(const TreeNode& node, Vec2 p);

/// Locates p in the tree: depth first, children in their order.
TreePointQuery locate_point(const TreeModel& tree, const Scene& scene, Vec2 p);

}  // namespace scenetree
