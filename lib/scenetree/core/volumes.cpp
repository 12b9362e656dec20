#include <scenetree/core/volumes.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace scenetree {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The rounding margin of the queries, relative to the size and position of
// the volume: wide enough for the rounding of a dot product, far below any
// distance a figure or a student could see.
double margin(double scale) {
  return 1e-12 * (1 + std::fabs(scale));
}

double max_abs(Vec2 p) {
  return std::max(std::fabs(p.x), std::fabs(p.y));
}

Vec2 perpendicular(Vec2 v) {
  return {-v.y, v.x};
}

// Random numbers that are the same on every platform: mt19937_64's output is
// fixed by the standard, the distributions of <random> are not.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [0, n) for n > 0 (the bias of % is below 2^-40 for our n).
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(engine_() % n); }

 private:
  std::mt19937_64 engine_;
};

// --- the enclosing circle ------------------------------------------------------------

bool in_circle(const Circle& c, Vec2 p) {
  return length(p - c.center) <= c.radius + 1e-14 * (c.radius + max_abs(c.center));
}

Circle circle_on_diameter(Vec2 a, Vec2 b) {
  const Vec2 center = (a + b) * 0.5;
  return {center, std::max(length(a - center), length(b - center))};
}

// The circle through three points; nearly collinear points (only rounding
// brings Welzl's loop here with them) get the circle on their farthest pair.
Circle circle_through(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 ab = b - a;
  const Vec2 ac = c - a;
  const double d = 2 * cross(ab, ac);
  if (std::fabs(d) <= 1e-14 * length(ab) * length(ac)) {
    Circle best = circle_on_diameter(a, b);
    for (const Circle& other : {circle_on_diameter(a, c), circle_on_diameter(b, c)})
      if (other.radius > best.radius) best = other;
    return best;
  }
  const double ab2 = dot(ab, ab);
  const double ac2 = dot(ac, ac);
  const Vec2 center = a + Vec2{(ac.y * ab2 - ab.y * ac2) / d, (ab.x * ac2 - ac.x * ab2) / d};
  return {center, std::max({length(a - center), length(b - center), length(c - center)})};
}

// --- the k-DOP ---------------------------------------------------------------------

void check_k(int k) {
  if (k < 4 || k % 2 != 0 || k > 360)
    throw std::invalid_argument("a k-DOP needs an even k from 4 to 360, got " + std::to_string(k));
}

// The half-plane dot(p, n) <= c cut from a convex polygon (Sutherland-Hodgman).
std::vector<Vec2> clip_half_plane(const std::vector<Vec2>& polygon, Vec2 n, double c) {
  std::vector<Vec2> out;
  const std::size_t count = polygon.size();
  for (std::size_t i = 0; i < count; ++i) {
    const Vec2 a = polygon[i];
    const Vec2 b = polygon[(i + 1) % count];
    const double sa = dot(a, n) - c;
    const double sb = dot(b, n) - c;
    if (sa <= 0) out.push_back(a);
    if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) out.push_back(a + (b - a) * (sa / (sa - sb)));
  }
  return out;
}

// --- the slab test shared by the boxes and the k-DOP ---------------------------------

// Narrows [t0, t1] to where lo <= o + t * d <= hi; false when that is empty.
bool clip_slab(double o, double d, double lo, double hi, double& t0, double& t1) {
  if (d == 0) return o >= lo && o <= hi;  // also -0.0: parallel to the slab
  double ta = (lo - o) / d;
  double tb = (hi - o) / d;
  if (ta > tb) std::swap(ta, tb);
  t0 = std::max(t0, ta);
  t1 = std::min(t1, tb);
  return t0 <= t1;
}

