// Benchmarks of the kD-tree on a large random scene: building over 100,000
// rectangles, casting 100,000 rays, the untraced traversal against the same
// traversal written without tracer hooks (paired ratios that also say where a
// difference comes from), and what the recording tracer costs. The figures and
// the commands that make them are in docs/performance.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <scenetree/core/error.hpp>
#include <scenetree/core/query.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/structures/kdtree.hpp>
#include <scenetree/structures/leaf_visit.hpp>
#include <scenetree/structures/traversal_stack.hpp>
#include <scenetree/trace/trace.hpp>

#include "bench_scene.hpp"

namespace scenetree::bench {
namespace {

// ---------------------------------------------------------------------------
// The workload: fixed seeds, generated once, outside every timed loop. The
// large scene and the rays come from bench_scene.hpp, shared with the other
// structures' benchmarks.

constexpr int kSmallSceneSize = 10'000;  // for brute force, which tests every object
constexpr int kSlowQueryRays = 1'000;    // rays per iteration of the slow queries
constexpr int kGateRays = 2'000;         // rays checked against brute force at startup
constexpr std::uint32_t kSmallSceneSeed = 20'250'102;

// The builder's defaults (depth 8, one object per leaf) suit the lecture's
// small scenes; 100,000 objects need a deeper tree. Three objects per leaf:
// with two, every spot where three rectangles overlap is cut down to depth
// 24, and the median tree grows to 2.3 million nodes.
constexpr int kMaxDepth = 24;
constexpr int kMaxObjects = 3;

KdBuildOptions build_options(KdSplitRule split) {
  return {.max_depth = kMaxDepth, .max_objects = kMaxObjects, .split = split};
}

// ---------------------------------------------------------------------------
// The yardstick: KdTree::traverse in exact mode written again without any
// tracer hook and without the mailbox, on the tree's own arrays. If the
// library's untraced run is as fast as this, its hooks cost nothing.
//
// `Stack` is where the stack lives. The library's choice, a fixed array
// (BoundedStack, uninitialised, room for depth + 1 entries), is the
// yardstick: FixedStack (below); HeapStack, the std::vector with room for 64
// entries that KdTree::traverse used before, shows what the vector costs.

// The library's own fixed stack behind the std::vector interface. The
// traversal pushes at most two children per popped node and finishes the
// near one first, so the stack holds at most depth + 1 entries.
class FixedStack {
 public:
  static constexpr std::size_t kCapacity = 65;

  FixedStack() : stack_(kCapacity) {}
  bool empty() const { return stack_.empty(); }
  const StackEntry& back() const { return stack_.data()[stack_.size() - 1]; }
  void pop_back() { stack_.pop(); }
  void push_back(const StackEntry& entry) { stack_.push(entry); }
  const StackEntry* begin() const { return stack_.data(); }
  const StackEntry* end() const { return stack_.data() + stack_.size(); }
  const StackEntry* data() const { return stack_.data(); }
  std::size_t size() const { return stack_.size(); }

