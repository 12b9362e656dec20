#include <scenetree/structures/bsp.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <variant>

#include <scenetree/core/error.hpp>

namespace scenetree {
namespace {

// ---------------------------------------------------------------------------
// Predicates. With coordinates on a binary lattice (the lecture's scenes)
// every cross product below is computed without rounding, so that touching,
// lying on an edge and running along a cut are decided exactly. A region's
// corner made by a general cut lies on that cut only up to rounding: a turn
// within a few units in the last place of its terms counts as straight, so
// that a body along a cut touches the regions on both sides of it.

double orientation(Vec2 a, Vec2 b, Vec2 p) {
  constexpr double kRelativeTolerance = 1e-10;
  const Vec2 e = b - a;
  const Vec2 w = p - a;
  const double turn = cross(e, w);
  const double scale = std::abs(e.x * w.y) + std::abs(e.y * w.x);
  return std::abs(turn) <= kRelativeTolerance * scale ? 0 : turn;
}

bool within_box(Vec2 p, Vec2 a, Vec2 b) {
  return p.x >= std::min(a.x, b.x) && p.x <= std::max(a.x, b.x) && p.y >= std::min(a.y, b.y) &&
         p.y <= std::max(a.y, b.y);
}

bool opposite_signs(double u, double v) {
  return (u < 0 && v > 0) || (u > 0 && v < 0);
}

// Whether the closed segments p1-p2 and q1-q2 share a point (either may be a
// single point).
bool segments_touch(Vec2 p1, Vec2 p2, Vec2 q1, Vec2 q2) {
  const double d1 = orientation(q1, q2, p1);
  const double d2 = orientation(q1, q2, p2);
  const double d3 = orientation(p1, p2, q1);
  const double d4 = orientation(p1, p2, q2);
  if (opposite_signs(d1, d2) && opposite_signs(d3, d4)) return true;
  return (d1 == 0 && within_box(p1, q1, q2)) || (d2 == 0 && within_box(p2, q1, q2)) ||
         (d3 == 0 && within_box(q1, p1, p2)) || (d4 == 0 && within_box(q2, p1, p2));
}

double twice_signed_area(std::span<const Vec2> region) {
  const std::size_t n = region.size();
  double twice = 0;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) twice += cross(region[j], region[i]);
  return n < 3 ? 0 : twice;
}

bool has_interior(std::span<const Vec2> region) {
  return twice_signed_area(region) > 0;
}

// A region without area is a segment or a point: its extreme points.
std::pair<Vec2, Vec2> flat_extent(std::span<const Vec2> region) {
  const auto lexicographic = [](Vec2 u, Vec2 v) { return std::tie(u.x, u.y) < std::tie(v.x, v.y); };
  const auto [lo, hi] = std::minmax_element(region.begin(), region.end(), lexicographic);
  return {*lo, *hi};
}

// Whether the closed segment a-b touches the closed region.
bool segment_touches_region(std::span<const Vec2> region, Vec2 a, Vec2 b) {
  if (region.empty()) return false;
  if (!has_interior(region)) {
    const auto [lo, hi] = flat_extent(region);
    return segments_touch(a, b, lo, hi);
  }
  if (region_contains(region, a)) return true;
  const std::size_t n = region.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++)
    if (segments_touch(a, b, region[j], region[i])) return true;
  return false;
}

// Whether some point of the closed segment a-b lies in the open interior of
// a region with area: the parameters t in [0, 1] strictly inside every edge
// form an interval that must not be empty.
bool segment_enters_interior(std::span<const Vec2> region, Vec2 a, Vec2 b) {
  double lo = 0;
  double hi = 1;
  const std::size_t n = region.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    if (region[i] == region[j]) continue;
    const double fa = orientation(region[j], region[i], a);  // > 0: strictly inside this edge
    const double fb = orientation(region[j], region[i], b);
    if (fa > 0 && fb > 0) continue;
    if (fa <= 0 && fb <= 0) return false;
    const double t = fa / (fa - fb);
    if (fa > 0)
      hi = std::min(hi, t);  // inside up to t
    else
      lo = std::max(lo, t);  // inside from t on
    if (lo >= hi) return false;
  }
  return true;
}

