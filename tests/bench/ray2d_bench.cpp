// The closest box hit by a 2D ray: scenetree's structures side by side with
// Boost.Geometry's packed R-tree, on 4 distributions of boxes x 4 sizes
// (1e3 .. 1e6) x short and long rays. docs/performance.md has the workload,
// the figures and the commands.
//
//   Build/<structure>/<distribution>/<N>            boxes per second
//   Query/<structure>/<distribution>/<short|long>/<N>  rays per second
//   Paired/bvh/null_vs_hookfree/<distribution>/<N>  the tracer's cost, paired
//
// structure: kdtree (SAH), bvh (BoxBvh, 4-wide, Morton build), quadtree, grid, brute
// (N <= 1e4), boost_path, boost_intersects (Query) and boost (Build); on the
// uniform boxes also bvh_hookfree (the BVH's query written again without
// tracer hooks) and bvh_recording (with BoxBvhRecorder).
//
// Each (distribution, N) is generated from a fixed seed the first time one
// of its benchmarks runs, and kept until a benchmark of another one runs
// (they are registered in that order), so a filter pays only for what it
// selects. Before its first figure, a gate casts every ray of the workload
// through every structure and the peer and compares the closest hit's t
// with brute force's (N <= 1e4; the BVH's above, itself checked against the
// kD-tree, quadtree and grid); the first time, it also checks the edge-case
// set (tests/support/box_edge_cases.hpp). A mismatch stops the program
// (exit code 1) naming the ray.
#include "boost_peer.hpp"  // first: it sets Boost's macros

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <scenetree/core/geometry.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/structures/box_bvh.hpp>
#include <scenetree/structures/grid.hpp>
#include <scenetree/structures/kdtree.hpp>
#include <scenetree/structures/quadtree.hpp>

#include "bench_scene.hpp"
#include "support/box_edge_cases.hpp"

