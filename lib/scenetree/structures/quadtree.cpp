#include <scenetree/structures/quadtree.hpp>

#include <scenetree/core/error.hpp>

namespace scenetree {

Rect quadrant(const Rect& cell, int position) {
  const Vec2 m = cell.center();
  Rect q = cell;
  (position & 1 ? q.min.x : q.max.x) = m.x;
  (position & 2 ? q.min.y : q.max.y) = m.y;
  return q;
}

namespace {

bool reaches_into(const Scene& scene, const std::vector<Rect>& boxes, int object,
                  const Rect& cell) {
  const Rect& b = boxes[object];
  if (b.max.x < cell.min.x || b.min.x > cell.max.x || b.max.y < cell.min.y || b.min.y > cell.max.y)
    return false;
  return overlaps_cell(scene.objects[object].shape, cell);
}

// The lecture's build: stop when H is large or B holds few bodies; else cut B
// at its centre into four, give each quadrant the bodies that reach into it.
int build_node(const Scene& scene, const std::vector<Rect>& boxes, const QuadBuildOptions& options,
               const Rect& cell, std::vector<std::int32_t> objects, int depth,
               std::vector<QuadTree::Node>& nodes, std::vector<std::int32_t>& refs) {
  const int index = static_cast<int>(nodes.size());
  if (index >= options.max_nodes)
    throw InputError("", "",
                     "the quadtree would have more than " + std::to_string(options.max_nodes) +
                         " nodes: lower max_depth or raise max_objects");
  nodes.push_back({});
  nodes[index].cell = cell;
  if (depth >= options.max_depth || static_cast<int>(objects.size()) <= options.max_objects) {
    nodes[index].first = static_cast<std::int32_t>(refs.size());
    nodes[index].count = static_cast<std::int32_t>(objects.size());
    refs.insert(refs.end(), objects.begin(), objects.end());
    return index;
  }
  std::array<std::vector<std::int32_t>, 4> parts;
  for (int position = 0; position < 4; ++position) {
    const Rect q = quadrant(cell, position);
    for (std::int32_t o : objects)
      if (reaches_into(scene, boxes, o, q)) parts[position].push_back(o);
  }
  objects = {};
  for (int position = 0; position < 4; ++position) {
    const int child = build_node(scene, boxes, options, quadrant(cell, position),
                                 std::move(parts[position]), depth + 1, nodes, refs);
    nodes[index].children[position] = child;
  }
  return index;
}

}  // namespace

QuadTree QuadTree::build(const Scene& scene, const QuadBuildOptions& options) {
  QuadTree tree;
  std::vector<Rect> boxes;
  boxes.reserve(scene.objects.size());
  for (const SceneObject& o : scene.objects) boxes.push_back(scenetree::bounds(o.shape));
  std::vector<std::int32_t> objects;
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (reaches_into(scene, boxes, static_cast<int>(i), scene.bounds))
      objects.push_back(static_cast<std::int32_t>(i));
  build_node(scene, boxes, options, scene.bounds, std::move(objects), 0, tree.nodes_,
             tree.object_refs_);
  tree.stack_bound_ = tree.find_stack_bound();
  return tree;
}

QuadTree QuadTree::from_model(const TreeModel& model, const Scene& scene,
                              const std::vector<bool>& leaf_objects_given) {
  if (model.nodes.empty()) throw InputError("", "/root", "the tree has no nodes");
  QuadTree tree;
  tree.nodes_.resize(model.nodes.size());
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
    if (m.children.size() != 4)
      throw InputError("", where, "a quadtree inner node has exactly 4 children [SW, SE, NW, NE]");
    for (int position = 0; position < 4; ++position) {
      const int c = m.children[position];
      if (c <= static_cast<int>(i) || c >= static_cast<int>(model.nodes.size()))
        throw InputError("", where, "children must follow their parent in preorder");
      n.children[position] = c;
      cells[c] = quadrant(n.cell, position);
    }
  }
  tree.stack_bound_ = tree.find_stack_bound();
  return tree;
}

std::size_t QuadTree::find_stack_bound() const {
  return stack_bound(
      nodes_.size(), [&](std::size_t i) { return nodes_[i].is_leaf() ? 0 : 4; },
      [&](std::size_t i, std::size_t k) { return nodes_[i].children[k]; });
}

TreeModel QuadTree::to_model(const Scene& scene) const {
  TreeModel model;
  model.structure = StructureKind::quadtree;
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
    m.children.assign(n.children.begin(), n.children.end());
    for (int c : m.children) {
      model.nodes[c].parent = static_cast<int>(i);
      model.nodes[c].depth = m.depth + 1;
    }
  }
  assign_labels(model, scene);
  return model;
}

PointQueryResult QuadTree::locate(const Scene& scene, Vec2 p) const {
  PointQueryResult result;
  if (!bounds().contains(p)) return result;
  std::vector<int> pending{0};
  std::vector<bool> listed(scene.objects.size(), false);
  while (!pending.empty()) {
    const int index = pending.back();
    pending.pop_back();
    ++result.nodes_visited;
    const Node& n = nodes_[index];
    if (!n.is_leaf()) {
      for (int position = 3; position >= 0; --position)
        if (nodes_[n.children[position]].cell.contains(p)) pending.push_back(n.children[position]);
      continue;
    }
    result.leaves.push_back(index);
    for (std::int32_t k = 0; k < n.count; ++k) {
      const int o = object_refs_[n.first + k];
      if (listed[o]) continue;
      ++result.object_tests;
      if (contains(scene.objects[o].shape, p)) {
        listed[o] = true;
        result.objects.push_back(o);
      }
    }
  }
  std::sort(result.objects.begin(), result.objects.end());
  return result;
}

}  // namespace scenetree
