// Grading: every shipped exercise's reference scores full; hand-made wrong
// submissions score what the rubric says with the expected first mistake;
// broken and hostile submissions score 0 with a clear message; the reports
// carry the fields Gradescope and PrairieLearn read.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/report.hpp>
#include <scenetree/grade/submission.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/io/json_io.hpp>

#include "../support/grading.hpp"

namespace scenetree::grade {
namespace {

using namespace scenetree::testing;

const std::string kKd1 =
    "student xnovak01\n"
    "1: both; stack 2 A\n"
    "A: test A; stack 2\n"
    "2: far; stack 3\n"
    "3: both; stack 4 C\n"
    "C: test C; stack 4\n"
    "result C\n";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

class EveryExercise : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryExercise, ReferenceSolutionScoresFullInJsonAndText) {
  const GradingExercise ex = load(GetParam());
  const Submission solution = solve(ex);
  const GradeResult json_grade =
      grade_submission(ex, submission_from_json(submission_to_json(solution), "solution.json"));
  EXPECT_DOUBLE_EQ(json_grade.score, ex.max_score());
  EXPECT_FALSE(json_grade.first_mistake);
  const GradeResult text_grade = grade_text(ex, submission_to_text(solution));
  EXPECT_DOUBLE_EQ(text_grade.score, ex.max_score());
  EXPECT_EQ(ex.max_score(), 10);
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryExercise, ::testing::Values("KD1", "KD2", "SD1"));

TEST(KD1Grade, HandWrittenSolutionScoresFull) {
  const GradeResult r = grade_text(load("KD1"), kKd1);
  EXPECT_EQ(r.score, 10);
  EXPECT_EQ(r.student, "xnovak01");
}

TEST(KD1Grade, WrongCaseIsTheFirstMistakeExplainedBy62) {
  // Step 3: node 2 is case 6.2 (far); "both" also pushes D.
  const std::string text = replace(replace(kKd1, "2: far; stack 3", "2: both; stack 3 D"),
                                   "3: both", "D: test D; stack 3\n3: both");
  const GradeResult r = grade_text(load("KD1"), text);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->step, 4);
  EXPECT_EQ(r.first_mistake->expected["case"], "far");
  EXPECT_EQ(r.first_mistake->got["case"], "both");
  EXPECT_NE(r.first_mistake->why.en.find("P_2 lies before P_N"), std::string::npos);
  EXPECT_NE(r.first_mistake->why.en.find("6.2"), std::string::npos);
  EXPECT_NE(r.first_mistake->why.cs.find("6(2)"), std::string::npos);
  // continue (the default): steps 1, 2 right; 3 wrong; D, 3, C right from the
  // student's stack; one step's credit lost: 4 of 5 steps (8 * 4/5) + result 2.
  EXPECT_NEAR(r.score, 8.4, 1e-9);
  // The correct frame, and the student's step drawn beside it.
  ASSERT_EQ(r.figures.size(), 2u);
  EXPECT_EQ(r.figures[0].step, 3);
  EXPECT_EQ(r.figures[1].name, "KD1-step-04-given");
  ASSERT_TRUE(r.figures[1].trace);
  EXPECT_EQ(r.figures[1].trace->steps[3].kd_case, KdCase::both);
  EXPECT_EQ(r.figures[1].trace->steps[3].stack.size(), 2u);
}

TEST(KD1Grade, StopRuleGivesOnlyTheStepsBeforeTheMistake) {
  io::Exercise raw = io::read_exercise(kExercises + "KD1.json");
  raw.params.after_mistake = "stop";
  const GradingExercise ex = prepare(raw);
  const GradeResult r = grade_text(ex, replace(kKd1, "2: far", "2: near"));
  // Steps 1-2 of 5 (1.6 each) + the result.
  EXPECT_NEAR(r.score, 3.2 + 2, 1e-9);
  EXPECT_EQ(r.first_mistake->step, 4);
  // The steps a mistake brings after it are not extra steps (docs' example).
  const std::string longer = replace(replace(kKd1, "2: far; stack 3", "2: both; stack 3 D"),
                                     "3: both", "D: test D; stack 3\n3: both");
  EXPECT_NEAR(grade_text(ex, longer).score, 5.2, 1e-9);
}

TEST(KD1Grade, ResyncCountsTheStepsThatFitTheReferenceInOrder) {
  io::Exercise raw = io::read_exercise(kExercises + "KD1.json");
  raw.params.after_mistake = "resync";
  const GradingExercise ex = prepare(raw);
  // One wrong step in the middle, the others right.
  const GradeResult r = grade_text(ex, replace(kKd1, "2: far; stack 3", "2: far; stack 3 D"));
  EXPECT_NEAR(r.score, 4 * 1.6 + 2, 1e-9);
}

