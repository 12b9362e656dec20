// The fast path for one question: which of many axis-aligned boxes does a
// ray hit first? A 4-wide bounding-volume hierarchy over boxes only, laid
// out for the query:
// - it is built from the boxes' centres on a Morton curve (a linear BVH):
//   the centres are quantised to a grid (up to 16 bits per axis), their interleaved bits
//   sorted by radix sort, and a run of the sorted boxes is split where its
//   codes first differ, two bits at a time: one quadtree level, up to four
//   children. A node with fewer than four children takes the children of
//   its largest child instead, so that nodes stay full. No heap allocation
//   per node; the cost is a sort and one pass down the tree;
// - a node (80 bytes) holds its up to four children's boxes side by side
//   per coordinate, in float rounded outwards (they hold every box below
//   them exactly), and what each child is: a node or a run of leaf boxes;
//   one visit tests the four boxes in one loop the compiler vectorises;
// - a leaf's boxes are one run of float boxes, rounded outwards too, each
//   with its index: a ray tests those first and reads the box itself, in
//   doubles from the caller's array, only when its float box is met.
// The caller keeps the boxes (as a Scene for the other structures) and
// passes them to every query; the BVH holds 20 bytes per box and its nodes.
// The box test is a branch-free slab test with a padded far distance (Ize,
// "Robust BVH Ray Traversal", 2013): it may let a ray into a box it misses
// by a few ulps, never keep it out of one it hits. The boxes that pass in a
// leaf are tested again exactly by the arithmetic of `clip_ray`, the test
// that `brute_force_closest_hit` uses, so the answer is brute force's to
// the bit (docs/performance.md, "Robustness").
//
// Unlike `Bvh` (n-ary, any shape, traced step by step for the lecture), this
// structure answers the closest hit and nothing else; its tracer hooks are
// minimal (a node opened, a box tested) and compile away with NullTracer.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include <scenetree/core/geometry.hpp>
#include <scenetree/core/query.hpp>
#include <scenetree/structures/traversal_stack.hpp>

namespace scenetree {

struct BoxBvhBuildOptions {
  int max_leaf_boxes = 8;  ///< a run of at most this many boxes is a leaf (1 to 15)
};

/// The nearest box a ray hits within [0, t_max]: its index in the boxes
/// given to `build`, and the entry distance (0 when the origin is inside).
struct BoxHit {
  int box = -1;
  double t = std::numeric_limits<double>::infinity();
  bool hit() const { return box >= 0; }
};

/// What a query did: nodes opened and leaves searched (those whose box the
/// ray entered; of those the leaves), leaf boxes tested (their float box),
/// and of those the exact ray-box tests.
struct BoxQueryStats {
  int nodes_visited = 0;
  int leaves_visited = 0;
  int boxes_tested = 0;
  int exact_tests = 0;
};

/// A tracer that records every step of a query (for a check or a picture;
/// the benchmark measures what recording costs): the nodes opened and the
/// leaf boxes tested (a leaf shows as its boxes).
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
  static constexpr int kWidth = 4;
  static constexpr int kMaxLeafBoxes = 15;

  /// A node: its children's boxes, rounded outwards to float, one array per
  /// bound (kLoX, kHiX, kLoY, kHiY) so that the four are tested together,
  /// and each child's `Link`. An unused slot has an empty box (lo = +inf,
  /// hi = -inf) and an empty leaf.
  enum Bound { kLoX = 0, kHiX = 1, kLoY = 2, kHiY = 3 };
  struct alignas(16) Node {
    float bound[4][kWidth];
    std::int32_t link[kWidth];
  };
  static_assert(sizeof(Node) == 80);

  /// A child: a node (its index, >= 0) or a leaf (< 0): `~(first << 4 | count)`,
  /// the leaf boxes first .. first + count - 1.
  static bool is_leaf(std::int32_t link) { return link < 0; }
  static std::int32_t leaf_first(std::int32_t link) { return ~link >> 4; }
  static std::int32_t leaf_count(std::int32_t link) { return ~link & 15; }
  static std::int32_t leaf_link(std::int32_t first, std::int32_t count) {
    return ~(first << 4 | count);
  }

  /// A box in leaf order, rounded outwards to float, and its index in the
  /// boxes given to `build`.
  struct LeafBox {
    float lo[2];
    float hi[2];
    std::int32_t id;
  };
  static_assert(sizeof(LeafBox) == 20);