double squared_distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double ee = dot(e, e);
  double t = ee > 0 ? dot(p - a, e) / ee : 0;
  t = std::clamp(t, 0.0, 1.0);
  const Vec2 closest = t == 1 ? b : a + e * t;
  const Vec2 d = p - closest;
  return dot(d, d);
}

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

// The line through two distinct points; axis-parallel ones exactly (1, 0, x)
// or (0, 1, y), the others with a > 0 (then back and front do not depend on
// the direction of the edge).
std::optional<LineSplit> line_through(Vec2 p, Vec2 q) {
  if (p == q) return std::nullopt;
  if (p.x == q.x) return LineSplit{1, 0, p.x};
  if (p.y == q.y) return LineSplit{0, 1, p.y};
  double a = q.y - p.y;
  double b = p.x - q.x;
  if (a < 0) {
    a = -a;
    b = -b;
  }
  return LineSplit{a, b, a * p.x + b * p.y};
}

// The side of a region's corner. A corner that an earlier cut made lies on
// that cut only up to rounding; within a few units in the last place of the
// terms it counts as on the line, so that a line is never taken again for the
// sliver that rounding left, and a cut through a corner adds no second,
// almost equal corner. Lattice input is computed exactly and never snapped.
double snapped_side(const LineSplit& line, Vec2 p) {
  constexpr double kRelativeTolerance = 1e-12;
  const double s = line.side(p);
  const double scale = std::abs(line.a * p.x) + std::abs(line.b * p.y) + std::abs(line.c);
  return std::abs(s) <= kRelativeTolerance * scale ? 0 : s;
}

// Where the line crosses the edge from p (strictly behind) to q (strictly in
// front). Always computed from the back end, so that both children get the
// same point; on an axis-parallel line or edge the shared coordinate is kept
// exactly.
Vec2 crossing_point(Vec2 p, Vec2 q, double sp, double sq, const LineSplit& line) {
  const auto between = [](double v, double u, double w) {
    return std::clamp(v, std::min(u, w), std::max(u, w));
  };
  Vec2 x;
  if (line.b == 0) {
    x.x = line.c / line.a;
    x.y = p.y + (q.y - p.y) * ((x.x - p.x) / (q.x - p.x));
  } else if (line.a == 0) {
    x.y = line.c / line.b;
    x.x = p.x + (q.x - p.x) * ((x.y - p.y) / (q.y - p.y));
  } else if (p.x == q.x) {
    x = {p.x, (line.c - line.a * p.x) / line.b};
  } else if (p.y == q.y) {
    x = {(line.c - line.b * p.y) / line.a, p.y};
  } else {
    x = p + (q - p) * (sp / (sp - sq));
  }
  return {between(x.x, p.x, q.x), between(x.y, p.y, q.y)};
}

// A coefficient as a reader writes it: 12, 0.5, -2.25.
std::string format_number(double v) {
  std::ostringstream out;
  out << std::setprecision(15) << v;
  return out.str();
}

void drop_repeated_points(std::vector<Vec2>& points) {
  points.erase(std::unique(points.begin(), points.end()), points.end());
  while (points.size() > 1 && points.back() == points.front()) points.pop_back();
}

// ---------------------------------------------------------------------------
// The build.

// Where a body lies relative to a line: the range of a*x + b*y - c over it.
struct SideRange {
  double lo = 0;
  double hi = 0;
};

// A candidate cut and what it would do, counted against the line alone.
struct Candidate {
  LineSplit line;
  int order = 0;  ///< its place in the sample: the tie-break
  double cost = 0;
  bool separates = false;  ///< by the line alone; then also by the regions
};

