// Feedback a student learns from (issue 16): stacks written top first read
// the other way round for one fixed deduction, every later wrong step its
// own line with its line and column, values quoted as the notation writes
// them, one mistake of a build costing once with the statements about the
// student's tree computed from it, plurals, and the Czech of the messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/scenegraph_notation.hpp>
#include <scenetree/grade/submission.hpp>
#include <scenetree/io/exercise_io.hpp>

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

// The same, every stack written top first.
const std::string kKd1TopFirst =
    "student xnovak02\n"
    "1: both; stack A 2\n"
    "A: test A; stack 2\n"
    "2: far; stack 3\n"
    "3: both; stack C 4\n"
    "C: test C; stack 4\n"
    "result C\n";

std::string all_feedback(const GradeResult& r, bool cs) {
  std::string out;
  for (const Caption& c : r.feedback) out += (cs ? c.cs : c.en) + "\n";
  return out;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const TestResult* find_test(const GradeResult& r, const std::string& name) {
  for (const TestResult& t : r.tests)
    if (t.name == name) return &t;
  return nullptr;
}

// KD1 with its rubric changed: the exercise file copied with `rubric`.
GradingExercise kd1_with_rubric(const nlohmann::ordered_json& rubric) {
  std::ifstream in(kExercises + "KD1.json");
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(in);
  j["rubric"] = rubric;
  // Relative paths (scene, tree) stay valid beside the shipped file.
  const std::string path = kExercises + ".feedback-test-KD1.json";
  {
    std::ofstream out(path);
    out << j.dump(2);
  }
  struct Remove {
    std::string path;
    ~Remove() { std::filesystem::remove(path); }
  } remove{path};
  return prepare(io::read_exercise(path));
}

// ===========================================================================
// Point 2: a reversed stack

TEST(ReversedStack, ConsistentlyTopFirstIsReadTheOtherWayForOneDeduction) {
  const GradingExercise ex = load("KD1");
  const GradeResult r = grade_text(ex, kKd1TopFirst);
  // Every step right read the other way round; one step's share (1.6) off.
  EXPECT_NEAR(r.score, 8.4, 1e-9);
  const std::string en = all_feedback(r, false);
  const std::string cs = all_feedback(r, true);
  EXPECT_TRUE(has(en, "Your stacks are written top first")) << en;
  EXPECT_TRUE(has(en, "fixed deduction of 1.6 points")) << en;
  EXPECT_TRUE(has(cs, "Zásobníky máte zapsané od vrcholu")) << cs;
  EXPECT_TRUE(has(cs, "srážkou 1,6 b.")) << cs;
  // Not a cascade: no wrong step is listed.
  EXPECT_FALSE(has(en, "Step ")) << en;
  const TestResult* t = find_test(r, "KD1: stacks written top first");
  ASSERT_NE(t, nullptr);
  EXPECT_NEAR(t->score, -1.6, 1e-9);
  EXPECT_TRUE(has(t->output.cs, "-1,6"));
  // The written steps: step 2 (the first pop) to step 6, as the frames number them.
  for (int k = 2; k <= 6; ++k) {
    const TestResult* step = find_test(r, "KD1: step " + std::to_string(k));
    ASSERT_NE(step, nullptr);
    EXPECT_GT(step->score, 0) << k;
  }
}

TEST(ReversedStack, DeductionComesFromTheRubric) {
  const GradingExercise ex = kd1_with_rubric({{"reversed_stack", 0.5}});
  EXPECT_NEAR(grade_text(ex, kKd1TopFirst).score, 9.5, 1e-9);
  EXPECT_NEAR(grade_text(ex, kKd1).score, 10, 1e-9);
  EXPECT_THROW(kd1_with_rubric({{"reversed_stack", -1}}), InputError);
}

TEST(ReversedStack, MixedReadingsAreOrdinaryMistakes) {
  // The first stack top first, the second bottom first: not "consistently".
  std::string text = kKd1TopFirst;
  text.replace(text.find("stack C 4"), 9, "stack 4 C");
  const GradeResult r = grade_text(load("KD1"), text);
  const std::string en = all_feedback(r, false);
  EXPECT_FALSE(has(en, "written top first")) << en;
  EXPECT_TRUE(has(en, "Step 2 (line 2, column 1): the stack is \"2 A\", you wrote \"A 2\".")) << en;
  EXPECT_LT(r.score, 8.4);
}

TEST(ReversedStack, BottomFirstIsUntouched) {
  const GradeResult r = grade_text(load("KD1"), kKd1);
  EXPECT_EQ(r.score, 10);
  EXPECT_EQ(find_test(r, "KD1: stacks written top first"), nullptr);
}

// ===========================================================================
// Point 3: every wrong step explained

TEST(LaterMistakes, EachLaterWrongStepHasItsLineWithLineAndColumn) {
  // Step 3 tests C as well (wrong), step 5 takes case 6.1 at node 3 (wrong).
  const std::string text =
      "student xnovak03\n"
      "1: both; stack 2 A\n"
      "A: test A C; stack 2\n"
      "2: far; stack 3\n"
      "3: near; stack 4 C\n"
      "C: test C; stack 4\n"
      "result C\n";
  const GradeResult r = grade_text(load("KD1"), text);
  const std::string en = all_feedback(r, false);
  const std::string cs = all_feedback(r, true);
  EXPECT_TRUE(has(en, "Step 3 (line 3, column 1): the bodies tested are \"A\", you wrote \"A C\"."))
      << en;
  EXPECT_TRUE(has(en, "Step 5 (line 5, column 1): the case is \"both\", you wrote \"near\"."))
      << en;
  EXPECT_TRUE(has(cs, "Krok 5 (řádek 5, sloupec 1): případ má být \"both\", uvedeno \"near\"."))
      << cs;
  EXPECT_TRUE(
      has(cs, "Krok 3 (řádek 3, sloupec 1): testovaná tělesa mají být \"A\", uvedeno \"A C\"."))
      << cs;
  // No JSON in the feedback.
  EXPECT_FALSE(has(en, "[\"")) << en;
  EXPECT_FALSE(has(en, "\"]")) << en;
}

TEST(LaterMistakes, CappedAtFiveThenAndNMore) {
  // Ten pops of node 1, each with case 6.1 where it is 6.3, each leaving node
  // 1 on the stack: the traversal continued from the student's stack pops it
  // again, so every step is judged and wrong. The first mistake, 5 later
  // lines, then "and 4 more".
  std::string text;
  for (int k = 0; k < 10; ++k) text += "1: near; stack 1 1 1 1 1 1 1 1 1 1\n";
  text += "result C\n";
  const GradeResult r = grade_text(load("KD1"), text);
  const std::string en = all_feedback(r, false);
  const std::string cs = all_feedback(r, true);
  std::size_t wrong_lines = 0;
  for (const Caption& c : r.feedback) wrong_lines += c.en.rfind("Step ", 0) == 0 ? 1 : 0;
  EXPECT_EQ(wrong_lines, 6u) << en;
  EXPECT_TRUE(has(en, "Step 7 (line 6, column 1): the case is \"both\", you wrote \"near\"."))
      << en;
  EXPECT_FALSE(has(en, "Step 8 (")) << en;
  EXPECT_TRUE(has(en, "... and 4 more wrong steps.")) << en;
  EXPECT_TRUE(has(cs, "... a 4 další chybné kroky.")) << cs;
}

// ===========================================================================
// Point 4: no double penalty, claims true of the student's tree

TEST(SD1Points, OneMissingReferenceCostsOnlyTheReferencesPoint) {
  const GradingExercise ex = load("SD1");
  Submission s = solve(ex);
  SubmittedTree& kd = s.trees[1];
  ASSERT_EQ(kd.structure, StructureKind::kdtree);
  // The second leaf holding C (under y=3) forgets it.
  int seen = 0;
  for (SubmittedNode& n : kd.nodes)
    if (!n.inner && n.objects == std::vector<std::string>{"C"} && ++seen == 2) n.objects.clear();
  ASSERT_EQ(seen, 2);
  const GradeResult r = grade_submission(ex, s);
  const TestResult* refs = find_test(r, "kdtree: references");
  const TestResult* match = find_test(r, "kdtree: match");
  ASSERT_NE(refs, nullptr);
  ASSERT_NE(match, nullptr);
  EXPECT_EQ(refs->score, 0);
  EXPECT_EQ(match->score, match->max_score);  // the cuts are the lecture's
  EXPECT_NEAR(r.score, 10 - refs->max_score, 1e-9);
  EXPECT_TRUE(has(refs->output.en, "misses C")) << refs->output.en;
}

TEST(SD1Points, StatsSayWhatTheStudentsCutsDoInBothLanguages) {
  // No rule broken, but the cut x=13 crosses B and C: 6 leaves, 2 bodies cut.
  // The leaf of C below y=3 on the right forgets C: the references rule
  // marks it, and the stats still count C as cut (its cell reaches C).
  const GradingExercise ex = load("SD1");
  Submission s = solve(ex);
  const std::string text =
      "tree kdtree\n  x=5\n    A\n    y=6\n      x=13\n        y=3\n          C\n          B\n"
      "        y=3\n          -\n          B\n      D\n";
  s.trees[1] = parse_submission(text, "t.txt").trees[0];
  const GradeResult r = grade_submission(ex, s);
  const TestResult* refs = find_test(r, "kdtree: references");
  const TestResult* match = find_test(r, "kdtree: match");
  ASSERT_NE(refs, nullptr);
  ASSERT_NE(match, nullptr);
  EXPECT_EQ(refs->score, 0);
  EXPECT_TRUE(has(match->output.en,
                  "The lecture's answer has 5 leaves, 0 empty, 1 body cut; your tree has 6 "
                  "leaves, 0 empty, 2 bodies cut."))
      << match->output.en;
  EXPECT_TRUE(has(match->output.cs,
                  "Řešení z přednášky má 5 listů, 0 prázdných, 1 protnuté těleso; váš strom má 6 "
                  "listů, 0 prázdných, 2 protnutá tělesa."))
      << match->output.cs;
  // One of the three measures met (no more empty leaves): a third of match.
  EXPECT_NEAR(match->score, match->max_score / 3, 0.01);
}

// ===========================================================================
// Point 8: Czech throughout

TEST(CzechFeedback, ParseErrorsAreCzechWithLineAndColumn) {
  const GradingExercise ex = load("KD1");
  const std::string path = std::filesystem::temp_directory_path() / "feedback-test-bad.txt";
  {
    std::ofstream out(path);
    out << "1: both; stak 2 A\n";
  }
  const GradeResult r = grade_file(ex, path);
  std::filesystem::remove(path);
  ASSERT_FALSE(r.read);
  ASSERT_FALSE(r.feedback.empty());
  const std::string cs = r.feedback.front().cs;
  EXPECT_TRUE(has(cs, "Odevzdání nelze přečíst: ")) << cs;
  EXPECT_TRUE(has(cs, "řádek 1, sloupec 10: má být případ (near, far, both nebo 6.1, 6.2, 6.3)"))
      << cs;
  EXPECT_TRUE(has(cs, "uvedeno \"stak\"")) << cs;
  EXPECT_TRUE(has(r.feedback.front().en, "line 1, column 10: expected a case"))
      << r.feedback.front().en;
}

TEST(CzechFeedback, ScoresWriteDecimalCommas) {
  const GradingExercise ex = load("KD1");
  const GradeResult r = grade_text(ex, kKd1TopFirst);
  EXPECT_TRUE(has(feedback_text(r, "cs"), "8,4 / 10 b.")) << feedback_text(r, "cs");
  EXPECT_TRUE(has(feedback_text(r, "en"), "8.4 / 10 points"));
}

}  // namespace
}  // namespace scenetree::grade

