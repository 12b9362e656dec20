// The two top-down hierarchies of the lecture that bound the parts of a body
// rather than whole objects: the circle hierarchy (the lecture's sphere
// hierarchy in 2D) and the OBB tree.
//
// Circle hierarchy, per body: the AABB of the body and its enclosing circle
// are the root; the box is split into quadrants; every non-empty quadrant
// (one that holds a part of the body's edges) becomes a child with the AABB
// and the enclosing circle of that part, and is split again; a quadrant with
// fewer edges than a threshold is a leaf, an empty one is no node. A node has
// 2 to 4 children: its box is the tight box of its part, which touches all
// four sides and so reaches at least two quadrants (the lecture's "2-8" is
// for octants, in 3D).
//
// OBB tree, per body: the minimum-area oriented box of the body's edges is
// the root; its edges are halved at the median of their midpoints projected
// on the box's long axis; each half gets its own minimum-area box; a node
// with fewer edges than the threshold is a leaf. A node has 2 children.
//
// "Edges" are the outline: a polygon's sides, a rectangle's four sides, the
// segment itself, and for a circle the sides of the kCircleSamples-gon drawn
// around it (the convention of core/volumes.hpp). A circle-hierarchy child
// holds the edges clipped to its closed quadrant.
//
// A scene of several bodies: the root bounds them all (the enclosing circle,
// or the minimum-area box, of all their outlines) and has one child per body,
// the root of that body's hierarchy, in the scene's order. With one body the
// body's root is the tree's root.
//
// The hierarchy covers each body's boundary, not its inside: a leaf is where
// the body is tested (exactly, as a filled shape), and a ray that hits the
// body crosses its boundary, so it enters a leaf's volume no later than the
// hit. A ray starting inside the body crosses no boundary before its hit at
// t = 0, so where the ray's origin (or a queried point) lies inside a body's
// root volume, the body is tested right there and its own hierarchy is not
// entered.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <scenetree/core/bvh_events.hpp>
#include <scenetree/core/query.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/core/volumes.hpp>
#include <scenetree/structures/bvh.hpp>
#include <scenetree/structures/leaf_visit.hpp>

namespace scenetree {

/// The volume of every node: the two hierarchies' own, and those the
/// rectangle BVH can be bounded by instead of its boxes (`--volume`).
enum class VolumeTreeKind { circle, obb, aabb, kdop8 };

/// "circle", "obb", "aabb", "kdop8" (the values of `--volume`).
const char* to_string(VolumeTreeKind kind);
/// Parses those four; false when unknown.
bool parse_volume_kind(const std::string& text, VolumeTreeKind& kind);

struct VolumeTreeBuildOptions {
  /// A node holding fewer edges than this is a leaf (the lecture's threshold).
  int leaf_edges = 3;
  /// A node at this depth is a leaf (root = 0): a corner where many edges
  /// meet stays in one quadrant however often it is split.
  int max_depth = 8;
};

/// The shape of a hierarchy; `children[k]` counts the inner nodes inside the
/// bodies' hierarchies that have k children (k = 1..4; wider nodes count in
/// children[0]). The scene root over several bodies is not counted there.
struct VolumeTreeStats {
  int nodes = 0;
  int inner = 0;
  int leaves = 0;
  int depth = 0;
  int leaf_edges = 0;  ///< the edge pieces held by all leaves
  std::array<int, 5> children{};
  double total_area = 0;  ///< the sum of every node's volume area
};

/// The part of a ray inside a circle or an oriented box, or nullopt. Like
/// RayBoxTest, the volume is widened by rounding (1e-9 of its size and
/// position), so that a pre-test errs towards "maybe", never towards "miss".
std::optional<RayInterval> ray_interval(const Ray& ray, const Circle& circle);
std::optional<RayInterval> ray_interval(const Ray& ray, const OrientedBox& box);
std::optional<RayInterval> ray_interval(const Ray& ray, const Kdop& kdop);
/// Point in the volume, with the same rounding.
bool volume_holds(const Circle& circle, Vec2 p);
bool volume_holds(const OrientedBox& box, Vec2 p);
bool volume_holds(const Kdop& kdop, Vec2 p);

/// The outline edges of a shape, as the hierarchies split them.
std::vector<Segment> outline_edges(const Shape& shape);

/// The circle hierarchy's split of a node (the lecture's): the parts of
/// `pieces` in quadrant q (0 SW, 1 SE, 2 NW, 3 NE) of `box`, clipped to the
/// closed quadrant; a piece that only touches the quadrant belongs to its
/// neighbour. A box of no width (or height) is only halved the other way, so
/// that no two quadrants hold the same part: quadrants 1 and 3 (or 2 and 3)
/// are then empty. An empty result: no child there.
std::vector<Segment> quadrant_pieces(const std::vector<Segment>& pieces, const Rect& box, int q);

class VolumeTree {
 public:
  struct Node {
    Rect box;  ///< circle hierarchy: the AABB of the node's part (split into quadrants); OBB: the
               ///< box's AABB
    Circle circle;              ///< circle hierarchy: the volume
    OrientedBox obb;            ///< OBB tree: the volume
    Kdop kdop;                  ///< a BVH bounded by 8-DOPs: the volume
    std::vector<int> children;  ///< node ids, in order (quadrants SW, SE, NW, NE)
    std::vector<int> objects;   ///< leaf: its body (a BVH's leaf: its bodies); none: empty
    int body = -1;              ///< the body whose hierarchy this node heads, or -1
    int edges = 0;              ///< edge pieces in the node (0 when read from a file)
    int depth = 0;
    int parent = -1;