bool same_line(const LineSplit& p, const LineSplit& q) {
  return p.a == q.a && p.b == q.b && p.c == q.c;
}

bool line_before(const LineSplit& p, const LineSplit& q) {
  return std::tie(p.a, p.b, p.c) < std::tie(q.a, q.b, q.c);
}

// The lecture's build: (1) stop when H is large or B holds few bodies; (2)
// split B by the cheapest line through a body's edge; (3) give each part the
// bodies that reach into it and build it at H + 1.
class Builder {
 public:
  Builder(const Scene& scene, const BspBuildOptions& options, std::vector<BspTree::Node>& nodes,
          std::vector<std::int32_t>& refs, std::vector<Vec2>& points,
          std::vector<std::size_t>& offsets)
      : scene_(scene),
        options_(options),
        nodes_(nodes),
        refs_(refs),
        points_(points),
        offsets_(offsets) {
    const std::size_t count = scene.objects.size();
    boxes_.reserve(count);
    flat_.reserve(count);
    line_offsets_.reserve(count + 1);
    line_offsets_.push_back(0);
    for (const SceneObject& o : scene.objects) {
      boxes_.push_back(scenetree::bounds(o.shape));
      flat_.push_back(has_no_area(o.shape));
      append_candidate_lines(o.shape, lines_);
      line_offsets_.push_back(lines_.size());
    }
  }

  bool reaches_into(int object, std::span<const Vec2> region, const Rect& box) const {
    const Rect& b = boxes_[object];
    // Cheap box reject before the exact shape test.
    if (b.max.x < box.min.x || b.min.x > box.max.x || b.max.y < box.min.y || b.min.y > box.max.y)
      return false;
    return overlaps_region(scene_.objects[object].shape, region);
  }

  int build(const std::vector<Vec2>& region, std::vector<std::int32_t> objects, int depth) {
    const int index = static_cast<int>(nodes_.size());
    if (index >= options_.max_nodes)
      throw InputError("", "",
                       "the BSP tree would have more than " + std::to_string(options_.max_nodes) +
                           " nodes: lower max_depth or raise max_objects");
    nodes_.push_back({});
    points_.insert(points_.end(), region.begin(), region.end());
    offsets_.push_back(points_.size());

    const int count = static_cast<int>(objects.size());
    const bool may_split = depth < options_.max_depth && count > options_.max_objects;
    if (may_split) {
      if (std::optional<Split> split = choose_split(region, objects)) {
        objects = {};  // B keeps no references of its own
        nodes_[index].line = split->line;
        const int back = build(split->back_region, std::move(split->back), depth + 1);
        const int front = build(split->front_region, std::move(split->front), depth + 1);
        nodes_[index].back = back;
        nodes_[index].front = front;
        return index;
      }
    }
    nodes_[index].first = static_cast<std::int32_t>(refs_.size());
    nodes_[index].count = count;
    refs_.insert(refs_.end(), objects.begin(), objects.end());
    return index;
  }

 private:
  struct Split {
    LineSplit line;
    std::vector<Vec2> back_region;
    std::vector<Vec2> front_region;
    std::vector<std::int32_t> back;
    std::vector<std::int32_t> front;
  };

