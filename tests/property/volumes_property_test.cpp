// The bounding volumes against brute force on thousands of random shapes
// and sets (tests/support/random_scene.hpp, lattice and degenerate cases
// mixed in): every volume holds its shape, the circle and the box are
// optimal, the k-DOP's slabs touch the shape, a pre-test never says "miss"
// for a ray that hits the shape, and the measures keep their order.
#include <scenetree/core/volumes.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/random_scene.hpp"

namespace scenetree {
namespace {

using testing::SceneGenerator;

// Points of the shape itself (a circle's are on the circle, not its polygon).
std::vector<Vec2> shape_points(const Shape& shape) {
  if (const auto* c = std::get_if<Circle>(&shape)) {
    std::vector<Vec2> points;
    for (int i = 0; i < 97; ++i) {
      const double a = 2 * std::numbers::pi * i / 97;
      points.push_back(c->center + Vec2{std::cos(a), std::sin(a)} * c->radius);
    }
    return points;
  }
  return outline_points(shape);
}

TEST(VolumesProperty, EveryVolumeHoldsItsShape) {
  SceneGenerator gen(101);
  for (int iteration = 0; iteration < 4000; ++iteration) {
    const Shape shape = gen.shape(gen.chance(0.5));
    const BoundingVolumes v = bounding_volumes(shape, 4 + 2 * gen.integer(0, 6));
    for (const Vec2 p : shape_points(shape))
      for (const VolumeKind kind : kVolumeKinds)
        ASSERT_TRUE(volume_contains(v, kind, p))
            << volume_name(kind) << " misses (" << p.x << ", " << p.y << ") at " << iteration;
  }
}

TEST(VolumesProperty, VolumesOfASetHoldEveryShape) {
  SceneGenerator gen(202);
  for (int iteration = 0; iteration < 1500; ++iteration) {
    std::vector<Shape> shapes;
    const bool lattice = gen.chance(0.5);
    for (int i = gen.integer(1, 6); i > 0; --i) shapes.push_back(gen.shape(lattice));
    const BoundingVolumes v = bounding_volumes(shapes, 8);
    for (const Shape& shape : shapes)
      for (const Vec2 p : shape_points(shape))
        for (const VolumeKind kind : kVolumeKinds)
          ASSERT_TRUE(volume_contains(v, kind, p)) << volume_name(kind) << " at " << iteration;
  }
}

// The smallest circle through 2 or 3 of the points that holds them all.
double brute_force_radius(const std::vector<Vec2>& p) {
  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](Vec2 center) {
    double r = 0;
    for (const Vec2 q : p) r = std::max(r, length(q - center));
    best = std::min(best, r);
  };
  const std::size_t n = p.size();
  if (n == 1) return 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      consider((p[i] + p[j]) * 0.5);
      for (std::size_t k = j + 1; k < n; ++k) {
        const Vec2 b = p[j] - p[i], c = p[k] - p[i];
        const double d = 2 * cross(b, c);
        if (std::fabs(d) < 1e-12) continue;
        consider(p[i] + Vec2{(c.y * dot(b, b) - b.y * dot(c, c)) / d,
                             (b.x * dot(c, c) - c.x * dot(b, b)) / d});
      }
    }
  return best;
}

TEST(VolumesProperty, EnclosingCircleEqualsBruteForce) {
  SceneGenerator gen(303);
  for (int iteration = 0; iteration < 3000; ++iteration) {
    std::vector<Vec2> points;
    const bool lattice = gen.chance(0.5);
    for (int i = gen.integer(1, 9); i > 0; --i)
      points.push_back({gen.coordinate(0, 10, lattice), gen.coordinate(0, 10, lattice)});
    const Circle c = enclosing_circle(points);
    const double best = brute_force_radius(points);
    ASSERT_NEAR(c.radius, best, 1e-9 * (1 + best)) << "at " << iteration;
    for (const Vec2 p : points) ASSERT_LE(length(p - c.center), c.radius);
  }
}

TEST(VolumesProperty, OrientedBoxEqualsBruteForceOverHullEdges) {
  SceneGenerator gen(404);
  for (int iteration = 0; iteration < 3000; ++iteration) {
    std::vector<Vec2> points;
    const bool lattice = gen.chance(0.5);
    for (int i = gen.integer(3, 12); i > 0; --i)
      points.push_back({gen.coordinate(0, 10, lattice), gen.coordinate(0, 10, lattice)});
    const ConvexHull hull = convex_hull(points);
    if (hull.points.size() < 3) continue;
    // Every hull edge as a side of the box, the extent of all points along it.
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < hull.points.size(); ++i) {
      const Vec2 e = hull.points[(i + 1) % hull.points.size()] - hull.points[i];
      const Vec2 u = e * (1 / length(e)), v{-u.y, u.x};
      double lu = 1e300, hu = -1e300, lv = 1e300, hv = -1e300;
      for (const Vec2 p : points) {
        lu = std::min(lu, dot(p, u)), hu = std::max(hu, dot(p, u));
        lv = std::min(lv, dot(p, v)), hv = std::max(hv, dot(p, v));
      }
      best = std::min(best, (hu - lu) * (hv - lv));
    }
    const OrientedBox box = min_area_box(hull);
    ASSERT_NEAR(box.area(), best, 1e-9 * (1 + best)) << "at " << iteration;
    ASSERT_GE(box.half[0], box.half[1]);  // the long axis first
    ASSERT_NEAR(cross(box.axes[0], box.axes[1]), 1, 1e-12);
  }
}

