// Grading of the scene-graph exercises: every reference gets full marks (also
// through its JSON), any graph that draws the same shapes does too (flattened,
// reordered, rectangles as polygons, moved within the tolerance), a moved or
// recoloured shape is found and named, the pointer exercises count geometry
// nodes, a broken pointer rule or a hostile graph scores 0 with its message,
// and the evaluation order is compared step by step with its stacks.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/scenegraph_grade.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/io/scenegraph_io.hpp>

#include "../support/grading.hpp"

namespace scenetree::grade {
namespace {

using namespace scenetree::testing;

using json = nlohmann::ordered_json;

const std::vector<std::string> kGraphExercises = {"SG1",   "SG1-2", "SG1-3", "SG2",  "SG2-2",
                                                  "SG2-3", "SG3",   "SG3-2", "SG3-3"};
const std::vector<std::string> kOrderExercises = {"SG4", "SG4-2"};

Submission with_graph(const SceneGraph& graph) {
  Submission sub;
  sub.file = "test.json";
  sub.graph = io::scenegraph_to_json(graph);
  return sub;
}

// The same drawn shapes, built another way: one separator per drawable with
// its appearance and its world matrix, in the order `order` gives. With
// `as_polygons`, rectangles become polygons starting at another corner.
SceneGraph flattened(const GradingExercise& gx, const std::vector<int>& order, bool as_polygons,
                     Vec2 nudge = {0, 0}, int nudged = -1) {
  const SceneGraph& ref = *gx.exercise.graph;
  const Evaluation e = evaluate(ref);
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group("flat"));
  for (int k : order) {
    const Drawable& d = e.drawables[static_cast<std::size_t>(k)];
    const int sep = b.add(root, GraphNode::make_separator());
    if (!d.appearance.empty()) b.add(sep, GraphNode::make_property(d.appearance));
    Affine2 m = d.matrix;
    if (k == nudged) {
      m.e += nudge.x;
      m.f += nudge.y;
    }
    const int t = b.add(sep, GraphNode::make_transform(Transform::from_matrix(m)));
    Shape shape = ref.node(d.node).shape;
    if (const auto* r = std::get_if<Rect>(&shape); r && as_polygons)
      shape = Polygon{{{r->max.x, r->max.y}, {r->min.x, r->max.y}, r->min, {r->max.x, r->min.y}}};
    b.add(t, GraphNode::make_shape(shape, std::string("s") + std::to_string(k)));
  }
  return b.build();
}

int drawable_count(const GradingExercise& gx) {
  return static_cast<int>(evaluate(*gx.exercise.graph).drawables.size());
}

TEST(SceneGraphGrade, EveryReferenceGetsFullMarks) {
  for (const std::string& id : kGraphExercises) {
    const GradingExercise gx = load(id);
    const Submission solution = solve(gx);
    const GradeResult r = grade_submission(gx, solution);
    EXPECT_DOUBLE_EQ(r.score, r.max_score) << id;
    EXPECT_FALSE(r.first_mistake) << id;
    // Through its file, as `exercise solve` writes it.
    const Submission read = parse_submission(submission_to_json(solution).dump(), "sol.json");
    EXPECT_DOUBLE_EQ(grade_submission(gx, read).score, r.max_score) << id;
  }
  for (const std::string& id : kOrderExercises) {
    const GradingExercise gx = load(id);
    const Submission read = parse_submission(submission_to_json(solve(gx)).dump(), "sol.json");
    const GradeResult r = grade_submission(gx, read);
    EXPECT_DOUBLE_EQ(r.score, r.max_score) << id;
    EXPECT_FALSE(r.first_mistake) << id;
  }
}

TEST(SceneGraphGrade, AnyGraphDrawingTheSameShapesIsRight) {
  std::mt19937 random(11);
  for (const std::string& id : kGraphExercises) {
    const GradingExercise gx = load(id);
    std::vector<int> order(static_cast<std::size_t>(drawable_count(gx)));
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    for (int round = 0; round < 4; ++round) {
      std::shuffle(order.begin(), order.end(), random);
      const GradeResult r = grade_submission(gx, with_graph(flattened(gx, order, round % 2 == 1)));
      const SceneGraphRubric rubric = scenegraph_rubric(gx);
      // A flat graph has no pointers: the pointer exercises take off the nodes' points only.
      EXPECT_NEAR(r.score, r.max_score - rubric.nodes, 0.011) << id << " round " << round;
      // Within the tolerance.
      const GradeResult close = grade_submission(
          gx, with_graph(flattened(gx, order, false, {1e-5, -1e-5}, order.front())));
      EXPECT_NEAR(close.score, r.score, 1e-9) << id;
    }
  }
}

TEST(SceneGraphGrade, AMovedShapeIsFoundAndNamed) {
  std::mt19937 random(5);
  for (const std::string& id : kGraphExercises) {
    const GradingExercise gx = load(id);
    const int n = drawable_count(gx);
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
    const int moved = static_cast<int>(random() % static_cast<unsigned>(n));
    const GradeResult r =
        grade_submission(gx, with_graph(flattened(gx, order, false, {0.5, 0.25}, moved)));
    const SceneGraphRubric rubric = scenegraph_rubric(gx);
    EXPECT_LT(r.score, r.max_score - rubric.nodes - 0.01) << id;
    ASSERT_TRUE(r.first_mistake) << id;
    // The missing shape is the moved one, named as the reference names it.
    const SceneGraph& ref = *gx.exercise.graph;
    const Evaluation e = evaluate(ref);
    const std::string name = ref.node(e.drawables[static_cast<std::size_t>(moved)].node).id;
    EXPECT_NE(r.first_mistake->why.en.find(name), std::string::npos)
        << id << ": " << r.first_mistake->why.en;
    EXPECT_NE(r.first_mistake->why.cs.find(name), std::string::npos) << id;
    // The figures: the reference's graph and scene, and the student's.
    ASSERT_EQ(r.figures.size(), 2u) << id;
    EXPECT_EQ(r.figures[0].name, id + "-expected");
    EXPECT_EQ(r.figures[1].name, id + "-given");
    ASSERT_TRUE(r.figures[1].graph && r.figures[1].evaluation);
    EXPECT_EQ(r.figures[1].evaluation->drawables.size(), e.drawables.size());
  }
}

TEST(SceneGraphGrade, AWrongColourCostsTheAppearanceOnly) {
  const GradingExercise gx = load("SG2");
  SceneGraph ref = *gx.exercise.graph;
  json graph = io::scenegraph_to_json(ref);
  // The board's light oak made dark: the board then looks like the legs.
  graph["root"]["children"][1]["children"][0]["fill"] = "#4a2c17";
  Submission sub;
  sub.file = "x.json";
  sub.graph = graph;
  const GradeResult r = grade_submission(gx, sub);
  const SceneGraphRubric rubric = scenegraph_rubric(gx);
  EXPECT_NEAR(r.score, rubric.geometry + rubric.appearance * 4.0 / 5.0, 0.011);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_NE(r.first_mistake->why.en.find("#c8965a"), std::string::npos) << r.first_mistake->why.en;
  // Colour names and short forms are the same colour.
  graph["root"]["children"][1]["children"][0]["fill"] = "#C8965A";
  sub.graph = graph;
  EXPECT_DOUBLE_EQ(grade_submission(gx, sub).score, r.max_score);
}

TEST(SceneGraphGrade, PointerExercisesCountGeometryNodes) {
  // SG1's table (five geometry nodes, no pointer) for SG3 (two with pointers).
  const GradingExercise sg3 = load("SG3");
  const GradeResult r = grade_submission(sg3, solve(load("SG1")));
  const SceneGraphRubric rubric = scenegraph_rubric(sg3);
  EXPECT_NEAR(r.score, r.max_score - rubric.nodes, 0.011);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_NE(r.first_mistake->why.en.find("no pointer"), std::string::npos);
  // With pointers but one geometry node too many: part of the nodes' points.
  json graph = io::scenegraph_to_json(*sg3.exercise.graph);
  graph["root"]["children"][2]["children"][0] = {{"type", "shape"}, {"rect", {0, 0, 0.4, 3}}};
  Submission sub;
  sub.file = "x.json";
  sub.graph = graph;
  const GradeResult more = grade_submission(sg3, sub);
  EXPECT_NEAR(more.score, r.max_score - rubric.nodes + rubric.nodes * 2.0 / 3.0, 0.011);
}

TEST(SceneGraphGrade, BrokenRulesAndHostileGraphsScoreZero) {
  const GradingExercise gx = load("SG3");
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {R"({"format": "scenetree/scenegraph@1", "root": {"type": "group", "children": [
          {"type": "use", "ref": "s"}, {"type": "shape", "id": "s", "rect": [0,0,1,1]}]}})",
       "lies to its right"},
      {R"({"format": "scenetree/scenegraph@1", "root": {"type": "group", "id": "g", "children": [
          {"type": "use", "ref": "g"}]}})",
       "ancestor"},
      {R"({"format": "scenetree/scenegraph@1", "root": {"type": "group", "children": [
          {"type": "shape", "id": "a", "rect": [0,0,1,1]}, {"type": "shape", "id": "a", "rect": [0,0,1,1]}]}})",
       "a"},
      {R"({"format": "scenetree/submission@1", "graph": 7})", "graph"},
      {R"({"format": "scenetree/submission@1", "order": []})", "no scene graph"},
  };
  for (const Case& c : cases) {
    const GradeResult r = grade_submission(gx, parse_submission(c.text, "bad.json"));
    EXPECT_EQ(r.score, 0) << c.text;
    ASSERT_FALSE(r.feedback.empty());
    EXPECT_NE(r.feedback.back().en.find(c.expect), std::string::npos) << r.feedback.back().en;
  }
  // Pointers doubling the shapes 30 times: refused by the limits, quickly.
  json children = json::array();
  children.push_back({{"type", "group"},
                      {"id", "g0"},
                      {"children", {{{"type", "shape"}, {"rect", {0, 0, 1, 1}}}}}});
  for (int k = 1; k <= 30; ++k)
    children.push_back({{"type", "group"},
                        {"id", std::string("g") + std::to_string(k)},
                        {"children",
                         {{{"type", "use"}, {"ref", std::string("g") + std::to_string(k - 1)}},
                          {{"type", "use"}, {"ref", std::string("g") + std::to_string(k - 1)}}}}});
  Submission sub;
  sub.file = "doubling.json";
  sub.graph = {{"format", "scenetree/scenegraph@1"},
               {"root", {{"type", "group"}, {"children", children}}}};
  const GradeResult r = grade_submission(gx, sub);
  EXPECT_EQ(r.score, 0);
  EXPECT_NE(r.feedback.back().en.find("cannot be evaluated"), std::string::npos);
}

