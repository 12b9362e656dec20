// The bounding volumes of core/volumes and their file: each volume of a few
// shapes worked out by hand (the value in the comment beside it), the
// pre-tests on the hard rays (along edges, through corners, axis-parallel,
// from inside), the measures, and the volumes@1 JSON.
#include <scenetree/core/volumes.hpp>
#include <scenetree/io/volumes_io.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace scenetree {
namespace {

constexpr double kTol = 1e-9;

const Polygon kRightTriangle{{{0, 0}, {4, 0}, {0, 3}}};
// A 2 x 1 rectangle turned by 45 degrees: sides sqrt(8) and sqrt(2), area 4.
const Polygon kDiamond{{{0, 0}, {2, 2}, {1, 3}, {-1, 1}}};

TEST(EnclosingCircle, RightTriangleHasItsHypotenuseAsDiameter) {
  // The hypotenuse (4,0)-(0,3) has length 5: centre (2, 1.5), radius 2.5.
  const Circle c = enclosing_circle(Shape{kRightTriangle});
  EXPECT_NEAR(c.center.x, 2, kTol);
  EXPECT_NEAR(c.center.y, 1.5, kTol);
  EXPECT_NEAR(c.radius, 2.5, kTol);
}

TEST(EnclosingCircle, AcuteTriangleGetsItsCircumcircle) {
  // (0,0), (4,0), (2,3): centre (2, y) with 4 + y^2 = (3 - y)^2, y = 5/6.
  const Circle c = enclosing_circle(std::vector<Vec2>{{0, 0}, {4, 0}, {2, 3}});
  EXPECT_NEAR(c.center.x, 2, kTol);
  EXPECT_NEAR(c.center.y, 5.0 / 6, kTol);
  EXPECT_NEAR(c.radius, 3 - 5.0 / 6, kTol);
}

TEST(EnclosingCircle, ACircleIsItsOwnAndTwoCirclesMergeExactly) {
  const Circle own = enclosing_circle(Shape{Circle{{3, 4}, 1.5}});
  EXPECT_EQ(own.center, (Vec2{3, 4}));
  EXPECT_EQ(own.radius, 1.5);
  // Circles at x = 0 (r 1) and x = 4 (r 2): from x = -1 to x = 6, centre 2.5, radius 3.5.
  const Circle merged = enclosing_circle(Circle{{0, 0}, 1}, Circle{{4, 0}, 2});
  EXPECT_NEAR(merged.center.x, 2.5, kTol);
  EXPECT_NEAR(merged.center.y, 0, kTol);
  EXPECT_NEAR(merged.radius, 3.5, kTol);
  // One inside the other: the outer one.
  const Circle outer = enclosing_circle(Circle{{0, 0}, 5}, Circle{{1, 1}, 1});
  EXPECT_EQ(outer.radius, 5);
}

TEST(EnclosingCircle, EdgeCases) {
  EXPECT_EQ(enclosing_circle(std::vector<Vec2>{}).radius, 0);
  EXPECT_EQ(enclosing_circle(std::vector<Vec2>{{2, 3}}).radius, 0);
  // Collinear points: the two extremes are the diameter.
  const Circle line = enclosing_circle(std::vector<Vec2>{{0, 0}, {1, 1}, {3, 3}, {2, 2}});
  EXPECT_NEAR(line.radius, std::sqrt(18.0) / 2, kTol);
  // The same points many times over.
  std::vector<Vec2> many(500, Vec2{1, 1});
  many.push_back({3, 1});
  EXPECT_NEAR(enclosing_circle(many).radius, 1, kTol);
}

TEST(ConvexHull, DropsInnerAndCollinearPointsCounterClockwise) {
  const ConvexHull h = convex_hull(
      std::vector<Vec2>{{0, 0}, {2, 0}, {4, 0}, {4, 4}, {0, 4}, {2, 2}, {0, 2}, {0, 0}});
  ASSERT_EQ(h.points.size(), 4u);
  EXPECT_EQ(h.points[0], (Vec2{0, 0}));
  EXPECT_EQ(h.points[1], (Vec2{4, 0}));
  EXPECT_EQ(h.points[2], (Vec2{4, 4}));
  EXPECT_EQ(h.points[3], (Vec2{0, 4}));
  EXPECT_GT(signed_area(h.points), 0);
  EXPECT_EQ(h.area(), 16);
}

TEST(ConvexHull, OfASegmentAPointAndAConcavePolygon) {
  EXPECT_EQ(convex_hull(Shape{Segment{{3, 1}, {0, 0}}}).points.size(), 2u);
  EXPECT_EQ(convex_hull(Shape{Segment{{3, 1}, {3, 1}}}).points.size(), 1u);
  // An L: the notch is filled, the hull is a pentagon of area 16 - 9/2.
  const Polygon l{{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}}};
  const ConvexHull h = convex_hull(Shape{l});
  EXPECT_EQ(h.points.size(), 5u);
  EXPECT_NEAR(h.area(), 16 - 4.5, kTol);
}

