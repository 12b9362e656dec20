// Benchmarks of the other structures on the kD-tree benchmark's scene (the
// same 100,000 rectangles and 100,000 rays, bench_scene.hpp): building the
// quadtree, the rectangle BVH (bottom-up by locally-ordered clustering,
// top-down median, top-down binned SAH) and the regular grid, and casting
// every ray through each in exact mode, with and without the mailbox where
// objects are referenced from more than one leaf. Before any figure, a gate
// checks every structure's answers against the kD-tree's and brute force's.
// The figures and the commands that make them are in docs/performance.md.
//
// The benchmarks register themselves (main is kdtree_bench.cpp's); their
// workload is built the first time one of them runs, so a filter that leaves
// them out costs nothing.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <scenetree/core/error.hpp>
#include <scenetree/core/query.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/structures/bvh.hpp>
#include <scenetree/structures/grid.hpp>
#include <scenetree/structures/kdtree.hpp>
#include <scenetree/structures/quadtree.hpp>

#include "bench_scene.hpp"

namespace scenetree::bench {
namespace {

constexpr int kGateRays = 2'000;  // rays checked against the kD-tree and brute force

// ---------------------------------------------------------------------------
// The structures' options.

// The quadtree: the builder's defaults (depth 6, one object per leaf) suit
// the lecture's small scenes. Depth 12 gives cells of 0.24 (the rectangles'
// sides are 0.5 to 2.5), as deep as the kD-tree's 24 binary levels; three
// objects per leaf as in the kD-tree benchmark.
QuadBuildOptions quadtree_options() {
  return {.max_depth = 12, .max_objects = 3};
}

// The BVH: the library's defaults for each method (one object per leaf as
// the top-down limit, the SAH by area with 16 bins, locally-ordered
// clustering with radius 4 above 64 objects).
BvhBuildOptions bvh_options(BvhBuildMethod method) {
  return {.method = method};
}

// The grid: the library's default size, about two cells per object (447 x
// 447 cells of 2.24 x 2.24).
GridBuildOptions grid_options() {
  return {};
}

// The gate's reference: the kD-tree benchmark's SAH tree.
KdBuildOptions kdtree_options() {
  return {.max_depth = 24, .max_objects = 3, .split = KdSplitRule::sah};
}

constexpr BvhBuildMethod kBvhMethods[] = {BvhBuildMethod::bottom_up, BvhBuildMethod::median,
                                          BvhBuildMethod::sah};

// ---------------------------------------------------------------------------
// The workload, built once, on first use.

struct Fixture {
  Scene scene;
  std::vector<Ray> rays;
  KdTree kdtree;
  QuadTree quadtree;
  Bvh bvh[3];  // by kBvhMethods
  std::optional<Grid> grid;
  std::string error;  // why the benchmarks cannot run; empty when the gate passed
};

const Bvh& bvh_of(const Fixture& f, BvhBuildMethod method) {
  return f.bvh[method == BvhBuildMethod::bottom_up ? 0 : method == BvhBuildMethod::median ? 1 : 2];
}

bool agrees_with_brute_force(const RayHit& hit, const BruteForceHit& truth) {
  if (hit.hit() != (truth.object >= 0)) return false;
  // Equal t; two bodies met in one point may be told apart either way.
  return !hit.hit() || std::abs(hit.t - truth.t) <= 1e-9 * std::max(1.0, truth.t);
}

// The same closest hit as the kD-tree: the same t (the same shape test on
// the same ray gives the same bits), the object only up to ties.
bool same_hit_as(const RayHit& hit, const RayHit& reference) {
  return hit.hit() == reference.hit() && (!hit.hit() || hit.t == reference.t);
}

// With the mailbox a traversal takes the same path and tests each object
// once: the same nodes, and its tests plus its skips are the tests without.
bool mailbox_consistent(const TraversalStats& plain, const TraversalStats& mailbox) {
  return plain.inner_visited == mailbox.inner_visited &&
         plain.leaves_visited == mailbox.leaves_visited &&
         plain.object_tests == mailbox.object_tests + mailbox.mailbox_skips &&
         plain.mailbox_skips == 0;
}

std::string describe_ray(int index, const Ray& ray) {
  char text[200];
  std::snprintf(text, sizeof text, "ray %d (origin %.17g, %.17g, direction %.17g, %.17g)", index,
                ray.origin.x, ray.origin.y, ray.direction.x, ray.direction.y);
  return text;
}

// Every structure, with and without the mailbox, on the first kGateRays
// rays: the kD-tree's closest hit and brute force's. Returns the first
// disagreement, or an empty string.
std::string run_gate(const Fixture& f) {
  const TraversalOptions exact{.mode = TraversalMode::exact};
  const TraversalOptions exact_mailbox{.mode = TraversalMode::exact, .mailbox = true};
  for (int i = 0; i < kGateRays; ++i) {
    const Ray& ray = f.rays[i];
    const BruteForceHit truth = brute_force_closest_hit(f.scene, ray);
    const RayHit reference = f.kdtree.traverse(f.scene, ray, exact).hit;
    if (!agrees_with_brute_force(reference, truth))
      return "the kD-tree and brute force differ at " + describe_ray(i, ray);
    struct Answer {
      std::string name;
      TraversalResult plain;
      TraversalResult mailbox;
    };
    std::vector<Answer> answers;
    answers.push_back({"quadtree", f.quadtree.traverse(f.scene, ray, exact),
                       f.quadtree.traverse(f.scene, ray, exact_mailbox)});
    for (const BvhBuildMethod method : kBvhMethods) {
      const Bvh& bvh = bvh_of(f, method);
      answers.push_back({"bvh_" + to_string(method), bvh.traverse(f.scene, ray, exact),
                         bvh.traverse(f.scene, ray, exact_mailbox)});
    }
    answers.push_back({"grid", f.grid->traverse(f.scene, ray, exact),
                       f.grid->traverse(f.scene, ray, exact_mailbox)});
    for (const Answer& a : answers) {
      for (const RayHit& hit : {a.plain.hit, a.mailbox.hit}) {
        if (!same_hit_as(hit, reference) || !agrees_with_brute_force(hit, truth))
          return a.name + ": the closest hit is not the kD-tree's and brute force's at " +
                 describe_ray(i, ray);
      }
      if (!mailbox_consistent(a.plain.stats, a.mailbox.stats))
        return a.name + ": the mailbox changes the path or the tests at " + describe_ray(i, ray);
    }
  }
  return {};
}

Fixture make_fixture() {
  Fixture f;
  try {
    f.scene = make_rectangle_scene(kLargeSceneSize, kLargeSceneSeed);
    f.rays = make_rays(kRayCount, kRaySeed);
    f.kdtree = KdTree::build(f.scene, kdtree_options());
    f.quadtree = QuadTree::build(f.scene, quadtree_options());
    for (int m = 0; m < 3; ++m) f.bvh[m] = Bvh::build(f.scene, bvh_options(kBvhMethods[m]));
    f.grid.emplace(Grid::build(f.scene, grid_options()));
  } catch (const InputError& e) {
    f.error = "building the workload: " + e.message();
  } catch (const std::exception& e) {
    f.error = std::string("building the workload: ") + e.what();
  }
  if (f.error.empty()) f.error = run_gate(f);
  if (f.error.empty()) {
    std::fprintf(stderr,
                 "scenetree-bench: structures gate passed: %d rays on %d rectangles, quadtree, "
                 "BVH (bottom_up, median, sah) and grid, with and without mailbox = kD-tree = "
                 "brute force\n",
                 kGateRays, kLargeSceneSize);
  } else {
    std::fprintf(stderr, "scenetree-bench: structures gate failed: %s\n", f.error.c_str());
  }
  return f;
}

const Fixture& fixture() {
  static const Fixture f = make_fixture();
  return f;
}

// The fixture, or nullptr after SkipWithError when it could not be built or
// the gate failed.
const Fixture* ready_fixture(benchmark::State& state) {
  const Fixture& f = fixture();
  if (!f.error.empty()) {
    state.SkipWithError(f.error.c_str());
    return nullptr;
  }
  return &f;
}

// ---------------------------------------------------------------------------
// The timed loops.

// Sums of the per-ray counters over a benchmark run.
struct StatsTotals {
  std::int64_t rays = 0;
  std::int64_t inner_visited = 0;
  std::int64_t leaves_visited = 0;
  std::int64_t object_tests = 0;
  std::int64_t mailbox_skips = 0;
  std::int64_t hits = 0;

