// The scene-graph library without JSON: transform order, the builder and its
// rules (each error names both nodes, their paths and the rule), evaluation
// in both semantics, light scopes, pointers, limits and the trace.
#include <scenetree/scenegraph/evaluation.hpp>
#include <scenetree/scenegraph/scenegraph.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace scenetree {
namespace {

void expect_matrix(const Affine2& m, std::vector<double> want, double tolerance = 1e-12) {
  ASSERT_EQ(want.size(), 6u);
  const double got[] = {m.a, m.b, m.c, m.d, m.e, m.f};
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(got[i], want[static_cast<std::size_t>(i)], tolerance) << i;
}

std::vector<std::string> labels(const SceneGraph& g, const std::vector<int>& path) {
  std::vector<std::string> out;
  for (int n : path) out.push_back(g.label(n));
  return out;
}

template <class F>
GraphProblem problem_of(F&& f) {
  try {
    f();
  } catch (const SceneGraphError& e) {
    return e.problem();
  }
  return GraphProblem{GraphRule::bad_value, -1, -1, "", "<no SceneGraphError>"};
}

Appearance fill(const std::string& colour) {
  Appearance a;
  a.fill = colour;
  return a;
}

// The contract's example: room [cam, T1 [wood, T2 [chair], T3 [use table -> chair]], lamp].
SceneGraph contract_graph(Semantics semantics = Semantics::scoped) {
  SceneGraphBuilder b(semantics);
  const int room = b.add(-1, GraphNode::make_group("room"));
  b.add(room, GraphNode::make_camera({Rect{{0, 0}, {20, 12}}, std::nullopt}, "cam"));
  const int t1 = b.add(room, GraphNode::make_transform(Transform::translation({2, 1}), "T1"));
  Appearance wood;
  wood.texture = "wood";
  wood.fill = "#a0522d";
  b.add(t1, GraphNode::make_property(wood, "wood"));
  const int t2 = b.add(t1, GraphNode::make_transform(Transform::rotation(90), "T2"));
  b.add(t2, GraphNode::make_shape(Rect{{0, 0}, {2, 3}}, "chair"));
  const int t3 = b.add(t1, GraphNode::make_transform(Transform::translation({5, 0}), "T3"));
  b.add(t3, GraphNode::make_use("chair", "table"));
  b.add(room, GraphNode::make_light({Vec2{3, 9}, std::nullopt, LightScope::subtree}, "lamp"));
  return b.build();
}

// ---------------------------------------------------------------------------
// Transforms

TEST(SceneGraphTransform, ScaleThenRotateThenTranslate) {
  Transform t;
  t.translate = Vec2{5, 1};
  t.rotate = 90;
  t.scale = Vec2{2, 3};
  const Affine2 m = t.to_matrix();
  // (1, 0) -> scaled (2, 0) -> rotated (0, 2) -> translated (5, 3)
  const Vec2 p = m.apply({1, 0});
  EXPECT_DOUBLE_EQ(p.x, 5);
  EXPECT_DOUBLE_EQ(p.y, 3);
  // (0, 1) -> (0, 3) -> (-3, 0) -> (2, 1)
  const Vec2 q = m.apply({0, 1});
  EXPECT_DOUBLE_EQ(q.x, 2);
  EXPECT_DOUBLE_EQ(q.y, 1);
}

TEST(SceneGraphTransform, QuarterTurnsAreExact) {
  expect_matrix(Transform::rotation(90).to_matrix(), {0, 1, -1, 0, 0, 0}, 0);
  expect_matrix(Transform::rotation(180).to_matrix(), {-1, 0, 0, -1, 0, 0}, 0);
  expect_matrix(Transform::rotation(-90).to_matrix(), {0, -1, 1, 0, 0, 0}, 0);
  expect_matrix(Transform::rotation(450).to_matrix(), {0, 1, -1, 0, 0, 0}, 0);
  // The lecture's angles give clean matrices: sin 30 is 0.5, not 0.49999999999999994.
  const Affine2 r = Transform::rotation(30).to_matrix();
  EXPECT_EQ(r.a, std::sqrt(3.0) / 2);
  EXPECT_EQ(r.b, 0.5);
  EXPECT_EQ(Transform::rotation(-150).to_matrix().a, -std::sqrt(3.0) / 2);
  EXPECT_EQ(Transform::rotation(-150).to_matrix().b, -0.5);
  EXPECT_EQ(Transform::rotation(135).to_matrix().a, -std::sqrt(0.5));
  const Affine2 odd = Transform::rotation(10).to_matrix();
  EXPECT_NEAR(odd.b, std::sin(10 * std::numbers::pi / 180), 1e-16);
}

TEST(SceneGraphTransform, MatrixIsTakenAsGiven) {
  expect_matrix(Transform::from_matrix({1, 2, 3, 4, 5, 6}).to_matrix(), {1, 2, 3, 4, 5, 6}, 0);
}

// ---------------------------------------------------------------------------
// Evaluation: the contract's example

TEST(SceneGraphEvaluation, ContractExample) {
  const SceneGraph g = contract_graph();
  const Evaluation e = evaluate(g);
  ASSERT_EQ(e.drawables.size(), 2u);
  const Drawable& chair = e.drawables[0];
  EXPECT_EQ(labels(g, chair.path), (std::vector<std::string>{"room", "T1", "T2", "chair"}));
  expect_matrix(chair.matrix, {0, 1, -1, 0, 2, 1}, 0);
  EXPECT_EQ(chair.appearance.texture, "wood");
  EXPECT_EQ(chair.appearance.fill, "#a0522d");
  ASSERT_EQ(chair.lights.size(), 1u);
  EXPECT_EQ(g.node(e.lights[static_cast<std::size_t>(chair.lights[0])].node).id, "lamp");
  // The pointer: the chair evaluated at the table's place, with T1·T3.
  const Drawable& table = e.drawables[1];
  EXPECT_EQ(table.node, chair.node);
  EXPECT_EQ(labels(g, table.path), (std::vector<std::string>{"room", "T1", "T3", "table"}));
  expect_matrix(table.matrix, {1, 0, 0, 1, 7, 1}, 0);
  EXPECT_EQ(table.appearance, chair.appearance);
  ASSERT_NE(e.camera(), nullptr);
  EXPECT_EQ(g.node(e.camera()->node).id, "cam");
  expect_matrix(e.camera()->matrix, {1, 0, 0, 1, 0, 0}, 0);
  EXPECT_EQ(e.stats.pointers_followed, 1);
  EXPECT_EQ(e.stats.max_transforms, 2);
}

TEST(SceneGraphEvaluation, ThePointersCopyGetsOnlyT2AndT2T1WhenItPointsToT1) {
  // The lecture's blue pattern under T1 and the green copy under T2.
  for (const bool point_to_t1 : {false, true}) {
    SceneGraphBuilder b;
    const int root = b.add(-1, GraphNode::make_group("scene"));
    const int blue = b.add(root, GraphNode::make_group("blue-branch"));
    b.add(blue, GraphNode::make_property(fill("blue"), "blue"));
    const int t1 = b.add(blue, GraphNode::make_transform(Transform::rotation(90), "T1"));
    b.add(t1, GraphNode::make_shape(Rect{{0, 0}, {2, 1}}, "pattern"));
    const int t2 = b.add(root, GraphNode::make_transform(Transform::translation({6, 0}), "T2"));
    b.add(t2, GraphNode::make_property(fill("green"), "green"));
    b.add(t2, GraphNode::make_use(point_to_t1 ? "T1" : "pattern", "copy"));
    const SceneGraph g = b.build();
    const Evaluation e = evaluate(g);
    ASSERT_EQ(e.drawables.size(), 2u);
    expect_matrix(e.drawables[0].matrix, {0, 1, -1, 0, 0, 0}, 0);
    EXPECT_EQ(e.drawables[0].appearance.fill, "blue");
    const Drawable& copy = e.drawables[1];
    EXPECT_EQ(copy.appearance.fill, "green");
    if (point_to_t1) {
      expect_matrix(copy.matrix, {0, 1, -1, 0, 6, 0}, 0);  // T2·T1
      EXPECT_EQ(labels(g, copy.path), (std::vector<std::string>{"scene", "T2", "copy", "pattern"}));
    } else {
      expect_matrix(copy.matrix, {1, 0, 0, 1, 6, 0}, 0);  // T2 only
      EXPECT_EQ(labels(g, copy.path), (std::vector<std::string>{"scene", "T2", "copy"}));
    }
  }
}

TEST(SceneGraphEvaluation, AShapeGetsTheProductFromTheRootDown) {
  // chair T1·T2, table T1·T3, vase T4.
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group());
  const int t1 = b.add(root, GraphNode::make_transform(Transform::scaling({2, 2}), "T1"));
  const int t2 = b.add(t1, GraphNode::make_transform(Transform::translation({1, 0}), "T2"));
  b.add(t2, GraphNode::make_shape(Circle{{0, 0}, 1}, "chair"));
  const int t3 = b.add(t1, GraphNode::make_transform(Transform::rotation(90), "T3"));
  b.add(t3, GraphNode::make_shape(Circle{{0, 0}, 1}, "table"));
  const int t4 = b.add(root, GraphNode::make_transform(Transform::translation({0, 5}), "T4"));
  b.add(t4, GraphNode::make_shape(Circle{{0, 0}, 1}, "vase"));
  const Evaluation e = evaluate(b.build());
  ASSERT_EQ(e.drawables.size(), 3u);
  expect_matrix(e.drawables[0].matrix, {2, 0, 0, 2, 2, 0}, 0);   // T1·T2: translate, then scale
  expect_matrix(e.drawables[1].matrix, {0, 2, -2, 0, 0, 0}, 0);  // T1·T3
  expect_matrix(e.drawables[2].matrix, {1, 0, 0, 1, 0, 5}, 0);   // T4
}