// A box as slabs along its axes, in the box's own frame.
std::optional<double> pretest_box(const Ray& ray, const OrientedBox& box) {
  const Vec2 o = ray.origin - box.center;
  const double m = margin(max_abs(box.center) + box.half[0] + box.half[1]);
  double t0 = 0;
  double t1 = kInfinity;
  for (int axis = 0; axis < 2; ++axis) {
    const Vec2 u = box.axes[axis];
    if (!clip_slab(dot(o, u), dot(ray.direction, u), -box.half[axis] - m, box.half[axis] + m, t0,
                   t1))
      return std::nullopt;
  }
  return t0;
}

bool box_contains(const OrientedBox& box, Vec2 p) {
  const Vec2 o = p - box.center;
  const double m = margin(max_abs(box.center) + box.half[0] + box.half[1]);
  return std::fabs(dot(o, box.axes[0])) <= box.half[0] + m &&
         std::fabs(dot(o, box.axes[1])) <= box.half[1] + m;
}

// A hull of one or two points is a point or a segment: a box without width.
OrientedBox thin_box(const std::vector<Vec2>& points) {
  OrientedBox box;
  if (points.empty()) return box;
  const Vec2 a = points.front();
  const Vec2 b = points.back();
  box.center = (a + b) * 0.5;
  const double len = length(b - a);
  if (len > 0) {
    box.axes = {(b - a) * (1 / len), perpendicular((b - a) * (1 / len))};
    box.half = {len / 2, 0};
  }
  return box;
}

// The box with an axis along `u` that holds every point: fitted to the
// points' projections, so that it holds them as they are computed. The long
// axis goes first, pointing right (or up); the second axis to its left.
OrientedBox fit_box(const std::vector<Vec2>& points, Vec2 u) {
  auto extent = [&](Vec2 axis, double& lo, double& hi) {
    lo = kInfinity;
    hi = -kInfinity;
    for (const Vec2 p : points) {
      lo = std::min(lo, dot(p, axis));
      hi = std::max(hi, dot(p, axis));
    }
  };
  double lo0, hi0, lo1, hi1;
  extent(u, lo0, hi0);
  extent(perpendicular(u), lo1, hi1);
  if (hi1 - lo1 > hi0 - lo0) u = perpendicular(u);
  if (u.x < 0 || (u.x == 0 && u.y < 0)) u = -u;
  OrientedBox box;
  box.axes = {u, perpendicular(u)};
  extent(box.axes[0], lo0, hi0);
  extent(box.axes[1], lo1, hi1);
  box.center = box.axes[0] * ((lo0 + hi0) / 2) + box.axes[1] * ((lo1 + hi1) / 2);
  box.half = {(hi0 - lo0) / 2, (hi1 - lo1) / 2};
  return box;
}

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

}  // namespace

const char* volume_name(VolumeKind kind) {
  switch (kind) {
    case VolumeKind::circle:
      return "circle";
    case VolumeKind::aabb:
      return "aabb";
    case VolumeKind::obb:
      return "obb";
    case VolumeKind::kdop:
      return "kdop";
    case VolumeKind::hull:
      return "hull";
  }
  return "?";
}

std::array<Vec2, 4> OrientedBox::corners() const {
  const Vec2 a = axes[0] * half[0];
  const Vec2 b = axes[1] * half[1];
  return {center - a - b, center + a - b, center + a + b, center - a + b};
}

Vec2 Kdop::normal(int k, int i) {
  // Multiples of 90 degrees exactly, so that axis-parallel rays stay parallel.
  if ((4 * i) % k == 0) {
    static constexpr Vec2 kQuarter[] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    return kQuarter[(4 * i / k) % 4];
  }
  const double angle = 2 * std::numbers::pi * i / k;
  return {std::cos(angle), std::sin(angle)};
}

