// The lecture's exercises SD1 and KD1 as data: the figures the lecture states,
// the story of the traversal step by step, and golden traces.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <scenetree/io/exercise_io.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/structures/kdtree.hpp>
#include <scenetree/structures/quadtree.hpp>
#include <scenetree/trace/trace.hpp>

#include "golden/golden.hpp"

namespace scenetree {
namespace {

const std::string kExercises = std::string(SCENETREE_SOURCE_DIR) + "/exercises/";

io::Exercise kd1() {
  return io::read_exercise(kExercises + "KD1.json");
}

KdTree kd1_tree(const io::Exercise& ex) {
  return KdTree::from_model(*ex.tree, ex.scene, ex.leaf_objects_given);
}

TEST(SD1, KdTreeHasFourCutsFiveLeavesNoneEmptyOneBodyCut) {
  const io::Exercise ex = kd1();
  const TreeModel model = kd1_tree(ex).to_model(ex.scene);
  const TreeStats stats = compute_stats(model, static_cast<int>(ex.scene.objects.size()));
  EXPECT_EQ(stats.inner, 4);
  EXPECT_EQ(stats.leaves, 5);
  EXPECT_EQ(stats.empty_leaves, 0);
  EXPECT_EQ(stats.cut_objects, 1);
  // The one body cut is C.
  int c_leaves = 0;
  for (const TreeNode& n : model.nodes)
    if (n.is_leaf() && n.label == "C") ++c_leaves;
  EXPECT_EQ(c_leaves, 2);
}

TEST(SD1, TheGivenLeafObjectsAreTheOverlapRule) {
  // The tree file lists each leaf's bodies; they are exactly the bodies that
  // reach into the leaf's cell.
  const io::Exercise ex = kd1();
  const KdTree tree = kd1_tree(ex);
  for (const KdTree::Node& n : tree.nodes()) {
    if (!n.is_leaf()) continue;
    std::vector<int> expected;
    for (std::size_t o = 0; o < ex.scene.objects.size(); ++o)
      if (overlaps_cell(ex.scene.objects[o].shape, n.cell)) expected.push_back(static_cast<int>(o));
    std::vector<int> listed(tree.object_refs().begin() + n.first,
                            tree.object_refs().begin() + n.first + n.count);
    EXPECT_EQ(listed, expected);
  }
}

TEST(SD1, QuadtreeHasNineteenLeavesSixEmpty) {
  // "The quadtree has 19 leaves (6 empty and 13 not): almost a third carry
  // no objects, and bodies are often cut."
  const io::Exercise ex = kd1();
  for (int max_depth : {3, 4, 6}) {
    const QuadTree tree = QuadTree::build(ex.scene, {.max_depth = max_depth, .max_objects = 1});
    const TreeStats stats =
        compute_stats(tree.to_model(ex.scene), static_cast<int>(ex.scene.objects.size()));
    EXPECT_EQ(stats.leaves, 19) << "max_depth " << max_depth;
    EXPECT_EQ(stats.empty_leaves, 6) << "max_depth " << max_depth;
    EXPECT_EQ(stats.inner, 6);
    EXPECT_EQ(stats.cut_objects, 4);  // every body is cut
  }
}

std::vector<std::string> labels(const Trace& trace, const std::vector<int>& nodes) {
  std::vector<std::string> out;
  for (int n : nodes) out.push_back(trace.tree.nodes.at(n).label);
  return out;
}

using Labels = std::vector<std::string>;

TEST(KD1, LectureModeTellsTheLecturesStory) {
  const io::Exercise ex = kd1();
  const Trace trace = record_trace(kd1_tree(ex), StructureKind::kdtree, ex.scene,
                                   ex.scene.rays.at(ex.ray), {TraversalMode::lecture, false});
  ASSERT_EQ(trace.steps.size(), 7u);
  // Start with the whole space.
  EXPECT_EQ(trace.steps[0].action, StepAction::start);
  EXPECT_EQ(labels(trace, trace.steps[0].stack), Labels({"1"}));
  // By 6.3 both children of node 1 are pushed (P_1 between P_N and P_F).
  const TraceStep& s1 = trace.steps[1];
  EXPECT_EQ(s1.label, "1");
  EXPECT_EQ(s1.kd_case, KdCase::both);
  EXPECT_EQ(labels(trace, s1.pushed), Labels({"2", "A"}));
  EXPECT_LT(s1.interval->t_enter, *s1.t_split);
  EXPECT_LT(*s1.t_split, s1.interval->t_exit);
  // Next the leaf A is tested: missed.
  const TraceStep& s2 = trace.steps[2];
  EXPECT_EQ(s2.action, StepAction::leaf);
  EXPECT_EQ(s2.label, "A");
  ASSERT_EQ(s2.tested.size(), 1u);
  EXPECT_FALSE(s2.tested[0].hit);
  // Node 2: P_1 has become P_N, P_F stays; P_2 lies before P_N, so by 6.2
  // only the far child is pushed; the near side, holding the origin, is D's.
  const TraceStep& s3 = trace.steps[3];
  EXPECT_EQ(s3.label, "2");
  EXPECT_DOUBLE_EQ(s3.interval->t_enter, *s1.t_split);
  EXPECT_DOUBLE_EQ(s3.interval->t_exit, s1.interval->t_exit);
  EXPECT_LT(*s3.t_split, s3.interval->t_enter);
  EXPECT_EQ(s3.kd_case, KdCase::far);
  EXPECT_EQ(trace.tree.nodes[s3.near_child].label, "D");
  EXPECT_EQ(labels(trace, s3.pushed), Labels({"3"}));
  EXPECT_NE(s3.caption.en.find("P_1 has become P_N, P_F stays"), std::string::npos);
  EXPECT_NE(s3.caption.cs.find("Z P_1 se stal bod P_N, P_F zůstává"), std::string::npos);
  EXPECT_NE(s3.caption.en.find("6.2"), std::string::npos);
  // Node 3 by 6.3, then leaf C: C is hit, outside the leaf's cell.
  EXPECT_EQ(trace.steps[4].label, "3");
  EXPECT_EQ(trace.steps[4].kd_case, KdCase::both);
  EXPECT_EQ(labels(trace, trace.steps[4].pushed), Labels({"4", "C"}));
  const TraceStep& s5 = trace.steps[5];
  EXPECT_EQ(s5.label, "C");
  EXPECT_EQ(trace.scene.objects[s5.accepted].id, "C");
  EXPECT_TRUE(s5.best_outside_cell);
  EXPECT_NE(s5.caption.en.find("outside this cell"), std::string::npos);
  EXPECT_EQ(trace.steps[6].action, StepAction::done);
  EXPECT_EQ(trace.scene.objects[trace.result.object].id, "C");
  EXPECT_NEAR(trace.result.t, 11.4, 1e-12);
}

TEST(KD1, ExactModeVisitsTheSecondLeafOfCAndTheMailboxSavesItsTest) {
  const io::Exercise ex = kd1();
  const Ray ray = ex.scene.rays.at(ex.ray);
  const KdTree tree = kd1_tree(ex);
  const Trace plain =
      record_trace(tree, StructureKind::kdtree, ex.scene, ray, {TraversalMode::exact, false});
  const Trace mailbox =
      record_trace(tree, StructureKind::kdtree, ex.scene, ray, {TraversalMode::exact, true});
  ASSERT_EQ(mailbox.steps.size(), 9u);
  const TraceStep& s6 = mailbox.steps[6];
  EXPECT_EQ(s6.label, "4");
  EXPECT_EQ(s6.kd_case, KdCase::far);  // 6.2 again: the ray crossed y = 3 before x = 11
  const TraceStep& s7 = mailbox.steps[7];
  EXPECT_EQ(s7.label, "C");
  ASSERT_EQ(s7.tested.size(), 1u);
  EXPECT_TRUE(s7.tested[0].cached);
  EXPECT_EQ(mailbox.stats.object_tests, 2);
  EXPECT_EQ(mailbox.stats.mailbox_skips, 1);
  EXPECT_EQ(plain.stats.object_tests, 3);
  EXPECT_EQ(plain.result.object, mailbox.result.object);
  EXPECT_EQ(plain.result.t, mailbox.result.t);
}

using testing::check_golden;

TEST(KD1, GoldenTraceLecture) {
  const io::Exercise ex = kd1();
  check_golden(record_trace(kd1_tree(ex), StructureKind::kdtree, ex.scene, ex.scene.rays.at(ex.ray),
                            {TraversalMode::lecture, false}),
               "kd1-lecture.trace.json");
}

TEST(KD1, GoldenTraceExactMailbox) {
  const io::Exercise ex = kd1();
  check_golden(record_trace(kd1_tree(ex), StructureKind::kdtree, ex.scene, ex.scene.rays.at(ex.ray),
                            {TraversalMode::exact, true}),
               "kd1-exact-mailbox.trace.json");
}

}  // namespace
}  // namespace scenetree
