// scenetree build SCENE --structure S [options] [-o TREE.json]
#include <iostream>
#include <memory>

#include <scenetree/io/json_io.hpp>
#include <scenetree/trace/captions.hpp>

#include "commands.hpp"
#include "common.hpp"

namespace scenetree::cli {
namespace {

struct BuildOptions {
  std::string scene;
  std::string output;
  StructureArgs structure;
};

// What the scene's rays cost, on average (exact mode): the lecture's
// measure of a bounding volume in a hierarchy.
std::string per_ray_costs(const Structure& structure, const Scene& scene) {
  double volume_tests = 0;
  double nodes = 0;
  double bodies = 0;
  auto cast = [&](const auto& s) {
    for (const Ray& ray : scene.rays) {
      VolumeTestCounter counter;
      const TraversalResult r = s.traverse(scene, ray, {}, counter);
      volume_tests += counter.volume_tests;
      nodes += counter.nodes_visited;
      bodies += r.stats.object_tests;
    }
  };
  const auto* tree = structure.get_if<VolumeTree>();
  if (const auto* bvh = structure.get_if<Bvh>()) cast(*bvh);
  if (tree) cast(*tree);
  const double n = static_cast<double>(scene.rays.size());
  const auto average = [n](double total) { return captions::short_number(total / n, false); };
  return std::string("volume ") + (tree ? to_string(tree->kind()) : "aabb") + ", per ray (" +
         std::to_string(scene.rays.size()) + " rays): " + average(volume_tests) +
         " volume tests, " + average(nodes) + " nodes visited, " + average(bodies) + " body tests";
}

int run_build(const BuildOptions& options) {
  const Scene scene = load_scene(options.scene);
  const Structure structure = options.structure.build(scene);
  const TreeModel model = structure.to_model(scene);
  io::write_json_file(io::tree_to_json(model, scene),
                      options.output.empty() ? "-" : options.output);
  const auto* tree = structure.get_if<VolumeTree>();
  if (!options.output.empty()) {
    std::string stats = describe_stats(compute_stats(model, static_cast<int>(scene.objects.size())),
                                       model.structure);
    // A BVH bounded by other volumes sums their areas, not its boxes'.
    if (const std::size_t at = stats.find("box area");
        tree && tree->structure() == StructureKind::bvh && tree->kind() != VolumeTreeKind::aabb &&
        at != std::string::npos)
      stats.replace(at, 3, to_string(tree->kind()));
    std::cerr << options.structure.structure << ": " << stats << " -> " << options.output << "\n";
  }
  if (tree && tree->structure() != StructureKind::bvh && !options.output.empty())
    std::cerr << options.structure.structure << ": " << describe_children(volume_tree_stats(*tree))
              << "\n";
  if (!options.output.empty() && !scene.rays.empty() &&
      (tree || (options.structure.volume_option != nullptr &&
                options.structure.volume_option->count() > 0)))
    std::cerr << options.structure.structure << ": " << per_ray_costs(structure, scene) << "\n";
  return 0;
}

}  // namespace

Run register_build(CLI::App& app) {
  auto options = std::make_shared<BuildOptions>();
  app.add_option("SCENE", options->scene, "The scene file")->required();
  app.add_option("-o,--output", options->output, "The tree file to write (stdout if none)")
      ->check(non_empty_path());
  options->structure.add_to(app);
  return [options] { return run_build(*options); };
}

}  // namespace scenetree::cli