namespace scenetree::grade {
namespace {

// ===========================================================================
// Point 8: the Czech of every message kind. Every traversal and build
// exercise's solution is broken in every way a step or a node can be
// broken, graded, and every Czech line checked: no English left, decimal
// commas, the lecture's terms, proper plurals.

// English words that a Czech line must not contain (outside quotes).
const char* const kEnglish[] = {" the ",    " is ",   " you ",  " wrote",   " step ",
                                " steps",   " not ",  " right", " body",    " bodies",
                                "(s)",      "(ů)",    "(ies)",  " leaf ",   " expected",
                                " missing", " stack", " cost",  "point(s)", " and "};
// Phrases the issue replaced, not to come back.
const char* const kReplaced[] = {"Správní potomci",    "(pamatování)",
                                 "rozdělených těles",  "opsaná kružnice",
                                 "vymezená sémantika", "max_depth ",
                                 "režim: přednáška",   "BSP strom",
                                 "Příklad z rozhraní", "než vstoupil do buňky, podle"};

// The text outside "..." quotes (quoted names and notation are the student's).
std::string unquoted(const std::string& s) {
  std::string out;
  bool in = false;
  for (char c : s) {
    if (c == '"') {
      in = !in;
      continue;
    }
    if (!in) out += c;
  }
  return out;
}

void expect_czech(const std::string& line, const std::string& context) {
  const std::string text = " " + unquoted(line) + " ";
  for (const char* word : kEnglish)
    EXPECT_EQ(text.find(word), std::string::npos) << context << ": \"" << word << "\" in: " << line;
  for (const char* old : kReplaced)
    EXPECT_EQ(line.find(old), std::string::npos) << context << ": \"" << old << "\" in: " << line;
  // A decimal point between digits: Czech writes a comma (file names and
  // pointers aside: none of them in a sentence here).
  for (std::size_t i = 1; i + 1 < text.size(); ++i)
    if (text[i] == '.' && std::isdigit(static_cast<unsigned char>(text[i - 1])) &&
        std::isdigit(static_cast<unsigned char>(text[i + 1])))
      ADD_FAILURE() << context << ": a decimal point in: " << line;
}

void expect_czech(const GradeResult& r, const std::string& context) {
  for (const Caption& c : r.feedback) expect_czech(c.cs, context);
  for (const TestResult& t : r.tests) expect_czech(t.output.cs, context + " " + t.name);
  if (r.first_mistake) expect_czech(r.first_mistake->why.cs, context + " why");
  expect_czech(feedback_text(r, "cs"), context + " text");
}

// Every way to break one step.
std::vector<Submission> broken_steps(const Submission& good) {
  std::vector<Submission> out;
  for (std::size_t k = 0; k < good.steps.size(); ++k) {
    const SubmittedStep& s = good.steps[k];
    auto with = [&](auto change) {
      Submission b = good;
      change(b.steps[k]);
      out.push_back(std::move(b));
    };
    with([](SubmittedStep& t) { t.stack.reset(); });
    with([](SubmittedStep& t) {
      if (t.stack) t.stack->push_back("9");
    });
    with([](SubmittedStep& t) { t.node = t.node == "1" ? "2" : "1"; });
    with([](SubmittedStep& t) { t.kd_case = t.kd_case == std::string("both") ? "near" : "both"; });
    with([](SubmittedStep& t) { t.kd_case.reset(); });
    with([](SubmittedStep& t) { t.pruned = !t.pruned; });
    if (s.pushed) with([](SubmittedStep& t) { std::reverse(t.pushed->begin(), t.pushed->end()); });
    with([](SubmittedStep& t) { t.pushed = std::vector<std::string>{"A"}; });
    with([](SubmittedStep& t) { t.tested = std::vector<std::string>{"A", "B"}; });
    with([](SubmittedStep& t) { t.tested = std::vector<std::string>{}; });
    Submission cut = good;
    cut.steps.resize(k);
    out.push_back(std::move(cut));
  }
  Submission extra = good;
  if (!extra.steps.empty()) extra.steps.push_back(extra.steps.back());
  out.push_back(extra);
  Submission reversed = good;
  for (SubmittedStep& t : reversed.steps)
    if (t.stack) std::reverse(t.stack->begin(), t.stack->end());
  out.push_back(reversed);
  Submission result = good;
  result.result = "Z";
  out.push_back(result);
  Submission no_result = good;
  no_result.has_result = false;
  out.push_back(no_result);
  return out;
}

// Every way to break one node of a tree.
std::vector<Submission> broken_trees(const Submission& good) {
  std::vector<Submission> out;
  for (std::size_t t = 0; t < good.trees.size(); ++t)
    for (std::size_t k = 0; k < good.trees[t].nodes.size(); ++k) {
      auto with = [&](auto change) {
        Submission b = good;
        change(b.trees[t].nodes[k]);
        out.push_back(std::move(b));
      };
      const SubmittedNode& n = good.trees[t].nodes[k];
      if (n.inner) {
        with([](SubmittedNode& m) { m.at += 0.5; });
        with([](SubmittedNode& m) { m.at = -100; });
        with([](SubmittedNode& m) { m.axis = 1 - m.axis; });
        if (n.box) with([](SubmittedNode& m) { m.box->max.x += 1.5; });
      } else {
        with([](SubmittedNode& m) { m.objects.clear(); });
        with([](SubmittedNode& m) { m.objects.push_back("Z"); });
        with([](SubmittedNode& m) { m.objects.push_back("A"); });
      }
    }
  for (std::size_t t = 0; t < good.trees.size(); ++t) {
    Submission missing = good;
    missing.trees.erase(missing.trees.begin() + static_cast<std::ptrdiff_t>(t));
    out.push_back(std::move(missing));
  }
  return out;
}

TEST(CzechFeedback, EveryMessageKindOfTraversalsAndBuildsIsCzech) {
  std::size_t graded = 0;
  for (const char* id :
       {"KD1", "KD2", "QT1", "BT1", "BSP1", "BP1", "QP1", "SD1", "SD2", "BV1", "BV2"}) {
    const GradingExercise ex = load(id);
    const Submission good = solve(ex);
    std::vector<Submission> all = broken_steps(good);
    for (Submission& s : broken_trees(good)) all.push_back(std::move(s));
    for (std::size_t i = 0; i < all.size(); ++i) {
      GradeResult r;
      try {
        r = grade_submission(ex, all[i]);
      } catch (const InputError&) {
        continue;  // a mutation the grader refuses as unreadable
      }
      expect_czech(r, std::string(id) + " #" + std::to_string(i));
      ++graded;
    }
  }
  EXPECT_GT(graded, 500u);
}

TEST(CzechFeedback, EveryMessageKindOfSceneGraphsIsCzech) {
  // Each line of the solution dropped, and each state and colour changed.
  std::size_t graded = 0;
  for (const char* id : {"SG1", "SG2", "SG3", "SG4", "SG4-2"}) {
    const GradingExercise ex = load(id);
    const std::string good = scenegraph_submission_to_text(solve(ex));
    std::vector<std::string> lines;
    for (std::size_t at = 0; at < good.size();) {
      const std::size_t end = good.find('\n', at);
      lines.push_back(good.substr(at, end - at));
      at = end == std::string::npos ? good.size() : end + 1;
    }
    std::vector<std::string> texts;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      std::string dropped, recoloured;
      for (std::size_t i = 0; i < lines.size(); ++i) {
        if (i != k) dropped += lines[i] + "\n";
        std::string line = lines[i];
        if (i == k)
          for (const char* from : {"grey", "red", "sun", "T1", "0.5"})
            if (const std::size_t at = line.find(from); at != std::string::npos) {
              line.replace(at, std::string(from).size(),
                           std::string(from) == "0.5" ? "0.25" : "blue");
              break;
            }
        recoloured += line + "\n";
      }
      texts.push_back(dropped);
      texts.push_back(recoloured);
    }
    for (std::size_t i = 0; i < texts.size(); ++i) {
      GradeResult r;
      try {
        r = grade_text(ex, texts[i]);
      } catch (const InputError&) {
        continue;
      }
      expect_czech(r, std::string(id) + " #" + std::to_string(i));
      ++graded;
    }
  }
  EXPECT_GT(graded, 100u);
}

TEST(CzechFeedback, PinnedPhrases) {
  // The lecture's words in the messages the issue named.
  const GradingExercise kd1 = load("KD1");
  std::string text = kKd1;
  text.replace(text.find("3: both; stack 4 C"), 18, "3: both; push C 4; stack 4 C");
  const GradeResult order = grade_text(kd1, text);
  EXPECT_TRUE(has(all_feedback(order, true), "Potomci jsou správně, ale ve špatném pořadí"))
      << all_feedback(order, true);
  text = kKd1;
  text.replace(text.find("2: far; stack 3"), 15, "2: both; stack 3 D");
  const GradeResult case62 = grade_text(kd1, text);
  EXPECT_TRUE(has(all_feedback(case62, true),
                  "paprsek protnul řez dřív, než vstoupil do buňky, proto podle 6(2) vložíme"))
      << all_feedback(case62, true);
  // Quadtree: "(kvadratický)" beside the usual word.
  const GradingExercise sd1 = load("SD1");
  Submission s = solve(sd1);
  s.trees.erase(s.trees.begin());
  const GradeResult quad = grade_submission(sd1, s);
  EXPECT_TRUE(has(all_feedback(quad, true), "Chybí kvadrantový (kvadratický) strom."))
      << all_feedback(quad, true);
  // The stop rule in words.
  bool stop = false;
  for (const TestResult& t : grade_submission(sd1, solve(sd1)).tests)
    if (t.name == "quadtree: stop rule") {
      stop = true;
      EXPECT_EQ(t.output.cs, "hloubka nejvýše 3, v listu nejvýše 1 těleso: dodrženo");
    }
  EXPECT_TRUE(stop);
}

}  // namespace
}  // namespace scenetree::grade

