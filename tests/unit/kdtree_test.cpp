// The kD-tree on small hand-made scenes: what each split rule cuts, which
// bodies each leaf gets, the model (ids, labels, stats) and from_model's
// checks; then every case of the lecture's step 6 on a tree with one cut,
// with the case, the reason, the pushes and the answer worked out by hand.
#include <scenetree/structures/kdtree.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <scenetree/core/error.hpp>

#include "support/unit_scene.hpp"

namespace scenetree {
namespace {

using testing::make_scene;
using testing::Named;

std::vector<int> leaf_objects(const KdTree& tree, int node) {
  const KdTree::Node& n = tree.nodes().at(static_cast<std::size_t>(node));
  return {tree.object_refs().begin() + n.first, tree.object_refs().begin() + n.first + n.count};
}

using Ids = std::vector<int>;

// "O7": the id of a generated object (appended, not "O" + string, which
// g++ 12 takes for an overlapping copy).
std::string object_name(int i) {
  std::string name = "O";
  name += std::to_string(i);
  return name;
}

// A (at 1,1), E (at 3,1) in the lower left quarter, B, C, D one per other
// quarter of [0, 8]^2: with midpoint cuts the tree is x = 4; y = 4 on both
// sides; x = 2 where A and E share a quarter.
Scene five_bodies() {
  return make_scene({{0, 0}, {8, 8}}, {{"A", Rect{{1, 1}, {1.5, 1.5}}},
                                       {"B", Rect{{5, 1}, {6, 2}}},
                                       {"C", Rect{{1, 5}, {2, 6}}},
                                       {"D", Rect{{5, 5}, {6, 6}}},
                                       {"E", Rect{{3, 1}, {3.5, 1.5}}}});
}

void expect_inner(const KdTree& tree, int node, int axis, double at, int low, int high) {
  const KdTree::Node& n = tree.nodes().at(static_cast<std::size_t>(node));
  EXPECT_FALSE(n.is_leaf()) << "node " << node;
  EXPECT_EQ(n.axis, axis) << "node " << node;
  EXPECT_EQ(n.at, at) << "node " << node;
  EXPECT_EQ(n.low, low) << "node " << node;
  EXPECT_EQ(n.high, high) << "node " << node;
}

// ---------------------------------------------------------------------------
// Build

TEST(KdBuildMidpoint, AlternatesXThenYThenXAtTheMiddleOfTheCell) {
  const Scene scene = five_bodies();
  const KdTree tree = KdTree::build(scene, {.max_depth = 8, .max_objects = 1});
  // Preorder: 0 x=4 {1 y=4 {2 x=2 {3 A, 4 E}, 5 C}, 6 y=4 {7 B, 8 D}}.
  ASSERT_EQ(tree.nodes().size(), 9u);
  expect_inner(tree, 0, 0, 4, 1, 6);
  expect_inner(tree, 1, 1, 4, 2, 5);
  expect_inner(tree, 2, 0, 2, 3, 4);
  expect_inner(tree, 6, 1, 4, 7, 8);
  EXPECT_EQ(tree.nodes()[2].cell, (Rect{{0, 0}, {4, 4}}));
  EXPECT_EQ(tree.nodes()[3].cell, (Rect{{0, 0}, {2, 4}}));
  EXPECT_EQ(tree.nodes()[4].cell, (Rect{{2, 0}, {4, 4}}));
  EXPECT_EQ(tree.nodes()[5].cell, (Rect{{0, 4}, {4, 8}}));
  EXPECT_EQ(tree.nodes()[8].cell, (Rect{{4, 4}, {8, 8}}));
  EXPECT_EQ(leaf_objects(tree, 3), Ids({0}));
  EXPECT_EQ(leaf_objects(tree, 4), Ids({4}));
  EXPECT_EQ(leaf_objects(tree, 5), Ids({2}));
  EXPECT_EQ(leaf_objects(tree, 7), Ids({1}));
  EXPECT_EQ(leaf_objects(tree, 8), Ids({3}));
  EXPECT_EQ(tree.bounds(), scene.bounds);
}

TEST(KdBuildMidpoint, CutsAtTheMiddleOfAnOffsetCell) {
  // Bounds [2, 12] x [1, 5]: x = 7 at the root, y = 3 below it. A ends on
  // y = 3 (touching the cut), so it lies only in the low half.
  const Scene scene = make_scene({{2, 1}, {12, 5}}, {{"A", Rect{{3, 2}, {4, 3}}},
                                                     {"B", Rect{{3, 3.5}, {4, 4.5}}},
                                                     {"C", Rect{{10, 2}, {11, 3}}}});
  const KdTree tree = KdTree::build(scene, {.max_depth = 8, .max_objects = 1});
  ASSERT_EQ(tree.nodes().size(), 5u);
  expect_inner(tree, 0, 0, 7, 1, 4);
  expect_inner(tree, 1, 1, 3, 2, 3);
  EXPECT_EQ(leaf_objects(tree, 2), Ids({0}));
  EXPECT_EQ(leaf_objects(tree, 3), Ids({1}));
  EXPECT_EQ(leaf_objects(tree, 4), Ids({2}));
}

TEST(KdBuildMedian, CutsAtTheMedianOfTheCentresAlternatingAxes) {
  // Centres: L1 (1, 1), L2 (1, 3), M (3, 9.5), R1 (9, 1), R2 (9, 7).
  // Root, x: [1, 1, 3, 9, 9] -> 3 (the midpoint would be 5).
  // Low child {L1, L2, M}, y: [1, 3, 9.5] -> 3. High child {M, R1, R2}, y: [1, 7, 9.5] -> 7.
  const Scene scene = make_scene({{0, 0}, {10, 10}}, {{"L1", Rect{{0, 0}, {2, 2}}},
                                                      {"L2", Rect{{0, 2}, {2, 4}}},
                                                      {"M", Segment{{3, 9}, {3, 10}}},
                                                      {"R1", Rect{{8, 0}, {10, 2}}},
                                                      {"R2", Rect{{8, 6}, {10, 8}}}});
  const KdTree tree =
      KdTree::build(scene, {.max_depth = 2, .max_objects = 1, .split = KdSplitRule::median});
  ASSERT_EQ(tree.nodes().size(), 7u);
  expect_inner(tree, 0, 0, 3, 1, 4);
  expect_inner(tree, 1, 1, 3, 2, 3);
  expect_inner(tree, 4, 1, 7, 5, 6);
  // The segment M on x = 3 touches both sides of the root's cut.
  EXPECT_EQ(leaf_objects(tree, 2), Ids({0, 1}));  // [0,3]x[0,3]: L2 reaches below y = 3
  EXPECT_EQ(leaf_objects(tree, 3), Ids({1, 2}));  // [0,3]x[3,10]
  EXPECT_EQ(leaf_objects(tree, 5), Ids({3, 4}));  // [3,10]x[0,7]
  EXPECT_EQ(leaf_objects(tree, 6), Ids({2, 4}));  // [3,10]x[7,10]
}

TEST(KdBuildSah, ReturnsALeafWhenNoCutIsCheaper) {
  // Two bodies filling the cell: every cut keeps both on both sides, so a cut
  // costs 1 + 1.5 * 2 * 60 / 40 = 5.5 against 1.5 * 2 = 3 for the leaf.
  const Scene scene = make_scene({{0, 0}, {10, 10}},
                                 {{"A", Rect{{0, 0}, {10, 10}}}, {"B", Rect{{0, 0}, {10, 10}}}});
  const KdTree tree =
      KdTree::build(scene, {.max_depth = 8, .max_objects = 1, .split = KdSplitRule::sah});
  ASSERT_EQ(tree.nodes().size(), 1u);
  EXPECT_TRUE(tree.nodes()[0].is_leaf());
  EXPECT_EQ(leaf_objects(tree, 0), Ids({0, 1}));
}

TEST(KdBuildSah, CutsBetweenTwoFarApartClusters) {
  // A wide cell [0, 32] x [0, 4], two bodies at each end. A cut x = k with
  // 2 <= k <= 28 costs 1 + 1.5 * (2 * per(L) + 2 * per(R)) / per(B)
  // = 1 + 1.5 * 2 * 80 / 72 = 4.33 against 6 for the leaf; every cut in y
  // keeps at least one side full (>= 6.67).
  const Scene scene = make_scene({{0, 0}, {32, 4}}, {{"A", Rect{{0, 0}, {2, 1}}},
                                                     {"B", Rect{{0, 3}, {2, 4}}},
                                                     {"C", Rect{{28, 0}, {32, 1}}},
                                                     {"D", Rect{{28, 3}, {32, 4}}}});
  const KdTree tree =
      KdTree::build(scene, {.max_depth = 1, .max_objects = 1, .split = KdSplitRule::sah});
  ASSERT_EQ(tree.nodes().size(), 3u);
  const KdTree::Node& root = tree.nodes()[0];
  EXPECT_EQ(root.axis, 0);
  EXPECT_GE(root.at, 2.0);
  EXPECT_LE(root.at, 28.0);
  EXPECT_EQ(leaf_objects(tree, root.low), Ids({0, 1}));
  EXPECT_EQ(leaf_objects(tree, root.high), Ids({2, 3}));
}

TEST(KdBuildSah, ChoosesTheAxisByCostNotByAlternation) {
  // The same scene transposed: the root cuts y, where midpoint would cut x.
  const Scene scene = make_scene({{0, 0}, {4, 32}}, {{"A", Rect{{0, 0}, {1, 2}}},
                                                     {"B", Rect{{3, 0}, {4, 2}}},
                                                     {"C", Rect{{0, 28}, {1, 32}}},
                                                     {"D", Rect{{3, 28}, {4, 32}}}});
  const KdTree tree =
      KdTree::build(scene, {.max_depth = 1, .max_objects = 1, .split = KdSplitRule::sah});
  ASSERT_EQ(tree.nodes().size(), 3u);
  const KdTree::Node& root = tree.nodes()[0];
  EXPECT_EQ(root.axis, 1);
  EXPECT_GE(root.at, 2.0);
  EXPECT_LE(root.at, 28.0);
  EXPECT_EQ(leaf_objects(tree, root.low), Ids({0, 1}));
  EXPECT_EQ(leaf_objects(tree, root.high), Ids({2, 3}));
}

TEST(KdBuild, MaxDepthZeroGivesOneLeafWithEveryBody) {
  const Scene scene = five_bodies();
  const KdTree tree = KdTree::build(scene, {.max_depth = 0, .max_objects = 1});
  ASSERT_EQ(tree.nodes().size(), 1u);
  EXPECT_TRUE(tree.nodes()[0].is_leaf());
  EXPECT_EQ(leaf_objects(tree, 0), Ids({0, 1, 2, 3, 4}));
  EXPECT_EQ(tree.to_model(scene).nodes[0].label, "A,B,C,D,E");
}

TEST(KdBuild, MaxObjectsStopsSplitting) {
  const Scene scene = five_bodies();
  // At most 2 per leaf: the root (5 bodies) and its low child (A, C, E) are
  // cut; {A, E}, {C} and {B, D} are leaves.
  const KdTree two = KdTree::build(scene, {.max_depth = 8, .max_objects = 2});
  ASSERT_EQ(two.nodes().size(), 5u);
  expect_inner(two, 0, 0, 4, 1, 4);
  expect_inner(two, 1, 1, 4, 2, 3);
  EXPECT_EQ(leaf_objects(two, 2), Ids({0, 4}));
  EXPECT_EQ(leaf_objects(two, 3), Ids({2}));
  EXPECT_EQ(leaf_objects(two, 4), Ids({1, 3}));
  // At most 5: the root is already a leaf.
  EXPECT_EQ(KdTree::build(scene, {.max_depth = 8, .max_objects = 5}).nodes().size(), 1u);
}

TEST(KdBuild, LeafObjectsFollowTheOverlapRule) {
  // One cut x = 4. A (a rect) and C (a circle) only touch the cut from the
  // left, so they stay out of the right half; the segment S and the zero-area
  // rect Z touch it, so they lie in both; the triangle P has its edge on the
  // cut and lies only on the right.
  const Scene scene = make_scene({{0, 0}, {8, 8}}, {{"A", Rect{{2, 1}, {4, 2}}},
                                                    {"S", Segment{{4, 5}, {6, 6}}},
                                                    {"C", Circle{{2, 6}, 2}},
                                                    {"Z", Rect{{4, 3}, {4, 4}}},
                                                    {"P", Polygon{{{4, 0}, {7, 1}, {4, 2}}}}});
  const KdTree tree = KdTree::build(scene, {.max_depth = 1, .max_objects = 0});
  ASSERT_EQ(tree.nodes().size(), 3u);
  EXPECT_EQ(leaf_objects(tree, 1), Ids({0, 1, 2, 3}));
  EXPECT_EQ(leaf_objects(tree, 2), Ids({1, 3, 4}));
  const TreeModel model = tree.to_model(scene);
  EXPECT_EQ(model.nodes[1].label, "A,S,C,Z");
  EXPECT_EQ(model.nodes[2].label, "S,Z,P");
}

TEST(KdBuild, BodiesOutsideTheBoundsAreInNoLeaf) {
  const Scene scene = make_scene(
      {{0, 0}, {8, 8}},
      {{"A", Rect{{1, 1}, {2, 2}}}, {"OUT", Rect{{9, 1}, {10, 2}}}, {"B", Rect{{5, 1}, {6, 2}}}});
  const KdTree tree = KdTree::build(scene, {.max_depth = 8, .max_objects = 1});
  ASSERT_EQ(tree.nodes().size(), 3u);
  EXPECT_EQ(leaf_objects(tree, 1), Ids({0}));
  EXPECT_EQ(leaf_objects(tree, 2), Ids({2}));
}

TEST(KdBuild, SceneWithoutObjectsIsOneEmptyLeaf) {
  const Scene scene = make_scene({{0, 0}, {8, 8}}, {});
  const KdTree tree = KdTree::build(scene, {.max_depth = 8, .max_objects = 0});
  ASSERT_EQ(tree.nodes().size(), 1u);
  EXPECT_EQ(tree.nodes()[0].count, 0);
  EXPECT_EQ(tree.to_model(scene).nodes[0].label, kEmptyLeafLabel);
  const TraversalResult r = tree.traverse(scene, {{1, 1}, {1, 0}});
  EXPECT_FALSE(r.hit.hit());
  EXPECT_EQ(r.stats.leaves_visited, 1);
  EXPECT_EQ(r.stats.object_tests, 0);
}

TEST(KdBuild, NodeIdsArePreorderWithTheLowChildNext) {
  const KdTree tree = KdTree::build(five_bodies(), {.max_depth = 8, .max_objects = 1});
  for (std::size_t i = 0; i < tree.nodes().size(); ++i) {
    const KdTree::Node& n = tree.nodes()[i];
    if (n.is_leaf()) continue;
    EXPECT_EQ(n.low, static_cast<int>(i) + 1) << "node " << i;
    EXPECT_GT(n.high, n.low) << "node " << i;
  }
  // The high child follows the whole low subtree: 1 + 5 nodes, 2 + 3, 3 + 1.
  EXPECT_EQ(tree.nodes()[0].high, 6);
  EXPECT_EQ(tree.nodes()[1].high, 5);
  EXPECT_EQ(tree.nodes()[2].high, 4);
}

// ---------------------------------------------------------------------------
// The model

TEST(KdModel, LabelsInnerNodesInPreorderAndLeavesByTheirBodies) {
  const Scene scene = five_bodies();
  const TreeModel model = KdTree::build(scene, {.max_depth = 8, .max_objects = 1}).to_model(scene);
  EXPECT_EQ(model.structure, StructureKind::kdtree);
  EXPECT_EQ(model.bounds, scene.bounds);
  ASSERT_EQ(model.nodes.size(), 9u);
  const std::vector<std::string> labels = {"1", "2", "3", "A", "E", "C", "4", "B", "D"};
  const std::vector<int> parents = {-1, 0, 1, 2, 2, 1, 0, 6, 6};
  const std::vector<int> depths = {0, 1, 2, 3, 3, 2, 1, 2, 2};
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    EXPECT_EQ(model.nodes[i].id, static_cast<int>(i));
    EXPECT_EQ(model.nodes[i].label, labels[i]) << "node " << i;
    EXPECT_EQ(model.nodes[i].parent, parents[i]) << "node " << i;
    EXPECT_EQ(model.nodes[i].depth, depths[i]) << "node " << i;
  }
  ASSERT_TRUE(model.nodes[2].split.has_value());
  EXPECT_EQ(model.nodes[2].split->axis, 0);
  EXPECT_EQ(model.nodes[2].split->at, 2.0);
  EXPECT_EQ(model.nodes[6].children, Ids({7, 8}));
  EXPECT_EQ(model.nodes[4].objects, Ids({4}));
  EXPECT_EQ(model.nodes[4].cell, (Rect{{2, 0}, {4, 4}}));
  EXPECT_FALSE(model.nodes[4].split.has_value());
}

TEST(KdModel, EmptyLeafIsLabelledWithTheEmptySet) {
  // A and B both on the left of x = 4: the right half is an empty leaf.
  const Scene scene =
      make_scene({{0, 0}, {8, 8}}, {{"A", Rect{{1, 1}, {2, 2}}}, {"B", Rect{{1, 5}, {2, 6}}}});
  const TreeModel model = KdTree::build(scene, {.max_depth = 8, .max_objects = 1}).to_model(scene);
  ASSERT_EQ(model.nodes.size(), 5u);
  EXPECT_EQ(model.nodes[0].label, "1");
  EXPECT_EQ(model.nodes[1].label, "2");
  EXPECT_EQ(model.nodes[2].label, "A");
  EXPECT_EQ(model.nodes[3].label, "B");
  EXPECT_EQ(model.nodes[4].label, "\xE2\x88\x85");
  EXPECT_EQ(model.nodes[4].label, kEmptyLeafLabel);

  const TreeStats stats = compute_stats(model, 2);
  EXPECT_EQ(stats.nodes, 5);
  EXPECT_EQ(stats.inner, 2);
  EXPECT_EQ(stats.leaves, 3);
  EXPECT_EQ(stats.empty_leaves, 1);
  EXPECT_EQ(stats.references, 2);
  EXPECT_EQ(stats.cut_objects, 0);
  EXPECT_EQ(stats.depth, 2);
}

TEST(KdModel, StatsCountReferencesAndCutObjects) {
  // The overlap-rule scene: leaves {A, S, C, Z} and {S, Z, P}.
  const Scene scene = make_scene({{0, 0}, {8, 8}}, {{"A", Rect{{2, 1}, {4, 2}}},
                                                    {"S", Segment{{4, 5}, {6, 6}}},
                                                    {"C", Circle{{2, 6}, 2}},
                                                    {"Z", Rect{{4, 3}, {4, 4}}},
                                                    {"P", Polygon{{{4, 0}, {7, 1}, {4, 2}}}}});
  const TreeModel model = KdTree::build(scene, {.max_depth = 1, .max_objects = 0}).to_model(scene);
  const TreeStats stats = compute_stats(model, 5);
  EXPECT_EQ(stats.nodes, 3);
  EXPECT_EQ(stats.inner, 1);
  EXPECT_EQ(stats.leaves, 2);
  EXPECT_EQ(stats.empty_leaves, 0);
  EXPECT_EQ(stats.references, 7);
  EXPECT_EQ(stats.cut_objects, 2);  // S and Z
  EXPECT_EQ(stats.depth, 1);
}

TEST(KdModel, StatsCountABodyInThreeLeavesAsOneCutObject) {
  TreeModel model;
  model.structure = StructureKind::kdtree;
  model.nodes.resize(5);
  model.nodes[0].children = {1, 2};
  model.nodes[2].children = {3, 4};
  model.nodes[1].depth = 1;
  model.nodes[2].depth = 1;
  model.nodes[3].depth = 2;
  model.nodes[4].depth = 2;
  model.nodes[1].objects = {0, 1};
  model.nodes[3].objects = {0};
  model.nodes[4].objects = {0, 2};
  const TreeStats stats = compute_stats(model, 3);
  EXPECT_EQ(stats.nodes, 5);
  EXPECT_EQ(stats.inner, 2);
  EXPECT_EQ(stats.leaves, 3);
  EXPECT_EQ(stats.empty_leaves, 0);
  EXPECT_EQ(stats.references, 5);
  EXPECT_EQ(stats.cut_objects, 1);
  EXPECT_EQ(stats.depth, 2);
}

// ---------------------------------------------------------------------------
// from_model

// Bounds [0, 8]^2; A in the lower left, B in the upper right, C across x = 4.
Scene three_bodies() {
  return make_scene(
      {{0, 0}, {8, 8}},
      {{"A", Rect{{1, 1}, {2, 2}}}, {"B", Rect{{5, 5}, {6, 6}}}, {"C", Rect{{3, 3}, {5, 4}}}});
}

// 0: x = 4 {1: y = 4 {2: leaf, 3: leaf}, 4: leaf}, with wrong cells on purpose.
TreeModel hand_model() {
  TreeModel model;
  model.structure = StructureKind::kdtree;
  model.bounds = {{0, 0}, {8, 8}};
  model.nodes.resize(5);
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    model.nodes[i].id = static_cast<int>(i);
    model.nodes[i].cell = {{100, 100}, {101, 101}};
  }
  model.nodes[0].split = AxisSplit{0, 4};
  model.nodes[0].children = {1, 4};
  model.nodes[1].split = AxisSplit{1, 4};
  model.nodes[1].children = {2, 3};
  model.nodes[1].parent = 0;
  model.nodes[4].parent = 0;
  model.nodes[2].parent = 1;
  model.nodes[3].parent = 1;
  model.nodes[2].objects = {0};
  return model;
}

