// The regular grid on hand-made scenes: the size chosen from the object
// count, the cells (row-major from the bottom-left) and the bodies in them,
// the tree model and from_model's checks; then the walk (2D DDA) on rays
// whose cell sequence is worked out by hand: a plain one, through corners,
// along grid lines, from a line or a corner, missing; and the stop rules.
#include <scenetree/structures/grid.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <scenetree/core/error.hpp>

#include "support/unit_scene.hpp"

namespace scenetree {
namespace {

using testing::make_scene;
using testing::Named;

using Ids = std::vector<std::int32_t>;

Ids objects_in(const Grid& grid, int ix, int iy) {
  const auto span = grid.cell_objects(ix, iy);
  return {span.begin(), span.end()};
}

struct StepLog {
  static constexpr bool enabled = true;
  int start_stack = -1;
  std::vector<GridStepEvent> steps;
  std::vector<LeafEvent> leaves;
  std::vector<int> stack_sizes;
  bool finished = false;

  void start(std::span<const StackEntry> stack) { start_stack = static_cast<int>(stack.size()); }
  void grid_step(const GridStepEvent& event, std::span<const StackEntry>) {
    steps.push_back(event);
  }
  void leaf(const LeafEvent& event, std::span<const StackEntry> stack) {
    leaves.push_back(event);
    stack_sizes.push_back(static_cast<int>(stack.size()));
  }
  void done(const RayHit&, const TraversalStats&) { finished = true; }
};

// What the walk is expected to do in one cell.
struct Expected {
  int ix;
  int iy;
  GridEntry entry;
  double t_enter;
  double t_exit;
};

// Walks an empty grid (nothing ends the walk early) and compares every step.
void expect_walk(const Grid& grid, const Ray& ray, const std::vector<Expected>& expected) {
  const Scene empty = make_scene(grid.bounds(), {});
  StepLog log;
  grid.traverse(empty, ray, {}, log);
  ASSERT_TRUE(log.finished);
  ASSERT_EQ(log.steps.size(), expected.size());
  for (std::size_t s = 0; s < expected.size(); ++s) {
    const GridStepEvent& e = log.steps[s];
    SCOPED_TRACE(::testing::Message() << "step " << s);
    EXPECT_EQ(e.cell, (GridCell{expected[s].ix, expected[s].iy}));
    EXPECT_EQ(e.entry, expected[s].entry) << to_string(e.entry);
    EXPECT_DOUBLE_EQ(e.interval.t_enter, expected[s].t_enter);
    EXPECT_DOUBLE_EQ(e.interval.t_exit, expected[s].t_exit);
    const GridCell next =
        s + 1 < expected.size() ? GridCell{expected[s + 1].ix, expected[s + 1].iy} : GridCell{};
    EXPECT_EQ(e.next, next);
  }
}

const Grid& four_by_four() {
  static const Grid grid = Grid::build(make_scene({{0, 0}, {4, 4}}, {}), {.nx = 4, .ny = 4});
  return grid;
}

constexpr GridEntry kStart = GridEntry::start;
constexpr GridEntry kStartTouch = GridEntry::start_touch;
constexpr GridEntry kX = GridEntry::crossed_x;
constexpr GridEntry kY = GridEntry::crossed_y;
constexpr GridEntry kCorner = GridEntry::crossed_corner;
constexpr GridEntry kTouch = GridEntry::corner_touch;

// ---------------------------------------------------------------------------
// Size

TEST(GridSize, ChosenFromTheObjectCountWithSquareCells) {
  // 50 objects, 2 cells each: 100 cells over a 2:1 rectangle.
  EXPECT_EQ(choose_grid_size({{0, 0}, {16, 8}}, 50, 2.0), (GridSize{14, 7}));
  EXPECT_EQ(choose_grid_size({{0, 0}, {10, 10}}, 100, 2.0), (GridSize{14, 14}));
  EXPECT_EQ(choose_grid_size({{0, 0}, {10, 10}}, 8, 0.5), (GridSize{2, 2}));
  EXPECT_EQ(choose_grid_size({{-3, 1}, {5, 3}}, 1, 1.0), (GridSize{1, 1}));
  EXPECT_EQ(choose_grid_size({{-3, 1}, {5, 3}}, 3, 1.0), (GridSize{3, 1}));
}

TEST(GridSize, ThinBoundsGetOneRowOrColumn) {
  // 20 cells wanted over a 100:1 strip: one row of 20.
  EXPECT_EQ(choose_grid_size({{0, 0}, {100, 1}}, 10, 2.0), (GridSize{20, 1}));
  EXPECT_EQ(choose_grid_size({{0, 0}, {1, 100}}, 10, 2.0), (GridSize{1, 20}));
  EXPECT_EQ(choose_grid_size({{0, 0}, {10, 0}}, 5, 2.0), (GridSize{10, 1}));  // no height
  EXPECT_EQ(choose_grid_size({{0, 0}, {0, 10}}, 5, 2.0), (GridSize{1, 10}));
  EXPECT_EQ(choose_grid_size({{2, 2}, {2, 2}}, 5, 2.0), (GridSize{1, 1}));  // a point
}

TEST(GridSize, AtLeastOneCellAndAtMost4096PerAxis) {
  EXPECT_EQ(choose_grid_size({{0, 0}, {4, 4}}, 0, 2.0), (GridSize{1, 1}));
  EXPECT_EQ(choose_grid_size({{0, 0}, {4, 4}}, 100000000, 2.0), (GridSize{4096, 4096}));
  EXPECT_EQ(choose_grid_size({{0, 0}, {1e6, 1}}, 100000, 2.0), (GridSize{4096, 1}));
  EXPECT_THROW(choose_grid_size({{0, 0}, {4, 4}}, 3, 0.0), InputError);
  EXPECT_THROW(choose_grid_size({{0, 0}, {4, 4}}, 3, -1.0), InputError);
  EXPECT_THROW(choose_grid_size({{0, 0}, {4, 4}}, 3, std::nan("")), InputError);
}

TEST(GridSize, BuildUsesTheOptions) {
  std::vector<Named> objects;
  for (int i = 0; i < 8; ++i) {
    std::string id = "O";  // appended: GCC 12 warns falsely on "O" + string
    id += std::to_string(i);
    objects.push_back({id, Rect{{1.0 * i, 0}, {1.0 * i + 0.5, 1}}});
  }
  const Scene scene = make_scene({{0, 0}, {16, 8}}, objects);
  EXPECT_EQ(Grid::build(scene).size(), (GridSize{6, 3}));  // 16 cells wanted: 5.66 x 2.83
  EXPECT_EQ(Grid::build(scene, {.density = 4}).size(), (GridSize{8, 4}));
  EXPECT_EQ(Grid::build(scene, {.nx = 5, .ny = 7}).size(), (GridSize{5, 7}));
  EXPECT_EQ(Grid::build(scene, {.nx = 8}).size(), (GridSize{8, 4}));  // square cells
  EXPECT_EQ(Grid::build(scene, {.ny = 2}).size(), (GridSize{4, 2}));
  EXPECT_THROW(Grid::build(scene, {.nx = -1}), InputError);
  EXPECT_THROW(Grid::build(scene, {.nx = 5000, .ny = 1}), InputError);
  EXPECT_THROW(Grid::build(scene, {.density = 0}), InputError);
}

// ---------------------------------------------------------------------------
// Cells and the model

// Lines x = 0, 2, 4, 6, 8 and y = 0, 2, 4.
Scene six_bodies() {
  return make_scene({{0, 0}, {8, 4}}, {{"A", Rect{{1, 1}, {3, 1.5}}},   // across x = 2
                                       {"B", Rect{{4, 2}, {6, 4}}},     // exactly cell (2, 1)
                                       {"S", Segment{{2, 0}, {2, 4}}},  // along x = 2
                                       {"P", Segment{{4, 2}, {4, 2}}},  // a point on a corner
                                       {"C", Circle{{7, 3}, 0.5}},      // inside cell (3, 1)
                                       {"D", Circle{{6, 2}, 1}}});      // around a corner
}

TEST(GridBuild, CellsAreRowMajorFromTheBottomLeft) {
  const Scene scene = six_bodies();
  const Grid grid = Grid::build(scene, {.nx = 4, .ny = 2});
  EXPECT_EQ(grid.cell_rect(0, 0), (Rect{{0, 0}, {2, 2}}));
  EXPECT_EQ(grid.cell_rect(3, 0), (Rect{{6, 0}, {8, 2}}));
  EXPECT_EQ(grid.cell_rect(0, 1), (Rect{{0, 2}, {2, 4}}));
  EXPECT_EQ(grid.cell_rect(3, 1), (Rect{{6, 2}, {8, 4}}));
  EXPECT_EQ(grid.node_of({0, 0}), 1);
  EXPECT_EQ(grid.node_of({3, 0}), 4);
  EXPECT_EQ(grid.node_of({0, 1}), 5);
  EXPECT_EQ(grid.cell_of(6), (GridCell{1, 1}));
  EXPECT_EQ(grid_cell_rect(scene.bounds, {4, 2}, 2, 1), grid.cell_rect(2, 1));
}

TEST(GridBuild, CellsListTheObjectsThatOverlapThem) {
  const Grid grid = Grid::build(six_bodies(), {.nx = 4, .ny = 2});
  // A: 0, B: 1, S: 2, P: 3, C: 4, D: 5
  EXPECT_EQ(objects_in(grid, 0, 0), Ids({0, 2}));
  EXPECT_EQ(objects_in(grid, 1, 0), Ids({0, 2, 3}));
  EXPECT_EQ(objects_in(grid, 2, 0), Ids({3, 5}));
  EXPECT_EQ(objects_in(grid, 3, 0), Ids({5}));
  EXPECT_EQ(objects_in(grid, 0, 1), Ids({2}));
  EXPECT_EQ(objects_in(grid, 1, 1), Ids({2, 3}));
  EXPECT_EQ(objects_in(grid, 2, 1), Ids({1, 3, 5}));
  EXPECT_EQ(objects_in(grid, 3, 1), Ids({4, 5}));
  EXPECT_EQ(grid.offsets(), (std::vector<std::int32_t>{0, 2, 5, 7, 8, 9, 11, 14, 16}));
}

TEST(GridModel, RootAndRowMajorLeavesWithLabels) {
  const Scene scene = six_bodies();
  const Grid grid = Grid::build(scene, {.nx = 4, .ny = 2});
  const TreeModel model = grid.to_model(scene);
  EXPECT_EQ(model.structure, StructureKind::grid);
  EXPECT_EQ(model.bounds, scene.bounds);
  ASSERT_EQ(model.nodes.size(), 9u);
  EXPECT_EQ(model.root().label, "1");
  EXPECT_EQ(model.root().children, (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(model.root().cell, scene.bounds);
  EXPECT_EQ(model.nodes[1].label, "A,S");
  EXPECT_EQ(model.nodes[4].label, "D");
  EXPECT_EQ(model.nodes[7].label, "B,P,D");
  EXPECT_EQ(model.nodes[7].cell, (Rect{{4, 2}, {6, 4}}));
  for (int i = 1; i <= 8; ++i) {
    EXPECT_EQ(model.nodes[i].id, i);
    EXPECT_EQ(model.nodes[i].parent, 0);
    EXPECT_EQ(model.nodes[i].depth, 1);
    EXPECT_TRUE(model.nodes[i].is_leaf());
  }
  const TreeStats stats = compute_stats(model, static_cast<int>(scene.objects.size()));
  EXPECT_EQ(stats.nodes, 9);
  EXPECT_EQ(stats.inner, 1);
  EXPECT_EQ(stats.leaves, 8);
  EXPECT_EQ(stats.empty_leaves, 0);
  EXPECT_EQ(stats.references, 16);
  EXPECT_EQ(stats.cut_objects, 4);  // A, S, P, D
  EXPECT_EQ(stats.depth, 1);

  const Grid empty = Grid::build(make_scene({{0, 0}, {2, 1}}, {}), {.nx = 2, .ny = 1});
  EXPECT_EQ(empty.to_model(make_scene({{0, 0}, {2, 1}}, {})).nodes[2].label, kEmptyLeafLabel);
}

TEST(GridModel, FromModelReadsTheGridBack) {
  const Scene scene = six_bodies();
  const Grid grid = Grid::build(scene, {.nx = 4, .ny = 2});
  TreeModel model = grid.to_model(scene);
  EXPECT_EQ(infer_grid_size(model), (GridSize{4, 2}));
  for (const Grid& back :
       {Grid::from_model(model, scene), Grid::from_sized_model(model, scene, {4, 2})}) {
    EXPECT_EQ(back.size(), (GridSize{4, 2}));
    EXPECT_EQ(back.offsets(), grid.offsets());
    EXPECT_EQ(back.object_refs(), grid.object_refs());
  }
  // A teacher's grid: cell (0, 0) lists only S; cell (1, 0) lists nothing, so
  // it gets its bodies by the overlap rule.
  model.nodes[1].objects = {2};
  model.nodes[2].objects = {};
  std::vector<bool> given(model.nodes.size(), true);
  given[2] = false;
  const Grid teacher = Grid::from_model(model, scene, given);
  EXPECT_EQ(objects_in(teacher, 0, 0), Ids({2}));
  EXPECT_EQ(objects_in(teacher, 1, 0), Ids({0, 2, 3}));
  // A single row: 8 x 1.
  const Grid row = Grid::build(scene, {.nx = 8, .ny = 1});
  EXPECT_EQ(Grid::from_model(row.to_model(scene), scene).size(), (GridSize{8, 1}));
  const Grid column = Grid::build(scene, {.nx = 1, .ny = 3});
  EXPECT_EQ(Grid::from_model(column.to_model(scene), scene).size(), (GridSize{1, 3}));
}

TEST(GridModel, FromModelRejectsWhatIsNotAGrid) {
  const Scene scene = six_bodies();
  const TreeModel good = Grid::build(scene, {.nx = 4, .ny = 2}).to_model(scene);
  EXPECT_THROW(Grid::from_model(TreeModel{}, scene), InputError);
  EXPECT_THROW(Grid::from_sized_model(good, scene, {3, 2}), InputError);  // 6 cells, not 8
  EXPECT_THROW(Grid::from_sized_model(good, scene, {0, 8}), InputError);
  TreeModel bad = good;
  bad.nodes[3].objects = {17};
  EXPECT_THROW(Grid::from_model(bad, scene), InputError);
  bad = good;
  bad.nodes[3].children = {4};
  EXPECT_THROW(Grid::from_model(bad, scene), InputError);
  bad = good;
  std::swap(bad.nodes[0].children[0], bad.nodes[0].children[1]);
  EXPECT_THROW(Grid::from_model(bad, scene), InputError);
  bad = good;
  bad.nodes[6].cell = {{2, 2}, {4, 3}};
  try {
    Grid::from_model(bad, scene);
    FAIL() << "a wrong cell must be rejected";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "node 6");
  }
  bad = good;
  bad.bounds = {{1, 1}, {0, 0}};
  EXPECT_THROW(Grid::from_sized_model(bad, scene, {4, 2}), InputError);
}

// ---------------------------------------------------------------------------
// The walk, cell by cell

TEST(GridWalk, APlainRayCrossesXAndYLines) {
  // x = 0.5 + t, y = 0.2 + t/2: x lines at t = 0.5, 1.5, 2.5, the y line at 1.6.
  expect_walk(four_by_four(), {{0.5, 0.2}, {1, 0.5}},
              {{0, 0, kStart, 0, 0.5},
               {1, 0, kX, 0.5, 1.5},
               {2, 0, kX, 1.5, 1.6},
               {2, 1, kY, 1.6, 2.5},
               {3, 1, kX, 2.5, 3.5}});
}

TEST(GridWalk, ReportsTMaxAndTDelta) {
  const Scene empty = make_scene({{0, 0}, {4, 4}}, {});
  StepLog log;
  four_by_four().traverse(empty, {{0.5, 0.2}, {1, 0.5}}, {}, log);
  ASSERT_EQ(log.steps.size(), 5u);
  EXPECT_DOUBLE_EQ(log.steps[0].t_max_x, 0.5);
  EXPECT_DOUBLE_EQ(log.steps[0].t_max_y, 1.6);
  EXPECT_DOUBLE_EQ(log.steps[0].t_delta_x, 1);
  EXPECT_DOUBLE_EQ(log.steps[0].t_delta_y, 2);
  EXPECT_DOUBLE_EQ(log.steps[3].t_max_x, 2.5);
  EXPECT_DOUBLE_EQ(log.steps[3].t_max_y, 3.6);
  EXPECT_EQ(log.start_stack, 1);
  StepLog flat;
  four_by_four().traverse(empty, {{0.5, 0.5}, {1, 0}}, {}, flat);
  EXPECT_EQ(flat.steps[0].t_max_y, std::numeric_limits<double>::infinity());
  EXPECT_EQ(flat.steps[0].t_delta_y, std::numeric_limits<double>::infinity());
}

TEST(GridWalk, ThroughCornersTouchesTheTwoCellsBeside) {
  // From the bounds' corner along the diagonal: through every grid corner.
  expect_walk(four_by_four(), {{0, 0}, {1, 1}},
              {{0, 0, kStart, 0, 1},
               {1, 0, kTouch, 1, 1},
               {0, 1, kTouch, 1, 1},
               {1, 1, kCorner, 1, 2},
               {2, 1, kTouch, 2, 2},
               {1, 2, kTouch, 2, 2},
               {2, 2, kCorner, 2, 3},
               {3, 2, kTouch, 3, 3},
               {2, 3, kTouch, 3, 3},
               {3, 3, kCorner, 3, 4}});
  // The same from outside, and backwards from the far corner.
  expect_walk(four_by_four(), {{-1, 5}, {1, -1}},
              {{0, 3, kStart, 1, 2},
               {1, 3, kTouch, 2, 2},
               {0, 2, kTouch, 2, 2},
               {1, 2, kCorner, 2, 3},
               {2, 2, kTouch, 3, 3},
               {1, 1, kTouch, 3, 3},
               {2, 1, kCorner, 3, 4},
               {3, 1, kTouch, 4, 4},
               {2, 0, kTouch, 4, 4},
               {3, 0, kCorner, 4, 5}});
}

TEST(GridWalk, AlongAGridLineVisitsTheCellsOnBothSides) {
  const std::vector<Expected> right = {{0, 1, kStart, 1, 2}, {0, 2, kStart, 1, 2}, {1, 1, kX, 2, 3},
                                       {1, 2, kX, 2, 3},     {2, 1, kX, 3, 4},     {2, 2, kX, 3, 4},
                                       {3, 1, kX, 4, 5},     {3, 2, kX, 4, 5}};
  expect_walk(four_by_four(), {{-1, 2}, {1, 0}}, right);
  expect_walk(four_by_four(), {{-1, 2}, {1, -0.0}}, right);
  expect_walk(four_by_four(), {{5, 2}, {-1, 0}},
              {{3, 1, kStart, 1, 2},
               {3, 2, kStart, 1, 2},
               {2, 1, kX, 2, 3},
               {2, 2, kX, 2, 3},
               {1, 1, kX, 3, 4},
               {1, 2, kX, 3, 4},
               {0, 1, kX, 4, 5},
               {0, 2, kX, 4, 5}});
  // Down x = 1 from the top edge.
  expect_walk(four_by_four(), {{1, 4}, {-0.0, -2}},
              {{0, 3, kStart, 0, 0.5},
               {1, 3, kStart, 0, 0.5},
               {0, 2, kY, 0.5, 1},
               {1, 2, kY, 0.5, 1},
               {0, 1, kY, 1, 1.5},
               {1, 1, kY, 1, 1.5},
               {0, 0, kY, 1.5, 2},
               {1, 0, kY, 1.5, 2}});
  // Along the bounds' edge: one row only.
  expect_walk(
      four_by_four(), {{0.5, 0}, {1, 0}},
      {{0, 0, kStart, 0, 0.5}, {1, 0, kX, 0.5, 1.5}, {2, 0, kX, 1.5, 2.5}, {3, 0, kX, 2.5, 3.5}});
}

TEST(GridWalk, AlongALineTheStepsSayItAndTheCellAcrossIsPending) {
  const Scene empty = make_scene({{0, 0}, {4, 4}}, {});
  StepLog log;
  four_by_four().traverse(empty, {{-1, 2}, {1, 0}}, {}, log);
  ASSERT_EQ(log.steps.size(), 8u);
  for (const GridStepEvent& e : log.steps) EXPECT_TRUE(e.along_line);
  // The lower cell of each pair is visited with the upper one still to come.
  EXPECT_EQ(log.stack_sizes, (std::vector<int>{1, 0, 1, 0, 1, 0, 1, 0}));
}

TEST(GridWalk, FromALineTheCellBehindIsTouchedAtTheOrigin) {
  // From x = 2 moving right and up: (1, 0) holds the origin on its edge.
  // x = 2 + t, y = 0.5 + t/4: x = 3 at t = 1, then x = 4 and y = 1 at t = 2,
  // the corner (4, 1) on the bounds' edge, where (3, 1) is touched.
  expect_walk(
      four_by_four(), {{2, 0.5}, {1, 0.25}},
      {{1, 0, kStartTouch, 0, 0}, {2, 0, kStart, 0, 1}, {3, 0, kX, 1, 2}, {3, 1, kTouch, 2, 2}});
}

TEST(GridWalk, FromAnInnerCornerTheThreeCellsBehindAreTouched) {
  expect_walk(four_by_four(), {{2, 2}, {1, 1}},
              {{1, 1, kStartTouch, 0, 0},
               {1, 2, kStartTouch, 0, 0},
               {2, 1, kStartTouch, 0, 0},
               {2, 2, kStart, 0, 1},
               {3, 2, kTouch, 1, 1},
               {2, 3, kTouch, 1, 1},
               {3, 3, kCorner, 1, 2}});
  // Entering through an edge exactly at a line: the cell beside is touched.
  expect_walk(four_by_four(), {{0, -1}, {1, 1}},
              {{0, 0, kStartTouch, 1, 1},
               {1, 0, kStart, 1, 2},
               {2, 0, kTouch, 2, 2},
               {1, 1, kTouch, 2, 2},
               {2, 1, kCorner, 2, 3},
               {3, 1, kTouch, 3, 3},
               {2, 2, kTouch, 3, 3},
               {3, 2, kCorner, 3, 4},
               {3, 3, kTouch, 4, 4}});
}

TEST(GridWalk, MissesAndOneCellGrids) {
  const Scene empty = make_scene({{0, 0}, {4, 4}}, {});
  StepLog miss;
  four_by_four().traverse(empty, {{5, 5}, {1, 1}}, {}, miss);
  EXPECT_EQ(miss.start_stack, 0);
  EXPECT_TRUE(miss.steps.empty());
  EXPECT_TRUE(miss.finished);
  StepLog away;
  four_by_four().traverse(empty, {{-1, 1}, {-1, 0}}, {}, away);
  EXPECT_TRUE(away.steps.empty());
  // Touching the bounds' corner from outside: one cell at one t.
  expect_walk(four_by_four(), {{-1, 1}, {1, -1}}, {{0, 0, kStart, 1, 1}});
  const Grid one = Grid::build(empty, {.nx = 1, .ny = 1});
  expect_walk(one, {{-2, 1}, {1, 0.5}}, {{0, 0, kStart, 2, 6}});
  expect_walk(one, {{1, 1}, {0, 1}}, {{0, 0, kStart, 0, 3}});
}

TEST(GridWalk, ExtremeDirectionsEndWithoutNaN) {
  const Scene empty = make_scene({{0, 0}, {4, 4}}, {});
  for (const Vec2 d : {Vec2{1e-300, 1}, Vec2{1, 1e-300}, Vec2{-1e-300, -1e-300}, Vec2{1e300, 3e299},
                       Vec2{-0.0, -0.0}, Vec2{5e-324, 0}}) {
    StepLog log;
    four_by_four().traverse(empty, {{0.5, 0.5}, d}, {}, log);
    EXPECT_TRUE(log.finished);
    EXPECT_FALSE(log.steps.empty());
    EXPECT_LE(log.steps.size(), 4u + 4u + 2u + 8u);
    for (const GridStepEvent& e : log.steps) {
      EXPECT_FALSE(std::isnan(e.interval.t_enter) || std::isnan(e.interval.t_exit));
      EXPECT_FALSE(std::isnan(e.t_max_x) || std::isnan(e.t_max_y));
    }
  }
}

// ---------------------------------------------------------------------------
// The stop rules

TEST(GridTraverse, ABodyTouchingTheCornerFromTheSideIsFound) {
  // The ray passes the corner (1, 1) diagonally; B lies in (1, 0) only and
  // touches the corner: it is hit there, at t = 1, before C in (1, 1).
  const Scene scene =
      make_scene({{0, 0}, {2, 2}}, {{"B", Rect{{1, 0}, {2, 1}}}, {"C", Rect{{1.5, 1.5}, {2, 2}}}});
  const Grid grid = Grid::build(scene, {.nx = 2, .ny = 2});
  EXPECT_EQ(objects_in(grid, 1, 0), Ids({0}));
  EXPECT_EQ(objects_in(grid, 1, 1), Ids({1}));
  const Ray ray{{0, 0}, {1, 1}};
  StepLog log;
  const TraversalResult r = grid.traverse(scene, ray, {}, log);
  ASSERT_TRUE(r.hit.hit());
  EXPECT_EQ(r.hit.object, 0);
  EXPECT_DOUBLE_EQ(r.hit.t, 1);
  EXPECT_EQ(brute_force_closest_hit(scene, ray).object, 0);
  ASSERT_EQ(log.steps.size(), 2u);  // (0, 0), then the touch of (1, 0) accepts B
  EXPECT_EQ(log.steps[1].cell, (GridCell{1, 0}));
  EXPECT_EQ(log.steps[1].entry, GridEntry::corner_touch);
  EXPECT_EQ(log.leaves[1].accepted, 0);
}

TEST(GridTraverse, AlongALineTheCellAcrossCanHoldTheNearerHit) {
  // The ray runs along y = 1. D (below) is hit at t = 1.8, G (above) at 1.3,
  // both in the first column: the lower cell finds D inside its part of the
  // ray, but the upper cell, still pending, starts before it.
  const Scene scene = make_scene(
      {{0, 0}, {2, 2}}, {{"D", Rect{{0.8, 0.2}, {0.9, 1}}}, {"G", Rect{{0.3, 1}, {0.6, 1.5}}}});
  const Grid grid = Grid::build(scene, {.nx = 2, .ny = 2});
  const Ray ray{{-1, 1}, {1, 0}};
  StepLog log;
  const TraversalResult r = grid.traverse(scene, ray, {}, log);
  EXPECT_EQ(r.hit.object, 1);
  EXPECT_DOUBLE_EQ(r.hit.t, 1.3);
  ASSERT_EQ(log.leaves.size(), 2u);
  EXPECT_EQ(log.leaves[0].node, grid.node_of({0, 0}));
  EXPECT_EQ(log.leaves[0].best.object, 0);
  EXPECT_TRUE(log.leaves[0].stack_blocks);
  EXPECT_EQ(log.leaves[0].accepted, -1);
  EXPECT_EQ(log.leaves[1].accepted, 1);
}

TEST(GridTraverse, LectureModeStopsAtTheFirstCellWithAHit) {
  // Two cells [0, 2] and [2, 4] along y = 1. The hook A reaches from the
  // first cell down into the second, where the ray meets it at x = 3; B in
  // the second cell is nearer (x = 2.5).
  const Scene scene =
      make_scene({{0, 0}, {4, 2}},
                 {{"A", Polygon{{{1, 1.5}, {3, 1.5}, {3, 0.5}, {3.5, 0.5}, {3.5, 2}, {1, 2}}}},
                  {"B", Rect{{2.5, 0.8}, {2.8, 1.2}}}});
  const Grid grid = Grid::build(scene, {.nx = 2, .ny = 1});
  EXPECT_EQ(objects_in(grid, 0, 0), Ids({0}));
  EXPECT_EQ(objects_in(grid, 1, 0), Ids({0, 1}));
  const Ray ray{{0, 1}, {1, 0}};

  StepLog lecture;
  const TraversalResult wrong =
      grid.traverse(scene, ray, {.mode = TraversalMode::lecture}, lecture);
  EXPECT_EQ(wrong.hit.object, 0);
  EXPECT_DOUBLE_EQ(wrong.hit.t, 3);
  ASSERT_EQ(lecture.leaves.size(), 1u);
  EXPECT_TRUE(lecture.leaves[0].best_outside_cell);
  EXPECT_EQ(lecture.leaves[0].accepted, 0);

  StepLog exact;
  const TraversalResult right = grid.traverse(scene, ray, {.mode = TraversalMode::exact}, exact);
  EXPECT_EQ(right.hit.object, 1);
  EXPECT_DOUBLE_EQ(right.hit.t, 2.5);
  ASSERT_EQ(exact.leaves.size(), 2u);
  EXPECT_TRUE(exact.leaves[0].best_outside_cell);
  EXPECT_EQ(exact.leaves[0].accepted, -1);
  EXPECT_EQ(exact.leaves[1].accepted, 1);
}

TEST(GridTraverse, MailboxTestsABodyOnce) {
  // L lies above the ray through all four cells and is never hit.
  const Scene scene = make_scene({{0, 0}, {4, 1}}, {{"L", Rect{{0.5, 0.6}, {3.5, 0.8}}}});
  const Grid grid = Grid::build(scene, {.nx = 4, .ny = 1});
  const Ray ray{{-1, 0.5}, {1, 0}};
  const TraversalResult plain = grid.traverse(scene, ray);
  EXPECT_FALSE(plain.hit.hit());
  EXPECT_EQ(plain.stats.leaves_visited, 4);
  EXPECT_EQ(plain.stats.object_tests, 4);
  EXPECT_EQ(plain.stats.mailbox_skips, 0);
  StepLog log;
  const TraversalResult boxed = grid.traverse(scene, ray, {.mailbox = true}, log);
  EXPECT_EQ(boxed.stats.object_tests, 1);
  EXPECT_EQ(boxed.stats.mailbox_skips, 3);
  ASSERT_EQ(log.leaves.size(), 4u);
  EXPECT_FALSE(log.leaves[0].tested[0].cached);
  EXPECT_TRUE(log.leaves[3].tested[0].cached);
}

TEST(GridTraverse, AHitBeforeTheRayEntersTheBoundsIsAccepted) {
  // The grid covers [0, 2]^2; E reaches beyond it, and the ray from the
  // right meets E at x = 4, outside the grid, before it enters the grid.
  const Scene scene = make_scene({{0, 0}, {2, 2}}, {{"E", Rect{{1.5, 0}, {4, 2}}}});
  const Grid grid = Grid::build(scene, {.nx = 2, .ny = 2});
  const TraversalResult r = grid.traverse(scene, {{5, 1.5}, {-1, 0}});
  EXPECT_EQ(r.hit.object, 0);
  EXPECT_DOUBLE_EQ(r.hit.t, 1);
  EXPECT_DOUBLE_EQ(r.hit.point.x, 4);
  EXPECT_EQ(r.stats.leaves_visited, 1);
}

}  // namespace
}  // namespace scenetree