TEST(KD1Grade, WrongPushOrderSaysFarChildFirst) {
  const GradeResult r =
      grade_text(load("KD1"), replace(kKd1, "1: both; stack 2 A", "1: both; push A 2; stack A 2"));
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->step, 2);
  EXPECT_EQ(r.first_mistake->got["pushed"], (io::json{"A", "2"}));
  EXPECT_NE(r.first_mistake->why.en.find("far child is pushed first"), std::string::npos);
  EXPECT_LT(r.score, 10);
}

TEST(KD1Grade, MissingBodyInALeaf) {
  const GradeResult r = grade_text(load("KD1"), replace(kKd1, "C: test C", "C: test -"));
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->step, 6);
  EXPECT_EQ(r.first_mistake->expected["tested"], (io::json{"C"}));
  EXPECT_NE(r.first_mistake->why.en.find("holds C"), std::string::npos);
  EXPECT_NEAR(r.score, 4 * 1.6 + 2, 1e-9);
}

TEST(KD1Grade, ExtraStepAfterTheEndCostsOneStep) {
  const GradeResult r =
      grade_text(load("KD1"), replace(kKd1, "result C", "4: both; stack C B\nresult C"));
  EXPECT_NEAR(r.score, 10 - 1.6, 1e-9);
}

TEST(KD1Grade, RubricInTheExerciseSetsThePoints) {
  io::Exercise raw = io::read_exercise(kExercises + "KD1.json");
  raw.rubric = {{"steps", 5}, {"result", 5}, {"extra_step", 2}};
  const GradingExercise ex = prepare(raw);
  EXPECT_EQ(ex.max_score(), 10);
  EXPECT_NEAR(grade_text(ex, replace(kKd1, "result C", "result D")).score, 5, 1e-9);
  EXPECT_NEAR(grade_text(ex, replace(kKd1, "result C", "4: near; stack C\nresult C")).score, 8,
              1e-9);
  raw.rubric = {{"steps", "many"}};
  EXPECT_THROW(prepare(raw), InputError);
}

TEST(KD1Grade, UnknownNodeScoresNoStepButDoesNotCrash) {
  const GradeResult r =
      grade_text(load("KD1"), "1: both; stack 9 Z\nZ: test Q; stack 9\nresult none\n");
  EXPECT_NEAR(r.score, 0, 1e-9);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->step, 2);
}

TEST(SD1Grade, CutOutsideItsCell) {
  const GradingExercise ex = load("SD1");
  Submission s = solve(ex);
  SubmittedTree& kd = s.trees[1];
  ASSERT_EQ(kd.structure, StructureKind::kdtree);
  kd.nodes[0].at = 17;
  const GradeResult r = grade_submission(ex, s);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->part, "kdtree");
  EXPECT_NE(r.first_mistake->why.en.find("does not lie inside its cell"), std::string::npos);
  EXPECT_LT(r.score, 6);
  EXPECT_GE(r.score, 5);  // the quadtree part is right
}

TEST(SD1Grade, MissingBodyInAQuadtreeLeaf) {
  const GradingExercise ex = load("SD1");
  Submission s = solve(ex);
  SubmittedTree& quad = s.trees[0];
  for (SubmittedNode& n : quad.nodes)
    if (!n.inner && n.objects == std::vector<std::string>{"B"}) {
      n.objects.clear();
      break;
    }
  const GradeResult r = grade_submission(ex, s);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->part, "quadtree");
  EXPECT_NE(r.first_mistake->why.en.find("misses B"), std::string::npos);
  // Only references (1 point) lost: the match compares the leaves by their
  // cells, so the one mistake costs once.
  EXPECT_NEAR(r.score, 5 + 1 + 3, 0.01);
}

TEST(SD1Grade, QuadtreeHas19LeavesAnd6Empty) {
  const GradingExercise ex = load("SD1");
  const Reference ref = solve_part(ex, ex.parts[0]);
  ASSERT_TRUE(ref.tree);
  const TreeStats st = compute_stats(*ref.tree, static_cast<int>(ex.exercise.scene.objects.size()));
  EXPECT_EQ(st.leaves, 19);
  EXPECT_EQ(st.empty_leaves, 6);
  const Reference kd = solve_part(ex, ex.parts[1]);
  const TreeStats ks = compute_stats(*kd.tree, static_cast<int>(ex.exercise.scene.objects.size()));
  EXPECT_EQ(ks.inner, 4);
  EXPECT_EQ(ks.leaves, 5);
}