TEST(VolumesProperty, KdopSlabsTouchTheShape) {
  SceneGenerator gen(505);
  for (int iteration = 0; iteration < 3000; ++iteration) {
    const Shape shape = gen.shape(gen.chance(0.5));
    const int k = 4 + 2 * gen.integer(0, 8);
    const Kdop d = kdop(shape, k);
    ASSERT_EQ(static_cast<int>(d.min.size()), k / 2);
    for (int i = 0; i < k / 2; ++i) {
      const Vec2 n = Kdop::normal(k, i);
      double lo = 1e300, hi = -1e300;
      if (const auto* c = std::get_if<Circle>(&shape)) {
        lo = dot(c->center, n) - c->radius;
        hi = dot(c->center, n) + c->radius;
      } else {
        for (const Vec2 p : outline_points(shape))
          lo = std::min(lo, dot(p, n)), hi = std::max(hi, dot(p, n));
      }
      ASSERT_NEAR(d.min[i], lo, 1e-12) << "k = " << k << ", slab " << i;
      ASSERT_NEAR(d.max[i], hi, 1e-12) << "k = " << k << ", slab " << i;
    }
    if (k == 4) {
      ASSERT_NEAR(d.area(), bounds(shape).area(), 1e-9);
    }
  }
}

TEST(VolumesProperty, PretestNeverMissesARayThatHitsTheShape) {
  SceneGenerator gen(606);
  int hits = 0;
  for (int iteration = 0; iteration < 3000; ++iteration) {
    Scene scene;
    scene.objects = {{"A", gen.shape(gen.chance(0.6))}};
    scene.bounds = bounds(scene.objects[0].shape);
    const Shape& shape = scene.objects[0].shape;
    const BoundingVolumes v = bounding_volumes(shape, 8);
    std::vector<Vec2> specials = outline_points(shape);
    const Rect b = bounds(shape);
    specials.insert(specials.end(), {b.min, b.max, {b.min.x, b.max.y}, {b.max.x, b.min.y}});
    for (int r = 0; r < 20; ++r) {
      const Ray ray = gen.ray(scene, specials);
      const auto t_shape = intersect(ray, shape);
      for (const VolumeKind kind : kVolumeKinds) {
        const auto t = pretest(ray, v, kind);
        if (t) {
          ASSERT_GE(*t, 0);
        }
        if (!t_shape) continue;
        ASSERT_TRUE(t) << volume_name(kind) << " says miss at " << iteration << "/" << r;
        // The volume is entered no later than the shape is hit.
        ASSERT_LE(*t, *t_shape + 1e-9 * (1 + *t_shape)) << volume_name(kind);
      }
      hits += t_shape.has_value();
    }
  }
  EXPECT_GT(hits, 10000);  // the rays do hit
}

TEST(VolumesProperty, PretestOfASetNeverMissesARayThatHitsOneOfItsShapes) {
  SceneGenerator gen(616);
  for (int iteration = 0; iteration < 1000; ++iteration) {
    const Scene scene = gen.scene(gen.integer(2, 5));
    std::vector<Shape> shapes;
    std::vector<Vec2> specials;
    for (const SceneObject& o : scene.objects) {
      shapes.push_back(o.shape);
      for (const Vec2 p : outline_points(o.shape)) specials.push_back(p);
    }
    const BoundingVolumes v = bounding_volumes(shapes, 8);
    for (int r = 0; r < 20; ++r) {
      const Ray ray = gen.ray(scene, specials);
      const BruteForceHit hit = brute_force_closest_hit(scene, ray);
      if (hit.object < 0) continue;
      for (const VolumeKind kind : kVolumeKinds) {
        const auto t = pretest(ray, v, kind);
        ASSERT_TRUE(t) << volume_name(kind) << " says miss at " << iteration << "/" << r;
        ASSERT_LE(*t, hit.t + 1e-9 * (1 + hit.t)) << volume_name(kind);
      }
    }
  }
}

