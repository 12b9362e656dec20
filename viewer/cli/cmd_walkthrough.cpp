// scenetree walkthrough (EXERCISE.json | SCENE [--tree T | --structure S ...]) -o DIR
#include <iostream>
#include <memory>

#include <scenetree/core/error.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/io/json_io.hpp>

#include "commands.hpp"
#include "common.hpp"

namespace scenetree::cli {
namespace {

struct WalkthroughOptions {
  std::string input;
  std::string output;
  bool png = false;
  StructureArgs structure;
  TraversalArgs traversal;
  ThemeArgs theme;
};

/// Casts the exercise's ray through its tree (or one built by its params);
/// the command line's --mode, --mailbox and --ray win over the exercise's.
Trace exercise_trace(const io::Exercise& ex, const TraversalArgs& args) {
  const Structure structure = [&] {
    if (ex.tree)
      return structure_from_model(*ex.tree, ex.scene, ex.leaf_objects_given, ex.tree_file);
    StructureArgs build;
    build.structure = io::structure_of(ex);
    build.max_depth = ex.params.max_depth;
    build.max_objects = ex.params.max_objects;
    build.split = ex.params.split;
    build.method = ex.params.method;
    if (ex.params.nx > 0)
      build.cells = std::to_string(ex.params.nx) + "," + std::to_string(ex.params.ny);
    return build.build(ex.scene);
  }();
  TraversalOptions options{ex.params.mode, ex.params.mailbox};
  if (args.mode_option && args.mode_option->count()) options.mode = args.options().mode;
  if (args.mailbox_option && args.mailbox_option->count()) options.mailbox = args.mailbox;
  const bool ray_given = args.ray_option && args.ray_option->count();
  if (!ray_given && ex.scene.rays.empty())
    throw InputError(ex.scene_file, ex.scene_file == ex.file ? "/scene/rays" : "/rays",
                     "the exercise's scene has no rays; give one with --ray ox,oy,dx,dy");
  const Ray ray = ray_given ? select_ray(ex.scene, ex.scene_file, args.ray)
                            : ex.scene.rays.at(static_cast<std::size_t>(ex.ray));
  return structure.trace(ex.scene, ray, options);
}

int run_walkthrough(const WalkthroughOptions& options) {
  const io::json document = io::read_json_file(options.input);
  const render::Theme theme = options.theme.theme();
  Trace trace;
  std::string title;
  if (io::format_of(document) == io::kExerciseFormat) {
    const io::Exercise ex = io::read_exercise(options.input);
    if (io::is_scenegraph_kind(ex.kind))
      throw InputError(options.input, "/kind",
                       "a scene-graph exercise steps through its evaluation: scenetree scenegraph "
                       "walkthrough " +
                           ex.graph_file + " -o OUT.html");
    trace = exercise_trace(ex, options.traversal);
    title = ex.id + ": " + (theme.language == "cs" ? ex.title.cs : ex.title.en);
  } else {
    const Scene scene = io::scene_from_json(document, options.input);
    const Structure structure =
        make_structure(scene, options.traversal.tree_path, options.structure);
    const Ray ray = select_ray(scene, options.input, options.traversal.ray);
    trace = structure.trace(scene, ray, options.traversal.options());
    title = scene.name.empty() ? options.input : scene.name;
  }
  write_walkthrough(trace, theme, options.output, title, options.png);
  std::cerr << "walkthrough: " << trace.steps.size() << " steps -> " << options.output
            << "/index.html, walkthrough.pdf, trace.json, frames/\n";
  return 0;
}

}  // namespace

Run register_walkthrough(CLI::App& app) {
  auto options = std::make_shared<WalkthroughOptions>();
  app.add_option("INPUT", options->input, "An exercise file, or a scene file")->required();
  app.add_option("-o,--output", options->output, "The folder to write")
      ->check(non_empty_path())
      ->required();
  app.add_flag("--png", options->png, "Also write each frame as PNG");
  options->structure.add_to(app);
  options->traversal.add_to(app);
  options->theme.add_with_figure_only_to(app);
  return [options] { return run_walkthrough(*options); };
}

}  // namespace scenetree::cli
