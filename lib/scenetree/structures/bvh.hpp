// The bounding-volume hierarchy of the lecture, with rectangles (AABBs) as
// the volumes: the boxes of nearby objects are merged bottom-up into bigger
// ones (or the objects are split top-down), every node's box holds its
// children's. Ray traversal with a stack, the nearer child first, a box the
// ray misses skipped, a box beginning beyond the nearest hit pruned; and the
// lecture's point query, which descends only into boxes holding the point.
//
//   Bvh bvh = Bvh::build(scene, {.method = BvhBuildMethod::bottom_up});
//   TraversalResult r = bvh.traverse(scene, ray, {.mode = TraversalMode::exact});
//   BvhPointQuery p = bvh.locate(scene, {4, 2});
//
// A tracer (template parameter) sees every step (core/bvh_events.hpp); the
// NullTracer costs nothing.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <scenetree/core/bvh_events.hpp>
#include <scenetree/core/query.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/structures/leaf_visit.hpp>
#include <scenetree/structures/traversal_stack.hpp>

namespace scenetree {

/// How the hierarchy is built. Each says its trade-off.
enum class BvhBuildMethod {
  /// The lecture's way: start with every object's box and repeatedly merge
  /// the two whose union box is smallest: exactly (the textbook answer) up
  /// to `exact_merge_limit` objects, by locally-ordered clustering above
  /// (near-linear). Meant for teaching: on sparse scenes its trees cost a
  /// ray some 10-20% more box tests than sah's.
  bottom_up,
  /// Top-down, the objects halved at the median of their centres along the
  /// longer side of the node's box: quickest, balanced, boxes may overlap more.
  median,
  /// Top-down, the cut chosen by the binned surface-area heuristic (area in
  /// 2D): slower than median, usually the fewest tests per ray.
  sah,
};

struct BvhBuildOptions {
  BvhBuildMethod method = BvhBuildMethod::bottom_up;
  int max_objects = 1;              ///< top-down: a node with at most this many objects is a leaf
  int max_depth = 64;               ///< top-down: a node at this depth is a leaf (root = 0)
  int sah_bins = 16;                ///< sah: bins of the centres per axis
  double sah_traversal_cost = 1.0;  ///< sah: C_trav, one box pre-test
  double sah_object_cost = 1.5;     ///< sah: C_obj, one object test
  /// sah: weigh the children by perimeter (the chance that a random ray
  /// meets a box in 2D, as the kD-tree's SAH does) instead of area (the
  /// chance that a random point lies in it). Area is the default; a node of
  /// no area (objects on one line) is always weighed by perimeter.
  bool sah_perimeter = false;
  /// bottom_up: up to this many objects, the exact greedy merge of the best
  /// pair over all (O(N^3), the textbook answer); above, locally-ordered
  /// clustering.
  int exact_merge_limit = 64;
  /// bottom_up: merge the pair whose union box has the smallest perimeter
  /// (ties: area) instead of the smallest area (ties: perimeter). Area, the
  /// textbook rule, likes long thin unions of far-apart boxes that lie in
  /// one row; perimeter keeps merges compact and gives better trees on
  /// sparse scenes.
  bool merge_perimeter = false;
  /// bottom_up above the limit: how many neighbours on each side along the
  /// Morton curve each cluster searches for its best partner (R).
  int locs_radius = 4;
};

/// The lecture's point query: the objects that contain a point, and which
/// boxes were tested on the way ("near A: test A and BCD, not B, C and D").
struct BvhPointQuery {
  std::vector<int> objects;        ///< indices into Scene::objects, ascending
  std::vector<int> nodes_tested;   ///< every node whose box was tested, in order (preorder)
  std::vector<int> nodes_entered;  ///< those whose box holds the point, in the same order
  std::vector<int> leaves;         ///< the leaves entered (their objects tested)
  int box_tests = 0;
  int object_tests = 0;
};

/// The shape of a hierarchy, for comparing build methods.
struct BvhStats {
  int nodes = 0;
  int inner = 0;
  int leaves = 0;
  int depth = 0;             ///< the deepest node's depth (root = 0)
  int max_leaf_objects = 0;  ///< the most objects in one leaf
  double total_area = 0;     ///< the sum of every node's box area
  /// The lecture's space redundancy of a BVH: over all inner nodes, the area
  /// where two of its children's boxes overlap (summed over pairs).
  double sibling_overlap = 0;
  /// The SAH cost of the whole tree with the default costs (C_trav = 1,
  /// C_obj = 1.5), each node weighed by its area over the root's.
  double sah_cost = 0;
};

/// The ray prepared for many box pre-tests. A box is met when the ray comes
/// within rounding (about 1e-12 of the coordinates) of it, so that a ray
/// through a box's corner or along its edge never misses an object that the
/// exact shape test hits there.
class RayBoxTest {
 public:
  explicit RayBoxTest(const Ray& ray) : ray_(ray) {
    for (int axis = 0; axis < 2; ++axis) {
      const double d = ray.direction[axis];
      parallel_[axis] = d == 0;  // also -0.0
      inverse_[axis] = d == 0 ? 0 : 1 / d;
      scale_[axis] = 1 + std::abs(ray.origin[axis]);
    }
  }