namespace scenetree::grade {
namespace {

// ===========================================================================
// Point 5: scene graphs

TEST(SceneGraphFeedback, SG1LegsInWorldCoordinatesAreFlagged) {
  // The board placed by a transformation, the four legs written where they
  // stand in the world: the task wants each part in its own coordinates.
  const std::string text = R"({"format": "scenetree/scenegraph@1", "name": "mine", "root":
    {"type": "group", "id": "table", "children": [
      {"type": "transform", "id": "T-board", "translate": [2, 3], "children": [
        {"type": "shape", "id": "board", "rect": [0, 0, 8, 0.5]}]},
      {"type": "shape", "id": "leg-1", "rect": [2.3, 0, 2.7, 3]},
      {"type": "shape", "id": "leg-2", "rect": [4.3, 0, 4.7, 3]},
      {"type": "shape", "id": "leg-3", "rect": [7.3, 0, 7.7, 3]},
      {"type": "shape", "id": "leg-4", "rect": [9.3, 0, 9.7, 3]}]}})";
  const GradingExercise ex = load("SG1");
  const GradeResult r = grade_submission(ex, parse_submission(text, "mine.json"));
  const std::string en = all_feedback(r, false);
  const std::string cs = all_feedback(r, true);
  EXPECT_TRUE(has(en, "Your shapes [leg-1, leg-2, leg-3, leg-4] are written in world coordinates"))
      << en;
  EXPECT_TRUE(has(cs,
                  "Vaše geometrie [leg-1, leg-2, leg-3, leg-4] jsou zapsány ve světových "
                  "souřadnicích"))
      << cs;
  // Geometry 7 points: 5 shapes in place, 4 of them counted half; appearance 3.
  EXPECT_NEAR(r.score, 7.0 * 3 / 5 + 3, 0.01);
  const TestResult* geometry = find_test(r, "geometry");
  ASSERT_NE(geometry, nullptr);
  EXPECT_TRUE(has(geometry->output.en, "4 in world coordinates")) << geometry->output.en;
  // The reference in local coordinates scores full.
  EXPECT_EQ(grade_submission(ex, solve(ex)).score, 10);
}

