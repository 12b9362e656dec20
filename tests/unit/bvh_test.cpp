// The BVH on small hand-made scenes: which pairs the lecture's bottom-up
// build merges, what the top-down builds cut, the model (boxes in cells,
// labels) and from_model's checks; the traversal's pushes, skips and prunes
// worked out by hand; the lecture's point query ("near A: test A and BCD,
// not B, C and D"); and a large bottom-up build that must finish.
#include <scenetree/structures/bvh.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <scenetree/core/error.hpp>

#include "support/unit_scene.hpp"

namespace scenetree {
namespace {

using testing::make_scene;
using testing::Named;

Rect box(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y1}};
}

using Ids = std::vector<int>;

// "O7": the id of a generated object (appended, not "O" + string, which
// g++ 12 takes for an overlapping copy).
std::string object_name(int i) {
  std::string name = "O";
  name += std::to_string(i);
  return name;
}

// What a traversal reported, in order.
struct RecordingTracer {
  static constexpr bool enabled = true;
  struct Step {
    std::string kind;  // "node", "prune", "leaf"
    int node = -1;
    std::vector<int> stack;
  };
  std::vector<int> start_stack;
  std::vector<Step> steps;
  std::vector<BvhNodeEvent> node_events;
  std::vector<BvhLeafEvent> leaf_events;
  RayHit result;
  bool done_called = false;

  static std::vector<int> ids(std::span<const StackEntry> stack) {
    std::vector<int> out;
    for (const StackEntry& e : stack) out.push_back(e.node);
    return out;
  }
  void start(std::span<const StackEntry> stack) { start_stack = ids(stack); }
  void bvh_node(const BvhNodeEvent& e, std::span<const StackEntry> stack) {
    steps.push_back({e.pruned ? "prune" : "node", e.node, ids(stack)});
    node_events.push_back(e);
  }
  void bvh_leaf(const BvhLeafEvent& e, std::span<const StackEntry> stack) {
    steps.push_back({"leaf", e.node, ids(stack)});
    leaf_events.push_back(e);
  }
  void done(const RayHit& hit, const TraversalStats&) {
    result = hit;
    done_called = true;
  }
};

// Four boxes in two pairs, listed A, C, B, D: A and B lie side by side at the
// origin, C and D far away.
Scene two_pairs() {
  return make_scene(box(0, 0, 13, 11), {{"A", box(0, 0, 1, 1)},
                                        {"C", box(10, 10, 11, 11)},
                                        {"B", box(1.5, 0, 2.5, 1)},
                                        {"D", box(11.5, 10, 12.5, 11)}});
}

// The lecture's point-query picture: A alone on the left, B, C, D together
// on the right. Bottom-up merges B and C, then BC and D, then A and BCD.
Scene a_and_bcd() {
  return make_scene(box(0, 0, 14, 5), {{"A", box(0, 0, 2, 2)},
                                       {"B", box(10, 0, 11, 1)},
                                       {"C", box(12, 0, 13, 1)},
                                       {"D", box(10, 3, 11, 4)}});
}

void expect_two_pairs(const Scene& scene, const Bvh& bvh) {
  const TreeModel m = bvh.to_model(scene);
  ASSERT_EQ(m.nodes.size(), 7u);
  EXPECT_EQ(m.structure, StructureKind::bvh);
  // Preorder: 0 {1 {2 A, 3 B}, 4 {5 C, 6 D}}; the pair with A (id 0) first.
  EXPECT_EQ(m.nodes[0].children, Ids({1, 4}));
  EXPECT_EQ(m.nodes[1].children, Ids({2, 3}));
  EXPECT_EQ(m.nodes[4].children, Ids({5, 6}));
  EXPECT_EQ(m.nodes[2].label, "A");
  EXPECT_EQ(m.nodes[3].label, "B");
  EXPECT_EQ(m.nodes[5].label, "C");
  EXPECT_EQ(m.nodes[6].label, "D");
  EXPECT_EQ(m.nodes[0].label, "1");
  EXPECT_EQ(m.nodes[1].label, "2");
  EXPECT_EQ(m.nodes[4].label, "3");
  // The box of a node is its cell.
  EXPECT_EQ(m.nodes[1].cell, box(0, 0, 2.5, 1));
  EXPECT_EQ(m.nodes[4].cell, box(10, 10, 12.5, 11));
  EXPECT_EQ(m.nodes[0].cell, box(0, 0, 12.5, 11));
  EXPECT_EQ(m.nodes[2].objects, Ids({0}));
  EXPECT_EQ(m.nodes[6].depth, 2);
  EXPECT_EQ(m.nodes[6].parent, 4);
}

// ---------------------------------------------------------------------------
// Build