  SideRange side_range(int object, const LineSplit& line, double normal_length) const {
    const Shape& shape = scene_.objects[object].shape;
    if (const Rect* r = std::get_if<Rect>(&shape)) {
      const double x_lo = line.a >= 0 ? r->min.x : r->max.x;
      const double x_hi = line.a >= 0 ? r->max.x : r->min.x;
      const double y_lo = line.b >= 0 ? r->min.y : r->max.y;
      const double y_hi = line.b >= 0 ? r->max.y : r->min.y;
      return {line.side({x_lo, y_lo}), line.side({x_hi, y_hi})};
    }
    if (const Circle* c = std::get_if<Circle>(&shape)) {
      const double centre = line.side(c->center);
      return {centre - c->radius * normal_length, centre + c->radius * normal_length};
    }
    const auto over = [&](std::span<const Vec2> pts) {
      SideRange range{std::numeric_limits<double>::infinity(),
                      -std::numeric_limits<double>::infinity()};
      for (Vec2 p : pts) {
        const double s = line.side(p);
        range.lo = std::min(range.lo, s);
        range.hi = std::max(range.hi, s);
      }
      return range;
    };
    if (const Polygon* p = std::get_if<Polygon>(&shape)) return over(p->points);
    const Segment& s = std::get<Segment>(shape);
    const Vec2 ends[] = {s.a, s.b};
    return over(ends);
  }

  // The lines through the edges of the node's bodies that cross its region,
  // at most max_candidates of them: all when there are few, else an evenly
  // spread, reproducible walk over the list (every s-th line, s coprime to
  // its length and near its golden section) that keeps the lines crossing
  // the region until it has enough. Repeats are weighed once.
  std::vector<LineSplit> candidates(std::span<const Vec2> region,
                                    const std::vector<std::int32_t>& objects) {
    line_starts_.clear();
    std::size_t total = 0;
    for (std::int32_t o : objects) {
      line_starts_.push_back(total);
      total += line_offsets_[o + 1] - line_offsets_[o];
    }
    const auto line_at = [&](std::size_t k) {
      const auto body = std::upper_bound(line_starts_.begin(), line_starts_.end(), k) - 1;
      const std::size_t first = line_offsets_[objects[body - line_starts_.begin()]];
      return lines_[first + (k - *body)];
    };
    const std::size_t wanted = static_cast<std::size_t>(std::max(1, options_.max_candidates));
    std::size_t stride = 1;
    if (total > wanted) {
      constexpr double kGoldenSection = 0.6180339887498949;
      stride = static_cast<std::size_t>(std::llround(static_cast<double>(total) * kGoldenSection));
      while (std::gcd(stride, total) != 1) ++stride;
    }
    std::vector<std::pair<LineSplit, int>> sample;
    for (std::size_t k = 0; k < total && sample.size() < wanted; ++k) {
      const LineSplit line = line_at((k * stride) % total);
      if (line_crosses_region(region, line)) sample.push_back({line, static_cast<int>(k)});
    }
    // Repeats (bodies sharing an edge line) are weighed once, at their first place.
    std::sort(sample.begin(), sample.end(), [](const auto& p, const auto& q) {
      if (!same_line(p.first, q.first)) return line_before(p.first, q.first);
      return p.second < q.second;
    });
    sample.erase(
        std::unique(sample.begin(), sample.end(),
                    [](const auto& p, const auto& q) { return same_line(p.first, q.first); }),
        sample.end());
    std::sort(sample.begin(), sample.end(),
              [](const auto& p, const auto& q) { return p.second < q.second; });
    std::vector<LineSplit> out;
    out.reserve(sample.size());
    for (const auto& c : sample) out.push_back(c.first);
    return out;
  }

  // cost = cut_weight * (bodies cut) + balance_weight * |back - front|,
  // counted against the line (a body that the line cuts outside the region
  // counts as cut: cheap, and only a heuristic). A body is behind the line
  // when it reaches into the open back half-plane (a shape without area: the
  // closed one), in front likewise.
  Candidate weigh(const LineSplit& line, int order) const {
    const double normal_length = std::hypot(line.a, line.b);
    int back = 0;
    int front = 0;
    int cut = 0;
    for (const Body& body : bodies_) {
      SideRange range;
      if (body.rect) {
        const Rect& r = body.box;
        range = {line.side({line.a >= 0 ? r.min.x : r.max.x, line.b >= 0 ? r.min.y : r.max.y}),
                 line.side({line.a >= 0 ? r.max.x : r.min.x, line.b >= 0 ? r.max.y : r.min.y})};
      } else {
        range = side_range(body.object, line, normal_length);
      }
      const bool behind = body.flat ? range.lo <= 0 : range.lo < 0;
      const bool ahead = body.flat ? range.hi >= 0 : range.hi > 0;
      back += behind;
      front += ahead;
      cut += behind && ahead;
    }
    const int n = static_cast<int>(bodies_.size());
    Candidate c;
    c.line = line;
    c.order = order;
    c.cost = options_.cut_weight * cut + options_.balance_weight * std::abs(back - front);
    c.separates = back < n || front < n;
    return c;
  }

