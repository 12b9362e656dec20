#include <scenetree/grade/variants.hpp>
#include <scenetree/grade/volumes_grade.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include <scenetree/core/error.hpp>
#include <scenetree/core/point_query.hpp>
#include <scenetree/core/tree_model.hpp>

namespace scenetree::grade {
namespace {

// Random numbers from the engine's raw 32-bit output only, so that a seed
// gives the same variants with every standard library.
class Dice {
 public:
  Dice(std::uint32_t seed, int index) {
    std::seed_seq sequence{seed, static_cast<std::uint32_t>(index)};
    engine_.seed(sequence);
  }
  /// Uniform in [0, 1).
  double unit() { return static_cast<double>(engine_()) / 4294967296.0; }
  double between(double lo, double hi) { return lo + (hi - lo) * unit(); }
  bool coin() { return (engine_() & 1u) != 0; }

 private:
  std::mt19937 engine_;
};

// Coordinates a student can read off the figure and compute with.
double snap(double value, double step) {
  return std::round(value / step) * step;
}

bool inside(const Rect& outer, const Rect& inner, double margin) {
  return inner.min.x >= outer.min.x + margin && inner.min.y >= outer.min.y + margin &&
         inner.max.x <= outer.max.x - margin && inner.max.y <= outer.max.y - margin;
}

bool overlaps(const Rect& a, const Rect& b, double gap) {
  return a.min.x < b.max.x + gap && b.min.x < a.max.x + gap && a.min.y < b.max.y + gap &&
         b.min.y < a.max.y + gap;
}

// A shape of the same kind and a similar size as `shape`, somewhere in `room`.
Shape similar_shape(const Shape& shape, const Rect& room, Dice& dice) {
  const double w = room.width(), h = room.height();
  if (const auto* r = std::get_if<Rect>(&shape)) {
    const double rw = std::max(0.5, snap(r->width() * dice.between(0.75, 1.25), 0.5));
    const double rh = std::max(0.5, snap(r->height() * dice.between(0.75, 1.25), 0.5));
    const double x = snap(room.min.x + dice.unit() * std::max(0.0, w - rw), 0.5);
    const double y = snap(room.min.y + dice.unit() * std::max(0.0, h - rh), 0.5);
    return Rect{{x, y}, {x + rw, y + rh}};
  }
  if (const auto* c = std::get_if<Circle>(&shape)) {
    const double radius = std::max(0.5, snap(c->radius * dice.between(0.75, 1.25), 0.1));
    const double x = snap(dice.between(room.min.x + radius, room.max.x - radius), 0.5);
    const double y = snap(dice.between(room.min.y + radius, room.max.y - radius), 0.5);
    return Circle{{x, y}, radius};
  }
  if (const auto* s = std::get_if<Segment>(&shape)) {
    const Vec2 d = s->b - s->a;
    const double length = std::hypot(d.x, d.y) * dice.between(0.75, 1.25);
    const double angle = std::atan2(d.y, d.x) + dice.between(-0.6, 0.6);
    const Vec2 half{std::cos(angle) * length / 2, std::sin(angle) * length / 2};
    const double mx = std::abs(half.x), my = std::abs(half.y);
    const Vec2 mid{dice.between(room.min.x + mx, room.max.x - mx),
                   dice.between(room.min.y + my, room.max.y - my)};
    return Segment{{snap(mid.x - half.x, 0.1), snap(mid.y - half.y, 0.1)},
                   {snap(mid.x + half.x, 0.1), snap(mid.y + half.y, 0.1)}};
  }
  // A polygon: scaled about its box's centre, perhaps mirrored, moved.
  const auto& p = std::get<Polygon>(shape);
  const Rect box = bounds(shape);
  const double f = dice.between(0.8, 1.2);
  const bool flip_x = dice.coin(), flip_y = dice.coin();
  const double bw = box.width() * f, bh = box.height() * f;
  const Vec2 centre{snap(dice.between(room.min.x + bw / 2, room.max.x - bw / 2), 0.5),
                    snap(dice.between(room.min.y + bh / 2, room.max.y - bh / 2), 0.5)};
  Polygon out;
  for (const Vec2& v : p.points) {
    Vec2 q = (v - box.center()) * f;
    if (flip_x) q.x = -q.x;
    if (flip_y) q.y = -q.y;
    out.points.push_back({snap(centre.x + q.x, 0.1), snap(centre.y + q.y, 0.1)});
  }
  return out;
}

// A ray of the same kind: the origin near the original's, inside the scene's
// bounds when the original's is, outside when not, in no body's box; the
// direction in the same quadrant with the same main axis.
// How far a point lies inside the rectangle (negative: outside).
double depth_inside(const Rect& r, Vec2 p) {
  return std::min({p.x - r.min.x, r.max.x - p.x, p.y - r.min.y, r.max.y - p.y});
}

Ray similar_ray(const Ray& ray, const Scene& scene, Dice& dice) {
  // An origin inside stays as far from the border as the original's (up to
  // 0.5), so that it never lands on the border; one outside stays outside.
  const double original_depth = depth_inside(scene.bounds, ray.origin);
  const bool was_inside = original_depth >= 0;
  const double keep = std::min(0.5, std::abs(original_depth));
  Ray out = ray;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const Vec2 origin{snap(ray.origin.x + dice.between(-1.5, 1.5), 0.5),
                      snap(ray.origin.y + dice.between(-1.5, 1.5), 0.5)};
    const double depth = depth_inside(scene.bounds, origin);
    if (was_inside ? depth < keep || depth <= 0 : depth > -keep || depth >= 0) continue;
    bool in_body = false;
    for (const SceneObject& o : scene.objects)
      in_body = in_body || bounds(o.shape).contains(origin);
    if (in_body) continue;
    out.origin = origin;
    break;
  }
  const Vec2 d = ray.direction;
  const bool x_major = std::abs(d.x) >= std::abs(d.y);
  const double major = x_major ? d.x : d.y, minor = x_major ? d.y : d.x;
  const double slope = major == 0 ? 0 : std::abs(minor / major);
  double new_slope = 0;
  if (slope > 0)
    new_slope =
        std::clamp(snap(slope + dice.between(-0.3, 0.3), 0.05), 0.05, slope >= 1 ? 1.0 : 0.95);
  const double sign_minor = minor < 0 ? -1 : 1;
  const double length = std::abs(major);
  const double new_major = std::copysign(length, major);
  const double new_minor = sign_minor * new_slope * length;
  out.direction = x_major ? Vec2{new_major, new_minor} : Vec2{new_minor, new_major};
  return out;
}

// A scene like `scene`: the same bounds, bodies (ids, kinds, similar sizes,
// apart from each other) and its exercise ray only. Empty when the bodies
// did not fit.
std::optional<Scene> similar_scene(const Scene& scene, int ray, Dice& dice) {
  Scene out;
  out.bounds = scene.bounds;
  out.bounds_given = true;
  // Keep bodies off the border and apart, so that cells and cuts stay readable.
  const double margin = std::min(scene.bounds.width(), scene.bounds.height()) * 0.03;
  const Rect room{{scene.bounds.min.x + margin, scene.bounds.min.y + margin},
                  {scene.bounds.max.x - margin, scene.bounds.max.y - margin}};
  std::vector<Rect> boxes;
  for (const SceneObject& object : scene.objects) {
    bool placed = false;
    for (int attempt = 0; attempt < 60 && !placed; ++attempt) {
      const Shape shape = similar_shape(object.shape, room, dice);
      const Rect box = bounds(shape);
      if (!inside(scene.bounds, box, margin * 0.5)) continue;
      bool apart = true;
      for (const Rect& other : boxes) apart = apart && !overlaps(box, other, margin);
      if (!apart) continue;
      boxes.push_back(box);
      out.objects.push_back({object.id, shape});
      placed = true;
    }
    if (!placed) return std::nullopt;
  }
  if (!scene.rays.empty())
    out.rays.push_back(similar_ray(scene.rays.at(static_cast<std::size_t>(ray)), out, dice));
  return out;
}

// A point query's point must stand clear of every cell's (box's) edge and
// every circle's rim, so that "does it hold the point" has a clear answer.
bool point_clear(const TreeModel& tree, const Scene& scene, Vec2 p) {
  constexpr double kClearance = 0.05;
  auto near_edge = [&](const Rect& r) {
    const bool in_x = p.x > r.min.x - kClearance && p.x < r.max.x + kClearance;
    const bool in_y = p.y > r.min.y - kClearance && p.y < r.max.y + kClearance;
    return (in_y &&
            (std::fabs(p.x - r.min.x) < kClearance || std::fabs(p.x - r.max.x) < kClearance)) ||
           (in_x &&
            (std::fabs(p.y - r.min.y) < kClearance || std::fabs(p.y - r.max.y) < kClearance));
  };
  for (const TreeNode& n : tree.nodes)
    if (near_edge(n.cell)) return false;
  // Distance from p to the segment a-b.
  auto off_segment = [&](Vec2 a, Vec2 b) {
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
  };
  for (const SceneObject& o : scene.objects) {
    if (near_edge(bounds(o.shape))) return false;
    if (const Polygon* poly = std::get_if<Polygon>(&o.shape)) {
      const std::size_t n = poly->points.size();
      for (std::size_t i = 0; i < n; ++i)
        if (off_segment(poly->points[i], poly->points[(i + 1) % n]) < kClearance) return false;
    }
    if (const Segment* seg = std::get_if<Segment>(&o.shape))
      if (off_segment(seg->a, seg->b) < kClearance) return false;
    if (const Circle* c = std::get_if<Circle>(&o.shape))
      if (std::fabs(std::hypot(p.x - c->center.x, p.y - c->center.y) - c->radius) < kClearance)
        return false;
  }
  return true;
}

bool within_band(int value, int original, double band) {
  const double lo = std::floor(original * (1 - band)), hi = std::ceil(original * (1 + band));
  return value >= lo && value <= hi;
}

}  // namespace