TEST(BvhBuild, BottomUpMergesTheTwoPairs) {
  const Scene scene = two_pairs();
  expect_two_pairs(scene, Bvh::build(scene));
}

TEST(BvhBuild, LocallyOrderedClusteringFindsTheSamePairs) {
  const Scene scene = two_pairs();
  for (int radius : {1, 2, 8}) {
    const Bvh bvh = Bvh::build(scene, {.exact_merge_limit = 1, .locs_radius = radius});
    expect_two_pairs(scene, bvh);
  }
}

TEST(BvhBuild, BottomUpMergesBAndCThenDThenA) {
  const Scene scene = a_and_bcd();
  const TreeModel m = Bvh::build(scene).to_model(scene);
  // 0 {1 A, 2 {3 {4 B, 5 C}, 6 D}}
  ASSERT_EQ(m.nodes.size(), 7u);
  EXPECT_EQ(m.nodes[0].children, Ids({1, 2}));
  EXPECT_EQ(m.nodes[1].label, "A");
  EXPECT_EQ(m.nodes[2].children, Ids({3, 6}));
  EXPECT_EQ(m.nodes[3].children, Ids({4, 5}));
  EXPECT_EQ(m.nodes[4].label, "B");
  EXPECT_EQ(m.nodes[5].label, "C");
  EXPECT_EQ(m.nodes[6].label, "D");
  EXPECT_EQ(m.nodes[2].cell, box(10, 0, 13, 4));
}

TEST(BvhBuild, EqualAreasGoToTheSmallerPerimeterThenTheLowerIds) {
  // Three points: every union has area 0. A-C is shorter than A-B.
  const Scene points =
      make_scene(box(0, 0, 10, 1),
                 {{"A", Circle{{0, 0}, 0}}, {"B", Circle{{10, 0}, 0}}, {"C", Circle{{0, 1}, 0}}});
  const TreeModel m = Bvh::build(points).to_model(points);
  EXPECT_EQ(m.nodes[0].children, Ids({1, 4}));
  EXPECT_EQ(m.nodes[2].label, "A");
  EXPECT_EQ(m.nodes[3].label, "C");
  EXPECT_EQ(m.nodes[4].label, "B");
  // Four equal boxes in a row at equal gaps: (A, B) and (C, D) tie with
  // (B, C); the lower ids win first, then C and D pair up.
  const Scene row = make_scene(box(0, 0, 8, 1), {{"A", box(0, 0, 1, 1)},
                                                 {"B", box(2, 0, 3, 1)},
                                                 {"C", box(4, 0, 5, 1)},
                                                 {"D", box(6, 0, 7, 1)}});
  const TreeModel r = Bvh::build(row).to_model(row);
  EXPECT_EQ(r.nodes[0].children, Ids({1, 4}));
  EXPECT_EQ(r.nodes[1].cell, box(0, 0, 3, 1));
  EXPECT_EQ(r.nodes[4].cell, box(4, 0, 7, 1));
}

TEST(BvhBuild, MedianHalvesAlongTheLongerSide) {
  // Five boxes in a row along x: 2 to the first child, 3 to the second.
  const Scene scene = make_scene(box(0, 0, 10, 2), {{"E", box(8, 0, 9, 1)},
                                                    {"A", box(0, 0, 1, 1)},
                                                    {"C", box(4, 0, 5, 1)},
                                                    {"B", box(2, 0, 3, 2)},
                                                    {"D", box(6, 0, 7, 1)}});
  const Bvh bvh = Bvh::build(scene, {.method = BvhBuildMethod::median, .max_objects = 2});
  const TreeModel m = bvh.to_model(scene);
  // 0 {1 [A, B], 2 {3 C, 4 [E, D] as ids 0, 4}}
  ASSERT_EQ(m.nodes.size(), 5u);
  EXPECT_EQ(m.nodes[1].objects, Ids({1, 3}));
  EXPECT_EQ(m.nodes[1].cell, box(0, 0, 3, 2));
  EXPECT_EQ(m.nodes[3].objects, Ids({2}));
  EXPECT_EQ(m.nodes[4].objects, Ids({0, 4}));  // ascending ids
  EXPECT_EQ(m.nodes[4].label, "E,D");
  EXPECT_EQ(m.nodes[2].cell, box(4, 0, 9, 1));
}