TEST(ConvexHull, OfACircleIsThePolygonAroundIt) {
  // kCircleSamples corners at r / cos(pi / N): area N r^2 tan(pi / N).
  const Circle c{{1, 2}, 2};
  const ConvexHull h = convex_hull(Shape{c});
  EXPECT_EQ(h.points.size(), static_cast<std::size_t>(kCircleSamples));
  const double n = kCircleSamples;
  EXPECT_NEAR(h.area(), n * 4 * std::tan(std::numbers::pi / n), 1e-9);
  for (int i = 0; i < 360; ++i) {
    const double a = i * std::numbers::pi / 180;
    EXPECT_TRUE(volume_contains(h, c.center + Vec2{std::cos(a), std::sin(a)} * c.radius));
  }
}

TEST(OrientedBox, TurnedRectangleIsFoundExactly) {
  const OrientedBox b = min_area_box(Shape{kDiamond});
  EXPECT_NEAR(b.area(), 4, kTol);
  // The long axis first, along (1, 1) / sqrt(2); half sizes sqrt(2) and sqrt(2) / 2.
  EXPECT_NEAR(b.axes[0].x, std::sqrt(0.5), kTol);
  EXPECT_NEAR(b.axes[0].y, std::sqrt(0.5), kTol);
  EXPECT_NEAR(b.axes[1].x, -std::sqrt(0.5), kTol);
  EXPECT_NEAR(b.half[0], std::sqrt(2.0), kTol);
  EXPECT_NEAR(b.half[1], std::sqrt(0.5), kTol);
  EXPECT_NEAR(b.center.x, 0.5, kTol);
  EXPECT_NEAR(b.center.y, 1.5, kTol);
  // Its AABB is 3 x 3 = 9.
  EXPECT_EQ(bounds(Shape{kDiamond}).area(), 9);
}

TEST(OrientedBox, OfACircleIsTheSquareAroundIt) {
  const OrientedBox b = min_area_box(Shape{Circle{{0, 0}, 1}});
  EXPECT_NEAR(b.area(), 4, 1e-9);
  EXPECT_NEAR(std::fabs(b.axes[0].x), 1, 1e-12);  // aligned with the axes
}

TEST(OrientedBox, OfASegmentHasNoWidth) {
  const OrientedBox b = min_area_box(Shape{Segment{{0, 0}, {3, 4}}});
  EXPECT_NEAR(b.half[0], 2.5, kTol);
  EXPECT_EQ(b.half[1], 0);
  EXPECT_EQ(b.area(), 0);
  EXPECT_TRUE(volume_contains(b, {1.5, 2}));
  EXPECT_FALSE(volume_contains(b, {1.5, 2.1}));
}

TEST(Kdop, FourIsTheAabbAndEightCutsTheCorners) {
  const Kdop four = kdop(Shape{kRightTriangle}, 4);
  ASSERT_EQ(four.min.size(), 2u);
  EXPECT_EQ(four.min[0], 0);
  EXPECT_EQ(four.max[0], 4);
  EXPECT_EQ(four.min[1], 0);
  EXPECT_EQ(four.max[1], 3);
  EXPECT_NEAR(four.area(), 12, kTol);
  // The triangle (0,0), (4,0), (0,4) is its own 8-DOP: area 8.
  const Kdop eight = kdop(Shape{Polygon{{{0, 0}, {4, 0}, {0, 4}}}}, 8);
  EXPECT_EQ(eight.min.size(), 4u);
  EXPECT_NEAR(eight.area(), 8, kTol);
  EXPECT_NEAR(eight.max[1], 4 / std::sqrt(2.0), kTol);
}

