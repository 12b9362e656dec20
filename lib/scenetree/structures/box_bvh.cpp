#include <scenetree/structures/box_bvh.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>

#include <scenetree/core/portability.hpp>

namespace scenetree {
namespace {

constexpr float kFloatInfinity = std::numeric_limits<float>::infinity();

// Rounded outwards: the float bounds hold the double ones exactly. Beyond
// float's range (a conversion there is undefined, so the value is clamped
// first): the largest float towards the box, infinity away from it. The
// next float is found by its bits (std::nextafter is a library call, and
// the build rounds four bounds per box): one step away from zero for the
// sign that rounding kept (a negative value rounded down to -0.0 becomes
// the negative float nearest zero), one step towards zero otherwise.
constexpr double kFloatMax = std::numeric_limits<float>::max();
[[maybe_unused]] float float_below(double v) {
  const auto f = static_cast<float>(std::clamp(v, -kFloatMax, kFloatMax));
  const auto bits = bit_cast<std::uint32_t>(f);
  const std::uint32_t down = bits >> 31 ? bits + 1 : bits - 1;  // never for +0.0
  return static_cast<double>(f) > v ? bit_cast<float>(down) : f;
}
[[maybe_unused]] float float_above(double v) {
  const auto f = static_cast<float>(std::clamp(v, -kFloatMax, kFloatMax));
  const auto bits = bit_cast<std::uint32_t>(f);
  const std::uint32_t up = bits >> 31 ? bits - 1 : bits + 1;  // never for -0.0
  return static_cast<double>(f) < v ? bit_cast<float>(up) : f;
}

// A box in float, rounded outwards: float_below and float_above of its
// four bounds; with GCC's and Clang's vector extensions two bounds at a
// time, the same operations lane by lane.
BoxBvh::LeafBox leaf_box_of(const Rect& b, std::int32_t id) {
  BoxBvh::LeafBox box;
  box.id = id;
#if defined(__GNUC__) || defined(__clang__)
  using Doubles = double __attribute__((vector_size(16)));
  using Floats = float __attribute__((vector_size(8)));
  using Ints = std::int32_t __attribute__((vector_size(8)));
  const Doubles lo{b.min.x, b.min.y};
  const Doubles hi{b.max.x, b.max.y};
  const auto to_float = [](Doubles v) {
    v = v < -kFloatMax ? Doubles{-kFloatMax, -kFloatMax} : v;
    v = v > kFloatMax ? Doubles{kFloatMax, kFloatMax} : v;
    return __builtin_convertvector(v, Floats);
  };
  const Floats lo_f = to_float(lo);
  const Floats hi_f = to_float(hi);
  // The mask is -1 where the float is on the wrong side of the bound.
  const Ints lo_wrong = __builtin_convertvector(__builtin_convertvector(lo_f, Doubles) > lo, Ints);
  const Ints hi_wrong = __builtin_convertvector(__builtin_convertvector(hi_f, Doubles) < hi, Ints);
  Ints lo_bits;
  Ints hi_bits;
  std::memcpy(&lo_bits, &lo_f, sizeof(lo_bits));
  std::memcpy(&hi_bits, &hi_f, sizeof(hi_bits));
  // Down: +1 on a negative float's bits, -1 on a positive one's; up: the reverse.
  const Ints down = -((lo_bits >> 31) | 1);
  const Ints up = (hi_bits >> 31) | 1;
  lo_bits += down & lo_wrong;
  hi_bits += up & hi_wrong;
  std::memcpy(box.lo, &lo_bits, sizeof(box.lo));
  std::memcpy(box.hi, &hi_bits, sizeof(box.hi));
#else
  box.lo[0] = float_below(b.min.x);
  box.lo[1] = float_below(b.min.y);
  box.hi[0] = float_above(b.max.x);
  box.hi[1] = float_above(b.max.y);
#endif
  return box;
}

// Bounds in float, rounded outwards: the union of boxes rounded outwards is
// the union rounded outwards.
struct Bounds {
  float lo[2] = {kFloatInfinity, kFloatInfinity};
  float hi[2] = {-kFloatInfinity, -kFloatInfinity};
  void add(const float box_lo[2], const float box_hi[2]) {
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], box_lo[a]);
      hi[a] = std::max(hi[a], box_hi[a]);
    }
  }
  void add(const Bounds& b) { add(b.lo, b.hi); }
};