std::string variant_id(const std::string& original_id, int index) {
  std::string number = std::to_string(index);
  if (number.size() < 2) number.insert(0, 2 - number.size(), '0');
  return original_id + "-v" + number;
}

std::vector<PartCharacter> character_of(const GradingExercise& exercise) {
  std::vector<PartCharacter> out;
  for (const Part& part : exercise.parts) {
    PartCharacter c;
    c.kind = part.kind;
    if (part.reference.trace) {
      const Trace& trace = *part.reference.trace;
      for (const TraceStep& step : trace.steps)
        if (step.action == StepAction::inner && step.kd_case) c.cases.insert(*step.kd_case);
      c.hit = trace.result.hit();
      c.steps = static_cast<int>(trace.steps.size());
      for (const TraceStep& step : trace.steps) c.prunes |= step.action == StepAction::prune;
    }
    if (part.kind.ends_with("-point-query") && part.reference.tree && exercise.exercise.point) {
      // A point query: the point in a body or not, and about as deep a descent.
      const TreePointQuery q =
          locate_point(*part.reference.tree, exercise.exercise.scene, *exercise.exercise.point);
      c.hit = !q.objects.empty();
      c.steps = static_cast<int>(q.nodes_entered.size());
    }
    if (part.reference.tree) {
      const TreeStats stats = compute_stats(
          *part.reference.tree, static_cast<int>(exercise.exercise.scene.objects.size()));
      c.leaves = stats.leaves;
      c.depth = stats.depth;
    }
    out.push_back(c);
  }
  return out;
}

