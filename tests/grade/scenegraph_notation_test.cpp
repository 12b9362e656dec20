// The text notation of scene-graph submissions: every scene-graph exercise's
// reference written as text reads back as the very JSON document and grades
// full marks; random graphs with every node type and attribute (and ids that
// need quotes) go text -> JSON -> text unchanged; hostile texts are refused
// with their line and column, and a graded bad file scores 0 saying where.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/scenegraph_notation.hpp>
#include <scenetree/grade/submission.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/io/scenegraph_io.hpp>

#include "../support/grading.hpp"

namespace scenetree::grade {
namespace {

using namespace scenetree::testing;

using json = nlohmann::ordered_json;

const std::vector<std::string> kSceneGraphExercises = {
    "SG1", "SG1-2", "SG1-3", "SG2", "SG2-2", "SG2-3", "SG3", "SG3-2", "SG3-3", "SG4", "SG4-2"};

// "line L, column C" of an error, or the message when something else failed.
std::string where_of(const std::string& text) {
  try {
    parse_submission(text, "t.txt");
  } catch (const InputError& e) {
    return e.where();
  }
  return "accepted";
}

TEST(SceneGraphNotation, EveryReferenceReadsBackAsItsJsonAndGradesFullMarks) {
  for (const std::string& id : kSceneGraphExercises) {
    const GradingExercise gx = load(id);
    const Submission reference = solve(gx);
    const std::string text = submission_to_text(reference);
    ASSERT_TRUE(is_scenegraph_text(text)) << id;
    const Submission read = parse_submission(text, "ref.txt");
    EXPECT_EQ(submission_to_json(read), submission_to_json(reference)) << id << "\n" << text;
    EXPECT_EQ(submission_to_text(read), text) << id;
    const GradeResult r = grade_submission(gx, read);
    EXPECT_TRUE(r.read) << id;
    EXPECT_DOUBLE_EQ(r.score, r.max_score) << id << "\n" << text;
    EXPECT_DOUBLE_EQ(r.max_score, 10) << id;
  }
}

TEST(SceneGraphNotation, TheBriefsExampleReadsAsTheJsonAStudentWouldWrite) {
  const Submission sub = parse_submission(
      "exercise SG1\nstudent xnovak01\nsemantics scoped\n"
      "transform table translate 2, 0\n"
      "  transform T-board translate (0, 3)\n"
      "    shape board rect 0 0 8 0.5   # the board\n"
      "  property wood fill #a0522d texture wood\n"
      "  use leg-2 -> board\n"
      "  use ref board\n",
      "t.txt");
  const json want = json::parse(R"({"format": "scenetree/scenegraph@1", "semantics": "scoped",
    "root": {"type": "transform", "id": "table", "translate": [2, 0], "children": [
      {"type": "transform", "id": "T-board", "translate": [0, 3], "children": [
        {"type": "shape", "id": "board", "rect": [0, 0, 8, 0.5]}]},
      {"type": "property", "id": "wood", "texture": "wood", "fill": "#a0522d"},
      {"type": "use", "id": "leg-2", "ref": "board"},
      {"type": "use", "ref": "board"}]}})");
  EXPECT_EQ(sub.graph, want);
  EXPECT_EQ(sub.exercise, "SG1");
  EXPECT_EQ(sub.student, "xnovak01");
}

TEST(SceneGraphNotation, OrderStepsAndProductsInEverySpelling) {
  const Submission sub = parse_submission(
      "enter T1 | T1 | fill red | lights sun lamp\n"
      "leave T1 | - | fill - | lights sun\n"
      "enter X transforms T1 T2 stroke blue\n"
      "drawn B T1*T2 fill red lights sun lamp\n"
      "drawn B T1.T2 fill - lights -\n"
      "drawn B T1\xC2\xB7T2\n",
      "t.txt");
  const json order = json::parse(R"([
    {"enter": "T1", "transforms": ["T1"], "fill": "red", "lights": ["sun", "lamp"]},
    {"leave": "T1", "transforms": [], "fill": null, "lights": ["sun"]},
    {"enter": "X", "transforms": ["T1", "T2"], "stroke": "blue"}])");
  EXPECT_EQ(sub.order, order);
  ASSERT_EQ(sub.drawn.size(), 3u);
  for (const json& d : sub.drawn) EXPECT_EQ(d["product"], "T1\xC2\xB7T2");
  EXPECT_EQ(sub.drawn[1]["fill"], nullptr);
  EXPECT_EQ(sub.drawn[1]["lights"], json::array());
}

// Random graphs with every node type and attribute, ids that need quotes.
class RandomGraph {
 public:
  explicit RandomGraph(unsigned seed) : rng_(seed) {}