// 16 bits per axis, interleaved: x in the even bits, y in the odd ones; a
// byte at a time from a table (two loads instead of a dozen operations).
constexpr std::array<std::uint16_t, 256> kSpreadByte = [] {
  std::array<std::uint16_t, 256> table{};
  for (std::uint32_t v = 0; v < 256; ++v) {
    std::uint32_t spread = 0;
    for (int bit = 0; bit < 8; ++bit) spread |= (v >> bit & 1) << (2 * bit);
    table[v] = static_cast<std::uint16_t>(spread);
  }
  return table;
}();
std::uint32_t spread_bits(std::uint32_t v) {
  return static_cast<std::uint32_t>(kSpreadByte[v & 0xff]) |
         static_cast<std::uint32_t>(kSpreadByte[(v >> 8) & 0xff]) << 16;
}

// Sorts (code << 32 | index) by the code, `code_bytes` long: least
// significant byte first, a pass left out when every key has the same
// byte. Returns where the sorted keys are: `keys` or `spare`.
std::uint64_t* radix_sort_by_code(std::uint64_t* keys, std::uint64_t* spare, std::size_t count,
                                  int code_bytes) {
  std::array<std::array<std::uint32_t, 256>, 4> histogram{};
  const auto byte_of = [](std::uint64_t key, int pass) {
    return static_cast<std::size_t>((key >> (32 + 8 * pass)) & 0xff);
  };
  const std::span<const std::uint64_t> all(keys, count);
  if (code_bytes <= 2) {
    for (const std::uint64_t key : all) {
      ++histogram[0][byte_of(key, 0)];
      ++histogram[1][byte_of(key, 1)];
    }
  } else {
    for (const std::uint64_t key : all)
      for (int pass = 0; pass < 4; ++pass)
        ++histogram[static_cast<std::size_t>(pass)][byte_of(key, pass)];
  }
  for (int pass = 0; pass < std::min(code_bytes, 4); ++pass) {
    std::array<std::uint32_t, 256>& h = histogram[static_cast<std::size_t>(pass)];
    if (h[byte_of(keys[0], pass)] == count) continue;
    std::uint32_t sum = 0;
    for (std::uint32_t& c : h) {
      const std::uint32_t here = c;
      c = sum;
      sum += here;
    }
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint64_t key = keys[i];
      spare[h[byte_of(key, pass)]++] = key;
    }
    std::swap(keys, spare);
  }
  return keys;
}

// The build's scratch arrays (sort keys, their spare, the sorted codes),
// uninitialised. A thread keeps those of builds up to kKeptBoxes boxes, so
// that small builds, where an allocation and its zero fill are a large
// part of the cost, allocate nothing but the tree itself.
struct BuildScratch {
  std::unique_ptr<std::uint64_t[]> keys;
  std::unique_ptr<std::uint64_t[]> spare;
  std::unique_ptr<std::uint32_t[]> codes;
  std::size_t capacity = 0;
  void reserve(std::size_t count) {
    if (count <= capacity) return;
    keys.reset(new std::uint64_t[count]);
    spare.reset(new std::uint64_t[count]);
    codes.reset(new std::uint32_t[count]);
    capacity = count;
  }
};
constexpr std::size_t kKeptBoxes = 16'384;