bool keeps_character(const std::vector<PartCharacter>& original,
                     const std::vector<PartCharacter>& variant) {
  if (original.size() != variant.size()) return false;
  for (std::size_t i = 0; i < original.size(); ++i) {
    const PartCharacter& o = original[i];
    const PartCharacter& v = variant[i];
    if (o.kind != v.kind) return false;
    if (!std::includes(v.cases.begin(), v.cases.end(), o.cases.begin(), o.cases.end()))
      return false;
    if (o.hit && !v.hit) return false;
    if (o.prunes && !v.prunes) return false;
    if (!within_band(v.steps, o.steps, kStepBand)) return false;
    if (!within_band(v.leaves, o.leaves, kLeafBand)) return false;
    if (std::abs(v.depth - o.depth) > kDepthBand) return false;
  }
  return true;
}

std::vector<Variant> make_variants(const io::Exercise& original, int count, std::uint32_t seed) {
  if (count < 1 || count > 99)
    throw InputError("", "--count", "must be from 1 to 99, got " + std::to_string(count));
  if (io::is_scenegraph_kind(original.kind))
    throw InputError(original.file.empty() ? original.id : original.file, "/kind",
                     "variants are made of spatial and bounding-volume exercises; " + original.id +
                         " is a scene-graph exercise (" + original.kind + ")");
  if (io::is_volume_kind(original.kind)) {
    // Bounding volumes: volumes_grade.cpp turns and moves the shapes.
    std::vector<Variant> variants;
    for (VolumeVariant& v : volume_variants(original, count, seed)) {
      GradingExercise prepared = prepare(v.exercise);
      variants.push_back({std::move(v.exercise), std::move(prepared), v.attempts});
    }
    return variants;
  }
  const GradingExercise graded = prepare(original);
  const std::vector<PartCharacter> wanted = character_of(graded);
  std::vector<Variant> out;
  for (int index = 1; index <= count; ++index) {
    Dice dice(seed, index);
    bool found = false;
    for (int attempt = 1; attempt <= kMaxVariantAttempts && !found; ++attempt) {
      std::optional<Scene> scene = similar_scene(original.scene, original.ray, dice);
      if (!scene) continue;
      io::Exercise candidate = original;
      candidate.file.clear();
      candidate.id = variant_id(original.id, index);
      candidate.title.en += " (variant " + std::to_string(index) + ")";
      candidate.title.cs += " (varianta " + std::to_string(index) + ")";
      // The task may name the original's scene ("for the quadtree of SD1").
      candidate.task.en += " (Variant " + std::to_string(index) + " of " + original.id +
                           ": use the pictured scene.)";
      candidate.task.cs += " (Varianta " + std::to_string(index) + " úlohy " + original.id +
                           ": použijte zobrazenou scénu.)";
      scene->name = candidate.id;
      candidate.scene = std::move(*scene);
      candidate.scene_file.clear();
      // The original's tree was drawn for its scene; the variant's reference
      // is built by the exercise's rules instead.
      candidate.tree.reset();
      candidate.leaf_objects_given.clear();
      candidate.tree_file.clear();
      candidate.ray = 0;
      if (original.point) {
        // A point near the original's, inside the scene, 0.2 off the half-unit
        // grid that rectangles' corners lie on; point_clear() then rejects it
        // near any cell edge, body edge or circle rim, so that the student
        // never has to argue whether it lies inside.
        const Rect& b = candidate.scene.bounds;
        const Vec2 p{snap(original.point->x + dice.between(-1.5, 1.5), 0.5) + 0.2,
                     snap(original.point->y + dice.between(-1.5, 1.5), 0.5) + 0.2};
        if (!(p.x > b.min.x && p.x < b.max.x && p.y > b.min.y && p.y < b.max.y)) continue;
        candidate.point = p;
      }
      // Judge what will be written: the exercise as read back from its file.
      candidate = io::exercise_from_json(io::exercise_to_json(candidate), "", ".");
      try {
        GradingExercise prepared = prepare(candidate);
        if (!keeps_character(wanted, character_of(prepared))) continue;
        if (candidate.point && prepared.parts.front().reference.tree &&
            !point_clear(*prepared.parts.front().reference.tree, candidate.scene, *candidate.point))
          continue;
        out.push_back({std::move(candidate), std::move(prepared), attempt});
        found = true;
      } catch (const InputError&) {
        continue;  // e.g. a ray that starts inside a body: draw again
      }
    }
    if (!found)
      throw InputError(original.file, "",
                       "no variant " + std::to_string(index) + " of " + original.id +
                           " keeps its character after " + std::to_string(kMaxVariantAttempts) +
                           " scenes");
  }
  return out;
}

}  // namespace scenetree::grade
