// The one node model that every structure can be seen as: nodes with a cell,
// a split, children and object references. Reading, drawing and grading work
// on it; each structure converts to and from it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <scenetree/core/geometry.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/structure_kind.hpp>
#include <scenetree/core/volumes.hpp>

namespace scenetree {

/// A cut perpendicular to an axis: x = at (axis 0) or y = at (axis 1).
struct AxisSplit {
  int axis = 0;
  double at = 0;
};

/// A cut along an arbitrary line a*x + b*y = c (BSP tree): the back side is
/// a*x + b*y < c, the front side a*x + b*y > c.
struct LineSplit {
  double a = 1;
  double b = 0;
  double c = 0;

  /// a*x + b*y - c: < 0 behind the line, > 0 in front of it.
  constexpr double side(Vec2 p) const { return a * p.x + b * p.y - c; }
};

struct TreeNode {
  int id = 0;                      ///< preorder index, root = 0
  std::string label;               ///< inner: "1", "2", ... in preorder; leaf: object ids or "∅"
  Rect cell;                       ///< the part of space the node stands for
  int depth = 0;                   ///< root = 0
  int parent = -1;                 ///< -1 for the root
  std::optional<AxisSplit> split;  ///< kdtree
  std::optional<LineSplit> line;   ///< bsp: the cut of an inner node
  /// bsp: the node's cell, a convex polygon counter-clockwise (`cell` is its
  /// bounding box); empty for the other structures.
  std::vector<Vec2> region;
  /// circletree: the node's bounding circle (`cell` is the box of the part of
  /// the body it stands for, which its children split into quadrants).
  std::optional<Circle> circle;
  /// obbtree: the node's oriented box (`cell` is the box's AABB).
  std::optional<OrientedBox> obb;
  /// bvh bounded by 8-DOPs (`--volume kdop8`): the node's k-DOP.
  std::optional<Kdop> kdop;
  /// circletree, obbtree: the body whose own hierarchy this node heads (its
  /// root: the body is tested here when the point or the ray's origin lies in
  /// the node's volume), or -1.
  int body = -1;
  std::vector<int> children;  ///< node ids, in the structure's order
  std::vector<int> objects;   ///< leaves: indices into Scene::objects

  bool is_leaf() const { return children.empty(); }
};

/// The contract's tree stats.
struct TreeStats {
  int nodes = 0;
  int inner = 0;
  int leaves = 0;
  int empty_leaves = 0;
  int references = 0;   ///< object references in all leaves
  int cut_objects = 0;  ///< objects referenced by more than one leaf
  int depth = 0;        ///< the deepest node's depth
  /// Space redundancy: the area of every node's cell (a BVH: box) summed,
  /// and the area where two children of one node overlap, summed over the
  /// pairs (0 for a subdivision, whose children share only their edges).
  double total_area = 0;
  double sibling_overlap = 0;
};

struct TreeModel {
  StructureKind structure = StructureKind::kdtree;
  Rect bounds;
  std::vector<TreeNode> nodes;  ///< preorder: nodes[i].id == i, root = nodes[0]

  const TreeNode& root() const { return nodes.front(); }
};

/// Counts the stats of a tree (object count needed for cut objects).
TreeStats compute_stats(const TreeModel& tree, int object_count);

/// Gives every node its lecture label: inner nodes 1, 2, 3, ... in preorder;
/// a leaf the ids of its objects joined by ",", or "∅" when empty.
void assign_labels(TreeModel& tree, const Scene& scene);

/// Appends a leaf's objects, as a structure reads them from a tree: those the
/// file listed (each checked against the scene; InputError at `where`
/// otherwise), or, when it listed none, those that reach into `cell` by the
/// overlap rule.
void append_leaf_objects(const TreeNode& leaf, const Rect& cell, const Scene& scene, bool listed,
                         const std::string& where, std::vector<std::int32_t>& out);

/// The leaf labels as the lecture writes them.
inline constexpr const char* kEmptyLeafLabel = "\xE2\x88\x85";  // ∅

}  // namespace scenetree
