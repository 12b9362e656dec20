#include <scenetree/core/point_query.hpp>

#include <algorithm>

namespace scenetree {

bool node_holds(const TreeNode& node, Vec2 p) {
  if (node.circle) return volume_contains(*node.circle, p);
  if (node.obb) return volume_contains(*node.obb, p);
  if (node.kdop) return volume_contains(*node.kdop, p);
  if (!node.cell.contains(p)) return false;
  if (node.region.size() < 3) return true;
  // A convex region, counter-clockwise: p is on the left of (or on) every edge.
  for (std::size_t i = 0; i < node.region.size(); ++i) {
    const Vec2 a = node.region[i];
    const Vec2 b = node.region[(i + 1) % node.region.size()];
    const Vec2 edge = b - a;
    const double scale = std::max(1.0, length(edge) * length(p - a));
    if (cross(edge, p - a) < -1e-12 * scale) return false;
  }
  return true;
}

TreePointQuery locate_point(const TreeModel& tree, const Scene& scene, Vec2 p) {
  TreePointQuery result;
  if (tree.nodes.empty()) return result;
  std::vector<char> tested(scene.objects.size(), 0);
  std::vector<int> pending{0};  // depth first: the next node on top
  while (!pending.empty()) {
    const int id = pending.back();
    pending.pop_back();
    if (id < 0 || id >= static_cast<int>(tree.nodes.size())) continue;
    const TreeNode& node = tree.nodes[static_cast<std::size_t>(id)];
    result.nodes_tested.push_back(id);
    if (!node_holds(node, p)) continue;
    result.nodes_entered.push_back(id);
    if (node.body >= 0 && node.body < static_cast<int>(scene.objects.size())) {
      // A body root of a circle or OBB hierarchy: its hierarchy covers the
      // body's edges, not its inside, so the body itself is tested here.
      result.leaves.push_back(id);
      if (!tested[node.body]) {
        tested[node.body] = 1;
        ++result.object_tests;
        if (contains(scene.objects[node.body].shape, p)) result.objects.push_back(node.body);
      }
      continue;
    }
    if (node.is_leaf()) {
      result.leaves.push_back(id);
      for (const int o : node.objects) {
        if (o < 0 || o >= static_cast<int>(scene.objects.size()) || tested[o]) continue;
        tested[o] = 1;
        ++result.object_tests;
        if (contains(scene.objects[o].shape, p)) result.objects.push_back(o);
      }
      continue;
    }
    for (auto child = node.children.rbegin(); child != node.children.rend(); ++child)
      pending.push_back(*child);
  }
  std::sort(result.objects.begin(), result.objects.end());
  return result;
}

}  // namespace scenetree