TEST(SceneGraphGrade, TheOrderIsComparedStepByStep) {
  const GradingExercise gx = load("SG4");
  const Submission right = solve(gx);
  const SceneGraphRubric rubric = scenegraph_rubric(gx);
  const std::size_t steps = right.order.size();
  // Every swap of two neighbouring different steps costs order points and is named.
  for (std::size_t k = 0; k + 1 < steps; k += 3) {
    Submission sub = right;
    std::swap(sub.order[k], sub.order[k + 1]);
    if (sub.order[k] == right.order[k]) continue;
    const GradeResult r = grade_submission(gx, sub);
    EXPECT_LT(r.score, r.max_score) << k;
    ASSERT_TRUE(r.first_mistake);
    // Numbered as the frames: step 1 is the start, order[0] is step 2.
    EXPECT_EQ(r.first_mistake->step, static_cast<int>(k) + 2);
  }
  // A wrong transform stack at one step: the stacks' points only, by one step's share.
  Submission stack = right;
  std::size_t at = 0;
  while (at < steps && stack.order[at]["transforms"].empty()) ++at;
  ASSERT_LT(at, steps);
  stack.order[at]["transforms"] = json::array({"T9"});
  const GradeResult r = grade_submission(gx, stack);
  EXPECT_NEAR(r.score, r.max_score - rubric.stacks / (2.0 * static_cast<double>(steps)), 0.011);
  ASSERT_TRUE(r.first_mistake);
  EXPECT_NE(r.first_mistake->why.en.find("transform stack"), std::string::npos);
  // A missing step: the rest still aligns, all but one step's order points stay.
  Submission missing = right;
  missing.order.erase(missing.order.begin() + 5);
  const GradeResult m = grade_submission(gx, missing);
  EXPECT_GT(m.score, r.max_score - rubric.order * 2.0 / static_cast<double>(steps) - rubric.stacks);
  EXPECT_LT(m.score, r.max_score);
  // The drawn shapes: a wrong product.
  Submission drawn = right;
  drawn.drawn[0]["product"] = "T2*T1";
  const GradeResult d = grade_submission(gx, drawn);
  EXPECT_NEAR(d.score, r.max_score - rubric.drawn / static_cast<double>(right.drawn.size()), 0.011);
  // Products written in any of the usual ways are the same.
  Submission spelled = right;
  for (auto& e : spelled.drawn) {
    std::string p = e["product"].get<std::string>();
    for (std::size_t i = p.find("\xC2\xB7"); i != std::string::npos; i = p.find("\xC2\xB7"))
      p.replace(i, 2, " * ");
    e["product"] = p;
  }
  EXPECT_DOUBLE_EQ(grade_submission(gx, spelled).score, r.max_score);
}