std::vector<Vec2> Kdop::polygon() const {
  const int slabs = static_cast<int>(std::min(min.size(), max.size()));
  if (slabs < 2) return {};
  // A centre inside: the middle of slab 0 (x) and of the slab nearest to y.
  int steep = 1;
  for (int i = 1; i < slabs; ++i)
    if (std::fabs(normal(k, i).y) > std::fabs(normal(k, steep).y)) steep = i;
  const Vec2 ns = normal(k, steep);
  Vec2 center;
  center.x = (min[0] + max[0]) / 2;
  center.y = ((min[steep] + max[steep]) / 2 - center.x * ns.x) / ns.y;
  // Every point of the k-DOP lies within sqrt(2) * reach of the centre: some
  // normal is within 45 degrees of its direction. Start from a square twice
  // that size and cut it by every slab.
  double reach = 0;
  for (int i = 0; i < slabs; ++i) {
    const double c = dot(center, normal(k, i));
    reach = std::max({reach, std::fabs(min[i] - c), std::fabs(max[i] - c)});
  }
  if (reach == 0) return {center};
  const double s = 2 * reach;
  std::vector<Vec2> polygon = {center + Vec2{-s, -s}, center + Vec2{s, -s}, center + Vec2{s, s},
                               center + Vec2{-s, s}};
  for (int i = 0; i < slabs && !polygon.empty(); ++i) {
    const Vec2 n = normal(k, i);
    polygon = clip_half_plane(polygon, n, max[i]);
    polygon = clip_half_plane(polygon, -n, -min[i]);
  }
  // Drop corners that the cuts made twice.
  std::vector<Vec2> out;
  const double tiny = 1e-12 * (reach + max_abs(center));
  for (const Vec2 p : polygon)
    if (out.empty() || max_abs(p - out.back()) > tiny) out.push_back(p);
  while (out.size() > 1 && max_abs(out.front() - out.back()) <= tiny) out.pop_back();
  return out;
}

double Kdop::area() const {
  return std::fabs(signed_area(polygon()));
}

double ConvexHull::area() const {
  return std::fabs(signed_area(points));
}

// --- building ------------------------------------------------------------------------

std::vector<Vec2> outline_points(const Shape& shape) {
  return std::visit(
      Overloaded{
          [](const Rect& r) {
            return std::vector<Vec2>{r.min, {r.max.x, r.min.y}, r.max, {r.min.x, r.max.y}};
          },
          [](const Circle& c) {
            // Corners at half steps, so that edges lie along the axes; at
            // radius r / cos(pi/N) the edges touch the circle: it stays inside.
            std::vector<Vec2> points;
            if (c.radius <= 0) return std::vector<Vec2>{c.center};
            const double step = 2 * std::numbers::pi / kCircleSamples;
            const double r = c.radius / std::cos(step / 2);
            for (int j = 0; j < kCircleSamples; ++j) {
              const double angle = (j + 0.5) * step;
              points.push_back(c.center + Vec2{std::cos(angle), std::sin(angle)} * r);
            }
            return points;
          },
          [](const Polygon& p) { return p.points; },
          [](const Segment& s) {
            return std::vector<Vec2>{s.a, s.b};
          },
      },
      shape);
}

Circle enclosing_circle(const std::vector<Vec2>& input) {
  if (input.empty()) return {};
  std::vector<Vec2> points = input;
  // Welzl's expected linear time needs a random order; a fixed seed keeps it
  // the same from run to run (Fisher-Yates).
  Random random(0x5ce7e7ee);
  for (std::size_t i = points.size() - 1; i > 0; --i)
    std::swap(points[i], points[random.below(i + 1)]);

  // Each point outside the circle of the points before it lies on the
  // boundary of their new circle; with two such points fixed, a third.
  Circle c{points[0], 0};
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (in_circle(c, points[i])) continue;
    c = {points[i], 0};
    for (std::size_t j = 0; j < i; ++j) {
      if (in_circle(c, points[j])) continue;
      c = circle_on_diameter(points[i], points[j]);
      for (std::size_t k = 0; k < j; ++k)
        if (!in_circle(c, points[k])) c = circle_through(points[i], points[j], points[k]);
    }
  }
  // The radius that holds every point as the distances are computed.
  for (const Vec2 p : points) c.radius = std::max(c.radius, length(p - c.center));
  return c;
}