  /// The part of the ray (t >= 0) inside the closed box, or nullopt.
  std::optional<RayInterval> operator()(const Rect& box) const {
    double t0 = 0;
    double t1 = kFar;
    double slack = 0;
    for (int axis = 0; axis < 2; ++axis) {
      const double lo = box.lo(axis);
      const double hi = box.hi(axis);
      const double o = ray_.origin[axis];
      const double margin = kRelative * (scale_[axis] + std::abs(lo) + std::abs(hi));
      if (parallel_[axis]) {
        if (o < lo - margin || o > hi + margin) return std::nullopt;
        continue;
      }
      double ta = (lo - o) * inverse_[axis];
      double tb = (hi - o) * inverse_[axis];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      slack += margin * std::abs(inverse_[axis]);
    }
    if (t0 > t1 + slack) return std::nullopt;
    return RayInterval{t0, std::max(t0, t1)};
  }

  /// Point in the closed box, within the same rounding.
  static bool holds(const Rect& box, Vec2 p) {
    for (int axis = 0; axis < 2; ++axis) {
      const double lo = box.lo(axis);
      const double hi = box.hi(axis);
      const double margin = kRelative * (1 + std::abs(lo) + std::abs(hi));
      if (p[axis] < lo - margin || p[axis] > hi + margin) return false;
    }
    return true;
  }

 private:
  static constexpr double kRelative = 1e-12;
  static constexpr double kFar = 1e300;
  const Ray& ray_;
  double inverse_[2];
  double scale_[2];
  bool parallel_[2];
};

class Bvh {
 public:
  /// One node of the hierarchy: preorder, root = 0. Children are listed in
  /// child_refs() (so that a hierarchy read from a file may have any number
  /// per node; the builders always make two), objects in object_refs().
  /// traverse() reads a copy of the same tree laid out for it (Slot, below).
  struct Node {
    Rect box;  ///< the bounding volume: holds the children's boxes (leaf: its objects')
    std::int32_t first_child = 0;  ///< inner: first index into child_refs()
    std::int32_t child_count = 0;  ///< 0 in a leaf
    std::int32_t first = 0;        ///< leaf: first index into object_refs()
    std::int32_t count = 0;        ///< leaf: number of objects (ascending ids when built)

    bool is_leaf() const { return child_count == 0; }
  };

  /// Builds the hierarchy over all the scene's objects (every one, also
  /// outside scene.bounds). Without objects: one empty leaf, box = scene.bounds.
  static Bvh build(const Scene& scene, const BvhBuildOptions& options = {});
  /// Takes an explicit hierarchy (a teacher's or a student's). The box of a
  /// node is TreeNode::cell. `box_given[i]` false says node i had no box in
  /// its file (empty: all had). Throws InputError ("node N") when a node has
  /// no box or a box that is not finite or not a rectangle, when a box does
  /// not hold its children's boxes or its objects' bounds, when the nodes
  /// are not a tree in preorder or a leaf names an object not in the scene;
  /// and ("/root") when an object is in no leaf.
  static Bvh from_model(const TreeModel& model, const Scene& scene,
                        const std::vector<bool>& box_given = {});