  json document() {
    shapes_.clear();
    count_ = 0;
    camera_ = false;
    json doc = json::object();
    doc["format"] = io::kSceneGraphFormat;
    if (chance(0.5)) doc["name"] = pick({"g", "my graph", "x.y"});
    doc["semantics"] = chance(0.5) ? "scoped" : "sequential";
    doc["root"] = grouping(0);
    return doc;
  }

 private:
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }
  std::string pick(std::initializer_list<const char*> list) {
    std::vector<std::string> v(list.begin(), list.end());
    return v[static_cast<std::size_t>(integer(0, static_cast<int>(v.size()) - 1))];
  }
  double coordinate() {
    switch (integer(0, 3)) {
      case 0:
        return integer(-9, 9);
      case 1:
        return integer(-90, 90) / 8.0;
      case 2:
        return std::uniform_real_distribution<double>(-1e3, 1e3)(rng_);
      default:
        return integer(-3, 3) * 1e12;
    }
  }
  json point() { return json::array({coordinate(), coordinate()}); }
  void maybe_id(json& j) {
    if (!chance(0.7)) return;
    // Ids colliding with keywords or holding blanks and dots go in quotes.
    std::string id = chance(0.8) ? std::string("n") : pick({"fill", "a b", "x.y", "-", "#q"});
    id += std::to_string(count_);
    j["id"] = id;
  }
  json grouping(int depth) {
    ++count_;
    json j = json::object();
    const int kind = depth == 0 ? integer(0, 1) : integer(0, 2);
    j["type"] = kind == 0 ? "group" : kind == 1 ? "separator" : "transform";
    maybe_id(j);
    if (kind == 2) {
      if (chance(0.2)) {
        j["matrix"] = json::array({2, 0.5, 0, 1.5, coordinate(), coordinate()});
      } else {
        if (chance(0.7)) j["translate"] = point();
        if (chance(0.4)) j["rotate"] = integer(-180, 180);
        if (chance(0.3)) j["scale"] = chance(0.5) ? json(1.5) : json::array({-1, 0.25});
      }
    }
    json children = json::array();
    const int n = depth > 3 ? 0 : integer(0, 4);
    for (int i = 0; i < n; ++i) children.push_back(chance(0.4) ? grouping(depth + 1) : leaf());
    j["children"] = std::move(children);
    return j;
  }
  json leaf() {
    ++count_;
    json j = json::object();
    const int kind = integer(0, 4);
    if (kind == 0) {
      j["type"] = "property";
      maybe_id(j);
      if (chance(0.4)) j["texture"] = pick({"wood", "stone \"x\""});
      if (chance(0.6)) j["fill"] = pick({"#a0522d", "red", "#abc"});
      if (chance(0.3)) j["stroke"] = "black";
      if (chance(0.3)) j["kd"] = 0.25;
      if (chance(0.3) || j.size() == 1 || (j.size() == 2 && j.contains("id"))) j["ks"] = 1;
    } else if (kind == 1 || (kind == 4 && shapes_.empty())) {
      j["type"] = "shape";
      const std::string id = std::string("s").append(std::to_string(count_));
      j["id"] = id;
      shapes_.push_back(id);
      switch (integer(0, 3)) {
        case 0:
          j["rect"] = json::array({0, 0, 2.5, 1});
          break;
        case 1:
          j["circle"] = {{"center", point()}, {"radius", 0.5}};
          break;
        case 2:
          j["polygon"] = json::array({point(), point(), point(), point()});
          break;
        default:
          j["segment"] = json::array({point(), point()});
      }
      if (chance(0.3)) j["text"] = pick({"label", "two words"});
    } else if (kind == 2) {
      j["type"] = "light";
      maybe_id(j);
      if (chance(0.5))
        j["position"] = point();
      else
        j["direction"] = json::array({1, -1});
      j["scope"] = pick({"subtree", "following", "global"});
    } else if (kind == 3 && !camera_) {
      camera_ = true;
      j["type"] = "camera";
      maybe_id(j);
      j["view"] = json::array({0, 0, 10, 8});
      if (chance(0.5)) j["viewport"] = json::array({800, 600});
    } else {
      j["type"] = "use";
      maybe_id(j);
      j["ref"] =
          shapes_.empty()
              ? std::string("s0")
              : shapes_[static_cast<std::size_t>(integer(0, static_cast<int>(shapes_.size()) - 1))];
      if (shapes_.empty()) return json{{"type", "group"}, {"children", json::array()}};
    }
    return j;
  }

  std::mt19937 rng_;
  std::vector<std::string> shapes_;
  int count_ = 0;
  bool camera_ = false;
};