TEST(VolumesProperty, ContainedPointsAreInEveryVolume) {
  SceneGenerator gen(707);
  for (int iteration = 0; iteration < 2000; ++iteration) {
    const Shape shape = gen.shape(gen.chance(0.5));
    const BoundingVolumes v = bounding_volumes(shape, 8);
    const Rect b = bounds(shape);
    for (int i = 0; i < 30; ++i) {
      const Vec2 p{gen.coordinate(b.min.x - 1, b.max.x + 1, false),
                   gen.coordinate(b.min.y - 1, b.max.y + 1, false)};
      if (!contains(shape, p)) continue;
      for (const VolumeKind kind : kVolumeKinds) ASSERT_TRUE(volume_contains(v, kind, p));
    }
  }
}

TEST(VolumesProperty, MeasuresKeepTheirOrder) {
  SceneGenerator gen(808);
  for (int iteration = 0; iteration < 400; ++iteration) {
    const Shape shape = gen.shape(false);
    const BoundingVolumes v = bounding_volumes(shape, 8);
    const VolumeMeasures m = measure_volumes(shape, v, {.rays = 200, .seed = 3});
    auto i = [](VolumeKind kind) { return static_cast<std::size_t>(kind); };
    const double tol = 1e-9 * (1 + m.area[i(VolumeKind::aabb)]);
    // The hull lies in every polygonal volume; the 8-DOP in the AABB; the
    // OBB is the smallest box of any orientation.
    EXPECT_LE(m.area[i(VolumeKind::hull)], m.area[i(VolumeKind::obb)] + tol);
    EXPECT_LE(m.area[i(VolumeKind::hull)], m.area[i(VolumeKind::kdop)] + tol);
    EXPECT_LE(m.area[i(VolumeKind::kdop)], m.area[i(VolumeKind::aabb)] + tol);
    EXPECT_LE(m.area[i(VolumeKind::obb)], m.area[i(VolumeKind::aabb)] + tol);
    if (!has_no_area(shape)) {
      for (const VolumeKind kind : kVolumeKinds) EXPECT_GE(*m.tightness[i(kind)], 1 - 1e-9);
    } else {
      for (const VolumeKind kind : kVolumeKinds) EXPECT_FALSE(m.tightness[i(kind)]);
    }
    EXPECT_EQ(m.rays, 200);
    if (m.misses == 0) continue;
    for (const VolumeKind kind : kVolumeKinds) {
      EXPECT_GE(*m.false_maybe[i(kind)], 0);
      EXPECT_LE(*m.false_maybe[i(kind)], 1);
    }
    // A volume inside another lets fewer missing rays through.
    EXPECT_LE(*m.false_maybe[i(VolumeKind::hull)], *m.false_maybe[i(VolumeKind::obb)]);
    EXPECT_LE(*m.false_maybe[i(VolumeKind::hull)], *m.false_maybe[i(VolumeKind::kdop)]);
    EXPECT_LE(*m.false_maybe[i(VolumeKind::kdop)], *m.false_maybe[i(VolumeKind::aabb)]);
  }
}

// A huge polygon gets fewer rays, never fewer than kMinMeasureRays: the same
// first rays as an uncapped measure with that many, so the rates agree.
TEST(VolumesProperty, HugePolygonsGetCappedRays) {
  Polygon star;
  const int corners = 20000;
  for (int i = 0; i < corners; ++i) {
    const double a = 2 * std::numbers::pi * i / corners;
    const double r = i % 2 == 0 ? 10.0 : 6.0;
    star.points.push_back(Vec2{50 + r * std::cos(a), 50 + r * std::sin(a)});
  }
  const Shape shape = star;
  const BoundingVolumes v = bounding_volumes(shape, 8);
  const std::int64_t edges = corners + static_cast<std::int64_t>(v.hull.points.size()) + 16;
  const int affordable = 300;
  const VolumeMeasures capped =
      measure_volumes(shape, v, {.rays = 1000, .seed = 5, .work_budget = affordable * edges});
  EXPECT_EQ(capped.rays, affordable);
  EXPECT_EQ(capped.rays_requested, 1000);
  const VolumeMeasures same = measure_volumes(shape, v, {.rays = affordable, .seed = 5});
  EXPECT_EQ(same.rays, affordable);
  EXPECT_EQ(same.rays_requested, affordable);
  EXPECT_EQ(capped.misses, same.misses);
  ASSERT_GT(capped.misses, 0);
  for (const VolumeKind kind : kVolumeKinds)
    EXPECT_EQ(capped.false_maybe[static_cast<std::size_t>(kind)],
              same.false_maybe[static_cast<std::size_t>(kind)]);
  // The floor: a budget of nothing still casts kMinMeasureRays.
  const VolumeMeasures floor = measure_volumes(shape, v, {.rays = 1000, .work_budget = 0});
  EXPECT_EQ(floor.rays, kMinMeasureRays);
}

}  // namespace
}  // namespace scenetree