TEST(SceneGraphGrade, BadOrderSubmissionsAreReadErrors) {
  const GradingExercise gx = load("SG4");
  const char* bad[] = {
      R"({"format": "scenetree/submission@1", "order": [{"enter": "root", "leave": "root"}]})",
      R"({"format": "scenetree/submission@1", "order": [{"enter": 3}]})",
      R"({"format": "scenetree/submission@1", "order": [{"enter": "root", "colour": "red"}]})",
      R"({"format": "scenetree/submission@1", "order": {"enter": "root"}})",
      R"({"format": "scenetree/submission@1", "graph": {"format": "scenetree/scenegraph@1"}})",
  };
  for (const char* text : bad) {
    const GradeResult r = grade_submission(gx, parse_submission(text, "bad.json"));
    EXPECT_EQ(r.score, 0) << text;
    ASSERT_TRUE(r.first_mistake) << text;
    EXPECT_NE(r.feedback.back().en.find("bad.json"), std::string::npos) << r.feedback.back().en;
  }
  // Too many steps.
  json order = json::array();
  for (std::size_t i = 0; i <= kMaxSteps; ++i) order.push_back({{"enter", "root"}});
  Submission sub;
  sub.file = "long.json";
  sub.order = order;
  EXPECT_EQ(grade_submission(gx, sub).score, 0);
}

