// scenetree scenegraph check GRAPH.json
// scenetree scenegraph eval GRAPH.json [-o OUT.json] [--trace TRACE.json]
//                           [--semantics scoped|sequential]
#include <iostream>
#include <memory>

#include <scenetree/core/error.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/scenegraph_io.hpp>
#include <scenetree/scenegraph/evaluation.hpp>

#include "commands.hpp"
#include "common.hpp"

namespace scenetree::cli {
namespace {

struct SceneGraphOptions {
  std::string graph;
  std::string output;
  std::string trace;
  std::string semantics;
};

struct LoadedGraph {
  std::string file;
  SceneGraph graph;
  std::vector<std::string> node_pointers;
};

LoadedGraph load_graph(const std::string& path) {
  const std::string file = path == "-" ? "<stdin>" : path;
  const io::json document = io::read_json_file(path);
  LoadedGraph loaded{file, {}, {}};
  loaded.graph = io::scenegraph_from_json(document, file, "", &loaded.node_pointers);
  return loaded;
}

// The evaluation file of 100,000 drawables is some 25 MB of JSON and takes
// seconds to write; the library's 1,000,000 would take minutes and gigabytes.
constexpr int kMaxDrawables = 100'000;

EvaluationOptions evaluation_options(const SceneGraphOptions& options) {
  EvaluationOptions e;
  e.max_drawables = kMaxDrawables;
  Semantics s;
  if (!options.semantics.empty() && parse_semantics(options.semantics, s)) e.semantics = s;
  return e;
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

int run_check(const SceneGraphOptions& options) {
  const LoadedGraph loaded = load_graph(options.graph);
  const SceneGraph& g = loaded.graph;
  // A graph that reads may still break a limit when its pointers multiply.
  Evaluation e;
  try {
    e = evaluate(g, evaluation_options(options));
  } catch (const SceneGraphError& error) {
    throw io::to_input_error(error, loaded.file, loaded.node_pointers);
  }
  std::size_t transforms = 0, shapes = 0, pointers = 0;
  for (const GraphNode& n : g.nodes()) {
    transforms += n.type == GraphNodeType::transform;
    shapes += n.type == GraphNodeType::shape;
    pointers += n.type == GraphNodeType::use;
  }
  std::cout << loaded.file << ": a valid scene graph: "
            << plural(static_cast<std::size_t>(g.size()), "node", "nodes") << " ("
            << plural(transforms, "transform", "transforms") << ", "
            << plural(shapes, "shape", "shapes") << ", " << plural(pointers, "pointer", "pointers")
            << "), " << to_string(e.semantics) << " semantics, "
            << plural(e.drawables.size(), "drawable", "drawables") << "\n";
  return 0;
}

int run_eval(const SceneGraphOptions& options) {
  const LoadedGraph loaded = load_graph(options.graph);
  Evaluation e;
  EvaluationTrace trace;
  try {
    e = options.trace.empty() ? evaluate(loaded.graph, evaluation_options(options))
                              : evaluate(loaded.graph, trace, evaluation_options(options));
  } catch (const SceneGraphError& error) {
    throw io::to_input_error(error, loaded.file, loaded.node_pointers);
  }
  io::write_json_file(io::evaluation_to_json(loaded.graph, e),
                      options.output.empty() ? "-" : options.output);
  if (!options.trace.empty())
    io::write_json_file(io::evaluation_trace_to_json(loaded.graph, e, trace), options.trace);
  return 0;
}

}  // namespace

Run register_scenegraph(CLI::App& app) {
  auto options = std::make_shared<SceneGraphOptions>();
  // Not require_subcommand: CLI11 would only say "A subcommand is required".
  app.require_subcommand(0, 1);
  CLI::App* check = app.add_subcommand("check", "Check a scene-graph file against every rule");
  check->add_option("GRAPH", options->graph, "The scene-graph file (- for stdin)")->required();

  CLI::App* eval = app.add_subcommand(
      "eval", "Evaluate a scene graph: every drawn shape with its world matrix and appearance");
  eval->add_option("GRAPH", options->graph, "The scene-graph file (- for stdin)")->required();
  eval->add_option("-o,--output", options->output, "The evaluation file to write (stdout if none)")
      ->check(non_empty_path());
  eval->add_option("--trace", options->trace,
                   "Also write the evaluation trace: one step per node entered and left")
      ->check(non_empty_path());
  eval->add_option("--semantics", options->semantics,
                   "Evaluate with these semantics instead of the file's: scoped or sequential")
      ->check(CLI::IsMember({"scoped", "sequential"}));

  return [options, check, eval] {
    if (check->parsed()) return run_check(*options);
    if (eval->parsed()) return run_eval(*options);
    throw InputError("", "",
                     "scenegraph: a command is required: check or eval (see scenetree "
                     "scenegraph --help)");
  };
}

}  // namespace scenetree::cli
