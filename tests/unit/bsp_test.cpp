// The BSP tree on small hand-made scenes: the region clipper and the overlap
// rule for convex regions, the candidate lines, which line the build picks and
// why, the model (regions, cells, labels) and from_model's checks; then every
// case of the lecture's step 6 on a tree with one diagonal cut x + y = 10, with
// the case, the reason, the pushes and the answer worked out by hand; point
// location.
#include <scenetree/structures/bsp.hpp>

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

using Ids = std::vector<int>;
using Points = std::vector<Vec2>;

Ids leaf_objects(const BspTree& tree, int node) {
  const BspTree::Node& n = tree.nodes().at(static_cast<std::size_t>(node));
  return {tree.object_refs().begin() + n.first, tree.object_refs().begin() + n.first + n.count};
}

Points region_of(const BspTree& tree, int node) {
  const std::span<const Vec2> r = tree.region(node);
  return {r.begin(), r.end()};
}

void expect_line(const LineSplit& line, double a, double b, double c) {
  EXPECT_EQ(line.a, a);
  EXPECT_EQ(line.b, b);
  EXPECT_EQ(line.c, c);
}

const Rect kSquare{{0, 0}, {10, 10}};
const Points kSquareRegion{{0, 0}, {10, 0}, {10, 10}, {0, 10}};

// ---------------------------------------------------------------------------
// Regions

TEST(BspRegion, RectangleIsCounterClockwiseFromTheLowerLeftCorner) {
  EXPECT_EQ(rect_region(kSquare), kSquareRegion);
  // Without area: a segment (two points) or a point.
  EXPECT_EQ(rect_region({{2, 1}, {2, 5}}), (Points{{2, 1}, {2, 5}}));
  EXPECT_EQ(rect_region({{2, 1}, {2, 1}}), (Points{{2, 1}}));
}

TEST(BspRegion, AxisParallelCutGivesTwoRectangles) {
  const LineSplit x3{1, 0, 3};
  EXPECT_EQ(clip_region(kSquareRegion, x3, false), (Points{{0, 0}, {3, 0}, {3, 10}, {0, 10}}));
  EXPECT_EQ(clip_region(kSquareRegion, x3, true), (Points{{3, 0}, {10, 0}, {10, 10}, {3, 10}}));
}

TEST(BspRegion, DiagonalThroughTwoCornersGivesTwoTriangles) {
  const LineSplit diagonal{1, 1, 10};  // through (10, 0) and (0, 10)
  EXPECT_EQ(clip_region(kSquareRegion, diagonal, false), (Points{{0, 0}, {10, 0}, {0, 10}}));
  EXPECT_EQ(clip_region(kSquareRegion, diagonal, true), (Points{{10, 0}, {10, 10}, {0, 10}}));
}

TEST(BspRegion, CutOffCornerGivesATriangleAndAPentagon) {
  const LineSplit corner{1, 1, 4};  // through (4, 0) and (0, 4)
  EXPECT_EQ(clip_region(kSquareRegion, corner, false), (Points{{0, 0}, {4, 0}, {0, 4}}));
  EXPECT_EQ(clip_region(kSquareRegion, corner, true),
            (Points{{4, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 4}}));
  // A general slope: y = x / 2 + 1, i.e. -x + 2y = 2, crosses x = 0 at y = 1
  // and x = 10 at y = 6; both points are exact.
  const LineSplit slope{-1, 2, 2};
  EXPECT_EQ(clip_region(kSquareRegion, slope, false), (Points{{0, 0}, {10, 0}, {10, 6}, {0, 1}}));
  EXPECT_EQ(clip_region(kSquareRegion, slope, true), (Points{{10, 6}, {10, 10}, {0, 10}, {0, 1}}));
}

TEST(BspRegion, LineMissingTheRegionKeepsAllOrNothing) {
  const LineSplit far_right{1, 0, 12};
  EXPECT_EQ(clip_region(kSquareRegion, far_right, false), kSquareRegion);
  EXPECT_TRUE(clip_region(kSquareRegion, far_right, true).empty());
  EXPECT_FALSE(line_crosses_region(kSquareRegion, far_right));
  // Along an edge or through a corner only: one side is empty (or flat).
  EXPECT_FALSE(line_crosses_region(kSquareRegion, {1, 0, 10}));
  EXPECT_EQ(clip_region(kSquareRegion, {1, 0, 10}, true), (Points{{10, 0}, {10, 10}}));
  EXPECT_FALSE(line_crosses_region(kSquareRegion, {1, 1, 0}));
  EXPECT_EQ(clip_region(kSquareRegion, {1, 1, 0}, false), (Points{{0, 0}}));
  EXPECT_TRUE(line_crosses_region(kSquareRegion, {1, 1, 10}));
}

TEST(BspRegion, FlatRegionIsCutIntoTwoSegments) {
  const Points flat{{0, 2}, {6, 2}};
  EXPECT_EQ(clip_region(flat, {1, 0, 4}, false), (Points{{0, 2}, {4, 2}}));
  EXPECT_EQ(clip_region(flat, {1, 0, 4}, true), (Points{{4, 2}, {6, 2}}));
}

TEST(BspRegion, BoundsAndContainment) {
  const Points triangle{{10, 0}, {10, 10}, {0, 10}};
  EXPECT_EQ(region_bounds(triangle), (Rect{{0, 0}, {10, 10}}));
  EXPECT_EQ(region_bounds({}), Rect{});
  EXPECT_TRUE(region_contains(triangle, {5, 5}));  // on the diagonal edge
  EXPECT_TRUE(region_contains(triangle, {10, 0}));
  EXPECT_TRUE(region_contains(triangle, {8, 8}));
  EXPECT_FALSE(region_contains(triangle, {4, 5}));
  EXPECT_FALSE(region_contains(triangle, {11, 5}));
  const Points flat{{0, 2}, {6, 2}};
  EXPECT_TRUE(region_contains(flat, {3, 2}));
  EXPECT_FALSE(region_contains(flat, {3, 2.5}));
  EXPECT_FALSE(region_contains(flat, {7, 2}));
}

// ---------------------------------------------------------------------------
// The overlap rule against the upper right triangle of the square, whose
// diagonal edge runs from (10, 0) to (0, 10).

