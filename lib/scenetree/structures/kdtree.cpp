#include <scenetree/structures/kdtree.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <scenetree/core/error.hpp>

namespace scenetree {
namespace {

struct Cut {
  int axis = 0;
  double at = 0;
};

// Builds by the lecture's algorithm: (1) stop when H is large or B holds few
// bodies; (2) split B; (3) give each part the bodies that reach into it and
// build it at H + 1; (4) B keeps no references of its own.
class Builder {
 public:
  Builder(const Scene& scene, const KdBuildOptions& options, std::vector<KdTree::Node>& nodes,
          std::vector<std::int32_t>& refs)
      : scene_(scene), options_(options), nodes_(nodes), refs_(refs) {
    boxes_.reserve(scene.objects.size());
    for (const SceneObject& o : scene.objects) boxes_.push_back(bounds(o.shape));
  }

  int build(const Rect& cell, std::vector<std::int32_t> objects, int depth) {
    const int index = static_cast<int>(nodes_.size());
    // Overlapping bodies split forever: 2^max_depth leaves would not fit anywhere.
    if (index >= options_.max_nodes)
      throw InputError("", "",
                       "the kD-tree would have more than " + std::to_string(options_.max_nodes) +
                           " nodes: lower max_depth or raise max_objects");
    nodes_.push_back({});
    nodes_[index].cell = cell;

    std::optional<Cut> cut;
    if (depth<options_.max_depth&& static_cast<int>(objects.size())> options_.max_objects)
      cut = choose_cut(cell, objects, depth);
    if (!cut) {
      nodes_[index].first = static_cast<std::int32_t>(refs_.size());
      nodes_[index].count = static_cast<std::int32_t>(objects.size());
      refs_.insert(refs_.end(), objects.begin(), objects.end());
      return index;
    }

    const Rect low_cell = cell.half(cut->axis, cut->at, false);
    const Rect high_cell = cell.half(cut->axis, cut->at, true);
    std::vector<std::int32_t> low;
    std::vector<std::int32_t> high;
    for (std::int32_t o : objects) {
      if (reaches_into(o, low_cell)) low.push_back(o);
      if (reaches_into(o, high_cell)) high.push_back(o);
    }
    const std::size_t objects_count = objects.size();
    objects.clear();
    objects.shrink_to_fit();

    // A median cut through bodies that all reach both sides separates nothing:
    // deeper cuts would copy them into every leaf (SAH stops on cost, and
    // midpoint follows the lecture's rule as it stands).
    if (options_.split == KdSplitRule::median && low.size() == objects_count &&
        high.size() == objects_count) {
      nodes_[index].first = static_cast<std::int32_t>(refs_.size());
      nodes_[index].count = static_cast<std::int32_t>(low.size());
      refs_.insert(refs_.end(), low.begin(), low.end());
      return index;
    }
    nodes_[index].axis = cut->axis;
    nodes_[index].at = cut->at;
    const int low_index = build(low_cell, std::move(low), depth + 1);
    const int high_index = build(high_cell, std::move(high), depth + 1);
    nodes_[index].low = low_index;
    nodes_[index].high = high_index;
    return index;
  }

  bool reaches_into(int object, const Rect& cell) const {
    const Rect& b = boxes_[object];
    // Cheap box reject before the exact shape test.
    if (b.max.x < cell.min.x || b.min.x > cell.max.x || b.max.y < cell.min.y ||
        b.min.y > cell.max.y)
      return false;
    return overlaps_cell(scene_.objects[object].shape, cell);
  }

