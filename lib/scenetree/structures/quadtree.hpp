// The quadtree (the lecture's octree in 2D): every inner node splits its cell
// at the centre into four, children [SW, SE, NW, NE]. Built by the lecture's
// algorithm (depth H, cell B); ray traversal with a stack, front to back;
// point location.
//
//   QuadTree tree = QuadTree::build(scene, {.max_depth = 3, .max_objects = 1});
//   TraversalResult r = tree.traverse(scene, ray);
//   PointQueryResult p = tree.locate(scene, {4, 2});
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <scenetree/core/query.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/structures/leaf_visit.hpp>
#include <scenetree/structures/traversal_stack.hpp>

namespace scenetree {

struct QuadBuildOptions {
  int max_depth = 6;          ///< H: a node at this depth is a leaf (root = 0)
  int max_objects = 1;        ///< a cell with at most this many bodies is a leaf
  int max_nodes = 1'000'000;  ///< a build that would make more throws InputError
};

/// The leaves whose closed cells hold a point, and the objects that contain it.
struct PointQueryResult {
  std::vector<int> leaves;   ///< node ids (several when the point is on a cell boundary)
  std::vector<int> objects;  ///< indices into Scene::objects, ascending
  int nodes_visited = 0;
  int object_tests = 0;
};

/// The quadrant of `cell` at `position` (0 SW, 1 SE, 2 NW, 3 NE).
Rect quadrant(const Rect& cell, int position);

/// Front-to-back order of children: by entry, then exit, then position.
inline bool enters_before(const ChildCrossing& a, const ChildCrossing& b) {
  if (a.interval.t_enter != b.interval.t_enter) return a.interval.t_enter < b.interval.t_enter;
  if (a.interval.t_exit != b.interval.t_exit) return a.interval.t_exit < b.interval.t_exit;
  return a.position < b.position;
}

class QuadTree {
 public:
  struct Node {
    Rect cell;
    std::array<std::int32_t, 4> children{-1, -1, -1, -1};  ///< [SW, SE, NW, NE]; -1 in a leaf
    std::int32_t first = 0;                                ///< leaf: first index into object_refs()
    std::int32_t count = 0;                                ///< leaf: number of objects

    bool is_leaf() const { return children[0] < 0; }
  };

  static QuadTree build(const Scene& scene, const QuadBuildOptions& options = {});
  /// Takes an explicit tree; leaves without listed objects get them by the
  /// overlap rule. Throws InputError when it is not a quadtree.
  static QuadTree from_model(const TreeModel& model, const Scene& scene,
                             const std::vector<bool>& leaf_objects_given = {});
  TreeModel to_model(const Scene& scene) const;

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<std::int32_t>& object_refs() const { return object_refs_; }
  const Rect& bounds() const { return nodes_.front().cell; }

  template <class Tracer = NullTracer>
  TraversalResult traverse(const Scene& scene, const Ray& ray, const TraversalOptions& options,
                           Tracer& tracer) const;
  TraversalResult traverse(const Scene& scene, const Ray& ray,
                           const TraversalOptions& options = {}) const {
    NullTracer tracer;
    return traverse(scene, ray, options, tracer);
  }

  /// Point location: descends into every child whose closed cell holds p.
  PointQueryResult locate(const Scene& scene, Vec2 p) const;

 private:
  /// 3 * depth 64 (the deepest exercise) + 1: a node pushes at most its four
  /// children, three of which wait while the first one's subtree is walked.
  static constexpr std::size_t kStackCapacity = 193;
  std::size_t find_stack_bound() const;

  std::vector<Node> nodes_;  ///< preorder, root = 0
  std::vector<std::int32_t> object_refs_;
  std::size_t stack_bound_ = 1;  ///< the most entries traverse() can hold
};

template <class Tracer>
TraversalResult QuadTree::traverse(const Scene& scene, const Ray& ray,
                                   const TraversalOptions& options, Tracer& tracer) const {
  TraversalResult result;
  TraversalStats& stats = result.stats;
  LeafVisitor leaves(scene, ray, options);

  BoundedStack<StackEntry, kStackCapacity> stack(stack_bound_);
  if (auto root = clip_ray(ray, nodes_.front().cell)) stack.push({0, *root});
  if constexpr (Tracer::enabled) tracer.start(stack.view());

  while (!stack.empty()) {
    const StackEntry entry = stack.pop();
    const Node& u = nodes_[entry.node];
    if (u.is_leaf()) {
      const std::span<const std::int32_t> objects(object_refs_.data() + u.first, u.count);
      if (leaves.visit(entry.node, entry.interval, objects, stack.view(), stats, tracer)) {
        result.hit = leaves.best();
        break;
      }
      continue;
    }
    ++stats.inner_visited;
    // The children the ray meets inside this node's part of the ray, each
    // clipped to its closed cell (so a ray through the centre or along a
    // midline meets every child it touches), in the order it enters them.
    std::array<ChildCrossing, 4> crossed;
    int count = 0;
    for (int position = 0; position < 4; ++position) {
      const int child = u.children[position];
      auto in = clip_ray(ray, nodes_[child].cell);
      if (!in) continue;
      const RayInterval part{std::max(in->t_enter, entry.interval.t_enter),
                             std::min(in->t_exit, entry.interval.t_exit)};
      if (part.t_enter > part.t_exit) continue;
      crossed[count++] = {child, position, part};
    }
    // Insertion sort by entry (then exit, then position): at most four.
    for (int i = 1; i < count; ++i) {
      const ChildCrossing c = crossed[i];
      int j = i;
      for (; j > 0 && enters_before(c, crossed[j - 1]); --j) crossed[j] = crossed[j - 1];
      crossed[j] = c;
    }
    // Push the last entered first, so that the first entered is on top.
    for (int k = count - 1; k >= 0; --k) stack.push({crossed[k].child, crossed[k].interval});
    if constexpr (Tracer::enabled) {
      QuadInnerEvent event;
      event.node = entry.node;
      event.interval = entry.interval;
      event.crossed.assign(crossed.begin(), crossed.begin() + count);
      for (int k = count - 1; k >= 0; --k) event.pushed.push_back(crossed[k].child);
      tracer.quad_inner(event, stack.view());
    }
  }
  if (options.mode == TraversalMode::exact && !result.hit.hit()) result.hit = leaves.best();
  if constexpr (Tracer::enabled) tracer.done(result.hit, stats);
  return result;
}

}  // namespace scenetree
