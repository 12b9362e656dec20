#include <scenetree/core/tree_model.hpp>

#include <algorithm>

#include <scenetree/core/error.hpp>

namespace scenetree {

namespace {

// Over the pairs of a node's children (a BVH node has a few).
double children_overlap(const TreeModel& tree, const TreeNode& node) {
  double sum = 0;
  const auto& kids = node.children;
  for (std::size_t i = 0; i < kids.size(); ++i)
    for (std::size_t j = i + 1; j < kids.size(); ++j)
      sum += intersection_area(tree.nodes.at(static_cast<std::size_t>(kids[i])).cell,
                               tree.nodes.at(static_cast<std::size_t>(kids[j])).cell);
  return sum;
}

}  // namespace

TreeStats compute_stats(const TreeModel& tree, int object_count) {
  TreeStats stats;
  std::vector<int> leaves_holding(std::max(object_count, 0), 0);
  const bool boxes = structure_facts(tree.structure).layout == NodeLayout::boxes;  // may overlap
  for (const TreeNode& node : tree.nodes) {
    ++stats.nodes;
    stats.depth = std::max(stats.depth, node.depth);
    // A circle or oriented-box hierarchy counts the area of its volumes.
    stats.total_area += node.circle ? volume_area(*node.circle)
                        : node.obb  ? node.obb->area()
                        : node.kdop ? node.kdop->area()
                                    : node.cell.area();
    if (!node.is_leaf()) {
      ++stats.inner;
      if (boxes) stats.sibling_overlap += children_overlap(tree, node);
      continue;
    }
    ++stats.leaves;
    if (node.objects.empty()) ++stats.empty_leaves;
    stats.references += static_cast<int>(node.objects.size());
    for (int o : node.objects)
      if (o >= 0 && o < object_count) ++leaves_holding[o];
  }
  stats.cut_objects = static_cast<int>(
      std::count_if(leaves_holding.begin(), leaves_holding.end(), [](int n) { return n > 1; }));
  return stats;
}

void assign_labels(TreeModel& tree, const Scene& scene) {
  // A body of a circle or oriented-box hierarchy has many leaves: they are
  // told apart by a number after the body's id (A1, A2, ...).
  const bool numbered = structure_facts(tree.structure).layout == NodeLayout::body_volumes;
  std::vector<int> leaves_of(scene.objects.size(), 0);
  if (numbered) {
    for (const TreeNode& node : tree.nodes)
      if (node.is_leaf() && node.objects.size() == 1 && node.objects[0] >= 0 &&
          node.objects[0] < static_cast<int>(scene.objects.size()))
        ++leaves_of[static_cast<std::size_t>(node.objects[0])];
  }
  std::vector<int> next_leaf(scene.objects.size(), 1);
  int next_inner = 1;
  for (TreeNode& node : tree.nodes) {  // nodes are in preorder
    if (!node.is_leaf()) {
      node.label = std::to_string(next_inner++);
      continue;
    }
    if (node.objects.empty()) {
      node.label = kEmptyLeafLabel;
      continue;
    }
    if (numbered && node.objects.size() == 1 && node.objects[0] >= 0 &&
        node.objects[0] < static_cast<int>(scene.objects.size()) &&
        leaves_of[static_cast<std::size_t>(node.objects[0])] > 1) {
      const auto o = static_cast<std::size_t>(node.objects[0]);
      node.label = scene.objects[o].id + std::to_string(next_leaf[o]++);
      continue;
    }
    std::string label;
    for (int o : node.objects) {
      if (!label.empty()) label += ",";
      label += (o >= 0 && o < static_cast<int>(scene.objects.size())) ? scene.objects[o].id : "?";
    }
    node.label = label;
  }
}

void append_leaf_objects(const TreeNode& leaf, const Rect& cell, const Scene& scene, bool listed,
                         const std::string& where, std::vector<std::int32_t>& out) {
  if (!listed) {
    for (std::size_t o = 0; o < scene.objects.size(); ++o)
      if (overlaps_cell(scene.objects[o].shape, cell)) out.push_back(static_cast<std::int32_t>(o));
    return;
  }
  for (int o : leaf.objects) {
    if (o < 0 || o >= static_cast<int>(scene.objects.size()))
      throw InputError("", where, "leaf refers to an object that is not in the scene");
    out.push_back(o);
  }
}

}  // namespace scenetree