 private:
  BoundedStack<StackEntry, kCapacity> stack_;
};
using HeapStack = std::vector<StackEntry>;

template <class Stack>
TraversalResult hook_free_exact_traverse(const KdTree& tree, const Scene& scene, const Ray& ray) {
  const std::vector<KdTree::Node>& nodes = tree.nodes();
  const std::vector<std::int32_t>& object_refs = tree.object_refs();
  TraversalResult result;
  TraversalStats& stats = result.stats;
  RayHit best;  // the nearest hit found so far

  Stack stack;
  if constexpr (std::is_same_v<Stack, HeapStack>) stack.reserve(64);  // as KdTree::traverse had
  if (auto root = clip_ray(ray, nodes.front().cell)) stack.push_back({0, *root});

  while (!stack.empty()) {
    // Step 1: pop U.
    const StackEntry entry = stack.back();
    stack.pop_back();
    const KdTree::Node& u = nodes[entry.node];
    const double t_enter = entry.interval.t_enter;  // P_N
    const double t_exit = entry.interval.t_exit;    // P_F

    if (u.is_leaf()) {
      // Step 2.1: test the leaf's bodies.
      ++stats.leaves_visited;
      for (std::int32_t k = 0; k < u.count; ++k) {
        const int object = object_refs[u.first + k];
        ++stats.object_tests;
        const std::optional<double> t = intersect(ray, scene.objects[object].shape);
        if (t && (!best.hit() || *t < best.t)) best = {object, *t, {}};
      }
      // Step 2.2, exact: accept the hit when it lies in this cell and no
      // node left on the stack starts before it.
      if (best.hit()) {
        const bool outside = best.t > t_exit;
        bool stack_blocks = false;
        for (const StackEntry& s : stack) stack_blocks |= s.interval.t_enter < best.t;
        if (!outside && !stack_blocks) {
          result.hit = best;
          break;
        }
      }
      continue;
    }

    // Steps 3-5: the near child holds the origin (on the cut: the side the
    // direction points into).
    ++stats.inner_visited;
    const double o = ray.origin[u.axis];
    const double d = ray.direction[u.axis];
    const bool origin_low = o < u.at || (o == u.at && d <= 0);
    const int near_child = origin_low ? u.low : u.high;
    const int far_child = origin_low ? u.high : u.low;

    // Step 6: push by where P lies relative to P_N and P_F.
    if (d == 0) {
      // Parallel to the cut: only the near child, unless the ray runs inside it.
      if (o == u.at) stack.push_back({far_child, entry.interval});
      stack.push_back({near_child, entry.interval});
      continue;
    }
    const double t_split = (u.at - o) / d;  // P
    if (t_split == 0 && t_enter == 0) {
      // The origin lies on the cut: the far cell is touched at t = 0.
      stack.push_back({far_child, {0, 0}});
      stack.push_back({near_child, entry.interval});
    } else if (t_split <= 0 || t_split > t_exit) {
      stack.push_back({near_child, entry.interval});  // behind the origin, or 6.1
    } else if (t_split < t_enter) {
      stack.push_back({far_child, entry.interval});  // 6.2
    } else {
      stack.push_back({far_child, {t_split, t_exit}});  // 6.3: far first, near on top
      stack.push_back({near_child, {t_enter, t_split}});
    }
  }

  // An empty stack: the nearest hit seen is the answer.
  if (!result.hit.hit() && best.hit()) result.hit = best;
  if (result.hit.hit()) result.hit.point = ray.at(result.hit.t);
  return result;
}

// KdTree::traverse as lib/ has it, with its tracer hooks left out and the
// stack's storage a parameter; leaves go through the library's own
// LeafVisitor (mailbox and lecture mode included). With FixedStack, against
// the library, it prices the hooks alone; with HeapStack it is the library
// as it was before its fixed stack.
template <class Stack>
TraversalResult library_copy_traverse(const KdTree& tree, const Scene& scene, const Ray& ray,
                                      const TraversalOptions& options) {
  const std::vector<KdTree::Node>& nodes = tree.nodes();
  const std::vector<std::int32_t>& object_refs = tree.object_refs();
  TraversalResult result;
  TraversalStats& stats = result.stats;
  const bool exact = options.mode == TraversalMode::exact;
  LeafVisitor leaves(scene, ray, options);
  NullTracer no_tracer;  // the leaf visitor's hooks compile away, as in the library

  Stack stack;
  if constexpr (std::is_same_v<Stack, HeapStack>) stack.reserve(64);
  if (auto root = clip_ray(ray, nodes.front().cell)) stack.push_back({0, *root});

  while (!stack.empty()) {
    const StackEntry entry = stack.back();
    stack.pop_back();
    const KdTree::Node& u = nodes[entry.node];
    const double t_enter = entry.interval.t_enter;
    const double t_exit = entry.interval.t_exit;

    if (u.is_leaf()) {
      const std::span<const std::int32_t> objects(object_refs.data() + u.first, u.count);
      if (leaves.visit(entry.node, entry.interval, objects, std::span<const StackEntry>(stack),
                       stats, no_tracer)) {
        result.hit = leaves.best();
        break;
      }
      continue;
    }

    ++stats.inner_visited;
    const double o = ray.origin[u.axis];
    const double d = ray.direction[u.axis];
    const bool origin_low = o < u.at || (o == u.at && d <= 0);
    const int near_child = origin_low ? u.low : u.high;
    const int far_child = origin_low ? u.high : u.low;

    // The library first names the case and its reason (for the tracer),
    // then pushes by them; the copy keeps that shape.
    KdCase kd_case;
    KdCaseReason reason;
    double t_split = 0;
    if (d == 0) {
      const bool along = exact && o == u.at;
      kd_case = along ? KdCase::both : KdCase::near;
      reason = along ? KdCaseReason::along_cut : KdCaseReason::parallel;
    } else {
      t_split = (u.at - o) / d;
      if (t_split == 0 && exact && t_enter == 0) {
        kd_case = KdCase::both;
        reason = KdCaseReason::origin_on_cut;
      } else if (t_split <= 0) {
        kd_case = KdCase::near;
        reason = KdCaseReason::behind_origin;
      } else if (t_split > t_exit) {
        kd_case = KdCase::near;
        reason = KdCaseReason::beyond_far;
      } else if (t_split < t_enter) {
        kd_case = KdCase::far;
        reason = KdCaseReason::before_near;
      } else {
        kd_case = KdCase::both;
        reason = KdCaseReason::between;
      }
    }
    switch (kd_case) {
      case KdCase::near:
        stack.push_back({near_child, entry.interval});
        break;
      case KdCase::far:
        stack.push_back({far_child, entry.interval});
        break;
      case KdCase::both:
        if (reason == KdCaseReason::along_cut) {
          stack.push_back({far_child, entry.interval});
          stack.push_back({near_child, entry.interval});
        } else if (reason == KdCaseReason::origin_on_cut) {
          stack.push_back({far_child, {0, 0}});
          stack.push_back({near_child, entry.interval});
        } else {
          stack.push_back({far_child, {t_split, t_exit}});
          stack.push_back({near_child, {t_enter, t_split}});
        }
        break;
    }
  }
  if (exact && !result.hit.hit()) result.hit = leaves.best();
  return result;
}

// ---------------------------------------------------------------------------
// What the benchmarks share, built once in main.

struct Fixture {
  Scene large_scene;
  Scene small_scene;
  std::vector<Ray> rays;
  KdTree sah_tree;
  KdTree midpoint_tree;
  KdTree median_tree;
  KdTree small_sah_tree;
  TreeModel sah_model;  // the recording tracer's labels
};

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

// Casts every ray once per iteration; reports rays/s (items), the time per ray
// and the traversal counters per ray. The traversal under test is a template
// argument, so that it inlines into the timed loop as into a caller's code.
template <class Cast>
void run_query_loop(benchmark::State& state, std::span<const Ray> rays, const Cast& cast) {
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
  // Seconds per ray, shown as e.g. "1.5us": the inverse of a rate of rays.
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
}

// Two traversals over the same rays in alternating batches, each batch timed
// on the process's CPU clock: the load of other processes, which comes and
// goes over milliseconds, then falls on both alike. Batch k goes to the first
// traversal in even iterations and to the second in odd ones, so each sees
// every ray equally often. Reports first / second as "ratio".
template <class First, class Second>
void run_paired(benchmark::State& state, std::span<const Ray> rays, const First& first,
                const Second& second) {
  constexpr std::size_t kBatchRays = 5'000;
  double first_seconds = 0;
  double second_seconds = 0;
  std::int64_t first_rays = 0;
  std::int64_t second_rays = 0;
  const auto cast_batch = [](std::span<const Ray> batch, const auto& cast) {
    const std::clock_t start = std::clock();
    for (const Ray& ray : batch) {
      const TraversalResult r = cast(ray);
      benchmark::DoNotOptimize(r);
    }
    return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  };
  std::int64_t iteration = 0;
  for (auto _ : state) {
    std::size_t batch_index = 0;
    for (std::size_t begin = 0; begin < rays.size(); begin += kBatchRays, ++batch_index) {
      const std::span<const Ray> batch =
          rays.subspan(begin, std::min(kBatchRays, rays.size() - begin));
      const auto batch_rays = static_cast<std::int64_t>(batch.size());
      if ((batch_index + iteration) % 2 == 0) {
        first_seconds += cast_batch(batch, first);
        first_rays += batch_rays;
      } else {
        second_seconds += cast_batch(batch, second);
        second_rays += batch_rays;
      }
    }
    ++iteration;
  }
  state.SetItemsProcessed(first_rays + second_rays);
  if (first_rays == 0 || second_rays == 0 || second_seconds == 0) return;
  const double first_per_ray = first_seconds / static_cast<double>(first_rays);
  const double second_per_ray = second_seconds / static_cast<double>(second_rays);
  state.counters["first_ns_per_ray"] = first_per_ray * 1e9;
  state.counters["second_ns_per_ray"] = second_per_ray * 1e9;
  state.counters["ratio"] = first_per_ray / second_per_ray;
}

void run_build(benchmark::State& state, const Scene& scene, KdSplitRule split) {
  const KdBuildOptions options = build_options(split);
  // The shape of the tree, from one build before the timed ones.
  const TreeStats shape = compute_stats(KdTree::build(scene, options).to_model(scene),
                                        static_cast<int>(scene.objects.size()));
  for (auto _ : state) {
    KdTree tree = KdTree::build(scene, options);
    benchmark::DoNotOptimize(tree.nodes().data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scene.objects.size()));
  state.counters["nodes"] = shape.nodes;
  state.counters["leaves"] = shape.leaves;
  state.counters["refs_per_object"] =
      static_cast<double>(shape.references) / static_cast<double>(scene.objects.size());
  state.counters["depth"] = shape.depth;
}

// ---------------------------------------------------------------------------
// The gate: before any figure is taken, the hook-free traversal, the library
// traversal and brute force must give the same closest hit.

bool same_hit(const RayHit& a, const RayHit& b) {
  return a.object == b.object && a.t == b.t;
}

bool same_stats(const TraversalStats& a, const TraversalStats& b) {
  return a.inner_visited == b.inner_visited && a.leaves_visited == b.leaves_visited &&
         a.object_tests == b.object_tests;
}

bool agrees_with_brute_force(const RayHit& hit, const BruteForceHit& truth) {
  if (hit.hit() != (truth.object >= 0)) return false;
  // Equal t; two bodies met in one point may be told apart either way.
  return !hit.hit() || std::abs(hit.t - truth.t) <= 1e-9 * std::max(1.0, truth.t);
}

void report_ray(const char* what, int index, const Ray& ray) {
  std::fprintf(
      stderr,
      "scenetree-bench: gate failed at ray %d (origin %.17g, %.17g, direction %.17g, %.17g): %s\n",
      index, ray.origin.x, ray.origin.y, ray.direction.x, ray.direction.y, what);
}

bool correctness_gate(const Fixture& f) {
  const TreeStats shape =
      compute_stats(f.sah_model, static_cast<int>(f.large_scene.objects.size()));
  if (static_cast<std::size_t>(shape.depth) + 1 > FixedStack::kCapacity) {
    std::fprintf(stderr, "scenetree-bench: the sah tree is %d deep, too deep for FixedStack\n",
                 shape.depth);
    return false;
  }
  const TraversalOptions exact{.mode = TraversalMode::exact};
  const TraversalOptions exact_mailbox{.mode = TraversalMode::exact, .mailbox = true};
  int hits = 0;
  int starts_inside = 0;
  for (int i = 0; i < kGateRays; ++i) {
    const Ray& ray = f.rays[i];
    const TraversalResult library = f.sah_tree.traverse(f.large_scene, ray, exact);
    const TraversalResult replicas[] = {
        hook_free_exact_traverse<HeapStack>(f.sah_tree, f.large_scene, ray),
        hook_free_exact_traverse<FixedStack>(f.sah_tree, f.large_scene, ray),
        library_copy_traverse<HeapStack>(f.sah_tree, f.large_scene, ray, exact),
        library_copy_traverse<FixedStack>(f.sah_tree, f.large_scene, ray, exact),
    };
    // The same algorithm: the same answer and the same work, to the bit.
    for (const TraversalResult& r : replicas) {
      if (!same_hit(r.hit, library.hit) || !same_stats(r.stats, library.stats)) {
        report_ray("a replica of the traversal and the library's differ", i, ray);
        return false;
      }
    }
    const BruteForceHit truth = brute_force_closest_hit(f.large_scene, ray);
    const std::pair<const char*, RayHit> answers[] = {
        {"sah tree", library.hit},
        {"sah tree with mailbox", f.sah_tree.traverse(f.large_scene, ray, exact_mailbox).hit},
        {"midpoint tree", f.midpoint_tree.traverse(f.large_scene, ray, exact).hit},
        {"median tree", f.median_tree.traverse(f.large_scene, ray, exact).hit},
    };
    for (const auto& [name, hit] : answers) {
      if (!agrees_with_brute_force(hit, truth)) {
        report_ray((std::string(name) + ": the closest hit is not brute force's").c_str(), i, ray);
        return false;
      }
    }
    hits += truth.object >= 0;
    starts_inside += truth.object >= 0 && truth.t == 0;

    // The small scene, which the brute-force and cache-resident benchmarks use.
    const TraversalResult small = f.small_sah_tree.traverse(f.small_scene, ray, exact);
    const TraversalResult small_hook_free =
        hook_free_exact_traverse<HeapStack>(f.small_sah_tree, f.small_scene, ray);
    if (!same_hit(small.hit, small_hook_free.hit) ||
        !same_stats(small.stats, small_hook_free.stats) ||
        !agrees_with_brute_force(small.hit, brute_force_closest_hit(f.small_scene, ray))) {
      report_ray("on the 10,000-box scene, the library, hook-free and brute force differ", i, ray);
      return false;
    }
  }
  std::fprintf(stderr,
               "scenetree-bench: gate passed: %d rays on %d rectangles, replicas = library = "
               "brute force (%d hit, %d start inside a rectangle)\n",
               kGateRays, kLargeSceneSize, hits, starts_inside);
  return true;
}

// ---------------------------------------------------------------------------

// One query benchmark: every ray of `rays` through `cast` per iteration.
template <class Cast>
void register_query(const std::string& name, std::span<const Ray> rays, Cast cast) {
  benchmark::RegisterBenchmark(name.c_str(), [rays, cast](benchmark::State& state) {
    run_query_loop(state, rays, cast);
  })->Unit(benchmark::kMillisecond);
}

void register_benchmarks(const Fixture& f) {
  const std::string objects = std::to_string(f.large_scene.objects.size());
  for (const KdSplitRule split : {KdSplitRule::sah, KdSplitRule::midpoint, KdSplitRule::median}) {
    const std::string name = "Build/kdtree_" + to_string(split) + "/" + objects;
    benchmark::RegisterBenchmark(name.c_str(), run_build, std::cref(f.large_scene), split)
        ->Unit(benchmark::kMillisecond);
  }

  const std::span<const Ray> all_rays(f.rays);
  const std::span<const Ray> few_rays = all_rays.first(kSlowQueryRays);
  const std::string all = std::to_string(all_rays.size());
  const std::string few = std::to_string(few_rays.size());
  const Scene& scene = f.large_scene;
  const TraversalOptions exact{.mode = TraversalMode::exact};
  const TraversalOptions exact_mailbox{.mode = TraversalMode::exact, .mailbox = true};
  const TraversalOptions lecture{.mode = TraversalMode::lecture};

  // The library's traversal, untraced (NullTracer), and its yardsticks.
  const auto library = [&scene](const KdTree& tree, TraversalOptions options) {
    return [&scene, &tree, options](const Ray& ray) { return tree.traverse(scene, ray, options); };
  };
  register_query("Query/kdtree_sah/exact/" + all, all_rays, library(f.sah_tree, exact));
  register_query("Query/kdtree_sah/exact_hookfree/" + all, all_rays, [&f](const Ray& ray) {
    return hook_free_exact_traverse<FixedStack>(f.sah_tree, f.large_scene, ray);
  });
  register_query("Query/kdtree_sah/exact_mailbox/" + all, all_rays,
                 library(f.sah_tree, exact_mailbox));
  register_query("Query/kdtree_sah/lecture/" + all, all_rays, library(f.sah_tree, lecture));
  register_query("Query/kdtree_midpoint/exact/" + all, all_rays, library(f.midpoint_tree, exact));
  register_query("Query/kdtree_median/exact/" + all, all_rays, library(f.median_tree, exact));

  // Ratios of two traversals, paired batch by batch so that the load of other
  // processes does not skew them.
  const auto paired = [all_rays](const std::string& name, auto first, auto second) {
    benchmark::RegisterBenchmark(name.c_str(), [all_rays, first, second](benchmark::State& state) {
      run_paired(state, all_rays, first, second);
    })->Unit(benchmark::kMillisecond);
  };
  // `stack_kind` is std::type_identity<HeapStack or FixedStack>: it names the Stack type.
  const auto hook_free = [](const KdTree& tree, const Scene& on, auto stack_kind) {
    return [&tree, &on](const Ray& ray) {
      return hook_free_exact_traverse<typename decltype(stack_kind)::type>(tree, on, ray);
    };
  };
  const auto library_copy = [exact](const KdTree& tree, const Scene& on, auto stack_kind) {
    return [&tree, &on, exact](const Ray& ray) {
      return library_copy_traverse<typename decltype(stack_kind)::type>(tree, on, ray, exact);
    };
  };
  constexpr std::type_identity<HeapStack> heap;
  constexpr std::type_identity<FixedStack> fixed;
  // The requirement: the untraced library traversal against the hook-free one.
  paired("Paired/kdtree_sah/exact_vs_hookfree/" + all, library(f.sah_tree, exact),
         hook_free(f.sah_tree, scene, fixed));
  // A scene whose tree fits in the L2 cache: the traversal's own instructions,
  // not memory, set the pace, so an overhead shows more.
  paired(
      "Paired/kdtree_sah/exact_vs_hookfree_10k_boxes/" + all,
      [&f, exact](const Ray& ray) { return f.small_sah_tree.traverse(f.small_scene, ray, exact); },
      hook_free(f.small_sah_tree, f.small_scene, fixed));
  // Where a difference comes from: the hooks alone (the library against its
  // own code without them), and the stack's storage.
  paired("Paired/kdtree_sah/exact_vs_library_copy/" + all, library(f.sah_tree, exact),
         library_copy(f.sah_tree, scene, fixed));
  paired("Paired/kdtree_sah/library_copy_heap_stack_vs_exact/" + all,
         library_copy(f.sah_tree, scene, heap), library(f.sah_tree, exact));
  paired("Paired/kdtree_sah/hookfree_heap_vs_fixed_stack/" + all,
         hook_free(f.sah_tree, scene, heap), hook_free(f.sah_tree, scene, fixed));

  // The recording tracer: a TraceRecorder per ray, as `scenetree trace` does.
  register_query("Query/kdtree_sah/exact_recording/" + few, few_rays, [&f, exact](const Ray& ray) {
    TraceRecorder recorder(f.large_scene, f.sah_model, ray, exact);
    const TraversalResult r = f.sah_tree.traverse(f.large_scene, ray, exact, recorder);
    benchmark::DoNotOptimize(recorder.steps().data());
    return r;
  });

  // For scale: brute force and the kD-tree on a scene a tenth the size.
  register_query("Query/brute/exact/" + few, few_rays, [&f](const Ray& ray) {
    const BruteForceHit truth = brute_force_closest_hit(f.small_scene, ray);
    TraversalResult r;
    r.hit = {truth.object, truth.t, {}};
    r.stats.object_tests = static_cast<int>(f.small_scene.objects.size());
    return r;
  });
  register_query("Query/kdtree_sah/exact_10k_boxes/" + few, few_rays, [&f, exact](const Ray& ray) {
    return f.small_sah_tree.traverse(f.small_scene, ray, exact);
  });
}

}  // namespace
}  // namespace scenetree::bench