TEST(Kdop, OfACircleIsTheRegularPolygonAroundIt) {
  // The slabs are exact, so the 8-DOP is the octagon around the circle:
  // area 8 r^2 tan(pi / 8); the 6-DOP the hexagon, 6 r^2 tan(pi / 6).
  const Circle c{{5, -2}, 1.5};
  EXPECT_NEAR(kdop(Shape{c}, 8).area(), 8 * 2.25 * std::tan(std::numbers::pi / 8), 1e-9);
  EXPECT_NEAR(kdop(Shape{c}, 6).area(), 6 * 2.25 * std::tan(std::numbers::pi / 6), 1e-9);
  const Kdop k = kdop(Shape{c}, 8);
  EXPECT_EQ(k.min[0], 3.5);
  EXPECT_EQ(k.max[2], -0.5);  // the slab along y: -2 + 1.5
}

TEST(Kdop, RejectsOddOrSmallK) {
  EXPECT_THROW(kdop(Shape{kDiamond}, 5), std::invalid_argument);
  EXPECT_THROW(kdop(Shape{kDiamond}, 2), std::invalid_argument);
  EXPECT_NO_THROW(kdop(Shape{kDiamond}, 32));
}

TEST(Kdop, NormalsAreExactAtQuarterTurns) {
  EXPECT_EQ(Kdop::normal(8, 2), (Vec2{0, 1}));
  EXPECT_EQ(Kdop::normal(12, 3), (Vec2{0, 1}));
  EXPECT_NEAR(Kdop::normal(6, 1).x, 0.5, 1e-15);
}

TEST(Merging, HoldsBothAndKeepsWhatIsExact) {
  const Shape left = Rect{{0, 0}, {1, 1}};
  const Shape right = Polygon{{{3, 0}, {4, 0}, {4, 1}}};
  const BoundingVolumes a = bounding_volumes(left), b = bounding_volumes(right);
  // The k-DOPs' slabs are the outer bounds of both: the same as of the set.
  const Kdop k = united(a.kdop, b.kdop);
  const Kdop of_set = kdop(std::vector<Shape>{left, right});
  EXPECT_EQ(k.min, of_set.min);
  EXPECT_EQ(k.max, of_set.max);
  // The hull of both: (0,0), (4,0), (4,1), (0,1) = area 4.
  EXPECT_NEAR(united(a.hull, b.hull).area(), 4, kTol);
  // The box around both boxes: here the 4 x 1 box.
  const OrientedBox box = united(a.obb, b.obb);
  EXPECT_NEAR(box.area(), 4, kTol);
  for (const Vec2 p : outline_points(right)) EXPECT_TRUE(volume_contains(box, p));
  EXPECT_THROW(united(kdop(left, 8), kdop(left, 6)), std::invalid_argument);
}

TEST(Pretest, EntryParameterOfEachVolume) {
  // The unit square [0,1]^2 from (-2, 0.5) to the right: every box enters at t = 2.
  const Shape square = Rect{{0, 0}, {1, 1}};
  const BoundingVolumes v = bounding_volumes(square);
  const Ray ray{{-2, 0.5}, {1, 0}};
  for (const VolumeKind kind :
       {VolumeKind::aabb, VolumeKind::obb, VolumeKind::kdop, VolumeKind::hull}) {
    const auto t = pretest(ray, v, kind);
    ASSERT_TRUE(t) << volume_name(kind);
    EXPECT_NEAR(*t, 2, 1e-9) << volume_name(kind);
  }
  // The circle of radius sqrt(1/2) around (0.5, 0.5): t = 2.5 - sqrt(0.5).
  EXPECT_NEAR(*pretest(ray, v, VolumeKind::circle), 2.5 - std::sqrt(0.5), 1e-9);
}