TEST(SceneGraphGrade, GeometryIsComparedInTheWorld) {
  const Affine2 identity;
  const WorldShape rect = world_shape(Rect{{0, 0}, {2, 1}}, identity);
  const WorldShape poly = world_shape(Polygon{{{2, 1}, {0, 1}, {0, 0}, {2, 0}}}, identity);
  EXPECT_TRUE(same_geometry(rect, poly, 1e-6));
  EXPECT_FALSE(same_geometry(rect, world_shape(Rect{{0, 0}, {2, 1.1}}, identity), 1e-3));
  EXPECT_FALSE(same_geometry(rect, world_shape(Segment{{0, 0}, {2, 1}}, identity), 1e-3));
  // A circle turned by any angle is the same circle; scaled unevenly, an ellipse
  // whose axes turn with the rotation.
  std::mt19937 random(3);
  for (int i = 0; i < 50; ++i) {
    const double angle = static_cast<double>(random() % 360);
    Transform t;
    t.rotate = angle;
    t.translate = Vec2{1, 2};
    const WorldShape turned = world_shape(Circle{{0, 0}, 1.5}, t.to_matrix());
    const WorldShape plain =
        world_shape(Circle{{0, 0}, 1.5}, Transform::translation({1, 2}).to_matrix());
    EXPECT_TRUE(same_geometry(turned, plain, 1e-9)) << angle;
    Transform squash;
    squash.scale = Vec2{2, 1};
    Transform both = squash;
    both.rotate = angle;
    const WorldShape ellipse = world_shape(Circle{{0, 0}, 1}, both.to_matrix());
    const bool symmetric = static_cast<int>(angle) % 180 == 0;
    EXPECT_EQ(same_geometry(ellipse, world_shape(Circle{{0, 0}, 1}, squash.to_matrix()), 1e-6),
              symmetric)
        << angle;
  }
}

TEST(SceneGraphGrade, ProductsAndRubrics) {
  EXPECT_EQ(product_factors("T1\xC2\xB7T2"), (std::vector<std::string>{"T1", "T2"}));
  EXPECT_EQ(product_factors(" T1 * T2 T3"), (std::vector<std::string>{"T1", "T2", "T3"}));
  EXPECT_TRUE(product_factors("I").empty());
  EXPECT_TRUE(product_factors("").empty());
  // A rubric must give every weight, adding up to the points.
  io::Exercise ex = io::read_exercise(kExercises + "SG1.json");
  ex.rubric = {{"geometry", 6}, {"appearance", 4}};
  EXPECT_DOUBLE_EQ(scenegraph_rubric(prepare(ex)).geometry, 6);
  ex.rubric = {{"geometry", 6}, {"appearance", 3}};
  EXPECT_THROW(prepare(ex), InputError);
  ex.rubric = {{"geometry", 10}};
  EXPECT_THROW(prepare(ex), InputError);
  ex.rubric = {{"geometry", 6}, {"appearance", 4}, {"order", 0}};
  EXPECT_THROW(prepare(ex), InputError);
}

}  // namespace
}  // namespace scenetree::grade