Circle enclosing_circle(const Shape& shape) {
  if (const auto* c = std::get_if<Circle>(&shape)) return *c;
  return enclosing_circle(outline_points(shape));
}

Circle enclosing_circle(const std::vector<Shape>& shapes) {
  if (shapes.size() == 1) return enclosing_circle(shapes.front());
  std::vector<Vec2> points;
  for (const Shape& shape : shapes) {
    const auto outline = outline_points(shape);
    points.insert(points.end(), outline.begin(), outline.end());
  }
  return enclosing_circle(points);
}

Circle enclosing_circle(const Circle& a, const Circle& b) {
  const double d = length(b.center - a.center);
  if (d + b.radius <= a.radius) return a;
  if (d + a.radius <= b.radius) return b;
  // The diameter runs along the line of the centres, from a's far side to b's.
  const double radius = (d + a.radius + b.radius) / 2;
  Circle c{a.center + (b.center - a.center) * ((radius - a.radius) / d), radius};
  c.radius = std::max(
      {c.radius, length(c.center - a.center) + a.radius, length(c.center - b.center) + b.radius});
  return c;
}

Rect aabb(const std::vector<Shape>& shapes) {
  if (shapes.empty()) return {{0, 0}, {1, 1}};
  Rect r = bounds(shapes.front());
  for (const Shape& shape : shapes) r = r.united(bounds(shape));
  return r;
}

ConvexHull convex_hull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() <= 2) return {points};
  // The lower chain left to right, then the upper chain right to left; a
  // point that does not turn left is dropped.
  std::vector<Vec2> hull(2 * points.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (n >= 2 && cross(hull[n - 1] - hull[n - 2], points[i] - hull[n - 2]) <= 0) --n;
    hull[n++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = n + 1; i-- > 0;) {
    while (n >= lower && cross(hull[n - 1] - hull[n - 2], points[i] - hull[n - 2]) <= 0) --n;
    hull[n++] = points[i];
  }
  hull.resize(n - 1);  // the last point is the first again
  return {hull};
}

ConvexHull convex_hull(const Shape& shape) {
  return convex_hull(outline_points(shape));
}

ConvexHull convex_hull(const std::vector<Shape>& shapes) {
  std::vector<Vec2> points;
  for (const Shape& shape : shapes) {
    const auto outline = outline_points(shape);
    points.insert(points.end(), outline.begin(), outline.end());
  }
  return convex_hull(std::move(points));
}

OrientedBox min_area_box(const ConvexHull& hull) {
  const std::vector<Vec2>& p = hull.points;
  const std::size_t n = p.size();
  if (n == 0) return {};
  if (n <= 2) return fit_box(p, n == 2 ? (p[1] - p[0]) * (1 / length(p[1] - p[0])) : Vec2{1, 0});

  // For edge i (p[i] -> p[i+1]), with u along it and v across it (inwards):
  // `right` is the point farthest along u, `top` the farthest along v, `left`
  // the farthest against u. As the edges turn, each of them only moves on.
  auto next = [n](std::size_t i) { return (i + 1) % n; };
  std::size_t right = 1, top = 1, left = 1;
  double best_area = kInfinity;
  Vec2 best_u{1, 0};
  bool first = true;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = p[i];
    const Vec2 e = p[next(i)] - a;
    const double len = length(e);
    if (len == 0) continue;
    const Vec2 u = e * (1 / len);
    const Vec2 v = perpendicular(u);
    auto along = [&](std::size_t j) { return dot(p[j] - a, u); };
    auto across = [&](std::size_t j) { return dot(p[j] - a, v); };
    for (std::size_t s = 0; s < n && along(next(right)) > along(right); ++s) right = next(right);
    if (first) top = right;
    for (std::size_t s = 0; s < n && across(next(top)) > across(top); ++s) top = next(top);
    if (first) left = top;
    for (std::size_t s = 0; s < n && along(next(left)) < along(left); ++s) left = next(left);
    first = false;
    const double area = (along(right) - along(left)) * across(top);
    // Of boxes equal up to rounding (a circle's polygon has many), the one
    // nearest to the axes: it reads best beside the AABB.
    const bool none_yet = best_area == kInfinity;
    const double tie = none_yet ? 0 : 1e-12 * best_area;
    const bool skewless = std::fabs(u.x * u.y) < std::fabs(best_u.x * best_u.y);
    if (none_yet || area < best_area - tie || (area <= best_area + tie && skewless)) {
      best_area = area;
      best_u = u;
    }
  }
  return fit_box(p, best_u);
}