// ---------------------------------------------------------------------------
// Appearance: the sibling rule in both semantics

// root [G [red, A], B, S [blue, C], D, T [green, E], F]
SceneGraph semantics_graph(Semantics s) {
  SceneGraphBuilder b(s);
  const int root = b.add(-1, GraphNode::make_group("root"));
  const int g = b.add(root, GraphNode::make_group("G"));
  b.add(g, GraphNode::make_property(fill("red"), "red"));
  b.add(g, GraphNode::make_shape(Rect{}, "A"));
  b.add(root, GraphNode::make_shape(Rect{}, "B"));
  const int sep = b.add(root, GraphNode::make_separator("S"));
  b.add(sep, GraphNode::make_property(fill("blue"), "blue"));
  b.add(sep, GraphNode::make_shape(Rect{}, "C"));
  b.add(root, GraphNode::make_shape(Rect{}, "D"));
  const int t = b.add(root, GraphNode::make_transform(Transform::translation({1, 0}), "T"));
  b.add(t, GraphNode::make_property(fill("green"), "green"));
  b.add(t, GraphNode::make_shape(Rect{}, "E"));
  b.add(root, GraphNode::make_shape(Rect{}, "F"));
  return b.build();
}

std::vector<std::string> fills(const Evaluation& e) {
  std::vector<std::string> out;
  for (const Drawable& d : e.drawables) out.push_back(d.appearance.fill.value_or("-"));
  return out;
}

