// The trace layer on small hand-made kD-trees: the fields of every step the
// TraceRecorder writes, the captions (both languages, naming the lecture's
// case, flagging where the lecture's rule goes wrong), the text table and
// the Czech number format.
#include <scenetree/trace/trace.hpp>

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <scenetree/structures/kdtree.hpp>
#include <scenetree/trace/captions.hpp>

#include "support/unit_scene.hpp"

namespace scenetree {
namespace {

using testing::make_scene;
using testing::Named;

using Ids = std::vector<int>;

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

#define EXPECT_HAS(text, part) EXPECT_TRUE(has(text, part)) << "in: " << (text)
#define EXPECT_HAS_NOT(text, part) EXPECT_FALSE(has(text, part)) << "in: " << (text)

const Rect kBounds{{0, 0}, {10, 10}};

// One cut x = 5 (max_depth 1): node 0 = "1", node 1 = the low leaf, node 2 = the high leaf.
KdTree one_cut(const Scene& scene) {
  KdTree tree = KdTree::build(scene, {.max_depth = 1, .max_objects = 1});
  EXPECT_EQ(tree.nodes().size(), 3u);
  return tree;
}

Trace trace_of(const Scene& scene, const Ray& ray, TraversalMode mode, bool mailbox = false) {
  return record_trace(one_cut(scene), StructureKind::kdtree, scene, ray, {mode, mailbox});
}

// A left, B right of x = 5; the ray y = 5 from x = 0.5 crosses the cut at t = 4.5 (6.3).
Scene two_boxes() {
  return make_scene(kBounds, {{"A", Rect{{1, 4}, {2, 6}}}, {"B", Rect{{7, 4}, {8, 6}}}});
}

// The long segment A lies in both leaves, the ray meets it at t = 6.9 (beyond
// the first cell, which ends at 4.5); B, right of the cut, at t = 5.5.
Scene long_body_scene() {
  return make_scene(kBounds, {{"A", Segment{{1, 1}, {9, 6}}}, {"B", Rect{{6, 4}, {6.5, 6}}}});
}
const Ray kAcross{{0.5, 5}, {1, 0}};

// ---------------------------------------------------------------------------
// Step fields

TEST(TraceRecorder, StepsOfAHitInTheFirstLeaf) {
  const Trace trace = trace_of(two_boxes(), kAcross, TraversalMode::exact);
  ASSERT_EQ(trace.steps.size(), 4u);
  for (std::size_t i = 0; i < trace.steps.size(); ++i)
    EXPECT_EQ(trace.steps[i].index, static_cast<int>(i));

  const TraceStep& start = trace.steps[0];
  EXPECT_EQ(start.action, StepAction::start);
  EXPECT_EQ(start.stack, Ids({0}));
  ASSERT_TRUE(start.interval.has_value());
  EXPECT_EQ(start.interval->t_enter, 0.0);
  EXPECT_EQ(start.interval->t_exit, 9.5);

  const TraceStep& inner = trace.steps[1];
  EXPECT_EQ(inner.action, StepAction::inner);
  EXPECT_EQ(inner.node, 0);
  EXPECT_EQ(inner.label, "1");
  EXPECT_EQ(inner.interval->t_enter, 0.0);
  EXPECT_EQ(inner.interval->t_exit, 9.5);
  EXPECT_EQ(inner.t_split, 4.5);
  EXPECT_EQ(inner.kd_case, KdCase::both);
  EXPECT_EQ(inner.kd_reason, KdCaseReason::between);
  EXPECT_EQ(inner.near_child, 1);
  EXPECT_EQ(inner.far_child, 2);
  EXPECT_EQ(inner.pushed, Ids({2, 1}));  // push order: far first
  EXPECT_EQ(inner.stack, Ids({2, 1}));   // bottom first: the near child on top
  EXPECT_FALSE(inner.has_accepted);

  const TraceStep& leaf = trace.steps[2];
  EXPECT_EQ(leaf.action, StepAction::leaf);
  EXPECT_EQ(leaf.node, 1);
  EXPECT_EQ(leaf.label, "A");
  EXPECT_EQ(leaf.interval->t_enter, 0.0);
  EXPECT_EQ(leaf.interval->t_exit, 4.5);
  ASSERT_EQ(leaf.tested.size(), 1u);
  EXPECT_EQ(leaf.tested[0].object, 0);
  EXPECT_TRUE(leaf.tested[0].hit);
  EXPECT_EQ(leaf.tested[0].t, 0.5);
  EXPECT_TRUE(leaf.has_accepted);
  EXPECT_EQ(leaf.accepted, 0);
  EXPECT_EQ(leaf.best.object, 0);
  EXPECT_EQ(leaf.best.point, (Vec2{1, 5}));
  EXPECT_EQ(leaf.stack, Ids({2}));

  const TraceStep& done = trace.steps[3];
  EXPECT_EQ(done.action, StepAction::done);
  EXPECT_EQ(done.node, -1);
  EXPECT_EQ(done.best.object, 0);
  EXPECT_EQ(trace.result.object, 0);
  EXPECT_EQ(trace.result.t, 0.5);
  EXPECT_EQ(trace.result.point, (Vec2{1, 5}));
  EXPECT_EQ(trace.stats.inner_visited, 1);
  EXPECT_EQ(trace.stats.leaves_visited, 1);
  EXPECT_EQ(trace.stats.object_tests, 1);
  EXPECT_FALSE(trace.exact_result.has_value());  // only lecture mode computes it
}

TEST(TraceRecorder, StackIsBottomFirstThroughTwoLevels) {
  // Quarters of [0, 8]^2: 0 "1" x=4 {1 "2" y=4 {2 A, 3 C}, 4 "3" y=4 {5 B, 6 D}}.
  // The ray y = 0.5 runs below every body: root by 6.3, then both y-cuts parallel.
  const Scene scene = make_scene({{0, 0}, {8, 8}}, {{"A", Rect{{1, 1}, {2, 2}}},
                                                    {"B", Rect{{5, 1}, {6, 2}}},
                                                    {"C", Rect{{1, 5}, {2, 6}}},
                                                    {"D", Rect{{5, 5}, {6, 6}}}});
  const KdTree tree = KdTree::build(scene, {.max_depth = 8, .max_objects = 1});
  const Trace trace = record_trace(tree, StructureKind::kdtree, scene, {{0.5, 0.5}, {1, 0}},
                                   {TraversalMode::exact, false});
  ASSERT_EQ(trace.steps.size(), 7u);
  const std::vector<StepAction> actions = {StepAction::start, StepAction::inner, StepAction::inner,
                                           StepAction::leaf,  StepAction::inner, StepAction::leaf,
                                           StepAction::done};
  const std::vector<int> nodes = {-1, 0, 1, 2, 4, 5, -1};
  const std::vector<std::string> labels = {"", "1", "2", "A", "3", "B", ""};
  const std::vector<Ids> stacks = {{0}, {4, 1}, {4, 2}, {4}, {5}, {}, {}};
  const std::vector<Ids> pushed = {{}, {4, 1}, {2}, {}, {5}, {}, {}};
  for (std::size_t i = 0; i < trace.steps.size(); ++i) {
    const TraceStep& s = trace.steps[i];
    EXPECT_EQ(s.index, static_cast<int>(i));
    EXPECT_EQ(s.action, actions[i]) << "step " << i;
    EXPECT_EQ(s.node, nodes[i]) << "step " << i;
    EXPECT_EQ(s.label, labels[i]) << "step " << i;
    EXPECT_EQ(s.stack, stacks[i]) << "step " << i;
    EXPECT_EQ(s.pushed, pushed[i]) << "step " << i;
  }
  EXPECT_EQ(trace.steps[2].kd_reason, KdCaseReason::parallel);
  EXPECT_EQ(trace.steps[2].interval->t_exit, 3.5);
  EXPECT_EQ(trace.steps[4].interval->t_enter, 3.5);
  EXPECT_FALSE(trace.steps[3].tested.at(0).hit);
  EXPECT_EQ(trace.steps[3].accepted, -1);
  EXPECT_FALSE(trace.result.hit());
  EXPECT_EQ(trace.stats.inner_visited, 3);
  EXPECT_EQ(trace.stats.leaves_visited, 2);
}

TEST(TraceRecorder, DrivenDirectlyItRecordsTheSameSteps) {
  const Scene scene = two_boxes();
  const KdTree tree = one_cut(scene);
  const TreeModel model = tree.to_model(scene);
  const TraversalOptions options{TraversalMode::exact, false};
  TraceRecorder recorder(scene, model, kAcross, options);
  tree.traverse(scene, kAcross, options, recorder);
  const Trace trace = record_trace(tree, StructureKind::kdtree, scene, kAcross, options);
  ASSERT_EQ(recorder.steps().size(), trace.steps.size());
  for (std::size_t i = 0; i < trace.steps.size(); ++i) {
    EXPECT_EQ(recorder.steps()[i].action, trace.steps[i].action);
    EXPECT_EQ(recorder.steps()[i].stack, trace.steps[i].stack);
    EXPECT_EQ(recorder.steps()[i].caption.en, trace.steps[i].caption.en);
    EXPECT_EQ(recorder.steps()[i].caption.cs, trace.steps[i].caption.cs);
  }
  EXPECT_EQ(recorder.result().object, 0);
  EXPECT_EQ(recorder.stats().object_tests, 1);
}

TEST(TraceRecorder, RayMissingTheRootGivesAnEmptyStartAndADoneStep) {
  const Trace trace = trace_of(two_boxes(), {{-1, -1}, {-1, 0}}, TraversalMode::exact);
  ASSERT_EQ(trace.steps.size(), 2u);
  EXPECT_EQ(trace.steps[0].action, StepAction::start);
  EXPECT_TRUE(trace.steps[0].stack.empty());
  EXPECT_FALSE(trace.steps[0].interval.has_value());
  EXPECT_HAS(trace.steps[0].caption.en, "misses");
  EXPECT_HAS(trace.steps[0].caption.cs, "míjí");
  EXPECT_EQ(trace.steps[1].action, StepAction::done);
  EXPECT_EQ(trace.steps[1].index, 1);
  EXPECT_FALSE(trace.result.hit());
  EXPECT_HAS(trace.steps[1].caption.en, "no body was hit");
}

TEST(TraceRecorder, MailboxMarksTheCachedTest) {
  const Trace trace = trace_of(long_body_scene(), kAcross, TraversalMode::exact, true);
  ASSERT_EQ(trace.steps.size(), 5u);
  const TraceStep& second = trace.steps[3];
  EXPECT_EQ(second.label, "A,B");
  ASSERT_EQ(second.tested.size(), 2u);
  EXPECT_TRUE(second.tested[0].cached);
  EXPECT_FALSE(second.tested[1].cached);
  EXPECT_HAS(second.caption.en, "A is hit at t = 6.90 (tested before: the mailbox remembers it)");
  EXPECT_HAS(second.caption.cs,
             "těleso A je protnuto v t = 6,90 (testováno dříve: pamatujeme si výsledek)");
  EXPECT_EQ(trace.stats.mailbox_skips, 1);
  EXPECT_HAS(trace.steps[4].caption.en, "saved by the mailbox: 1");
  EXPECT_HAS(trace.steps[4].caption.cs, "ušetřeno díky zapamatování testovaných těles: 1");
}

// ---------------------------------------------------------------------------
// Captions

// Every case of step 6 and both modes: a list of traces to check captions on.
std::vector<Trace> every_case() {
  const Scene boxes = two_boxes();
  const Scene corner =
      make_scene(kBounds, {{"A", Rect{{1.5, 9}, {3, 10}}}, {"B", Rect{{7, 4}, {8, 6}}}});
  const Scene below =
      make_scene(kBounds, {{"A", Rect{{1, 1}, {2, 2}}}, {"B", Rect{{8, 0}, {10, 2}}}});
  const Scene along =
      make_scene(kBounds, {{"A", Rect{{1, 4}, {5, 6}}}, {"B", Rect{{5, 2}, {8, 3}}}});
  const Scene on = make_scene(kBounds, {{"A", Rect{{3, 4}, {5, 6}}}, {"B", Rect{{7, 4}, {8, 6}}}});
  std::vector<Trace> traces;
  for (TraversalMode mode : {TraversalMode::exact, TraversalMode::lecture}) {
    for (bool mailbox : {false, true}) {
      traces.push_back(trace_of(boxes, kAcross, mode, mailbox));              // 6.3
      traces.push_back(trace_of(corner, {{1, 9}, {1, 1}}, mode, mailbox));    // 6.1
      traces.push_back(trace_of(below, {{3, -6}, {1, 1}}, mode, mailbox));    // 6.2
      traces.push_back(trace_of(boxes, {{6, 5}, {1, 0}}, mode, mailbox));     // behind
      traces.push_back(trace_of(boxes, {{2, -1}, {0, 1}}, mode, mailbox));    // parallel
      traces.push_back(trace_of(along, {{5, -1}, {0, 1}}, mode, mailbox));    // along the cut
      traces.push_back(trace_of(on, {{5, 5}, {1, 0}}, mode, mailbox));        // origin on it
      traces.push_back(trace_of(boxes, {{-1, -1}, {-1, 0}}, mode, mailbox));  // misses
      traces.push_back(trace_of(long_body_scene(), kAcross, mode, mailbox));  // outside the cell
    }
  }
  return traces;
}

TEST(TraceCaptions, EveryStepHasAnEnglishAndACzechCaption) {
  for (const Trace& trace : every_case()) {
    for (const TraceStep& s : trace.steps) {
      EXPECT_FALSE(s.caption.en.empty()) << "step " << s.index << " " << to_string(s.action);
      EXPECT_FALSE(s.caption.cs.empty()) << "step " << s.index << " " << to_string(s.action);
      EXPECT_NE(s.caption.en, s.caption.cs);
    }
  }
}

const TraceStep& first_inner(const Trace& trace) {
  for (const TraceStep& s : trace.steps)
    if (s.action == StepAction::inner) return s;
  ADD_FAILURE() << "no inner step";
  return trace.steps.front();
}
// The step lives in the trace: never take it from a temporary.
const TraceStep& first_inner(Trace&&) = delete;

TEST(TraceCaptions, BetweenNamesStep63AndBothChildren) {
  const Trace s_trace = trace_of(two_boxes(), kAcross, TraversalMode::lecture);
  const TraceStep& s = first_inner(s_trace);
  EXPECT_EQ(s.kd_reason, KdCaseReason::between);
  EXPECT_HAS(s.caption.en, "Pop node 1.");
  EXPECT_HAS(s.caption.en, "P_1 lies between P_N and P_F");
  EXPECT_HAS(s.caption.en, "6.3");
  EXPECT_HAS(s.caption.en, "first the far child (leaf B), then the near child (leaf A)");
  EXPECT_HAS(s.caption.cs, "6(3)");
  EXPECT_HAS(s.caption.cs, "nejprve vzdálenější uzel (list B) a pak bližší uzel (list A)");
}

TEST(TraceCaptions, BeyondFarNamesStep61) {
  const Scene corner =
      make_scene(kBounds, {{"A", Rect{{1.5, 9}, {3, 10}}}, {"B", Rect{{7, 4}, {8, 6}}}});
  const Trace s_trace = trace_of(corner, {{1, 9}, {1, 1}}, TraversalMode::lecture);
  const TraceStep& s = first_inner(s_trace);
  EXPECT_EQ(s.kd_reason, KdCaseReason::beyond_far);
  EXPECT_HAS(s.caption.en, "P_1 lies beyond P_F");
  EXPECT_HAS(s.caption.en, "6.1");
  EXPECT_HAS(s.caption.en, "only the near child (leaf A)");
  EXPECT_HAS_NOT(s.caption.en, "6.2");
  EXPECT_HAS(s.caption.cs, "6(1)");
  EXPECT_HAS(s.caption.cs, "jen bližší uzel (list A)");
}

TEST(TraceCaptions, BeforeNearNamesStep62) {
  const Scene below =
      make_scene(kBounds, {{"A", Rect{{1, 1}, {2, 2}}}, {"B", Rect{{8, 0}, {10, 2}}}});
  const Trace s_trace = trace_of(below, {{3, -6}, {1, 1}}, TraversalMode::lecture);
  const TraceStep& s = first_inner(s_trace);
  EXPECT_EQ(s.kd_reason, KdCaseReason::before_near);
  EXPECT_HAS(s.caption.en, "P_1 lies before P_N");
  EXPECT_HAS(s.caption.en, "6.2");
  EXPECT_HAS(s.caption.en, "only the far child (leaf B)");
  EXPECT_HAS(s.caption.cs, "6(2)");
  EXPECT_HAS(s.caption.cs, "jen vzdálenější uzel (list B)");
}

TEST(TraceCaptions, TheOtherReasonsAreExplained) {
  const Scene along =
      make_scene(kBounds, {{"A", Rect{{1, 4}, {5, 6}}}, {"B", Rect{{5, 2}, {8, 3}}}});
  const Scene on = make_scene(kBounds, {{"A", Rect{{3, 4}, {5, 6}}}, {"B", Rect{{7, 4}, {8, 6}}}});
  const Trace behind_trace = trace_of(two_boxes(), {{6, 5}, {1, 0}}, TraversalMode::exact);
  const TraceStep& behind = first_inner(behind_trace);
  EXPECT_EQ(behind.kd_reason, KdCaseReason::behind_origin);
  EXPECT_HAS(behind.caption.en, "behind its origin");
  EXPECT_HAS(behind.caption.en, "only the near child (leaf B)");
  EXPECT_HAS(behind.caption.cs, "za jeho počátkem");
  const Trace parallel_trace = trace_of(two_boxes(), {{2, -1}, {0, 1}}, TraversalMode::exact);
  const TraceStep& parallel = first_inner(parallel_trace);
  EXPECT_EQ(parallel.kd_reason, KdCaseReason::parallel);
  EXPECT_HAS(parallel.caption.en, "parallel to the cut");
  EXPECT_HAS(parallel.caption.cs, "rovnoběžný");
  const Trace run_trace = trace_of(along, {{5, -1}, {0, 1}}, TraversalMode::exact);
  const TraceStep& run = first_inner(run_trace);
  EXPECT_EQ(run.kd_reason, KdCaseReason::along_cut);
  EXPECT_HAS(run.caption.en, "along the cut");
  EXPECT_HAS(run.caption.en, "far child (leaf B), then the near child (leaf A)");
  EXPECT_HAS(run.caption.cs, "po řezu");
  const Trace origin_trace = trace_of(on, {{5, 5}, {1, 0}}, TraversalMode::exact);
  const TraceStep& origin = first_inner(origin_trace);
  EXPECT_EQ(origin.kd_reason, KdCaseReason::origin_on_cut);
  EXPECT_HAS(origin.caption.en, "starts on the cut");
  EXPECT_HAS(origin.caption.en, "near child (leaf B)");
  EXPECT_HAS(origin.caption.en, "far child (leaf A)");
  EXPECT_HAS(origin.caption.cs, "začíná na řezu");
}

TEST(TraceCaptions, StartNamesTheRootAndTheInterval) {
  const Trace trace = trace_of(two_boxes(), kAcross, TraversalMode::exact);
  EXPECT_HAS(trace.steps[0].caption.en,
             "P_N (t = 0.00) and P_F (t = 9.50), so node 1 goes on the stack");
  EXPECT_HAS(trace.steps[0].caption.cs,
             "P_N (t = 0,00) a P_F (t = 9,50), na zásobník vložíme uzel 1");
}

TEST(TraceCaptions, LectureLeafWithAHitOutsideTheCellSaysTheAnswerIsWrong) {
  const Trace trace = trace_of(long_body_scene(), kAcross, TraversalMode::lecture);
  ASSERT_EQ(trace.steps.size(), 4u);
  ASSERT_TRUE(trace.exact_result.has_value());
  EXPECT_EQ(trace.exact_result->object, 1);
  EXPECT_EQ(trace.exact_result->t, 5.5);
  EXPECT_EQ(trace.result.object, 0);
  EXPECT_DOUBLE_EQ(trace.result.t, 6.9);
  const TraceStep& leaf = trace.steps[2];
  EXPECT_EQ(leaf.accepted, 0);
  EXPECT_TRUE(leaf.best_outside_cell);
  EXPECT_HAS(leaf.caption.en, "The nearest hit in this leaf is A at t = 6.90");
  EXPECT_HAS(leaf.caption.en, "outside this cell (beyond P_F at t = 4.50)");
  EXPECT_HAS(leaf.caption.en, "a nearer body, B at t = 5.50");
  EXPECT_HAS(leaf.caption.en, "the lecture's answer is wrong here");
  EXPECT_HAS(leaf.caption.cs, "mimo tuto buňku (za P_F v t = 4,50)");
  EXPECT_HAS(leaf.caption.cs, "bližší těleso, B v t = 5,50");
  EXPECT_HAS(leaf.caption.cs, "chybná");
  const TraceStep& done = trace.steps[3];
  EXPECT_HAS(done.caption.en, "Result: the ray hits A at t = 6.90, in the point (7.40, 5.00).");
  EXPECT_HAS(done.caption.en, "the true closest hit is B at t = 5.50");
  EXPECT_HAS(done.caption.cs, "v bodě [7,40; 5,00]");
  EXPECT_HAS(done.caption.cs, "skutečně nejbližší průsečík je B v t = 5,50");
}

TEST(TraceCaptions, LectureLeafWithAHitOutsideTheCellThatIsStillRight) {
  // Without B (C lies elsewhere), A at t = 6.9 is the true answer too.
  const Scene scene =
      make_scene(kBounds, {{"A", Segment{{1, 1}, {9, 6}}}, {"C", Rect{{1, 8}, {2, 9}}}});
  const Trace trace = trace_of(scene, kAcross, TraversalMode::lecture);
  ASSERT_EQ(trace.steps.size(), 4u);
  const TraceStep& leaf = trace.steps[2];
  EXPECT_TRUE(leaf.best_outside_cell);
  EXPECT_HAS(leaf.caption.en, "happens to be right");
  EXPECT_HAS(leaf.caption.cs, "náhodou správná");
  EXPECT_HAS_NOT(leaf.caption.en, "wrong");
  EXPECT_HAS_NOT(trace.steps[3].caption.en, "true closest hit");
}

TEST(TraceCaptions, ExactLeafWithAHitOutsideTheCellGoesOn) {
  const Trace trace = trace_of(long_body_scene(), kAcross, TraversalMode::exact);
  ASSERT_EQ(trace.steps.size(), 5u);
  EXPECT_HAS(
      trace.steps[2].caption.en,
      "The nearest hit so far, A at t = 6.90, lies outside this cell (beyond P_F at t = 4.50)");
  EXPECT_HAS(trace.steps[2].caption.en, "Next comes the top of the stack, leaf A,B.");
  EXPECT_HAS(trace.steps[3].caption.en, "B at t = 5.50, lies inside this cell");
  EXPECT_HAS(trace.steps[4].caption.en,
             "Result: the ray hits B at t = 5.50, in the point (6.00, 5.00).");
  EXPECT_HAS_NOT(trace.steps[4].caption.en, "lecture's answer");
}

TEST(TraceCaptions, LectureAnswerAlongTheCutNamesTheTrueHit) {
  // The lecture pushes only the near (left) child and answers A at t = 5;
  // B, touching the cut from the right, is hit at t = 3.
  const Scene along =
      make_scene(kBounds, {{"A", Rect{{1, 4}, {5, 6}}}, {"B", Rect{{5, 2}, {8, 3}}}});
  const Trace trace = trace_of(along, {{5, -1}, {0, 1}}, TraversalMode::lecture);
  EXPECT_EQ(trace.result.object, 0);
  EXPECT_EQ(trace.result.t, 5.0);
  ASSERT_TRUE(trace.exact_result.has_value());
  EXPECT_EQ(trace.exact_result->object, 1);
  EXPECT_HAS(trace.steps.back().caption.en, "the true closest hit is B at t = 3.00");
  EXPECT_HAS(trace.steps.back().caption.cs, "skutečně nejbližší průsečík je B v t = 3,00");
}

// Regression test for a bug found by this test (TraceRecorder::done): when the
// lecture's traversal hits nothing but the exact traversal does, the done
// caption said only "no body was hit" and never named the true closest hit,
// although the contract asks the lecture-mode trace to say where the two
// modes differ. Fixed in commit 184ca18.
// Ray up the cut x = 5: the lecture visits the left leaf only (A, missed);
// B touches the cut from the right and is hit at t = 3.
TEST(TraceCaptions, LectureMissWhereExactModeHitsNamesTheTrueHit) {
  const Scene scene =
      make_scene(kBounds, {{"A", Rect{{1, 1}, {2, 2}}}, {"B", Rect{{5, 2}, {8, 3}}}});
  const Trace trace = trace_of(scene, {{5, -1}, {0, 1}}, TraversalMode::lecture);
  EXPECT_FALSE(trace.result.hit());
  ASSERT_TRUE(trace.exact_result.has_value());
  EXPECT_EQ(trace.exact_result->object, 1);
  EXPECT_EQ(trace.exact_result->t, 3.0);
  const TraceStep& done = trace.steps.back();
  EXPECT_EQ(done.action, StepAction::done);
  EXPECT_HAS(done.caption.en, "B at t = 3.00");
  EXPECT_HAS(done.caption.cs, "B v t = 3,00");

  // The same gap from the origin on the cut: the lecture goes right only (B
  // is missed), the exact mode also finds A, on whose edge the ray starts.
  const Scene on = make_scene(kBounds, {{"A", Rect{{3, 4}, {5, 6}}}, {"B", Rect{{7, 0}, {8, 1}}}});
  const Trace from_cut = trace_of(on, {{5, 5}, {1, 0}}, TraversalMode::lecture);
  EXPECT_FALSE(from_cut.result.hit());
  ASSERT_TRUE(from_cut.exact_result.has_value());
  EXPECT_EQ(from_cut.exact_result->object, 0);
  EXPECT_EQ(from_cut.exact_result->t, 0.0);
  EXPECT_HAS(from_cut.steps.back().caption.en, "A at t = 0.00");
  EXPECT_HAS(from_cut.steps.back().caption.cs, "A v t = 0,00");
}

// ---------------------------------------------------------------------------
// The text table and Czech numbers

TEST(TraceTable, EndsWithTheResultLine) {
  const Trace trace = trace_of(two_boxes(), kAcross, TraversalMode::exact);
  const std::string en = format_trace_table(trace, "en");
  EXPECT_HAS(en, "step  action node");
  EXPECT_HAS(en, "A@0.50  => accepted A");
  EXPECT_HAS(en, "[B A]");  // pushed and stack by label, bottom first
  const std::string result_en = "result: A t=0.50 (1.00, 5.00)\n";
  ASSERT_GE(en.size(), result_en.size());
  EXPECT_EQ(en.substr(en.size() - result_en.size()), result_en);

  const std::string cs = format_trace_table(trace, "cs");
  EXPECT_HAS(cs, "krok  akce");
  EXPECT_HAS(cs, "A@0,50  => přijato A");
  EXPECT_HAS(cs, "9,50");
  EXPECT_HAS_NOT(cs, "9.50");
  const std::string result_cs = "výsledek: A t=0,50 [1,00; 5,00]\n";
  ASSERT_GE(cs.size(), result_cs.size());
  EXPECT_EQ(cs.substr(cs.size() - result_cs.size()), result_cs);
}

TEST(TraceTable, MissAndMailboxRows) {
  const Trace miss = trace_of(two_boxes(), {{-1, -1}, {-1, 0}}, TraversalMode::exact);
  EXPECT_HAS(format_trace_table(miss, "en"), "result: no hit\n");
  EXPECT_HAS(format_trace_table(miss, "cs"), "výsledek: nic\n");
  const Trace mailbox = trace_of(long_body_scene(), kAcross, TraversalMode::exact, true);
  const std::string table = format_trace_table(mailbox, "en");
  EXPECT_HAS(table, "A@6.90* B@5.50  => accepted B");
  EXPECT_HAS(table, "result: B t=5.50 (6.00, 5.00)\n");
}

TEST(CzechNumbers, UseADecimalComma) {
  EXPECT_EQ(captions::number(4.2, false), "4.20");
  EXPECT_EQ(captions::number(4.2, true), "4,20");
  EXPECT_EQ(captions::number(1234.5, true), "1234,50");
  EXPECT_EQ(captions::number(-2.5, true), "-2,50");
  EXPECT_EQ(captions::number(-0.0, false), "0.00");
  EXPECT_EQ(captions::number(-0.001, true), "0,00");
  EXPECT_EQ(captions::point({10.2, 3.1}, false), "(10.20, 3.10)");
  EXPECT_EQ(captions::point({10.2, 3.1}, true), "[10,20; 3,10]");
  EXPECT_EQ(captions::node_name("2", false, true), "uzel 2");
  EXPECT_EQ(captions::node_name("A", true, true), "list A");
  EXPECT_EQ(captions::node_name("A", true, false), "leaf A");
}

TEST(CzechNumbers, ShortAndFullNumbersTakeTheLanguage) {
  EXPECT_EQ(captions::number(0.5, false, 1), "0.5");
  EXPECT_EQ(captions::number(0.5, true, 1), "0,5");
  EXPECT_EQ(captions::number(2, true, 0), "2");
  EXPECT_EQ(captions::number(-0.01, true, 1), "0,0");
  EXPECT_EQ(captions::short_number(358.55370928684437, false), "358.55");
  EXPECT_EQ(captions::short_number(0.8500000000000008, false), "0.85");
  EXPECT_EQ(captions::short_number(7.5, true), "7,5");
  EXPECT_EQ(captions::short_number(2, true), "2");
  EXPECT_EQ(captions::short_number(1200, false), "1200");
  EXPECT_EQ(captions::short_number(-0.001, false), "0");
  EXPECT_EQ(captions::short_number(0.125, false, 6), "0.125");
  EXPECT_EQ(captions::short_number(0.125, true), "0,13");
  EXPECT_EQ(captions::short_number(-0.125, false), "-0.13");
  EXPECT_EQ(captions::short_number(12.34, true, 1), "12,3");
  EXPECT_EQ(captions::short_point({9.3, 0}, false), "(9.3, 0)");
  EXPECT_EQ(captions::short_point({5, 7.5}, true), "[5; 7,5]");
  EXPECT_EQ(captions::full_number(1.0 / 3, false), "0.3333333333333333");
  EXPECT_EQ(captions::full_number(7.5, true), "7,5");
  EXPECT_STREQ(captions::list_separator(true), "; ");
  EXPECT_STREQ(captions::list_separator(false), ", ");
}

TEST(CzechNumbers, CaptionsInCzechHaveNoDecimalPoint) {
  for (const Trace& trace : every_case()) {
    for (const TraceStep& s : trace.steps) {
      // Every t in a Czech caption is written "d,dd": no digit, point, digit.
      for (std::size_t i = 1; i + 1 < s.caption.cs.size(); ++i) {
        const char c = s.caption.cs[i];
        const bool digit_before = s.caption.cs[i - 1] >= '0' && s.caption.cs[i - 1] <= '9';
        const bool digit_after = s.caption.cs[i + 1] >= '0' && s.caption.cs[i + 1] <= '9';
        EXPECT_FALSE(c == '.' && digit_before && digit_after) << s.caption.cs;
      }
    }
  }
}

}  // namespace
}  // namespace scenetree