TEST(Pretest, HardRaysOfASquare) {
  const BoundingVolumes v = bounding_volumes(Shape{Rect{{0, 0}, {2, 2}}});
  for (const VolumeKind kind : kVolumeKinds) {
    SCOPED_TRACE(volume_name(kind));
    // Along the bottom edge, with -0.0 in the direction.
    EXPECT_TRUE(pretest(Ray{{-1, 0}, {1, -0.0}}, v, kind));
    // Along the left edge, downwards.
    EXPECT_TRUE(pretest(Ray{{0, 5}, {0, -1}}, v, kind));
    // Through a corner only (the line x + y = 4 touches the square at (2, 2)).
    EXPECT_TRUE(pretest(Ray{{4, 0}, {-1, 1}}, v, kind));
    // From inside: t = 0.
    EXPECT_EQ(*pretest(Ray{{1, 1}, {3, 7}}, v, kind), 0);
    // Pointing away.
    EXPECT_FALSE(pretest(Ray{{3, 1}, {1, 0}}, v, kind));
    EXPECT_FALSE(pretest(Ray{{-1, 10}, {0, 1}}, v, kind));
  }
  // Just beside the square: only the loose circle says "maybe".
  const Ray beside{{-1, 2.2}, {1, 0}};
  EXPECT_TRUE(pretest(beside, v, VolumeKind::circle));
  EXPECT_FALSE(pretest(beside, v, VolumeKind::aabb));
  EXPECT_FALSE(pretest(beside, v, VolumeKind::hull));
}

TEST(Pretest, TheKdopAndHullCutCornersTheBoxesDoNot) {
  // The triangle (0,0), (4,0), (0,4) fills half its AABB [0,4]^2.
  const BoundingVolumes v = bounding_volumes(Shape{Polygon{{{0, 0}, {4, 0}, {0, 4}}}});
  // Along y = 3.9 from (3.9, 3.9) to the right: in the AABB's corner only.
  const Ray corner{{3.9, 3.9}, {1, 0}};
  EXPECT_TRUE(pretest(corner, v, VolumeKind::aabb));
  EXPECT_FALSE(pretest(corner, v, VolumeKind::kdop));
  EXPECT_FALSE(pretest(corner, v, VolumeKind::hull));
  // (The OBB may be the AABB itself: the box along the hypotenuse has the same area, 16.)
  // Down x = 3.8: it meets the triangle (y from 0 to 0.2), every volume says maybe.
  const Ray down{{3.8, 10}, {0, -1}};
  for (const VolumeKind kind : kVolumeKinds) EXPECT_TRUE(pretest(down, v, kind));
  EXPECT_NEAR(*pretest(down, v, VolumeKind::hull), 9.8, 1e-9);
  EXPECT_NEAR(*pretest(down, v, VolumeKind::aabb), 6, 1e-9);
}

TEST(Containment, BoundaryCountsAsInside) {
  const BoundingVolumes v = bounding_volumes(Shape{kDiamond});
  for (const VolumeKind kind : kVolumeKinds) {
    SCOPED_TRACE(volume_name(kind));
    for (const Vec2 p : kDiamond.points) EXPECT_TRUE(volume_contains(v, kind, p));
    EXPECT_FALSE(volume_contains(v, kind, {10, 10}));
  }
  // (1.9, 0.1) lies in the AABB [-1, 2] x [0, 3] but outside the turned rectangle.
  EXPECT_TRUE(volume_contains(v, VolumeKind::aabb, {1.9, 0.1}));
  EXPECT_FALSE(volume_contains(v, VolumeKind::obb, {1.9, 0.1}));
  EXPECT_FALSE(volume_contains(v, VolumeKind::hull, {1.9, 0.1}));
}

TEST(Measures, TightnessOfASquareAndASegment) {
  const Shape square = Rect{{0, 0}, {2, 2}};
  const VolumeMeasures m = measure_volumes(square, bounding_volumes(square));
  EXPECT_EQ(m.shape_area, 4);
  // The circle of radius sqrt(2): 2 pi / 4 = pi / 2; the rest fit exactly.
  EXPECT_NEAR(*m.tightness[0], std::numbers::pi / 2, 1e-9);
  for (std::size_t i = 1; i < 5; ++i) EXPECT_NEAR(*m.tightness[i], 1, 1e-9);
  EXPECT_EQ(m.rays, 1000);
  EXPECT_GT(m.misses, 0);
  // A square's own boxes never let a missing ray through; its circle does.
  EXPECT_EQ(*m.false_maybe[1], 0);
  EXPECT_EQ(*m.false_maybe[4], 0);
  EXPECT_GT(*m.false_maybe[0], 0);

  const Shape segment = Segment{{0, 0}, {3, 4}};
  const VolumeMeasures s = measure_volumes(segment, bounding_volumes(segment));
  for (const auto& t : s.tightness) EXPECT_FALSE(t);
  EXPECT_NEAR(s.area[0], std::numbers::pi * 6.25, 1e-9);
  EXPECT_EQ(s.area[2], 0);
}