  std::optional<Split> choose_split(const std::vector<Vec2>& region,
                                    const std::vector<std::int32_t>& objects) {
    const std::vector<LineSplit> lines = candidates(region, objects);
    // The node's bodies packed for weighing: a rectangle is its box.
    bodies_.clear();
    for (std::int32_t o : objects)
      bodies_.push_back({boxes_[o], o, std::holds_alternative<Rect>(scene_.objects[o].shape),
                         static_cast<bool>(flat_[o])});
    std::vector<Candidate> weighed;
    weighed.reserve(lines.size());
    for (std::size_t k = 0; k < lines.size(); ++k)
      weighed.push_back(weigh(lines[k], static_cast<int>(k)));
    // Lowest cost first, ties by the sample's order. A line that separates
    // by the line alone surely separates by the regions; the others might
    // still (a body cut outside the region), so they are tried last.
    std::sort(weighed.begin(), weighed.end(), [](const Candidate& p, const Candidate& q) {
      return std::make_tuple(!p.separates, p.cost, p.order) <
             std::make_tuple(!q.separates, q.cost, q.order);
    });
    for (const Candidate& c : weighed) {
      Split split{
          c.line, clip_region(region, c.line, false), clip_region(region, c.line, true), {}, {}};
      const Rect back_box = region_bounds(split.back_region);
      const Rect front_box = region_bounds(split.front_region);
      for (std::int32_t o : objects) {
        if (reaches_into(o, split.back_region, back_box)) split.back.push_back(o);
        if (reaches_into(o, split.front_region, front_box)) split.front.push_back(o);
      }
      // Both children keeping every body would separate nothing.
      if (split.back.size() < objects.size() || split.front.size() < objects.size()) return split;
    }
    return std::nullopt;
  }

  const Scene& scene_;
  const BspBuildOptions& options_;
  std::vector<BspTree::Node>& nodes_;
  std::vector<std::int32_t>& refs_;
  std::vector<Vec2>& points_;
  std::vector<std::size_t>& offsets_;
  std::vector<Rect> boxes_;
  std::vector<bool> flat_;        // no area: lies in every closed cell it touches
  std::vector<LineSplit> lines_;  // every body's candidate lines, body after body
  std::vector<std::size_t> line_offsets_;
  struct Body {
    Rect box;
    std::int32_t object = 0;
    bool rect = false;
    bool flat = false;
  };
  std::vector<Body> bodies_;              // scratch: the node's bodies, for weigh()
  std::vector<std::size_t> line_starts_;  // scratch: where each body's lines start
};

}  // namespace

// ---------------------------------------------------------------------------
// Regions

std::vector<Vec2> rect_region(const Rect& rect) {
  std::vector<Vec2> region{rect.min, {rect.max.x, rect.min.y}, rect.max, {rect.min.x, rect.max.y}};
  drop_repeated_points(region);
  return region;
}

std::vector<Vec2> clip_region(std::span<const Vec2> region, const LineSplit& line, bool front) {
  std::vector<Vec2> out;
  const std::size_t n = region.size();
  if (n == 0) return out;
  // Sides once per point, so that a point on the line goes to both children.
  std::vector<double> sides(n);
  for (std::size_t i = 0; i < n; ++i) sides[i] = snapped_side(line, region[i]);
  const auto kept = [front](double s) { return front ? s >= 0 : s <= 0; };
  out.reserve(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (kept(sides[i])) out.push_back(region[i]);
    if (n > 1 && opposite_signs(sides[i], sides[j])) {
      out.push_back(sides[i] < 0 ? crossing_point(region[i], region[j], sides[i], sides[j], line)
                                 : crossing_point(region[j], region[i], sides[j], sides[i], line));
    }
  }
  drop_repeated_points(out);
  return out;
}