TEST(SceneGraphFeedback, SG4WrongStateGivesTheLineTheReasonAndAFigure) {
  const GradingExercise ex = load("SG4");
  std::string text = scenegraph_submission_to_text(solve(ex));
  // The pointer D's copy of B coloured red: the first "fill grey" after D is entered.
  const std::size_t d = text.find("enter D");
  ASSERT_NE(d, std::string::npos) << text;
  const std::size_t b = text.find("enter B", d);
  ASSERT_NE(b, std::string::npos) << text;
  const std::size_t grey = text.find("fill grey", b);
  ASSERT_NE(grey, std::string::npos);
  text.replace(grey, 9, "fill red");
  std::size_t line = 1;
  for (std::size_t i = 0; i < b; ++i) line += text[i] == '\n' ? 1 : 0;
  const GradeResult r = grade_text(ex, text);
  ASSERT_TRUE(r.first_mistake);
  const std::string where = "line " + std::to_string(line) + ", column 1";
  EXPECT_EQ(r.first_mistake->where, where);
  EXPECT_EQ(r.first_mistake->got, "fill red");
  const std::string en = all_feedback(r, false);
  const std::string cs = all_feedback(r, true);
  EXPECT_TRUE(
      has(en, "(" + where + ", enter B): the state should be fill grey, you have fill red."))
      << en;
  EXPECT_TRUE(has(
      en,
      "This B is reached through pointer D: it is evaluated with the state in force at D's place"))
      << en;
  EXPECT_TRUE(has(cs, "(řádek " + std::to_string(line) + ", sloupec 1, vstup do B): stav má být "))
      << cs;
  EXPECT_TRUE(has(cs, "K uzlu B se tu dojde přes ukazatel D")) << cs;
  EXPECT_FALSE(has(en, "/order/")) << en;
  ASSERT_EQ(r.figures.size(), 1u);
  EXPECT_EQ(r.figures[0].name, "SG4-expected");
  EXPECT_TRUE(r.figures[0].graph.has_value());
}