const Points kUpperTriangle{{10, 0}, {10, 10}, {0, 10}};

TEST(BspOverlap, RectanglesOverlapTheOpenInterior) {
  EXPECT_TRUE(overlaps_region(Rect{{6, 6}, {8, 8}}, kUpperTriangle));
  EXPECT_TRUE(overlaps_region(Rect{{4, 4}, {6, 6}}, kUpperTriangle));  // across the diagonal
  // Below the diagonal, its corner (5, 5) on it: touching only.
  EXPECT_FALSE(overlaps_region(Rect{{3, 3}, {5, 5}}, kUpperTriangle));
  EXPECT_FALSE(overlaps_region(Rect{{1, 1}, {2, 2}}, kUpperTriangle));
  // Beside the triangle, sharing its edge x = 10.
  EXPECT_FALSE(overlaps_region(Rect{{10, 2}, {12, 8}}, kUpperTriangle));
  // The box of the triangle overlaps, the rectangle does not (only the
  // diagonal's axis separates them).
  EXPECT_FALSE(overlaps_region(Rect{{0, 0}, {4, 4}}, kUpperTriangle));
  EXPECT_TRUE(overlaps_region(Rect{{0, 0}, {20, 20}}, kUpperTriangle));  // holds it wholly
}

TEST(BspOverlap, CirclesAreInWhenNearerThanTheRadius) {
  EXPECT_TRUE(overlaps_region(Circle{{7, 7}, 1}, kUpperTriangle));
  // Centre (4, 4): distance to the diagonal sqrt(2) ~ 1.414.
  EXPECT_TRUE(overlaps_region(Circle{{4, 4}, 1.5}, kUpperTriangle));
  EXPECT_FALSE(overlaps_region(Circle{{4, 4}, 1.4}, kUpperTriangle));
  // Tangent to the edge x = 10 from outside.
  EXPECT_FALSE(overlaps_region(Circle{{12, 5}, 2}, kUpperTriangle));
  EXPECT_TRUE(overlaps_region(Circle{{12, 5}, 2.5}, kUpperTriangle));
}

TEST(BspOverlap, PolygonsCrossOrHoldTheRegion) {
  // The lower left triangle shares the diagonal only.
  EXPECT_FALSE(overlaps_region(Polygon{{{0, 0}, {10, 0}, {0, 10}}}, kUpperTriangle));
  // Clockwise, and overlapping.
  EXPECT_TRUE(overlaps_region(Polygon{{{4, 4}, {4, 9}, {9, 4}}}, kUpperTriangle));
  // A big triangle holding the region wholly: no edge enters it.
  EXPECT_TRUE(overlaps_region(Polygon{{{-5, -5}, {30, -5}, {-5, 30}}}, kUpperTriangle));
  // A rectangle above the region (with a fifth point on its lower edge),
  // sharing part of the region's top edge only.
  EXPECT_FALSE(
      overlaps_region(Polygon{{{10, 10}, {14, 10}, {14, 14}, {6, 14}, {6, 10}}}, kUpperTriangle));
}

TEST(BspOverlap, ShapesWithoutAreaTouchTheClosedRegion) {
  EXPECT_TRUE(overlaps_region(Segment{{0, 0}, {5, 5}}, kUpperTriangle));  // ends on the diagonal
  EXPECT_FALSE(overlaps_region(Segment{{0, 0}, {4.5, 5}}, kUpperTriangle));
  EXPECT_TRUE(overlaps_region(Segment{{2, 8}, {8, 2}}, kUpperTriangle));    // along the diagonal
  EXPECT_TRUE(overlaps_region(Segment{{5, 12}, {12, 5}}, kUpperTriangle));  // cuts the corner
  EXPECT_FALSE(overlaps_region(Segment{{5, 16}, {16, 5}}, kUpperTriangle));
  EXPECT_TRUE(overlaps_region(Segment{{10, 10}, {10, 10}}, kUpperTriangle));  // a corner point
  EXPECT_TRUE(overlaps_region(Circle{{5, 5}, 0}, kUpperTriangle));
  EXPECT_FALSE(overlaps_region(Circle{{4, 5}, 0}, kUpperTriangle));
  EXPECT_TRUE(overlaps_region(Rect{{3, 5}, {5, 5}}, kUpperTriangle));  // flat, ends on the diagonal
  EXPECT_FALSE(overlaps_region(Rect{{3, 5}, {4.9, 5}}, kUpperTriangle));
  EXPECT_TRUE(overlaps_region(Polygon{{{0, 0}, {5, 5}, {2, 2}}}, kUpperTriangle));  // collinear
}

TEST(BspOverlap, FlatRegionHoldsOnlyShapesWithoutArea) {
  const Points flat{{0, 2}, {6, 2}};
  EXPECT_FALSE(overlaps_region(Rect{{1, 1}, {3, 3}}, flat));
  EXPECT_FALSE(overlaps_region(Circle{{3, 2}, 1}, flat));
  EXPECT_TRUE(overlaps_region(Segment{{3, 0}, {3, 5}}, flat));
  EXPECT_TRUE(overlaps_region(Segment{{6, 2}, {8, 2}}, flat));
  EXPECT_FALSE(overlaps_region(Segment{{7, 2}, {8, 2}}, flat));
  EXPECT_TRUE(overlaps_region(Circle{{0, 2}, 0}, flat));
}

TEST(BspOverlap, RectangularRegionAgreesWithTheCellRule) {
  const Rect cell{{0, 0}, {4, 4}};
  const Points region = rect_region(cell);
  const std::vector<Shape> shapes = {
      Rect{{4, 0}, {6, 2}},
      Rect{{3, 3}, {5, 5}},
      Rect{{4, 4}, {4, 6}},
      Circle{{6, 2}, 2},
      Circle{{6, 2}, 2.01},
      Circle{{4, 4}, 0},
      Segment{{4, -1}, {4, 5}},
      Segment{{5, -1}, {5, 5}},
      Polygon{{{4, 0}, {8, 0}, {6, 3}}},
      Polygon{{{3, 0}, {8, 0}, {6, 3}}},
      Polygon{{{-1, -1}, {9, -1}, {-1, 9}}},
  };
  for (std::size_t k = 0; k < shapes.size(); ++k)
    EXPECT_EQ(overlaps_region(shapes[k], region), overlaps_cell(shapes[k], cell)) << "shape " << k;
}

