// Grading the BVH, BSP and point-query exercises: the references score full,
// wrong steps and trees score what docs/grading.md says with the expected
// first mistake; and the continued traversal (what the lecture's algorithm
// does when it pops a node the student's stack holds) equals what the
// structure's own traversal does at that node, on many random trees.
#include <gtest/gtest.h>

#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/structures.hpp>
#include <scenetree/grade/submission.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/structures/bsp.hpp>
#include <scenetree/structures/bvh.hpp>
#include <scenetree/structures/kdtree.hpp>
#include <scenetree/structures/quadtree.hpp>

#include "../support/grading.hpp"

#include "../support/random_scene.hpp"

namespace scenetree::grade {
namespace {

using namespace scenetree::testing;

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

class StructureExercise : public ::testing::TestWithParam<const char*> {};

TEST_P(StructureExercise, ReferenceSolutionScoresFullInJsonAndText) {
  const GradingExercise ex = load(GetParam());
  const Submission solution = solve(ex);
  const GradeResult json_grade =
      grade_submission(ex, submission_from_json(submission_to_json(solution), "solution.json"));
  EXPECT_DOUBLE_EQ(json_grade.score, ex.max_score());
  EXPECT_FALSE(json_grade.first_mistake);
  const GradeResult text_grade = grade_text(ex, submission_to_text(solution));
  EXPECT_DOUBLE_EQ(text_grade.score, ex.max_score()) << submission_to_text(solution);
  EXPECT_FALSE(text_grade.first_mistake);
}

INSTANTIATE_TEST_SUITE_P(Shipped, StructureExercise,
                         ::testing::Values("SD2", "QT1", "BV1", "BV2", "BT1", "BSP1", "BP1",
                                           "QP1"));

TEST(Figures, AWrongNodePoppedIsDrawnBesideTheRightStep) {
  // KD1: after leaf A comes node 2; the student pops 2 before A.
  const GradeResult r = grade_text(load("KD1"), "1: both; stack 2 A\n2: far; stack 2\n");
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->step, 3);
  ASSERT_EQ(r.figures.size(), 2u);
  ASSERT_TRUE(r.figures[1].trace);
  const TraceStep& theirs = r.figures[1].trace->steps[static_cast<std::size_t>(r.figures[1].step)];
  EXPECT_EQ(theirs.label, "2");
  EXPECT_EQ(theirs.action, StepAction::inner);
  EXPECT_NE(theirs.caption.en.find("Your step:"), std::string::npos);
}

const std::string kBv2 =
    "1: push 2; stack 2\n"
    "2: push 3; stack 3\n"
    "3: push 4; stack 4\n"
    "4: push C B; stack C B\n"
    "B: test B; stack C\n"
    "C: prune; stack -\n"
    "result B\n";

TEST(BT1Grade, HandWrittenSolutionScoresFull) {
  EXPECT_EQ(grade_text(load("BT1"), kBv2).score, 10);
}

TEST(BT1Grade, OpeningAPrunedBoxIsTheFirstMistake) {
  // C's box begins beyond B's hit: it is dropped, not opened.
  std::string text = kBv2;
  text = replaced(text, "C: prune; stack -", "C: test C; stack -");
  const GradeResult r = grade_text(load("BT1"), text);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->step, 7);
  EXPECT_EQ(r.first_mistake->expected["pruned"], true);
  EXPECT_NE(r.first_mistake->why.en.find("beyond the nearest hit"), std::string::npos);
  // 5 of 6 steps (8 * 5/6) and the result.
  EXPECT_NEAR(r.score, 8.0 * 5 / 6 + 2, 0.01);
}

TEST(BT1Grade, PruningTooEarlyIsExplained) {
  std::string text = kBv2;
  text = replaced(text, "B: test B; stack C", "B: prune; stack C");
  const GradeResult r = grade_text(load("BT1"), text);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->step, 6);
  EXPECT_EQ(r.first_mistake->got["pruned"], true);
  EXPECT_NE(r.first_mistake->why.en.find("no hit is known yet"), std::string::npos);
}

TEST(BT1Grade, WrongPushOrderAndACaseAtABvhNode) {
  std::string text = kBv2;
  text = replaced(text, "4: push C B; stack C B", "4: push B C; stack B C");
  GradeResult r = grade_text(load("BT1"), text);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->step, 5);
  text = kBv2;
  text = replaced(text, "2: push 3", "2: both; push 3");
  r = grade_text(load("BT1"), text);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->step, 3);
  EXPECT_NE(r.first_mistake->why.en.find("A BVH node has no case"), std::string::npos);
}

