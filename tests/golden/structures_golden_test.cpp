// The exercises of the other structures as data: BV1 and BT1 (the rectangle
// BVH built bottom-up and a ray through it), QT1 (SD1's quadtree and the
// KD1 ray), and a grid over SD1. Each tells its story step by step, checked
// by hand, and has a golden trace.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <scenetree/io/exercise_io.hpp>
#include <scenetree/structures/bsp.hpp>
#include <scenetree/structures/bvh.hpp>
#include <scenetree/structures/grid.hpp>
#include <scenetree/structures/quadtree.hpp>
#include <scenetree/trace/trace.hpp>

#include "golden/golden.hpp"

namespace scenetree {
namespace {

using testing::check_golden;

const std::string kExercises = std::string(SCENETREE_SOURCE_DIR) + "/exercises/";

io::Exercise exercise(const std::string& id) {
  return io::read_exercise(kExercises + id + ".json");
}

Bvh bv1_bvh(const io::Exercise& ex) {
  BvhBuildOptions options;
  EXPECT_TRUE(parse_bvh_build_method(ex.params.method, options.method));
  options.max_objects = ex.params.max_objects;
  return Bvh::build(ex.scene, options);
}

std::string label(const Trace& trace, int node) {
  return trace.tree.nodes.at(node).label;
}

std::vector<std::string> labels(const Trace& trace, const std::vector<int>& nodes) {
  std::vector<std::string> out;
  for (int n : nodes) out.push_back(label(trace, n));
  return out;
}

using Labels = std::vector<std::string>;

TEST(BV1, BottomUpMergesTheLecturesGroups) {
  const io::Exercise ex = exercise("BV1");
  EXPECT_EQ(ex.kind, "bvh-build");
  const Bvh bvh = bv1_bvh(ex);
  const TreeModel model = bvh.to_model(ex.scene);
  // Smallest union area first: B+C, then that with D; E+F; A joins BCD,
  // G joins EF; the two halves make the root.
  std::vector<std::string> inner_groups;
  for (const TreeNode& n : model.nodes) {
    if (n.is_leaf()) continue;
    std::string group;
    for (const TreeNode& m : model.nodes)
      if (m.is_leaf() && n.cell.contains(m.cell.min) && n.cell.contains(m.cell.max))
        group += m.label;
    inner_groups.push_back(group);
  }
  EXPECT_EQ(inner_groups, (Labels{"ABCDEFG", "ABCD", "BCD", "BC", "EFG", "EF"}));
  const BvhStats stats = bvh_stats(bvh);
  EXPECT_EQ(stats.nodes, 13);
  EXPECT_EQ(stats.depth, 4);
}

TEST(BT1, TheRayMissesBoxesAndPrunesTheLastOne) {
  const io::Exercise ex = exercise("BT1");
  const Trace trace = record_trace(bv1_bvh(ex), StructureKind::bvh, ex.scene,
                                   ex.scene.rays.at(ex.ray), {ex.params.mode, ex.params.mailbox});
  ASSERT_EQ(trace.steps.size(), 8u);
  // 1: the root's children: the upper group is hit, the lower (EFG) missed.
  const TraceStep& s1 = trace.steps[1];
  EXPECT_EQ(s1.action, StepAction::inner);
  ASSERT_EQ(s1.box_tests.size(), 2u);
  EXPECT_TRUE(s1.box_tests[0].hit);
  EXPECT_FALSE(s1.box_tests[1].hit);
  EXPECT_EQ(labels(trace, s1.stack), (Labels{"2"}));
  // 2: A missed, BCD hit; 3: BC hit, D missed; 4: both B and C hit, B nearer on top.
  EXPECT_FALSE(trace.steps[2].box_tests[0].hit);
  EXPECT_FALSE(trace.steps[3].box_tests[1].hit);
  EXPECT_EQ(labels(trace, trace.steps[4].pushed), (Labels{"C", "B"}));
  // 5: B is hit at t = 7.67; C stays on the stack, its box begins at 9.33.
  const TraceStep& s5 = trace.steps[5];
  EXPECT_EQ(s5.action, StepAction::leaf);
  EXPECT_EQ(s5.label, "B");
  EXPECT_EQ(s5.accepted, -1);
  EXPECT_EQ(labels(trace, s5.stack), (Labels{"C"}));
  // 6: C is pruned without a test.
  const TraceStep& s6 = trace.steps[6];
  EXPECT_EQ(s6.action, StepAction::prune);
  EXPECT_EQ(s6.label, "C");
  EXPECT_TRUE(s6.stack.empty());
  EXPECT_EQ(trace.result.object, 1);  // B
  EXPECT_NEAR(trace.result.t, 7.0 + 2.0 / 3.0, 1e-12);
  EXPECT_EQ(trace.stats.object_tests, 1);
}

TEST(BT1, GoldenTrace) {
  const io::Exercise ex = exercise("BT1");
  check_golden(record_trace(bv1_bvh(ex), StructureKind::bvh, ex.scene, ex.scene.rays.at(ex.ray),
                            {ex.params.mode, ex.params.mailbox}),
               "bt1-exact.trace.json");
}

QuadTree qt1_tree(const io::Exercise& ex) {
  return QuadTree::build(ex.scene,
                         {.max_depth = ex.params.max_depth, .max_objects = ex.params.max_objects});
}

TEST(QT1, QuadrantsArePushedInTheOrderTheRayEntersThem) {
  const io::Exercise ex = exercise("QT1");
  const Trace trace = record_trace(qt1_tree(ex), StructureKind::quadtree, ex.scene,
                                   ex.scene.rays.at(ex.ray), {ex.params.mode, ex.params.mailbox});
  // The root: the ray enters NW (node 5), then SW (2), then SE (3); NE is not crossed.
  const TraceStep& s1 = trace.steps[1];
  ASSERT_EQ(s1.crossed.size(), 3u);
  EXPECT_EQ(s1.crossed[0].position, 2);
  EXPECT_EQ(s1.crossed[1].position, 0);
  EXPECT_EQ(s1.crossed[2].position, 1);
  EXPECT_EQ(labels(trace, s1.pushed), (Labels{"3", "2", "5"}));
  // Lecture mode: the first leaf with a hit (C at t = 11.40) ends it.
  EXPECT_EQ(trace.result.object, 2);
  EXPECT_NEAR(trace.result.t, 11.4, 1e-9);
  EXPECT_EQ(trace.steps[trace.steps.size() - 2].accepted, 2);
}

TEST(QT1, GoldenTrace) {
  const io::Exercise ex = exercise("QT1");
  check_golden(record_trace(qt1_tree(ex), StructureKind::quadtree, ex.scene,
                            ex.scene.rays.at(ex.ray), {ex.params.mode, ex.params.mailbox}),
               "qt1-lecture.trace.json");
}

TEST(BSP1, SlantedCutsNearAndFarAsInTheKdTree) {
  const io::Exercise ex = exercise("BSP1");
  EXPECT_EQ(ex.kind, "bsp-traversal");
  const BspTree tree = BspTree::build(
      ex.scene, {.max_depth = ex.params.max_depth, .max_objects = ex.params.max_objects});
  const Trace trace = record_trace(tree, StructureKind::bsp, ex.scene, ex.scene.rays.at(ex.ray),
                                   {ex.params.mode, ex.params.mailbox});
  // The root's line (through an edge of B) is slanted; the ray crosses it
  // between P_N and P_F: 6.3.
  const TraceStep& s1 = trace.steps[1];
  ASSERT_TRUE(trace.tree.nodes[0].line.has_value());
  EXPECT_NE(trace.tree.nodes[0].line->a * trace.tree.nodes[0].line->b, 0);
  EXPECT_EQ(s1.kd_case, KdCase::both);
  // Node 2's line meets the ray's line behind the origin: only the near child.
  const TraceStep& s2 = trace.steps[2];
  EXPECT_EQ(s2.kd_case, KdCase::near);
  EXPECT_EQ(s2.kd_reason, KdCaseReason::behind_origin);
  EXPECT_EQ(trace.steps[3].kd_case, KdCase::both);
  EXPECT_EQ(trace.result.object, 4);  // E
  check_golden(trace, "bsp1-exact.trace.json");
}

TEST(SD1Grid, TheWalkCrossesLinesInOrder) {
  const io::Exercise ex = exercise("QT1");  // the SD1 scene and the KD1 ray
  const Grid grid = Grid::build(ex.scene, {.nx = 4, .ny = 2});
  const Trace trace = record_trace(grid, StructureKind::grid, ex.scene, ex.scene.rays.at(ex.ray),
                                   {TraversalMode::exact, true});
  std::vector<GridCell> cells;
  std::vector<GridEntry> entries;
  for (const TraceStep& s : trace.steps) {
    if (!s.grid) continue;
    cells.push_back(s.grid->cell);
    entries.push_back(s.grid->entry);
  }
  EXPECT_EQ(cells, (std::vector<GridCell>{{0, 1}, {1, 1}, {1, 0}, {2, 0}}));
  EXPECT_EQ(entries, (std::vector<GridEntry>{GridEntry::start, GridEntry::crossed_x,
                                             GridEntry::crossed_y, GridEntry::crossed_x}));
  EXPECT_EQ(trace.result.object, 2);
  EXPECT_EQ(trace.stats.mailbox_skips, 1);  // C in (1, 0) and again in (2, 0)
  check_golden(trace, "sd1-grid-exact-mailbox.trace.json");
}

}  // namespace
}  // namespace scenetree