// ---------------------------------------------------------------------------
// Candidate lines

std::vector<LineSplit> lines_of(const Shape& shape) {
  std::vector<LineSplit> out;
  append_candidate_lines(shape, out);
  return out;
}

TEST(BspCandidates, EachShapeOffersItsEdgeLines) {
  const auto rect = lines_of(Rect{{1, 2}, {3, 5}});
  ASSERT_EQ(rect.size(), 4u);  // x = 1, y = 2, x = 3, y = 5
  expect_line(rect[0], 1, 0, 1);
  expect_line(rect[1], 0, 1, 2);
  expect_line(rect[2], 1, 0, 3);
  expect_line(rect[3], 0, 1, 5);
  const auto circle = lines_of(Circle{{5, 5}, 2});  // the axis-parallel tangents
  ASSERT_EQ(circle.size(), 4u);
  expect_line(circle[0], 1, 0, 3);
  expect_line(circle[1], 0, 1, 3);
  expect_line(circle[2], 1, 0, 7);
  expect_line(circle[3], 0, 1, 7);
  // Triangle (0,0), (4,0), (0,4): edges from the last point to the first.
  const auto triangle = lines_of(Polygon{{{0, 0}, {4, 0}, {0, 4}}});
  ASSERT_EQ(triangle.size(), 3u);
  expect_line(triangle[0], 1, 0, 0);   // (0,4) -> (0,0): x = 0
  expect_line(triangle[1], 0, 1, 0);   // (0,0) -> (4,0): y = 0
  expect_line(triangle[2], 4, 4, 16);  // (4,0) -> (0,4): 4x + 4y = 16
  // The same line either way round: a > 0.
  const auto down = lines_of(Segment{{0, 4}, {4, 0}});
  ASSERT_EQ(down.size(), 1u);
  expect_line(down[0], 4, 4, 16);
  const auto up = lines_of(Segment{{0, 0}, {2, 1}});
  ASSERT_EQ(up.size(), 1u);
  expect_line(up[0], 1, -2, 0);  // x - 2y = 0
  EXPECT_TRUE(lines_of(Segment{{1, 1}, {1, 1}}).empty());
}

// ---------------------------------------------------------------------------
// Build

// A (1,1)-(3,3) and B (6,6)-(8,8) in [0, 10]^2.
Scene two_boxes() {
  return make_scene(kSquare, {{"A", Rect{{1, 1}, {3, 3}}}, {"B", Rect{{6, 6}, {8, 8}}}});
}

TEST(BspBuild, PicksTheFirstLineOfLeastCost) {
  // Candidates in order: x=1, y=1, x=3, y=3 (A), x=6, y=6, x=8, y=8 (B).
  // x = 1 keeps both in front (cost |0 - 2| = 2); x = 3 is the first with
  // A behind, B in front, nothing cut (cost 0).
  const Scene scene = two_boxes();
  const BspTree tree = BspTree::build(scene);
  ASSERT_EQ(tree.nodes().size(), 3u);
  const BspTree::Node& root = tree.nodes()[0];
  ASSERT_FALSE(root.is_leaf());
  expect_line(root.line, 1, 0, 3);
  EXPECT_EQ(root.back, 1);
  EXPECT_EQ(root.front, 2);
  EXPECT_EQ(region_of(tree, 0), kSquareRegion);
  EXPECT_EQ(region_of(tree, 1), (Points{{0, 0}, {3, 0}, {3, 10}, {0, 10}}));
  EXPECT_EQ(region_of(tree, 2), (Points{{3, 0}, {10, 0}, {10, 10}, {3, 10}}));
  EXPECT_EQ(leaf_objects(tree, 1), Ids({0}));
  EXPECT_EQ(leaf_objects(tree, 2), Ids({1}));
}

TEST(BspBuild, CutsAlongASharedDiagonalEdge) {
  // Two triangles meeting along x + y = 4: their only line that crosses the
  // square is 4x + 4y = 16 (given twice, weighed once).
  const Scene scene = make_scene({{0, 0}, {4, 4}}, {{"T", Polygon{{{0, 0}, {4, 0}, {0, 4}}}},
                                                    {"U", Polygon{{{4, 0}, {4, 4}, {0, 4}}}}});
  const BspTree tree = BspTree::build(scene);
  ASSERT_EQ(tree.nodes().size(), 3u);
  expect_line(tree.nodes()[0].line, 4, 4, 16);
  EXPECT_EQ(region_of(tree, 1), (Points{{0, 0}, {4, 0}, {0, 4}}));
  EXPECT_EQ(region_of(tree, 2), (Points{{4, 0}, {4, 4}, {0, 4}}));
  EXPECT_EQ(leaf_objects(tree, 1), Ids({0}));
  EXPECT_EQ(leaf_objects(tree, 2), Ids({1}));
  const TreeModel model = tree.to_model(scene);
  EXPECT_EQ(model.nodes[1].cell, (Rect{{0, 0}, {4, 4}}));  // the triangle's box
}

TEST(BspBuild, CostWeighsCutsAgainstBalance) {
  // W (1,4)-(9,6) is wide; S (1,1)-(2,2) and R (8,8)-(9,9) are small.
  // Default weights: y = 4 (W's second line) cuts nothing, |1 - 2| = 1.
  // Without a price on cuts x = 2 balances 2 : 2 (W cut) at cost 0.
  const Scene scene = make_scene(
      kSquare,
      {{"W", Rect{{1, 4}, {9, 6}}}, {"S", Rect{{1, 1}, {2, 2}}}, {"R", Rect{{8, 8}, {9, 9}}}});
  expect_line(BspTree::build(scene).nodes()[0].line, 0, 1, 4);
  const BspTree balanced = BspTree::build(scene, {.cut_weight = 0, .balance_weight = 1});
  expect_line(balanced.nodes()[0].line, 1, 0, 2);
}

