// Time and memory at the limits of docs/limits.md: each reader given the
// largest input it accepts, and what the commands then do with it (a build
// over the most objects, an evaluation of the most drawables). Not a timed
// test: docs/limits.md lists its figures.
//
//   scenetree-limits-bench --benchmark_counters_tabular=true
//
// peak_MiB is the most memory held at once by the benchmark's operator new
// (the input text included), per iteration.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <string>

#include <scenetree/grade/submission.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/scenegraph_io.hpp>
#include <scenetree/scenegraph/evaluation.hpp>
#include <scenetree/structures/registry.hpp>

namespace {

std::atomic<std::size_t> g_live{0};
std::atomic<std::size_t> g_peak{0};

void* allocate(std::size_t size) {
  void* p = std::malloc(size + sizeof(std::max_align_t));
  if (!p) throw std::bad_alloc();
  *static_cast<std::size_t*>(p) = size;
  const std::size_t live = g_live.fetch_add(size) + size;
  std::size_t peak = g_peak.load();
  while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {
  }
  return static_cast<char*>(p) + sizeof(std::max_align_t);
}
void release(void* p) noexcept {
  if (!p) return;
  char* base = static_cast<char*>(p) - sizeof(std::max_align_t);
  g_live.fetch_sub(*reinterpret_cast<std::size_t*>(base));
  std::free(base);
}

}  // namespace

void* operator new(std::size_t size) {
  return allocate(size);
}
void* operator new[](std::size_t size) {
  return allocate(size);
}
void operator delete(void* p) noexcept {
  release(p);
}
void operator delete[](void* p) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  release(p);
}

namespace scenetree::bench {
namespace {

constexpr double kMiB = 1024.0 * 1024.0;

// Starts the memory count of one measurement at what is held now.
void reset_peak() {
  g_peak.store(g_live.load());
}
void report(benchmark::State& state, std::size_t input_bytes, std::size_t base) {
  state.counters["input_MiB"] = static_cast<double>(input_bytes) / kMiB;
  state.counters["peak_MiB"] = static_cast<double>(g_peak.load() - base) / kMiB;
}

// A scene of n unit boxes on a grid, as `scenetree build` reads it.
std::string scene_text(int n) {
  std::string text =
      "{\"format\": \"scenetree/scene@1\", \"bounds\": [0, 0, 2000, 2000], \"objects\": [";
  for (int i = 0; i < n; ++i) {
    const int x = (i % 1000) * 2;
    const int y = (i / 1000) * 2;
    if (i) text += ',';
    text += "{\"id\": \"o" + std::to_string(i) + "\", \"rect\": [" + std::to_string(x) + ", " +
            std::to_string(y) + ", " + std::to_string(x + 1) + ", " + std::to_string(y + 1) + "]}";
  }
  return text + "], \"rays\": [{\"origin\": [-1, 0.5], \"direction\": [1, 0.001]}]}";
}

const std::string& largest_scene() {
  static const std::string text = scene_text(1'000'000);  // kMaxArrayLength objects
  return text;
}

void ReadScene(benchmark::State& state) {
  const std::string& text = largest_scene();
  const std::size_t base = g_live.load();
  for (auto _ : state) {
    reset_peak();
    const Scene scene = io::scene_from_json(io::parse_json(text, "s.json"), "s.json");
    benchmark::DoNotOptimize(scene.objects.size());
  }
  report(state, text.size(), base);
  state.counters["objects"] = 1'000'000;
}
BENCHMARK(ReadScene)->Unit(benchmark::kMillisecond)->Iterations(1);

void BuildAtLimit(benchmark::State& state) {
  const auto kind = static_cast<StructureKind>(state.range(0));
  const Scene scene = io::scene_from_json(io::parse_json(largest_scene(), "s.json"), "s.json");
  const std::size_t base = g_live.load();
  for (auto _ : state) {
    reset_peak();
    const Structure s = build_structure(kind, scene);
    const io::json tree = io::tree_to_json(s.to_model(scene), scene);
    benchmark::DoNotOptimize(tree.size());
  }
  report(state, 0, base);
  state.SetLabel(to_string(kind));
}
BENCHMARK(BuildAtLimit)
    ->Arg(static_cast<int>(StructureKind::kdtree))
    ->Arg(static_cast<int>(StructureKind::quadtree))
    ->Arg(static_cast<int>(StructureKind::bvh))
    ->Arg(static_cast<int>(StructureKind::grid))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void ReadTree(benchmark::State& state) {
  // The tree file of a BVH over the largest scene (a million leaves' object
  // lists), read back and made a structure, as `render TREE --scene` does.
  const Scene scene = io::scene_from_json(io::parse_json(largest_scene(), "s.json"), "s.json");
  const Structure built = build_structure(StructureKind::bvh, scene);
  const std::string text = io::to_pretty_json(io::tree_to_json(built.to_model(scene), scene));
  const std::size_t base = g_live.load();
  for (auto _ : state) {
    reset_peak();
    std::vector<bool> given;
    const TreeModel tree =
        io::tree_from_json(io::parse_json(text, "t.json"), scene, "t.json", "", &given);
    const Structure s = structure_from_model(tree, scene, given);
    benchmark::DoNotOptimize(tree.nodes.size());
  }
  report(state, text.size(), base);
}
BENCHMARK(ReadTree)->Unit(benchmark::kMillisecond)->Iterations(1);

void ReadSubmission(benchmark::State& state) {
  // 2000 steps (kMaxSteps), each naming a stack of about 100 nodes: close to 1 MiB.
  std::string text = "student limits\n";
  std::string stack;
  for (int i = 0; i < 200; ++i) stack += " n" + std::to_string(i);
  for (std::size_t i = 0; i < grade::kMaxSteps; ++i)
    text += "1: both; stack" + stack.substr(0, 480) + "\n";
  text += "result C\n";
  const std::size_t base = g_live.load();
  for (auto _ : state) {
    reset_peak();
    const grade::Submission sub = grade::parse_submission(text, "s.txt");
    benchmark::DoNotOptimize(sub.steps.size());
  }
  report(state, text.size(), base);
  state.counters["steps"] = static_cast<double>(grade::kMaxSteps);
}
BENCHMARK(ReadSubmission)->Unit(benchmark::kMillisecond)->Iterations(3);

void SceneGraphAtLimit(benchmark::State& state) {
  // A flat group of 999,999 shapes (the root's children are one array:
  // kMaxArrayLength), read, checked and evaluated as `scenegraph check` does.
  std::string text =
      "{\"format\": \"scenetree/scenegraph@1\", \"root\": {\"type\": \"group\", \"id\": \"r\", "
      "\"children\": [";
  for (int i = 0; i < 999'999; ++i) {
    if (i) text += ',';
    text += "{\"type\": \"shape\", \"id\": \"s" + std::to_string(i) + "\", \"rect\": [0, 0, 1, 1]}";
  }
  text += "]}}";
  const std::size_t base = g_live.load();
  for (auto _ : state) {
    reset_peak();
    const SceneGraph graph = io::scenegraph_from_json(io::parse_json(text, "g.json"), "g.json");
    const Evaluation e = evaluate(graph, {.semantics = std::nullopt, .max_drawables = 1'000'000});
    benchmark::DoNotOptimize(e);
  }
  report(state, text.size(), base);
  state.counters["nodes"] = 1'000'000;
}
BENCHMARK(SceneGraphAtLimit)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace scenetree::bench

BENCHMARK_MAIN();
