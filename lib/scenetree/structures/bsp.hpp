// The BSP tree of the lecture: cuts along general lines (planes in 3D), built
// top-down by the lecture's algorithm (depth H, cell B) as an auto-partition
// (every cut runs along an edge of a body in the node), with convex polygon
// cells; the kD-tree's stack traversal (steps 1-6) for a general line, in the
// lecture's form and in the exact form; point location.
//
//   BspTree tree = BspTree::build(scene, {.max_depth = 4, .max_objects = 1});
//   TraversalResult r = tree.traverse(scene, ray, {.mode = TraversalMode::exact});
//   PointQueryResult p = tree.locate(scene, {4, 2});
//
// A tracer (template parameter) sees every step; the NullTracer costs nothing.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <scenetree/core/query.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/structures/leaf_visit.hpp>
#include <scenetree/structures/quadtree.hpp>

namespace scenetree {

struct BspBuildOptions {
  int max_depth = 8;            ///< H: a node at this depth is a leaf (root = 0)
  int max_objects = 1;          ///< a cell with at most this many bodies is a leaf
  int max_candidates = 64;      ///< lines weighed per node; more are sampled down to this
  double cut_weight = 2.0;      ///< cost of one body that the line cuts
  double balance_weight = 1.0;  ///< cost of one body of difference between back and front
  int max_nodes = 1'000'000;    ///< a build that would make more throws InputError
};

// ---------------------------------------------------------------------------
// Convex cells. A region is a convex polygon, counter-clockwise, without
// repeated consecutive points; a zero-area region (a segment or a point) may
// have fewer than three points.

/// The rectangle as a region: (min.x, min.y), (max.x, min.y), (max.x, max.y),
/// (min.x, max.y), repeated points dropped when it has no area.
std::vector<Vec2> rect_region(const Rect& rect);

/// The part of a convex region on one closed side of the line: the back
/// (a*x + b*y <= c) or the front (>= c). Empty when nothing is left.
std::vector<Vec2> clip_region(std::span<const Vec2> region, const LineSplit& line, bool front);

/// True when the line has points of the region strictly on both sides: only
/// such a line makes two children that are both something.
bool line_crosses_region(std::span<const Vec2> region, const LineSplit& line);

/// The bounding box of a region (an empty one gives Rect{}).
Rect region_bounds(std::span<const Vec2> region);

/// Point in the closed region.
bool region_contains(std::span<const Vec2> region, Vec2 p);

/// The overlap rule for a convex region: a body with area lies in the region
/// when it overlaps the region's open interior (so never in a zero-area
/// region); a shape without area when it touches the closed region.
bool overlaps_region(const Shape& shape, std::span<const Vec2> convex_region);

/// The candidate cuts of the auto-partition that a shape offers: a rectangle
/// its 4 edge lines, a polygon the lines of its edges, a segment its line, a
/// circle its 4 axis-parallel tangents. Axis-parallel lines are (1, 0, x) or
/// (0, 1, y); the others keep the edge's own coefficients with a > 0, or
/// a == 0 and b > 0, so that back and front do not depend on the edge's
/// direction.
void append_candidate_lines(const Shape& shape, std::vector<LineSplit>& out);

namespace bsp_detail {

/// Whether a point lies on the line up to rounding: within a few units in
/// the last place of the terms of a*x + b*y - c (exactly on it for lattice
/// input).
inline bool on_line(const LineSplit& line, Vec2 p) {
  constexpr double kRelativeTolerance = 1e-10;
  const double scale = std::abs(line.a * p.x) + std::abs(line.b * p.y) + std::abs(line.c);
  return std::abs(line.side(p)) <= kRelativeTolerance * scale;
}

}  // namespace bsp_detail

// ---------------------------------------------------------------------------

class BspTree {
 public:
  /// One node of the compact layout used for traversal.
  struct Node {
    LineSplit line;           ///< inner: the cut a*x + b*y = c
    std::int32_t back = -1;   ///< inner: child behind the line (a*x + b*y < c); leaf: -1
    std::int32_t front = -1;  ///< inner: child in front of it
    std::int32_t first = 0;   ///< leaf: first index into object_refs()
    std::int32_t count = 0;   ///< leaf: number of objects

    bool is_leaf() const { return back < 0; }
  };

  /// Builds the tree over the scene's objects inside scene.bounds.
  static BspTree build(const Scene& scene, const BspBuildOptions& options = {});
  /// Takes an explicit tree (a teacher's or a student's): regions follow from
  /// the bounds and the lines. Leaves without objects listed get them by the
  /// overlap rule. Throws InputError (naming the node) when the tree is not a
  /// valid BSP tree.
  static BspTree from_model(const TreeModel& model, const Scene& scene,
                            const std::vector<bool>& leaf_objects_given = {});

  /// The tree in the common node model ("bsp"), with regions and labels.
  TreeModel to_model(const Scene& scene) const;

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<std::int32_t>& object_refs() const { return object_refs_; }
  /// The node's cell: a convex polygon, counter-clockwise.
  std::span<const Vec2> region(int node) const {
    return {region_points_.data() + region_offsets_[node],
            region_points_.data() + region_offsets_[node + 1]};
  }
  const Rect& bounds() const { return bounds_; }

  /// The lecture's traversal with the kD-tree's near/far rule for a general
  /// line. Returns the hit and the counters; every step is reported to the
  /// tracer (inner steps through `bsp_inner`).
  template <class Tracer = NullTracer>
  TraversalResult traverse(const Scene& scene, const Ray& ray, const TraversalOptions& options,
                           Tracer& tracer) const;
  TraversalResult traverse(const Scene& scene, const Ray& ray,
                           const TraversalOptions& options = {}) const {
    NullTracer tracer;
    return traverse(scene, ray, options, tracer);
  }