bool line_crosses_region(std::span<const Vec2> region, const LineSplit& line) {
  bool behind = false;
  bool ahead = false;
  for (Vec2 p : region) {
    const double s = snapped_side(line, p);
    behind |= s < 0;
    ahead |= s > 0;
  }
  return behind && ahead;
}

Rect region_bounds(std::span<const Vec2> region) {
  if (region.empty()) return Rect{};
  Rect box{region.front(), region.front()};
  for (Vec2 p : region) box = box.united({p, p});
  return box;
}

bool region_contains(std::span<const Vec2> region, Vec2 p) {
  if (region.empty()) return false;
  if (!has_interior(region)) {
    const auto [lo, hi] = flat_extent(region);
    return segments_touch(p, p, lo, hi);
  }
  const std::size_t n = region.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++)
    if (orientation(region[j], region[i], p) < 0) return false;
  return true;
}

bool overlaps_region(const Shape& shape, std::span<const Vec2> region) {
  if (has_no_area(shape)) {
    // Shapes without area lie in every closed region they touch.
    return std::visit(
        Overloaded{
            [&](const Rect& r) { return segment_touches_region(region, r.min, r.max); },
            [&](const Circle& c) { return region_contains(region, c.center); },
            [&](const Polygon& p) {
              const std::size_t n = p.points.size();
              for (std::size_t i = 0, j = n - 1; i < n; j = i++)
                if (segment_touches_region(region, p.points[j], p.points[i])) return true;
              return false;
            },
            [&](const Segment& s) { return segment_touches_region(region, s.a, s.b); },
        },
        shape);
  }
  if (!has_interior(region)) return false;  // no interior to overlap
  const std::size_t n = region.size();
  return std::visit(
      Overloaded{
          [&](const Rect& r) {
            // Two convex sets: their interiors are disjoint iff an axis of
            // either separates them, touching allowed.
            const Rect box = region_bounds(region);
            if (r.max.x <= box.min.x || r.min.x >= box.max.x || r.max.y <= box.min.y ||
                r.min.y >= box.max.y)
              return false;
            const Vec2 corners[] = {r.min, {r.max.x, r.min.y}, r.max, {r.min.x, r.max.y}};
            for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
              const bool outside = std::all_of(std::begin(corners), std::end(corners), [&](Vec2 c) {
                return orientation(region[j], region[i], c) <= 0;
              });
              if (outside && region[i] != region[j]) return false;
            }
            return true;
          },
          [&](const Circle& c) {
            // The open disc meets the open region iff the centre is nearer
            // than the radius to the closed region.
            if (region_contains(region, c.center)) return true;
            const double r2 = c.radius * c.radius;
            for (std::size_t i = 0, j = n - 1; i < n; j = i++)
              if (squared_distance_to_segment(c.center, region[j], region[i]) < r2) return true;
            return false;
          },
          [&](const Polygon& p) {
            // Either an edge passes through the open region, or the region
            // lies wholly inside the polygon (then so does its vertex mean).
            const std::size_t m = p.points.size();
            for (std::size_t i = 0, j = m - 1; i < m; j = i++)
              if (segment_enters_interior(region, p.points[j], p.points[i])) return true;
            Vec2 mean;
            for (Vec2 v : region) mean = mean + v;
            mean = mean * (1.0 / static_cast<double>(n));
            return contains(shape, mean);
          },
          [&](const Segment&) { return false; },
      },
      shape);
}

