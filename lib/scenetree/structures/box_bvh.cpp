#include <scenetree/structures/box_bvh.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace scenetree {
namespace {

// Rounded outwards: the float bounds hold the double ones exactly.
float float_below(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float float_above(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// Bounds in float, rounded outwards: the union of boxes rounded outwards is
// the union rounded outwards, so the nodes' boxes come out the same as from
// doubles, and the build moves half the bytes.
struct Bounds {
  float lo[2] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity()};
  float hi[2] = {-std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};

  void add(const float box_lo[2], const float box_hi[2]) {
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], box_lo[a]);
      hi[a] = std::max(hi[a], box_hi[a]);
    }
  }
  void add(const Bounds& b) { add(b.lo, b.hi); }
  void add_point(const float p[2]) { add(p, p); }
  bool empty() const { return lo[0] > hi[0]; }
  // The 2D surface area: half the perimeter (the factor 2 cancels in the SAH).
  double half_perimeter() const {
    return empty() ? 0
                   : (static_cast<double>(hi[0]) - lo[0]) + (static_cast<double>(hi[1]) - lo[1]);
  }
};

struct Range {
  std::int32_t node;
  std::int32_t begin;
  std::int32_t end;
  int depth;
};

constexpr int kMaxBins = 64;
constexpr std::int32_t kSample = 128;  // boxes binned per node at most, about

}  // namespace

BoxBvh::NodeTest::NodeTest(const Ray& ray) {
  for (int axis = 0; axis < 2; ++axis) {
    const double d = ray.direction[axis];
    origin_[axis] = ray.origin[axis];
    negative_[axis] = std::signbit(d);
    inverse_[axis] = d == 0 ? 0 : 1 / d;
    blocked_[axis] = d == 0;
    free_[axis] = d == 0 || !std::isfinite(inverse_[axis]);
    if (free_[axis]) inverse_[axis] = 0;
  }
}

