// scenetree trace SCENE (--tree TREE.json | --structure S [options]) [--ray ...]
//                 [--mode lecture|exact] [--mailbox] [-o TRACE.json] [--text]
#include <iostream>
#include <memory>

#include <scenetree/io/json_io.hpp>

#include "commands.hpp"
#include "common.hpp"

namespace scenetree::cli {
namespace {

struct TraceOptions {
  std::string scene;
  std::string output;
  bool text = false;
  std::string lang = "en";
  StructureArgs structure;
  TraversalArgs traversal;
};

int run_trace(const TraceOptions& options) {
  const Scene scene = load_scene(options.scene);
  const Structure structure = make_structure(scene, options.traversal.tree_path, options.structure);
  const Ray ray = select_ray(scene, options.scene, options.traversal.ray);
  const Trace trace = structure.trace(scene, ray, options.traversal.options());
  if (!options.output.empty() || !options.text)
    io::write_json_file(io::trace_to_json(trace), options.output.empty() ? "-" : options.output);
  if (options.text) std::cout << format_trace_table(trace, options.lang);
  return 0;
}

}  // namespace

Run register_trace(CLI::App& app) {
  auto options = std::make_shared<TraceOptions>();
  app.add_option("SCENE", options->scene, "The scene file")->required();
  app.add_option("-o,--output", options->output, "The trace file to write (stdout if none)")
      ->check(non_empty_path());
  app.add_flag("--text", options->text, "Print the steps as a readable table");
  app.add_option("--lang", options->lang, "Language of --text: en or cs")
      ->check(CLI::IsMember({"en", "cs"}));
  options->structure.add_to(app);
  options->traversal.add_to(app);
  return [options] { return run_trace(*options); };
}

}  // namespace scenetree::cli
