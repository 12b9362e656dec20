// scenetree scenegraph check GRAPH.json
// scenetree scenegraph eval GRAPH.json [-o OUT.json] [--trace TRACE.json]
//                           [--semantics scoped|sequential]
// scenetree scenegraph render GRAPH.json -o OUT.(svg|png|pdf) [--step N | --frames]
//                           [--view overview|scene|graph] [--lang cs] [--semantics ...]
// scenetree scenegraph walkthrough GRAPH.json -o (OUT.html | DIR) [--lang cs] [--semantics ...]
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <system_error>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/scenegraph_notation.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/scenegraph_io.hpp>
#include <scenetree/render/scenegraph.hpp>
#include <scenetree/scenegraph/evaluation.hpp>

#include "commands.hpp"
#include "common.hpp"
#include "player.hpp"

namespace scenetree::cli {
namespace {

struct SceneGraphOptions {
  std::string graph;
  std::string output;
  std::string trace;
  std::string semantics;
  int step = -1;
  bool frames = false;
  std::string view = "overview";
  std::string format;  ///< render --format: when the output's name does not say it
  ThemeArgs theme;
};

struct LoadedGraph {
  std::string file;
  SceneGraph graph;
  std::vector<std::string> node_pointers;
};

// A scenegraph@1 file, or the text notation that students write
// (docs/notation.md, "Scene graphs"): its errors give the line and column.
LoadedGraph load_graph(const std::string& path) {
  const std::string file = path == "-" ? "<stdin>" : path;
  const std::string text = io::read_text_file(path);
  LoadedGraph loaded{file, {}, {}};
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] != '{' && grade::is_scenegraph_text(text)) {
    const grade::Submission sub = grade::scenegraph_submission_from_text(text, file);
    if (sub.graph.is_null())
      throw InputError(file, "line 1, column 1",
                       "no scene graph: the notation's graph is one node a line "
                       "(docs/notation.md, \"Scene graphs\")");
    loaded.graph = io::scenegraph_from_json(sub.graph, file, "", &loaded.node_pointers);
    return loaded;
  }
  const io::json document = io::parse_json(text, file);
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

struct Evaluated {
  LoadedGraph loaded;
  Evaluation evaluation;
  EvaluationTrace trace;
};

Evaluated evaluate_traced(const SceneGraphOptions& options) {
  Evaluated out{load_graph(options.graph), {}, {}};
  try {
    out.evaluation = evaluate(out.loaded.graph, out.trace, evaluation_options(options));
  } catch (const SceneGraphError& error) {
    throw io::to_input_error(error, out.loaded.file, out.loaded.node_pointers);
  }
  return out;
}

// OUT-01.svg, OUT-02.svg, ...: the frames beside OUT, numbered from 1 as
// their headers are (a PDF takes them as pages).
std::string frame_path(const std::string& output, int index, int count) {
  const std::filesystem::path out(output);
  const std::string number = render::step_file_stem(index + 1, count).substr(4);  // "-01"
  return (out.parent_path() / (out.stem().string() + number + out.extension().string())).string();
}

int run_render(const SceneGraphOptions& options) {
  const render::Theme theme = options.theme.theme();
  // One file (a figure, a step, every step as PDF pages) may go anywhere,
  // standard output included; frames as SVG or PNG files are named after -o.
  const FigureOutput output(options.output, options.format);
  const render::Format format = render::format_for_path(output.path());
  if (options.frames && format != render::Format::pdf && output.path() != options.output)
    throw InputError("-o", "",
                     "--frames as " + std::string(format == render::Format::png ? "png" : "svg") +
                         " writes a file per step, named after -o: give OUT.svg or OUT.png "
                         "(or --format pdf for one file)");
  if (options.frames && options.step >= 0)
    throw InputError("--frames", "", "give --step N or --frames, not both");
  const Evaluated e = evaluate_traced(options);
  const int count = static_cast<int>(e.trace.steps.size());
  if (options.step > count)
    throw InputError("--step", "",
                     "the evaluation has " + std::to_string(count) + " steps (1 to " +
                         std::to_string(count) + "), there is no step " +
                         std::to_string(options.step));
  const SceneGraph& graph = e.loaded.graph;
  if (options.step >= 0) {
    render::render_evaluation_step(graph, e.evaluation, e.trace, options.step - 1, theme,
                                   output.path());
    output.commit();
  } else if (options.frames && format == render::Format::pdf) {
    render::render_evaluation_pdf(graph, e.evaluation, e.trace, theme, output.path());
    output.commit();
  } else if (options.frames) {
    for (int i = 0; i < count; ++i)
      render::render_evaluation_step(graph, e.evaluation, e.trace, i, theme,
                                     frame_path(options.output, i, count));
    std::cerr << "scenegraph render: " << count << " frames -> "
              << frame_path(options.output, 0, count) << " ...\n";
  } else {
    const render::GraphView view = options.view == "scene"   ? render::GraphView::scene
                                   : options.view == "graph" ? render::GraphView::graph
                                                             : render::GraphView::overview;
    render::render_scenegraph(graph, e.evaluation, view, theme, output.path());
    output.commit();
  }
  return 0;
}

// -o names the page; a name without an extension, or a folder that exists,
// is a folder as for `scenetree walkthrough -o DIR`: DIR/index.html and
// DIR/trace.json. Empty when -o names the page itself.
std::filesystem::path walkthrough_folder(const std::string& output) {
  const std::filesystem::path out(output);
  std::error_code error;
  if (std::filesystem::is_directory(out, error) || !out.has_extension()) return out;
  return {};
}

int run_walkthrough(const SceneGraphOptions& options) {
  const render::Theme theme = options.theme.theme();
  const Evaluated e = evaluate_traced(options);
  const SceneGraph& graph = e.loaded.graph;
  const std::filesystem::path folder = walkthrough_folder(options.output);
  if (!folder.empty()) create_directories(folder.string());
  // Every frame in both languages, drawn into a scratch folder beside the page.
  const std::filesystem::path out =
      folder.empty() ? std::filesystem::path(options.output) : folder / "index.html";
  const std::filesystem::path scratch =
      out.parent_path() / (".scenetree-" + out.filename().string() + "-frames");
  struct Remove {  // the scratch folder goes, also when drawing fails
    std::filesystem::path path;
    ~Remove() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  } remove_scratch{scratch};
  create_directories(scratch.string());
  std::vector<PlayerFrame> frames;
  std::vector<Caption> captions;
  const int count = static_cast<int>(e.trace.steps.size());
  for (int i = 0; i < count; ++i) {
    PlayerFrame frame;
    for (const char* lang : {"en", "cs"}) {
      render::Theme t = theme;
      t.language = lang;
      const std::string path = (scratch / (std::string(lang) + ".svg")).string();
      render::render_evaluation_step(graph, e.evaluation, e.trace, i, t, path);
      (std::string(lang) == "en" ? frame.en : frame.cs) = io::read_text_file(path);
    }
    frames.push_back(std::move(frame));
    const EvaluationCaption& c = e.trace.steps[static_cast<std::size_t>(i)].caption;
    captions.push_back({c.en, c.cs});
  }
  const io::json trace_json = io::evaluation_trace_to_json(graph, e.evaluation, e.trace);
  const std::string title = graph.name().empty() ? e.loaded.file : graph.name();
  write_text_file(out.string(), player_html(captions, trace_json, frames, title, theme.language));
  if (!folder.empty()) io::write_json_file(trace_json, (folder / "trace.json").string());
  std::cerr << "scenegraph walkthrough: " << count << " steps -> " << out.string() << "\n";
  return 0;
}

}  // namespace

