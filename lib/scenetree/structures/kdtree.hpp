// The kD-tree of the lecture: axis-perpendicular cuts, built top-down by the
// lecture's algorithm (depth H, cell B), and the stack-based ray traversal of
// steps 1-6, in the lecture's form and in the exact form.
//
//   KdTree tree = KdTree::build(scene, {.max_depth = 3, .max_objects = 1});
//   TraversalResult r = tree.traverse(scene, ray, {.mode = TraversalMode::exact});
//
// A tracer (template parameter) sees every step; the NullTracer costs nothing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <scenetree/core/query.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/structures/leaf_visit.hpp>
#include <scenetree/structures/traversal_stack.hpp>

namespace scenetree {

/// How the kD-tree chooses its cut.
enum class KdSplitRule {
  midpoint,  ///< alternate axes (x at the root), the middle of the cell
  median,    ///< alternate axes, the median of the objects' centres
  sah,       ///< axis and position by the 2D surface-area heuristic (perimeter)
};

struct KdBuildOptions {
  int max_depth = 8;    ///< H: a node at this depth is a leaf (root = 0)
  int max_objects = 1;  ///< a cell with at most this many bodies is a leaf
  KdSplitRule split = KdSplitRule::midpoint;
  double sah_traversal_cost = 1.0;  ///< sah: cost of one inner-node step
  double sah_object_cost = 1.5;     ///< sah: cost of one object test
  int sah_bins = 32;                ///< sah: candidate positions per axis
  int max_nodes = 1'000'000;        ///< a build that would make more throws InputError
};

class KdTree {
 public:
  /// One node of the compact layout used for traversal.
  struct Node {
    Rect cell;               ///< the cell B of the node (the lecture keeps it for P_N, P_F)
    double at = 0;           ///< inner: the cut coordinate
    std::int32_t axis = -1;  ///< inner: 0 = x, 1 = y; leaf: -1
    std::int32_t low = -1;   ///< inner: child on the low side (x < at or y < at)
    std::int32_t high = -1;  ///< inner: child on the high side
    std::int32_t first = 0;  ///< leaf: first index into object_refs()
    std::int32_t count = 0;  ///< leaf: number of objects

    bool is_leaf() const { return axis < 0; }
  };

  /// Builds the tree over the scene's objects inside scene.bounds.
  static KdTree build(const Scene& scene, const KdBuildOptions& options = {});
  /// Takes an explicit tree (a teacher's or a student's). Leaves without
  /// objects listed get them by the overlap rule. Throws InputError (with the
  /// JSON pointer of the node) when the tree is not a valid kD-tree.
  static KdTree from_model(const TreeModel& model, const Scene& scene,
                           const std::vector<bool>& leaf_objects_given = {});

  /// The tree in the common node model, with labels.
  TreeModel to_model(const Scene& scene) const;

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<std::int32_t>& object_refs() const { return object_refs_; }
  const Rect& bounds() const { return nodes_.front().cell; }

  /// The lecture's traversal. Returns the hit and the counters; every step is
  /// reported to the tracer.
  template <class Tracer = NullTracer>
  TraversalResult traverse(const Scene& scene, const Ray& ray, const TraversalOptions& options,
                           Tracer& tracer) const;
  TraversalResult traverse(const Scene& scene, const Ray& ray,
                           const TraversalOptions& options = {}) const {
    NullTracer tracer;
    return traverse(scene, ray, options, tracer);
  }

 private:
  /// Depth 64 (the deepest exercise) + 1: a node pushes at most two children
  /// and the near one is finished before the far one is popped.
  static constexpr std::size_t kStackCapacity = 65;
  std::size_t find_stack_bound() const;

