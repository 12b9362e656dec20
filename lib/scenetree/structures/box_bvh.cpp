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

struct Bounds {
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};

  void add(const Rect& r) {
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], r.lo(a));
      hi[a] = std::max(hi[a], r.hi(a));
    }
  }
  void add(const Bounds& b) {
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], b.lo[a]);
      hi[a] = std::max(hi[a], b.hi[a]);
    }
  }
  void add_point(double x, double y) {
    lo[0] = std::min(lo[0], x);
    hi[0] = std::max(hi[0], x);
    lo[1] = std::min(lo[1], y);
    hi[1] = std::max(hi[1], y);
  }
  bool empty() const { return lo[0] > hi[0]; }
  // The 2D surface area: half the perimeter (the factor 2 cancels in the SAH).
  double half_perimeter() const { return empty() ? 0 : (hi[0] - lo[0]) + (hi[1] - lo[1]); }
};

struct Range {
  std::int32_t node;
  std::int32_t begin;
  std::int32_t end;
  int depth;
};

constexpr int kMaxBins = 64;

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

  // Twice the centres (the sum of min and max: no division needed to bin).
  std::vector<std::array<double, 2>> centre(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i)
    centre[i] = {boxes[i].min.x + boxes[i].max.x, boxes[i].min.y + boxes[i].max.y};
  std::vector<std::int32_t> order(boxes.size());
  std::iota(order.begin(), order.end(), 0);

  bvh.nodes_.reserve(2 * static_cast<std::size_t>((count + max_leaf - 1) / max_leaf * 2));
  bvh.nodes_.push_back({});
  std::vector<Range> work{{0, 0, count, 0}};
  struct Bin {
    Bounds bounds;
    std::int32_t count = 0;
  };
  std::array<Bin, kMaxBins> bin;
  std::array<double, kMaxBins> right_cost;
  while (!work.empty()) {
    const Range range = work.back();
    work.pop_back();
    bvh.depth_ = std::max(bvh.depth_, range.depth);
    Bounds box;
    Bounds centres;
    for (std::int32_t i = range.begin; i < range.end; ++i) {
      box.add(boxes[order[i]]);
      centres.add_point(centre[order[i]][0], centre[order[i]][1]);
    }
    Node& node = bvh.nodes_[range.node];
    for (int a = 0; a < 2; ++a) {
      node.lo[a] = float_below(box.lo[a]);
      node.hi[a] = float_above(box.hi[a]);
    }
    const std::int32_t n = range.end - range.begin;
    const auto make_leaf = [&] {
      Node& leaf = bvh.nodes_[range.node];
      leaf.first = range.begin;
      leaf.count = n;
    };
    if (n <= max_leaf && n <= 1) {
      make_leaf();
      continue;
    }

    // The best binned split over both axes, by C_trav + C_box * (P_l n_l + P_r n_r) / P.
    double best_cost = std::numeric_limits<double>::infinity();
    int best_axis = -1;
    int best_bin = 0;
    for (int axis = 0; axis < 2; ++axis) {
      const double extent = centres.hi[axis] - centres.lo[axis];
      if (!(extent > 0)) continue;
      const double scale = bins / extent;
      for (int b = 0; b < bins; ++b) bin[b] = {};
      for (std::int32_t i = range.begin; i < range.end; ++i) {
        const int b = std::min(
            bins - 1, static_cast<int>((centre[order[i]][axis] - centres.lo[axis]) * scale));
        bin[b].bounds.add(boxes[order[i]]);
        ++bin[b].count;
      }
      Bounds right;
      std::int32_t right_count = 0;
      for (int b = bins - 1; b > 0; --b) {
        right.add(bin[b].bounds);
        right_count += bin[b].count;
        right_cost[b] = right.half_perimeter() * right_count;
      }
      Bounds left;
      std::int32_t left_count = 0;
      for (int b = 0; b < bins - 1; ++b) {
        left.add(bin[b].bounds);
        left_count += bin[b].count;
        if (left_count == 0 || left_count == n) continue;
        const double cost = left.half_perimeter() * left_count + right_cost[b + 1];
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
        options.box_cost * (parent > 0 ? best_cost / parent : static_cast<double>(n));
    const double leaf_cost = options.box_cost * n;
    if (n <= max_leaf && leaf_cost <= split_cost) {
      make_leaf();
      continue;
    }

    std::int32_t middle;
    if (best_axis < 0) {
      // Every centre in one point: halves by count (the order is arbitrary).
      middle = range.begin + n / 2;
    } else {
      const double extent = centres.hi[best_axis] - centres.lo[best_axis];
      const double scale = bins / extent;
      const double lo = centres.lo[best_axis];
      const auto goes_left = [&](std::int32_t i) {
        return std::min(bins - 1, static_cast<int>((centre[i][best_axis] - lo) * scale)) <=
               best_bin;
      };
      middle = static_cast<std::int32_t>(
          std::partition(order.begin() + range.begin, order.begin() + range.end, goes_left) -
          order.begin());
      if (middle == range.begin || middle == range.end) middle = range.begin + n / 2;
    }
    const auto left_child = static_cast<std::int32_t>(bvh.nodes_.size());
    bvh.nodes_[range.node].first = left_child;
    bvh.nodes_[range.node].count = 0;
    bvh.nodes_.push_back({});
    bvh.nodes_.push_back({});
    // Right first on the work stack, so the left subtree is laid out next.
    work.push_back({left_child + 1, middle, range.end, range.depth + 1});
    work.push_back({left_child, range.begin, middle, range.depth + 1});
  }

  bvh.boxes_.resize(boxes.size());
  bvh.ids_.resize(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    bvh.boxes_[k] = boxes[order[k]];
    bvh.ids_[k] = order[k];
  }
  bvh.nodes_.shrink_to_fit();
  return bvh;
}

}  // namespace scenetree