TEST(SceneGraphEvaluation, ScopedPropertiesEndWithTheirParent) {
  const Evaluation e = evaluate(semantics_graph(Semantics::scoped));
  EXPECT_EQ(fills(e), (std::vector<std::string>{"red", "-", "blue", "-", "green", "-"}));
}

TEST(SceneGraphEvaluation, SequentialPropertiesLeakOutOfGroupsAndTransformsButNotSeparators) {
  const SceneGraph g = semantics_graph(Semantics::sequential);
  const Evaluation e = evaluate(g);
  EXPECT_EQ(fills(e), (std::vector<std::string>{"red", "red", "blue", "red", "green", "green"}));
  // Transforms apply to their children only, in both semantics.
  expect_matrix(e.drawables[5].matrix, {1, 0, 0, 1, 0, 0}, 0);
  expect_matrix(e.drawables[4].matrix, {1, 0, 0, 1, 1, 0}, 0);
  // The option overrides the graph's semantics.
  EXPECT_EQ(fills(evaluate(g, {.semantics = Semantics::scoped})),
            fills(evaluate(semantics_graph(Semantics::scoped))));
}

TEST(SceneGraphEvaluation, UnsetKeysAreInheritedAndTheLastValueWins) {
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group());
  Appearance wood;
  wood.texture = "wood";
  wood.kd = 0.5;
  b.add(root, GraphNode::make_property(wood, "wood"));
  const int chair = b.add(root, GraphNode::make_group("chair"));
  b.add(chair, GraphNode::make_property(fill("#c8965a")));
  b.add(chair, GraphNode::make_property(fill("#000")));
  b.add(chair, GraphNode::make_shape(Rect{}, "seat"));
  const Evaluation e = evaluate(b.build());
  ASSERT_EQ(e.drawables.size(), 1u);
  EXPECT_EQ(e.drawables[0].appearance.texture, "wood");
  EXPECT_EQ(e.drawables[0].appearance.kd, 0.5);
  EXPECT_EQ(e.drawables[0].appearance.fill, "#000");
}