TEST(SceneGraphFeedback, SG4EveryMistakeHasItsLine) {
  const GradingExercise ex = load("SG4");
  std::string text = scenegraph_submission_to_text(solve(ex));
  // Two wrong states and one wrong drawn shape: three lines.
  std::size_t from = text.find("enter D");
  ASSERT_NE(from, std::string::npos);
  for (int k = 0; k < 2; ++k) {
    const std::size_t grey = text.find("fill grey", from);
    ASSERT_NE(grey, std::string::npos);
    text.replace(grey, 9, "fill red");
    from = grey + 1;
  }
  const std::size_t drawn = text.rfind("drawn B");
  ASSERT_NE(drawn, std::string::npos) << text;
  const std::size_t sun = text.find("lights sun", drawn);
  ASSERT_NE(sun, std::string::npos);
  text.replace(sun, 10, "lights sun lamp");
  const GradeResult r = grade_text(ex, text);
  std::size_t mistakes = 0;
  for (const Caption& c : r.feedback)
    mistakes += c.en.rfind("Step ", 0) == 0 || c.en.rfind("Drawn shape ", 0) == 0 ? 1 : 0;
  EXPECT_EQ(mistakes, 3u) << all_feedback(r, false);
  EXPECT_TRUE(has(all_feedback(r, false), "Drawn shape 4 (line ")) << all_feedback(r, false);
  EXPECT_TRUE(has(all_feedback(r, false),
                  "lights [sun]; you wrote B with T3·T2, fill grey, lights [sun, lamp]."))
      << all_feedback(r, false);
}

}  // namespace
}  // namespace scenetree::grade