TEST(Measures, SameRaysEveryRunAndNoneWhenAsked) {
  const Shape shape = kDiamond;
  const BoundingVolumes v = bounding_volumes(shape);
  const VolumeMeasures a = measure_volumes(shape, v, {.rays = 500, .seed = 7});
  const VolumeMeasures b = measure_volumes(shape, v, {.rays = 500, .seed = 7});
  EXPECT_EQ(a.misses, b.misses);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(a.false_maybe[i], b.false_maybe[i]);
  const VolumeMeasures none = measure_volumes(shape, v, {.rays = 0});
  EXPECT_EQ(none.rays, 0);
  EXPECT_FALSE(none.false_maybe[0]);
}

TEST(VolumesJson, ContractMembersAtFullPrecisionAndNullWithoutArea) {
  Scene scene;
  scene.objects = {{"C", Polygon{{{10, 1}, {14, 2}, {12, 5}}}}, {"S", Segment{{0, 0}, {3, 4}}}};
  const std::vector<ObjectVolumes> volumes = scene_volumes(scene, 8, {.rays = 100});
  const io::json j = io::volumes_to_json(volumes);
  EXPECT_EQ(j["format"], "scenetree/volumes@1");
  ASSERT_EQ(j["objects"].size(), 2u);
  const io::json& c = j["objects"][0];
  EXPECT_EQ(c["id"], "C");
  for (const char* key : {"circle", "aabb", "obb", "kdop", "hull", "area", "tightness", "measures"})
    EXPECT_TRUE(c.contains(key)) << key;
  EXPECT_EQ(c["aabb"], io::json::parse("[10, 1, 14, 5]"));
  EXPECT_EQ(c["kdop"]["k"], 8);
  EXPECT_EQ(c["kdop"]["min"].size(), 4u);
  EXPECT_EQ(c["hull"], io::json::parse("[[10, 1], [14, 2], [12, 5]]"));
  EXPECT_EQ(c["area"]["shape"], 7);
  EXPECT_EQ(c["tightness"]["hull"], 1);
  EXPECT_EQ(c["measures"]["rays"], 100);
  const io::json& s = j["objects"][1];
  EXPECT_TRUE(s["tightness"]["circle"].is_null());
  EXPECT_EQ(s["obb"]["half"][1], 0);
  // Full precision: the text reads back to the very doubles computed.
  const io::json back = io::parse_json(io::to_pretty_json(j), "v.json");
  const BoundingVolumes& v = volumes[0].volumes;
  EXPECT_EQ(back["objects"][0]["circle"]["radius"].get<double>(), v.circle.radius);
  EXPECT_EQ(back["objects"][0]["circle"]["center"][0].get<double>(), v.circle.center.x);
  EXPECT_EQ(back["objects"][0]["obb"]["axes"][0][1].get<double>(), v.obb.axes[0].y);
  EXPECT_EQ(back["objects"][0]["obb"]["half"][1].get<double>(), v.obb.half[1]);
  EXPECT_EQ(back["objects"][0]["area"]["obb"].get<double>(),
            volumes[0].measures.area[static_cast<std::size_t>(VolumeKind::obb)]);
}

TEST(VolumesJson, RoundingForOutput) {
  EXPECT_EQ(io::round_for_output(1.23456789), 1.234568);
  EXPECT_EQ(io::round_for_output(-1e-9), 0);
  EXPECT_FALSE(std::signbit(io::round_for_output(-1e-9)));
  EXPECT_EQ(io::round_for_output(2.5e12), 2.5e12);
}

}  // namespace
}  // namespace scenetree