void append_candidate_lines(const Shape& shape, std::vector<LineSplit>& out) {
  const auto add = [&](std::optional<LineSplit> line) {
    if (line) out.push_back(*line);
  };
  std::visit(Overloaded{
                 [&](const Rect& r) {
                   out.push_back({1, 0, r.min.x});
                   out.push_back({0, 1, r.min.y});
                   out.push_back({1, 0, r.max.x});
                   out.push_back({0, 1, r.max.y});
                 },
                 [&](const Circle& c) {
                   out.push_back({1, 0, c.center.x - c.radius});
                   out.push_back({0, 1, c.center.y - c.radius});
                   out.push_back({1, 0, c.center.x + c.radius});
                   out.push_back({0, 1, c.center.y + c.radius});
                 },
                 [&](const Polygon& p) {
                   const std::size_t n = p.points.size();
                   for (std::size_t i = 0, j = n - 1; i < n; j = i++)
                     add(line_through(p.points[j], p.points[i]));
                 },
                 [&](const Segment& s) { add(line_through(s.a, s.b)); },
             },
             shape);
}

// ---------------------------------------------------------------------------
// The tree

void BspTree::set_bounds(const Rect& bounds) {
  bounds_ = bounds;
  constexpr double kRelativeWidth = 1e-12;
  const double scale = 1 + std::max({std::abs(bounds.min.x), std::abs(bounds.min.y),
                                     std::abs(bounds.max.x), std::abs(bounds.max.y)});
  const Vec2 pad{kRelativeWidth * scale, kRelativeWidth * scale};
  grazing_bounds_ = {bounds.min - pad, bounds.max + pad};
}

BspTree BspTree::build(const Scene& scene, const BspBuildOptions& options) {
  BspTree tree;
  tree.set_bounds(scene.bounds);
  Builder builder(scene, options, tree.nodes_, tree.object_refs_, tree.region_points_,
                  tree.region_offsets_);
  const std::vector<Vec2> root = rect_region(scene.bounds);
  std::vector<std::int32_t> objects;
  objects.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (builder.reaches_into(static_cast<int>(i), root, scene.bounds))
      objects.push_back(static_cast<std::int32_t>(i));
  builder.build(root, std::move(objects), 0);
  return tree;
}

BspTree BspTree::from_model(const TreeModel& model, const Scene& scene,
                            const std::vector<bool>& leaf_objects_given) {
  if (model.nodes.empty()) throw InputError("", "/root", "the tree has no nodes");
  if (!(model.bounds.min.x <= model.bounds.max.x && model.bounds.min.y <= model.bounds.max.y))
    throw InputError("", "/bounds", "the bounds must have min <= max on both axes");
  const std::size_t count = model.nodes.size();
  BspTree tree;
  tree.set_bounds(model.bounds);
  tree.nodes_.resize(count);
  // Regions follow from the bounds and the lines; the model's own are not trusted.
  std::vector<std::vector<Vec2>> regions(count);
  std::vector<int> parent(count, -1);
  regions[0] = rect_region(model.bounds);
  for (std::size_t i = 0; i < count; ++i) {
    const TreeNode& m = model.nodes[i];
    Node& n = tree.nodes_[i];
    const std::string where = "node " + std::to_string(i);
    if (i > 0 && parent[i] < 0) throw InputError("", where, "the node is no node's child");
    tree.region_points_.insert(tree.region_points_.end(), regions[i].begin(), regions[i].end());
    tree.region_offsets_.push_back(tree.region_points_.size());
    if (m.is_leaf()) {
      n.first = static_cast<std::int32_t>(tree.object_refs_.size());
      const bool given = i < leaf_objects_given.size() ? leaf_objects_given[i] : true;
      if (given) {
        append_leaf_objects(m, model.bounds, scene, true, where, tree.object_refs_);
      } else {
        for (std::size_t o = 0; o < scene.objects.size(); ++o)
          if (overlaps_region(scene.objects[o].shape, regions[i]))
            tree.object_refs_.push_back(static_cast<std::int32_t>(o));
      }
      n.count = static_cast<std::int32_t>(tree.object_refs_.size()) - n.first;
      continue;
    }
    if (!m.line || m.children.size() != 2)
      throw InputError("", where, "a BSP inner node needs a line and two children");
    const LineSplit line = *m.line;
    if (!std::isfinite(line.a) || !std::isfinite(line.b) || !std::isfinite(line.c))
      throw InputError("", where, "the line's coefficients must be finite");
    if (line.a == 0 && line.b == 0)
      throw InputError("", where, "the line a*x + b*y = c needs a or b other than 0");
    if (!line_crosses_region(regions[i], line))
      throw InputError("", where,
                       "the line " + format_number(line.a) + "*x + " + format_number(line.b) +
                           "*y = " + format_number(line.c) +
                           " does not cross the node's cell: one side would be empty");
    for (int c : m.children) {
      if (c <= static_cast<int>(i) || c >= static_cast<int>(count))
        throw InputError("", where, "children must follow their parent in preorder");
      if (parent[c] >= 0)
        throw InputError("", where,
                         "node " + std::to_string(c) + " is already a child of node " +
                             std::to_string(parent[c]));
      parent[c] = static_cast<int>(i);
    }
    if (m.children[0] == m.children[1])
      throw InputError("", where, "the back and the front child must be different nodes");
    n.line = line;
    n.back = m.children[0];
    n.front = m.children[1];
    regions[n.back] = clip_region(regions[i], line, false);
    regions[n.front] = clip_region(regions[i], line, true);
    regions[i] = {};
  }
  return tree;
}