TEST(BvhBuild, SahSeparatesClustersAndKeepsALeafWhenNoCutHelps) {
  const Scene scene = make_scene(box(0, 0, 20, 20), {{"A", box(0, 0, 1, 1)},
                                                     {"B", box(1, 0, 2, 1)},
                                                     {"C", box(18, 18, 19, 19)},
                                                     {"D", box(19, 19, 20, 20)}});
  const Bvh bvh = Bvh::build(scene, {.method = BvhBuildMethod::sah, .max_objects = 1});
  const TreeModel m = bvh.to_model(scene);
  ASSERT_GE(m.nodes.size(), 3u);
  const TreeNode& first = m.nodes[m.nodes[0].children[0]];
  const TreeNode& second = m.nodes[m.nodes[0].children[1]];
  EXPECT_EQ(first.cell, box(0, 0, 2, 1));
  EXPECT_EQ(second.cell, box(18, 18, 20, 20));

  // Two equal boxes: a cut costs 1 + 1.5 * 2 = 4, the leaf 1.5 * 2 = 3.
  const Scene same = make_scene(box(0, 0, 1, 1), {{"A", box(0, 0, 1, 1)}, {"B", box(0, 0, 1, 1)}});
  const Bvh leaf = Bvh::build(same, {.method = BvhBuildMethod::sah});
  ASSERT_EQ(leaf.nodes().size(), 1u);
  EXPECT_EQ(leaf.nodes()[0].count, 2);
}

TEST(BvhBuild, EmptySceneIsOneEmptyLeaf) {
  const Scene scene = make_scene(box(0, 0, 4, 4), {});
  for (BvhBuildMethod method :
       {BvhBuildMethod::bottom_up, BvhBuildMethod::median, BvhBuildMethod::sah}) {
    const Bvh bvh = Bvh::build(scene, {.method = method});
    ASSERT_EQ(bvh.nodes().size(), 1u);
    EXPECT_TRUE(bvh.nodes()[0].is_leaf());
    EXPECT_EQ(bvh.bounds(), scene.bounds);
    const TraversalResult r = bvh.traverse(scene, {{-1, 1}, {1, 0}});
    EXPECT_FALSE(r.hit.hit());
    EXPECT_EQ(r.stats.leaves_visited, 1);
    EXPECT_TRUE(bvh.locate(scene, {1, 1}).objects.empty());
    EXPECT_EQ(bvh.to_model(scene).nodes[0].label, kEmptyLeafLabel);
  }
}

TEST(BvhBuild, BottomUpOnTwentyThousandBoxesFinishesWithAValidTree) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> pos(0, 1000);
  std::uniform_real_distribution<double> size(0, 5);
  Scene scene;
  for (int i = 0; i < 20000; ++i) {
    const double x = pos(rng);
    const double y = pos(rng);
    std::string id = "O";  // appended: GCC 12 warns falsely on "O" + string
    id += std::to_string(i);
    scene.objects.push_back({id, Rect{{x, y}, {x + size(rng), y + size(rng)}}});
  }
  scene.bounds = objects_bounds(scene.objects);
  const Bvh bvh = Bvh::build(scene);
  ASSERT_EQ(bvh.nodes().size(), 2u * 20000 - 1);
  std::vector<int> seen(scene.objects.size(), 0);
  for (std::size_t i = 0; i < bvh.nodes().size(); ++i) {
    const Bvh::Node& n = bvh.nodes()[i];
    if (n.is_leaf()) {
      ASSERT_EQ(n.count, 1);
      ++seen[bvh.object_refs()[n.first]];
      ASSERT_EQ(n.box, bounds(scene.objects[bvh.object_refs()[n.first]].shape));
      continue;
    }
    ASSERT_EQ(n.child_count, 2);
    const auto kids = bvh.children(static_cast<int>(i));
    ASSERT_GT(kids[0], static_cast<int>(i));
    ASSERT_EQ(n.box, bvh.nodes()[kids[0]].box.united(bvh.nodes()[kids[1]].box)) << "node " << i;
  }
  for (int s : seen) ASSERT_EQ(s, 1);
  // The model reads back: it is a tree in preorder whose boxes hold their children.
  EXPECT_NO_THROW(Bvh::from_model(bvh.to_model(scene), scene));
  // Locally-ordered clustering is not far from the top-down builds.
  const BvhStats bottom_up = bvh_stats(bvh);
  const BvhStats median = bvh_stats(Bvh::build(scene, {.method = BvhBuildMethod::median}));
  EXPECT_LT(bottom_up.sah_cost, 1.5 * median.sah_cost);
}