  /// Builds over the boxes (any number, also 0, up to 2^27; min <= max
  /// assumed, zero-width boxes allowed). Queries take the same boxes again.
  static BoxBvh build(std::span<const Rect> boxes, const BoxBvhBuildOptions& options = {});

  /// The nearest of `boxes` (those given to build) hit at t in [0, t_max]
  /// (ties: any one of them).
  template <class Tracer = NullTracer>
  BoxHit closest_hit(std::span<const Rect> boxes, const Ray& ray, double t_max,
                     BoxQueryStats& stats, Tracer& tracer) const;
  /// The untraced query, compiled twice: for the baseline and, on x86-64,
  /// for AVX2 with FMA; the first call checks the CPU and picks one for the
  /// process. The same results, bit for bit: the query has no multiply-add
  /// that the FMA build could fuse, and the same operations in the same order.
  BoxHit closest_hit(std::span<const Rect> boxes, const Ray& ray, double t_max,
                     BoxQueryStats& stats) const;
  /// Which build of the untraced query this CPU runs: "avx2-fma" or "baseline".
  static const char* query_build();
  BoxHit closest_hit(std::span<const Rect> boxes, const Ray& ray,
                     double t_max = std::numeric_limits<double>::infinity()) const {
    BoxQueryStats stats;
    return closest_hit(boxes, ray, t_max, stats);
  }

  /// Node 0 is the root (also for one leaf: then its only child); a node's
  /// children come after it (depth first, the first child next to it).
  const std::vector<Node>& nodes() const { return nodes_; }
  /// The float boxes in leaf order, with the index each has in `build`'s input.
  const std::vector<LeafBox>& leaf_boxes() const { return boxes_; }
  /// Levels of nodes (1: the root only), and the most stack entries a query needs.
  int depth() const { return depth_; }
  /// The bounds of all the float boxes (the root's box).
  const Rect& reach() const { return reach_; }
  std::size_t stack_bound() const { return 3 * static_cast<std::size_t>(depth_) + 1; }

  /// Bytes held: the nodes and the leaf boxes with their ids (not the caller's boxes).
  std::size_t memory_bytes() const {
    return nodes_.size() * sizeof(Node) + boxes_.size() * sizeof(LeafBox);
  }

  /// The query's slab test, set up once per ray: exposed for the tests and
  /// for the benchmark's hook-free copy of the query.
  class RayTest {
   public:
    /// `reach`: how far the tree's boxes reach, per axis (`BoxBvh::reach`).
    RayTest(const Ray& ray, const Rect& reach);
    /// The four children's padded entry t; bit k of the result is set when
    /// the ray may meet child k before `bound` (unpadded).
    [[gnu::always_inline]] unsigned enter4(const Node& node, double bound,
                                           double t_enter[kWidth]) const {
      const float* near_x = node.bound[near_[0]];
      const float* far_x = node.bound[near_[0] ^ 1];
      const float* near_y = node.bound[near_[1]];
      const float* far_y = node.bound[near_[1] ^ 1];
      const double far_bound = bound * kPad;
#if defined(__GNUC__) || defined(__clang__)
      // Two lanes of doubles at a time (SSE2 on x86-64, NEON on arm64); the
      // same arithmetic as `slab`, lane by lane.
      using Doubles = double __attribute__((vector_size(16)));
      using Floats = float __attribute__((vector_size(8)));
      using Mask = long long __attribute__((vector_size(16)));
      unsigned mask = 0;
      for (int half = 0; half < kWidth; half += 2) {
        Floats f[4];
        std::memcpy(&f[0], near_x + half, sizeof(Floats));
        std::memcpy(&f[1], near_y + half, sizeof(Floats));
        std::memcpy(&f[2], far_x + half, sizeof(Floats));
        std::memcpy(&f[3], far_y + half, sizeof(Floats));
        const Doubles nx = (__builtin_convertvector(f[0], Doubles) - origin_[0]) * inverse_[0];
        const Doubles ny = (__builtin_convertvector(f[1], Doubles) - origin_[1]) * inverse_[1];
        const Doubles fx = (__builtin_convertvector(f[2], Doubles) - origin_[0]) * far_inverse_[0];
        const Doubles fy = (__builtin_convertvector(f[3], Doubles) - origin_[1]) * far_inverse_[1];
        Doubles tn = Doubles{0, 0};
        tn = nx > tn ? nx : tn;
        tn = ny > tn ? ny : tn;
        Doubles tf = Doubles{far_bound, far_bound};
        tf = fx < tf ? fx : tf;
        tf = fy < tf ? fy : tf;
        const Mask met = (tn <= tf) & (tn < kInfinity);
        t_enter[half] = tn[0];
        t_enter[half + 1] = tn[1];
        mask |= static_cast<unsigned>(met[0] & 1) << half | static_cast<unsigned>(met[1] & 1)
                                                                << (half + 1);
      }
      return mask;
#else
      unsigned mask = 0;
      for (int k = 0; k < kWidth; ++k) {
        t_enter[k] = slab(near_x[k], far_x[k], near_y[k], far_y[k], far_bound);
        mask |= static_cast<unsigned>(t_enter[k] >= 0) << k;
      }
      return mask;
#endif
    }
    /// The padded entry t of a leaf box, or a negative value.
    double enter(const LeafBox& box, double bound) const {
      const float* lo = box.lo;
      const float* hi = box.hi;
      return slab(near_[0] ? hi[0] : lo[0], near_[0] ? lo[0] : hi[0], near_[1] == 3 ? hi[1] : lo[1],
                  near_[1] == 3 ? lo[1] : hi[1], bound * kPad);
    }
    /// Far and bound paddings: 1 + 1e-14 is far above the relative error of
    /// the computed t here (3 roundings) and in clip_ray (2), ~1e-15.
    static constexpr double kPad = 1 + 1e-14;