TEST(BspBuild, SamplesAtMostMaxCandidatesReproducibly) {
  // One candidate: the first crossing line in the list, x = 1 (cost 2).
  const Scene scene = two_boxes();
  const BspTree one = BspTree::build(scene, {.max_candidates = 1});
  expect_line(one.nodes()[0].line, 1, 0, 1);
  EXPECT_EQ(leaf_objects(one, 1), Ids({}));  // the strip x < 1 is empty
  // The same options give the same tree.
  const BspTree again = BspTree::build(scene, {.max_candidates = 1});
  ASSERT_EQ(again.nodes().size(), one.nodes().size());
  for (std::size_t i = 0; i < one.nodes().size(); ++i) {
    EXPECT_EQ(one.nodes()[i].line.a, again.nodes()[i].line.a);
    EXPECT_EQ(one.nodes()[i].line.c, again.nodes()[i].line.c);
    EXPECT_EQ(one.nodes()[i].back, again.nodes()[i].back);
  }
}

TEST(BspBuild, NeverPicksALineThatDoesNotCrossTheCell) {
  // The lines x=0, y=0, x=3, y=3 (A), x=6, y=6, x=10, y=10 (B), walked in
  // steps of 5 (8 * 0.618, rounded): x = 0 lies on the cell's edge and is
  // passed over, y = 6 is the one candidate.
  const Scene scene =
      make_scene(kSquare, {{"A", Rect{{0, 0}, {3, 3}}}, {"B", Rect{{6, 6}, {10, 10}}}});
  const BspTree tree = BspTree::build(scene, {.max_candidates = 1});
  expect_line(tree.nodes()[0].line, 0, 1, 6);
  for (std::size_t i = 0; i < tree.nodes().size(); ++i) {
    const BspTree::Node& n = tree.nodes()[i];
    if (!n.is_leaf()) {
      EXPECT_TRUE(line_crosses_region(tree.region(static_cast<int>(i)), n.line)) << i;
    }
  }
}

TEST(BspBuild, BodiesNoLineSeparatesStayInOneLeaf) {
  // Two crossing segments: each one's line cuts the other, and a segment on
  // a line lies on both sides.
  const Scene scene = make_scene({{0, 0}, {4, 4}},
                                 {{"P", Segment{{0, 0}, {4, 4}}}, {"Q", Segment{{0, 4}, {4, 0}}}});
  const BspTree tree = BspTree::build(scene);
  ASSERT_EQ(tree.nodes().size(), 1u);
  EXPECT_EQ(leaf_objects(tree, 0), Ids({0, 1}));
}

TEST(BspBuild, StopsAtMaxDepthAndMaxObjects) {
  const Scene scene = two_boxes();
  const BspTree shallow = BspTree::build(scene, {.max_depth = 0});
  ASSERT_EQ(shallow.nodes().size(), 1u);
  EXPECT_EQ(leaf_objects(shallow, 0), Ids({0, 1}));
  const BspTree roomy = BspTree::build(scene, {.max_objects = 2});
  ASSERT_EQ(roomy.nodes().size(), 1u);
}

TEST(BspBuild, IdenticalBodiesArePeeledToTheirBoxAndStop) {
  // The same square twice: the lines x = 2, y = 2, x = 8, y = 8 each cut off
  // an empty strip; then no line crosses the cell [2, 8]^2.
  const Scene scene =
      make_scene(kSquare, {{"A", Rect{{2, 2}, {8, 8}}}, {"B", Rect{{2, 2}, {8, 8}}}});
  const BspTree tree = BspTree::build(scene);
  EXPECT_EQ(tree.nodes().size(), 9u);
  int full_leaves = 0;
  for (std::size_t i = 0; i < tree.nodes().size(); ++i) {
    const BspTree::Node& n = tree.nodes()[i];
    if (!n.is_leaf() || n.count == 0) continue;
    ++full_leaves;
    EXPECT_EQ(leaf_objects(tree, static_cast<int>(i)), Ids({0, 1}));
    EXPECT_EQ(region_bounds(tree.region(static_cast<int>(i))), (Rect{{2, 2}, {8, 8}}));
  }
  EXPECT_EQ(full_leaves, 1);
}

TEST(BspBuild, EmptySceneAndBodiesOutsideTheBounds) {
  const BspTree empty = BspTree::build(make_scene(kSquare, {}));
  ASSERT_EQ(empty.nodes().size(), 1u);
  EXPECT_EQ(empty.nodes()[0].count, 0);
  const Scene outside =
      make_scene(kSquare, {{"A", Rect{{1, 1}, {3, 3}}}, {"Z", Rect{{12, 1}, {14, 3}}}});
  const BspTree tree = BspTree::build(outside);
  ASSERT_EQ(tree.nodes().size(), 1u);  // only A is inside: one body, a leaf
  EXPECT_EQ(leaf_objects(tree, 0), Ids({0}));
}

TEST(BspBuild, TooManyNodesIsAnInputError) {
  EXPECT_THROW(BspTree::build(two_boxes(), {.max_nodes = 2}), InputError);
}

// ---------------------------------------------------------------------------
// Model

TEST(BspModel, NodesInPreorderWithRegionsCellsAndLabels) {
  const Scene scene = two_boxes();
  const TreeModel model = BspTree::build(scene).to_model(scene);
  EXPECT_EQ(model.structure, StructureKind::bsp);
  EXPECT_EQ(model.bounds, kSquare);
  ASSERT_EQ(model.nodes.size(), 3u);
  const TreeNode& root = model.nodes[0];
  EXPECT_EQ(root.label, "1");
  ASSERT_TRUE(root.line.has_value());
  expect_line(*root.line, 1, 0, 3);
  EXPECT_FALSE(root.split.has_value());
  EXPECT_EQ(root.children, Ids({1, 2}));
  EXPECT_EQ(root.region, kSquareRegion);
  EXPECT_EQ(root.cell, kSquare);
  EXPECT_EQ(model.nodes[1].label, "A");
  EXPECT_EQ(model.nodes[1].cell, (Rect{{0, 0}, {3, 10}}));
  EXPECT_EQ(model.nodes[1].depth, 1);
  EXPECT_EQ(model.nodes[1].parent, 0);
  EXPECT_EQ(model.nodes[2].label, "B");
  EXPECT_EQ(model.nodes[2].region, (Points{{3, 0}, {10, 0}, {10, 10}, {3, 10}}));
  for (std::size_t i = 0; i < model.nodes.size(); ++i)
    EXPECT_EQ(model.nodes[i].id, static_cast<int>(i));
  const TreeStats stats = compute_stats(model, 2);
  EXPECT_EQ(stats.nodes, 3);
  EXPECT_EQ(stats.leaves, 2);
  EXPECT_EQ(stats.cut_objects, 0);
}