  /// Point location: every leaf whose closed region holds p, and the objects
  /// that contain it.
  PointQueryResult locate(const Scene& scene, Vec2 p) const;

 private:
  std::vector<Node> nodes_;  ///< preorder, root = 0
  std::vector<std::int32_t> object_refs_;
  std::vector<Vec2> region_points_;             ///< every node's region, one after the other
  std::vector<std::size_t> region_offsets_{0};  ///< node i: [offsets[i], offsets[i + 1])
  Rect bounds_;
  Rect grazing_bounds_;  ///< bounds_ widened by a few units in the last place
  void set_bounds(const Rect& bounds);
};

// ---------------------------------------------------------------------------
// Traversal (a template, so that the tracer inlines away).

template <class Tracer>
TraversalResult BspTree::traverse(const Scene& scene, const Ray& ray,
                                  const TraversalOptions& options, Tracer& tracer) const {
  TraversalResult result;
  TraversalStats& stats = result.stats;
  const bool exact = options.mode == TraversalMode::exact;
  LeafVisitor leaves(scene, ray, options);

  // Start with the whole space: the root's region is the bounds rectangle.
  // Exact mode: a ray that only grazes the bounds (a body's corner on them)
  // may miss them by rounding; the bounds widened by rounding's width decide.
  std::vector<StackEntry> stack;
  stack.reserve(64);
  std::optional<RayInterval> root = clip_ray(ray, bounds_);
  if (!root && exact) root = clip_ray(ray, grazing_bounds_);
  if (root) stack.push_back({0, *root});
  if constexpr (Tracer::enabled) tracer.start(stack);

  while (!stack.empty()) {
    // Step 1: pop U.
    const StackEntry entry = stack.back();
    stack.pop_back();
    const Node& u = nodes_[entry.node];
    const double t_enter = entry.interval.t_enter;  // P_N
    const double t_exit = entry.interval.t_exit;    // P_F

    if (u.is_leaf()) {
      // Step 2: test the leaf's bodies; a hit ends the traversal.
      const std::span<const std::int32_t> objects(object_refs_.data() + u.first, u.count);
      if (leaves.visit(entry.node, entry.interval, objects, stack, stats, tracer)) {
        result.hit = leaves.best();
        break;
      }
      continue;
    }

    // Steps 3-5: P = ray ∩ line; the near child holds the origin (on the
    // line: the side the direction points into, front when n·d > 0).
    ++stats.inner_visited;
    const double origin_side = u.line.side(ray.origin);                               // n·o - c
    const double approach = u.line.a * ray.direction.x + u.line.b * ray.direction.y;  // n·d
    const bool origin_back = origin_side < 0 || (origin_side == 0 && approach <= 0);
    const int near_child = origin_back ? u.back : u.front;
    const int far_child = origin_back ? u.front : u.back;

    // Step 6: push by where P lies relative to P_N and P_F.
    KdCase kd_case;
    KdCaseReason reason;
    double t_split = 0;
    bool has_split = false;
    if (approach == 0) {
      kd_case = KdCase::near;
      reason = KdCaseReason::parallel;
    } else {
      t_split = -origin_side / approach;  // (c - n·o) / (n·d)
      has_split = true;
      if (t_split <= 0) {
        kd_case = KdCase::near;  // a line behind the origin is never crossed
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
    RayInterval near_part = entry.interval;
    RayInterval far_part = entry.interval;
    if (kd_case == KdCase::both) {
      near_part = {t_enter, t_split};
      far_part = {t_split, t_exit};
    }
    if (exact) {
      // Exact mode: a child may be touched where the ray meets the line at
      // P_N or P_F, or all along when the ray runs inside the line (up to
      // rounding: a general line's points are rarely exact, and a ray along
      // it may have n·d != 0 and a P anywhere).
      const bool touches_at_enter = bsp_detail::on_line(u.line, ray.at(t_enter));
      const bool touches_at_exit = bsp_detail::on_line(u.line, ray.at(t_exit));
      if (touches_at_enter && touches_at_exit) {
        kd_case = KdCase::both;
        reason = KdCaseReason::along_cut;
        near_part = far_part = entry.interval;
      } else if (kd_case != KdCase::both && (touches_at_enter || touches_at_exit)) {
        const double t_touch = touches_at_enter ? t_enter : t_exit;
        (kd_case == KdCase::near ? far_part : near_part) = {t_touch, t_touch};
        kd_case = KdCase::both;
        // The origin on the line, or P at P_N or P_F up to rounding.
        reason = t_touch == 0 ? KdCaseReason::origin_on_cut : KdCaseReason::between;
        if (reason == KdCaseReason::between) {
          t_split = t_touch;
          has_split = true;
        }
      }
    }
    switch (kd_case) {
      case KdCase::near:
        stack.push_back({near_child, near_part});
        break;
      case KdCase::far:
        stack.push_back({far_child, far_part});
        break;
      case KdCase::both:  // far first, so that the near child is popped first
        stack.push_back({far_child, far_part});
        stack.push_back({near_child, near_part});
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
      tracer.bsp_inner(event, stack);
    }
  }

  // Exact mode with an empty stack: the nearest hit seen is the answer (it can
  // only be unaccepted when it lies outside the tree's bounds).
  if (exact && !result.hit.hit()) result.hit = leaves.best();
  if constexpr (Tracer::enabled) tracer.done(result.hit, stats);
  return result;
}

}  // namespace scenetree