   private:
    // A NaN from 0 * inf (an origin on the face of a slab the ray runs
    // along) or from a NaN inverse (an axis left free) fails every compare,
    // so `>`/`<` in this order drop it: the slab then limits nothing.
    double slab(float near_x, float far_x, float near_y, float far_y, double far_bound) const {
      double t_near = 0;
      double t_far = far_bound;
      const double nx = (static_cast<double>(near_x) - origin_[0]) * inverse_[0];
      const double fx = (static_cast<double>(far_x) - origin_[0]) * far_inverse_[0];
      const double ny = (static_cast<double>(near_y) - origin_[1]) * inverse_[1];
      const double fy = (static_cast<double>(far_y) - origin_[1]) * far_inverse_[1];
      t_near = nx > t_near ? nx : t_near;
      t_near = ny > t_near ? ny : t_near;
      t_far = fx < t_far ? fx : t_far;
      t_far = fy < t_far ? fy : t_far;
      // t_near = +inf: outside a slab the ray runs along (or an empty slot).
      return t_near <= t_far && t_near < kInfinity ? t_near : -1;
    }
    static constexpr double kInfinity = std::numeric_limits<double>::infinity();

    double origin_[2];
    double inverse_[2];
    double far_inverse_[2];  // times kPad: the far t padded
    int near_[2];            // the bound met first per axis: kLoX/kHiX, kLoY/kHiY
  };

  /// clip_ray's entry t, by clip_ray's own arithmetic (so to the bit), or
  /// a negative value for a miss.
  static double exact_enter(const Ray& ray, const Rect& box) {
    double t0 = 0;
    double t1 = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 2; ++axis) {
      const double o = ray.origin[axis];
      const double d = ray.direction[axis];
      const double lo = box.lo(axis);
      const double hi = box.hi(axis);
      if (d == 0) {
        if (o < lo || o > hi) return -1;
        continue;
      }
      double ta = (lo - o) / d;
      double tb = (hi - o) / d;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return -1;
    }
    return t0;
  }

 private:
  static constexpr std::size_t kStackCapacity = 128;

  // A hint to the cache (a no-op where the compiler has none): the nodes
  // and leaves a ray will read next, asked for together.
  static void prefetch([[maybe_unused]] const void* address) {
#if defined(__GNUC__) || defined(__clang__)
    __builtin_prefetch(address);
#endif
  }
  void prefetch_link(std::int32_t link) const {
    if (is_leaf(link))
      prefetch(boxes_.data() + leaf_first(link));
    else
      prefetch(nodes_.data() + link);
  }

  std::vector<Node> nodes_;
  std::vector<LeafBox> boxes_;  ///< leaf order
  Rect reach_{};
  int depth_ = 0;
};

