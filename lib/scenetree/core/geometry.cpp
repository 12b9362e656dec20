#include <scenetree/core/geometry.hpp>

#include <algorithm>
#include <limits>
#include <numbers>

namespace scenetree {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Where a segment first meets the ray, or nullopt. Parallel and collinear
// segments give the nearest of their points on the ray.
std::optional<double> intersect_segment(const Ray& ray, Vec2 a, Vec2 b) {
  const Vec2 d = ray.direction;
  const Vec2 e = b - a;
  const Vec2 w = a - ray.origin;
  const double denom = cross(d, e);
  // Within an angle of 1e-12 the ray counts as parallel: a smaller
  // denominator is rounding noise, and t and s computed from it are garbage.
  constexpr double kParallel = 1e-12;
  const double d_len = length(d);
  if (std::fabs(denom) > kParallel * d_len * length(e)) {
    const double t = cross(w, e) / denom;
    const double s = cross(w, d) / denom;
    if (t >= 0 && s >= 0 && s <= 1) return t;
    return std::nullopt;
  }
  // Parallel: a hit only when the segment lies on the ray's line (within the
  // same relative tolerance).
  if (std::fabs(cross(w, d)) > kParallel * d_len * (length(w) + length(e))) return std::nullopt;
  const double dd = dot(d, d);
  if (dd == 0) return std::nullopt;
  const double ta = dot(a - ray.origin, d) / dd;
  const double tb = dot(b - ray.origin, d) / dd;
  if (std::max(ta, tb) < 0) return std::nullopt;
  return std::max(0.0, std::min(ta, tb));
}

bool on_segment(Vec2 p, Vec2 a, Vec2 b) {
  if (cross(b - a, p - a) != 0) return false;
  return p.x >= std::min(a.x, b.x) && p.x <= std::max(a.x, b.x) && p.y >= std::min(a.y, b.y) &&
         p.y <= std::max(a.y, b.y);
}

bool polygon_contains(const std::vector<Vec2>& pts, Vec2 p) {
  const std::size_t n = pts.size();
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = pts[j];
    const Vec2 b = pts[i];
    if (on_segment(p, a, b)) return true;
    // Crossing number: count edges that cross the horizontal line through p
    // to the right of p (half-open in y so that vertices count once).
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (x > p.x) inside = !inside;
    }
  }
  return inside;
}

// The part [t0, t1] of the segment a->b (t in [0, 1]) inside the closed rect.
std::optional<RayInterval> clip_segment(Vec2 a, Vec2 b, const Rect& rect) {
  if (a == b) {
    if (rect.contains(a)) return RayInterval{0, 0};
    return std::nullopt;
  }
  auto in = clip_ray(Ray{a, b - a}, rect);
  if (!in || in->t_enter > 1) return std::nullopt;
  return RayInterval{in->t_enter, std::min(in->t_exit, 1.0)};
}

bool strictly_inside(const Rect& r, Vec2 p) {
  return p.x > r.min.x && p.x < r.max.x && p.y > r.min.y && p.y < r.max.y;
}

// Whether the segment passes through the open interior of the rectangle:
// the clipped part, unless it lies along an edge, has its midpoint inside.
bool segment_crosses_interior(Vec2 a, Vec2 b, const Rect& rect) {
  auto in = clip_segment(a, b, rect);
  if (!in) return false;
  const double mid = (in->t_enter + in->t_exit) / 2;
  return strictly_inside(rect, a + (b - a) * mid);
}

bool segment_touches(Vec2 a, Vec2 b, const Rect& rect) {
  return clip_segment(a, b, rect).has_value();
}

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

}  // namespace

Rect Rect::united(const Rect& o) const {
  return {{std::min(min.x, o.min.x), std::min(min.y, o.min.y)},
          {std::max(max.x, o.max.x), std::max(max.y, o.max.y)}};
}

Rect Rect::half(int axis, double at, bool high) const {
  Rect r = *this;
  if (axis == 0) {
    (high ? r.min.x : r.max.x) = at;
  } else {
    (high ? r.min.y : r.max.y) = at;
  }
  return r;
}

