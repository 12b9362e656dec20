#include "strip.hpp"

#include <algorithm>
#include <string>

#include <scenetree/core/error.hpp>

namespace scenetree::testing {

namespace {

// The registry's entry: the strip's facts, its build and its reading.
StructureEntry strip_entry() {
  StructureEntry e;
  e.facts = {.name = "strip",
             .layout = NodeLayout::axis_cuts,  // read and written as a kD-tree's nodes
             .title = {"Strips", "Pásy"},
             .noun = {"strip tree", "strom pásů"},
             .child_names = {"low", "high"},
             .near_far = true};
  e.build = [](const Scene& scene, const StructureOptions& options) {
    // nx slabs; none given: one per object.
    const int slabs = options.nx > 0 ? options.nx : static_cast<int>(scene.objects.size());
    return Structure(strip_kind(), StripTree::build(scene, std::max(slabs, 1)));
  };
  e.from_model = [](const TreeModel& model, const Scene& scene, const std::vector<bool>& given) {
    return Structure(strip_kind(), StripTree::from_model(model, scene, given));
  };
  return e;
}

}  // namespace

StructureKind strip_kind() {
  static const StructureKind kind = register_structure(strip_entry());
  return kind;
}

StripTree StripTree::build(const Scene& scene, int slabs) {
  StripTree tree;
  const Rect& b = scene.bounds;
  const auto slab_x = [&](int i) { return b.min.x + (b.max.x - b.min.x) * i / slabs; };
  // Slabs [first, last) under one node, halved until one is left.
  const auto add = [&](const auto& self, int first, int last, int depth, int parent) -> int {
    const int id = static_cast<int>(tree.nodes_.size());
    tree.nodes_.push_back({});
    tree.nodes_.back().cell = Rect{{slab_x(first), b.min.y}, {slab_x(last), b.max.y}};
    tree.nodes_.back().depth = depth;
    tree.nodes_.back().parent = parent;
    if (last - first == 1) {
      for (std::size_t o = 0; o < scene.objects.size(); ++o)
        if (overlaps_cell(scene.objects[o].shape, tree.nodes_[id].cell))
          tree.nodes_[id].objects.push_back(static_cast<std::int32_t>(o));
      return id;
    }
    const int middle = (first + last) / 2;
    tree.nodes_[id].at = slab_x(middle);
    const int low = self(self, first, middle, depth + 1, id);
    const int high = self(self, middle, last, depth + 1, id);
    tree.nodes_[id].low = low;
    tree.nodes_[id].high = high;
    return id;
  };
  add(add, 0, slabs, 0, -1);
  return tree;
}

StripTree StripTree::from_model(const TreeModel& model, const Scene& scene,
                                const std::vector<bool>& given) {
  if (model.nodes.empty()) throw InputError("", "/root", "the tree has no nodes");
  StripTree tree;
  tree.nodes_.resize(model.nodes.size());
  tree.nodes_[0].cell = model.bounds;
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {  // preorder: parents first
    const TreeNode& n = model.nodes[i];
    Node& node = tree.nodes_[i];
    node.depth = n.depth;
    node.parent = n.parent;
    const std::string where = "node " + std::to_string(i);
    if (n.is_leaf()) {
      const bool listed = i < given.size() && given[i];
      append_leaf_objects(n, node.cell, scene, listed, where, node.objects);
      continue;
    }
    if (!n.split || n.split->axis != 0 || n.children.size() != 2)
      throw InputError("", where, "a strip node cuts across x into two children");
    if (!(n.split->at > node.cell.min.x && n.split->at < node.cell.max.x))
      throw InputError("", where, "the cut must lie inside the node's cell");
    node.at = n.split->at;
    node.low = n.children[0];
    node.high = n.children[1];
    const int count = static_cast<int>(model.nodes.size());
    if (node.low <= static_cast<int>(i) || node.high <= node.low || node.high >= count)
      throw InputError("", where, "the children must follow their parent in preorder");
    tree.nodes_[static_cast<std::size_t>(node.low)].cell = {node.cell.min,
                                                            {node.at, node.cell.max.y}};
    tree.nodes_[static_cast<std::size_t>(node.high)].cell = {{node.at, node.cell.min.y},
                                                             node.cell.max};
  }
  return tree;
}

TreeModel StripTree::to_model(const Scene& scene) const {
  TreeModel model;
  model.structure = strip_kind();
  model.bounds = nodes_.front().cell;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& node = nodes_[i];
    TreeNode n;
    n.id = static_cast<int>(i);
    n.cell = node.cell;
    n.depth = node.depth;
    n.parent = node.parent;
    if (node.low >= 0) {
      n.split = AxisSplit{0, node.at};
      n.children = {node.low, node.high};
    }
    n.objects.assign(node.objects.begin(), node.objects.end());
    model.nodes.push_back(std::move(n));
  }
  assign_labels(model, scene);
  return model;
}

}  // namespace scenetree::testing