TEST(SD1Grade, StopRuleBroken) {
  const GradingExercise ex = load("SD1");
  const std::string text =
      "tree kdtree\n  x=5\n    A\n    y=6\n      x=11\n        C\n        B C\n      D\n";
  const GradeResult r = grade_text(ex, text);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_EQ(r.first_mistake->part, "quadtree");  // missing: the first part
  bool found = false;
  for (const TestResult& t : r.tests)
    if (t.name == "kdtree: stop rule") {
      found = true;
      EXPECT_EQ(t.score, 0);
      EXPECT_NE(t.output.en.find("must be split further"), std::string::npos) << t.output.en;
    }
  EXPECT_TRUE(found);
}

TEST(Notation, ParseErrorsGiveLineColumnAndWhatWasExpected) {
  EXPECT_EQ(read_error("1: both; stak 2 A\n"),
            "s.txt: line 1, column 10: expected a case (near, far, both, or 6.1, 6.2, 6.3), "
            "\"push\", \"stack\", \"test\" or \"prune\", got \"stak\"");
  EXPECT_NE(read_error("1 both\n").find("line 1, column 1: expected a step"), std::string::npos);
  EXPECT_NE(read_error("tree kdtree\n  x=five\n").find("line 2, column 3: expected a number"),
            std::string::npos);
  EXPECT_NE(read_error("tree kdtree\n  x=5\n    A\n").find("has 1 child"), std::string::npos);
  EXPECT_NE(read_error("tree quadtree\n  split\n    SE: A\n").find("expected SW here"),
            std::string::npos);
  EXPECT_NE(read_error("tree kdtree\n  A\n  B\n").find("a second root"), std::string::npos);
  EXPECT_NE(read_error("1: both; both\n").find("given twice"), std::string::npos);
  EXPECT_NE(read_error("student \xff\n").find("not UTF-8"), std::string::npos);
  EXPECT_NE(read_error("").find("no steps"), std::string::npos);
}

TEST(Submission, JsonErrorsNameThePointer) {
  auto error = [](const std::string& text) {
    try {
      parse_submission(text, "s.json");
    } catch (const InputError& e) {
      return e.message();
    }
    return std::string();
  };
  EXPECT_EQ(error(R"({"format": "scenetree/submission@1", "steps": [{"node": "1", "case": "both"},
                {"node": "2", "case": "sideways"}]})"),
            "s.json: /steps/1/case: expected \"near\" (6.1), \"far\" (6.2) or \"both\" (6.3), "
            "got \"sideways\"");
  EXPECT_NE(
      error(R"({"format": "scenetree/submission@1", "steps": [{"nod": "1"}]})").find("/steps/0"),
      std::string::npos);
  EXPECT_NE(error(R"({"format": "scenetree/submission@1", "steps": [], "result": 5})")
                .find("s.json: /result"),
            std::string::npos);
  EXPECT_NE(error(R"({"format": "scenetree/grade@1"})").find("/format"), std::string::npos);
  EXPECT_NE(error(R"({"format": "scenetree/submission@1", "tree": {"structure": "quadtree",
                "root": {"children": [{}, {}]}}})")
                .find("/tree/root/children: a quadtree inner node has 4 children"),
            std::string::npos);
}

TEST(KD1Grade, StartStepIsOptionalAndChecked) {
  const GradingExercise ex = load("KD1");
  EXPECT_EQ(grade_text(ex, "start: stack 1\n" + kKd1).score, 10);
  const GradeResult wrong = grade_text(ex, "start: stack 2\n" + kKd1);
  ASSERT_TRUE(wrong.first_mistake);
  EXPECT_EQ(wrong.first_mistake->step, 0);
  EXPECT_NEAR(wrong.score, 10 - 1.6, 1e-9);
}

TEST(Notation, RoundTripsThroughJsonAndText) {
  const Submission s = submission_from_text(kKd1 + "tree kdtree\n  x=5\n    A\n    -\n", "k.txt");
  const Submission back = submission_from_text(submission_to_text(s), "k2.txt");
  EXPECT_EQ(submission_to_json(back), submission_to_json(s));
  EXPECT_EQ(back.steps.size(), 5u);
  EXPECT_EQ(back.trees[0].nodes.size(), 3u);
}