// The bounds of twice the boxes' centres (the same order as the centres',
// one operation less), for the quantisation. Not inlined, so that the
// bounds stay in registers (inlined into the build, they were kept in
// memory: a store and a load in every step of the loop's dependency
// chain); two sets of bounds, for the even and the odd boxes, halve the chain.
struct CentreBounds {
  double lo_x, lo_y, hi_x, hi_y;
};
[[gnu::noinline]] CentreBounds centre_bounds(std::span<const Rect> boxes) {
  double lo[2][2];
  double hi[2][2];
  for (int set = 0; set < 2; ++set) {
    lo[set][0] = hi[set][0] = boxes[0].min.x + boxes[0].max.x;
    lo[set][1] = hi[set][1] = boxes[0].min.y + boxes[0].max.y;
  }
  const std::size_t count = boxes.size();
  std::size_t i = 0;
  for (; i + 1 < count; i += 2) {
    for (int set = 0; set < 2; ++set) {
      const Rect& b = boxes[i + static_cast<std::size_t>(set)];
      const double cx = b.min.x + b.max.x;
      const double cy = b.min.y + b.max.y;
      lo[set][0] = cx < lo[set][0] ? cx : lo[set][0];
      hi[set][0] = cx > hi[set][0] ? cx : hi[set][0];
      lo[set][1] = cy < lo[set][1] ? cy : lo[set][1];
      hi[set][1] = cy > hi[set][1] ? cy : hi[set][1];
    }
  }
  if (i < count) {
    const Rect& b = boxes[i];
    const double cx = b.min.x + b.max.x;
    const double cy = b.min.y + b.max.y;
    lo[0][0] = cx < lo[0][0] ? cx : lo[0][0];
    hi[0][0] = cx > hi[0][0] ? cx : hi[0][0];
    lo[0][1] = cy < lo[0][1] ? cy : lo[0][1];
    hi[0][1] = cy > hi[0][1] ? cy : hi[0][1];
  }
  return {std::min(lo[0][0], lo[1][0]), std::min(lo[0][1], lo[1][1]), std::max(hi[0][0], hi[1][0]),
          std::max(hi[0][1], hi[1][1])};
}

struct Run {
  std::int32_t begin;
  std::int32_t end;
  std::int32_t size() const { return end - begin; }
};

class Builder {
 public:
  Builder(std::span<const std::uint32_t> codes, std::vector<BoxBvh::LeafBox>& boxes,
          std::vector<BoxBvh::Node>& nodes, int max_leaf)
      : codes_(codes), boxes_(boxes), nodes_(nodes), max_leaf_(max_leaf) {}

  int depth() const { return depth_; }