// Root x + y = 10 over [0, 10]^2; node 1 the back triangle, node 2 the front one.
TreeModel diagonal_model() {
  TreeModel model;
  model.structure = StructureKind::bsp;
  model.bounds = kSquare;
  model.nodes.resize(3);
  for (int i = 0; i < 3; ++i) model.nodes[i].id = i;
  model.nodes[0].line = LineSplit{1, 1, 10};
  model.nodes[0].children = {1, 2};
  return model;
}

// A behind the diagonal, B in front of it, E across it.
Scene diagonal_scene() {
  return make_scene(
      kSquare,
      {{"A", Rect{{1, 1}, {2, 2}}}, {"B", Rect{{6, 6}, {8, 8}}}, {"E", Rect{{4, 4}, {7, 7}}}});
}

const std::vector<bool> kNoneGiven{false, false, false};

TEST(BspFromModel, RegionsFollowFromTheBoundsAndTheLines) {
  TreeModel model = diagonal_model();
  model.nodes[1].region = {{1, 1}};  // the model's own regions are not trusted
  const BspTree tree = BspTree::from_model(model, diagonal_scene(), kNoneGiven);
  EXPECT_EQ(region_of(tree, 1), (Points{{0, 0}, {10, 0}, {0, 10}}));
  EXPECT_EQ(region_of(tree, 2), (Points{{10, 0}, {10, 10}, {0, 10}}));
  // By the overlap rule: E reaches into both.
  EXPECT_EQ(leaf_objects(tree, 1), Ids({0, 2}));
  EXPECT_EQ(leaf_objects(tree, 2), Ids({1, 2}));
  EXPECT_EQ(tree.to_model(diagonal_scene()).nodes[2].label, "B,E");
}

TEST(BspFromModel, ListedObjectsAreKeptAsGiven) {
  TreeModel model = diagonal_model();
  model.nodes[1].objects = {1};  // wrong, but given
  const BspTree tree = BspTree::from_model(model, diagonal_scene(), {false, true, true});
  EXPECT_EQ(leaf_objects(tree, 1), Ids({1}));
  EXPECT_EQ(leaf_objects(tree, 2), Ids({}));
}

TEST(BspFromModel, RoundTripOfABuiltTreeKeepsEveryNode) {
  const Scene scene = make_scene(kSquare, {{"A", Rect{{1, 1}, {3, 2}}},
                                           {"B", Circle{{7, 3}, 1.5}},
                                           {"C", Polygon{{{2, 5}, {6, 9}, {1, 9}}}},
                                           {"D", Segment{{5, 5}, {9, 8}}},
                                           {"E", Polygon{{{6, 6}, {9, 6}, {9, 9}}}}});
  const BspTree built = BspTree::build(scene);
  ASSERT_GT(built.nodes().size(), 5u);
  const TreeModel model = built.to_model(scene);
  const BspTree again = BspTree::from_model(model, scene);
  ASSERT_EQ(again.nodes().size(), built.nodes().size());
  for (std::size_t i = 0; i < built.nodes().size(); ++i) {
    const int node = static_cast<int>(i);
    const BspTree::Node& a = built.nodes()[i];
    const BspTree::Node& b = again.nodes()[i];
    EXPECT_EQ(region_of(built, node), region_of(again, node)) << "node " << i;
    EXPECT_EQ(a.back, b.back);
    EXPECT_EQ(a.front, b.front);
    if (a.is_leaf()) {
      EXPECT_EQ(leaf_objects(built, node), leaf_objects(again, node));
    } else {
      expect_line(b.line, a.line.a, a.line.b, a.line.c);
    }
  }
  const TreeModel model_again = again.to_model(scene);
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    EXPECT_EQ(model.nodes[i].label, model_again.nodes[i].label);
    EXPECT_EQ(model.nodes[i].cell, model_again.nodes[i].cell);
  }
  // Leaves read by the overlap rule get what the build gave them.
  const BspTree by_rule =
      BspTree::from_model(model, scene, std::vector<bool>(model.nodes.size(), false));
  for (std::size_t i = 0; i < built.nodes().size(); ++i) {
    if (!built.nodes()[i].is_leaf()) continue;
    const int node = static_cast<int>(i);
    EXPECT_EQ(leaf_objects(built, node), leaf_objects(by_rule, node)) << "node " << i;
  }
}