TEST(BvhBuild, HugeCoordinatesStillGiveATreeOfEveryObject) {
  // Areas overflow to infinity and infinity * 0 to NaN: no build may lose an
  // object or crash.
  std::vector<Named> objects{{"W", box(-1e308, 0, 1e308, 0)},
                             {"H", box(0, -1e308, 0, 1e308)},
                             {"A", box(0, 0, 1, 1)},
                             {"B", box(1e307, 1e307, 1e308, 1e308)}};
  for (int i = 0; i < 80; ++i) {
    std::string id = "P";  // appended: GCC 12 warns falsely on "P" + string
    id += std::to_string(i);
    objects.push_back({id, box(i, -i, i + 1, 1e308)});
  }
  const Scene scene = make_scene(box(-1e308, -1e308, 1e308, 1e308), objects);
  for (BvhBuildOptions options : {BvhBuildOptions{.method = BvhBuildMethod::bottom_up},
                                  BvhBuildOptions{.method = BvhBuildMethod::median},
                                  BvhBuildOptions{.method = BvhBuildMethod::sah}}) {
    const Bvh bvh = Bvh::build(scene, options);
    std::vector<int> seen(scene.objects.size(), 0);
    for (std::int32_t o : bvh.object_refs()) ++seen[o];
    for (int s : seen) EXPECT_EQ(s, 1);
    EXPECT_NO_THROW(Bvh::from_model(bvh.to_model(scene), scene));
    EXPECT_EQ(bvh.traverse(scene, {{0.5, -5}, {0, 1}}).hit.hit(), true);
  }
}

// ---------------------------------------------------------------------------
// Model

TEST(BvhModel, RoundTripGivesTheSameTree) {
  const Scene scene = a_and_bcd();
  const Bvh bvh = Bvh::build(scene);
  const Bvh back = Bvh::from_model(bvh.to_model(scene), scene);
  ASSERT_EQ(back.nodes().size(), bvh.nodes().size());
  for (std::size_t i = 0; i < bvh.nodes().size(); ++i) {
    EXPECT_EQ(back.nodes()[i].box, bvh.nodes()[i].box);
    EXPECT_EQ(back.nodes()[i].child_count, bvh.nodes()[i].child_count);
  }
  EXPECT_EQ(back.object_refs(), bvh.object_refs());
  EXPECT_EQ(back.child_refs(), bvh.child_refs());
}

std::string error_where(const TreeModel& model, const Scene& scene,
                        const std::vector<bool>& given = {}) {
  try {
    Bvh::from_model(model, scene, given);
  } catch (const InputError& e) {
    return e.where() + ": " + e.what();
  }
  return "no error";
}

TEST(BvhModel, FromModelNamesTheBadNode) {
  const Scene scene = a_and_bcd();
  const TreeModel good = Bvh::build(scene).to_model(scene);
  EXPECT_EQ(error_where(good, scene), "no error");

  // A three-child node is fine (a hand-made hierarchy: root {A, B, C, D}).
  TreeModel flat;
  flat.nodes.resize(5);
  flat.nodes[0].cell = box(0, 0, 13, 4);
  flat.nodes[0].children = {1, 2, 3, 4};
  for (int o = 0; o < 4; ++o) {
    flat.nodes[o + 1].cell = bounds(scene.objects[o].shape);
    flat.nodes[o + 1].objects = {o};
  }
  EXPECT_EQ(error_where(flat, scene), "no error");

  std::vector<bool> given(good.nodes.size(), true);
  given[3] = false;
  EXPECT_EQ(error_where(good, scene, given), "node 3: every node of a BVH needs its bounding box");

  TreeModel small_box = good;
  small_box.nodes[2].cell = box(10, 0, 13, 3.5);  // D reaches y = 4
  EXPECT_NE(
      error_where(small_box, scene).find("node 2: the box [10, 0, 13, 3.5] does not hold the box"),
      std::string::npos);

  TreeModel small_leaf = good;
  small_leaf.nodes[1].cell = box(0, 0, 1, 2);
  EXPECT_NE(
      error_where(small_leaf, scene).find("node 1: the box [0, 0, 1, 2] does not hold object A"),
      std::string::npos);

  TreeModel inverted = good;
  inverted.nodes[4].cell = box(11, 0, 10, 1);
  EXPECT_NE(error_where(inverted, scene).find("node 4:"), std::string::npos);

  TreeModel lost = good;
  lost.nodes[6].objects.clear();  // D in no leaf
  EXPECT_EQ(error_where(lost, scene), "/root: object D is in no leaf of the hierarchy");

  TreeModel backwards = good;
  backwards.nodes[2].children = {3, 1};
  EXPECT_EQ(error_where(backwards, scene), "node 2: children must follow their parent in preorder");

  TreeModel shared = good;
  shared.nodes[2].children = {3, 5};  // 5 is also node 3's child; 6 is nobody's
  EXPECT_NE(error_where(shared, scene).find("node 5"), std::string::npos);

  TreeModel stranger = good;
  stranger.nodes[1].objects = {7};
  EXPECT_EQ(error_where(stranger, scene),
            "node 1: leaf refers to an object that is not in the scene");
}