TEST(SceneGraphEvaluation, APointerToAPropertySetsItAtThePointersPlace) {
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group());
  const int s = b.add(root, GraphNode::make_separator());
  b.add(s, GraphNode::make_property(fill("red"), "red"));
  b.add(root, GraphNode::make_shape(Rect{}, "A"));
  b.add(root, GraphNode::make_use("red", "again"));
  b.add(root, GraphNode::make_shape(Rect{}, "B"));
  EXPECT_EQ(fills(evaluate(b.build())), (std::vector<std::string>{"-", "red"}));
}

// ---------------------------------------------------------------------------
// Lights

TEST(SceneGraphEvaluation, TheCorridorLightDoesNotReachTheRoom) {
  SceneGraphBuilder b;
  const int house = b.add(-1, GraphNode::make_group("house"));
  b.add(house, GraphNode::make_light({std::nullopt, Vec2{0, -1}, LightScope::global}, "sun"));
  const int room = b.add(house, GraphNode::make_separator("room"));
  b.add(room, GraphNode::make_shape(Rect{}, "table"));
  const int corridor = b.add(house, GraphNode::make_separator("corridor"));
  b.add(corridor, GraphNode::make_shape(Rect{}, "before"));
  b.add(corridor,
        GraphNode::make_light({Vec2{1, 1}, std::nullopt, LightScope::subtree}, "corridor-light"));
  const int deep = b.add(corridor, GraphNode::make_group());
  b.add(deep, GraphNode::make_shape(Rect{}, "after"));
  b.add(house, GraphNode::make_light({Vec2{0, 0}, std::nullopt, LightScope::following}, "torch"));
  b.add(house, GraphNode::make_shape(Rect{}, "last"));
  const SceneGraph g = b.build();
  const Evaluation e = evaluate(g);
  auto names = [&](const Drawable& d) {
    std::vector<std::string> out;
    for (int l : d.lights) out.push_back(g.node(e.lights[static_cast<std::size_t>(l)].node).id);
    return out;
  };
  ASSERT_EQ(e.drawables.size(), 4u);
  EXPECT_EQ(names(e.drawables[0]), (std::vector<std::string>{"sun"}));
  // A subtree light lights the shapes before it and after it under its parent.
  EXPECT_EQ(names(e.drawables[1]), (std::vector<std::string>{"sun", "corridor-light"}));
  EXPECT_EQ(names(e.drawables[2]), (std::vector<std::string>{"sun", "corridor-light"}));
  // A following light acts like a property; the sun is everywhere.
  EXPECT_EQ(names(e.drawables[3]), (std::vector<std::string>{"sun", "torch"}));
  EXPECT_EQ(e.lights.size(), 3u);
}

TEST(SceneGraphEvaluation, AnInstancedLightIsOneInstancePerPointer) {
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group());
  const int lamp = b.add(root, GraphNode::make_transform(Transform::translation({1, 0}), "L"));
  b.add(lamp, GraphNode::make_light({Vec2{0, 0}, std::nullopt, LightScope::subtree}, "bulb"));
  b.add(lamp, GraphNode::make_shape(Rect{}, "shade"));
  const int t = b.add(root, GraphNode::make_transform(Transform::translation({5, 0})));
  b.add(t, GraphNode::make_use("L", "lamp-2"));
  const Evaluation e = evaluate(b.build());
  ASSERT_EQ(e.lights.size(), 2u);
  EXPECT_EQ(e.lights[0].matrix.apply({0, 0}).x, 1);
  EXPECT_EQ(e.lights[1].matrix.apply({0, 0}).x, 6);
  ASSERT_EQ(e.drawables.size(), 2u);
  EXPECT_EQ(e.drawables[0].lights, std::vector<int>{0});
  EXPECT_EQ(e.drawables[1].lights, std::vector<int>{1});
}

TEST(SceneGraphEvaluation, TheFirstCameraIsTheActiveOneAndTransformsPlaceIt) {
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group());
  const int t = b.add(root, GraphNode::make_transform(Transform::translation({3, 4})));
  b.add(t, GraphNode::make_camera({Rect{{0, 0}, {4, 3}}, Vec2{800, 600}}, "cam"));
  b.add(root, GraphNode::make_camera({Rect{{0, 0}, {1, 1}}, std::nullopt}, "other"));
  const SceneGraph g = b.build();
  const Evaluation e = evaluate(g);
  ASSERT_EQ(e.cameras.size(), 2u);
  EXPECT_EQ(g.node(e.camera()->node).id, "cam");
  expect_matrix(e.camera()->matrix, {1, 0, 0, 1, 3, 4}, 0);
}

