// Points, vectors and the shapes of a 2D scene, with the exact tests the
// structures need: ray-shape intersection, shape-cell overlap, bounds, area.
// y points up; every function is total (no NaN comes out for finite input).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <variant>
#include <vector>

namespace scenetree {

/// A point or a vector in the plane.
struct Vec2 {
  double x = 0;
  double y = 0;

  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr double operator[](int axis) const { return axis == 0 ? x : y; }
  constexpr bool operator==(const Vec2&) const = default;
};

constexpr double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
/// z of the 3D cross product: > 0 when b is counter-clockwise of a.
constexpr double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
inline double length(Vec2 v) {
  return std::hypot(v.x, v.y);
}

/// Axis-aligned rectangle [min.x, max.x] x [min.y, max.y], closed.
struct Rect {
  Vec2 min;
  Vec2 max;

  constexpr double width() const { return max.x - min.x; }
  constexpr double height() const { return max.y - min.y; }
  constexpr double area() const { return width() * height(); }
  constexpr double perimeter() const { return 2 * (width() + height()); }
  constexpr Vec2 center() const { return {(min.x + max.x) / 2, (min.y + max.y) / 2}; }
  constexpr double lo(int axis) const { return min[axis]; }
  constexpr double hi(int axis) const { return max[axis]; }
  constexpr bool contains(Vec2 p) const {
    return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y;
  }
  /// The smallest rectangle holding both.
  Rect united(const Rect& o) const;
  /// The part of this cell on the low (`high == false`) or high side of a cut.
  Rect half(int axis, double at, bool high) const;
  constexpr bool operator==(const Rect&) const = default;
};

struct Circle {
  Vec2 center;
  double radius = 0;
};

struct Segment {
  Vec2 a;
  Vec2 b;
};

/// A simple polygon (not self-intersecting), either orientation; filled.
struct Polygon {
  std::vector<Vec2> points;
};

/// origin + t * direction, t >= 0; the direction need not be unit.
struct Ray {
  Vec2 origin;
  Vec2 direction;

  constexpr Vec2 at(double t) const { return origin + direction * t; }
};

/// x' = a*x + c*y + e, y' = b*x + d*y + f (the contract's matrix order).
struct Affine2 {
  double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;

  constexpr Vec2 apply(Vec2 p) const { return {a * p.x + c * p.y + e, b * p.x + d * p.y + f}; }
  /// this * o: first o, then this.
  constexpr Affine2 operator*(const Affine2& o) const {
    return {a * o.a + c * o.b, b * o.a + d * o.b,     a * o.c + c * o.d,
            b * o.c + d * o.d, a * o.e + c * o.f + e, b * o.e + d * o.f + f};
  }
};

/// Every shape of the scene format.
using Shape = std::variant<Rect, Circle, Polygon, Segment>;

/// The part [t_enter, t_exit] of a ray (t >= 0) inside a closed rectangle.
struct RayInterval {
  double t_enter = 0;
  double t_exit = 0;
};

/// Clips the ray (t >= 0) to the closed rectangle: robust for axis-parallel
/// rays, -0.0, rays through corners and along edges. nullopt when it misses.
std::optional<RayInterval> clip_ray(const Ray& ray, const Rect& rect);

/// The smallest t >= 0 at which the ray meets the filled shape (0 when the
/// origin lies inside or on it); nullopt when it misses.
std::optional<double> intersect(const Ray& ray, const Shape& shape);

Rect bounds(const Shape& shape);
double area(const Shape& shape);
/// True for shapes without area (segments, degenerate rectangles, circles of
/// radius 0, polygons whose points are collinear).
bool has_no_area(const Shape& shape);

/// An object lies in a cell when it overlaps the cell's open interior; a shape
/// without area when it touches the closed cell.
bool overlaps_cell(const Shape& shape, const Rect& cell);

/// The area where two rectangles overlap (0 when they only touch or are apart).
inline double intersection_area(const Rect& a, const Rect& b) {
  const double w = std::min(a.max.x, b.max.x) - std::max(a.min.x, b.min.x);
  const double h = std::min(a.max.y, b.max.y) - std::max(a.min.y, b.min.y);
  return w > 0 && h > 0 ? w * h : 0.0;
}

/// Point-in-shape, boundary included.
bool contains(const Shape& shape, Vec2 p);

/// Signed area of a polygon (> 0 counter-clockwise).
double signed_area(const std::vector<Vec2>& points);

/// A point that represents the shape for median splits: its bounds' centre.
inline Vec2 centroid_of_bounds(const Shape& shape) {
  return bounds(shape).center();
}

}  // namespace scenetree
