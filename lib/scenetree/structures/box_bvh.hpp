// The fast path for one question: which of many axis-aligned boxes does a
// ray hit first? A binary bounding-volume hierarchy over boxes only, built
// top-down by the binned surface-area heuristic (in 2D the perimeter: a
// random line meets a convex cell with probability proportional to its
// perimeter), laid out for the query:
// - a node is 24 bytes: its box in float, rounded outwards so that it holds
//   every box below it exactly, and two 32-bit fields; the two children of
//   a node are neighbours in the array, so opening a node reads one run;
// - a leaf's boxes are one run of float boxes, rounded outwards too, with
//   the index of each: a ray tests those first and reads the box itself,
//   in doubles from the caller's array, only when its float box is met.
// The caller keeps the boxes (as a Scene for the other structures) and
// passes them to every query; the BVH holds 20 bytes per box and its nodes.
// The node test is a slab test with a padded far distance (Ize, "Robust BVH
// Ray Traversal", 2013): it may let a ray into a node it misses by a few
// ulps, never keep it out of one it hits. The same test on a leaf's float
// boxes picks the boxes to test exactly; those are tested by
// `clip_ray`, the test that `brute_force_closest_hit` uses, so the answer is
// brute force's to the bit (docs/performance.md, "Robustness").
//
// Unlike `Bvh` (n-ary, any shape, traced step by step for the lecture), this
// structure answers the closest hit and nothing else; its tracer hooks are
// minimal (a node opened, a box tested) and compile away with NullTracer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <scenetree/core/geometry.hpp>
#include <scenetree/core/query.hpp>
#include <scenetree/structures/traversal_stack.hpp>

namespace scenetree {

struct BoxBvhBuildOptions {
  int max_leaf_boxes = 8;     ///< a node with at most this many boxes may stay a leaf
  int bins = 16;              ///< bins of the centres per axis
  double traversal_cost = 2;  ///< C_trav: opening a node (two child-box tests)
  double box_cost = 1;        ///< C_box: one leaf box (the test of its float box)
};

/// The nearest box a ray hits within [0, t_max]: its index in the boxes
/// given to `build`, and the entry distance (0 when the origin is inside).
struct BoxHit {
  int box = -1;
  double t = std::numeric_limits<double>::infinity();
  bool hit() const { return box >= 0; }
};

/// What a query did: nodes whose box the ray entered and that were opened
/// (inner) or searched (leaf), leaf boxes tested (their float box), and
/// of those the exact ray-box tests.
struct BoxQueryStats {
  int nodes_visited = 0;
  int boxes_tested = 0;
  int exact_tests = 0;
};

/// A tracer that records every step of a query (for a check or a picture;
/// the benchmark measures what recording costs).
struct BoxBvhRecorder {
  static constexpr bool enabled = true;
  struct Step {
    int node = -1;  ///< the node opened, or -1 for a box test
    int box = -1;   ///< the box tested (index as given), or -1
    double t = 0;   ///< the node's entry t, or the box's hit t (infinity: missed)
  };
  std::vector<Step> steps;
  void node(int index, double t_enter) { steps.push_back({index, -1, t_enter}); }
  void box(int index, double t) { steps.push_back({-1, index, t}); }
};

class BoxBvh {
 public:
  /// A node: its box rounded outwards to float; `count` > 0 in a leaf (its
  /// boxes are `first` .. `first + count - 1` in leaf order), 0 in an inner
  /// node (its children are `first` and `first + 1`).
  struct Node {
    float lo[2];
    float hi[2];
    std::int32_t first = 0;
    std::int32_t count = 0;
  };
  static_assert(sizeof(Node) == 24);

  /// A box in leaf order, rounded outwards to float.
  struct LeafBox {
    float lo[2];
    float hi[2];
  };

  /// Builds over the boxes (any number, also 0; min <= max assumed,
  /// zero-width boxes allowed). Queries take the same boxes again.
  static BoxBvh build(std::span<const Rect> boxes, const BoxBvhBuildOptions& options = {});

  /// The nearest of `boxes` (those given to build) hit at t in [0, t_max]
  /// (ties: any one of them).
  template <class Tracer = NullTracer>
  BoxHit closest_hit(std::span<const Rect> boxes, const Ray& ray, double t_max,
                     BoxQueryStats& stats, Tracer& tracer) const;
  BoxHit closest_hit(std::span<const Rect> boxes, const Ray& ray, double t_max,
                     BoxQueryStats& stats) const {
    NullTracer tracer;
    return closest_hit(boxes, ray, t_max, stats, tracer);
  }
  BoxHit closest_hit(std::span<const Rect> boxes, const Ray& ray,
                     double t_max = std::numeric_limits<double>::infinity()) const {
    BoxQueryStats stats;
    return closest_hit(boxes, ray, t_max, stats);
  }