OrientedBox min_area_box(const Shape& shape) {
  return min_area_box(convex_hull(shape));
}

OrientedBox min_area_box(const std::vector<Shape>& shapes) {
  return min_area_box(convex_hull(shapes));
}

Kdop kdop(const Shape& shape, int k) {
  check_k(k);
  Kdop d;
  d.k = k;
  const std::vector<Vec2> points = std::holds_alternative<Circle>(shape)
                                       ? std::vector<Vec2>{std::get<Circle>(shape).center}
                                       : outline_points(shape);
  const double r = std::holds_alternative<Circle>(shape) ? std::get<Circle>(shape).radius : 0.0;
  for (int i = 0; i < k / 2; ++i) {
    const Vec2 n = Kdop::normal(k, i);
    double lo = kInfinity;
    double hi = -kInfinity;
    for (const Vec2 q : points) {
      lo = std::min(lo, dot(q, n));
      hi = std::max(hi, dot(q, n));
    }
    // A circle's slab is exact: its centre's projection +- r.
    d.min.push_back(lo - r);
    d.max.push_back(hi + r);
  }
  return d;
}

Kdop kdop(const std::vector<Shape>& shapes, int k) {
  check_k(k);
  if (shapes.empty()) return kdop(Shape{Rect{}}, k);
  Kdop d = kdop(shapes.front(), k);
  for (const Shape& shape : shapes) {
    const Kdop one = kdop(shape, k);
    for (int i = 0; i < k / 2; ++i) {
      d.min[i] = std::min(d.min[i], one.min[i]);
      d.max[i] = std::max(d.max[i], one.max[i]);
    }
  }
  return d;
}

Kdop united(const Kdop& a, const Kdop& b) {
  if (a.k != b.k || a.min.size() != b.min.size() || a.max.size() != b.max.size())
    throw std::invalid_argument("k-DOPs of different k cannot be merged");
  Kdop out = a;
  for (std::size_t i = 0; i < out.min.size(); ++i) {
    out.min[i] = std::min(a.min[i], b.min[i]);
    out.max[i] = std::max(a.max[i], b.max[i]);
  }
  return out;
}

ConvexHull united(const ConvexHull& a, const ConvexHull& b) {
  std::vector<Vec2> points = a.points;
  points.insert(points.end(), b.points.begin(), b.points.end());
  return convex_hull(std::move(points));
}

OrientedBox united(const OrientedBox& a, const OrientedBox& b) {
  std::vector<Vec2> points;
  for (const OrientedBox* box : {&a, &b}) {
    const auto corners = box->corners();
    points.insert(points.end(), corners.begin(), corners.end());
  }
  return min_area_box(convex_hull(std::move(points)));
}

BoundingVolumes bounding_volumes(const Shape& shape, int k) {
  BoundingVolumes v;
  v.circle = enclosing_circle(shape);
  v.aabb = bounds(shape);
  v.hull = convex_hull(shape);
  v.obb = min_area_box(v.hull);
  v.kdop = kdop(shape, k);
  return v;
}

BoundingVolumes bounding_volumes(const std::vector<Shape>& shapes, int k) {
  BoundingVolumes v;
  v.circle = enclosing_circle(shapes);
  v.aabb = aabb(shapes);
  v.hull = convex_hull(shapes);
  v.obb = min_area_box(v.hull);
  v.kdop = kdop(shapes, k);
  return v;
}

