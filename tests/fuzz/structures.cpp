// Every structure built over a fuzzed scene (scenetree/scene@1), with build
// options drawn from the input's bytes: the exact mode finds the brute-force
// closest hit for the scene's rays and rays between its bodies, with the
// mailbox on and off; the lecture mode and the trace run without a fault.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <scenetree/io/json_io.hpp>
#include <scenetree/structures/bsp.hpp>
#include <scenetree/structures/registry.hpp>

#include "fuzz_support.hpp"

using namespace scenetree;

namespace {

constexpr std::size_t kMaxObjects = 24;
constexpr std::size_t kMaxRays = 32;
// Beyond this the comparison with brute force is one of rounding, not of
// the structures (a tie between two bodies broken either way): such scenes
// are only built and traversed.
constexpr double kComparedCoordinates = 1e6;

std::uint64_t hash(const std::uint8_t* data, std::size_t size) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 1099511628211ull;
  return h;
}

int take(std::uint64_t& bits, int count) {
  const int v = static_cast<int>(bits % static_cast<std::uint64_t>(count));
  bits /= static_cast<std::uint64_t>(count);
  return v;
}

StructureOptions options_from(std::uint64_t bits) {
  StructureOptions o;
  o.max_depth = take(bits, 9);
  o.max_objects = take(bits, 4);
  o.split = static_cast<KdSplitRule>(take(bits, 3));
  o.method = static_cast<BvhBuildMethod>(take(bits, 3));
  o.bvh_volume = static_cast<VolumeTreeKind>(take(bits, 4));
  o.nx = take(bits, 6);
  o.ny = o.nx == 0 ? 0 : 1 + take(bits, 6);
  o.candidates = 1 + take(bits, 16);
  o.leaf_edges = 2 + take(bits, 4);
  return o;
}

std::vector<Ray> rays_of(const Scene& scene) {
  std::vector<Ray> rays(scene.rays.begin(),
                        scene.rays.begin() + std::min(scene.rays.size(), kMaxRays));
  std::vector<Vec2> points{
      scene.bounds.min, scene.bounds.max, {scene.bounds.min.x, scene.bounds.max.y}};
  for (const SceneObject& o : scene.objects) points.push_back(bounds(o.shape).center());
  for (std::size_t i = 0; i < points.size() && rays.size() < kMaxRays; ++i) {
    const Vec2 from = points[i];
    const Vec2 to = points[(i * 7 + 3) % points.size()];
    const Vec2 d = to - from;
    if (d.x != 0 || d.y != 0) rays.push_back({from, d});
  }
  return rays;
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double ee = dot(e, e);
  const double t = ee > 0 ? std::clamp(dot(p - a, e) / ee, 0.0, 1.0) : 0.0;
  return length(p - (a + e * t));
}

// How far p lies from the filled shape (0 inside or on it).
double distance_to(const Shape& shape, Vec2 p) {
  if (contains(shape, p)) return 0;
  if (const auto* c = std::get_if<Circle>(&shape))
    return std::max(0.0, length(p - c->center) - c->radius);
  std::vector<Vec2> ring;
  if (const auto* r = std::get_if<Rect>(&shape)) ring = rect_region(*r);
  if (const auto* poly = std::get_if<Polygon>(&shape)) ring = poly->points;
  if (const auto* g = std::get_if<Segment>(&shape)) ring = {g->a, g->b};
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
    best = std::min(best, distance_to_segment(p, ring[j], ring[i]));
  return best;
}

bool moderate(const Scene& scene) {
  const auto small = [](Vec2 p) {
    return std::fabs(p.x) <= kComparedCoordinates && std::fabs(p.y) <= kComparedCoordinates;
  };
  for (const SceneObject& o : scene.objects) {
    const Rect b = bounds(o.shape);
    if (!small(b.min) || !small(b.max)) return false;
  }
  return small(scene.bounds.min) && small(scene.bounds.max);
}

std::string describe(const Ray& ray) {
  return "origin (" + io::format_number(ray.origin.x) + ", " + io::format_number(ray.origin.y) +
         ") direction (" + io::format_number(ray.direction.x) + ", " +
         io::format_number(ray.direction.y) + ")";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::run(
      [&] {
        return io::scene_from_json(io::parse_json(fuzz::as_text(data, size), "s.json"), "s.json");
      },
      [&](const Scene& scene) {
        if (scene.objects.size() > kMaxObjects) return;
        const StructureOptions options = options_from(hash(data, size));
        const std::vector<Ray> rays = rays_of(scene);
        const bool compare = moderate(scene);
        for (const StructureKind kind : structure_kinds()) {
          std::optional<Structure> built;
          if (fuzz::refused([&] { built.emplace(build_structure(kind, scene, options)); }))
            continue;
          const std::string name = to_string(kind);
          for (const Ray& ray : rays) {
            const BruteForceHit truth = brute_force_closest_hit(scene, ray);
            // The reference itself must be right for the comparison to mean
            // anything (rays along an edge, up to rounding).
            const bool reliable = truth.object < 0 ||
                                  distance_to(scene.objects[truth.object].shape, ray.at(truth.t)) <=
                                      1e-9 * std::max({1.0, std::fabs(ray.at(truth.t).x),
                                                       std::fabs(ray.at(truth.t).y)});
            // A structure covers the scene's bounds (the lecture's space): a
            // body reaching past them is hit out there by brute force only.
            const Vec2 margin{1e-9 * std::max(1.0, scene.bounds.width()),
                              1e-9 * std::max(1.0, scene.bounds.height())};
            const bool inside = truth.object < 0 ||
                                Rect{scene.bounds.min - margin, scene.bounds.max + margin}.contains(
                                    ray.at(truth.t));
            for (const bool mailbox : {false, true}) {
              const TraversalResult r =
                  built->traverse(scene, ray, {.mode = TraversalMode::exact, .mailbox = mailbox});
              built->traverse(scene, ray, {.mode = TraversalMode::lecture, .mailbox = mailbox});
              if (!compare || !reliable || !inside) continue;
              const std::string where =
                  name + (mailbox ? " (mailbox)" : "") + ", ray " + describe(ray);
              fuzz::expect(r.hit.hit() == (truth.object >= 0),
                           where + ": exact mode " + (r.hit.hit() ? "hits" : "misses") +
                               ", brute force " + (truth.object >= 0 ? "hits" : "misses"));
              if (truth.object >= 0)
                fuzz::expect(std::fabs(r.hit.t - truth.t) <= 1e-9 * std::max(1.0, truth.t),
                             where + ": exact mode's t " + io::format_number(r.hit.t) +
                                 ", brute force's " + io::format_number(truth.t));
            }
          }
          if (!rays.empty())
            (void)built->trace(scene, rays.front(), {.mode = TraversalMode::lecture});
        }
      });
}