TEST(SceneGraphNotation, RandomGraphsRoundTripTextJsonText) {
  RandomGraph generator(2026);
  int checked = 0;
  for (int round = 0; round < 300; ++round) {
    const json raw = generator.document();
    SceneGraph graph;
    try {
      graph = io::scenegraph_from_json(raw, "random.json", "");
    } catch (const InputError&) {
      continue;  // a duplicate id or the like: not a graph
    }
    Submission sub;
    sub.graph = io::scenegraph_to_json(graph);
    const std::string text = scenegraph_submission_to_text(sub);
    const Submission read = scenegraph_submission_from_text(text, "random.txt");
    ASSERT_EQ(read.graph, sub.graph) << text;
    ASSERT_EQ(scenegraph_submission_to_text(read), text);
    ++checked;
  }
  EXPECT_GT(checked, 200);
}

TEST(SceneGraphNotation, HostileTextsNameTheirLineAndColumn) {
  const std::string head = "exercise SG1\n";
  struct Case {
    std::string text;
    std::string where;
  };
  const std::vector<Case> cases = {
      {"group g\n  shape a rect 0 0 1 1\n shape b rect 0 0 1 1\n", "line 4, column 2"},
      {"group g\n    shape a rect 0 0 1 1\n  shape b rect 0 0 1 1\n", "line 4, column 3"},
      {"group g\n\tshape a rect 0 0 1 1\n", "line 3, column 1"},
      {"group g\n  blob a\n", "line 3, column 3"},
      {"group g\n  use -> nothing\n", "line 3, column 7"},
      {"group g\n  use x\n", "line 3, column 3"},
      {"group g\n  shape a rect 0 0 1\n", "line 3, column 11"},
      {"group g\n  shape a rect 0 0 1 NaN\n", "line 3, column 22"},
      {"group g\n  shape a rect 0 0 1 1e400\n", "line 3, column 22"},
      {"group g\n  transform t translate 1, x\n", "line 3, column 28"},
      {"group g\n  shape a circle 0 0 -1\n", "line 3, column 11"},
      {"group g\n  property p fill notacolour\n", "line 3, column 14"},
      {"group g\n  property p kd 2\n", "line 3, column 14"},
      {"group g\n  shape a rect 0 0 1 1\n    shape b rect 0 0 1 1\n", "line 4, column 5"},
      {"group g\ngroup h\n", "line 3, column 1"},
      {"group g\n  shape a rect 0 0 1 1\n  shape a rect 0 0 1 1\n", "line 4, column 3"},
      {"group g\n  shape \"a rect 0 0 1 1\n", "line 3, column 9"},
      {"group g\n  shape a rect 0 0 1 1 rect 0 0 1 1\n", "line 3, column 24"},
      {"enter | T1\n", "line 2, column 7"},
      {"enter A | T1 | fill\n", "line 2, column 16"},
      {"drawn B T1 | red\n", "line 2, column 14"},
      {"semantics weird\ngroup g\n", "line 2, column 11"},
  };
  for (const Case& c : cases) EXPECT_EQ(where_of(head + c.text), c.where) << c.text;
}

TEST(SceneGraphNotation, DeepHugeAndLongInputsAreRefusedQuickly) {
  std::string deep = "group g\n";
  for (int d = 1; d < 400; ++d)
    deep += std::string(static_cast<std::size_t>(2 * d), ' ') + "group\n";
  EXPECT_NE(where_of(deep).find("line 202"), std::string::npos) << where_of(deep);
  std::string wide = "group g\n";
  while (wide.size() < (1u << 20) - 40) wide += "  shape rect 0 0 1 1\n";
  EXPECT_EQ(where_of(wide), "accepted");
  EXPECT_NE(where_of(wide + std::string(100, ' ') + "\n" + wide), "accepted");
  std::string long_line = "group g\n  shape p polygon";
  for (int i = 0; i < 50000; ++i) long_line += " 1 2";
  EXPECT_EQ(where_of(long_line + "\n"), "accepted");
  EXPECT_EQ(where_of(long_line + " x\n"),
            "line 2, column " + std::to_string(long_line.size() - 8 + 2));
}

TEST(SceneGraphNotation, ABrokenTextFileScoresZeroWithItsLineInTheFeedback) {
  const GradingExercise gx = load("SG1");
  std::string text = submission_to_text(solve(gx));
  const std::size_t at = text.find("rect 0 0 8 0.5");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 14, "rect 0 0 8 zero");
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "sg-notation-bad.txt";
  std::ofstream(path) << text;
  const GradeResult r = grade_file(gx, path.string());
  EXPECT_EQ(r.score, 0);
  EXPECT_FALSE(r.read);
  std::size_t line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  const std::string feedback = feedback_text(r, "en");
  EXPECT_NE(feedback.find("line " + std::to_string(line) + ", column"), std::string::npos)
      << feedback;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace scenetree::grade