int main(int argc, char** argv) {
  using namespace scenetree;
  using namespace scenetree::bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return EXIT_FAILURE;

  Fixture f;
  try {
    f.large_scene = make_rectangle_scene(kLargeSceneSize, kLargeSceneSeed);
    f.small_scene = make_rectangle_scene(kSmallSceneSize, kSmallSceneSeed);
    f.rays = make_rays(kRayCount, kRaySeed);
    f.sah_tree = KdTree::build(f.large_scene, build_options(KdSplitRule::sah));
    f.midpoint_tree = KdTree::build(f.large_scene, build_options(KdSplitRule::midpoint));
    f.median_tree = KdTree::build(f.large_scene, build_options(KdSplitRule::median));
    f.small_sah_tree = KdTree::build(f.small_scene, build_options(KdSplitRule::sah));
    f.sah_model = f.sah_tree.to_model(f.large_scene);
  } catch (const InputError& e) {
    std::fprintf(stderr, "scenetree-bench: building the workload: %s\n", e.message().c_str());
    return EXIT_FAILURE;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scenetree-bench: building the workload: %s\n", e.what());
    return EXIT_FAILURE;
  }

  if (!correctness_gate(f)) return EXIT_FAILURE;

  register_benchmarks(f);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return EXIT_SUCCESS;
}
