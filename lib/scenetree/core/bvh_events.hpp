// The events a bounding-volume hierarchy's ray traversal reports to its
// tracer: which boxes the ray meets, which nodes are pushed, which are pruned
// because their box begins beyond the nearest hit found so far, and what each
// leaf's bodies give. The trace layer turns them into steps.
//
// A tracer for the BVH has, besides start() and done() of core/query.hpp:
//   void bvh_node(const BvhNodeEvent&, std::span<const StackEntry> stack);
//   void bvh_leaf(const BvhLeafEvent&, std::span<const StackEntry> stack);
// They are called only inside `if constexpr (Tracer::enabled)`, so the
// NullTracer needs neither.
#pragma once

#include <vector>

#include <scenetree/core/query.hpp>

namespace scenetree {

/// The pre-test of one child's box, made when its parent is opened.
struct BvhBoxTest {
  int node = 0;          ///< the child's node id
  int position = 0;      ///< its place among its parent's children
  bool hit = false;      ///< the ray meets the box; a missed box is skipped with all below it
  RayInterval interval;  ///< when hit: the part of the ray inside the box (t_enter = entry t)
};

/// A node was popped from the stack and was either pruned or opened.
///
/// Pruned: its box begins beyond the nearest hit found so far
/// (interval.t_enter > best.t), so nothing inside it can be nearer; the node
/// is dropped without looking at it (a pruned node may be a leaf).
///
/// Opened (an inner node): the boxes of its children were tested against the
/// ray; the children whose boxes it meets were pushed, the one entered last
/// first, so that the nearer child (the smaller entry t) is popped first.
/// Equal entry t: the child earlier in the node's order is popped first.
struct BvhNodeEvent {
  int node = 0;
  RayInterval interval;  ///< the part of the ray inside this node's box
  RayHit best;           ///< the nearest hit known when the node was popped (object -1: none yet)
  bool pruned = false;   ///< the box begins beyond best.t: skipped
  std::vector<BvhBoxTest> children;  ///< opened: every child's box test, in the node's child order
  std::vector<int> pushed;  ///< opened: in push order (the last pushed, the nearest, is on top)
  /// Circle and OBB hierarchies: a body root whose volume holds the ray's
  /// origin tests its body here, instead of its children's volumes.
  std::vector<ObjectTest> tested;
};

/// A leaf was popped (not pruned) and its objects tested. The fields of the
/// cell traversals' LeafEvent, read for a BVH:
/// - `interval`: the part of the ray inside the leaf's box;
/// - `tested`: every object of the leaf, with `cached` when mailboxing
///   reused an earlier answer;
/// - `best`: exact mode: the nearest hit over all leaves so far; lecture
///   mode: the nearest hit among this leaf's objects;
/// - `accepted`: the object that ends the traversal at this step, or -1.
///   Lecture mode: the nearest hit of the first leaf with a hit. Exact mode:
///   the best hit, when this leaf leaves the stack empty (otherwise the
///   traversal goes on, pruning what begins beyond best.t);
/// - `best_outside_cell`: best.t lies beyond the leaf box's t_exit (exact
///   mode: the best hit came from an earlier leaf);
/// - `stack_blocks`: a node left on the stack begins before best.t, so its
///   box may hold a nearer hit: exact mode will open it; in lecture mode the
///   traversal ends anyway and its answer may be wrong (boxes overlap).
using BvhLeafEvent = LeafEvent;

}  // namespace scenetree