TreeModel BspTree::to_model(const Scene& scene) const {
  TreeModel model;
  model.structure = StructureKind::bsp;
  model.bounds = bounds_;
  model.nodes.resize(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    TreeNode& m = model.nodes[i];
    m.id = static_cast<int>(i);
    const std::span<const Vec2> r = region(static_cast<int>(i));
    m.region.assign(r.begin(), r.end());
    m.cell = region_bounds(r);
    if (n.is_leaf()) {
      m.objects.assign(object_refs_.begin() + n.first, object_refs_.begin() + n.first + n.count);
      continue;
    }
    m.line = n.line;
    m.children = {n.back, n.front};
    for (int c : m.children) {
      model.nodes[c].parent = static_cast<int>(i);
      model.nodes[c].depth = m.depth + 1;  // parents precede children in preorder
    }
  }
  assign_labels(model, scene);
  return model;
}

PointQueryResult BspTree::locate(const Scene& scene, Vec2 p) const {
  PointQueryResult result;
  if (!bounds_.contains(p)) return result;
  // The closed region of a node is the bounds cut by the closed half-planes
  // on the way down: a point on a line lies in both children.
  std::vector<int> pending{0};
  std::vector<bool> listed(scene.objects.size(), false);
  while (!pending.empty()) {
    const int index = pending.back();
    pending.pop_back();
    ++result.nodes_visited;
    const Node& n = nodes_[index];
    if (!n.is_leaf()) {
      // On the line up to rounding (a corner that a cut made, say): both.
      const double side = n.line.side(p);
      const bool on = bsp_detail::on_line(n.line, p);
      if (side >= 0 || on) pending.push_back(n.front);
      if (side <= 0 || on) pending.push_back(n.back);  // on top: the back leaves come first
      continue;
    }
    result.leaves.push_back(index);
    for (std::int32_t k = 0; k < n.count; ++k) {
      const int o = object_refs_[n.first + k];
      if (listed[o]) continue;
      ++result.object_tests;
      if (contains(scene.objects[o].shape, p)) {
        listed[o] = true;
        result.objects.push_back(o);
      }
    }
  }
  std::sort(result.objects.begin(), result.objects.end());
  return result;
}

}  // namespace scenetree