int render_scenegraph_trace(const io::json& document, const std::string& file,
                            const std::string& output, int step, const std::string& frames_dir,
                            const std::string& frame_format, const render::Theme& theme) {
  if (!document.contains("graph"))
    throw InputError(file, "", "a scene-graph trace embeds its graph: missing member \"graph\"");
  std::vector<std::string> pointers;
  const SceneGraph graph = io::scenegraph_from_json(document["graph"], file, "/graph", &pointers);
  EvaluationOptions options;
  options.max_drawables = kMaxDrawables;
  Semantics semantics = graph.semantics();
  if (document.contains("semantics")) {
    const io::json& s = document["semantics"];
    if (!s.is_string() || !parse_semantics(s.get<std::string>(), semantics))
      throw InputError(file, "/semantics", "expected \"scoped\" or \"sequential\"");
  }
  options.semantics = semantics;
  EvaluationTrace trace;
  Evaluation evaluation;
  try {
    evaluation = evaluate(graph, trace, options);
  } catch (const SceneGraphError& error) {
    throw io::to_input_error(error, file, pointers);
  }
  const int count = static_cast<int>(trace.steps.size());
  if (step > count)
    throw InputError("--step", "",
                     "the trace has " + std::to_string(count) + " steps (1 to " +
                         std::to_string(count) + "), there is no step " + std::to_string(step));
  if (!frames_dir.empty()) {
    create_directories(frames_dir);
    for (int i = 0; i < count; ++i) {
      const std::string name = render::step_file_stem(i + 1, count) + "." + frame_format;
      render::render_evaluation_step(graph, evaluation, trace, i, theme,
                                     (std::filesystem::path(frames_dir) / name).string());
    }
  }
  if (!output.empty()) {
    if (render::format_for_path(output) == render::Format::pdf && step < 0)
      render::render_evaluation_pdf(graph, evaluation, trace, theme, output);
    else
      render::render_evaluation_step(graph, evaluation, trace, step < 0 ? count - 1 : step - 1,
                                     theme, output);
  }
  return 0;
}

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

  CLI::App* draw = app.add_subcommand(
      "render", "Draw the graph and its evaluated scene, one evaluation step, or all steps");
  draw->add_option("GRAPH", options->graph, "The scene-graph file (- for stdin)")->required();
  draw->add_option("-o,--output", options->output,
                   "OUT.svg, OUT.png or OUT.pdf; any name with --format; - for standard output")
      ->check(non_empty_path())
      ->required();
  draw->add_option("--format", options->format,
                   "svg, pdf or png, when the output's name does not say it (-o - writes SVG "
                   "unless told)")
      ->check(CLI::IsMember(figure_formats()));
  draw->add_option("--step", options->step,
                   "Draw this evaluation step (1 = the start, as the frames number them)")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()));
  draw->add_flag("--frames", options->frames,
                 "Every evaluation step: one page each of a PDF, else OUT-01.svg, OUT-02.svg, ...");
  draw->add_option("--view", options->view,
                   "Without --step or --frames: overview (diagram and scene), scene or graph")
      ->check(CLI::IsMember({"overview", "scene", "graph"}));
  draw->add_option("--semantics", options->semantics,
                   "Evaluate with these semantics instead of the file's: scoped or sequential")
      ->check(CLI::IsMember({"scoped", "sequential"}));
  options->theme.add_with_figure_only_to(*draw);

  CLI::App* walk = app.add_subcommand(
      "walkthrough", "Write a page that steps through the evaluation (frames in en and cs)");
  walk->add_option("GRAPH", options->graph, "The scene-graph file (- for stdin)")->required();
  walk->add_option("-o,--output", options->output,
                   "The HTML page to write, or a folder (a name without an extension) for "
                   "index.html and trace.json")
      ->check(non_empty_path())
      ->required();
  walk->add_option("--semantics", options->semantics,
                   "Evaluate with these semantics instead of the file's: scoped or sequential")
      ->check(CLI::IsMember({"scoped", "sequential"}));
  options->theme.add_with_figure_only_to(*walk);

  return [options, check, eval, draw, walk] {
    if (check->parsed()) return run_check(*options);
    if (eval->parsed()) return run_eval(*options);
    if (draw->parsed()) return run_render(*options);
    if (walk->parsed()) return run_walkthrough(*options);
    throw InputError("", "",
                     "scenegraph: a command is required: check, eval, render or walkthrough (see "
                     "scenetree scenegraph --help)");
  };
}

}  // namespace scenetree::cli