std::optional<RayInterval> clip_ray(const Ray& ray, const Rect& rect) {
  double t0 = 0;
  double t1 = kInfinity;
  for (int axis = 0; axis < 2; ++axis) {
    const double o = ray.origin[axis];
    const double d = ray.direction[axis];
    const double lo = rect.lo(axis);
    const double hi = rect.hi(axis);
    if (d == 0) {  // also -0.0: parallel to this slab, inside it or not at all
      if (o < lo || o > hi) return std::nullopt;
      continue;
    }
    double ta = (lo - o) / d;
    double tb = (hi - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  return RayInterval{t0, t1};
}

std::optional<double> intersect(const Ray& ray, const Shape& shape) {
  return std::visit(Overloaded{
                        [&](const Rect& r) -> std::optional<double> {
                          if (auto in = clip_ray(ray, r)) return in->t_enter;
                          return std::nullopt;
                        },
                        [&](const Circle& c) -> std::optional<double> {
                          const Vec2 oc = ray.origin - c.center;
                          const double r2 = c.radius * c.radius;
                          if (dot(oc, oc) <= r2) return 0.0;  // the origin lies inside or on it
                          const Vec2 d = ray.direction;
                          const double dd = dot(d, d);
                          if (dd == 0) return std::nullopt;
                          // Closest approach first (t_c, at distance h from the
                          // centre): far origins keep their precision, where
                          // b^2 - 4ac would cancel.
                          const double t_c = -dot(oc, d) / dd;
                          if (t_c < 0) return std::nullopt;  // moving away
                          const Vec2 closest = oc + d * t_c;
                          const double h2 = dot(closest, closest);
                          if (h2 > r2) return std::nullopt;
                          // The near root from the product of the roots (cc / dd),
                          // so that a near origin loses nothing to t_c - chord.
                          const double half_chord = std::sqrt((r2 - h2) / dd);
                          const double cc = dot(oc, oc) - r2;
                          return (cc / dd) / (t_c + half_chord);
                        },
                        [&](const Polygon& p) -> std::optional<double> {
                          if (p.points.empty()) return std::nullopt;
                          if (polygon_contains(p.points, ray.origin)) return 0.0;
                          std::optional<double> best;
                          const std::size_t n = p.points.size();
                          for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
                            auto t = intersect_segment(ray, p.points[j], p.points[i]);
                            if (t && (!best || *t < *best)) best = t;
                          }
                          return best;
                        },
                        [&](const Segment& s) { return intersect_segment(ray, s.a, s.b); },
                    },
                    shape);
}

Rect bounds(const Shape& shape) {
  return std::visit(Overloaded{
                        [](const Rect& r) { return r; },
                        [](const Circle& c) {
                          return Rect{{c.center.x - c.radius, c.center.y - c.radius},
                                      {c.center.x + c.radius, c.center.y + c.radius}};
                        },
                        [](const Polygon& p) {
                          if (p.points.empty()) return Rect{};
                          Rect r{p.points.front(), p.points.front()};
                          for (Vec2 q : p.points) r = r.united({q, q});
                          return r;
                        },
                        [](const Segment& s) {
                          return Rect{s.a, s.a}.united({s.b, s.b});
                        },
                    },
                    shape);
}

double signed_area(const std::vector<Vec2>& points) {
  double twice = 0;
  const std::size_t n = points.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) twice += cross(points[j], points[i]);
  return n < 3 ? 0 : twice / 2;
}

double area(const Shape& shape) {
  return std::visit(Overloaded{
                        [](const Rect& r) { return r.area(); },
                        [](const Circle& c) { return std::numbers::pi * c.radius * c.radius; },
                        [](const Polygon& p) { return std::abs(signed_area(p.points)); },
                        [](const Segment&) { return 0.0; },
                    },
                    shape);
}

bool has_no_area(const Shape& shape) {
  return area(shape) == 0;
}

bool overlaps_cell(const Shape& shape, const Rect& cell) {
  if (has_no_area(shape)) {
    // Shapes without area lie in every closed cell they touch.
    return std::visit(Overloaded{
                          [&](const Rect& r) {
                            return r.min.x <= cell.max.x && cell.min.x <= r.max.x &&
                                   r.min.y <= cell.max.y && cell.min.y <= r.max.y;
                          },
                          [&](const Circle& c) { return cell.contains(c.center); },
                          [&](const Polygon& p) {
                            const std::size_t n = p.points.size();
                            for (std::size_t i = 0, j = n - 1; i < n; j = i++)
                              if (segment_touches(p.points[j], p.points[i], cell)) return true;
                            return false;
                          },
                          [&](const Segment& s) { return segment_touches(s.a, s.b, cell); },
                      },
                      shape);
  }
  if (cell.width() <= 0 || cell.height() <= 0) return false;  // no interior to overlap
  return std::visit(
      Overloaded{
          [&](const Rect& r) {
            return r.min.x < cell.max.x && cell.min.x < r.max.x && r.min.y < cell.max.y &&
                   cell.min.y < r.max.y;
          },
          [&](const Circle& c) {
            // The open disc meets the open cell iff the centre is nearer than
            // the radius to the closed cell.
            const double dx = std::max({cell.min.x - c.center.x, 0.0, c.center.x - cell.max.x});
            const double dy = std::max({cell.min.y - c.center.y, 0.0, c.center.y - cell.max.y});
            return dx * dx + dy * dy < c.radius * c.radius;
          },
          [&](const Polygon& p) {
            // Either an edge passes through the open cell, or the cell lies
            // wholly inside the polygon (then its centre does).
            const std::size_t n = p.points.size();
            for (std::size_t i = 0, j = n - 1; i < n; j = i++)
              if (segment_crosses_interior(p.points[j], p.points[i], cell)) return true;
            return polygon_contains(p.points, cell.center());
          },
          [&](const Segment&) { return false; },
      },
      shape);
}

bool contains(const Shape& shape, Vec2 p) {
  return std::visit(Overloaded{
                        [&](const Rect& r) { return r.contains(p); },
                        [&](const Circle& c) {
                          const Vec2 d = p - c.center;
                          return dot(d, d) <= c.radius * c.radius;
                        },
                        [&](const Polygon& poly) {
                          return !poly.points.empty() && polygon_contains(poly.points, p);
                        },
                        [&](const Segment& s) { return on_segment(p, s.a, s.b); },
                    },
                    shape);
}

}  // namespace scenetree