std::string input_error(const TreeModel& model, const Scene& scene,
                        const std::vector<bool>& given = {}) {
  try {
    (void)KdTree::from_model(model, scene, given);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

TEST(KdFromModel, CellsAreRecomputedFromTheBoundsAndTheCuts) {
  const KdTree tree = KdTree::from_model(hand_model(), three_bodies());
  ASSERT_EQ(tree.nodes().size(), 5u);
  EXPECT_EQ(tree.nodes()[0].cell, (Rect{{0, 0}, {8, 8}}));
  EXPECT_EQ(tree.nodes()[1].cell, (Rect{{0, 0}, {4, 8}}));
  EXPECT_EQ(tree.nodes()[2].cell, (Rect{{0, 0}, {4, 4}}));
  EXPECT_EQ(tree.nodes()[3].cell, (Rect{{0, 4}, {4, 8}}));
  EXPECT_EQ(tree.nodes()[4].cell, (Rect{{4, 0}, {8, 8}}));
  expect_inner(tree, 0, 0, 4, 1, 4);
  expect_inner(tree, 1, 1, 4, 2, 3);
}

TEST(KdFromModel, ListedObjectsAreKeptAsGiven) {
  // Everything given: node 2 keeps {A} although C reaches into its cell too,
  // node 4 stays empty although B and C lie in it.
  const KdTree tree = KdTree::from_model(hand_model(), three_bodies());
  EXPECT_EQ(leaf_objects(tree, 2), Ids({0}));
  EXPECT_EQ(leaf_objects(tree, 3), Ids({}));
  EXPECT_EQ(leaf_objects(tree, 4), Ids({}));
}

TEST(KdFromModel, LeavesWithoutListedObjectsGetThemByTheOverlapRule) {
  const std::vector<bool> given = {false, false, true, false, false};
  const KdTree tree = KdTree::from_model(hand_model(), three_bodies(), given);
  EXPECT_EQ(leaf_objects(tree, 2), Ids({0}));     // given
  EXPECT_EQ(leaf_objects(tree, 3), Ids({}));      // [0,4]x[4,8]: C only touches y = 4
  EXPECT_EQ(leaf_objects(tree, 4), Ids({1, 2}));  // [4,8]x[0,8]: B and C
  EXPECT_EQ(tree.to_model(three_bodies()).nodes[4].label, "B,C");
}

TEST(KdFromModel, RoundTripOfABuiltTreeKeepsEveryNode) {
  const Scene scene = five_bodies();
  const KdTree built = KdTree::build(scene, {.max_depth = 8, .max_objects = 1});
  const KdTree again = KdTree::from_model(built.to_model(scene), scene);
  ASSERT_EQ(again.nodes().size(), built.nodes().size());
  for (std::size_t i = 0; i < built.nodes().size(); ++i) {
    const KdTree::Node& a = built.nodes()[i];
    const KdTree::Node& b = again.nodes()[i];
    EXPECT_EQ(a.cell, b.cell) << "node " << i;
    EXPECT_EQ(a.axis, b.axis) << "node " << i;
    EXPECT_EQ(a.low, b.low) << "node " << i;
    EXPECT_EQ(a.high, b.high) << "node " << i;
    if (a.is_leaf())
      EXPECT_EQ(leaf_objects(built, static_cast<int>(i)), leaf_objects(again, static_cast<int>(i)));
    else
      EXPECT_EQ(a.at, b.at) << "node " << i;
  }
}

TEST(KdFromModel, CutOnTheCellsEdgeIsAccepted) {
  TreeModel model = hand_model();
  model.nodes[1].split = AxisSplit{1, 8};  // y = 8: the top edge of [0,4]x[0,8]
  const KdTree tree = KdTree::from_model(model, three_bodies());
  EXPECT_EQ(tree.nodes()[3].cell, (Rect{{0, 8}, {4, 8}}));
}

TEST(KdFromModel, CutOutsideTheCellIsAnInputError) {
  TreeModel root_outside = hand_model();
  root_outside.nodes[0].split = AxisSplit{0, 9};
  EXPECT_EQ(input_error(root_outside, three_bodies()), "the cut lies outside the node's cell");
  // Node 1's cell is [0, 4] in x: x = 5 lies in the root's cell but not in node 1's.
  TreeModel inner_outside = hand_model();
  inner_outside.nodes[1].split = AxisSplit{0, 5};
  EXPECT_EQ(input_error(inner_outside, three_bodies()), "the cut lies outside the node's cell");
  TreeModel below = hand_model();
  below.nodes[1].split = AxisSplit{1, -0.5};
  EXPECT_EQ(input_error(below, three_bodies()), "the cut lies outside the node's cell");
}

TEST(KdFromModel, InnerNodeWithOneChildIsAnInputError) {
  TreeModel model = hand_model();
  model.nodes[1].children = {2};
  EXPECT_EQ(input_error(model, three_bodies()),
            "a kD-tree inner node needs a split and two children");
  TreeModel no_split = hand_model();
  no_split.nodes[1].split.reset();
  EXPECT_EQ(input_error(no_split, three_bodies()),
            "a kD-tree inner node needs a split and two children");
}

TEST(KdFromModel, BadObjectIndexIsAnInputError) {
  TreeModel too_big = hand_model();
  too_big.nodes[3].objects = {3};  // the scene has objects 0..2
  EXPECT_EQ(input_error(too_big, three_bodies()),
            "leaf refers to an object that is not in the scene");
  TreeModel negative = hand_model();
  negative.nodes[2].objects = {-1};
  EXPECT_EQ(input_error(negative, three_bodies()),
            "leaf refers to an object that is not in the scene");
}

TEST(KdFromModel, OtherMalformedTreesAreInputErrors) {
  EXPECT_EQ(input_error(TreeModel{}, three_bodies()), "the tree has no nodes");
  TreeModel axis = hand_model();
  axis.nodes[0].split = AxisSplit{2, 4};
  EXPECT_EQ(input_error(axis, three_bodies()), "split axis must be x or y");
  TreeModel backwards = hand_model();
  backwards.nodes[1].children = {0, 3};
  EXPECT_EQ(input_error(backwards, three_bodies()),
            "children must follow their parent in preorder");
  TreeModel beyond = hand_model();
  beyond.nodes[1].children = {2, 5};
  EXPECT_EQ(input_error(beyond, three_bodies()), "children must follow their parent in preorder");
}

// ---------------------------------------------------------------------------
// Traversal: one cut x = 5 in [0, 10]^2, node 1 = low leaf, node 2 = high leaf.

// Records what the traversal reports, with the stack after each event.
struct EventLog {
  static constexpr bool enabled = true;

  std::vector<StackEntry> start_stack;
  bool started = false;
  std::vector<KdInnerEvent> inner;
  std::vector<std::vector<StackEntry>> inner_stacks;
  std::vector<LeafEvent> leaves;
  std::vector<std::vector<StackEntry>> leaf_stacks;
  bool finished = false;
  RayHit result;
  TraversalStats stats;

  void start(std::span<const StackEntry> s) {
    started = true;
    start_stack.assign(s.begin(), s.end());
  }
  void kd_inner(const KdInnerEvent& e, std::span<const StackEntry> s) {
    inner.push_back(e);
    inner_stacks.emplace_back(s.begin(), s.end());
  }
  void leaf(const LeafEvent& e, std::span<const StackEntry> s) {
    leaves.push_back(e);
    leaf_stacks.emplace_back(s.begin(), s.end());
  }
  void done(const RayHit& hit, const TraversalStats& s) {
    finished = true;
    result = hit;
    stats = s;
  }
};

const Rect kBounds{{0, 0}, {10, 10}};

// Builds the one-cut tree over a (left of x = 5) and b (right of it).
KdTree one_cut(const Scene& scene) {
  KdTree tree = KdTree::build(scene, {.max_depth = 1, .max_objects = 1});
  EXPECT_EQ(tree.nodes().size(), 3u);
  if (tree.nodes().size() == 3u) {
    EXPECT_EQ(tree.nodes()[0].axis, 0);
    EXPECT_EQ(tree.nodes()[0].at, 5.0);
  }
  return tree;
}

TraversalOptions exact_mode(bool mailbox = false) {
  return {TraversalMode::exact, mailbox};
}
TraversalOptions lecture_mode(bool mailbox = false) {
  return {TraversalMode::lecture, mailbox};
}

void expect_entry(const StackEntry& e, int node, double t_enter, double t_exit) {
  EXPECT_EQ(e.node, node);
  EXPECT_EQ(e.interval.t_enter, t_enter) << "node " << node;
  EXPECT_EQ(e.interval.t_exit, t_exit) << "node " << node;
}

void expect_hit(const RayHit& hit, int object, double t, Vec2 point) {
  EXPECT_EQ(hit.object, object);
  EXPECT_EQ(hit.t, t);
  EXPECT_EQ(hit.point, point);
}

TEST(KdTraversal, CutBetweenEntryAndExitPushesFarThenNear) {
  // 6.3. Ray y = 5 from x = 0.5: the root cell gives [0, 9.5], P at t = 4.5.
  const Scene scene =
      make_scene(kBounds, {{"A", Rect{{1, 4}, {2, 6}}}, {"B", Rect{{7, 4}, {8, 6}}}});
  const KdTree tree = one_cut(scene);
  for (const TraversalOptions& options : {exact_mode(), lecture_mode()}) {
    EventLog log;
    const TraversalResult r = tree.traverse(scene, {{0.5, 5}, {1, 0}}, options, log);
    ASSERT_EQ(log.start_stack.size(), 1u);
    expect_entry(log.start_stack[0], 0, 0, 9.5);
    ASSERT_EQ(log.inner.size(), 1u);
    const KdInnerEvent& e = log.inner[0];
    EXPECT_EQ(e.node, 0);
    EXPECT_EQ(e.interval.t_enter, 0.0);
    EXPECT_EQ(e.interval.t_exit, 9.5);
    EXPECT_EQ(e.t_split, 4.5);
    EXPECT_EQ(e.kd_case, KdCase::both);
    EXPECT_EQ(e.reason, KdCaseReason::between);
    EXPECT_EQ(e.near_child, 1);
    EXPECT_EQ(e.far_child, 2);
    EXPECT_EQ(e.pushed, Ids({2, 1}));
    ASSERT_EQ(log.inner_stacks[0].size(), 2u);
    expect_entry(log.inner_stacks[0][0], 2, 4.5, 9.5);  // bottom: the far child
    expect_entry(log.inner_stacks[0][1], 1, 0, 4.5);    // top: the near child
    // Leaf A: hit at x = 1, t = 0.5, inside [0, 4.5]: accepted.
    ASSERT_EQ(log.leaves.size(), 1u);
    const LeafEvent& leaf = log.leaves[0];
    EXPECT_EQ(leaf.node, 1);
    ASSERT_EQ(leaf.tested.size(), 1u);
    EXPECT_EQ(leaf.tested[0].object, 0);
    EXPECT_TRUE(leaf.tested[0].hit);
    EXPECT_EQ(leaf.tested[0].t, 0.5);
    EXPECT_EQ(leaf.accepted, 0);
    EXPECT_FALSE(leaf.best_outside_cell);
    EXPECT_FALSE(leaf.stack_blocks);
    ASSERT_EQ(log.leaf_stacks[0].size(), 1u);
    EXPECT_EQ(log.leaf_stacks[0][0].node, 2);
    expect_hit(r.hit, 0, 0.5, {1, 5});
    EXPECT_TRUE(log.finished);
    expect_hit(log.result, 0, 0.5, {1, 5});
    EXPECT_EQ(r.stats.inner_visited, 1);
    EXPECT_EQ(r.stats.leaves_visited, 1);
    EXPECT_EQ(r.stats.object_tests, 1);
    EXPECT_EQ(r.stats.mailbox_skips, 0);
  }
}

TEST(KdTraversal, CutBeyondTheExitPushesOnlyTheNearChild) {
  // 6.1. From (1, 9) up-right: the ray leaves the root cell through y = 10
  // at t = 1, before it reaches x = 5 (t = 4).
  const Scene scene =
      make_scene(kBounds, {{"A", Rect{{1.5, 9}, {3, 10}}}, {"B", Rect{{7, 4}, {8, 6}}}});
  const KdTree tree = one_cut(scene);
  EventLog log;
  const TraversalResult r = tree.traverse(scene, {{1, 9}, {1, 1}}, exact_mode(), log);
  ASSERT_EQ(log.inner.size(), 1u);
  const KdInnerEvent& e = log.inner[0];
  EXPECT_EQ(e.interval.t_enter, 0.0);
  EXPECT_EQ(e.interval.t_exit, 1.0);
  EXPECT_EQ(e.t_split, 4.0);
  EXPECT_EQ(e.kd_case, KdCase::near);
  EXPECT_EQ(e.reason, KdCaseReason::beyond_far);
  EXPECT_EQ(e.near_child, 1);
  EXPECT_EQ(e.pushed, Ids({1}));
  ASSERT_EQ(log.inner_stacks[0].size(), 1u);
  expect_entry(log.inner_stacks[0][0], 1, 0, 1);
  // A is entered at x = 1.5: t = 0.5, the point (1.5, 9.5).
  expect_hit(r.hit, 0, 0.5, {1.5, 9.5});
  EXPECT_EQ(r.stats.leaves_visited, 1);
}

TEST(KdTraversal, CutBeforeTheEntryPushesOnlyTheFarChild) {
  // 6.2. From (3, -6) up-right: x = 5 is crossed at t = 2 (below the cell),
  // the cell is entered at t = 6 through (9, 0) and left at t = 7.
  const Scene scene =
      make_scene(kBounds, {{"A", Rect{{1, 1}, {2, 2}}}, {"B", Rect{{8, 0}, {10, 2}}}});
  const KdTree tree = one_cut(scene);
  for (const TraversalOptions& options : {exact_mode(), lecture_mode()}) {
    EventLog log;
    const TraversalResult r = tree.traverse(scene, {{3, -6}, {1, 1}}, options, log);
    ASSERT_EQ(log.inner.size(), 1u);
    const KdInnerEvent& e = log.inner[0];
    EXPECT_EQ(e.interval.t_enter, 6.0);
    EXPECT_EQ(e.interval.t_exit, 7.0);
    EXPECT_EQ(e.t_split, 2.0);
    EXPECT_EQ(e.kd_case, KdCase::far);
    EXPECT_EQ(e.reason, KdCaseReason::before_near);
    EXPECT_EQ(e.near_child, 1);  // the origin's side, although the ray never enters it
    EXPECT_EQ(e.far_child, 2);
    EXPECT_EQ(e.pushed, Ids({2}));
    ASSERT_EQ(log.inner_stacks[0].size(), 1u);
    expect_entry(log.inner_stacks[0][0], 2, 6, 7);
    expect_hit(r.hit, 1, 6, {9, 0});
    EXPECT_EQ(r.stats.object_tests, 1);
  }
}

TEST(KdTraversal, CutBehindTheOriginPushesOnlyTheNearChildInBothModes) {
  // From (6, 5) rightwards: x = 5 is met at t = -1, behind the origin.
  const Scene scene =
      make_scene(kBounds, {{"A", Rect{{1, 4}, {2, 6}}}, {"B", Rect{{7, 4}, {8, 6}}}});
  const KdTree tree = one_cut(scene);
  for (const TraversalOptions& options : {exact_mode(), lecture_mode()}) {
    EventLog log;
    const TraversalResult r = tree.traverse(scene, {{6, 5}, {1, 0}}, options, log);
    ASSERT_EQ(log.inner.size(), 1u);
    const KdInnerEvent& e = log.inner[0];
    EXPECT_EQ(e.interval.t_enter, 0.0);
    EXPECT_EQ(e.interval.t_exit, 4.0);
    EXPECT_EQ(e.t_split, -1.0);
    EXPECT_EQ(e.kd_case, KdCase::near);
    EXPECT_EQ(e.reason, KdCaseReason::behind_origin);
    EXPECT_EQ(e.near_child, 2);
    EXPECT_EQ(e.far_child, 1);
    EXPECT_EQ(e.pushed, Ids({2}));
    expect_hit(r.hit, 1, 1, {7, 5});
    EXPECT_EQ(r.stats.object_tests, 1);  // A is never tested
  }
}

TEST(KdTraversal, CutBehindAnOriginOutsideTheCell) {
  // From (6, -3) up-right: x = 5 at t = -1; the cell is [3, 4] on the ray.
  const Scene scene =
      make_scene(kBounds, {{"A", Rect{{1, 4}, {2, 6}}}, {"B", Rect{{7, 4}, {8, 6}}}});
  const KdTree tree = one_cut(scene);
  EventLog log;
  const TraversalResult r = tree.traverse(scene, {{6, -3}, {1, 1}}, exact_mode(), log);
  ASSERT_EQ(log.inner.size(), 1u);
  EXPECT_EQ(log.inner[0].interval.t_enter, 3.0);
  EXPECT_EQ(log.inner[0].interval.t_exit, 4.0);
  EXPECT_EQ(log.inner[0].reason, KdCaseReason::behind_origin);
  EXPECT_EQ(log.inner[0].pushed, Ids({2}));
  EXPECT_FALSE(r.hit.hit());
}

TEST(KdTraversal, RayParallelToTheCutPushesOnlyTheNearChild) {
  // Up x = 2 from y = -1: the cell gives [1, 11]; there is no P.
  const Scene scene =
      make_scene(kBounds, {{"A", Rect{{1, 4}, {3, 6}}}, {"B", Rect{{7, 4}, {8, 6}}}});
  const KdTree tree = one_cut(scene);
  for (const TraversalOptions& options : {exact_mode(), lecture_mode()}) {
    EventLog log;
    const TraversalResult r = tree.traverse(scene, {{2, -1}, {0, 1}}, options, log);
    ASSERT_EQ(log.inner.size(), 1u);
    const KdInnerEvent& e = log.inner[0];
    EXPECT_EQ(e.interval.t_enter, 1.0);
    EXPECT_EQ(e.interval.t_exit, 11.0);
    EXPECT_FALSE(e.t_split.has_value());
    EXPECT_EQ(e.kd_case, KdCase::near);
    EXPECT_EQ(e.reason, KdCaseReason::parallel);
    EXPECT_EQ(e.near_child, 1);
    EXPECT_EQ(e.pushed, Ids({1}));
    expect_hit(r.hit, 0, 5, {2, 4});
  }
}

TEST(KdTraversal, RayAlongTheCutVisitsBothChildrenInExactMode) {
  // Up the cut x = 5 itself. A (left) touches it at y = 4..6, B (right) at
  // y = 2..3: B is nearer (t = 3) than A (t = 5).
  const Scene scene =
      make_scene(kBounds, {{"A", Rect{{1, 4}, {5, 6}}}, {"B", Rect{{5, 2}, {8, 3}}}});
  const KdTree tree = one_cut(scene);
  EventLog log;
  const TraversalResult r = tree.traverse(scene, {{5, -1}, {0, 1}}, exact_mode(), log);
  ASSERT_EQ(log.inner.size(), 1u);
  const KdInnerEvent& e = log.inner[0];
  EXPECT_FALSE(e.t_split.has_value());
  EXPECT_EQ(e.kd_case, KdCase::both);
  EXPECT_EQ(e.reason, KdCaseReason::along_cut);
  EXPECT_EQ(e.near_child, 1);  // direction x = 0: the low side
  EXPECT_EQ(e.far_child, 2);
  EXPECT_EQ(e.pushed, Ids({2, 1}));
  ASSERT_EQ(log.inner_stacks[0].size(), 2u);
  expect_entry(log.inner_stacks[0][0], 2, 1, 11);  // both children get the whole interval
  expect_entry(log.inner_stacks[0][1], 1, 1, 11);
  // Leaf A: hit at t = 5 inside its cell, but node 2 on the stack starts at 1.
  ASSERT_EQ(log.leaves.size(), 2u);
  EXPECT_EQ(log.leaves[0].node, 1);
  EXPECT_EQ(log.leaves[0].accepted, -1);
  EXPECT_TRUE(log.leaves[0].stack_blocks);
  EXPECT_FALSE(log.leaves[0].best_outside_cell);
  EXPECT_EQ(log.leaves[1].node, 2);
  EXPECT_EQ(log.leaves[1].accepted, 1);
  expect_hit(r.hit, 1, 3, {5, 2});
  EXPECT_EQ(r.stats.leaves_visited, 2);
  EXPECT_EQ(r.stats.object_tests, 2);
}

TEST(KdTraversal, RayAlongTheCutVisitsOnlyTheNearChildInLectureMode) {
  const Scene scene =
      make_scene(kBounds, {{"A", Rect{{1, 4}, {5, 6}}}, {"B", Rect{{5, 2}, {8, 3}}}});
  const KdTree tree = one_cut(scene);
  EventLog log;
  const TraversalResult r = tree.traverse(scene, {{5, -1}, {0, 1}}, lecture_mode(), log);
  ASSERT_EQ(log.inner.size(), 1u);
  EXPECT_EQ(log.inner[0].kd_case, KdCase::near);
  EXPECT_EQ(log.inner[0].reason, KdCaseReason::parallel);
  EXPECT_EQ(log.inner[0].pushed, Ids({1}));
  ASSERT_EQ(log.leaves.size(), 1u);
  EXPECT_EQ(log.leaves[0].accepted, 0);
  expect_hit(r.hit, 0, 5, {5, 4});  // the lecture's answer: A, not the nearer B
}

TEST(KdTraversal, OriginOnTheCutGivesTheFarChildTheIntervalZeroInExactMode) {
  // From (5, 5) rightwards. A ends at x = 5, so the origin lies on it (t = 0);
  // B is hit at t = 2. The near child is the high side (direction x > 0).
  const Scene scene =
      make_scene(kBounds, {{"A", Rect{{3, 4}, {5, 6}}}, {"B", Rect{{7, 4}, {8, 6}}}});
  const KdTree tree = one_cut(scene);
  EventLog log;
  const TraversalResult r = tree.traverse(scene, {{5, 5}, {1, 0}}, exact_mode(), log);
  ASSERT_EQ(log.inner.size(), 1u);
  const KdInnerEvent& e = log.inner[0];
  EXPECT_EQ(e.interval.t_enter, 0.0);
  EXPECT_EQ(e.interval.t_exit, 5.0);
  EXPECT_EQ(e.t_split, 0.0);
  EXPECT_EQ(e.kd_case, KdCase::both);
  EXPECT_EQ(e.reason, KdCaseReason::origin_on_cut);
  EXPECT_EQ(e.near_child, 2);
  EXPECT_EQ(e.far_child, 1);
  EXPECT_EQ(e.pushed, Ids({1, 2}));
  ASSERT_EQ(log.inner_stacks[0].size(), 2u);
  expect_entry(log.inner_stacks[0][0], 1, 0, 0);  // the far child: only the origin
  expect_entry(log.inner_stacks[0][1], 2, 0, 5);
  // Leaf B first: t = 2, blocked by node 1 (starts at 0); then leaf A: t = 0.
  ASSERT_EQ(log.leaves.size(), 2u);
  EXPECT_EQ(log.leaves[0].node, 2);
  EXPECT_EQ(log.leaves[0].accepted, -1);
  EXPECT_TRUE(log.leaves[0].stack_blocks);
  EXPECT_EQ(log.leaves[1].node, 1);
  EXPECT_EQ(log.leaves[1].accepted, 0);
  EXPECT_FALSE(log.leaves[1].best_outside_cell);
  expect_hit(r.hit, 0, 0, {5, 5});
}

TEST(KdTraversal, OriginOnTheCutIsBehindTheOriginInLectureMode) {
  const Scene scene =
      make_scene(kBounds, {{"A", Rect{{3, 4}, {5, 6}}}, {"B", Rect{{7, 4}, {8, 6}}}});
  const KdTree tree = one_cut(scene);
  EventLog log;
  const TraversalResult r = tree.traverse(scene, {{5, 5}, {1, 0}}, lecture_mode(), log);
  ASSERT_EQ(log.inner.size(), 1u);
  EXPECT_EQ(log.inner[0].kd_case, KdCase::near);
  EXPECT_EQ(log.inner[0].reason, KdCaseReason::behind_origin);
  EXPECT_EQ(log.inner[0].pushed, Ids({2}));
  expect_hit(r.hit, 1, 2, {7, 5});
}

TEST(KdTraversal, NearChildOfAnOriginOnTheCutIsWhereTheDirectionPoints) {
  const Scene scene =
      make_scene(kBounds, {{"A", Rect{{1, 4}, {2, 6}}}, {"B", Rect{{7, 4}, {8, 6}}}});
  const KdTree tree = one_cut(scene);
  struct Case {
    Vec2 direction;
    int near;
  };
  // Low (node 1) when the x component is <= 0, -0.0 included.
  const std::vector<Case> cases = {{{1, 0}, 2},   {{1, 1}, 2}, {{1e-12, -1}, 2}, {{-1, 0}, 1},
                                   {{-1, -1}, 1}, {{0, 1}, 1}, {{0, -1}, 1},     {{-0.0, 1}, 1}};
  for (const Case& c : cases) {
    for (const TraversalOptions& options : {exact_mode(), lecture_mode()}) {
      EventLog log;
      tree.traverse(scene, {{5, 5}, c.direction}, options, log);
      ASSERT_FALSE(log.inner.empty());
      EXPECT_EQ(log.inner[0].near_child, c.near)
          << "direction (" << c.direction.x << ", " << c.direction.y << ")";
      EXPECT_EQ(log.inner[0].far_child, 3 - c.near);
    }
  }
}

TEST(KdTraversal, RayMissingTheRootStartsWithAnEmptyStack) {
  const Scene scene =
      make_scene(kBounds, {{"A", Rect{{1, 4}, {2, 6}}}, {"B", Rect{{7, 4}, {8, 6}}}});
  const KdTree tree = one_cut(scene);
  for (const Ray& ray : {Ray{{-1, -1}, {-1, 0}}, Ray{{-1, 11}, {1, 0}}, Ray{{12, 5}, {1, 0}}}) {
    EventLog log;
    const TraversalResult r = tree.traverse(scene, ray, exact_mode(), log);
    EXPECT_TRUE(log.started);
    EXPECT_TRUE(log.start_stack.empty());
    EXPECT_TRUE(log.inner.empty());
    EXPECT_TRUE(log.leaves.empty());
    EXPECT_TRUE(log.finished);
    EXPECT_FALSE(log.result.hit());
    EXPECT_FALSE(r.hit.hit());
    EXPECT_EQ(r.stats.inner_visited, 0);
    EXPECT_EQ(r.stats.leaves_visited, 0);
    EXPECT_EQ(r.stats.object_tests, 0);
  }
}

// A long segment A from (1, 1) to (9, 6) lies in both leaves; the small B
// lies right of the cut. The ray y = 5 from x = 0.5 meets A at x = 7.4
// (t = 6.9, beyond the first cell's exit 4.5) and B at x = 6 (t = 5.5).
Scene long_body_scene() {
  return make_scene(kBounds, {{"A", Segment{{1, 1}, {9, 6}}}, {"B", Rect{{6, 4}, {6.5, 6}}}});
}
const Ray kLongBodyRay{{0.5, 5}, {1, 0}};

TEST(KdTraversal, LongBodyLiesInBothLeaves) {
  const KdTree tree = one_cut(long_body_scene());
  EXPECT_EQ(leaf_objects(tree, 1), Ids({0}));
  EXPECT_EQ(leaf_objects(tree, 2), Ids({0, 1}));
}

TEST(KdTraversal, LectureModeStopsAtAHitOutsideTheCell) {
  const Scene scene = long_body_scene();
  const KdTree tree = one_cut(scene);
  EventLog log;
  const TraversalResult r = tree.traverse(scene, kLongBodyRay, lecture_mode(), log);
  ASSERT_EQ(log.leaves.size(), 1u);
  const LeafEvent& leaf = log.leaves[0];
  EXPECT_EQ(leaf.node, 1);
  EXPECT_EQ(leaf.interval.t_exit, 4.5);
  ASSERT_EQ(leaf.tested.size(), 1u);
  EXPECT_DOUBLE_EQ(leaf.tested[0].t, 6.9);
  EXPECT_EQ(leaf.accepted, 0);
  EXPECT_TRUE(leaf.best_outside_cell);
  EXPECT_EQ(r.hit.object, 0);
  EXPECT_DOUBLE_EQ(r.hit.t, 6.9);
  EXPECT_DOUBLE_EQ(r.hit.point.x, 7.4);
  EXPECT_EQ(r.hit.point.y, 5.0);
  EXPECT_EQ(r.stats.leaves_visited, 1);
}

TEST(KdTraversal, ExactModeGoesOnAndFindsTheNearerBodyInTheNextCell) {
  const Scene scene = long_body_scene();
  const KdTree tree = one_cut(scene);
  EventLog log;
  const TraversalResult r = tree.traverse(scene, kLongBodyRay, exact_mode(), log);
  ASSERT_EQ(log.leaves.size(), 2u);
  EXPECT_EQ(log.leaves[0].accepted, -1);
  EXPECT_TRUE(log.leaves[0].best_outside_cell);
  EXPECT_EQ(log.leaves[0].best.object, 0);
  EXPECT_EQ(log.leaves[1].node, 2);
  EXPECT_EQ(log.leaves[1].accepted, 1);
  expect_hit(r.hit, 1, 5.5, {6, 5});
  EXPECT_EQ(r.stats.leaves_visited, 2);
  EXPECT_EQ(r.stats.object_tests, 3);  // A twice without the mailbox
  EXPECT_EQ(r.stats.mailbox_skips, 0);
  EXPECT_FALSE(log.leaves[1].tested[0].cached);
}

TEST(KdTraversal, MailboxSkipsTheSecondTestOfABodyInTwoLeaves) {
  const Scene scene = long_body_scene();
  const KdTree tree = one_cut(scene);
  for (int run = 0; run < 2; ++run) {  // the mailbox forgets between rays
    EventLog log;
    const TraversalResult r = tree.traverse(scene, kLongBodyRay, exact_mode(true), log);
    ASSERT_EQ(log.leaves.size(), 2u);
    ASSERT_EQ(log.leaves[0].tested.size(), 1u);
    EXPECT_FALSE(log.leaves[0].tested[0].cached);
    ASSERT_EQ(log.leaves[1].tested.size(), 2u);
    const ObjectTest& again = log.leaves[1].tested[0];
    EXPECT_EQ(again.object, 0);
    EXPECT_TRUE(again.cached);
    EXPECT_TRUE(again.hit);
    EXPECT_DOUBLE_EQ(again.t, 6.9);
    EXPECT_FALSE(log.leaves[1].tested[1].cached);
    EXPECT_EQ(r.stats.object_tests, 2);
    EXPECT_EQ(r.stats.mailbox_skips, 1);
    expect_hit(r.hit, 1, 5.5, {6, 5});
  }
}

TEST(KdTraversal, MailboxRemembersAMissToo) {
  // The ray y = 0.5 misses A (which rises from y = 1) in both leaves.
  const Scene scene = long_body_scene();
  const KdTree tree = one_cut(scene);
  EventLog log;
  const TraversalResult r = tree.traverse(scene, {{0.5, 0.5}, {1, 0}}, exact_mode(true), log);
  ASSERT_EQ(log.leaves.size(), 2u);
  ASSERT_EQ(log.leaves[1].tested.size(), 2u);
  EXPECT_TRUE(log.leaves[1].tested[0].cached);
  EXPECT_FALSE(log.leaves[1].tested[0].hit);
  EXPECT_FALSE(r.hit.hit());
  EXPECT_EQ(r.stats.object_tests, 2);
  EXPECT_EQ(r.stats.mailbox_skips, 1);
}

// The most entries the stack held after an inner node's pushes.
struct DeepestStackTracer {
  static constexpr bool enabled = true;
  std::size_t deepest = 0;
  void start(std::span<const StackEntry>) {}
  void kd_inner(const KdInnerEvent&, std::span<const StackEntry> s) {
    deepest = std::max(deepest, s.size());
  }
  void leaf(const LeafEvent&, std::span<const StackEntry>) {}
  void done(const RayHit&, const TraversalStats&) {}
};

// Deeper than the fixed stack (a tree of 100 levels from a file): the
// traversal falls back to the heap and still finds the nearest hit.
TEST(KdTraversal, ATreeDeeperThanTheFixedStackStillWorks) {
  constexpr int kCuts = 100;
  std::vector<Named> objects;
  for (int j = 1; j <= kCuts; ++j)
    objects.push_back({object_name(j), Rect{{j - 0.75, 0}, {j - 0.25, 1}}});
  const Scene scene = make_scene({{0, 0}, {kCuts + 1.0, 1}}, objects);
  // Inner node j (id 2(j-1)) cuts at x = j; its low child is the leaf of
  // object j - 1 (cell [j - 1, j]), its high child the next inner node.
  TreeModel m;
  m.bounds = scene.bounds;
  m.nodes.resize(2 * kCuts + 1);
  for (int j = 1; j <= kCuts; ++j) {
    TreeNode& inner = m.nodes[2 * (j - 1)];
    inner.split = AxisSplit{0, static_cast<double>(j)};
    inner.children = {2 * j - 1, 2 * j};
    m.nodes[2 * j - 1].objects = {j - 1};
  }
  const KdTree tree = KdTree::from_model(m, scene);
  // From the right end leftwards: the ray crosses every cut, so every
  // level's low leaf waits on the stack until the deepest is reached.
  DeepestStackTracer tracer;
  const TraversalOptions exact{.mode = TraversalMode::exact};
  const TraversalResult left = tree.traverse(scene, {{kCuts + 0.5, 0.5}, {-1, 0}}, exact, tracer);
  EXPECT_EQ(left.hit.object, kCuts - 1);
  EXPECT_EQ(left.hit.t, 0.75);
  EXPECT_EQ(tracer.deepest, static_cast<std::size_t>(kCuts + 1));
  const TraversalResult right = tree.traverse(scene, {{0.1, 0.5}, {1, 0}}, exact);
  EXPECT_EQ(right.hit.object, 0);
  EXPECT_DOUBLE_EQ(right.hit.t, 0.15);
}

}  // namespace
}  // namespace scenetree