namespace scenetree::grade {
namespace {

// ===========================================================================
// Point 6: KD1 on the student's own kD-tree

std::string own_tree_submission() {
  return example_submission("kd1-own-tree.txt");
}

TEST(OwnTree, Kd1OnTheStudentsOwnTreeIsGradedAgainstItsTraversal) {
  const GradingExercise ex = load("KD1");
  const GradeResult r = grade_text(ex, own_tree_submission());
  // Every step right for that tree (the lecture's tree would have other
  // steps: its root cut is at x = 5, this one's at x = 11).
  EXPECT_EQ(r.score, 10) << all_feedback(r, false);
  EXPECT_TRUE(has(all_feedback(r, false),
                  "Your own kD-tree (line 11, column 1) keeps the lecture's rules; the steps "
                  "are graded against its traversal."))
      << all_feedback(r, false);
  EXPECT_TRUE(has(all_feedback(r, true),
                  "Váš vlastní kD-strom (řádek 11, sloupec 1) dodržuje pravidla přednášky"))
      << all_feedback(r, true);
  // The tree's rules are tests of their own, 20 % of the points.
  const TestResult* stop = find_test(r, "kdtree: stop rule");
  ASSERT_NE(stop, nullptr);
  EXPECT_NEAR(stop->max_score, 0.67, 0.01);
  EXPECT_EQ(find_test(r, "kdtree: match"), nullptr);  // any tree by the rules is right
  // The same steps without the tree are graded against the lecture's tree.
  std::string without = own_tree_submission();
  without.erase(without.find("tree kdtree"));
  EXPECT_LT(grade_text(ex, without).score, 6);
}

TEST(OwnTree, ATreeThatBreaksARuleCostsItsShareAndTheStepsFollowIt) {
  std::string text = own_tree_submission();
  // A leaf of two bodies at depth 1 (the stop rule: at most one body).
  const std::size_t at = text.find("    y=3.5");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string::npos, "    C, B\n");
  const GradeResult r = grade_text(load("KD1"), text);
  const std::string en = all_feedback(r, false);
  EXPECT_TRUE(has(en, "The steps are graded against the traversal of your own kD-tree")) << en;
  const TestResult* stop = find_test(r, "kdtree: stop rule");
  ASSERT_NE(stop, nullptr);
  EXPECT_EQ(stop->score, 0);
  ASSERT_TRUE(r.first_mistake);
  // The figures: the student's tree with the leaf marked, and the frames of
  // their tree's traversal.
  bool tree_figure = false;
  for (const Figure& f : r.figures) {
    if (f.name == "kdtree-given") {
      tree_figure = true;
      EXPECT_FALSE(f.mistake.wrong_nodes.empty());
    }
    if (f.trace) {
      ASSERT_TRUE(f.trace->tree.nodes.front().split);
      EXPECT_EQ(f.trace->tree.nodes.front().split->at, 11);
    }
  }
  EXPECT_TRUE(tree_figure);
}

// ===========================================================================
// Point 9: what a student may see

TEST(Reveal, WhereSaysWhereAndWhyButNotTheAnswer) {
  // KD1 with case 6.3 at node 2 (the right one is 6.2, "far").
  std::string text = kKd1;
  text.replace(text.find("2: far; stack 3"), 15, "2: both; stack 3 D\nD: test D; stack 3");
  const GradingExercise ex = load("KD1");
  EXPECT_EQ(ex.reveal, Reveal::where);  // the default
  const GradeResult full = grade_text(ex, text);
  const GradeResult where = revealed(full, Reveal::where);
  EXPECT_EQ(where.score, full.score);
  const std::string en = all_feedback(where, false);
  const std::string cs = all_feedback(where, true);
  EXPECT_TRUE(has(en, "Step 4 (line 4, column 1): the case is not right (you wrote \"both\")."))
      << en;
  EXPECT_TRUE(has(cs, "Krok 4 (řádek 4, sloupec 1): případ není správně (uvedeno \"both\")."))
      << cs;
  // The answer is not in it: neither "far" nor the trace's caption.
  EXPECT_FALSE(has(en, "\"far\"")) << en;
  EXPECT_FALSE(has(en, "P_2 lies before P_N")) << en;
  EXPECT_FALSE(has(en, "6.2, not")) << en;
  ASSERT_TRUE(where.first_mistake);
  EXPECT_TRUE(where.first_mistake->expected.is_null());
  EXPECT_FALSE(has(where.first_mistake->why.en, "\"far\"")) << where.first_mistake->why.en;
  // Only the student's own figure.
  ASSERT_EQ(where.figures.size(), 1u);
  EXPECT_EQ(where.figures[0].name, "KD1-step-04-given");
  for (const TestResult& t : where.tests) {
    EXPECT_FALSE(has(t.output.en, "expected")) << t.name << ": " << t.output.en;
  }
  // The full (released) result names the answer.
  EXPECT_TRUE(has(all_feedback(full, false), "the case is \"far\", you wrote \"both\""));
}

TEST(Reveal, ScoreShowsOnlyThePoints) {
  std::string text = kKd1;
  text.replace(text.find("result C"), 8, "result D");
  const GradeResult full = grade_text(load("KD1"), text);
  const GradeResult score = revealed(full, Reveal::score);
  EXPECT_EQ(score.score, full.score);
  ASSERT_EQ(score.feedback.size(), 1u);
  EXPECT_EQ(score.feedback[0].en, "Only the score is shown for this exercise.");
  EXPECT_EQ(score.feedback[0].cs, "U této úlohy se ukazuje jen počet bodů.");
  EXPECT_FALSE(score.first_mistake);
  EXPECT_TRUE(score.figures.empty());
  ASSERT_EQ(score.tests.size(), full.tests.size());
  for (std::size_t i = 0; i < score.tests.size(); ++i) {
    EXPECT_EQ(score.tests[i].score, full.tests[i].score);
    EXPECT_TRUE(score.tests[i].output.en.empty());
  }
}

TEST(Reveal, BuildsSayWhichRuleNotTheRightTree) {
  const GradingExercise ex = load("SD1");
  Submission s = solve(ex);
  for (SubmittedNode& n : s.trees[0].nodes)
    if (!n.inner && n.objects == std::vector<std::string>{"B"}) {
      n.objects.clear();
      break;
    }
  const GradeResult where = revealed(grade_submission(ex, s), Reveal::where);
  const std::string en = all_feedback(where, false);
  EXPECT_TRUE(has(en, "breaks the overlap rule")) << en;
  EXPECT_FALSE(has(en, "misses B")) << en;
  const std::string cs = all_feedback(where, true);
  EXPECT_TRUE(has(cs, "porušuje pravidlo překrytí")) << cs;
}

TEST(Reveal, TheExerciseChoosesAndTheKeyIsChecked) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(std::ifstream(kExercises + "KD1.json"));
  j["reveal"] = "score";
  const std::string path = kExercises + ".feedback-test-reveal.json";
  {
    std::ofstream out(path);
    out << j.dump(2);
  }
  EXPECT_EQ(prepare(io::read_exercise(path)).reveal, Reveal::score);
  j["reveal"] = "all";
  {
    std::ofstream out(path);
    out << j.dump(2);
  }
  EXPECT_THROW(io::read_exercise(path), InputError);
  std::filesystem::remove(path);
  EXPECT_EQ(parse_reveal("answer"), Reveal::answer);
  EXPECT_EQ(parse_reveal("where"), Reveal::where);
  EXPECT_FALSE(parse_reveal("everything"));
  EXPECT_EQ(to_string(Reveal::score), "score");
}