  // A node over runs (the root's children); returns its bounds.
  Bounds node(std::array<Run, BoxBvh::kWidth> children, int count, int level) {
    depth_ = std::max(depth_, level);
    const auto index = static_cast<std::size_t>(nodes_.size());
    nodes_.push_back({});
    std::array<Bounds, BoxBvh::kWidth> bounds{};
    std::array<std::int32_t, BoxBvh::kWidth> links{};
    for (int k = 0; k < BoxBvh::kWidth; ++k)
      links[static_cast<std::size_t>(k)] = BoxBvh::leaf_link(0, 0);
    Bounds all;
    for (int k = 0; k < count; ++k) {
      const Run run = children[static_cast<std::size_t>(k)];
      if (run.size() <= max_leaf_) {
        links[static_cast<std::size_t>(k)] = BoxBvh::leaf_link(run.begin, run.size());
        for (std::int32_t i = run.begin; i < run.end; ++i)
          bounds[static_cast<std::size_t>(k)].add(boxes_[static_cast<std::size_t>(i)].lo,
                                                  boxes_[static_cast<std::size_t>(i)].hi);
      } else {
        std::array<Run, BoxBvh::kWidth> grand{};
        const int grand_count = split_full(run, grand);
        links[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(nodes_.size());
        bounds[static_cast<std::size_t>(k)] = node(grand, grand_count, level + 1);
      }
      all.add(bounds[static_cast<std::size_t>(k)]);
    }
    BoxBvh::Node& n = nodes_[index];
    for (int k = 0; k < BoxBvh::kWidth; ++k) {
      const Bounds& b = bounds[static_cast<std::size_t>(k)];
      n.bound[BoxBvh::kLoX][k] = b.lo[0];
      n.bound[BoxBvh::kHiX][k] = b.hi[0];
      n.bound[BoxBvh::kLoY][k] = b.lo[1];
      n.bound[BoxBvh::kHiY][k] = b.hi[1];
      n.link[k] = links[static_cast<std::size_t>(k)];
    }
    return all;
  }

  // The run split into up to four: where its codes first differ, two bits
  // (one quadtree level) at a time; then, while there is room, the largest
  // part that is no leaf is split again in its place.
  int split_full(Run run, std::array<Run, BoxBvh::kWidth>& parts) const {
    int count = split(run, parts.data());
    for (;;) {
      int largest = -1;
      for (int k = 0; k < count; ++k)
        if (parts[static_cast<std::size_t>(k)].size() > max_leaf_ &&
            (largest < 0 || parts[static_cast<std::size_t>(k)].size() >
                                parts[static_cast<std::size_t>(largest)].size()))
          largest = k;
      if (largest < 0) return count;
      std::array<Run, BoxBvh::kWidth> sub{};
      const int sub_count = split(parts[static_cast<std::size_t>(largest)], sub.data());
      if (count - 1 + sub_count > BoxBvh::kWidth) return count;
      // The sub-parts replace the largest in place, in curve order.
      std::array<Run, BoxBvh::kWidth> merged{};
      int m = 0;
      for (int k = 0; k < count; ++k) {
        if (k != largest) {
          merged[static_cast<std::size_t>(m++)] = parts[static_cast<std::size_t>(k)];
          continue;
        }
        for (int s = 0; s < sub_count; ++s)
          merged[static_cast<std::size_t>(m++)] = sub[static_cast<std::size_t>(s)];
      }
      parts = merged;
      count = m;
    }
  }

 private:
  // At least two parts of a run of more than one box.
  int split(Run run, Run* parts) const {
    const std::uint32_t first = codes_[static_cast<std::size_t>(run.begin)];
    const std::uint32_t last = codes_[static_cast<std::size_t>(run.end - 1)];
    if (first == last) {  // the same cell: quarters by count
      const std::int32_t n = run.size();
      int count = 0;
      std::int32_t begin = run.begin;
      for (int k = 0; k < BoxBvh::kWidth; ++k) {
        const std::int32_t end =
            run.begin + static_cast<std::int32_t>((static_cast<std::int64_t>(n) * (k + 1)) / 4);
        if (end > begin) parts[count++] = {begin, end};
        begin = end;
      }
      return count;
    }
    const int high = 31 - std::countl_zero(first ^ last);
    const int shift = high & ~1;  // the level's two bits
    int count = 0;
    std::int32_t begin = run.begin;
    for (std::uint32_t digit = 0; digit < 4 && begin < run.end; ++digit) {
      // The end of this digit's run: codes sorted, same bits above the
      // level (the last digit's is the run's end).
      std::int32_t lo = digit == 3 ? run.end : begin;
      std::int32_t hi = run.end;
      while (lo < hi) {
        const std::int32_t mid = lo + (hi - lo) / 2;
        if (((codes_[static_cast<std::size_t>(mid)] >> shift) & 3) <= digit)
          lo = mid + 1;
        else
          hi = mid;
      }
      if (lo > begin) parts[count++] = {begin, lo};
      begin = lo;
    }
    return count;
  }

  std::span<const std::uint32_t> codes_;
  std::vector<BoxBvh::LeafBox>& boxes_;
  std::vector<BoxBvh::Node>& nodes_;
  int max_leaf_;
  int depth_ = 0;
};

// The untraced query, flattened (everything it calls inlined) into each
// build of it, so that the AVX2 build's node and box tests are AVX2 code.
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define SCENETREE_BOX_BVH_DISPATCH 1
#else
#define SCENETREE_BOX_BVH_DISPATCH 0
#endif

using UntracedQuery = BoxHit (*)(const BoxBvh&, std::span<const Rect>, const Ray&, double,
                                 BoxQueryStats&);

[[gnu::flatten]] BoxHit query_baseline(const BoxBvh& bvh, std::span<const Rect> boxes,
                                       const Ray& ray, double t_max, BoxQueryStats& stats) {
  NullTracer tracer;
  return bvh.closest_hit(boxes, ray, t_max, stats, tracer);
}

#if SCENETREE_BOX_BVH_DISPATCH
[[gnu::flatten, gnu::target("avx2,fma")]] BoxHit query_avx2(const BoxBvh& bvh,
                                                            std::span<const Rect> boxes,
                                                            const Ray& ray, double t_max,
                                                            BoxQueryStats& stats) {
  NullTracer tracer;
  return bvh.closest_hit(boxes, ray, t_max, stats, tracer);
}

bool cpu_has_avx2_fma() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}
#endif

// Chosen at the first call (not at static initialisation, so that a query
// made from another file's static initialiser finds it set).
UntracedQuery untraced_query() {
#if SCENETREE_BOX_BVH_DISPATCH
  static const UntracedQuery chosen = cpu_has_avx2_fma() ? query_avx2 : query_baseline;
  return chosen;
#else
  return query_baseline;
#endif
}

}  // namespace

BoxHit BoxBvh::closest_hit(std::span<const Rect> boxes, const Ray& ray, double t_max,
                           BoxQueryStats& stats) const {
  return untraced_query()(*this, boxes, ray, t_max, stats);
}