// --- queries ---------------------------------------------------------------------------

bool volume_contains(const Circle& volume, Vec2 p) {
  return length(p - volume.center) <=
         volume.radius + margin(volume.radius + max_abs(volume.center));
}

bool volume_contains(const Rect& volume, Vec2 p) {
  const double m = margin(max_abs(volume.min) + max_abs(volume.max));
  return p.x >= volume.min.x - m && p.x <= volume.max.x + m && p.y >= volume.min.y - m &&
         p.y <= volume.max.y + m;
}

bool volume_contains(const OrientedBox& volume, Vec2 p) {
  return box_contains(volume, p);
}

bool volume_contains(const Kdop& volume, Vec2 p) {
  const int slabs = static_cast<int>(std::min(volume.min.size(), volume.max.size()));
  for (int i = 0; i < slabs; ++i) {
    const double m = margin(std::fabs(volume.min[i]) + std::fabs(volume.max[i]));
    const double s = dot(p, Kdop::normal(volume.k, i));
    if (s < volume.min[i] - m || s > volume.max[i] + m) return false;
  }
  return slabs > 0;
}

namespace {

// Edge i of a hull: its start, and its outward unit normal (to the right of
// a counter-clockwise edge).
struct HullEdge {
  Vec2 a;
  Vec2 outward;
};

std::vector<HullEdge> hull_edges(const std::vector<Vec2>& p) {
  std::vector<HullEdge> edges;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 e = p[(i + 1) % p.size()] - p[i];
    const double len = length(e);
    if (len > 0) edges.push_back({p[i], Vec2{e.y, -e.x} * (1 / len)});
  }
  return edges;
}

double hull_margin(const std::vector<Vec2>& p) {
  double scale = 0;
  for (const Vec2 q : p) scale = std::max(scale, max_abs(q));
  return margin(scale);
}

}  // namespace

bool volume_contains(const ConvexHull& volume, Vec2 p) {
  if (volume.points.size() <= 2)
    return !volume.points.empty() && box_contains(thin_box(volume.points), p);
  const double m = hull_margin(volume.points);
  for (const HullEdge& edge : hull_edges(volume.points))
    if (dot(p - edge.a, edge.outward) > m) return false;
  return true;
}

std::optional<double> pretest(const Ray& ray, const Circle& volume) {
  const double r = volume.radius + margin(volume.radius + max_abs(volume.center));
  const double r2 = r * r;
  const Vec2 oc = ray.origin - volume.center;
  if (dot(oc, oc) <= r2) return 0.0;
  const Vec2 d = ray.direction;
  const double dd = dot(d, d);
  if (dd == 0) return std::nullopt;
  // As intersect() does for a circle: the closest approach first, then the
  // near root from the product of the roots.
  const double t_c = -dot(oc, d) / dd;
  if (t_c < 0) return std::nullopt;
  const Vec2 closest = oc + d * t_c;
  const double h2 = dot(closest, closest);
  if (h2 > r2) return std::nullopt;
  const double half_chord = std::sqrt((r2 - h2) / dd);
  const double t = ((dot(oc, oc) - r2) / dd) / (t_c + half_chord);
  return std::max(0.0, t);
}

std::optional<double> pretest(const Ray& ray, const Rect& volume) {
  const double m = margin(max_abs(volume.min) + max_abs(volume.max));
  if (auto in = clip_ray(ray, Rect{volume.min - Vec2{m, m}, volume.max + Vec2{m, m}}))
    return in->t_enter;
  return std::nullopt;
}

std::optional<double> pretest(const Ray& ray, const OrientedBox& volume) {
  return pretest_box(ray, volume);
}