// ---------------------------------------------------------------------------
// Traversal

// A at x 1..2, B at x 5..6, both y 0..1: root {A, B}.
Scene a_then_b() {
  return make_scene(box(0, 0, 7, 2), {{"A", box(1, 0, 2, 1)}, {"B", box(5, 0, 6, 1)}});
}

TEST(BvhTraversal, NearerChildFirstAndTheFartherPruned) {
  const Scene scene = a_then_b();
  const Bvh bvh = Bvh::build(scene);
  // 0 {1 A, 2 B}
  RecordingTracer tracer;
  const TraversalResult r = bvh.traverse(scene, {{0, 0.5}, {1, 0}}, {}, tracer);
  EXPECT_EQ(r.hit.object, 0);
  EXPECT_EQ(r.hit.t, 1);
  EXPECT_EQ(r.hit.point, (Vec2{1, 0.5}));
  EXPECT_EQ(r.stats.inner_visited, 1);
  EXPECT_EQ(r.stats.leaves_visited, 1);
  EXPECT_EQ(r.stats.object_tests, 1);

  EXPECT_EQ(tracer.start_stack, Ids({0}));
  ASSERT_EQ(tracer.steps.size(), 3u);
  EXPECT_EQ(tracer.steps[0].kind, "node");
  EXPECT_EQ(tracer.steps[0].stack, Ids({2, 1}));
  const BvhNodeEvent& root = tracer.node_events[0];
  ASSERT_EQ(root.children.size(), 2u);
  EXPECT_TRUE(root.children[0].hit);
  EXPECT_EQ(root.children[0].interval.t_enter, 1);
  EXPECT_EQ(root.children[0].interval.t_exit, 2);
  EXPECT_EQ(root.children[1].interval.t_enter, 5);
  EXPECT_EQ(root.pushed, Ids({2, 1}));  // far first: the near one on top
  EXPECT_FALSE(root.best.hit());

  EXPECT_EQ(tracer.steps[1].kind, "leaf");
  const BvhLeafEvent& leaf = tracer.leaf_events[0];
  EXPECT_EQ(leaf.node, 1);
  ASSERT_EQ(leaf.tested.size(), 1u);
  EXPECT_TRUE(leaf.tested[0].hit);
  EXPECT_EQ(leaf.best.object, 0);
  EXPECT_EQ(leaf.accepted, -1);     // B is still on the stack
  EXPECT_FALSE(leaf.stack_blocks);  // ... but begins beyond the hit

  EXPECT_EQ(tracer.steps[2].kind, "prune");
  EXPECT_EQ(tracer.steps[2].node, 2);
  EXPECT_TRUE(tracer.node_events[1].pruned);
  EXPECT_EQ(tracer.node_events[1].interval.t_enter, 5);
  EXPECT_EQ(tracer.node_events[1].best.t, 1);
  EXPECT_TRUE(tracer.done_called);

  // From the right, B is nearer: pushed [A, B], A pruned.
  RecordingTracer back;
  const TraversalResult l = bvh.traverse(scene, {{7, 0.5}, {-1, 0}}, {}, back);
  EXPECT_EQ(l.hit.object, 1);
  EXPECT_EQ(l.hit.t, 1);
  EXPECT_EQ(back.node_events[0].pushed, Ids({1, 2}));
  ASSERT_EQ(back.steps.size(), 3u);
  EXPECT_EQ(back.steps[2].kind, "prune");
  EXPECT_EQ(back.steps[2].node, 1);
}

TEST(BvhTraversal, MissedBoxesAreSkipped) {
  const Scene scene = a_then_b();
  const Bvh bvh = Bvh::build(scene);
  // Above everything: the root's box is missed, nothing is pushed.
  RecordingTracer above;
  const TraversalResult none = bvh.traverse(scene, {{0, 3}, {1, 0}}, {}, above);
  EXPECT_FALSE(none.hit.hit());
  EXPECT_TRUE(above.start_stack.empty());
  EXPECT_TRUE(above.steps.empty());
  EXPECT_EQ(none.stats.inner_visited, 0);

  // Straight down through B: A's box is missed, only B pushed.
  RecordingTracer down;
  const TraversalResult b = bvh.traverse(scene, {{5.5, 3}, {0, -1}}, {}, down);
  EXPECT_EQ(b.hit.object, 1);
  EXPECT_EQ(b.hit.t, 2);
  const BvhNodeEvent& root = down.node_events[0];
  EXPECT_FALSE(root.children[0].hit);
  EXPECT_TRUE(root.children[1].hit);
  EXPECT_EQ(root.pushed, Ids({2}));
  EXPECT_EQ(b.stats.leaves_visited, 1);
  EXPECT_EQ(b.stats.object_tests, 1);
  ASSERT_EQ(down.leaf_events.size(), 1u);
  EXPECT_EQ(down.leaf_events[0].accepted, 1);  // the stack is empty after it
}