TEST(QT1Grade, ChildrenPushedInTheWrongOrder) {
  // The first child the ray enters is pushed last (on top): 3 2 5, not 5 2 3.
  const GradeResult r = grade_text(load("QT1"), "1: push 5 2 3; stack 5 2 3\nresult C\n");
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->step, 2);
  EXPECT_EQ(r.first_mistake->expected["pushed"], (nlohmann::ordered_json{"3", "2", "5"}));
  EXPECT_NE(r.first_mistake->why.en.find("wrong order"), std::string::npos);
}

TEST(Hostile, AGroupOfMoreThan64AndAStartThatPrunes) {
  std::string text = "tree bvh\n  group\n";
  for (int i = 0; i < 65; ++i) text += "    A\n";
  try {
    parse_submission(text, "s.txt");
    ADD_FAILURE() << "65 members were read";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("at most 64"), std::string::npos) << e.message();
  }
  try {
    submission_from_json(nlohmann::ordered_json::parse(
                             R"({"format": "scenetree/submission@1",
                                 "steps": [{"action": "start", "pruned": true, "stack": []}],
                                 "result": null})"),
                         "s.json");
    ADD_FAILURE() << "a pruning start was read";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("/steps/0"), std::string::npos) << e.message();
  }
}

TEST(BSP1Grade, ContinuedFromTheStudentsStackThroughANodeTheReferenceNeverOpens) {
  // The far child 4 on top by mistake: the rest is checked against popping 4.
  const GradingExercise ex = load("BSP1");
  const GradeResult r = grade_text(ex, "1: both; stack 2 4\nresult E\n");
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->step, 2);
  EXPECT_EQ(r.first_mistake->expected["stack"], (nlohmann::ordered_json{"4", "2"}));
}

const std::string kBv1 =
    "tree bvh\n"
    "  group [1, 0.8, 15, 9]\n"
    "    group [1, 4.8, 11, 9]\n"
    "      A\n"
    "      group\n"
    "        group\n"
    "          B\n"
    "          C\n"
    "        D\n"
    "    group\n"
    "      group\n"
    "        E\n"
    "        F\n"
    "      G\n";

TEST(BV1Grade, MembersInAnyOrderAndBoxesLeftOutScoreFull) {
  std::string text = kBv1;
  text = replaced(text, "          B\n          C\n", "          C\n          B\n");
  EXPECT_EQ(grade_text(load("BV1"), text).score, 10);
}

TEST(BV1Grade, ABoxThatDoesNotCoverItsMembers) {
  std::string text = kBv1;
  text = replaced(text, "[1, 4.8, 11, 9]", "[1, 5, 11, 9]");
  const GradeResult r = grade_text(load("BV1"), text);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_NE(r.first_mistake->why.en.find("does not cover its members"), std::string::npos);
  EXPECT_EQ(r.first_mistake->where, "line 3, column 5");
  EXPECT_NEAR(r.score, 8, 1e-9);  // the boxes' 20 % lost
}

TEST(BV1Grade, ALooseBoxIsNotTight) {
  std::string text = kBv1;
  text = replaced(text, "[1, 0.8, 15, 9]", "[0, 0, 16, 10]");
  const GradeResult r = grade_text(load("BV1"), text);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_NE(r.first_mistake->why.en.find("is not tight"), std::string::npos);
}

TEST(BV1Grade, ABodyInTwoLeavesOrInNone) {
  std::string text = kBv1;
  text = replaced(text, "      G\n", "      A\n");
  GradeResult r = grade_text(load("BV1"), text);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_NE(r.first_mistake->why.en.find("lies in two leaves"), std::string::npos);
  EXPECT_LE(r.score, 6);  // references and the quality lost
  text = kBv1;
  text = replaced(text, "        E\n        F\n", "        E\n        E2\n");
  r = grade_text(load("BV1"), text);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_NE(r.first_mistake->why.en.find("not a body of the scene"), std::string::npos);
}

TEST(BV1Grade, AFlatGroupingCostsQualityButKeepsTheRules) {
  // Right by the rules, but a query tests many more boxes: partial quality.
  const GradeResult r = grade_text(load("BV1"),
                                   "tree bvh\n  group\n    group\n      A\n      E\n    group\n"
                                   "      B\n      C\n      D\n      F\n      G\n");
  ASSERT_TRUE(r.first_mistake);
  EXPECT_NE(r.first_mistake->why.en.find("surface area heuristic"), std::string::npos);
  EXPECT_GT(r.score, 6);
  EXPECT_LT(r.score, 8);
}

TEST(BV1Grade, AGroupOfOneAndALeafOfTwoBreakTheStopRule) {
  std::string text = kBv1;
  text = replaced(text, "      group\n        E\n        F\n", "      group\n        E F\n");
  const GradeResult r = grade_text(load("BV1"), text);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_NE(r.first_mistake->why.en.find("has one member"), std::string::npos);
}