std::optional<double> pretest(const Ray& ray, const Kdop& volume) {
  const int slabs = static_cast<int>(std::min(volume.min.size(), volume.max.size()));
  if (slabs == 0) return std::nullopt;
  double t0 = 0;
  double t1 = kInfinity;
  for (int i = 0; i < slabs; ++i) {
    const Vec2 n = Kdop::normal(volume.k, i);
    const double m = margin(std::fabs(volume.min[i]) + std::fabs(volume.max[i]));
    if (!clip_slab(dot(ray.origin, n), dot(ray.direction, n), volume.min[i] - m, volume.max[i] + m,
                   t0, t1))
      return std::nullopt;
  }
  return t0;
}

namespace {

// The hull's pre-test on edges made once: the measures cast many rays at one
// hull, and a polygon of a million points has a hull of as many edges.
std::optional<double> pretest_hull(const Ray& ray, const std::vector<HullEdge>& edges, double m) {
  // Cyrus-Beck: the ray clipped by the half-plane of every edge.
  double t0 = 0;
  double t1 = kInfinity;
  for (const HullEdge& edge : edges) {
    const double o = dot(ray.origin - edge.a, edge.outward);
    const double d = dot(ray.direction, edge.outward);
    if (d == 0) {
      if (o > m) return std::nullopt;
      continue;
    }
    const double t = (m - o) / d;
    if (d > 0)
      t1 = std::min(t1, t);
    else
      t0 = std::max(t0, t);
    if (t0 > t1) return std::nullopt;
  }
  return t0;
}

}  // namespace

std::optional<double> pretest(const Ray& ray, const ConvexHull& volume) {
  if (volume.points.empty()) return std::nullopt;
  if (volume.points.size() <= 2) return pretest_box(ray, thin_box(volume.points));
  return pretest_hull(ray, hull_edges(volume.points), hull_margin(volume.points));
}

double volume_area(const Circle& volume) {
  return std::numbers::pi * volume.radius * volume.radius;
}
double volume_area(const Rect& volume) {
  return volume.area();
}
double volume_area(const OrientedBox& volume) {
  return volume.area();
}
double volume_area(const Kdop& volume) {
  return volume.area();
}
double volume_area(const ConvexHull& volume) {
  return volume.area();
}

bool volume_contains(const BoundingVolumes& v, VolumeKind kind, Vec2 p) {
  switch (kind) {
    case VolumeKind::circle:
      return volume_contains(v.circle, p);
    case VolumeKind::aabb:
      return volume_contains(v.aabb, p);
    case VolumeKind::obb:
      return volume_contains(v.obb, p);
    case VolumeKind::kdop:
      return volume_contains(v.kdop, p);
    case VolumeKind::hull:
      return volume_contains(v.hull, p);
  }
  return false;
}

std::optional<double> pretest(const Ray& ray, const BoundingVolumes& v, VolumeKind kind) {
  switch (kind) {
    case VolumeKind::circle:
      return pretest(ray, v.circle);
    case VolumeKind::aabb:
      return pretest(ray, v.aabb);
    case VolumeKind::obb:
      return pretest(ray, v.obb);
    case VolumeKind::kdop:
      return pretest(ray, v.kdop);
    case VolumeKind::hull:
      return pretest(ray, v.hull);
  }
  return std::nullopt;
}

double volume_area(const BoundingVolumes& v, VolumeKind kind) {
  switch (kind) {
    case VolumeKind::circle:
      return volume_area(v.circle);
    case VolumeKind::aabb:
      return volume_area(v.aabb);
    case VolumeKind::obb:
      return volume_area(v.obb);
    case VolumeKind::kdop:
      return volume_area(v.kdop);
    case VolumeKind::hull:
      return volume_area(v.hull);
  }
  return 0;
}

// --- measures ----------------------------------------------------------------------------

namespace {

// How many edges an exact ray test against the shape looks at.
std::size_t outline_edge_count(const Shape& shape) {
  if (const auto* polygon = std::get_if<Polygon>(&shape)) return polygon->points.size();
  if (std::holds_alternative<Rect>(shape)) return 4;
  return 1;
}

}  // namespace