// A long diagonal segment whose box is entered first but hit late, and a
// small box B inside that box, hit early.
Scene overlapping() {
  return make_scene(box(0, 0, 9, 2), {{"A", Segment{{1, 0}, {8, 1}}}, {"B", box(3, 0.5, 4, 1.5)}});
}

TEST(BvhTraversal, ExactModeOpensABoxThatBeginsBeforeTheHit) {
  const Scene scene = overlapping();
  const Bvh bvh = Bvh::build(scene);
  const Ray ray{{0, 0.9}, {1, 0}};
  RecordingTracer tracer;
  const TraversalResult r = bvh.traverse(scene, ray, {.mode = TraversalMode::exact}, tracer);
  EXPECT_EQ(r.hit.object, 1);
  EXPECT_EQ(r.hit.t, 3);
  EXPECT_EQ(r.stats.leaves_visited, 2);
  EXPECT_EQ(r.stats.object_tests, 2);
  ASSERT_EQ(tracer.leaf_events.size(), 2u);
  // A's box is entered at t = 1, its segment hit at t = 7.3: B's box, on the
  // stack, begins at t = 3 < 7.3 and is opened.
  EXPECT_EQ(tracer.leaf_events[0].node, 1);
  EXPECT_NEAR(tracer.leaf_events[0].best.t, 7.3, 1e-12);
  EXPECT_TRUE(tracer.leaf_events[0].stack_blocks);
  EXPECT_EQ(tracer.leaf_events[0].accepted, -1);
  EXPECT_EQ(tracer.leaf_events[1].best.object, 1);
  EXPECT_EQ(tracer.leaf_events[1].accepted, 1);

  // Lecture mode: the first leaf with a hit ends it, with the wrong answer.
  RecordingTracer lecture;
  const TraversalResult l = bvh.traverse(scene, ray, {.mode = TraversalMode::lecture}, lecture);
  EXPECT_EQ(l.hit.object, 0);
  EXPECT_NEAR(l.hit.t, 7.3, 1e-12);
  ASSERT_EQ(lecture.leaf_events.size(), 1u);
  EXPECT_EQ(lecture.leaf_events[0].accepted, 0);
  EXPECT_TRUE(lecture.leaf_events[0].stack_blocks);  // B's box begins before the hit
  EXPECT_EQ(l.stats.leaves_visited, 1);
}

TEST(BvhTraversal, MailboxSkipsAnObjectInTwoLeaves) {
  // A hand-made hierarchy with the wide object W in both leaves.
  const Scene scene =
      make_scene(box(0, 0, 10, 2), {{"W", box(0, 0, 10, 1)}, {"S", box(6, 1.5, 7, 2)}});
  TreeModel m;
  m.nodes.resize(3);
  m.nodes[0].cell = box(0, 0, 10, 2);
  m.nodes[0].children = {1, 2};
  m.nodes[1].cell = box(0, 0, 10, 1);
  m.nodes[1].objects = {0};
  m.nodes[2].cell = box(0, 0, 10, 2);
  m.nodes[2].objects = {0, 1};
  const Bvh bvh = Bvh::from_model(m, scene);
  // Straight up from inside W at x = 2: both leaf boxes begin at t = 0. The
  // first gives W at t = 0; the second begins at t = 0 too, so it is not
  // pruned, and W's answer comes from the mailbox.
  const Ray ray{{2, 0.5}, {0, 1}};
  const TraversalResult plain = bvh.traverse(scene, ray, {.mailbox = false});
  const TraversalResult boxed = bvh.traverse(scene, ray, {.mailbox = true});
  EXPECT_EQ(plain.hit.object, 0);
  EXPECT_EQ(boxed.hit.object, 0);
  EXPECT_EQ(plain.stats.object_tests, 3);
  EXPECT_EQ(boxed.stats.object_tests, 2);
  EXPECT_EQ(boxed.stats.mailbox_skips, 1);
}