TEST(Hostile, InvalidJsonHugeNumbersDeepNestingScoreZeroWithAMessage) {
  const GradingExercise ex = load("KD1");
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "scenetree-grade-test";
  std::filesystem::create_directories(dir);
  auto grade_file_text = [&](const std::string& name, const std::string& text) {
    const std::string path = (dir / name).string();
    FILE* f = std::fopen(path.c_str(), "wb");
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
    return grade_file(ex, path);
  };
  const GradeResult broken = grade_file_text("broken.json", "{\"format\": ");
  EXPECT_FALSE(broken.read);
  EXPECT_EQ(broken.score, 0);
  EXPECT_NE(broken.feedback[0].en.find("line 1"), std::string::npos);
  const GradeResult huge = grade_file_text(
      "huge.json",
      R"({"format": "scenetree/submission@1", "tree": {"structure": "kdtree", "root": {"split": {"axis": "x", "at": 1e300}, "children": [{}, {}]}}})");
  EXPECT_FALSE(huge.read);
  EXPECT_NE(huge.feedback[0].en.find("/tree/root/split/at"), std::string::npos);
  const GradeResult deep =
      grade_file_text("deep.json", std::string(100000, '[') + std::string(100000, ']'));
  EXPECT_FALSE(deep.read);
  std::string nested = "tree kdtree\n";
  for (int i = 0; i < 100; ++i) nested += std::string(static_cast<std::size_t>(i), ' ') + "x=1\n";
  const GradeResult deep_text = grade_file_text("deep.txt", nested);
  EXPECT_FALSE(deep_text.read);
  EXPECT_NE(deep_text.feedback[0].en.find("deeper than 64"), std::string::npos);
  const GradeResult big = grade_file_text("big.txt", std::string(2u << 20, ' '));
  EXPECT_FALSE(big.read);
  const GradeResult missing = grade_file(ex, (dir / "none.txt").string());
  EXPECT_FALSE(missing.read);
  std::filesystem::remove_all(dir);
}

TEST(Hostile, StudentIdsBecomeSafeFileNames) {
  EXPECT_EQ(safe_file_name("xnovak01"), "xnovak01");
  for (const std::string& id :
       std::vector<std::string>{"../../etc/passwd", "/abs", "..", ".hidden", "a\\b", "a/b", "",
                                std::string("x\0y", 3), std::string(300, 'a'), "čeština"}) {
    const std::string name = safe_file_name(id);
    EXPECT_FALSE(name.empty());
    EXPECT_EQ(name.find('/'), std::string::npos) << id;
    EXPECT_EQ(name.find('\\'), std::string::npos) << id;
    EXPECT_NE(name.front(), '.') << id;
    EXPECT_LE(name.size(), 64u + 9u) << id;
  }
  EXPECT_NE(safe_file_name("a/b"), safe_file_name("a_b"));
  std::vector<GradeResult> batch(3);
  batch[0].student = batch[1].student = "same";
  batch[2].student = "../x";
  assign_file_names(batch);
  EXPECT_EQ(batch[0].file_name, "same");
  EXPECT_EQ(batch[1].file_name, "same-2");
}

TEST(Reports, GradescopeAndPrairieLearnFields) {
  const GradingExercise ex = load("KD1");
  const GradeResult r = grade_text(ex, replace(kKd1, "2: far", "2: near"));
  const io::json gs = gradescope_json(r, "en");
  for (const char* key : {"score", "max_score", "output", "visibility", "tests"})
    EXPECT_TRUE(gs.contains(key)) << key;
  for (const auto& t : gs["tests"])
    for (const char* key : {"name", "score", "max_score", "output", "visibility"})
      EXPECT_TRUE(t.contains(key)) << key;
  const io::json pl = prairielearn_json(r, "cs");
  for (const char* key : {"gradable", "score", "message", "output", "tests", "images"})
    EXPECT_TRUE(pl.contains(key)) << key;
  EXPECT_GE(pl["score"].get<double>(), 0);
  EXPECT_LE(pl["score"].get<double>(), 1);
  for (const auto& t : pl["tests"])
    for (const char* key : {"name", "points", "max_points", "message"})
      EXPECT_TRUE(t.contains(key)) << key;
  const std::string csv = csv_report({r}, "en");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "student,file,submission,score,max_score,percent,read,first_mistake,feedback");
  const io::json g = grade_to_json(r, "cs");
  EXPECT_EQ(g["format"], kGradeFormat);
  EXPECT_TRUE(g["first_mistake"]["why"].contains("en"));
  EXPECT_TRUE(g["first_mistake"]["why"].contains("cs"));
  EXPECT_EQ(base64("Man"), "TWFu");
  EXPECT_EQ(base64("Ma"), "TWE=");
}

TEST(Reports, CsvFieldsAreNeverFormulas) {
  GradeResult r;
  r.student = "=cmd|' /C calc'!A0";
  r.max_score = 10;
  const std::string csv = csv_report({r}, "en");
  EXPECT_NE(csv.find("\n'=cmd"), std::string::npos);
}

}  // namespace
}  // namespace scenetree::grade