VolumeMeasures measure_volumes(const Shape& shape, const BoundingVolumes& volumes,
                               const MeasureOptions& options) {
  VolumeMeasures m;
  m.shape_area = area(shape);
  const bool no_area = has_no_area(shape);
  for (const VolumeKind kind : kVolumeKinds) {
    const auto i = static_cast<std::size_t>(kind);
    m.area[i] = volume_area(volumes, kind);
    if (!no_area) m.tightness[i] = m.area[i] / m.shape_area;
  }
  m.rays_requested = std::max(0, options.rays);
  if (options.rays <= 0) return m;

  // Each ray tests every edge of the shape and of the hull: cap the rays so
  // that a polygon of a million points takes a second, not minutes.
  const std::int64_t edges = static_cast<std::int64_t>(outline_edge_count(shape)) +
                             static_cast<std::int64_t>(volumes.hull.points.size()) + 16;
  const std::int64_t affordable = std::max<std::int64_t>(options.work_budget, 0) / edges;
  const int rays = static_cast<int>(
      std::min<std::int64_t>(options.rays, std::max<std::int64_t>(affordable, kMinMeasureRays)));

  // The hull's edges once for all rays (pretest() makes them per call).
  const bool flat_hull = volumes.hull.points.size() <= 2;
  const std::vector<HullEdge> hull =
      flat_hull ? std::vector<HullEdge>{} : hull_edges(volumes.hull.points);
  const double hull_m = flat_hull ? 0.0 : hull_margin(volumes.hull.points);
  const auto volume_pretest = [&](const Ray& ray, VolumeKind kind) {
    if (kind == VolumeKind::hull && !flat_hull) return pretest_hull(ray, hull, hull_m);
    return pretest(ray, volumes, kind);
  };

  // Rays from the circle of radius 2R around the enclosing circle, aimed at a
  // point uniform in the disc of radius 2R: every origin lies outside every
  // volume, and the rays cross the shape's neighbourhood from all sides.
  const Vec2 c = volumes.circle.center;
  const double reach = 2 * (volumes.circle.radius > 0 ? volumes.circle.radius : 1.0);
  Random random(options.seed);
  std::array<int, 5> maybe{};
  for (int r = 0; r < rays; ++r) {
    const double phi = 2 * std::numbers::pi * random.unit();
    const Vec2 origin = c + Vec2{std::cos(phi), std::sin(phi)} * reach;
    const double rho = reach * std::sqrt(random.unit());
    const double psi = 2 * std::numbers::pi * random.unit();
    Vec2 direction = c + Vec2{std::cos(psi), std::sin(psi)} * rho - origin;
    if (direction == Vec2{}) direction = c - origin;
    const Ray ray{origin, direction};
    ++m.rays;
    if (intersect(ray, shape)) continue;
    ++m.misses;
    for (const VolumeKind kind : kVolumeKinds)
      if (volume_pretest(ray, kind)) ++maybe[static_cast<std::size_t>(kind)];
  }
  if (m.misses > 0)
    for (std::size_t i = 0; i < maybe.size(); ++i)
      m.false_maybe[i] = static_cast<double>(maybe[i]) / m.misses;
  return m;
}

ObjectVolumes object_volumes(const SceneObject& object, int k, const MeasureOptions& options) {
  ObjectVolumes out{object.id, object.shape, bounding_volumes(object.shape, k), {}};
  out.measures = measure_volumes(object.shape, out.volumes, options);
  return out;
}

std::vector<ObjectVolumes> scene_volumes(const Scene& scene, int k, const MeasureOptions& options) {
  std::vector<ObjectVolumes> out;
  out.reserve(scene.objects.size());
  for (const SceneObject& object : scene.objects) out.push_back(object_volumes(object, k, options));
  return out;
}

}  // namespace scenetree