// ---------------------------------------------------------------------------
// Pointers

TEST(SceneGraphEvaluation, PointerChainsEvaluateTheFinalTarget) {
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group("r"));
  b.add(root, GraphNode::make_shape(Rect{}, "s"));
  const int t = b.add(root, GraphNode::make_transform(Transform::translation({1, 0}), "t"));
  b.add(t, GraphNode::make_use("s", "u1"));
  const int t2 = b.add(root, GraphNode::make_transform(Transform::translation({0, 1}), "t2"));
  b.add(t2, GraphNode::make_use("u1", "u2"));
  const SceneGraph g = b.build();
  const Evaluation e = evaluate(g);
  ASSERT_EQ(e.drawables.size(), 3u);
  EXPECT_EQ(labels(g, e.drawables[2].path), (std::vector<std::string>{"r", "t2", "u2"}));
  expect_matrix(e.drawables[2].matrix, {1, 0, 0, 1, 0, 1}, 0);
  EXPECT_EQ(e.stats.pointers_followed, 3);
}

TEST(SceneGraphEvaluation, ExpandedPointersEvaluateTheSame) {
  const SceneGraph g = contract_graph();
  const SceneGraph full = expand_pointers(g);
  EXPECT_TRUE(full.expanded());
  for (const GraphNode& n : full.nodes()) EXPECT_NE(n.type, GraphNodeType::use);
  EXPECT_EQ(full.size(), g.size());  // the use became a copy of the one shape
  const Evaluation a = evaluate(g);
  const Evaluation b = evaluate(full);
  ASSERT_EQ(a.drawables.size(), b.drawables.size());
  for (std::size_t i = 0; i < a.drawables.size(); ++i) {
    EXPECT_EQ(labels(g, a.drawables[i].path), labels(full, b.drawables[i].path));
    expect_matrix(b.drawables[i].matrix,
                  {a.drawables[i].matrix.a, a.drawables[i].matrix.b, a.drawables[i].matrix.c,
                   a.drawables[i].matrix.d, a.drawables[i].matrix.e, a.drawables[i].matrix.f},
                  0);
  }
}

// ---------------------------------------------------------------------------
// Rules: every error names both nodes, their paths and the rule

TEST(SceneGraphRules, DuplicateIdNamesBothNodes) {
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group("room"));
  const int t = b.add(root, GraphNode::make_transform({}, "leg"));
  b.add(t, GraphNode::make_shape(Rect{}, "leg"));
  const GraphProblem p = problem_of([&] { b.build(); });
  EXPECT_EQ(p.rule, GraphRule::duplicate_id);
  EXPECT_EQ(p.member, "id");
  EXPECT_EQ(p.message,
            "duplicate id \"leg\": shape \"leg\" at room/leg/leg and transform \"leg\" at "
            "room/leg; the rule: every id names one node");
}

TEST(SceneGraphRules, APointerToAnAncestorIsACycle) {
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group("room"));
  const int t1 = b.add(root, GraphNode::make_transform({}, "T1"));
  b.add(t1, GraphNode::make_use("T1", "loop"));
  const GraphProblem p = problem_of([&] { b.build(); });
  EXPECT_EQ(p.rule, GraphRule::target_is_ancestor);
  EXPECT_EQ(p.member, "ref");
  EXPECT_EQ(p.message,
            "use \"loop\" at room/T1/loop points to transform \"T1\" at room/T1, its own "
            "ancestor; the rule: a pointer never points to an ancestor (that would be a cycle), "
            "only to a node whose subtree is complete before it");
  EXPECT_EQ(to_string(p.rule), "target-is-ancestor");
}

TEST(SceneGraphRules, APointerToItself) {
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group("room"));
  b.add(root, GraphNode::make_use("me", "me"));
  const GraphProblem p = problem_of([&] { b.build(); });
  EXPECT_EQ(p.rule, GraphRule::target_is_ancestor);
  EXPECT_EQ(p.message,
            "use \"me\" at room/me points to itself; the rule: a pointer never points to itself "
            "or an ancestor (that would be a cycle)");
}

