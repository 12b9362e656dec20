// Records every step of the lecture-mode traversal and prints it.
#include <cstdio>

#include <scenetree/structures/kdtree.hpp>
#include <scenetree/trace/trace.hpp>

int main() {
  using namespace scenetree;
  Scene scene;
  scene.objects = {{"A", Rect{{3, 6}, {14, 8}}}, {"B", Circle{{9.5, 5}, 0.6}}};
  scene.bounds = Rect{{0, 0}, {16, 10}};
  const KdTree tree = KdTree::build(scene, {.max_depth = 1, .split = KdSplitRule::midpoint});
  const Ray ray{{1, 1}, {1, 0.5}};

  const Trace trace =
      record_trace(tree, StructureKind::kdtree, scene, ray, {.mode = TraversalMode::lecture});
  for (const TraceStep& step : trace.steps)
    std::printf("%d %s: %s\n", step.index, to_string(step.action).c_str(), step.caption.en.c_str());
  std::printf("\n%s", format_trace_table(trace).c_str());
  if (trace.exact_result && trace.exact_result->object != trace.result.object)
    std::printf("the lecture's rule answers %s, the closest hit is %s\n",
                scene.objects[trace.result.object].id.c_str(),
                scene.objects[trace.exact_result->object].id.c_str());
}