// A node with many children pushes those the ray meets farthest first, ties
// in the node's order, so that the nearest (ties: the first) is on top.
TEST(BvhTraversal, AWideNodePushesItsChildrenFarthestFirst) {
  // Twelve boxes in a row, listed out of order; boxes 4 and 9 share their
  // span, so the ray enters them at the same t; boxes 2 and 7 lie off the ray.
  const double at[] = {5, 0, 9, 2, 6, 1, 8, 3, 10, 6, 4, 7};
  std::vector<Named> objects;
  for (int i = 0; i < 12; ++i) {
    const double y = i == 2 || i == 7 ? 3 : 0;
    objects.push_back({object_name(i), box(at[i], y, at[i] + 0.5, y + 1)});
  }
  const Scene scene = make_scene(box(0, 0, 11, 4), objects);
  TreeModel m;
  m.nodes.resize(13);
  m.nodes[0].cell = box(0, 0, 11, 4);
  for (int i = 0; i < 12; ++i) {
    m.nodes[0].children.push_back(i + 1);
    m.nodes[i + 1].cell = bounds(scene.objects[i].shape);
    m.nodes[i + 1].objects = {i};
  }
  const Bvh bvh = Bvh::from_model(m, scene);
  RecordingTracer tracer;
  const TraversalResult r = bvh.traverse(scene, {{-1, 0.5}, {1, 0}}, {}, tracer);
  EXPECT_EQ(r.hit.object, 1);
  EXPECT_EQ(r.hit.t, 1);
  const BvhNodeEvent& root = tracer.node_events.at(0);
  ASSERT_EQ(root.children.size(), 12u);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(root.children[i].node, i + 1);
    EXPECT_EQ(root.children[i].hit, i != 2 && i != 7) << i;
  }
  // Farthest first by entry t: 9 (t 11), 7 (9), 12 (8), 10 and 5 (both 7;
  // 5 comes first in the node's order, so it goes above 10), 1 (6), 11 (5),
  // 4 (3), 6 (2), 2 (1) on top.
  EXPECT_EQ(root.pushed, Ids({9, 7, 12, 10, 5, 1, 11, 4, 6, 2}));
  EXPECT_EQ(tracer.steps.at(0).stack, root.pushed);
}

// Deeper than the fixed stack (a chain of 200 levels from a file): the
// traversal falls back to the heap and still finds the nearest hit.
TEST(BvhTraversal, AChainDeeperThanTheFixedStackStillWorks) {
  constexpr int kLevels = 200;
  std::vector<Named> objects;
  for (int i = 0; i < kLevels; ++i)
    objects.push_back({object_name(i), box(i + 0.25, 0, i + 0.75, 1)});
  const Scene scene = make_scene(box(0, 0, kLevels, 1), objects);
  // Inner node k (id 2k) holds objects k.. and has the leaf of object k (id
  // 2k + 1) and the next inner node as children; the last inner node has
  // two leaves.
  TreeModel m;
  m.nodes.resize(2 * kLevels - 1);
  for (int k = 0; k + 1 < kLevels; ++k) {
    TreeNode& inner = m.nodes[2 * k];
    inner.cell = box(k + 0.25, 0, kLevels - 0.25, 1);
    inner.children = {2 * k + 1, 2 * k + 2};
    m.nodes[2 * k + 1].cell = bounds(scene.objects[k].shape);
    m.nodes[2 * k + 1].objects = {k};
  }
  m.nodes[2 * kLevels - 2].cell = bounds(scene.objects[kLevels - 1].shape);
  m.nodes[2 * kLevels - 2].objects = {kLevels - 1};
  const Bvh bvh = Bvh::from_model(m, scene);
  // From the right end leftwards: every level's leaf waits on the stack
  // while the chain is walked down to the nearest object, the last one.
  RecordingTracer tracer;
  const TraversalResult left = bvh.traverse(scene, {{kLevels + 1.0, 0.5}, {-1, 0}}, {}, tracer);
  EXPECT_EQ(left.hit.object, kLevels - 1);
  EXPECT_EQ(left.hit.t, 1.25);
  std::size_t deepest = 0;
  for (const RecordingTracer::Step& step : tracer.steps)
    deepest = std::max(deepest, step.stack.size());
  EXPECT_EQ(deepest, static_cast<std::size_t>(kLevels));
  EXPECT_EQ(left.stats.inner_visited, kLevels - 1);
  EXPECT_EQ(left.stats.leaves_visited, 1);
  // From the left: the first leaf answers.
  const TraversalResult right = bvh.traverse(scene, {{-1, 0.5}, {1, 0}});
  EXPECT_EQ(right.hit.object, 0);
  EXPECT_EQ(right.hit.t, 1.25);
}

TEST(BvhTraversal, RayThroughACornerMeetsTheBox) {
  // A triangle whose vertex is its box's corner, a ray through that corner only.
  const Scene scene = make_scene(
      box(0, 0, 4, 4), {{"T", Polygon{{{1, 1}, {3, 1}, {3, 3}}}}, {"U", box(0, 0, 0.5, 0.5)}});
  const Ray ray{{0, 4}, {3, -1}};  // (0, 4) + 1 * (3, -1) = (3, 3)
  for (BvhBuildMethod method :
       {BvhBuildMethod::bottom_up, BvhBuildMethod::median, BvhBuildMethod::sah}) {
    const Bvh bvh = Bvh::build(scene, {.method = method});
    const BruteForceHit truth = brute_force_closest_hit(scene, ray);
    const TraversalResult r = bvh.traverse(scene, ray);
    EXPECT_EQ(r.hit.object, truth.object);
  }
}