TEST(SceneGraphRules, APointerToTheRight) {
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group("room"));
  const int g = b.add(root, GraphNode::make_group());
  b.add(g, GraphNode::make_use("chair", "copy"));
  b.add(root, GraphNode::make_shape(Rect{}, "chair"));
  const GraphProblem p = problem_of([&] { b.build(); });
  EXPECT_EQ(p.rule, GraphRule::target_to_the_right);
  EXPECT_EQ(p.message,
            "use \"copy\" at room/0/copy points to shape \"chair\" at room/chair, which lies to "
            "its right; the rule: a pointer points only to a node whose subtree is complete "
            "before it in left-to-right order");
}

TEST(SceneGraphRules, APointerIntoAnUnfinishedSubtreeIsToTheRight) {
  // The target is the pointer's sibling, added after it: its subtree is not
  // complete before the pointer.
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group("r"));
  b.add(root, GraphNode::make_use("later", "u"));
  b.add(root, GraphNode::make_group("later"));
  EXPECT_EQ(problem_of([&] { b.build(); }).rule, GraphRule::target_to_the_right);
}

TEST(SceneGraphRules, UnknownAndMissingTargets) {
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group("r"));
  b.add(root, GraphNode::make_use("vase", "u"));
  b.add(root, GraphNode::make_use(""));
  const std::vector<GraphProblem> all = b.problems();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].rule, GraphRule::unknown_target);
  EXPECT_EQ(all[0].message,
            "use \"u\" at r/u points to \"vase\", and no node has that id; the rule: a pointer "
            "names the node it points to by its id");
  EXPECT_EQ(all[1].rule, GraphRule::missing_ref);
}

TEST(SceneGraphRules, OnlyGroupsSeparatorsAndTransformsHaveChildren) {
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group("r"));
  const int s = b.add(root, GraphNode::make_shape(Rect{}, "s"));
  const GraphProblem p = problem_of([&] { b.add(s, GraphNode::make_group()); });
  EXPECT_EQ(p.rule, GraphRule::children_not_allowed);
  EXPECT_EQ(problem_of([&] { b.add(-1, GraphNode::make_group()); }).rule, GraphRule::second_root);
  EXPECT_EQ(problem_of([&] { b.add(7, GraphNode::make_group()); }).rule, GraphRule::bad_parent);
  EXPECT_EQ(problem_of([&] { SceneGraphBuilder().build(); }).rule, GraphRule::no_root);
}

TEST(SceneGraphRules, ValuesAreChecked) {
  auto bad = [](GraphNode n) {
    SceneGraphBuilder b;
    const int root = b.add(-1, GraphNode::make_group("r"));
    b.add(root, std::move(n));
    return problem_of([&] { b.build(); });
  };
  EXPECT_EQ(bad(GraphNode::make_property(fill("bluish"))).member, "fill");
  Appearance kd;
  kd.kd = 1.5;
  EXPECT_EQ(bad(GraphNode::make_property(kd)).member, "kd");
  EXPECT_EQ(bad(GraphNode::make_property({})).rule, GraphRule::bad_value);
  EXPECT_EQ(bad(GraphNode::make_transform(Transform::scaling({0, 1}))).member, "scale");
  EXPECT_EQ(bad(GraphNode::make_transform(Transform::from_matrix({1, 2, 2, 4, 0, 0}))).member,
            "matrix");
  EXPECT_EQ(bad(GraphNode::make_shape(Circle{{0, 0}, -1})).member, "circle");
  EXPECT_EQ(bad(GraphNode::make_shape(Polygon{{{0, 0}, {1, 1}}})).member, "polygon");
  EXPECT_EQ(bad(GraphNode::make_light({})).rule, GraphRule::bad_value);
  EXPECT_EQ(bad(GraphNode::make_camera({Rect{{0, 0}, {0, 1}}, std::nullopt})).member, "view");
  const GraphProblem p = bad(GraphNode::make_property(fill("bluish"), "tint"));
  EXPECT_EQ(p.message,
            "property \"tint\" at r/tint: fill: not a colour (\"#rrggbb\", \"#rgb\" or a colour "
            "name)");
}

TEST(SceneGraphRules, Colours) {
  EXPECT_TRUE(is_colour("#a0522d"));
  EXPECT_TRUE(is_colour("#FFF"));
  EXPECT_TRUE(is_colour("brown"));
  EXPECT_FALSE(is_colour("#abcd"));
  EXPECT_FALSE(is_colour("#ggg"));
  EXPECT_FALSE(is_colour(""));
  EXPECT_FALSE(is_colour("Brown"));
}