template <class Tracer>
BoxHit BoxBvh::closest_hit(std::span<const Rect> boxes, const Ray& ray, double t_max,
                           BoxQueryStats& stats, Tracer& tracer) const {
  BoxHit best;
  if (nodes_.empty() || !(t_max >= 0)) return best;
  // Counted in registers, added to the caller's at the end.
  BoxQueryStats counts;
  const auto finish = [&] {
    stats.nodes_visited += counts.nodes_visited;
    stats.leaves_visited += counts.leaves_visited;
    stats.boxes_tested += counts.boxes_tested;
    stats.exact_tests += counts.exact_tests;
    return best;
  };
  const RayTest test(ray, reach_);
  double bound = t_max;  // the nearest hit so far, or t_max
  struct Entry {
    double t_enter;
    std::int32_t link;
  };
  BoundedStack<Entry, kStackCapacity> stack(stack_bound());
  std::int32_t link = 0;  // the root
  double t_link = 0;
  for (;;) {
    ++counts.nodes_visited;
    if (!is_leaf(link)) {
      if constexpr (Tracer::enabled) tracer.node(link, t_link);
      const Node& node = nodes_[static_cast<std::size_t>(link)];
      double t[kWidth];
      unsigned mask = test.enter4(node, bound, t);
      if (mask != 0) {
        // The children met, nearest first; the nearest is taken now, the
        // others wait on the stack, farthest at the bottom.
        Entry met[kWidth];
        int count = 0;
        for (int k = 0; k < kWidth; ++k) {
          if (!(mask >> k & 1)) continue;
          int at = count++;
          for (; at > 0 && met[at - 1].t_enter < t[k]; --at) met[at] = met[at - 1];
          met[at] = {t[k], node.link[k]};
        }
        for (int k = 0; k < count; ++k) prefetch_link(met[k].link);
        for (int k = 0; k + 1 < count; ++k) stack.push(met[k]);
        link = met[count - 1].link;
        t_link = met[count - 1].t_enter;
        continue;
      }
    } else {
      ++counts.leaves_visited;
      const std::int32_t first = leaf_first(link);
      const std::int32_t count = leaf_count(link);
      counts.boxes_tested += count;
      // The float boxes first; the boxes they let through are tested
      // exactly nearest first (by the float box's entry t, a lower bound),
      // until one is nearer than the next one's bound.
      struct Candidate {
        double t_float;
        std::int32_t k;
      };
      Candidate candidates[kMaxLeafBoxes];
      int met = 0;
      for (std::int32_t k = first; k < first + count; ++k) {
        const double t = test.enter(boxes_[static_cast<std::size_t>(k)], bound);
        if (t < 0) {
          if constexpr (Tracer::enabled)
            tracer.box(boxes_[static_cast<std::size_t>(k)].id,
                       std::numeric_limits<double>::infinity());
          continue;
        }
        prefetch(&boxes[static_cast<std::size_t>(boxes_[static_cast<std::size_t>(k)].id)]);
        int at = met++;
        for (; at > 0 && candidates[at - 1].t_float > t; --at) candidates[at] = candidates[at - 1];
        candidates[at] = {t, k};
      }
      for (int c = 0; c < met; ++c) {
        const std::int32_t id = boxes_[static_cast<std::size_t>(candidates[c].k)].id;
        if (candidates[c].t_float > bound * RayTest::kPad) {
          if constexpr (Tracer::enabled) tracer.box(id, std::numeric_limits<double>::infinity());
          continue;  // farther than the hit found in this leaf
        }
        ++counts.exact_tests;
        const double t = exact_enter(ray, boxes[static_cast<std::size_t>(id)]);
        if constexpr (Tracer::enabled)
          tracer.box(id, t >= 0 ? t : std::numeric_limits<double>::infinity());
        if (t >= 0 && t <= bound && (!best.hit() || t < best.t)) {
          best = {id, t};
          bound = t;
          if (bound == 0) {  // the origin is in this box: nothing is nearer
            if constexpr (Tracer::enabled)
              for (int rest = c + 1; rest < met; ++rest)
                tracer.box(boxes_[static_cast<std::size_t>(candidates[rest].k)].id,
                           std::numeric_limits<double>::infinity());
            return finish();
          }
        }
      }
    }
    // The next waiting child that a nearer hit has not ruled out since.
    const double padded = bound * RayTest::kPad;
    for (;;) {
      if (stack.empty()) return finish();
      const Entry entry = stack.pop();
      if (entry.t_enter <= padded) {
        link = entry.link;
        t_link = entry.t_enter;
        break;
      }
    }
  }
}

}  // namespace scenetree