std::string input_error(const TreeModel& model, const Scene& scene) {
  try {
    BspTree::from_model(model, scene, kNoneGiven);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

TEST(BspFromModel, LineThatDoesNotCrossTheCellIsAnInputError) {
  const Scene scene = diagonal_scene();
  TreeModel outside = diagonal_model();
  outside.nodes[0].line = LineSplit{1, 0, 12};
  EXPECT_EQ(input_error(outside, scene),
            "the line 1*x + 0*y = 12 does not cross the node's cell: one side would be empty");
  TreeModel edge = diagonal_model();
  edge.nodes[0].line = LineSplit{0, 1, 10};  // along the top edge
  EXPECT_NE(input_error(edge, scene).find("does not cross"), std::string::npos);
  // x + y = 9 crosses the square but not the front triangle x + y >= 10.
  TreeModel deeper = diagonal_model();
  deeper.nodes.resize(5);
  for (int i = 0; i < 5; ++i) deeper.nodes[i].id = i;
  deeper.nodes[2].line = LineSplit{1, 1, 9};
  deeper.nodes[2].children = {3, 4};
  try {
    BspTree::from_model(deeper, scene, std::vector<bool>(5, false));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "node 2");
    EXPECT_NE(std::string(e.what()).find("does not cross"), std::string::npos);
  }
}

TEST(BspFromModel, MalformedTreesAreInputErrors) {
  const Scene scene = diagonal_scene();
  EXPECT_EQ(input_error(TreeModel{}, scene), "the tree has no nodes");
  TreeModel one_child = diagonal_model();
  one_child.nodes[0].children = {1};
  EXPECT_EQ(input_error(one_child, scene), "a BSP inner node needs a line and two children");
  TreeModel no_line = diagonal_model();
  no_line.nodes[0].line.reset();
  no_line.nodes[0].split = AxisSplit{0, 5};
  EXPECT_EQ(input_error(no_line, scene), "a BSP inner node needs a line and two children");
  TreeModel zero = diagonal_model();
  zero.nodes[0].line = LineSplit{0, 0, 1};
  EXPECT_EQ(input_error(zero, scene), "the line a*x + b*y = c needs a or b other than 0");
  TreeModel nan = diagonal_model();
  nan.nodes[0].line = LineSplit{1, std::numeric_limits<double>::quiet_NaN(), 1};
  EXPECT_EQ(input_error(nan, scene), "the line's coefficients must be finite");
  TreeModel backwards = diagonal_model();
  backwards.nodes[0].children = {0, 2};
  EXPECT_EQ(input_error(backwards, scene), "children must follow their parent in preorder");
  TreeModel beyond = diagonal_model();
  beyond.nodes[0].children = {1, 3};
  EXPECT_EQ(input_error(beyond, scene), "children must follow their parent in preorder");
  TreeModel twice = diagonal_model();
  twice.nodes[0].children = {1, 1};
  EXPECT_TRUE(starts_with(input_error(twice, scene), "node 1 is already a child of node 0"));
  TreeModel orphan = diagonal_model();
  orphan.nodes.resize(4);
  orphan.nodes[3].id = 3;
  EXPECT_EQ(input_error(orphan, scene), "the node is no node's child");
  TreeModel bad_object = diagonal_model();
  bad_object.nodes[2].objects = {3};
  try {
    BspTree::from_model(bad_object, scene);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "leaf refers to an object that is not in the scene");
    EXPECT_EQ(e.where(), "node 2");
  }
  TreeModel inverted = diagonal_model();
  inverted.bounds = {{10, 0}, {0, 10}};
  EXPECT_EQ(input_error(inverted, scene), "the bounds must have min <= max on both axes");
}

// ---------------------------------------------------------------------------
// Traversal on the diagonal tree.

// Records what the traversal reports, with the stack after each event.
struct EventLog {
  static constexpr bool enabled = true;

  std::vector<StackEntry> start_stack;
  std::vector<KdInnerEvent> inner;
  std::vector<std::vector<StackEntry>> inner_stacks;
  std::vector<LeafEvent> leaves;
  std::vector<std::vector<StackEntry>> leaf_stacks;
  bool finished = false;
  RayHit result;
  TraversalStats stats;

  void start(std::span<const StackEntry> s) { start_stack.assign(s.begin(), s.end()); }
  void bsp_inner(const KdInnerEvent& e, std::span<const StackEntry> s) {
    inner.push_back(e);
    inner_stacks.emplace_back(s.begin(), s.end());
  }
  void leaf(const LeafEvent& e, std::span<const StackEntry> s) {
    leaves.push_back(e);
    leaf_stacks.emplace_back(s.begin(), s.end());
  }
  void done(const RayHit& hit, const TraversalStats& s) {
    finished = true;
    result = hit;
    stats = s;
  }
};

// A behind the diagonal, B in front of it (no E).
Scene traversal_scene() {
  return make_scene(kSquare, {{"A", Rect{{1, 1}, {2, 2}}}, {"B", Rect{{6, 6}, {8, 8}}}});
}

BspTree diagonal_tree(const Scene& scene) {
  return BspTree::from_model(diagonal_model(), scene, kNoneGiven);
}

const TraversalOptions kExact{TraversalMode::exact, false};
const TraversalOptions kLecture{TraversalMode::lecture, false};

void expect_entry(const StackEntry& e, int node, double t_enter, double t_exit) {
  EXPECT_EQ(e.node, node);
  EXPECT_EQ(e.interval.t_enter, t_enter) << "node " << node;
  EXPECT_EQ(e.interval.t_exit, t_exit) << "node " << node;
}

void expect_hit(const RayHit& hit, int object, double t, Vec2 point) {
  EXPECT_EQ(hit.object, object);
  EXPECT_EQ(hit.t, t);
  EXPECT_EQ(hit.point, point);
}

TEST(BspTraversal, LineBetweenEntryAndExitPushesFarThenNear) {
  // 6.3. From (0.5, 0.5) along (1, 1): the square gives [0, 9.5]; n·o - c =
  // -9, n·d = 2, so P at t = 4.5. The origin is behind: near = back (1).
  const Scene scene = traversal_scene();
  const BspTree tree = diagonal_tree(scene);
  for (const TraversalOptions& options : {kExact, kLecture}) {
    EventLog log;
    const TraversalResult r = tree.traverse(scene, {{0.5, 0.5}, {1, 1}}, options, log);
    ASSERT_EQ(log.start_stack.size(), 1u);
    expect_entry(log.start_stack[0], 0, 0, 9.5);
    ASSERT_EQ(log.inner.size(), 1u);
    const KdInnerEvent& e = log.inner[0];
    EXPECT_EQ(e.node, 0);
    EXPECT_EQ(e.t_split, 4.5);
    EXPECT_EQ(e.kd_case, KdCase::both);
    EXPECT_EQ(e.reason, KdCaseReason::between);
    EXPECT_EQ(e.near_child, 1);
    EXPECT_EQ(e.far_child, 2);
    EXPECT_EQ(e.pushed, Ids({2, 1}));
    ASSERT_EQ(log.inner_stacks[0].size(), 2u);
    expect_entry(log.inner_stacks[0][0], 2, 4.5, 9.5);  // bottom: P_F side
    expect_entry(log.inner_stacks[0][1], 1, 0, 4.5);    // top: the near child
    ASSERT_EQ(log.leaves.size(), 1u);
    EXPECT_EQ(log.leaves[0].node, 1);
    EXPECT_EQ(log.leaves[0].accepted, 0);  // A at t = 0.5, inside [0, 4.5]
    expect_hit(r.hit, 0, 0.5, {1, 1});
    EXPECT_TRUE(log.finished);
    expect_hit(log.result, 0, 0.5, {1, 1});
    EXPECT_EQ(r.stats.inner_visited, 1);
    EXPECT_EQ(r.stats.leaves_visited, 1);
  }
}