TEST(SceneGraphRules, TooDeep) {
  SceneGraphBuilder b;
  int parent = b.add(-1, GraphNode::make_group());
  for (int i = 0; i <= kMaxGraphDepth; ++i) parent = b.add(parent, GraphNode::make_group());
  EXPECT_EQ(problem_of([&] { b.build(); }).rule, GraphRule::too_deep);
}

// ---------------------------------------------------------------------------
// Limits: pointers must not blow up

std::string g_name(int k) {
  std::string name = "g";
  name += std::to_string(k);
  return name;
}

EvaluationOptions limits(int max_drawables, long long max_visits, int max_depth,
                         int max_trace_steps = 200'000) {
  EvaluationOptions o;
  o.max_drawables = max_drawables;
  o.max_visits = max_visits;
  o.max_depth = max_depth;
  o.max_trace_steps = max_trace_steps;
  return o;
}

TEST(SceneGraphLimits, DoublingPointersStopAtTheDrawableLimit) {
  // g0 = a shape; g_k = group [use g_{k-1}, use g_{k-1}]: 2^k drawables.
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group("r"));
  b.add(root, GraphNode::make_shape(Rect{}, "g0"));
  for (int k = 1; k <= 60; ++k) {
    const int g = b.add(root, GraphNode::make_group(g_name(k)));
    b.add(g, GraphNode::make_use(g_name(k - 1)));
    b.add(g, GraphNode::make_use(g_name(k - 1)));
  }
  const SceneGraph g = b.build();
  const auto start = std::chrono::steady_clock::now();
  const GraphProblem p = problem_of([&] { evaluate(g, limits(100'000, 10'000'000, 1000)); });
  EXPECT_EQ(p.rule, GraphRule::too_many_drawables);
  EXPECT_NE(p.message.find("beyond 100000"), std::string::npos) << p.message;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
  // Without shapes the visits are bounded instead.
  EXPECT_EQ(problem_of([&] { evaluate(g, limits(1'000'000, 10'000, 1000)); }).rule,
            GraphRule::too_many_visits);
}

TEST(SceneGraphLimits, PointerChainsNestTheEvaluationBoundedly) {
  // g_k = group [use g_{k-1}]: the tree is flat, the evaluation 2k deep.
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group("r"));
  b.add(root, GraphNode::make_shape(Rect{}, "g0"));
  for (int k = 1; k <= 600; ++k) {
    const int g = b.add(root, GraphNode::make_group(g_name(k)));
    b.add(g, GraphNode::make_use(g_name(k - 1)));
  }
  const SceneGraph g = b.build();
  EXPECT_EQ(problem_of([&] { evaluate(g); }).rule, GraphRule::evaluation_too_deep);
  EXPECT_NO_THROW(evaluate(g, limits(1'000'000, 10'000'000, 5000)));
}

TEST(SceneGraphLimits, OverflowingMatricesAreRejected) {
  SceneGraphBuilder b;
  int parent = b.add(-1, GraphNode::make_group("r"));
  for (int i = 0; i < 30; ++i)
    parent = b.add(parent, GraphNode::make_transform(Transform::scaling({1e15, 1e15})));
  b.add(parent, GraphNode::make_shape(Rect{}, "dot"));
  EXPECT_EQ(problem_of([&] { evaluate(b.build()); }).rule, GraphRule::not_finite);
}

TEST(SceneGraphLimits, TraceEntries) {
  // Few steps, but each copies a deep stack.
  SceneGraphBuilder b;
  int parent = b.add(-1, GraphNode::make_group("r"));
  for (int i = 0; i < 150; ++i) parent = b.add(parent, GraphNode::make_group());
  b.add(parent, GraphNode::make_shape(Rect{}, "s"));
  const SceneGraph g = b.build();
  EvaluationTrace trace;
  EvaluationOptions o;
  o.max_trace_entries = 10'000;
  const GraphProblem p = problem_of([&] { evaluate(g, trace, o); });
  EXPECT_EQ(p.rule, GraphRule::too_many_steps);
  EXPECT_NE(p.message.find("more than 10000 stack entries"), std::string::npos) << p.message;
  EXPECT_NO_THROW(evaluate(g, trace));
}

TEST(SceneGraphLimits, TraceSteps) {
  EvaluationTrace trace;
  EXPECT_EQ(problem_of([&] {
              evaluate(contract_graph(), trace, limits(1'000'000, 10'000'000, 1000, 5));
            }).rule,
            GraphRule::too_many_steps);
}

// ---------------------------------------------------------------------------
// The trace

TEST(SceneGraphTrace, OneStepPerNodeEnteredAndLeft) {
  const SceneGraph g = contract_graph();
  EvaluationTrace trace;
  const Evaluation e = evaluate(g, trace);
  ASSERT_EQ(trace.steps.size(), static_cast<std::size_t>(2 * e.stats.nodes_visited + 2));
  EXPECT_EQ(trace.steps.front().action, EvaluationAction::start);
  EXPECT_EQ(trace.steps.back().action, EvaluationAction::done);
  int depth = 0;
  for (std::size_t i = 0; i < trace.steps.size(); ++i) {
    const EvaluationStep& s = trace.steps[i];
    EXPECT_EQ(s.index, static_cast<int>(i));
    if (s.action == EvaluationAction::enter) ++depth;
    if (s.action == EvaluationAction::leave) --depth;
    EXPECT_EQ(static_cast<int>(s.stack.size()), depth) << i;
    // The product is the product of the stack.
    Affine2 product;
    for (const TransformEntry& t : s.transforms) product = product * t.matrix;
    expect_matrix(s.matrix, {product.a, product.b, product.c, product.d, product.e, product.f}, 0);
    EXPECT_FALSE(s.caption.en.empty());
    EXPECT_FALSE(s.caption.cs.empty());
  }
  EXPECT_EQ(trace.steps.back().drawn, 2);
}

TEST(SceneGraphTrace, TheStepsTellTheStory) {
  const SceneGraph g = contract_graph();
  EvaluationTrace trace;
  evaluate(g, trace);
  // Enter T2: the stack holds T1 and T2.
  const EvaluationStep& t2 = trace.steps[7];
  EXPECT_EQ(g.node(t2.node).id, "T2");
  ASSERT_EQ(t2.transforms.size(), 2u);
  EXPECT_EQ(t2.caption.en,
            "Enter transformation T2: push T2 onto the stack; the product is T1·T2. It saves the "
            "state.");
  EXPECT_EQ(t2.caption.cs,
            "Vstup do transformace T2: T2 uložíme na zásobník; složená transformace je T1·T2. "
            "Uloží stav.");
  // The chair is drawn.
  const EvaluationStep& chair = trace.steps[8];
  EXPECT_EQ(chair.drawable, 0);
  EXPECT_EQ(chair.drawn, 1);
  EXPECT_EQ(chair.caption.en,
            "Shape chair: drawn with T1·T2 (the product of the transformations on the stack), "
            "texture wood, fill #a0522d; lit by lamp.");
  // The pointer and its target at the pointer's place.
  const EvaluationStep& use = trace.steps[12];
  EXPECT_EQ(g.node(use.node).type, GraphNodeType::use);
  const EvaluationStep& target = trace.steps[13];
  EXPECT_EQ(target.node, chair.node);
  EXPECT_EQ(target.through, use.node);
  EXPECT_EQ(target.path, use.path);
  EXPECT_EQ(target.drawable, 1);
  // Leaving T3 pops it and restores the saved state.
  const EvaluationStep& leave_t3 = trace.steps[16];
  EXPECT_EQ(leave_t3.action, EvaluationAction::leave);
  EXPECT_TRUE(leave_t3.restored);
  EXPECT_EQ(leave_t3.transforms.size(), 1u);
}

TEST(SceneGraphTrace, TracingDoesNotChangeTheEvaluation) {
  const SceneGraph g = semantics_graph(Semantics::sequential);
  EvaluationTrace trace;
  const Evaluation traced = evaluate(g, trace);
  const Evaluation plain = evaluate(g);
  EXPECT_EQ(fills(traced), fills(plain));
  EXPECT_EQ(traced.stats.nodes_visited, plain.stats.nodes_visited);
}

TEST(SceneGraphTrace, SequentialGroupsDoNotSaveTheState) {
  const SceneGraph g = semantics_graph(Semantics::sequential);
  EvaluationTrace trace;
  evaluate(g, trace);
  for (const EvaluationStep& s : trace.steps) {
    if (s.action != EvaluationAction::leave) continue;
    const GraphNodeType type = g.node(s.node).type;
    EXPECT_EQ(s.restored, type == GraphNodeType::separator) << g.label(s.node);
  }
}

}  // namespace
}  // namespace scenetree
