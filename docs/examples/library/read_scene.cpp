// Reads a scene file, builds its kD-tree and writes the trace of ray 0, as
// `scenetree trace SCENE --structure kdtree -o trace.json` does.
#include <cstdio>

#include <scenetree/io/json_io.hpp>
#include <scenetree/structures/kdtree.hpp>

int main(int argc, char** argv) {
  using namespace scenetree;
  if (argc != 3) return 2;
  try {
    const Scene scene = io::scene_from_json(io::read_json_file(argv[1]), argv[1]);
    if (scene.rays.empty()) return 2;
    const KdTree tree = KdTree::build(scene, {.max_depth = 8, .max_objects = 1});
    const Trace trace = record_trace(tree, StructureKind::kdtree, scene, scene.rays[0], {});
    io::write_json_file(io::trace_to_json(trace), argv[2]);
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.message().c_str());
    return 2;
  }
}