TEST(PointQueryGrade, DescendingIntoABoxWithoutThePoint) {
  const GradeResult r = grade_text(load("BP1"), "1:\n2:\nA: test A\n3:\n4:\nC: test C\nresult C\n");
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->step, 3);
  EXPECT_NE(r.first_mistake->why.en.find("does not hold the point"), std::string::npos);
  EXPECT_NEAR(r.score, 8 - 1.6 + 2, 1e-9);  // every step right, one too many
}

TEST(PointQueryGrade, AWrongResultAndAMissingNode) {
  const GradeResult r = grade_text(load("QP1"), "1:\nC: test C\nresult C D\n");
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->step, 2);
  EXPECT_NEAR(r.score, 8.0 * 2 / 3, 0.01);
}

TEST(Notation, PruneGroupsAndResultSetsRoundTrip) {
  const std::string text =
      "exercise X\nB: test B; stack C\nC: prune; stack -\nresult A B\ntree bvh\n"
      "  group [0, 0, 2, 2]\n    A\n    B\n";
  const Submission s = parse_submission(text, "s.txt");
  ASSERT_EQ(s.steps.size(), 2u);
  EXPECT_TRUE(s.steps[1].pruned);
  EXPECT_EQ(s.result_set, (std::vector<std::string>{"A", "B"}));
  ASSERT_EQ(s.trees.size(), 1u);
  EXPECT_EQ(s.trees[0].structure, StructureKind::bvh);
  ASSERT_TRUE(s.trees[0].nodes[0].box);
  EXPECT_EQ(s.trees[0].nodes[0].box->max.x, 2);
  const Submission again = parse_submission(submission_to_text(s), "again.txt");
  EXPECT_EQ(submission_to_json(again), submission_to_json(s));
  const Submission from_json = submission_from_json(submission_to_json(s), "s.json");
  EXPECT_EQ(submission_to_json(from_json), submission_to_json(s));
}

TEST(Notation, BadGroupsAndPrunesSayWhere) {
  EXPECT_NE(read_error("tree bvh\n  group [0, 0, 2]\n    A\n").find("line 2, column 3"),
            std::string::npos);
  EXPECT_NE(read_error("tree bvh\n  group [2, 0, 0, 2]\n    A\n").find("min <= max"),
            std::string::npos);
  EXPECT_NE(read_error("tree bvh\n  group\n").find("no members"), std::string::npos);
  EXPECT_NE(read_error("C: prune x; stack -\n").find("after \"prune\""), std::string::npos);
  // Outside a BVH, and before anything but a box, "group" is a body's name.
  EXPECT_EQ(read_error("tree kdtree\n  group\n"), "");
  const Submission named = parse_submission("tree bvh\n  group\n    group b\n    c\n", "s.txt");
  ASSERT_EQ(named.trees.size(), 1u);
  EXPECT_EQ(named.trees[0].nodes[1].objects, (std::vector<std::string>{"group", "b"}));
  // A result may list bodies with commas.
  EXPECT_EQ(parse_submission("1:\nresult A,B\n", "s.txt").result_set,
            (std::vector<std::string>{"A", "B"}));
}

// The continued traversal: for every inner node the structure's own
// traversal opens, the step worked out from the tree cut down to the path
// to it gives the same case and pushes.
template <class Build>
void check_inner_steps(StructureKind kind, Build build, int scenes) {
  const std::string& name = to_string(kind);
  int checked = 0;
  for (int seed = 0; seed < scenes; ++seed) {
    testing::SceneGenerator gen(static_cast<unsigned>(9000 + seed));
    const Scene scene = gen.scene(3 + seed % 9);
    const auto structure = build(scene);
    for (int r = 0; r < 6; ++r) {
      const Ray ray = gen.ray(scene, {});
      const Trace full = record_trace(structure, kind, scene, ray, {TraversalMode::exact, false});
      Trace bare = full;
      bare.steps.resize(1);  // no opened node to copy from
      for (const TraceStep& s : full.steps) {
        if (s.action != StepAction::inner) continue;
        const detail::InnerStep got = detail::inner_step(bare, s.node);
        EXPECT_EQ(got.pushed, s.pushed) << name << " seed " << seed << " node " << s.node;
        if (kind != StructureKind::bvh) {
          EXPECT_EQ(got.kd_case, s.kd_case) << name << " seed " << seed;
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, scenes);
}

TEST(Continuation, InnerStepsEqualTheStructuresOwnOnRandomTrees) {
  check_inner_steps(
      StructureKind::kdtree, [](const Scene& s) { return KdTree::build(s, {.max_depth = 5}); },
      150);
  check_inner_steps(
      StructureKind::quadtree, [](const Scene& s) { return QuadTree::build(s, {.max_depth = 4}); },
      150);
  check_inner_steps(
      StructureKind::bsp, [](const Scene& s) { return BspTree::build(s, {}); }, 150);
  check_inner_steps(
      StructureKind::bvh, [](const Scene& s) { return Bvh::build(s, {}); }, 150);
}

}  // namespace
}  // namespace scenetree::grade