TEST(Reveal, PointQueriesSayWhereAndTheRuleNotTheBodies) {
  // QP1: the point lies in C alone; the student adds D and skips a node.
  const GradeResult full = grade_text(load("QP1"), "1:\n3:\nC: test A\nresult C D\n");
  const GradeResult where = revealed(full, Reveal::where);
  const std::string en = all_feedback(where, false);
  const std::string cs = all_feedback(where, true);
  EXPECT_TRUE(has(en, "The result is not right: it is the bodies whose shapes hold the point."))
      << en;
  EXPECT_TRUE(has(cs, "Výsledek není správný")) << cs;
  EXPECT_FALSE(has(en, "lies in C")) << en;
  EXPECT_FALSE(has(en, "the right answer is shown after the deadline")) << en;  // real hints
  EXPECT_TRUE(has(all_feedback(full, false), "lies in C, not C D")) << all_feedback(full, false);
}

TEST(Reveal, VolumesAndBuiltGraphsSayWhereWithoutTheAnswer) {
  // BVC1: an OBB larger than the least one: where says it is not the least,
  // not how large the least is.
  const auto read = [](const std::string& name) {
    return read_submission(std::string(SCENETREE_SOURCE_DIR) + "/docs/examples/grading/" + name);
  };
  const GradeResult bvc = grade_submission(load("BVC1"), read("bvc1-xnovak01.txt"));
  const std::string full = all_feedback(bvc, false);
  const std::string en = all_feedback(revealed(bvc, Reveal::where), false);
  EXPECT_TRUE(has(full, "exceeds the least 30")) << full;
  EXPECT_TRUE(has(en, "B: the OBB (line 12, column 1) encloses the shape, but it is not the least"))
      << en;
  EXPECT_FALSE(has(en, "30")) << en;
  EXPECT_FALSE(has(en, "the right answer is shown after the deadline")) << en;
  EXPECT_TRUE(has(all_feedback(revealed(bvc, Reveal::where), true), "není nejmenší"));
  // SG1: shapes in world coordinates are said at every level (where and why).
  const GradeResult sg1 = grade_submission(load("SG1"), read("sg1-world-legs.json"));
  const std::string sg = all_feedback(revealed(sg1, Reveal::where), false);
  EXPECT_TRUE(has(sg, "written in world coordinates")) << sg;
  EXPECT_FALSE(has(sg, "the right answer is shown after the deadline")) << sg;
}