namespace scenetree::bench {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kDomain = 1000;  // box centres and ray origins in [0, 1000]^2
constexpr int kRaysPerKind = 4096;
constexpr int kBruteForceLimit = 10'000;
constexpr int kSizes[] = {1'000, 10'000, 100'000, 1'000'000};
constexpr const char* kDistributions[] = {"uniform", "clustered", "thin", "large"};
constexpr const char* kRayKinds[] = {"short", "long"};
constexpr std::uint32_t kSeed = 20'261'215;

// ---------------------------------------------------------------------------
// The workload.

// The boxes' scale: the mean spacing of N points in the domain, so that a
// box meets about the same number of others at every N.
double unit_of(int n) {
  return kDomain / std::sqrt(static_cast<double>(n));
}

// Short rays end after 3 units, a few box sizes; long ones never.
double t_max_of(int kind, int n) {
  return kind == 0 ? 3 * unit_of(n) : kInfinity;
}

std::vector<Rect> make_boxes(int distribution, int n) {
  std::mt19937 engine(kSeed + static_cast<std::uint32_t>(distribution * 7919 + n));
  const auto u01 = [&] { return uniform(engine, 0, 1); };
  const double u = unit_of(n);
  std::vector<Rect> boxes;
  boxes.reserve(static_cast<std::size_t>(n));
  // Gaussian blobs: 32 centres, spreads 10 to 60 (the normal by Box-Muller
  // from the raw engine, the same with every standard library).
  std::array<Vec2, 32> blob{};
  std::array<double, 32> spread{};
  for (std::size_t b = 0; b < blob.size(); ++b) {
    blob[b] = {uniform(engine, 100, 900), uniform(engine, 100, 900)};
    spread[b] = uniform(engine, 10, 60);
  }
  for (int i = 0; i < n; ++i) {
    Vec2 c{u01() * kDomain, u01() * kDomain};
    double w = 0;
    double h = 0;
    switch (distribution) {
      case 0:  // uniform: sides 0.2 to 1 units
        w = uniform(engine, 0.2, 1) * u;
        h = uniform(engine, 0.2, 1) * u;
        break;
      case 1: {  // clustered: the same boxes around the blobs' centres
        const std::size_t b = engine() % blob.size();
        const double r = std::sqrt(-2 * std::log(1 - u01()));
        const double a = 2 * std::numbers::pi * u01();
        c = {blob[b].x + spread[b] * r * std::cos(a), blob[b].y + spread[b] * r * std::sin(a)};
        w = uniform(engine, 0.2, 1) * u;
        h = uniform(engine, 0.2, 1) * u;
        break;
      }
      case 2: {  // thin: 100:1, 1 to 4 units long, lying or standing
        const double length = uniform(engine, 1, 4) * u;
        w = length;
        h = length / 100;
        if (engine() % 2) std::swap(w, h);
        break;
      }
      default:  // large: sides 1.5 to 4 units, each point under ~7 boxes
        w = uniform(engine, 1.5, 4) * u;
        h = uniform(engine, 1.5, 4) * u;
        break;
    }
    boxes.push_back(Rect{{c.x - w / 2, c.y - h / 2}, {c.x + w / 2, c.y + h / 2}});
  }
  return boxes;
}

// A quarter of the origins inside a box, the rest anywhere in the domain;
// 10 % of the directions along an axis.
std::vector<Ray> make_ray_set(const std::vector<Rect>& boxes, int distribution, int n, int kind) {
  std::mt19937 engine(kSeed + 1 + static_cast<std::uint32_t>(distribution * 7919 + n * 2 + kind));
  std::vector<Ray> rays;
  rays.reserve(kRaysPerKind);
  for (int i = 0; i < kRaysPerKind; ++i) {
    Vec2 origin;
    if (engine() % 4 == 0) {
      const Rect& b = boxes[engine() % boxes.size()];
      origin = {uniform(engine, b.min.x, b.max.x), uniform(engine, b.min.y, b.max.y)};
    } else {
      origin = {uniform(engine, 0, kDomain), uniform(engine, 0, kDomain)};
    }
    Vec2 direction;
    if (uniform(engine, 0, 1) < 0.1) {
      constexpr Vec2 kAxes[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      direction = kAxes[engine() % 4];
    } else {
      const double a = uniform(engine, 0, 2 * std::numbers::pi);
      direction = {std::cos(a), std::sin(a)};
    }
    rays.push_back({origin, direction});
  }
  return rays;
}

Scene scene_of(const std::vector<Rect>& boxes) {
  Scene scene;
  scene.name = "ray2d";
  scene.objects.reserve(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    std::string id = "b";
    id += std::to_string(i);
    scene.objects.push_back({std::move(id), boxes[i]});
  }
  scene.bounds = objects_bounds(scene.objects);
  scene.bounds_given = true;
  return scene;
}

// ---------------------------------------------------------------------------
// The structures' options: as deep as N asks, leaves of a few boxes.

int log4_ceil(int n) {
  return static_cast<int>(std::ceil(std::log(static_cast<double>(n)) / std::log(4.0)));
}
KdBuildOptions kdtree_options(int) {
  return {.max_depth = 40, .max_objects = 3, .split = KdSplitRule::sah, .max_nodes = 200'000'000};
}
QuadBuildOptions quadtree_options(int n) {
  return {.max_depth = log4_ceil(n) + 1, .max_objects = 3, .max_nodes = 200'000'000};
}
GridBuildOptions grid_options() {
  return {};
}
BoxBvhBuildOptions bvh_options() {
  return {};
}

// ---------------------------------------------------------------------------
// The peer.

#ifdef SCENETREE_BENCH_HAS_BOOST
namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BoostPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using BoostBox = bg::model::box<BoostPoint>;
using BoostSegment = bg::model::segment<BoostPoint>;
using BoostValue = std::pair<BoostBox, int>;

// Counts what the tree allocates, for its bytes per box.
std::size_t boost_bytes_live = 0;
std::size_t boost_tree_bytes = 0;  // the last build's
template <class T>
struct CountingAllocator {
  using value_type = T;
  CountingAllocator() = default;
  template <class U>
  CountingAllocator(const CountingAllocator<U>&) {}
  T* allocate(std::size_t count) {
    boost_bytes_live += count * sizeof(T);
    return std::allocator<T>().allocate(count);
  }
  void deallocate(T* p, std::size_t count) {
    boost_bytes_live -= count * sizeof(T);
    std::allocator<T>().deallocate(p, count);
  }
  template <class U>
  bool operator==(const CountingAllocator<U>&) const {
    return true;
  }
};
using BoostTree = bgi::rtree<BoostValue, bgi::rstar<16>, bgi::indexable<BoostValue>,
                             bgi::equal_to<BoostValue>, CountingAllocator<BoostValue>>;

std::unique_ptr<BoostTree> build_boost(const std::vector<Rect>& boxes) {
  std::vector<BoostValue> values;
  values.reserve(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i)
    values.push_back({BoostBox({boxes[i].min.x, boxes[i].min.y}, {boxes[i].max.x, boxes[i].max.y}),
                      static_cast<int>(i)});
  return std::make_unique<BoostTree>(values.begin(), values.end());  // packing
}

// The ray as a segment, clipped to the scene's bounds (from its origin, so
// that distances along it are the ray's t).
std::optional<BoostSegment> boost_segment(const Ray& ray, double t_max, const Rect& bounds) {
  const std::optional<RayInterval> in = clip_ray(ray, bounds);
  if (!in) return std::nullopt;
  const Vec2 end = ray.at(std::min(t_max, in->t_exit));
  return BoostSegment({ray.origin.x, ray.origin.y}, {end.x, end.y});
}
#endif

// ---------------------------------------------------------------------------
// One workload and its structures, cached.

struct Answer {
  int box = -1;
  double t = kInfinity;
  int nodes = 0;
  int tests = 0;
  int exact = 0;  // the BVH's exact tests
};

struct Workload {
  int distribution = 0;
  int n = 0;
  std::vector<Rect> boxes;
  Scene scene;
  std::vector<Ray> rays[2];
  KdTree kdtree;
  QuadTree quadtree;
  std::optional<Grid> grid;
  BoxBvh bvh;
#ifdef SCENETREE_BENCH_HAS_BOOST
  std::unique_ptr<BoostTree> boost;
  std::vector<BoostValue> found;  // boost_intersects' scratch
#endif
};

Answer from_traversal(const TraversalResult& r, double t_max) {
  Answer a;
  if (r.hit.hit() && r.hit.t <= t_max) {
    a.box = r.hit.object;
    a.t = r.hit.t;
  }
  a.nodes = r.stats.inner_visited + r.stats.leaves_visited;
  a.tests = r.stats.object_tests;
  return a;
}

Answer cast_kdtree(const Workload& w, const Ray& ray, double t_max) {
  return from_traversal(w.kdtree.traverse(w.scene, ray), t_max);
}
Answer cast_quadtree(const Workload& w, const Ray& ray, double t_max) {
  return from_traversal(w.quadtree.traverse(w.scene, ray), t_max);
}
Answer cast_grid(const Workload& w, const Ray& ray, double t_max) {
  return from_traversal(w.grid->traverse(w.scene, ray), t_max);
}
Answer cast_bvh(const Workload& w, const Ray& ray, double t_max) {
  BoxQueryStats stats;
  const BoxHit hit = w.bvh.closest_hit(w.boxes, ray, t_max, stats);
  return {hit.box, hit.t, stats.nodes_visited, stats.boxes_tested, stats.exact_tests};
}
Answer cast_bvh_recording(const Workload& w, const Ray& ray, double t_max) {
  BoxBvhRecorder recorder;
  BoxQueryStats stats;
  const BoxHit hit = w.bvh.closest_hit(w.boxes, ray, t_max, stats, recorder);
  benchmark::DoNotOptimize(recorder.steps.data());
  return {hit.box, hit.t, stats.nodes_visited, stats.boxes_tested};
}

// BoxBvh::closest_hit written again without the tracer's hooks: the
// yardstick for the null tracer's cost. Built twice and chosen as the
// library's untraced query is (BoxBvh::query_build), so that both sides of
// the pair run the same instruction set.
[[gnu::always_inline]] inline Answer hookfree_query(const Workload& w, const Ray& ray,
                                                    double t_max) {
  using Node = BoxBvh::Node;
  Answer best;
  const std::vector<Node>& nodes = w.bvh.nodes();
  const std::vector<BoxBvh::LeafBox>& leaf_boxes = w.bvh.leaf_boxes();
  if (nodes.empty() || !(t_max >= 0)) return best;
  const BoxBvh::RayTest test(ray, w.bvh.reach());
  double bound = t_max;
  struct Entry {
    double t_enter;
    std::int32_t link;
  };
  BoundedStack<Entry, 128> stack(w.bvh.stack_bound());
  std::int32_t link = 0;
  for (;;) {
    ++best.nodes;
    if (!BoxBvh::is_leaf(link)) {
      const Node& node = nodes[static_cast<std::size_t>(link)];
      double t[BoxBvh::kWidth];
      const unsigned mask = test.enter4(node, bound, t);
      if (mask != 0) {
        Entry met[BoxBvh::kWidth];
        int count = 0;
        for (int k = 0; k < BoxBvh::kWidth; ++k) {
          if (!(mask >> k & 1)) continue;
          int at = count++;
          for (; at > 0 && met[at - 1].t_enter < t[k]; --at) met[at] = met[at - 1];
          met[at] = {t[k], node.link[k]};
        }
        for (int k = 0; k < count; ++k) {
          const std::int32_t next = met[k].link;
          if (BoxBvh::is_leaf(next))
            __builtin_prefetch(leaf_boxes.data() + BoxBvh::leaf_first(next));
          else
            __builtin_prefetch(nodes.data() + next);
        }
        for (int k = 0; k + 1 < count; ++k) stack.push(met[k]);
        link = met[count - 1].link;
        continue;
      }
    } else {
      const std::int32_t first = BoxBvh::leaf_first(link);
      const std::int32_t count = BoxBvh::leaf_count(link);
      best.tests += count;
      struct Candidate {
        double t_float;
        std::int32_t k;
      };
      Candidate candidates[BoxBvh::kMaxLeafBoxes];
      int met = 0;
      for (std::int32_t k = first; k < first + count; ++k) {
        const double t = test.enter(leaf_boxes[static_cast<std::size_t>(k)], bound);
        if (t < 0) continue;
        __builtin_prefetch(
            &w.boxes[static_cast<std::size_t>(leaf_boxes[static_cast<std::size_t>(k)].id)]);
        int at = met++;
        for (; at > 0 && candidates[at - 1].t_float > t; --at) candidates[at] = candidates[at - 1];
        candidates[at] = {t, k};
      }
      for (int c = 0; c < met; ++c) {
        if (candidates[c].t_float > bound * BoxBvh::RayTest::kPad) continue;
        const std::int32_t id = leaf_boxes[static_cast<std::size_t>(candidates[c].k)].id;
        ++best.exact;
        const double t = BoxBvh::exact_enter(ray, w.boxes[static_cast<std::size_t>(id)]);
        if (t >= 0 && t <= bound && (best.box < 0 || t < best.t)) {
          best.box = id;
          best.t = t;
          bound = t;
          if (bound == 0) return best;
        }
      }
    }
    const double padded = bound * BoxBvh::RayTest::kPad;
    for (;;) {
      if (stack.empty()) return best;
      const Entry entry = stack.pop();
      if (entry.t_enter <= padded) {
        link = entry.link;
        break;
      }
    }
  }
}

[[gnu::flatten]] Answer hookfree_baseline(const Workload& w, const Ray& ray, double t_max) {
  return hookfree_query(w, ray, t_max);
}
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
[[gnu::flatten, gnu::target("avx2,fma")]] Answer hookfree_avx2(const Workload& w, const Ray& ray,
                                                               double t_max) {
  return hookfree_query(w, ray, t_max);
}
#endif

Answer cast_bvh_hookfree(const Workload& w, const Ray& ray, double t_max) {
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
  static const auto chosen =
      std::string_view(BoxBvh::query_build()) == "avx2-fma" ? hookfree_avx2 : hookfree_baseline;
  return chosen(w, ray, t_max);
#else
  return hookfree_baseline(w, ray, t_max);
#endif
}

Answer cast_brute(const std::vector<Rect>& boxes, const Ray& ray, double t_max) {
  Answer best;
  best.tests = static_cast<int>(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const auto in = clip_ray(ray, boxes[i]);
    if (in && in->t_enter <= t_max && (best.box < 0 || in->t_enter < best.t)) {
      best.box = static_cast<int>(i);
      best.t = in->t_enter;
    }
  }
  return best;
}
Answer cast_brute_force(const Workload& w, const Ray& ray, double t_max) {
  return cast_brute(w.boxes, ray, t_max);
}

#ifdef SCENETREE_BENCH_HAS_BOOST
// Boost names a box; its t is clip_ray's, so that it compares with ours.
Answer answer_for_box(const std::vector<Rect>& boxes, int box, const Ray& ray, double t_max) {
  Answer a;
  if (box < 0) return a;
  const auto in = clip_ray(ray, boxes[box]);
  if (in && in->t_enter <= t_max) {
    a.box = box;
    a.t = in->t_enter;
  }
  return a;
}
Answer cast_boost_path(const BoostTree& tree, const std::vector<Rect>& boxes, const Rect& bounds,
                       const Ray& ray, double t_max) {
  const std::optional<BoostSegment> segment = boost_segment(ray, t_max, bounds);
  if (!segment) return {};
  int box = -1;
  for (auto it = tree.qbegin(bgi::path(*segment, 1)); it != tree.qend(); ++it) box = it->second;
  return answer_for_box(boxes, box, ray, t_max);
}
Answer cast_boost_intersects(const BoostTree& tree, std::vector<BoostValue>& found,
                             const std::vector<Rect>& boxes, const Rect& bounds, const Ray& ray,
                             double t_max) {
  const std::optional<BoostSegment> segment = boost_segment(ray, t_max, bounds);
  if (!segment) return {};
  found.clear();
  tree.query(bgi::intersects(*segment), std::back_inserter(found));
  Answer best;
  best.tests = static_cast<int>(found.size());
  for (const BoostValue& v : found) {
    const auto in = clip_ray(ray, boxes[v.second]);
    if (in && in->t_enter <= t_max && (best.box < 0 || in->t_enter < best.t)) {
      best.box = v.second;
      best.t = in->t_enter;
    }
  }
  return best;
}
Answer cast_boost_path_workload(const Workload& w, const Ray& ray, double t_max) {
  return cast_boost_path(*w.boost, w.boxes, w.scene.bounds, ray, t_max);
}
Answer cast_boost_intersects_workload(Workload& w, const Ray& ray, double t_max) {
  return cast_boost_intersects(*w.boost, w.found, w.boxes, w.scene.bounds, ray, t_max);
}
#endif

// ---------------------------------------------------------------------------
// The gate.

std::string describe(const Ray& ray, double t_max) {
  char text[240];
  std::snprintf(text, sizeof text, "ray (origin %.17g, %.17g, direction %.17g, %.17g, t_max %g)",
                ray.origin.x, ray.origin.y, ray.direction.x, ray.direction.y, t_max);
  return text;
}

[[noreturn]] void gate_failed(const std::string& where, const std::string& who, const Ray& ray,
                              double t_max, const Answer& got, const Answer& truth) {
  std::fprintf(stderr,
               "scenetree-bench: ray2d gate failed on %s: %s gives box %d at t %.17g, the "
               "reference box %d at t %.17g, for %s\n",
               where.c_str(), who.c_str(), got.box, got.t, truth.box, truth.t,
               describe(ray, t_max).c_str());
  std::exit(EXIT_FAILURE);
}

// Ours: the same t to the bit. The peer: its box's t within 1e-9 (its own
// distance arithmetic may order two boxes a rounding apart differently).
bool same_t(const Answer& a, const Answer& b) {
  return (a.box >= 0) == (b.box >= 0) && (a.box < 0 || a.t == b.t);
}
bool close_t(const Answer& a, const Answer& b) {
  return (a.box >= 0) == (b.box >= 0) &&
         (a.box < 0 || std::abs(a.t - b.t) <= 1e-9 * std::max(1.0, b.t));
}

struct GateCounts {
  long rays = 0;
  long hits = 0;
  long peer_mismatches = 0;  // only in the edge-case set, reported, not fatal
};

void gate_rays(Workload& w, const std::vector<Ray>& rays, double t_max, const std::string& where,
               bool peer_must_agree, GateCounts& counts) {
  for (const Ray& ray : rays) {
    const Answer bvh = cast_bvh(w, ray, t_max);
    const Answer truth = w.n <= kBruteForceLimit ? cast_brute_force(w, ray, t_max) : bvh;
    const std::pair<const char*, Answer> ours[] = {
        {"bvh", bvh},
        {"bvh_hookfree", cast_bvh_hookfree(w, ray, t_max)},
        {"bvh_recording", cast_bvh_recording(w, ray, t_max)},
        {"kdtree", cast_kdtree(w, ray, t_max)},
        {"quadtree", cast_quadtree(w, ray, t_max)},
        {"grid", cast_grid(w, ray, t_max)}};
    for (const auto& [who, got] : ours)
      if (!same_t(got, truth)) gate_failed(where, who, ray, t_max, got, truth);
#ifdef SCENETREE_BENCH_HAS_BOOST
    const std::pair<const char*, Answer> peers[] = {
        {"boost_path", cast_boost_path_workload(w, ray, t_max)},
        {"boost_intersects", cast_boost_intersects_workload(w, ray, t_max)}};
    for (const auto& [who, got] : peers) {
      if (close_t(got, truth)) continue;
      if (peer_must_agree) gate_failed(where, who, ray, t_max, got, truth);
      ++counts.peer_mismatches;
    }
#else
    (void)peer_must_agree;
#endif
    ++counts.rays;
    counts.hits += truth.box >= 0;
  }
}

void build_structures(Workload& w) {
  w.scene = scene_of(w.boxes);
  w.kdtree = KdTree::build(w.scene, kdtree_options(w.n));
  w.quadtree = QuadTree::build(w.scene, quadtree_options(w.n));
  w.grid = Grid::build(w.scene, grid_options());
  w.bvh = BoxBvh::build(w.boxes, bvh_options());
#ifdef SCENETREE_BENCH_HAS_BOOST
  w.boost = build_boost(w.boxes);
#endif
}

// The edge cases, once: zero-width boxes, faces and corners on a lattice,
// -0.0 directions, origins on faces and split planes.
void gate_edge_cases() {
  GateCounts counts;
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    const testing::BoxCase c =
        testing::make_box_edge_cases(seed, 10 + static_cast<int>(seed) * 5, 500);
    Workload w;
    w.n = static_cast<int>(c.boxes.size());
    w.boxes = c.boxes;
    build_structures(w);
    gate_rays(w, c.rays, kInfinity, "the edge cases", false, counts);
    gate_rays(w, c.rays, 2.5, "the edge cases", false, counts);
  }
  std::fprintf(stderr,
               "scenetree-bench: ray2d edge-case gate passed: %ld rays (%ld hit), every scenetree "
               "structure = brute force to the bit; Boost differs on %ld answers of %ld\n",
               counts.rays, counts.hits, counts.peer_mismatches, 2 * counts.rays);
}

std::unique_ptr<Workload> current;

Workload& workload(int distribution, int n) {
  if (current && current->distribution == distribution && current->n == n) return *current;
  static const bool kEdgeCasesChecked = (gate_edge_cases(), true);
  (void)kEdgeCasesChecked;
  current.reset();  // one workload in memory at a time
  auto w = std::make_unique<Workload>();
  w->distribution = distribution;
  w->n = n;
  w->boxes = make_boxes(distribution, n);
  for (int kind = 0; kind < 2; ++kind)
    w->rays[kind] = make_ray_set(w->boxes, distribution, n, kind);
  build_structures(*w);
  GateCounts counts;
  std::string where = kDistributions[distribution];
  where += "/";
  where += std::to_string(n);
  for (int kind = 0; kind < 2; ++kind)
    gate_rays(*w, w->rays[kind], t_max_of(kind, n), where, true, counts);
  std::fprintf(stderr,
               "scenetree-bench: ray2d gate passed on %s: %ld rays (%ld hit), every structure and "
               "the peer agree with %s\n",
               where.c_str(), counts.rays, counts.hits,
               n <= kBruteForceLimit ? "brute force" : "the BVH, the kD-tree, quadtree and grid");
  current = std::move(w);
  return *current;
}

// ---------------------------------------------------------------------------
// Registration.

std::string name_of(const char* what, const char* structure, int distribution, int n,
                    const char* kind = nullptr) {
  std::string name = what;
  name += "/";
  name += structure;
  name += "/";
  name += kDistributions[distribution];
  if (kind) {
    name += "/";
    name += kind;
  }
  name += "/";
  name += std::to_string(n);
  return name;
}

using Cast = Answer (*)(Workload&, const Ray&, double);

template <auto F>
Answer adapt(Workload& w, const Ray& ray, double t_max) {
  return F(w, ray, t_max);
}

void register_query(const char* structure, Cast cast, int distribution, int n, int kind) {
  benchmark::RegisterBenchmark(
      name_of("Query", structure, distribution, n, kRayKinds[kind]).c_str(),
      [=](benchmark::State& state) {
        Workload& w = workload(distribution, n);
        const std::vector<Ray>& rays = w.rays[kind];
        const double t_max = t_max_of(kind, n);
        long nodes = 0;
        long tests = 0;
        long exact = 0;
        long hits = 0;
        long cast_count = 0;
        for (auto _ : state) {
          for (const Ray& ray : rays) {
            const Answer a = cast(w, ray, t_max);
            nodes += a.nodes;
            tests += a.tests;
            exact += a.exact;
            hits += a.box >= 0;
            benchmark::DoNotOptimize(a.t);
          }
          cast_count += static_cast<long>(rays.size());
        }
        state.SetItemsProcessed(cast_count);
        const auto per = [&](long v) {
          return static_cast<double>(v) / static_cast<double>(std::max(1L, cast_count));
        };
        state.counters["nodes_per_ray"] = per(nodes);
        state.counters["tests_per_ray"] = per(tests);
        if (exact > 0) state.counters["exact_per_ray"] = per(exact);
        state.counters["hit_share"] = per(hits);
      })
      ->Unit(benchmark::kMicrosecond);
}

template <class Built, class Build, class Bytes>
void register_build(const char* structure, int distribution, int n, Build build, Bytes bytes) {
  benchmark::RegisterBenchmark(name_of("Build", structure, distribution, n).c_str(),
                               [=](benchmark::State& state) {
                                 const Workload& w = workload(distribution, n);
                                 double bytes_per_box = 0;
                                 for (auto _ : state) {
                                   Built built = build(w);
                                   benchmark::DoNotOptimize(&built);
                                   state.PauseTiming();
                                   bytes_per_box = static_cast<double>(bytes(built)) / n;
                                   built = Built{};  // freed outside the timing
                                   state.ResumeTiming();
                                 }
                                 state.SetItemsProcessed(state.iterations() * n);
                                 state.counters["bytes_per_box"] = bytes_per_box;
                               })
      ->Unit(benchmark::kMillisecond);
}

template <class T>
std::size_t vector_bytes(const std::vector<T>& v) {
  return v.size() * sizeof(T);
}

// The null tracer against the hook-free copy, in alternating batches timed
// on the process's CPU clock, so that both see the same load; which one
// goes first alternates too.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void register_paired(int distribution, int n) {
  std::string name = "Paired/bvh/null_vs_hookfree/";
  name += kDistributions[distribution];
  name += "/";
  name += std::to_string(n);
  benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& state) {
    Workload& w = workload(distribution, n);
    double null_time = 0;
    double hookfree_time = 0;
    long cast_count = 0;
    long round = 0;
    for (auto _ : state) {
      for (int kind = 0; kind < 2; ++kind) {
        const double t_max = t_max_of(kind, n);
        const auto run_null = [&] {
          const double t0 = cpu_seconds();
          for (const Ray& ray : w.rays[kind]) benchmark::DoNotOptimize(cast_bvh(w, ray, t_max).t);
          null_time += cpu_seconds() - t0;
        };
        const auto run_hookfree = [&] {
          const double t0 = cpu_seconds();
          for (const Ray& ray : w.rays[kind])
            benchmark::DoNotOptimize(cast_bvh_hookfree(w, ray, t_max).t);
          hookfree_time += cpu_seconds() - t0;
        };
        // Each goes first every other round: the second one finds the
        // nodes the first one brought into the cache.
        if (round++ % 2 == 0) {
          run_null();
          run_hookfree();
        } else {
          run_hookfree();
          run_null();
        }
        cast_count += 2 * static_cast<long>(w.rays[kind].size());
      }
    }
    state.SetItemsProcessed(cast_count);
    state.counters["ratio"] = hookfree_time > 0 ? null_time / hookfree_time : 0;
  });
}