    bool is_leaf() const { return children.empty(); }
  };

  static VolumeTree build(const Scene& scene, VolumeTreeKind kind,
                          const VolumeTreeBuildOptions& options = {});
  /// Takes an explicit hierarchy ("circletree" or "obbtree"). Throws
  /// InputError ("node N") when a node has no volume of the tree's kind or
  /// an invalid one, a leaf names not exactly one body, a leaf's body has no
  /// body root above it, a body root does not hold its body; ("/root") when
  /// a body is in no leaf. Volumes below a body's root are trusted to cover
  /// its edges (the answers are exact when they do).
  static VolumeTree from_model(const TreeModel& model, const Scene& scene);

  /// The rectangle BVH with each node bounded by `kind` instead of its box:
  /// the same nodes, each volume the tight one of the bodies below it (the
  /// enclosing circle, the minimum-area box, the 8-DOP or the box itself).
  /// Structure "bvh".
  static VolumeTree from_bvh(const Bvh& bvh, const Scene& scene, VolumeTreeKind kind);

  /// The hierarchy as the common node model ("circletree", "obbtree", or
  /// "bvh" with a circle, oriented box or k-DOP on every node).
  TreeModel to_model(const Scene& scene) const;

  VolumeTreeKind kind() const { return kind_; }
  /// circletree, obbtree, or bvh with other volumes than boxes.
  StructureKind structure() const { return structure_; }
  const std::vector<Node>& nodes() const { return nodes_; }

  /// The ray's part in a node's volume (the pre-test), or nullopt.
  std::optional<RayInterval> pretest(const Ray& ray, int node) const;
  bool holds(int node, Vec2 p) const;
  bool holds_volume(const Node& node, Vec2 p) const;

  /// Ray traversal with a stack, as the BVH's (core/bvh_events.hpp): a node
  /// opened pre-tests its children's volumes, pushes those the ray meets
  /// (the one entered first on top); a volume beginning beyond the nearest
  /// hit is pruned; a leaf tests its body. A body root whose volume holds
  /// the ray's origin tests its body at once (BvhNodeEvent::tested) instead
  /// of its children. Exact mode: the true closest hit; lecture mode: the
  /// first leaf with a hit ends the traversal. Stats as the BVH's.
  template <class Tracer = NullTracer>
  TraversalResult traverse(const Scene& scene, const Ray& ray, const TraversalOptions& options,
                           Tracer& tracer) const;
  TraversalResult traverse(const Scene& scene, const Ray& ray,
                           const TraversalOptions& options = {}) const {
    NullTracer tracer;
    return traverse(scene, ray, options, tracer);
  }

