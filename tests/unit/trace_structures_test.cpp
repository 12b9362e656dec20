// The trace of the quadtree, the BVH and the grid: what the recorder makes
// of each structure's events (box tests and prunes, the grid walk's state),
// that traced and untraced runs agree, that every trace and tree survives a
// round trip through JSON, and the stack discipline of every step.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <scenetree/io/json_io.hpp>
#include <scenetree/structures/bsp.hpp>
#include <scenetree/structures/bvh.hpp>
#include <scenetree/structures/grid.hpp>
#include <scenetree/structures/quadtree.hpp>
#include <scenetree/trace/trace.hpp>

#include "support/random_scene.hpp"

namespace scenetree {
namespace {

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

Scene make_scene(Rect bounds, const std::vector<std::pair<std::string, Shape>>& objects) {
  Scene scene;
  scene.name = "unit";
  scene.bounds = bounds;
  scene.bounds_given = true;
  for (const auto& [id, shape] : objects) scene.objects.push_back({id, shape});
  return scene;
}

// What every trace must satisfy, whatever the structure.
template <class Structure>
void check_trace(const Structure& structure, StructureKind kind, const Scene& scene, const Ray& ray,
                 const TraversalOptions& options) {
  const std::string& name = to_string(kind);
  const Trace trace = record_trace(structure, kind, scene, ray, options);
  const TraversalResult plain = structure.traverse(scene, ray, options);
  ASSERT_GE(trace.steps.size(), 2u);
  EXPECT_EQ(trace.result.object, plain.hit.object);
  if (plain.hit.hit()) {
    EXPECT_EQ(trace.result.t, plain.hit.t);
  }
  EXPECT_EQ(trace.stats.object_tests, plain.stats.object_tests);
  EXPECT_EQ(trace.steps.front().action, StepAction::start);
  EXPECT_EQ(trace.steps.back().action, StepAction::done);
  int tests = 0;
  for (std::size_t i = 0; i < trace.steps.size(); ++i) {
    const TraceStep& s = trace.steps[i];
    EXPECT_EQ(s.index, static_cast<int>(i));
    EXPECT_FALSE(s.caption.en.empty()) << name << " step " << i;
    EXPECT_FALSE(s.caption.cs.empty()) << name << " step " << i;
    for (const ObjectTest& t : s.tested) tests += t.cached ? 0 : 1;
    // A stack structure pops the top and pushes `pushed` on what is left.
    if (kind != StructureKind::grid && i > 0 && s.action != StepAction::done) {
      std::vector<int> expected = trace.steps[i - 1].stack;
      ASSERT_FALSE(expected.empty()) << name << " step " << i << " pops an empty stack";
      EXPECT_EQ(expected.back(), s.node) << name << " step " << i;
      expected.pop_back();
      expected.insert(expected.end(), s.pushed.begin(), s.pushed.end());
      EXPECT_EQ(s.stack, expected) << name << " step " << i;
    }
  }
  EXPECT_EQ(tests, plain.stats.object_tests);
  // Written, read back and written again: the same JSON.
  const io::json once = io::trace_to_json(trace);
  const Trace back = io::trace_from_json(once, "trace.json");
  EXPECT_EQ(io::trace_to_json(back), once) << name;
}

TEST(StructureTraces, AgreeWithUntracedRunsAndRoundTrip) {
  testing::SceneGenerator gen(2027);
  for (int round = 0; round < 40; ++round) {
    const Scene scene = gen.scene(gen.integer(1, 12));
    const QuadTree quad = QuadTree::build(scene, {.max_depth = 4, .max_objects = 1});
    const Bvh bottom_up = Bvh::build(scene, {.method = BvhBuildMethod::bottom_up});
    const Bvh sah = Bvh::build(scene, {.method = BvhBuildMethod::sah, .max_objects = 2});
    const Grid grid = Grid::build(scene, {});
    const BspTree bsp = BspTree::build(scene, {.max_depth = 5, .max_objects = 1});
    for (int r = 0; r < 4; ++r) {
      const Ray ray = gen.ray(scene, {});
      for (const TraversalMode mode : {TraversalMode::exact, TraversalMode::lecture}) {
        for (const bool mailbox : {false, true}) {
          const TraversalOptions options{mode, mailbox};
          check_trace(quad, StructureKind::quadtree, scene, ray, options);
          check_trace(bottom_up, StructureKind::bvh, scene, ray, options);
          check_trace(sah, StructureKind::bvh, scene, ray, options);
          check_trace(grid, StructureKind::grid, scene, ray, options);
          check_trace(bsp, StructureKind::bsp, scene, ray, options);
        }
      }
    }
  }
}

// Three boxes in a row along the ray: the nearest is hit, the one beyond the
// hit is pruned, and the miss of a box is recorded with the box tests.
TEST(BvhTrace, RecordsBoxTestsAndPrunes) {
  const Scene scene = make_scene(
      {{0, 0}, {20, 10}},
      {{"A", Rect{{2, 4}, {4, 6}}}, {"B", Rect{{12, 4}, {14, 6}}}, {"C", Rect{{7, 8}, {9, 9}}}});
  // A hand hierarchy: root {A, {B, C}}.
  const Bvh bvh = Bvh::build(scene, {.method = BvhBuildMethod::bottom_up});
  const Ray ray{{0, 5}, {1, 0}};
  const Trace trace =
      record_trace(bvh, StructureKind::bvh, scene, ray, {TraversalMode::exact, false});
  bool pruned = false;
  bool missed = false;
  for (const TraceStep& s : trace.steps) {
    if (s.action == StepAction::prune) {
      pruned = true;
      EXPECT_TRUE(s.best.hit());
      ASSERT_TRUE(s.interval.has_value());
      EXPECT_GT(s.interval->t_enter, s.best.t);
      EXPECT_TRUE(has(s.caption.en, "pruned")) << s.caption.en;
      EXPECT_TRUE(has(s.caption.cs, "zahodíme")) << s.caption.cs;
    }
    for (const BvhBoxTest& b : s.box_tests) {
      if (!b.hit) {
        missed = true;
        EXPECT_TRUE(has(s.caption.en, "is missed")) << s.caption.en;
      }
    }
  }
  EXPECT_TRUE(pruned) << format_trace_table(trace);
  EXPECT_TRUE(missed) << format_trace_table(trace);
  EXPECT_EQ(trace.result.object, 0);
  EXPECT_DOUBLE_EQ(trace.result.t, 2);
  const std::string table = format_trace_table(trace);
  EXPECT_TRUE(has(table, "prune")) << table;
  EXPECT_TRUE(has(table, ":miss")) << table;
}

// Lecture mode on overlapping boxes: the first leaf with a hit ends the
// traversal although a box on the stack begins before that hit.
TEST(BvhTrace, LectureModeSaysWhereOverlapMakesItWrong) {
  // B's long box starts first along the ray, but A (inside it) is hit first.
  const Scene scene = make_scene({{0, 0}, {20, 10}},
                                 {{"A", Rect{{5, 4}, {6, 6}}}, {"B", Segment{{1, 1}, {15, 9}}}});
  TreeModel model;
  model.structure = StructureKind::bvh;
  model.bounds = scene.bounds;
  auto node = [&](Rect box, int parent, std::vector<int> objects) {
    TreeNode n;
    n.id = static_cast<int>(model.nodes.size());
    n.cell = box;
    n.parent = parent;
    n.depth = parent < 0 ? 0 : model.nodes[parent].depth + 1;
    n.objects = std::move(objects);
    if (parent >= 0) model.nodes[parent].children.push_back(n.id);
    model.nodes.push_back(n);
  };
  node({{1, 1}, {15, 9}}, -1, {});
  node({{1, 1}, {15, 9}}, 0, {1});  // B first: entered at t = 1
  node({{5, 4}, {6, 6}}, 0, {0});   // A: entered at t = 5
  assign_labels(model, scene);
  const Bvh bvh = Bvh::from_model(model, scene);
  const Ray ray{{0, 5}, {1, 0}};
  const Trace lecture =
      record_trace(bvh, StructureKind::bvh, scene, ray, {TraversalMode::lecture, false});
  const Trace exact =
      record_trace(bvh, StructureKind::bvh, scene, ray, {TraversalMode::exact, false});
  EXPECT_EQ(exact.result.object, 0);
  EXPECT_EQ(lecture.result.object, 1);
  bool said = false;
  for (const TraceStep& s : lecture.steps)
    said |= has(s.caption.en, "the lecture's answer is wrong here");
  EXPECT_TRUE(said) << format_trace_table(lecture);
}

TEST(GridTrace, EveryCellStepCarriesTheWalk) {
  const Scene scene = make_scene({{0, 0}, {8, 4}}, {{"A", Rect{{5, 1}, {7, 3}}}});
  const Grid grid = Grid::build(scene, {.nx = 4, .ny = 2});
  const Ray ray{{0.5, 0.5}, {2, 1}};  // from cell (0, 0) up to the right, into A
  const Trace trace =
      record_trace(grid, StructureKind::grid, scene, ray, {TraversalMode::exact, false});
  int cells = 0;
  for (const TraceStep& s : trace.steps) {
    if (s.action != StepAction::leaf) continue;
    ++cells;
    ASSERT_TRUE(s.grid.has_value());
    EXPECT_EQ(s.grid->node, s.node);
    EXPECT_EQ(grid.node_of(s.grid->cell), s.node);
    EXPECT_TRUE(has(s.caption.en, "cell (")) << s.caption.en;
    EXPECT_TRUE(has(s.caption.cs, "buň")) << s.caption.cs;
  }
  EXPECT_GE(cells, 2);
  EXPECT_EQ(trace.steps[1].grid->entry, GridEntry::start);
  EXPECT_EQ(trace.result.object, 0);
  const std::string table = format_trace_table(trace);
  EXPECT_TRUE(has(table, "cell (0,0)")) << table;
}

// The lecture's stop rule on a grid: the long body A is hit in the first
// cell's objects at t = 10, beyond that cell (which ends at t = 7); B in the
// second cell is hit at t = 7.90. Checked by hand.
TEST(GridTrace, LectureModeStopsAtAHitOutsideTheCell) {
  const Scene scene =
      make_scene({{0, 0}, {16, 10}}, {{"A", Rect{{3, 6}, {14, 8}}}, {"B", Circle{{9.5, 5}, 0.6}}});
  const Grid grid = Grid::build(scene, {.nx = 2, .ny = 1});
  const Ray ray{{1, 1}, {1, 0.5}};
  const Trace lecture =
      record_trace(grid, StructureKind::grid, scene, ray, {TraversalMode::lecture, false});
  ASSERT_EQ(lecture.steps.size(), 3u);
  const TraceStep& s1 = lecture.steps[1];
  EXPECT_EQ(s1.grid->cell, (GridCell{0, 0}));
  EXPECT_DOUBLE_EQ(s1.interval->t_exit, 7);
  EXPECT_EQ(s1.accepted, 0);
  EXPECT_TRUE(s1.best_outside_cell);
  EXPECT_TRUE(has(s1.caption.en, "the lecture's answer is wrong here")) << s1.caption.en;
  EXPECT_TRUE(has(s1.caption.en, "B at t = 7.90")) << s1.caption.en;
  EXPECT_TRUE(has(lecture.steps[2].caption.en, "the true closest hit is B"));
  const Trace exact =
      record_trace(grid, StructureKind::grid, scene, ray, {TraversalMode::exact, false});
  ASSERT_EQ(exact.steps.size(), 4u);
  EXPECT_EQ(exact.steps[1].accepted, -1);
  EXPECT_EQ(exact.steps[2].grid->cell, (GridCell{1, 0}));
  EXPECT_EQ(exact.steps[2].grid->entry, GridEntry::crossed_x);
  EXPECT_EQ(exact.result.object, 1);
  EXPECT_NEAR(exact.result.t, 7.9, 0.01);
}

// The same scene in a BSP tree: the cut along A's bottom edge puts B alone
// on the near side, so the lecture's rule finds the right answer here.
TEST(BspTrace, LectureAndExactAgreeWhereTheCellHoldsTheHit) {
  const Scene scene =
      make_scene({{0, 0}, {16, 10}}, {{"A", Rect{{3, 6}, {14, 8}}}, {"B", Circle{{9.5, 5}, 0.6}}});
  const BspTree bsp = BspTree::build(scene, {});
  const Ray ray{{1, 1}, {1, 0.5}};
  const Trace lecture =
      record_trace(bsp, StructureKind::bsp, scene, ray, {TraversalMode::lecture, false});
  // By hand: the root cuts along A's bottom edge y = 6 (it separates A from
  // B without cutting either); P at t = 10 lies between P_N and P_F: 6.3,
  // the far side (A, front) pushed first, the near side (B) on top.
  ASSERT_TRUE(lecture.tree.nodes[0].line.has_value());
  const LineSplit line = *lecture.tree.nodes[0].line;
  EXPECT_EQ(line.a, 0);
  EXPECT_EQ(line.b, 1);
  EXPECT_EQ(line.c, 6);
  EXPECT_EQ(lecture.steps[1].kd_case, KdCase::both);
  EXPECT_DOUBLE_EQ(*lecture.steps[1].t_split, 10);
  EXPECT_EQ(lecture.tree.nodes[lecture.steps[1].near_child].label, "B");
  EXPECT_EQ(lecture.steps[2].label, "B");
  EXPECT_EQ(lecture.steps[2].accepted, 1);
  EXPECT_EQ(lecture.result.object, 1);
  EXPECT_EQ(record_trace(bsp, StructureKind::bsp, scene, ray, {TraversalMode::exact, false})
                .result.object,
            1);
}

TEST(StructureTrees, BvhAndGridTreesRoundTripThroughJson) {
  testing::SceneGenerator gen(99);
  for (int round = 0; round < 30; ++round) {
    const Scene scene = gen.scene(gen.integer(1, 10));
    for (const BvhBuildMethod method :
         {BvhBuildMethod::bottom_up, BvhBuildMethod::median, BvhBuildMethod::sah}) {
      const TreeModel model = Bvh::build(scene, {.method = method}).to_model(scene);
      const io::json once = io::tree_to_json(model, scene);
      EXPECT_TRUE(once["root"].contains("box"));
      const TreeModel back = io::tree_from_json(once, scene, "tree.json");
      const Bvh again = Bvh::from_model(back, scene);
      EXPECT_EQ(io::tree_to_json(again.to_model(scene), scene), once);
    }
    const Grid grid = Grid::build(scene, {.nx = gen.integer(1, 5), .ny = gen.integer(1, 5)});
    const TreeModel model = grid.to_model(scene);
    const io::json once = io::tree_to_json(model, scene);
    EXPECT_EQ(once["cells"], (io::json{grid.nx(), grid.ny()}));
    std::vector<bool> given;
    const TreeModel back = io::tree_from_json(once, scene, "tree.json", "", &given);
    const Grid again = Grid::from_model(back, scene, given);
    EXPECT_EQ(again.size(), grid.size());
    EXPECT_EQ(io::tree_to_json(again.to_model(scene), scene), once);
  }
}

TEST(StructureTrees, BspTreesRoundTripThroughJson) {
  testing::SceneGenerator gen(31);
  for (int round = 0; round < 30; ++round) {
    const Scene scene = gen.scene(gen.integer(1, 10));
    const TreeModel model = BspTree::build(scene, {.max_depth = 4}).to_model(scene);
    const io::json once = io::tree_to_json(model, scene);
    std::vector<bool> given;
    const TreeModel back = io::tree_from_json(once, scene, "tree.json", "", &given);
    ASSERT_EQ(back.nodes.size(), model.nodes.size());
    for (std::size_t i = 0; i < back.nodes.size(); ++i) {
      EXPECT_EQ(back.nodes[i].region.size(), model.nodes[i].region.size()) << "node " << i;
      EXPECT_EQ(back.nodes[i].line.has_value(), model.nodes[i].line.has_value());
    }
    const BspTree again = BspTree::from_model(back, scene, given);
    EXPECT_EQ(io::tree_to_json(again.to_model(scene), scene), once);
  }
}

std::string tree_error(const io::json& j, const Scene& scene) {
  try {
    io::tree_from_json(j, scene, "tree.json");
  } catch (const InputError& e) {
    return e.message();
  }
  return "no error";
}

TEST(StructureTrees, BadBvhAndGridTreesAreRejectedWithPointers) {
  const Scene scene = make_scene({{0, 0}, {10, 10}}, {{"A", Rect{{1, 1}, {2, 2}}}});
  io::json bvh = {{"format", "scenetree/tree@1"},
                  {"structure", "bvh"},
                  {"root", {{"box", {1, 1, 2, 2}}, {"objects", {"A"}}}}};
  EXPECT_EQ(tree_error(bvh, scene), "no error");
  bvh["root"].erase("box");
  EXPECT_EQ(tree_error(bvh, scene), "tree.json: /root: missing member \"box\"");
  bvh["root"]["box"] = {1, 1, 2, 2};
  bvh["root"].erase("objects");
  EXPECT_EQ(tree_error(bvh, scene),
            "tree.json: /root: a BVH leaf lists its \"objects\" (or the node has \"children\")");
  bvh["root"]["children"] = io::json::array();
  EXPECT_TRUE(has(tree_error(bvh, scene), "tree.json: /root/children: ")) << tree_error(bvh, scene);

  io::json grid = {{"format", "scenetree/tree@1"},
                   {"structure", "grid"},
                   {"cells", {2, 1}},
                   {"root", io::json::object()}};
  EXPECT_EQ(tree_error(grid, scene), "no error");
  grid["root"]["children"] = {{{"objects", {"A"}}}};
  EXPECT_EQ(tree_error(grid, scene), "tree.json: /root/children: a 2 x 1 grid has 2 cells, got 1");
  grid["root"]["children"] = {{{"objects", {"A"}}}, {{"objects", {"B"}}}};
  EXPECT_TRUE(has(tree_error(grid, scene), "tree.json: /root/children/1/objects/0: "))
      << tree_error(grid, scene);
  grid["cells"] = {0, 1};
  EXPECT_TRUE(has(tree_error(grid, scene), "tree.json: /cells/0: ")) << tree_error(grid, scene);
  grid["cells"] = {4096, 4096};
  EXPECT_TRUE(has(tree_error(grid, scene), "at most 1048576 cells")) << tree_error(grid, scene);
  grid.erase("cells");
  EXPECT_EQ(tree_error(grid, scene), "tree.json: missing member \"cells\"");

  io::json bsp = {{"format", "scenetree/tree@1"},
                  {"structure", "bsp"},
                  {"root",
                   {{"split", {{"line", {1, 1, 10}}}},
                    {"children", {{{"objects", io::json::array()}}, {{"objects", {"A"}}}}}}}};
  EXPECT_EQ(tree_error(bsp, scene), "no error");
  bsp["root"]["split"]["line"] = {1, 1, 30};
  EXPECT_EQ(tree_error(bsp, scene),
            "tree.json: /root/split/line: the line does not cross the node's cell (it must leave "
            "part of the cell on each side)");
  bsp["root"]["split"]["line"] = {0, 0, 1};
  EXPECT_EQ(tree_error(bsp, scene),
            "tree.json: /root/split/line: a line a*x + b*y = c needs a or b other than 0");
  bsp["root"]["split"] = {{"axis", "x"}, {"at", 5}};
  EXPECT_TRUE(has(tree_error(bsp, scene), "tree.json: /root/split/axis: unknown member"))
      << tree_error(bsp, scene);
}

}  // namespace
}  // namespace scenetree