  void add(const TraversalResult& r) {
    ++rays;
    inner_visited += r.stats.inner_visited;
    leaves_visited += r.stats.leaves_visited;
    object_tests += r.stats.object_tests;
    mailbox_skips += r.stats.mailbox_skips;
    hits += r.hit.hit();
  }
};

// Casts every ray once per iteration; reports rays/s (items), the time per
// ray and the traversal counters per ray, as kdtree_bench.cpp does. Nodes
// visited are inner nodes and leaves (the BVH: those popped and not pruned;
// the grid: cells).
// A BVH also reports its box pre-tests: the root's and both children's of
// every inner node opened.
template <class Cast>
void run_query_loop(benchmark::State& state, std::span<const Ray> rays, const Cast& cast,
                    bool is_bvh) {
  StatsTotals totals;
  for (auto _ : state) {
    for (const Ray& ray : rays) {
      const TraversalResult r = cast(ray);
      benchmark::DoNotOptimize(r);
      totals.add(r);
    }
  }
  const auto per_iteration = static_cast<double>(rays.size());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(rays.size()));
  state.counters["time_per_ray"] = benchmark::Counter(
      per_iteration, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  if (totals.rays == 0) return;
  const auto n = static_cast<double>(totals.rays);
  state.counters["nodes_per_ray"] =
      static_cast<double>(totals.inner_visited + totals.leaves_visited) / n;
  state.counters["leaves_per_ray"] = static_cast<double>(totals.leaves_visited) / n;
  state.counters["tests_per_ray"] = static_cast<double>(totals.object_tests) / n;
  if (totals.mailbox_skips > 0)
    state.counters["skips_per_ray"] = static_cast<double>(totals.mailbox_skips) / n;
  state.counters["hit_share"] = static_cast<double>(totals.hits) / n;
  if (is_bvh)
    state.counters["box_tests_per_ray"] = 1 + 2 * static_cast<double>(totals.inner_visited) / n;
}

// One query benchmark: `cast(fixture, ray)` for every ray per iteration.
template <class Cast>
void register_query(const std::string& name, Cast cast, bool is_bvh = false) {
  benchmark::RegisterBenchmark(name.c_str(), [cast, is_bvh](benchmark::State& state) {
    const Fixture* f = ready_fixture(state);
    if (f == nullptr) return;
    run_query_loop(
        state, f->rays, [f, &cast](const Ray& ray) { return cast(*f, ray); }, is_bvh);
  })->Unit(benchmark::kMillisecond);
}

// One build benchmark: `build(scene)` per iteration; `shape(fixture, state)`
// sets the counters that describe the structure (from the fixture's copy).
template <class Build, class Shape>
void register_build(const std::string& name, Build build, Shape shape) {
  benchmark::RegisterBenchmark(name.c_str(), [build, shape](benchmark::State& state) {
    const Fixture* f = ready_fixture(state);
    if (f == nullptr) return;
    for (auto _ : state) {
      auto built = build(f->scene);
      benchmark::DoNotOptimize(&built);
      benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() *
                            static_cast<std::int64_t>(f->scene.objects.size()));
    shape(*f, state);
  })->Unit(benchmark::kMillisecond);
}

void set_tree_counters(benchmark::State& state, const TreeModel& model, int objects) {
  const TreeStats s = compute_stats(model, objects);
  state.counters["nodes"] = s.nodes;
  state.counters["leaves"] = s.leaves;
  state.counters["refs_per_object"] =
      static_cast<double>(s.references) / static_cast<double>(objects);
  state.counters["depth"] = s.depth;
}

void register_benchmarks() {
  const std::string objects = std::to_string(kLargeSceneSize);
  const std::string rays = std::to_string(kRayCount);
  const TraversalOptions exact{.mode = TraversalMode::exact};
  const TraversalOptions exact_mailbox{.mode = TraversalMode::exact, .mailbox = true};

  // Building.
  register_build(
      "Build/quadtree/" + objects,
      [](const Scene& scene) { return QuadTree::build(scene, quadtree_options()); },
      [](const Fixture& f, benchmark::State& state) {
        set_tree_counters(state, f.quadtree.to_model(f.scene),
                          static_cast<int>(f.scene.objects.size()));
      });
  for (const BvhBuildMethod method : kBvhMethods) {
    register_build(
        "Build/bvh_" + to_string(method) + "/" + objects,
        [method](const Scene& scene) { return Bvh::build(scene, bvh_options(method)); },
        [method](const Fixture& f, benchmark::State& state) {
          const BvhStats s = bvh_stats(bvh_of(f, method));
          state.counters["nodes"] = s.nodes;
          state.counters["leaves"] = s.leaves;
          state.counters["refs_per_object"] = 1;  // every object in exactly one leaf
          state.counters["depth"] = s.depth;
          state.counters["max_leaf_objects"] = s.max_leaf_objects;
          state.counters["sah_cost"] = s.sah_cost;
        });
  }
  register_build(
      "Build/grid/" + objects,
      [](const Scene& scene) { return Grid::build(scene, grid_options()); },
      [](const Fixture& f, benchmark::State& state) {
        const Grid& g = *f.grid;
        state.counters["cells"] = static_cast<double>(g.nx()) * g.ny();
        state.counters["nx"] = g.nx();
        state.counters["ny"] = g.ny();
        state.counters["refs_per_object"] = static_cast<double>(g.object_refs().size()) /
                                            static_cast<double>(f.scene.objects.size());
      });

  // Casting rays, exact mode. The quadtree and the grid list an object in
  // every cell it reaches into, so the mailbox saves tests there; a BVH has
  // every object in one leaf, and the mailbox could only cost.
  register_query("Query/quadtree/exact/" + rays, [exact](const Fixture& f, const Ray& ray) {
    return f.quadtree.traverse(f.scene, ray, exact);
  });
  register_query("Query/quadtree/exact_mailbox/" + rays,
                 [exact_mailbox](const Fixture& f, const Ray& ray) {
                   return f.quadtree.traverse(f.scene, ray, exact_mailbox);
                 });
  for (const BvhBuildMethod method : kBvhMethods) {
    register_query(
        "Query/bvh_" + to_string(method) + "/exact/" + rays,
        [exact, method](const Fixture& f, const Ray& ray) {
          return bvh_of(f, method).traverse(f.scene, ray, exact);
        },
        true);
  }
  register_query("Query/grid/exact/" + rays, [exact](const Fixture& f, const Ray& ray) {
    return f.grid->traverse(f.scene, ray, exact);
  });
  register_query("Query/grid/exact_mailbox/" + rays,
                 [exact_mailbox](const Fixture& f, const Ray& ray) {
                   return f.grid->traverse(f.scene, ray, exact_mailbox);
                 });
}

[[maybe_unused]] const bool kRegistered = (register_benchmarks(), true);

}  // namespace
}  // namespace scenetree::bench