  /// The hierarchy in the common node model, structure "bvh", with labels
  /// (inner 1, 2, ... in preorder; a leaf its objects' ids). The model has no
  /// box field: a node's box IS its cell for a BVH, so it goes into
  /// TreeNode::cell. Bounds: scene.bounds united with the root's box.
  TreeModel to_model(const Scene& scene) const;

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<std::int32_t>& child_refs() const { return child_refs_; }
  const std::vector<std::int32_t>& object_refs() const { return object_refs_; }
  /// The children of a node, in their order.
  std::span<const std::int32_t> children(int node) const {
    const Node& n = nodes_[node];
    return {child_refs_.data() + n.first_child, static_cast<std::size_t>(n.child_count)};
  }
  /// The objects of a leaf.
  std::span<const std::int32_t> objects(int node) const {
    const Node& n = nodes_[node];
    return {object_refs_.data() + n.first, static_cast<std::size_t>(n.count)};
  }
  const Rect& bounds() const { return nodes_.front().box; }

  /// Ray traversal with a stack. Exact mode: continues until the stack is
  /// empty, pruning every node whose box begins beyond the nearest hit so
  /// far: the true closest hit. Lecture mode (the lecture gives no BVH ray
  /// algorithm; this follows its kD-tree rule): the first leaf whose objects
  /// give a hit ends the traversal, with the nearest hit among them; since
  /// boxes overlap, a nearer hit may wait in a box still on the stack.
  /// Stats: inner_visited = inner nodes opened (their children's boxes
  /// tested: box pre-tests = 1 + sum of their child counts), leaves_visited
  /// = leaves whose objects were tested, object_tests, mailbox_skips;
  /// pruned nodes count in neither.
  template <class Tracer = NullTracer>
  TraversalResult traverse(const Scene& scene, const Ray& ray, const TraversalOptions& options,
                           Tracer& tracer) const;
  TraversalResult traverse(const Scene& scene, const Ray& ray,
                           const TraversalOptions& options = {}) const {
    NullTracer tracer;
    return traverse(scene, ray, options, tracer);
  }

  /// The lecture's point query: the root's box is tested, and the children
  /// of a node only when its box holds p; a leaf's objects are tested with
  /// contains() (boundary included).
  BvhPointQuery locate(const Scene& scene, Vec2 p) const;

 private:
  /// What traverse() needs to open a node, without reading the node.
  struct Link {
    std::int32_t first = 0;  ///< inner: its children's first slot; leaf: first into object_refs_
    std::int32_t count = 0;  ///< inner: its number of children (> 0); leaf: -1 - its objects

    bool leaf() const { return count < 0; }
    std::int32_t objects() const { return -1 - count; }
  };
  /// A node as its parent sees it. The children of a node have consecutive
  /// slots in their order, so opening a node reads its children's boxes and
  /// what they are from one run of memory, never the children's own nodes
  /// (which lie far apart in preorder). Slot 0 is the root; the runs follow
  /// their parents' preorder, so a first child's run is next to its parent's.
  struct Slot {
    Rect box;
    std::int32_t node = 0;  ///< the index in nodes_
    Link link;
  };
  /// Room for a binary tree 127 deep (depth + 1 entries; the top-down
  /// builders stop at max_depth, 64 by default); a deeper or wider one, as a
  /// file may give, falls back to the heap.
  static constexpr std::size_t kStackCapacity = 128;

  /// Fills slots_ and stack_bound_ from nodes_ and child_refs_.
  void lay_out();