 private:
  VolumeTreeKind kind_ = VolumeTreeKind::circle;
  StructureKind structure_ = StructureKind::circletree;
  std::vector<Node> nodes_;  ///< preorder, root = 0
};

VolumeTreeStats volume_tree_stats(const VolumeTree& tree);
/// "1 to 4 children: 1 x3, 2 x5, 3 x0, 4 x2" as `build` prints it.
std::string describe_children(const VolumeTreeStats& stats);

/// A tracer that counts the volume pre-tests of a traversal (the root's and
/// every child's of an opened node) and the nodes popped.
struct VolumeTestCounter {
  static constexpr bool enabled = true;
  int volume_tests = 0;
  int nodes_visited = 0;  ///< opened or leaves tested (pruned ones not)
  void start(std::span<const StackEntry>) { ++volume_tests; }
  void bvh_node(const BvhNodeEvent& event, std::span<const StackEntry>) {
    volume_tests += static_cast<int>(event.children.size());
    nodes_visited += event.pruned ? 0 : 1;
  }
  void bvh_leaf(const BvhLeafEvent&, std::span<const StackEntry>) { ++nodes_visited; }
  void done(const RayHit&, const TraversalStats&) {}
};

// ---------------------------------------------------------------------------

template <class Tracer>
TraversalResult VolumeTree::traverse(const Scene& scene, const Ray& ray,
                                     const TraversalOptions& options, Tracer& tracer) const {
  TraversalResult result;
  TraversalStats& stats = result.stats;
  const bool exact = options.mode == TraversalMode::exact;
  Mailbox* mailbox = options.mailbox ? &Mailbox::begin_ray(scene.objects.size()) : nullptr;
  RayHit best;
  std::vector<StackEntry> stack;
  if (auto in = pretest(ray, 0)) stack.push_back({0, *in});
  if constexpr (Tracer::enabled) tracer.start(stack);

  // The exact test of one body, with mailboxing.
  auto test_body = [&](int object, std::vector<ObjectTest>& tested) -> std::optional<double> {
    std::optional<double> t;
    bool cached = false;
    if (mailbox && mailbox->tested(object)) {
      cached = true;
      ++stats.mailbox_skips;
      if (mailbox->answer(object) >= 0) t = mailbox->answer(object);
    } else {
      ++stats.object_tests;
      t = intersect(ray, scene.objects[object].shape);
      if (mailbox) mailbox->remember(object, t);
    }
    if constexpr (Tracer::enabled) tested.push_back({object, t.has_value(), t.value_or(0), cached});
    return t;
  };

  std::vector<ObjectTest> tested;
  while (!stack.empty()) {
    const StackEntry entry = stack.back();
    stack.pop_back();
    const Node& node = nodes_[static_cast<std::size_t>(entry.node)];

    if (best.hit() && entry.interval.t_enter > best.t) {
      if constexpr (Tracer::enabled) {
        BvhNodeEvent event;
        event.node = entry.node;
        event.interval = entry.interval;
        event.best = best;
        event.best.point = ray.at(best.t);
        event.pruned = true;
        tracer.bvh_node(event, stack);
      }
      continue;
    }

    tested.clear();
    if (node.is_leaf()) {
      ++stats.leaves_visited;
      RayHit leaf_best;
      for (const int object : node.objects) {
        const std::optional<double> t = test_body(object, tested);
        if (t && (!leaf_best.hit() || *t < leaf_best.t)) leaf_best = {object, *t, {}};
      }
      bool ends = false;
      if (exact) {
        if (leaf_best.hit() && (!best.hit() || leaf_best.t < best.t)) best = leaf_best;
        ends = stack.empty();
      } else if (leaf_best.hit()) {
        best = leaf_best;
        ends = true;
      }
      if constexpr (Tracer::enabled) {
        BvhLeafEvent event;
        event.node = entry.node;
        event.interval = entry.interval;
        event.tested = tested;
        event.best = exact ? best : leaf_best;
        if (event.best.hit()) event.best.point = ray.at(event.best.t);
        event.accepted = ends && best.hit() ? best.object : -1;
        event.best_outside_cell = event.best.hit() && event.best.t > entry.interval.t_exit;
        if (event.best.hit())
          for (const StackEntry& s : stack) event.stack_blocks |= s.interval.t_enter < event.best.t;
        tracer.bvh_leaf(event, stack);
      }
      if (!exact && leaf_best.hit()) break;
      continue;
    }

    ++stats.inner_visited;
    [[maybe_unused]] BvhNodeEvent event;
    bool stop = false;
    if (node.body >= 0 && holds(entry.node, ray.origin)) {
      // The ray starts inside the body's root volume, maybe inside the body:
      // test the body itself; its hierarchy cannot add anything.
      if (auto t = test_body(node.body, tested)) {
        if (!best.hit() || *t < best.t) best = {node.body, *t, {}};
        stop = !exact;
      }
    } else {
      const std::size_t base = stack.size();
      for (std::size_t k = 0; k < node.children.size(); ++k) {
        const int child = node.children[k];
        const std::optional<RayInterval> in = pretest(ray, child);
        if (in) {
          // Below every entry the ray enters later (the nearest on top).
          std::size_t i = base;
          while (i < stack.size() && stack[i].interval.t_enter > in->t_enter) ++i;
          stack.insert(stack.begin() + static_cast<std::ptrdiff_t>(i), StackEntry{child, *in});
        }
        if constexpr (Tracer::enabled)
          event.children.push_back(
              {child, static_cast<int>(k), in.has_value(), in.value_or(RayInterval{})});
      }
      if constexpr (Tracer::enabled)
        for (std::size_t k = base; k < stack.size(); ++k) event.pushed.push_back(stack[k].node);
    }
    if constexpr (Tracer::enabled) {
      event.node = entry.node;
      event.interval = entry.interval;
      event.tested = tested;
      event.best = best;
      if (best.hit()) event.best.point = ray.at(best.t);
      tracer.bvh_node(event, stack);
    }
    if (stop) break;
  }

  if (best.hit()) best.point = ray.at(best.t);
  result.hit = best;
  if constexpr (Tracer::enabled) tracer.done(result.hit, stats);
  return result;
}

}  // namespace scenetree