  const std::vector<Node>& nodes() const { return nodes_; }
  /// The float boxes in leaf order, and the index each has in `build`'s input.
  const std::vector<LeafBox>& leaf_boxes() const { return boxes_; }
  const std::vector<std::int32_t>& leaf_ids() const { return ids_; }
  int depth() const { return depth_; }

  /// Bytes held: the nodes, the leaf boxes and their ids (not the caller's boxes).
  std::size_t memory_bytes() const {
    return nodes_.size() * sizeof(Node) + boxes_.size() * sizeof(LeafBox) +
           ids_.size() * sizeof(std::int32_t);
  }

  /// The query's slab test, per ray: exposed for the tests.
  class NodeTest {
   public:
    explicit NodeTest(const Ray& ray);
    /// The padded entry t of the node's box if the ray may meet it before
    /// `bound_padded` (a bound already multiplied by kPad), or a negative value.
    template <class FloatBox>
    double enter(const FloatBox& node, double bound_padded) const {
      double t_near = 0;
      double t_far = std::numeric_limits<double>::infinity();
      for (int axis = 0; axis < 2; ++axis) {
        const double lo = node.lo[axis];
        const double hi = node.hi[axis];
        if (free_[axis]) {
          // d == 0 (also -0.0): inside the slab or never, as in clip_ray;
          // 1/d overflowing: no limit (conservative).
          if (blocked_[axis] && (origin_[axis] < lo || origin_[axis] > hi)) return -1;
          continue;
        }
        const double near = (negative_[axis] ? hi : lo) - origin_[axis];
        const double far = (negative_[axis] ? lo : hi) - origin_[axis];
        t_near = std::max(t_near, near * inverse_[axis]);
        t_far = std::min(t_far, far * inverse_[axis]);
      }
      return t_near <= t_far * kPad && t_near <= bound_padded ? t_near : -1;
    }
    /// Far and bound paddings: 1 + 1e-14 is far above the relative error of
    /// the computed t here (3 roundings) and in clip_ray (2), ~1e-15.
    static constexpr double kPad = 1 + 1e-14;

   private:
    double origin_[2];
    double inverse_[2];
    bool negative_[2];
    bool free_[2];
    bool blocked_[2];
  };

 private:
  static constexpr std::size_t kStackCapacity = 128;

  std::vector<Node> nodes_;     ///< root = 0; children side by side
  std::vector<LeafBox> boxes_;  ///< leaf order
  std::vector<std::int32_t> ids_;
  int depth_ = 0;
};

template <class Tracer>
BoxHit BoxBvh::closest_hit(std::span<const Rect> boxes, const Ray& ray, double t_max,
                           BoxQueryStats& stats, Tracer& tracer) const {
  BoxHit best;
  if (nodes_.empty() || !(t_max >= 0)) return best;
  const NodeTest test(ray);
  double bound = t_max;  // the nearest hit so far, or t_max
  struct Entry {
    std::int32_t node;
    double t_enter;
  };
  BoundedStack<Entry, kStackCapacity> stack(static_cast<std::size_t>(depth_) + 2);
  if (const double t = test.enter(nodes_[0], bound * NodeTest::kPad); t >= 0) stack.push({0, t});
  while (!stack.empty()) {
    const Entry entry = stack.pop();
    if (entry.t_enter > bound * NodeTest::kPad) continue;  // a nearer hit came since the push
    const Node& node = nodes_[entry.node];
    ++stats.nodes_visited;
    if constexpr (Tracer::enabled) tracer.node(entry.node, entry.t_enter);
    if (node.count > 0) {
      const std::int32_t end = node.first + node.count;
      for (std::int32_t k = node.first; k < end; ++k) {
        ++stats.boxes_tested;
        const std::int32_t id = ids_[k];
        std::optional<RayInterval> in;
        if (test.enter(boxes_[k], bound * NodeTest::kPad) >= 0) {
          ++stats.exact_tests;
          in = clip_ray(ray, boxes[static_cast<std::size_t>(id)]);
        }
        if constexpr (Tracer::enabled)
          tracer.box(id, in ? in->t_enter : std::numeric_limits<double>::infinity());
        if (in && in->t_enter <= bound && (!best.hit() || in->t_enter < best.t)) {
          best = {id, in->t_enter};
          bound = in->t_enter;
          if (bound == 0) return best;  // the origin is in this box: nothing is nearer
        }
      }
      continue;
    }
    const double padded = bound * NodeTest::kPad;
    const double t_left = test.enter(nodes_[node.first], padded);
    const double t_right = test.enter(nodes_[node.first + 1], padded);
    // The nearer child goes on top, so it is searched first.
    if (t_left >= 0 && t_right >= 0) {
      if (t_left <= t_right) {
        stack.push({node.first + 1, t_right});
        stack.push({node.first, t_left});
      } else {
        stack.push({node.first, t_left});
        stack.push({node.first + 1, t_right});
      }
    } else if (t_left >= 0) {
      stack.push({node.first, t_left});
    } else if (t_right >= 0) {
      stack.push({node.first + 1, t_right});
    }
  }
  return best;
}

}  // namespace scenetree