TEST(BspTraversal, LineBeyondTheExitPushesTheNearChildOnly) {
  // 6.1. From (3, -1) along (-1, 2): the square gives [0.5, 3]; n·o - c =
  // -8, n·d = 1: P at t = 8 > 3. A is hit at t = 1, at (2, 1).
  const Scene scene = traversal_scene();
  const BspTree tree = diagonal_tree(scene);
  EventLog log;
  const TraversalResult r = tree.traverse(scene, {{3, -1}, {-1, 2}}, kExact, log);
  ASSERT_EQ(log.inner.size(), 1u);
  const KdInnerEvent& e = log.inner[0];
  EXPECT_EQ(e.interval.t_enter, 0.5);
  EXPECT_EQ(e.interval.t_exit, 3.0);
  EXPECT_EQ(e.t_split, 8.0);
  EXPECT_EQ(e.kd_case, KdCase::near);
  EXPECT_EQ(e.reason, KdCaseReason::beyond_far);
  EXPECT_EQ(e.pushed, Ids({1}));
  ASSERT_EQ(log.inner_stacks[0].size(), 1u);
  expect_entry(log.inner_stacks[0][0], 1, 0.5, 3);
  expect_hit(r.hit, 0, 1, {2, 1});
}

TEST(BspTraversal, LineBeforeTheEntryPushesTheFarChildOnly) {
  // 6.2. From (12, -3) along (-1, 2): the origin is behind the line (n·o - c
  // = -1), P at t = 1 lies outside the square, which the ray enters at t = 2
  // (at (10, 1), in front) and leaves at 6.5. B is hit at t = 4.5, at (7.5, 6).
  const Scene scene = traversal_scene();
  const BspTree tree = diagonal_tree(scene);
  for (const TraversalOptions& options : {kExact, kLecture}) {
    EventLog log;
    const TraversalResult r = tree.traverse(scene, {{12, -3}, {-1, 2}}, options, log);
    ASSERT_EQ(log.inner.size(), 1u);
    const KdInnerEvent& e = log.inner[0];
    EXPECT_EQ(e.t_split, 1.0);
    EXPECT_EQ(e.kd_case, KdCase::far);
    EXPECT_EQ(e.reason, KdCaseReason::before_near);
    EXPECT_EQ(e.near_child, 1);
    EXPECT_EQ(e.far_child, 2);
    EXPECT_EQ(e.pushed, Ids({2}));
    expect_entry(log.inner_stacks[0][0], 2, 2, 6.5);
    expect_hit(r.hit, 1, 4.5, {7.5, 6});
  }
}

TEST(BspTraversal, ParallelRayAndLineBehindTheOriginPushTheNearChild) {
  const Scene scene = traversal_scene();
  const BspTree tree = diagonal_tree(scene);
  EventLog parallel;
  const TraversalResult miss = tree.traverse(scene, {{2, 3}, {1, -1}}, kExact, parallel);
  ASSERT_EQ(parallel.inner.size(), 1u);
  EXPECT_FALSE(parallel.inner[0].t_split.has_value());
  EXPECT_EQ(parallel.inner[0].kd_case, KdCase::near);
  EXPECT_EQ(parallel.inner[0].reason, KdCaseReason::parallel);
  EXPECT_EQ(parallel.inner[0].pushed, Ids({1}));
  EXPECT_FALSE(miss.hit.hit());
  EXPECT_EQ(miss.stats.leaves_visited, 1);

  // From (3, 1.5) along -x: P at t = -5.5, behind the origin.
  EventLog behind;
  const TraversalResult r = tree.traverse(scene, {{3, 1.5}, {-1, 0}}, kExact, behind);
  ASSERT_EQ(behind.inner.size(), 1u);
  EXPECT_EQ(behind.inner[0].t_split, -5.5);
  EXPECT_EQ(behind.inner[0].kd_case, KdCase::near);
  EXPECT_EQ(behind.inner[0].reason, KdCaseReason::behind_origin);
  expect_hit(r.hit, 0, 1, {2, 1.5});
}

// C (5,5)-(7,7) lies in front of the line, its corner (5, 5) on it; D behind.
Scene touching_scene() {
  return make_scene(kSquare, {{"C", Rect{{5, 5}, {7, 7}}}, {"D", Rect{{1, 1}, {2, 2}}}});
}

TEST(BspTraversal, RayAlongTheLineVisitsBothSidesInExactMode) {
  // From (0, 10) along (1, -1): inside the line. The origin counts behind
  // (n·d = 0), so D's side is near; C is touched at (5, 5), t = 5.
  const Scene scene = touching_scene();
  const BspTree tree = diagonal_tree(scene);
  EXPECT_EQ(leaf_objects(tree, 1), Ids({1}));
  EXPECT_EQ(leaf_objects(tree, 2), Ids({0}));
  const Ray ray{{0, 10}, {1, -1}};
  EventLog log;
  const TraversalResult r = tree.traverse(scene, ray, kExact, log);
  ASSERT_EQ(log.inner.size(), 1u);
  EXPECT_EQ(log.inner[0].kd_case, KdCase::both);
  EXPECT_EQ(log.inner[0].reason, KdCaseReason::along_cut);
  EXPECT_EQ(log.inner[0].pushed, Ids({2, 1}));
  expect_entry(log.inner_stacks[0][0], 2, 0, 10);
  expect_entry(log.inner_stacks[0][1], 1, 0, 10);
  expect_hit(r.hit, 0, 5, {5, 5});
  EXPECT_EQ(brute_force_closest_hit(scene, ray).object, 0);
  // The lecture's rule: parallel, the near side only, and C is missed.
  EventLog lecture;
  const TraversalResult missed = tree.traverse(scene, ray, kLecture, lecture);
  EXPECT_EQ(lecture.inner[0].reason, KdCaseReason::parallel);
  EXPECT_FALSE(missed.hit.hit());
}