BoxBvh BoxBvh::build(std::span<const Rect> boxes, const BoxBvhBuildOptions& options) {
  BoxBvh bvh;
  const auto count = static_cast<std::int32_t>(boxes.size());
  if (count == 0) return bvh;
  const int bins = std::clamp(options.bins, 2, kMaxBins);
  const int max_leaf = std::max(1, options.max_leaf_boxes);

  // The boxes (in float, rounded outwards) with their centres, moved by the
  // partitions, so that every pass reads one run of memory.
  struct Item {
    float lo[2];
    float hi[2];
    float centre[2];
    std::int32_t id;
  };
  std::vector<Item> items(boxes.size());
  Bounds all;
  Bounds all_centres;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Rect& b = boxes[i];
    Item& item = items[i];
    item.lo[0] = float_below(b.min.x);
    item.lo[1] = float_below(b.min.y);
    item.hi[0] = float_above(b.max.x);
    item.hi[1] = float_above(b.max.y);
    for (int a = 0; a < 2; ++a) item.centre[a] = 0.5f * (item.lo[a] + item.hi[a]);
    item.id = static_cast<std::int32_t>(i);
    all.add(item.lo, item.hi);
    all_centres.add_point(item.centre);
  }

  bvh.nodes_.reserve(2 * boxes.size() / static_cast<std::size_t>(max_leaf) + 1);
  bvh.nodes_.push_back({});
  struct Work {
    Range range;
    Bounds box;
    Bounds centres;
  };
  std::vector<Work> work{{{0, 0, count, 0}, all, all_centres}};
  struct Bin {
    Bounds bounds;
    std::int32_t count = 0;
  };
  std::array<std::array<Bin, kMaxBins>, 2> bin;
  std::array<Bounds, kMaxBins> right_bounds;
  std::array<std::int32_t, kMaxBins> right_count;
  while (!work.empty()) {
    const Range range = work.back().range;
    const Bounds box = work.back().box;
    const Bounds centres = work.back().centres;
    work.pop_back();
    bvh.depth_ = std::max(bvh.depth_, range.depth);
    Node& node = bvh.nodes_[range.node];
    for (int a = 0; a < 2; ++a) {
      node.lo[a] = box.lo[a];
      node.hi[a] = box.hi[a];
    }
    const std::int32_t n = range.end - range.begin;
    const auto make_leaf = [&] {
      Node& leaf = bvh.nodes_[range.node];
      leaf.first = range.begin;
      leaf.count = n;
    };
    if (n <= 1) {
      make_leaf();
      continue;
    }
    // Binned along the longer extent of the centres only: half the work of
    // binning both, for trees whose SAH cost is within a few per cent.
    // A large node bins a sample of its boxes (every stride-th): the split
    // it picks is as good within the bins' resolution, at a fraction of the
    // cost; the partition below then reads every box once.
    const std::int32_t stride = n > 2 * kSample ? n / kSample : 1;
    std::int32_t sampled = 0;
    double scale[2] = {0, 0};
    {
      const double extent[2] = {static_cast<double>(centres.hi[0]) - centres.lo[0],
                                static_cast<double>(centres.hi[1]) - centres.lo[1]};
      const int a = extent[1] > extent[0] ? 1 : 0;
      if (extent[a] > 0) scale[a] = bins / extent[a];
      for (int b = 0; b < bins; ++b) bin[a][b] = {};
      if (scale[a] > 0) {
        for (std::int32_t i = range.begin; i < range.end; i += stride) {
          ++sampled;
          const Item& item = items[i];
          const int b = std::min(
              bins - 1,
              static_cast<int>((static_cast<double>(item.centre[a]) - centres.lo[a]) * scale[a]));
          bin[a][b].bounds.add(item.lo, item.hi);
          ++bin[a][b].count;
        }
      }
    }
    // The best split by C_trav + C_box * (P_l n_l + P_r n_r) / P.
    double best_cost = std::numeric_limits<double>::infinity();
    int best_axis = -1;
    int best_bin = 0;
    for (int axis = 0; axis < 2; ++axis) {
      if (scale[axis] == 0) continue;
      Bounds right;
      std::int32_t right_n = 0;
      for (int b = bins - 1; b > 0; --b) {
        right.add(bin[axis][b].bounds);
        right_n += bin[axis][b].count;
        right_bounds[b] = right;
        right_count[b] = right_n;
      }
      Bounds left;
      std::int32_t left_n = 0;
      for (int b = 0; b < bins - 1; ++b) {
        left.add(bin[axis][b].bounds);
        left_n += bin[axis][b].count;
        if (left_n == 0 || left_n == sampled) continue;
        const double cost = left.half_perimeter() * left_n +
                            right_bounds[b + 1].half_perimeter() * right_count[b + 1];
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = axis;
          best_bin = b;
        }
      }
    }
    const double parent = box.half_perimeter();
    const double split_cost =
        options.traversal_cost +
        options.box_cost * (parent > 0 ? best_cost * stride / parent : static_cast<double>(n));
    const double leaf_cost = options.box_cost * n;
    if (n <= max_leaf && leaf_cost <= split_cost) {
      make_leaf();
      continue;
    }

    std::int32_t middle = range.begin + n / 2;
    Bounds left_box, right_box, left_centres, right_centres;
    if (best_axis >= 0) {
      const double s = scale[best_axis];
      const double lo = centres.lo[best_axis];
      const auto goes_left = [&](const Item& item) {
        return std::min(bins - 1,
                        static_cast<int>((static_cast<double>(item.centre[best_axis]) - lo) * s)) <=
               best_bin;
      };
      // One pass: the partition and both sides' bounds.
      std::int32_t i = range.begin;
      std::int32_t j = range.end - 1;
      while (i <= j) {
        if (goes_left(items[i])) {
          left_box.add(items[i].lo, items[i].hi);
          left_centres.add_point(items[i].centre);
          ++i;
        } else {
          std::swap(items[i], items[j]);
          right_box.add(items[j].lo, items[j].hi);
          right_centres.add_point(items[j].centre);
          --j;
        }
      }
      middle = i;
    }
    if (best_axis < 0 || middle == range.begin || middle == range.end) {
      // Every centre in one point: halves by count, in any order.
      middle = range.begin + n / 2;
      left_box = right_box = left_centres = right_centres = {};
      for (std::int32_t i = range.begin; i < range.end; ++i) {
        (i < middle ? left_box : right_box).add(items[i].lo, items[i].hi);
        (i < middle ? left_centres : right_centres).add_point(items[i].centre);
      }
    }
    const auto left_child = static_cast<std::int32_t>(bvh.nodes_.size());
    bvh.nodes_[range.node].first = left_child;
    bvh.nodes_[range.node].count = 0;
    bvh.nodes_.push_back({});
    bvh.nodes_.push_back({});
    // Right first on the work stack, so the left subtree is laid out next.
    work.push_back(
        {{left_child + 1, middle, range.end, range.depth + 1}, right_box, right_centres});
    work.push_back({{left_child, range.begin, middle, range.depth + 1}, left_box, left_centres});
  }

  bvh.boxes_.resize(boxes.size());
  bvh.ids_.resize(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const Item& item = items[k];
    bvh.boxes_[k] = {{item.lo[0], item.lo[1]}, {item.hi[0], item.hi[1]}};
    bvh.ids_[k] = items[k].id;
  }
  bvh.nodes_.shrink_to_fit();
  return bvh;
}

}  // namespace scenetree