 private:
  std::optional<Cut> choose_cut(const Rect& cell, std::vector<std::int32_t>& objects, int depth) {
    const int axis = depth % 2;  // the orientation alternates: x at the root
    switch (options_.split) {
      case KdSplitRule::midpoint:
        return Cut{axis, (cell.lo(axis) + cell.hi(axis)) / 2};
      case KdSplitRule::median: {
        // The centres of the bodies' boxes clipped to the cell: a body reaching
        // in from outside counts where it lies in this cell.
        std::vector<double> centres;
        centres.reserve(objects.size());
        for (std::int32_t o : objects) {
          const double lo = std::max(boxes_[o].lo(axis), cell.lo(axis));
          const double hi = std::min(boxes_[o].hi(axis), cell.hi(axis));
          centres.push_back((lo + hi) / 2);
        }
        auto mid = centres.begin() + static_cast<std::ptrdiff_t>(centres.size() / 2);
        std::nth_element(centres.begin(), mid, centres.end());
        // A cut on the cell's own edge separates nothing: cut at the middle.
        const double at = *mid > cell.lo(axis) && *mid < cell.hi(axis)
                              ? *mid
                              : (cell.lo(axis) + cell.hi(axis)) / 2;
        return Cut{axis, at};
      }
      case KdSplitRule::sah:
        return choose_sah_cut(cell, objects);
    }
    return std::nullopt;
  }

  // Binned SAH in 2D: the probability of hitting a cell is proportional to
  // its perimeter. cost = C_trav + C_obj * (N_L * per(L) + N_R * per(R)) / per(B);
  // a leaf costs C_obj * N. Returns nullopt when no cut is cheaper than a leaf.
  std::optional<Cut> choose_sah_cut(const Rect& cell, const std::vector<std::int32_t>& objects) {
    const int bins = std::max(2, options_.sah_bins);
    const double cell_perimeter = cell.perimeter();
    if (cell_perimeter <= 0) return std::nullopt;
    const double n = static_cast<double>(objects.size());
    double best_cost = options_.sah_object_cost * n;
    std::optional<Cut> best;
    std::vector<int> min_count(bins + 1);
    std::vector<int> max_count(bins + 1);
    for (int axis = 0; axis < 2; ++axis) {
      const double lo = cell.lo(axis);
      const double extent = cell.hi(axis) - lo;
      if (extent <= 0) continue;
      const double scale = bins / extent;
      std::fill(min_count.begin(), min_count.end(), 0);
      std::fill(max_count.begin(), max_count.end(), 0);
      for (std::int32_t o : objects) {
        // A body is on the low side of cut k when its min < cut, on the high
        // side when its max > cut (boxes clipped to the cell).
        const double bmin = std::max(boxes_[o].lo(axis), lo);
        const double bmax = std::min(boxes_[o].hi(axis), lo + extent);
        const int kmin = std::clamp(static_cast<int>((bmin - lo) * scale) + 1, 1, bins);
        const int kmax =
            std::clamp(static_cast<int>(std::ceil((bmax - lo) * scale)) - 1, 0, bins - 1);
        ++min_count[kmin];  // low side for every cut k >= kmin
        ++max_count[kmax];  // high side for every cut k <= kmax
      }
      // Prefix sums: n_low[k] = bodies with kmin <= k, n_high[k] = kmax >= k.
      std::vector<int> n_low(bins + 1, 0);
      std::vector<int> n_high(bins + 1, 0);
      for (int k = 1; k <= bins; ++k) n_low[k] = n_low[k - 1] + min_count[k];
      for (int k = bins - 1; k >= 0; --k) n_high[k] = n_high[k + 1] + max_count[k];
      const double other = cell.hi(1 - axis) - cell.lo(1 - axis);
      for (int k = 1; k < bins; ++k) {
        const double at = lo + k * extent / bins;
        const double low_perimeter = 2 * ((at - lo) + other);
        const double high_perimeter = 2 * ((lo + extent - at) + other);
        const double cost = options_.sah_traversal_cost +
                            options_.sah_object_cost *
                                (n_low[k] * low_perimeter + n_high[k] * high_perimeter) /
                                cell_perimeter;
        if (cost < best_cost) {
          best_cost = cost;
          best = Cut{axis, at};
        }
      }
    }
    return best;
  }

