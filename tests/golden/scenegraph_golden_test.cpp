// The lecture's scene-graph examples and the exercises SG1-SG4 (with their
// companions) as data: what the lecture states about each, and golden
// evaluations of every file in exercises/scenegraphs/ (traces too for the
// evaluation-order exercises). After a deliberate change, regenerate with
// SCENETREE_UPDATE_GOLDEN=1 and review the diff.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <scenetree/io/json_io.hpp>
#include <scenetree/io/scenegraph_io.hpp>
#include <scenetree/scenegraph/evaluation.hpp>

namespace scenetree {
namespace {

const std::string kGraphs = std::string(SCENETREE_SOURCE_DIR) + "/exercises/scenegraphs/";
const std::string kGolden = std::string(SCENETREE_SOURCE_DIR) + "/tests/golden/data/";

SceneGraph load(const std::string& name) {
  const std::string path = kGraphs + name + ".json";
  return io::scenegraph_from_json(io::read_json_file(path), path);
}

std::vector<std::string> graph_names() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(kGraphs))
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

const Drawable& drawn(const SceneGraph& g, const Evaluation& e, const std::string& path_end) {
  for (const Drawable& d : e.drawables)
    if (g.label(d.path.back()) == path_end) return d;
  throw std::runtime_error("no drawable " + path_end);
}

std::string product_of(const SceneGraph& g, const Drawable& d) {
  // The transforms on the drawable's path, through pointers as evaluated.
  EvaluationTrace trace;
  evaluate(g, trace);
  for (const EvaluationStep& s : trace.steps)
    if (s.action == EvaluationAction::enter && s.drawable >= 0 && s.path == d.path)
      return product_name(g, s.transforms);
  return "?";
}

// --- what the lecture says -------------------------------------------------------

TEST(LectureSceneGraph, ChairGetsT1T2TableT1T3VaseT4) {
  const SceneGraph g = load("lecture-furniture");
  const Evaluation e = evaluate(g);
  EXPECT_EQ(product_of(g, drawn(g, e, "seat")), "T1·T2");
  EXPECT_EQ(product_of(g, drawn(g, e, "board")), "T1·T3");
  EXPECT_EQ(product_of(g, drawn(g, e, "vase")), "T4");
}

TEST(LectureSceneGraph, ANewTransformAboveMovesAllThree) {
  const SceneGraph before = load("lecture-furniture");
  const SceneGraph after = load("lecture-furniture-moved");
  const Evaluation a = evaluate(before);
  const Evaluation b = evaluate(after);
  ASSERT_EQ(a.drawables.size(), b.drawables.size());
  const Affine2 t0 = after.node(after.find("T0")).transform.to_matrix();
  for (std::size_t i = 0; i < a.drawables.size(); ++i) {
    const Affine2 want = t0 * a.drawables[i].matrix;
    EXPECT_DOUBLE_EQ(b.drawables[i].matrix.e, want.e);
    EXPECT_DOUBLE_EQ(b.drawables[i].matrix.f, want.f);
  }
  EXPECT_EQ(product_of(after, drawn(after, b, "vase")), "T0·T4");
}

TEST(LectureSceneGraph, WoodIsInheritedByChairAndTableNotTheVase) {
  const SceneGraph g = load("lecture-wood");
  const Evaluation e = evaluate(g);
  const Drawable& seat = drawn(g, e, "seat");
  const Drawable& board = drawn(g, e, "board");
  const Drawable& vase = drawn(g, e, "vase");
  EXPECT_EQ(seat.appearance.texture, "wood");
  EXPECT_EQ(board.appearance.texture, "wood");
  EXPECT_NE(seat.appearance.fill, board.appearance.fill);  // their hues differ
  EXPECT_FALSE(vase.appearance.texture.has_value());
}

TEST(LectureSceneGraph, TheCorridorLightDoesNotReachTheRoom) {
  const SceneGraph g = load("lecture-lights");
  const Evaluation e = evaluate(g);
  auto lit_by = [&](const std::string& shape, const std::string& light) {
    for (int l : drawn(g, e, shape).lights)
      if (g.node(e.lights[static_cast<std::size_t>(l)].node).id == light) return true;
    return false;
  };
  EXPECT_TRUE(lit_by("coat-rack", "corridor-light"));
  EXPECT_FALSE(lit_by("table-board", "corridor-light"));
  EXPECT_TRUE(lit_by("table-board", "room-lamp"));  // before the lamp, in its subtree
  EXPECT_TRUE(lit_by("table-board", "sun"));
  EXPECT_TRUE(lit_by("coat-rack", "sun"));
  ASSERT_NE(e.camera(), nullptr);
  EXPECT_EQ(e.camera()->matrix.e, 6);  // placed by T-cam
}

TEST(LectureSceneGraph, TheCopyGetsOnlyT2UnlessThePointerPointsToT1) {
  const SceneGraph g = load("lecture-pointer");
  const Evaluation e = evaluate(g);
  ASSERT_EQ(e.drawables.size(), 2u);
  EXPECT_EQ(product_of(g, e.drawables[0]), "T1");
  EXPECT_EQ(product_of(g, e.drawables[1]), "T2");
  EXPECT_EQ(e.drawables[0].appearance.fill, "#1f5fbf");  // blue pattern
  EXPECT_EQ(e.drawables[1].appearance.fill, "#2e9e44");  // green copy

  const SceneGraph answer = load("lecture-pointer-t1");
  const Evaluation a = evaluate(answer);
  ASSERT_EQ(a.drawables.size(), 2u);
  EXPECT_EQ(product_of(answer, a.drawables[1]), "T2·T1");
  EXPECT_EQ(a.drawables[1].appearance.fill, "#2e9e44");
  const Affine2 t1 = answer.node(answer.find("T1")).transform.to_matrix();
  const Affine2 t2 = answer.node(answer.find("T2")).transform.to_matrix();
  EXPECT_DOUBLE_EQ(a.drawables[1].matrix.a, (t2 * t1).a);
  EXPECT_DOUBLE_EQ(a.drawables[1].matrix.e, (t2 * t1).e);
}

TEST(SceneGraphSG1, ATableIsABoardOnFourLegs) {
  const SceneGraph g = load("sg1");
  EXPECT_EQ(evaluate(g).drawables.size(), 5u);
}

TEST(SceneGraphSG3, PointersLeaveTwoGeometryNodesForFiveDrawables) {
  const SceneGraph sg1 = load("sg1");
  const SceneGraph sg3 = load("sg3");
  int shapes = 0;
  for (const GraphNode& n : sg3.nodes()) shapes += n.type == GraphNodeType::shape;
  EXPECT_EQ(shapes, 2);
  // The same drawn table as SG1: same world matrices, same geometry.
  const Evaluation a = evaluate(sg1);
  const Evaluation b = evaluate(sg3);
  ASSERT_EQ(a.drawables.size(), b.drawables.size());
  for (std::size_t i = 0; i < a.drawables.size(); ++i) {
    EXPECT_DOUBLE_EQ(a.drawables[i].matrix.e, b.drawables[i].matrix.e);
    EXPECT_DOUBLE_EQ(a.drawables[i].matrix.f, b.drawables[i].matrix.f);
    EXPECT_EQ(io::shape_to_json(sg1.node(a.drawables[i].node).shape),
              io::shape_to_json(sg3.node(b.drawables[i].node).shape));
  }
}

TEST(SceneGraphSG3, TheSecondChairIsAPointerWithItsOwnTransform) {
  const SceneGraph g = load("sg3-2");
  const Evaluation e = evaluate(g);
  EXPECT_EQ(e.drawables.size(), 8u);  // two chairs of four parts
  EXPECT_EQ(product_of(g, e.drawables[4]), "C2·T-seat");
}

TEST(SceneGraphSG4, SequentialSemanticsLeaksTheRedOutOfT1ButNotTheBlueOutOfTheSeparator) {
  const SceneGraph g = load("sg4-2");
  const Evaluation sequential = evaluate(g);
  const Evaluation scoped = evaluate(g, {.semantics = Semantics::scoped});
  EXPECT_EQ(drawn(g, sequential, "B").appearance.fill, "red");
  EXPECT_FALSE(drawn(g, scoped, "B").appearance.fill.has_value());
  EXPECT_EQ(drawn(g, sequential, "D").appearance.fill, "red");  // not blue: S restored it
  EXPECT_EQ(drawn(g, sequential, "C").appearance.fill, "blue");
}

// --- golden files ----------------------------------------------------------------------

void check_golden(const io::json& actual, const std::string& name) {
  const std::string path = kGolden + name;
  if (std::getenv("SCENETREE_UPDATE_GOLDEN")) {
    io::write_json_file(actual, path);
    GTEST_SKIP() << "rewrote " << path;
  }
  const io::json expected = io::read_json_file(path);
  EXPECT_EQ(actual, expected) << "the output differs from " << path << ":\n"
                              << io::json::diff(expected, actual).dump(2);
}

TEST(SceneGraphGolden, EveryExerciseGraphEvaluatesAsRecorded) {
  const std::vector<std::string> names = graph_names();
  ASSERT_GE(names.size(), 14u);
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const SceneGraph g = load(name);
    check_golden(io::evaluation_to_json(g, evaluate(g)), name + ".evaluation.json");
  }
}

TEST(SceneGraphGolden, EvaluationTracesOfSG4) {
  for (const std::string name : {"sg4", "sg4-2"}) {
    SCOPED_TRACE(name);
    const SceneGraph g = load(name);
    EvaluationTrace trace;
    const Evaluation e = evaluate(g, trace);
    check_golden(io::evaluation_trace_to_json(g, e, trace), name + ".trace.json");
  }
}

}  // namespace
}  // namespace scenetree