// ---------------------------------------------------------------------------
// Point query

TEST(BvhPointQuery, NearATestsAAndBcdNotBCAndD) {
  const Scene scene = a_and_bcd();
  const Bvh bvh = Bvh::build(scene);
  // 0 {1 A, 2 {3 {4 B, 5 C}, 6 D}}
  const BvhPointQuery near_a = bvh.locate(scene, {1, 1});
  EXPECT_EQ(near_a.objects, Ids({0}));
  EXPECT_EQ(near_a.nodes_tested, Ids({0, 1, 2}));
  EXPECT_EQ(near_a.nodes_entered, Ids({0, 1}));
  EXPECT_EQ(near_a.leaves, Ids({1}));
  EXPECT_EQ(near_a.box_tests, 3);
  EXPECT_EQ(near_a.object_tests, 1);

  const BvhPointQuery in_b = bvh.locate(scene, {10.5, 0.5});
  EXPECT_EQ(in_b.objects, Ids({1}));
  EXPECT_EQ(in_b.nodes_tested, Ids({0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(in_b.nodes_entered, Ids({0, 2, 3, 4}));

  // In BCD's box but in none of the bodies: D's box is tested, D is not.
  const BvhPointQuery gap = bvh.locate(scene, {12.5, 3});
  EXPECT_TRUE(gap.objects.empty());
  EXPECT_EQ(gap.nodes_entered, Ids({0, 2}));
  EXPECT_EQ(gap.object_tests, 0);

  // Outside the root: one box test.
  const BvhPointQuery out = bvh.locate(scene, {20, 20});
  EXPECT_EQ(out.nodes_tested, Ids({0}));
  EXPECT_TRUE(out.nodes_entered.empty());
}

TEST(BvhPointQuery, BoundaryPointsCount) {
  const Scene scene = two_pairs();
  const Bvh bvh = Bvh::build(scene);
  EXPECT_EQ(bvh.locate(scene, {1, 1}).objects, Ids({0}));       // A's corner
  EXPECT_EQ(bvh.locate(scene, {11.5, 10}).objects, Ids({3}));   // D's corner
  EXPECT_TRUE(bvh.locate(scene, {1.25, 0.5}).objects.empty());  // between A and B
}

// ---------------------------------------------------------------------------
// Stats and names

TEST(BvhStatsTest, CountsNodesAreasAndSiblingOverlap) {
  const Scene scene = two_pairs();
  const BvhStats s = bvh_stats(Bvh::build(scene));
  EXPECT_EQ(s.nodes, 7);
  EXPECT_EQ(s.inner, 3);
  EXPECT_EQ(s.leaves, 4);
  EXPECT_EQ(s.depth, 2);
  EXPECT_EQ(s.max_leaf_objects, 1);
  EXPECT_DOUBLE_EQ(s.total_area, 12.5 * 11 + 2.5 + 2.5 + 4 * 1);
  EXPECT_EQ(s.sibling_overlap, 0);
  // Root 137.5: inner 1 * (137.5 + 2.5 + 2.5) / 137.5, leaves 1.5 * 4 / 137.5.
  EXPECT_NEAR(s.sah_cost, (142.5 + 6.0) / 137.5, 1e-12);

  const Scene scene2 = overlapping();
  const BvhStats o = bvh_stats(Bvh::build(scene2));
  EXPECT_DOUBLE_EQ(o.sibling_overlap, 0.5);  // B's box [3, 4] x [0.5, 1.5] in A's [1, 8] x [0, 1]
}

TEST(BvhStatsTest, MethodNames) {
  for (BvhBuildMethod m :
       {BvhBuildMethod::bottom_up, BvhBuildMethod::median, BvhBuildMethod::sah}) {
    BvhBuildMethod back = BvhBuildMethod::sah;
    ASSERT_TRUE(parse_bvh_build_method(to_string(m), back));
    EXPECT_EQ(back, m);
  }
  BvhBuildMethod m = BvhBuildMethod::sah;
  EXPECT_TRUE(parse_bvh_build_method("bottom-up", m));
  EXPECT_EQ(m, BvhBuildMethod::bottom_up);
  EXPECT_FALSE(parse_bvh_build_method("octree", m));
}

}  // namespace
}  // namespace scenetree
