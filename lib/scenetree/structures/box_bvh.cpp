#include <scenetree/structures/box_bvh.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>

#include <scenetree/core/portability.hpp>

namespace scenetree {
namespace {

constexpr float kFloatInfinity = std::numeric_limits<float>::infinity();

// The next float towards -inf / +inf, by its bits (std::nextafter is a
// library call, and the build rounds four bounds per box).
float float_down(float f) {
  if (f == 0) return -std::numeric_limits<float>::denorm_min();
  auto bits = bit_cast<std::uint32_t>(f);
  bits = f > 0 ? bits - 1 : bits + 1;
  return bit_cast<float>(bits);
}
float float_up(float f) {
  if (f == 0) return std::numeric_limits<float>::denorm_min();
  auto bits = bit_cast<std::uint32_t>(f);
  bits = f > 0 ? bits + 1 : bits - 1;
  return bit_cast<float>(bits);
}
// Rounded outwards: the float bounds hold the double ones exactly. Beyond
// float's range (a conversion there is undefined): the largest float
// towards the box, infinity away from it.
constexpr double kFloatMax = std::numeric_limits<float>::max();
float float_below(double v) {
  if (!(v <= kFloatMax)) return v > kFloatMax ? std::numeric_limits<float>::max() : -kFloatInfinity;
  if (v < -kFloatMax) return -kFloatInfinity;
  const auto f = static_cast<float>(v);
  return static_cast<double>(f) > v ? float_down(f) : f;
}
float float_above(double v) {
  if (!(v >= -kFloatMax))
    return v < -kFloatMax ? -std::numeric_limits<float>::max() : kFloatInfinity;
  if (v > kFloatMax) return kFloatInfinity;
  const auto f = static_cast<float>(v);
  return static_cast<double>(f) < v ? float_up(f) : f;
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

// 16 bits per axis, interleaved: x in the even bits, y in the odd ones.
std::uint32_t spread_bits(std::uint32_t v) {
  v &= 0xffff;
  v = (v | (v << 8)) & 0x00ff00ff;
  v = (v | (v << 4)) & 0x0f0f0f0f;
  v = (v | (v << 2)) & 0x33333333;
  v = (v | (v << 1)) & 0x55555555;
  return v;
}

// Sorts (code << 32 | index) by the code, `code_bytes` long: least
// significant byte first, a pass left out when every key has the same byte.
void radix_sort_by_code(std::vector<std::uint64_t>& keys, std::vector<std::uint64_t>& scratch,
                        int code_bytes) {
  std::array<std::array<std::uint32_t, 256>, 4> histogram{};
  const auto byte_of = [](std::uint64_t key, int pass) {
    return static_cast<std::size_t>((key >> (32 + 8 * pass)) & 0xff);
  };
  if (code_bytes <= 2) {
    for (const std::uint64_t key : keys) {
      ++histogram[0][byte_of(key, 0)];
      ++histogram[1][byte_of(key, 1)];
    }
  } else {
    for (const std::uint64_t key : keys)
      for (int pass = 0; pass < 4; ++pass)
        ++histogram[static_cast<std::size_t>(pass)][byte_of(key, pass)];
  }
  scratch.resize(keys.size());
  for (int pass = 0; pass < std::min(code_bytes, 4); ++pass) {
    std::array<std::uint32_t, 256>& h = histogram[static_cast<std::size_t>(pass)];
    if (h[byte_of(keys[0], pass)] == keys.size()) continue;
    std::uint32_t sum = 0;
    for (std::uint32_t& c : h) {
      const std::uint32_t here = c;
      c = sum;
      sum += here;
    }
    for (const std::uint64_t key : keys) scratch[h[byte_of(key, pass)]++] = key;
    keys.swap(scratch);
  }
}

// The bounds of twice the boxes' centres (the same order as the centres',
// one operation less), for the quantisation. A function of its own, so
// that the four bounds stay in registers.
struct CentreBounds {
  double lo_x, lo_y, hi_x, hi_y;
};
CentreBounds centre_bounds(std::span<const Rect> boxes) {
  double lo_x = boxes[0].min.x + boxes[0].max.x;
  double lo_y = boxes[0].min.y + boxes[0].max.y;
  double hi_x = lo_x;
  double hi_y = lo_y;
  for (const Rect& b : boxes) {
    const double cx = b.min.x + b.max.x;
    const double cy = b.min.y + b.max.y;
    lo_x = cx < lo_x ? cx : lo_x;
    hi_x = cx > hi_x ? cx : hi_x;
    lo_y = cy < lo_y ? cy : lo_y;
    hi_y = cy > hi_y ? cy : hi_y;
  }
  return {lo_x, lo_y, hi_x, hi_y};
}

struct Run {
  std::int32_t begin;
  std::int32_t end;
  std::int32_t size() const { return end - begin; }
};

class Builder {
 public:
  Builder(const std::vector<std::uint32_t>& codes, std::vector<BoxBvh::LeafBox>& boxes,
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
      // The end of this digit's run: codes sorted, same bits above the level.
      std::int32_t lo = begin;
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

  const std::vector<std::uint32_t>& codes_;
  std::vector<BoxBvh::LeafBox>& boxes_;
  std::vector<BoxBvh::Node>& nodes_;
  int max_leaf_;
  int depth_ = 0;
};

}  // namespace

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
  std::vector<std::uint64_t> keys(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Rect& b = boxes[i];
    const std::uint32_t code = spread_bits(quantise(b.min.x + b.max.x, lo_x, scale_x)) |
                               spread_bits(quantise(b.min.y + b.max.y, lo_y, scale_y)) << 1;
    keys[i] = static_cast<std::uint64_t>(code) << 32 | static_cast<std::uint32_t>(i);
  }
  {
    std::vector<std::uint64_t> scratch;
    radix_sort_by_code(keys, scratch, (2 * bits + 7) / 8);
  }
  std::vector<std::uint32_t> codes(count);
  bvh.boxes_.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    codes[k] = static_cast<std::uint32_t>(keys[k] >> 32);
    const auto id = static_cast<std::uint32_t>(keys[k]);
    const Rect& b = boxes[id];
    bvh.boxes_[k] = {{float_below(b.min.x), float_below(b.min.y)},
                     {float_above(b.max.x), float_above(b.max.y)},
                     static_cast<std::int32_t>(id)};
  }
  keys = {};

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