  std::vector<Node> nodes_;  ///< preorder, root = 0
  std::vector<std::int32_t> child_refs_;
  std::vector<std::int32_t> object_refs_;
  std::vector<Slot> slots_;      ///< the traversal's layout of the same tree
  std::size_t stack_bound_ = 1;  ///< the most entries traverse() can hold
};

/// Counts the shape of a hierarchy: nodes, depth, areas, sibling overlap.
BvhStats bvh_stats(const Bvh& bvh);

std::string to_string(BvhBuildMethod method);
/// Parses "bottom_up" (also "bottom-up"), "median", "sah"; false when unknown.
bool parse_bvh_build_method(const std::string& text, BvhBuildMethod& method);

// ---------------------------------------------------------------------------
// Traversal (a template, so that the tracer inlines away).

template <class Tracer>
TraversalResult Bvh::traverse(const Scene& scene, const Ray& ray, const TraversalOptions& options,
                              Tracer& tracer) const {
  TraversalResult result;
  TraversalStats& stats = result.stats;
  const bool exact = options.mode == TraversalMode::exact;
  Mailbox* mailbox = options.mailbox ? &Mailbox::begin_ray(scene.objects.size()) : nullptr;
  const RayBoxTest box_test(ray);
  RayHit best;  // the nearest hit so far (lecture mode: set only by the last leaf)

  // Start with the root: it goes on the stack if the ray meets its box. Each
  // entry's Link waits beside it in `links`, so popping reads no node.
  BoundedStack<StackEntry, kStackCapacity> stack(stack_bound_);
  BoundedStack<Link, kStackCapacity> links(stack_bound_);
  const Slot& root = slots_.front();
  if (auto in = box_test(root.box)) {
    stack.push({root.node, *in});
    links.push(root.link);
  }
  if constexpr (Tracer::enabled) tracer.start(stack.view());

  [[maybe_unused]] std::vector<ObjectTest> tested;  // only filled when tracing

  while (!stack.empty()) {
    // Pop the node on top: the one whose box the ray enters first.
    const StackEntry entry = stack.pop();
    const Link link = links.pop();

    // Pruning: a box that begins beyond the nearest hit holds nothing nearer.
    if (best.hit() && entry.interval.t_enter > best.t) {
      if constexpr (Tracer::enabled) {
        BvhNodeEvent event;
        event.node = entry.node;
        event.interval = entry.interval;
        event.best = best;
        event.best.point = ray.at(best.t);
        event.pruned = true;
        tracer.bvh_node(event, stack.view());
      }
      continue;
    }

    if (link.leaf()) {
      // A leaf: test its objects, remember the nearest hit.
      ++stats.leaves_visited;
      if constexpr (Tracer::enabled) tested.clear();
      RayHit leaf_best;
      const std::int32_t count = link.objects();
      for (std::int32_t k = 0; k < count; ++k) {
        const int object = object_refs_[link.first + k];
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
        if constexpr (Tracer::enabled)
          tested.push_back({object, t.has_value(), t.value_or(0), cached});
        if (t && (!leaf_best.hit() || *t < leaf_best.t)) leaf_best = {object, *t, {}};
      }
      bool ends = false;
      if (exact) {
        if (leaf_best.hit() && (!best.hit() || leaf_best.t < best.t)) best = leaf_best;
        ends = stack.empty();
      } else if (leaf_best.hit()) {
        best = leaf_best;  // lecture: a hit ends the traversal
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
          for (const StackEntry& s : stack.view())
            event.stack_blocks |= s.interval.t_enter < event.best.t;
        tracer.bvh_leaf(event, stack.view());
      }
      if (!exact && leaf_best.hit()) break;
      continue;
    }

    // An inner node: pre-test its children's boxes; a box the ray misses is
    // skipped with everything below it. The children met go straight onto
    // the stack, kept ordered so that the one entered first is on top (ties:
    // the node's order), which is pushing them farthest first.
    ++stats.inner_visited;
    [[maybe_unused]] BvhNodeEvent event;
    const Slot* const kids = slots_.data() + link.first;
    const std::size_t base = stack.size();
    std::size_t met = 0;
    for (std::int32_t k = 0; k < link.count; ++k) {
      const Slot& kid = kids[k];
      const std::optional<RayInterval> in = box_test(kid.box);
      if (in) {
        StackEntry* const s = stack.grow(1) - met;
        Link* const l = links.grow(1) - met;
        // Below every entry that the ray enters later: the same place as a
        // stable sort by entry t followed by pushing in reverse.
        std::size_t i = 0;
        while (i < met && s[i].interval.t_enter > in->t_enter) ++i;
        for (std::size_t j = met; j > i; --j) {
          s[j] = s[j - 1];
          l[j] = l[j - 1];
        }
        s[i] = {kid.node, *in};
        l[i] = kid.link;
        ++met;
      }
      if constexpr (Tracer::enabled)
        event.children.push_back(
            {kid.node, static_cast<int>(k), in.has_value(), in.value_or(RayInterval{})});
    }
    if constexpr (Tracer::enabled) {
      event.node = entry.node;
      event.interval = entry.interval;
      event.best = best;
      if (best.hit()) event.best.point = ray.at(best.t);
      for (std::size_t k = 0; k < met; ++k) event.pushed.push_back(stack.data()[base + k].node);
      tracer.bvh_node(event, stack.view());
    }
  }

  if (best.hit()) best.point = ray.at(best.t);
  result.hit = best;
  if constexpr (Tracer::enabled) tracer.done(result.hit, stats);
  return result;
}

}  // namespace scenetree