  std::vector<Node> nodes_;  ///< preorder, root = 0
  std::vector<std::int32_t> object_refs_;
  std::size_t stack_bound_ = 1;  ///< the most entries traverse() can hold (depth + 1)
};

std::string to_string(KdSplitRule rule);
/// Parses "midpoint", "median", "sah"; false when unknown.
bool parse_split_rule(const std::string& text, KdSplitRule& rule);

// ---------------------------------------------------------------------------
// Traversal (a template, so that the tracer inlines away).

template <class Tracer>
TraversalResult KdTree::traverse(const Scene& scene, const Ray& ray,
                                 const TraversalOptions& options, Tracer& tracer) const {
  TraversalResult result;
  TraversalStats& stats = result.stats;
  const bool exact = options.mode == TraversalMode::exact;
  LeafVisitor leaves(scene, ray, options);

  // Start with the whole space: the root goes on the stack if the ray meets it.
  BoundedStack<StackEntry, kStackCapacity> stack(stack_bound_);
  if (auto root = clip_ray(ray, nodes_.front().cell)) stack.push({0, *root});
  if constexpr (Tracer::enabled) tracer.start(stack.view());

  while (!stack.empty()) {
    // Step 1: pop U.
    const StackEntry entry = stack.pop();
    const Node& u = nodes_[entry.node];
    const double t_enter = entry.interval.t_enter;  // P_N
    const double t_exit = entry.interval.t_exit;    // P_F

    if (u.is_leaf()) {
      // Step 2: test the leaf's bodies; a hit ends the traversal.
      const std::span<const std::int32_t> objects(object_refs_.data() + u.first, u.count);
      if (leaves.visit(entry.node, entry.interval, objects, stack.view(), stats, tracer)) {
        result.hit = leaves.best();
        break;
      }
      continue;
    }

    // Steps 3-5: P = ray ∩ cut; P_N, P_F from the cell; the near child holds
    // the origin (on the cut: the side the direction points into).
    ++stats.inner_visited;
    const int axis = u.axis;
    const double o = ray.origin[axis];
    const double d = ray.direction[axis];
    const bool origin_low = o < u.at || (o == u.at && d <= 0);
    const int near_child = origin_low ? u.low : u.high;
    const int far_child = origin_low ? u.high : u.low;

    // Step 6: push by where P lies relative to P_N and P_F.
    KdCase kd_case;
    KdCaseReason reason;
    double t_split = 0;
    bool has_split = false;
    if (d == 0) {
      const bool along = exact && o == u.at;
      kd_case = along ? KdCase::both : KdCase::near;
      reason = along ? KdCaseReason::along_cut : KdCaseReason::parallel;
    } else {
      t_split = (u.at - o) / d;
      has_split = true;
      // A cut behind the origin is never crossed. Exact mode: a cut through
      // the origin (inside the cell) still touches the far cell at t = 0.
      if (t_split == 0 && exact && t_enter == 0) {
        kd_case = KdCase::both;
        reason = KdCaseReason::origin_on_cut;
      } else if (t_split <= 0) {
        kd_case = KdCase::near;
        reason = KdCaseReason::behind_origin;
      } else if (t_split > t_exit) {
        kd_case = KdCase::near;  // 6.1
        reason = KdCaseReason::beyond_far;
      } else if (t_split < t_enter) {
        kd_case = KdCase::far;  // 6.2
        reason = KdCaseReason::before_near;
      } else {
        kd_case = KdCase::both;  // 6.3
        reason = KdCaseReason::between;
      }
    }
    switch (kd_case) {
      case KdCase::near:
        stack.push({near_child, entry.interval});
        break;
      case KdCase::far:
        stack.push({far_child, entry.interval});
        break;
      case KdCase::both:
        if (reason == KdCaseReason::along_cut) {
          stack.push({far_child, entry.interval});
          stack.push({near_child, entry.interval});
        } else if (reason == KdCaseReason::origin_on_cut) {
          stack.push({far_child, {0, 0}});
          stack.push({near_child, entry.interval});
        } else {
          stack.push({far_child, {t_split, t_exit}});
          stack.push({near_child, {t_enter, t_split}});
        }
        break;
    }
    if constexpr (Tracer::enabled) {
      KdInnerEvent event;
      event.node = entry.node;
      event.interval = entry.interval;
      if (has_split) event.t_split = t_split;
      event.kd_case = kd_case;
      event.reason = reason;
      event.near_child = near_child;
      event.far_child = far_child;
      if (kd_case == KdCase::both)
        event.pushed = {far_child, near_child};
      else
        event.pushed = {kd_case == KdCase::near ? near_child : far_child};
      tracer.kd_inner(event, stack.view());
    }
  }

  // Exact mode with an empty stack: the nearest hit seen is the answer (it can
  // only be unaccepted when it lies outside the tree's bounds).
  if (exact && !result.hit.hit()) result.hit = leaves.best();
  if constexpr (Tracer::enabled) tracer.done(result.hit, stats);
  return result;
}

}  // namespace scenetree
