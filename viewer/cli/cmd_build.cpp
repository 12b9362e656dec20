// scenetree build SCENE --structure S [options] [-o TREE.json]
#include <iostream>
#include <memory>

#include <scenetree/io/json_io.hpp>

#include "commands.hpp"
#include "common.hpp"

namespace scenetree::cli {
namespace {

struct BuildOptions {
  std::string scene;
  std::string output;
  StructureArgs structure;
};

int run_build(const BuildOptions& options) {
  const Scene scene = load_scene(options.scene);
  const Structure structure = options.structure.build(scene);
  const TreeModel model = structure.to_model(scene);
  io::write_json_file(io::tree_to_json(model, scene),
                      options.output.empty() ? "-" : options.output);
  if (!options.output.empty())
    std::cerr << options.structure.structure << ": "
              << describe_stats(compute_stats(model, static_cast<int>(scene.objects.size())),
                                model.structure)
              << " -> " << options.output << "\n";
  if (const auto* tree = std::get_if<VolumeTree>(&structure.value); tree && !options.output.empty())
    std::cerr << options.structure.structure << ": " << describe_children(volume_tree_stats(*tree))
              << "\n";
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