const char* BoxBvh::query_build() {
  return untraced_query() == query_baseline ? "baseline" : "avx2-fma";
}

BoxBvh::RayTest::RayTest(const Ray& ray, const Rect& reach) {
  for (int axis = 0; axis < 2; ++axis) {
    const double d = ray.direction[axis];
    const double o = ray.origin[axis];
    origin_[axis] = o;
    near_[axis] = 2 * axis + (std::signbit(d) ? 1 : 0);
    inverse_[axis] = 1 / d;  // +-inf for +-0: the slab holds the origin or not
    // An axis on which a product (bound - origin) / d could overflow, or
    // 1 / d does, limits nothing (conservative): no product is then inf.
    const double far = std::max(std::abs(reach.lo(axis) - o), std::abs(reach.hi(axis) - o));
    if (d != 0 && !(far * std::abs(inverse_[axis]) < 1e300))
      inverse_[axis] = std::numeric_limits<double>::quiet_NaN();
    far_inverse_[axis] = inverse_[axis] * kPad;
  }
}

BoxBvh BoxBvh::build(std::span<const Rect> boxes, const BoxBvhBuildOptions& options) {
  BoxBvh bvh;
  const std::size_t count = boxes.size();
  if (count == 0) return bvh;
  const int max_leaf = std::clamp(options.max_leaf_boxes, 1, kMaxLeafBoxes);

  const CentreBounds centres = centre_bounds(boxes);
  const double lo_x = centres.lo_x;
  const double lo_y = centres.lo_y;
  const double hi_x = centres.hi_x;
  const double hi_y = centres.hi_y;
  // Bits per axis: a few more than log4 N, so that the boxes' centres fall
  // in cells of their own, up to 16; fewer bits, fewer radix passes.
  const int bits = std::min(16, (static_cast<int>(std::bit_width(count)) + 1) / 2 + 3);
  const double cells = static_cast<double>((1u << bits) - 1);
  const auto scale_of = [cells](double extent) {
    return extent > 0 && std::isfinite(extent) ? cells / extent : 0.0;
  };
  const double scale_x = scale_of(hi_x - lo_x);
  const double scale_y = scale_of(hi_y - lo_y);
  const auto quantise = [cells](double v, double lo, double scale) {
    const double q = (v - lo) * scale;
    return q > 0 ? static_cast<std::uint32_t>(std::min(q, cells)) : 0u;
  };
  thread_local BuildScratch kept;
  BuildScratch own;
  BuildScratch& scratch = count <= kKeptBoxes ? kept : own;
  scratch.reserve(count);
  std::uint64_t* keys = scratch.keys.get();
  for (std::size_t i = 0; i < count; ++i) {
    const Rect& b = boxes[i];
    const std::uint32_t code = spread_bits(quantise(b.min.x + b.max.x, lo_x, scale_x)) |
                               spread_bits(quantise(b.min.y + b.max.y, lo_y, scale_y)) << 1;
    keys[i] = static_cast<std::uint64_t>(code) << 32 | static_cast<std::uint32_t>(i);
  }
  keys = radix_sort_by_code(keys, scratch.spare.get(), count, (2 * bits + 7) / 8);
  const std::span<const std::uint32_t> codes(scratch.codes.get(), count);
  bvh.boxes_.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    scratch.codes[k] = static_cast<std::uint32_t>(keys[k] >> 32);
    const auto id = static_cast<std::uint32_t>(keys[k]);
    const Rect& b = boxes[id];
    bvh.boxes_[k] = leaf_box_of(b, static_cast<std::int32_t>(id));
  }

  bvh.nodes_.reserve(count / static_cast<std::size_t>(std::max(2, max_leaf)) + 1);
  Builder builder(codes, bvh.boxes_, bvh.nodes_, max_leaf);
  std::array<Run, kWidth> top{};
  int top_count = 1;
  top[0] = {0, static_cast<std::int32_t>(count)};
  if (top[0].size() > max_leaf) top_count = builder.split_full(top[0], top);
  const Bounds all = builder.node(top, top_count, 1);
  bvh.reach_ = Rect{{all.lo[0], all.lo[1]}, {all.hi[0], all.hi[1]}};
  bvh.depth_ = builder.depth();
  bvh.nodes_.shrink_to_fit();
  return bvh;
}

}  // namespace scenetree