void register_benchmarks() {
  // Which build of BoxBvh's untraced query this CPU runs (chosen at run time).
  benchmark::AddCustomContext("box_bvh_query", BoxBvh::query_build());
  for (int d = 0; d < 4; ++d) {
    for (const int n : kSizes) {
      register_build<BoxBvh>(
          "bvh", d, n, [](const Workload& w) { return BoxBvh::build(w.boxes, bvh_options()); },
          [](const BoxBvh& b) { return b.memory_bytes(); });
      register_build<KdTree>(
          "kdtree", d, n,
          [n](const Workload& w) { return KdTree::build(w.scene, kdtree_options(n)); },
          [](const KdTree& t) { return vector_bytes(t.nodes()) + vector_bytes(t.object_refs()); });
      register_build<QuadTree>(
          "quadtree", d, n,
          [n](const Workload& w) { return QuadTree::build(w.scene, quadtree_options(n)); },
          [](const QuadTree& t) {
            return vector_bytes(t.nodes()) + vector_bytes(t.object_refs());
          });
      register_build<std::optional<Grid>>(
          "grid", d, n,
          [](const Workload& w) {
            return std::optional<Grid>(Grid::build(w.scene, grid_options()));
          },
          [](const std::optional<Grid>& g) {
            return g ? vector_bytes(g->offsets()) + vector_bytes(g->object_refs()) : 0;
          });
#ifdef SCENETREE_BENCH_HAS_BOOST
      register_build<std::unique_ptr<BoostTree>>(
          "boost", d, n,
          [](const Workload& w) {
            const std::size_t before = boost_bytes_live;
            auto tree = build_boost(w.boxes);
            boost_tree_bytes = boost_bytes_live - before;
            return tree;
          },
          [](const std::unique_ptr<BoostTree>&) { return boost_tree_bytes; });
#endif
      for (int kind = 0; kind < 2; ++kind) {
        register_query("bvh", adapt<cast_bvh>, d, n, kind);
        if (d == 0) {
          register_query("bvh_hookfree", adapt<cast_bvh_hookfree>, d, n, kind);
          register_query("bvh_recording", adapt<cast_bvh_recording>, d, n, kind);
        }
        register_query("kdtree", adapt<cast_kdtree>, d, n, kind);
        register_query("quadtree", adapt<cast_quadtree>, d, n, kind);
        register_query("grid", adapt<cast_grid>, d, n, kind);
        if (n <= kBruteForceLimit) register_query("brute", adapt<cast_brute_force>, d, n, kind);
#ifdef SCENETREE_BENCH_HAS_BOOST
        register_query("boost_path", adapt<cast_boost_path_workload>, d, n, kind);
        register_query("boost_intersects", cast_boost_intersects_workload, d, n, kind);
#endif
      }
      if (n == 10'000 || n == 1'000'000) register_paired(d, n);
    }
  }
}

[[maybe_unused]] const bool kRegistered = (register_benchmarks(), true);

}  // namespace
}  // namespace scenetree::bench