  const Scene& scene_;
  const KdBuildOptions& options_;
  std::vector<KdTree::Node>& nodes_;
  std::vector<std::int32_t>& refs_;
  std::vector<Rect> boxes_;
};

}  // namespace

KdTree KdTree::build(const Scene& scene, const KdBuildOptions& options) {
  KdTree tree;
  Builder builder(scene, options, tree.nodes_, tree.object_refs_);
  std::vector<std::int32_t> objects;
  objects.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (builder.reaches_into(static_cast<int>(i), scene.bounds))
      objects.push_back(static_cast<std::int32_t>(i));
  builder.build(scene.bounds, std::move(objects), 0);
  tree.stack_bound_ = tree.find_stack_bound();
  return tree;
}

KdTree KdTree::from_model(const TreeModel& model, const Scene& scene,
                          const std::vector<bool>& leaf_objects_given) {
  if (model.nodes.empty()) throw InputError("", "/root", "the tree has no nodes");
  KdTree tree;
  tree.nodes_.resize(model.nodes.size());
  // Cells follow from the bounds and the cuts; the model's own are not trusted.
  std::vector<Rect> cells(model.nodes.size());
  cells[0] = model.bounds;
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    const TreeNode& m = model.nodes[i];
    Node& n = tree.nodes_[i];
    n.cell = cells[i];
    const std::string where = "node " + std::to_string(i);
    if (m.is_leaf()) {
      n.first = static_cast<std::int32_t>(tree.object_refs_.size());
      const bool given = i < leaf_objects_given.size() ? leaf_objects_given[i] : true;
      append_leaf_objects(m, n.cell, scene, given, where, tree.object_refs_);
      n.count = static_cast<std::int32_t>(tree.object_refs_.size()) - n.first;
      continue;
    }
    if (!m.split || m.children.size() != 2)
      throw InputError("", where, "a kD-tree inner node needs a split and two children");
    const int axis = m.split->axis;
    const double at = m.split->at;
    if (axis != 0 && axis != 1) throw InputError("", where, "split axis must be x or y");
    if (at < n.cell.lo(axis) || at > n.cell.hi(axis))
      throw InputError("", where, "the cut lies outside the node's cell");
    for (int c : m.children)
      if (c <= static_cast<int>(i) || c >= static_cast<int>(model.nodes.size()))
        throw InputError("", where, "children must follow their parent in preorder");
    n.axis = axis;
    n.at = at;
    n.low = m.children[0];
    n.high = m.children[1];
    cells[n.low] = n.cell.half(axis, at, false);
    cells[n.high] = n.cell.half(axis, at, true);
  }
  tree.stack_bound_ = tree.find_stack_bound();
  return tree;
}

std::size_t KdTree::find_stack_bound() const {
  return stack_bound(
      nodes_.size(), [&](std::size_t i) { return nodes_[i].is_leaf() ? 0 : 2; },
      [&](std::size_t i, std::size_t k) { return k == 0 ? nodes_[i].low : nodes_[i].high; });
}

TreeModel KdTree::to_model(const Scene& scene) const {
  TreeModel model;
  model.structure = StructureKind::kdtree;
  model.bounds = bounds();
  model.nodes.resize(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    TreeNode& m = model.nodes[i];
    m.id = static_cast<int>(i);
    m.cell = n.cell;
    if (n.is_leaf()) {
      m.objects.assign(object_refs_.begin() + n.first, object_refs_.begin() + n.first + n.count);
      continue;
    }
    m.split = AxisSplit{n.axis, n.at};
    m.children = {n.low, n.high};
    for (int c : m.children) {
      model.nodes[c].parent = static_cast<int>(i);
      model.nodes[c].depth = m.depth + 1;  // parents precede children in preorder
    }
  }
  assign_labels(model, scene);
  return model;
}

std::string to_string(KdSplitRule rule) {
  switch (rule) {
    case KdSplitRule::midpoint:
      return "midpoint";
    case KdSplitRule::median:
      return "median";
    case KdSplitRule::sah:
      return "sah";
  }
  return "midpoint";
}

bool parse_split_rule(const std::string& text, KdSplitRule& rule) {
  if (text == "midpoint")
    rule = KdSplitRule::midpoint;
  else if (text == "median")
    rule = KdSplitRule::median;
  else if (text == "sah")
    rule = KdSplitRule::sah;
  else
    return false;
  return true;
}

}  // namespace scenetree