TEST(Reveal, SceneGraphOrdersSayWhereAndWhichRule) {
  // SG4: the pointer's copy of D drawn red (the right state is grey).
  const GradingExercise ex = load("SG4");
  std::string text = scenegraph_submission_to_text(solve(ex));
  const std::size_t grey = text.find("fill grey", text.find("enter D"));
  ASSERT_NE(grey, std::string::npos);
  text.replace(grey, 9, "fill red");
  const GradeResult full = grade_text(ex, text);
  const GradeResult where = revealed(full, Reveal::where);
  const std::string en = all_feedback(where, false);
  const std::string cs = all_feedback(where, true);
  EXPECT_TRUE(has(en, "the state is not right (the last value found above a node applies")) << en;
  EXPECT_TRUE(has(cs, "stav není správně")) << cs;
  EXPECT_FALSE(has(en, "fill grey")) << en;
  EXPECT_FALSE(has(en, "should be")) << en;
  EXPECT_FALSE(has(en, "the right answer is shown after the deadline")) << en;
  ASSERT_TRUE(where.first_mistake);
  EXPECT_TRUE(has(where.first_mistake->why.en, "is not right")) << where.first_mistake->why.en;
  EXPECT_TRUE(has(all_feedback(full, false), "grey")) << all_feedback(full, false);
}

}  // namespace
}  // namespace scenetree::grade