TEST(BspTraversal, OriginOnTheLineTouchesTheFarSideAtZero) {
  // From (5, 5) along (-1, -1): n·d = -2, so the near side is the back (D).
  // The far side holds C, which contains the origin: t = 0.
  const Scene scene = touching_scene();
  const BspTree tree = diagonal_tree(scene);
  const Ray ray{{5, 5}, {-1, -1}};
  EventLog log;
  const TraversalResult r = tree.traverse(scene, ray, kExact, log);
  ASSERT_EQ(log.inner.size(), 1u);
  EXPECT_EQ(log.inner[0].t_split, 0.0);
  EXPECT_EQ(log.inner[0].reason, KdCaseReason::origin_on_cut);
  EXPECT_EQ(log.inner[0].near_child, 1);
  expect_entry(log.inner_stacks[0][0], 2, 0, 0);
  expect_entry(log.inner_stacks[0][1], 1, 0, 5);
  // D at t = 3 is not accepted while the far child, starting at 0, waits.
  ASSERT_EQ(log.leaves.size(), 2u);
  EXPECT_EQ(log.leaves[0].accepted, -1);
  EXPECT_TRUE(log.leaves[0].stack_blocks);
  EXPECT_EQ(log.leaves[1].accepted, 0);
  expect_hit(r.hit, 0, 0, {5, 5});
  // The lecture's rule: P behind the origin (t = 0), D at t = 3 is taken.
  const TraversalResult lecture = tree.traverse(scene, ray, kLecture);
  expect_hit(lecture.hit, 1, 3, {2, 2});
}

TEST(BspTraversal, OriginOnTheLineCountsOnTheSideTheDirectionPointsInto) {
  const Scene scene = touching_scene();
  const BspTree tree = diagonal_tree(scene);
  EventLog forward;
  tree.traverse(scene, {{5, 5}, {1, 0}}, kExact, forward);  // n·d = 1 > 0: front
  EXPECT_EQ(forward.inner[0].near_child, 2);
  EXPECT_EQ(forward.inner[0].far_child, 1);
  EventLog back;
  tree.traverse(scene, {{5, 5}, {0, -1}}, kExact, back);  // n·d = -1: back
  EXPECT_EQ(back.inner[0].near_child, 1);
}

TEST(BspTraversal, RayMissingTheBoundsEndsAtOnce) {
  const Scene scene = traversal_scene();
  const BspTree tree = diagonal_tree(scene);
  EventLog log;
  const TraversalResult r = tree.traverse(scene, {{-1, -1}, {-1, 0}}, kExact, log);
  EXPECT_TRUE(log.start_stack.empty());
  EXPECT_TRUE(log.inner.empty());
  EXPECT_TRUE(log.finished);
  EXPECT_FALSE(r.hit.hit());
  EXPECT_EQ(r.stats.inner_visited, 0);
}

TEST(BspTraversal, MailboxTestsABodyInTwoLeavesOnce) {
  // E reaches across the line; the ray y = 9 passes both leaves and misses it.
  const Scene scene = diagonal_scene();
  const BspTree tree = BspTree::from_model(diagonal_model(), scene, kNoneGiven);
  const Ray ray{{0.5, 9}, {1, 0}};
  const TraversalResult plain = tree.traverse(scene, ray, {TraversalMode::exact, false});
  EXPECT_EQ(plain.stats.leaves_visited, 2);
  EXPECT_EQ(plain.stats.object_tests, 4);  // A, E; B, E
  EventLog log;
  const TraversalResult boxed = tree.traverse(scene, ray, {TraversalMode::exact, true}, log);
  EXPECT_EQ(boxed.stats.object_tests, 3);
  EXPECT_EQ(boxed.stats.mailbox_skips, 1);
  ASSERT_EQ(log.leaves.size(), 2u);
  ASSERT_EQ(log.leaves[1].tested.size(), 2u);
  EXPECT_EQ(log.leaves[1].tested[1].object, 2);
  EXPECT_TRUE(log.leaves[1].tested[1].cached);
  EXPECT_FALSE(boxed.hit.hit());
}

TEST(BspTraversal, UntracedRunGivesTheSameAnswer) {
  const Scene scene = diagonal_scene();
  const BspTree tree = BspTree::from_model(diagonal_model(), scene, kNoneGiven);
  for (const Ray& ray : {Ray{{0.5, 0.5}, {1, 1}}, Ray{{9, 0.5}, {-1, 1}}, Ray{{12, -3}, {-1, 2}}}) {
    EventLog log;
    const TraversalResult traced = tree.traverse(scene, ray, kExact, log);
    const TraversalResult plain = tree.traverse(scene, ray, kExact);
    EXPECT_EQ(traced.hit.object, plain.hit.object);
    EXPECT_EQ(traced.hit.t, plain.hit.t);
    EXPECT_EQ(traced.stats.object_tests, plain.stats.object_tests);
  }
}

// ---------------------------------------------------------------------------
// Point location

TEST(BspLocate, FindsTheLeavesAndTheObjectsHoldingAPoint) {
  const Scene scene = diagonal_scene();
  const BspTree tree = BspTree::from_model(diagonal_model(), scene, kNoneGiven);
  const PointQueryResult back = tree.locate(scene, {2, 2});
  EXPECT_EQ(back.leaves, Ids({1}));
  EXPECT_EQ(back.objects, Ids({0}));  // A's corner
  EXPECT_EQ(back.nodes_visited, 2);
  // On the line: both leaves; E holds (5, 5), tested once.
  const PointQueryResult on = tree.locate(scene, {5, 5});
  EXPECT_EQ(on.leaves, Ids({1, 2}));
  EXPECT_EQ(on.objects, Ids({2}));
  EXPECT_EQ(on.nodes_visited, 3);
  const PointQueryResult front = tree.locate(scene, {7, 7});
  EXPECT_EQ(front.leaves, Ids({2}));
  EXPECT_EQ(front.objects, Ids({1, 2}));
  const PointQueryResult outside = tree.locate(scene, {11, 5});
  EXPECT_TRUE(outside.leaves.empty());
  EXPECT_TRUE(outside.objects.empty());
}

}  // namespace
}  // namespace scenetree
