// An example structure that the tests add to the registry as a program would
// add its own: the scene cut into equal vertical slabs, joined by a balanced
// tree of x cuts, so that a tree file writes it as a kD-tree's nodes.
//
//   const Structure s = build_structure(strip_kind(), scene, {.nx = 4});
#pragma once

#include <cstdint>
#include <vector>

#include <scenetree/core/query.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/structures/leaf_visit.hpp>
#include <scenetree/structures/registry.hpp>

namespace scenetree::testing {

/// The strip's kind: registered with its entry on the first call.
StructureKind strip_kind();

class StripTree {
 public:
  /// `slabs` equal slabs across scene.bounds (at least 1).
  static StripTree build(const Scene& scene, int slabs);
  /// An explicit tree: every inner node cuts across x inside its cell.
  /// InputError at "node N" otherwise.
  static StripTree from_model(const TreeModel& model, const Scene& scene,
                              const std::vector<bool>& leaf_objects_given);
  TreeModel to_model(const Scene& scene) const;

  /// Front to back as the lecture's kD-tree: the near slab first.
  template <class Tracer = NullTracer>
  TraversalResult traverse(const Scene& scene, const Ray& ray, const TraversalOptions& options,
                           Tracer& tracer) const;
  TraversalResult traverse(const Scene& scene, const Ray& ray,
                           const TraversalOptions& options = {}) const {
    NullTracer tracer;
    return traverse(scene, ray, options, tracer);
  }

 private:
  struct Node {
    Rect cell;
    double at = 0;                      ///< inner: the cut x = at
    int low = -1;                       ///< inner: the slabs left of the cut; leaf: -1
    int high = -1;                      ///< inner: right of it
    std::vector<std::int32_t> objects;  ///< leaf
    int depth = 0;
    int parent = -1;
  };
  std::vector<Node> nodes_;  ///< preorder, root = 0
};

template <class Tracer>
TraversalResult StripTree::traverse(const Scene& scene, const Ray& ray,
                                    const TraversalOptions& options, Tracer& tracer) const {
  TraversalResult result;
  LeafVisitor leaves(scene, ray, options);
  std::vector<StackEntry> stack;
  if (auto root = clip_ray(ray, nodes_.front().cell)) stack.push_back({0, *root});
  if constexpr (Tracer::enabled) tracer.start(stack);
  while (!stack.empty()) {
    const StackEntry entry = stack.back();
    stack.pop_back();
    const Node& u = nodes_[static_cast<std::size_t>(entry.node)];
    if (u.low < 0) {
      if (leaves.visit(entry.node, entry.interval, u.objects, stack, result.stats, tracer)) {
        result.hit = leaves.best();
        break;
      }
      continue;
    }
    ++result.stats.inner_visited;
    // The near slabs hold the origin (on the cut: the side the ray points into).
    const double o = ray.origin.x;
    const double d = ray.direction.x;
    const bool origin_low = o < u.at || (o == u.at && d <= 0);
    const int near_child = origin_low ? u.low : u.high;
    const int far_child = origin_low ? u.high : u.low;
    const double t_split = d == 0 ? 0 : (u.at - o) / d;
    KdInnerEvent event;
    event.node = entry.node;
    event.interval = entry.interval;
    event.near_child = near_child;
    event.far_child = far_child;
    if (d != 0) event.t_split = t_split;
    if (d == 0 || t_split <= 0 || t_split > entry.interval.t_exit) {
      event.kd_case = KdCase::near;
      event.reason = d == 0         ? KdCaseReason::parallel
                     : t_split <= 0 ? KdCaseReason::behind_origin
                                    : KdCaseReason::beyond_far;
      stack.push_back({near_child, entry.interval});
    } else if (t_split < entry.interval.t_enter) {
      event.kd_case = KdCase::far;
      event.reason = KdCaseReason::before_near;
      stack.push_back({far_child, entry.interval});
    } else {
      event.kd_case = KdCase::both;
      event.reason = KdCaseReason::between;
      stack.push_back({far_child, {t_split, entry.interval.t_exit}});
      stack.push_back({near_child, {entry.interval.t_enter, t_split}});
    }
    if constexpr (Tracer::enabled) {
      event.pushed = event.kd_case == KdCase::both ? std::vector<int>{far_child, near_child}
                                                   : std::vector<int>{stack.back().node};
      tracer.kd_inner(event, stack);
    }
  }
  if (options.mode == TraversalMode::exact && !result.hit.hit()) result.hit = leaves.best();
  if constexpr (Tracer::enabled) tracer.done(result.hit, result.stats);
  return result;
}

}  // namespace scenetree::testing
