// Benchmarks of the BSP tree on a large random scene: building over 100,000
// rectangles and casting 100,000 rays (exact, exact with the mailbox, the
// lecture's rule). The benchmarks register themselves; the bench binary's
// main (kdtree_bench.cpp) runs them with the others:
//
//   scenetree-bench --benchmark_filter=bsp
//
// The workload is built once, on first use, and checked against brute force
// before any figure is taken.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <scenetree/core/error.hpp>
#include <scenetree/core/query.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/structures/bsp.hpp>

namespace scenetree::bench {
namespace {

constexpr double kDomain = 1000;  // the scene is [0, 1000] x [0, 1000]
constexpr double kMinSide = 0.5;  // rectangle sides are uniform in [0.5, 2.5]
constexpr double kMaxSide = 2.5;
constexpr double kAxisParallelShare = 0.10;  // rays along +x, -x, +y or -y
constexpr int kSceneSize = 100'000;
constexpr int kRayCount = 100'000;
constexpr int kGateRays = 1'000;
constexpr std::uint32_t kSceneSeed = 20'261'201;
constexpr std::uint32_t kRaySeed = 20'261'202;

// The defaults (depth 8, one body per leaf) suit the lecture's scenes;
// 100,000 bodies need a deeper tree, and three per leaf keep the spots where
// rectangles overlap from being cut to the bottom.
const BspBuildOptions kOptions{.max_depth = 24, .max_objects = 3};

// A uniform double in [lo, hi) from the raw engine: mt19937's sequence is
// fixed by the standard, uniform_real_distribution's is not.
double uniform(std::mt19937& engine, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(engine()) / 4294967296.0);
}

Scene rectangles(int count, std::uint32_t seed) {
  std::mt19937 engine(seed);
  Scene scene;
  scene.name = "bsp-bench";
  scene.bounds = {{0, 0}, {kDomain, kDomain}};
  scene.bounds_given = true;
  scene.objects.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double w = uniform(engine, kMinSide, kMaxSide);
    const double h = uniform(engine, kMinSide, kMaxSide);
    const double x = uniform(engine, 0, kDomain - w);
    const double y = uniform(engine, 0, kDomain - h);
    std::string id = "r";
    id += std::to_string(i);
    scene.objects.push_back({std::move(id), Rect{{x, y}, {x + w, y + h}}});
  }
  return scene;
}

std::vector<Ray> random_rays(int count, std::uint32_t seed) {
  std::mt19937 engine(seed);
  std::vector<Ray> rays;
  rays.reserve(count);
  for (int i = 0; i < count; ++i) {
    const Vec2 origin{uniform(engine, 0, kDomain), uniform(engine, 0, kDomain)};
    Vec2 direction;
    if (uniform(engine, 0, 1) < kAxisParallelShare) {
      constexpr Vec2 kAxes[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      direction = kAxes[static_cast<int>(uniform(engine, 0, 4))];
    } else {
      const double angle = uniform(engine, 0, 2 * std::numbers::pi);
      direction = {std::cos(angle), std::sin(angle)};
    }
    rays.push_back({origin, direction});
  }
  return rays;
}

struct Workload {
  Scene scene;
  std::vector<Ray> rays;
  BspTree tree;
  TreeStats shape;
  std::string error;  // why the workload cannot be used; empty when it can
};

bool agrees(const RayHit& hit, const BruteForceHit& truth) {
  if (hit.hit() != (truth.object >= 0)) return false;
  return !hit.hit() || std::abs(hit.t - truth.t) <= 1e-9 * std::max(1.0, truth.t);
}

// Built on first use, so that filtering the BSP benchmarks out costs nothing.
const Workload& workload() {
  static const Workload w = [] {
    Workload made;
    try {
      made.scene = rectangles(kSceneSize, kSceneSeed);
      made.rays = random_rays(kRayCount, kRaySeed);
      made.tree = BspTree::build(made.scene, kOptions);
      made.shape = compute_stats(made.tree.to_model(made.scene), kSceneSize);
    } catch (const InputError& e) {
      made.error = "building the workload: " + e.message();
      return made;
    } catch (const std::exception& e) {
      made.error = std::string("building the workload: ") + e.what();
      return made;
    }
    // The gate: every mode of the traversal that must be exact is.
    for (int i = 0; i < kGateRays && made.error.empty(); ++i) {
      const Ray& ray = made.rays[i];
      const BruteForceHit truth = brute_force_closest_hit(made.scene, ray);
      for (bool mailbox : {false, true}) {
        const TraversalOptions exact{TraversalMode::exact, mailbox};
        if (!agrees(made.tree.traverse(made.scene, ray, exact).hit, truth))
          made.error = "ray " + std::to_string(i) + ": the exact traversal is not brute force's";
      }
    }
    return made;
  }();
  return w;
}

void BM_BspBuild(benchmark::State& state) {
  const Workload& w = workload();
  if (!w.error.empty()) {
    state.SkipWithError(w.error.c_str());
    return;
  }
  for (auto _ : state) {
    BspTree tree = BspTree::build(w.scene, kOptions);
    benchmark::DoNotOptimize(tree.nodes().data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(w.scene.objects.size()));
  state.counters["nodes"] = w.shape.nodes;
  state.counters["leaves"] = w.shape.leaves;
  state.counters["refs_per_object"] =
      static_cast<double>(w.shape.references) / static_cast<double>(w.scene.objects.size());
  state.counters["depth"] = w.shape.depth;
}

// Casts every ray once per iteration; the counters are per ray.
void cast_all(benchmark::State& state, const TraversalOptions& options) {
  const Workload& w = workload();
  if (!w.error.empty()) {
    state.SkipWithError(w.error.c_str());
    return;
  }
  std::int64_t rays = 0;
  std::int64_t nodes = 0;
  std::int64_t tests = 0;
  std::int64_t hits = 0;
  for (auto _ : state) {
    for (const Ray& ray : w.rays) {
      const TraversalResult r = w.tree.traverse(w.scene, ray, options);
      benchmark::DoNotOptimize(r);
      ++rays;
      nodes += r.stats.inner_visited + r.stats.leaves_visited;
      tests += r.stats.object_tests;
      hits += r.hit.hit();
    }
  }
  state.SetItemsProcessed(rays);
  state.counters["time_per_ray"] = benchmark::Counter(
      static_cast<double>(w.rays.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  if (rays == 0) return;
  const auto n = static_cast<double>(rays);
  state.counters["nodes_per_ray"] = static_cast<double>(nodes) / n;
  state.counters["tests_per_ray"] = static_cast<double>(tests) / n;
  state.counters["hit_share"] = static_cast<double>(hits) / n;
}

void BM_BspExact(benchmark::State& state) {
  cast_all(state, {TraversalMode::exact, false});
}
void BM_BspExactMailbox(benchmark::State& state) {
  cast_all(state, {TraversalMode::exact, true});
}
void BM_BspLecture(benchmark::State& state) {
  cast_all(state, {TraversalMode::lecture, false});
}

BENCHMARK(BM_BspBuild)->Name("Build/bsp/100000")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BspExact)->Name("Query/bsp/exact/100000")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BspExactMailbox)
    ->Name("Query/bsp/exact_mailbox/100000")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BspLecture)->Name("Query/bsp/lecture/100000")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace scenetree::bench
