// scenetree render INPUT.json -o OUT.(svg|pdf|png) [--format F] [--frames DIR]
// Draws a scene, a tree (with --scene) or a trace; a trace gives one PDF page
// per step, or one file per step with --frames.
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>

#include <scenetree/core/error.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/json_reader.hpp>

#include "commands.hpp"
#include "common.hpp"

namespace scenetree::cli {
namespace {

struct RenderOptions {
  std::string input;
  std::string output;
  std::string frames;
  std::string frame_format = "svg";
  std::string format;  ///< --format: when the output's name does not say it
  std::string scene;
  int step = -1;
  ThemeArgs theme;
};

int run_render(const RenderOptions& options) {
  if (options.output.empty() && options.frames.empty())
    throw InputError("-o", "", "give an output file (-o OUT.svg|pdf|png) or --frames DIR");
  const render::Theme theme = options.theme.theme();
  const io::json document = io::read_json_file(options.input);
  const std::string format = io::format_of(document);
  const FigureOutput output(options.output, options.format);  // checks the name early
  // Everything is checked before anything is written.
  if (format == io::kSceneFormat || format == io::kTreeFormat) {
    if (!options.frames.empty())
      throw InputError("--frames", "", "frames are made from a trace file");
    if (options.step >= 0) throw InputError("--step", "", "steps are drawn from a trace file");
    if (options.output.empty())
      throw InputError("-o", "", "give an output file (-o OUT.svg|pdf|png)");
  }

  if (format == io::kSceneFormat) {
    const Scene scene = io::scene_from_json(document, options.input);
    render::render_scene(scene, theme, output.path());
    output.commit();
    return 0;
  }
  if (format == io::kTreeFormat) {
    if (options.scene.empty())
      throw InputError(options.input, "",
                       "a tree file is drawn over its scene: add --scene SCENE.json");
    const Scene scene = load_scene(options.scene);
    const Structure structure = make_structure(scene, options.input, {});
    render::render_tree(scene, structure.to_model(scene), theme, output.path());
    output.commit();
    return 0;
  }
  if (format == io::kTraceFormat && document.is_object() && document.contains("structure") &&
      document["structure"] == "scenegraph") {
    const int code = render_scenegraph_trace(document, options.input, output.path(), options.step,
                                             options.frames, options.frame_format, theme);
    output.commit();
    return code;
  }
  if (format == io::kTraceFormat) {
    const Trace trace = io::trace_from_json(document, options.input);
    const int count = static_cast<int>(trace.steps.size());
    if (count == 0)
      throw InputError(options.input, "/steps", "a trace has at least one step, this one has none");
    if (options.step > count)
      throw InputError("--step", "",
                       "the trace has " + std::to_string(count) + " steps (1 to " +
                           std::to_string(count) + "), there is no step " +
                           std::to_string(options.step));
    if (!options.frames.empty()) {
      create_directories(options.frames);
      for (int i = 0; i < count; ++i) {
        const std::string name = render::step_file_stem(i + 1, count) + "." + options.frame_format;
        render::render_step(trace, i, theme,
                            (std::filesystem::path(options.frames) / name).string());
      }
    }
    if (!output.empty()) {
      if (render::format_for_path(output.path()) == render::Format::pdf && options.step < 0) {
        render::render_trace_pdf(trace, theme, output.path());
      } else {
        const int step = options.step < 0 ? count - 1 : options.step - 1;
        render::render_step(trace, step, theme, output.path());
      }
      output.commit();
    }
    return 0;
  }
  if (!document.is_object())
    throw InputError(
        options.input, "",
        "expected a scene, tree or trace file (a JSON object), got " + io::describe(document));
  if (!document.contains("format"))
    throw InputError(options.input, "",
                     "missing member \"format\" (expected a scene, tree or trace file)");
  if (format.empty())
    throw InputError(options.input, "/format",
                     "expected a string naming a scene, tree or trace format, got " +
                         io::describe(document["format"]));
  throw InputError(
      options.input, "/format",
      "cannot draw a " + io::quote(format) + " file (expected a scene, tree or trace)");
}

}  // namespace

Run register_render(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  app.add_option("INPUT", options->input, "A scene, tree or trace file")->required();
  app.add_option("-o,--output", options->output,
                 "OUT.svg, OUT.pdf or OUT.png; any name with --format; - for standard output")
      ->check(non_empty_path());
  app.add_option("--format", options->format,
                 "svg, pdf or png, when the output's name does not say it (-o - writes SVG "
                 "unless told)")
      ->check(CLI::IsMember(figure_formats()));
  app.add_option("--frames", options->frames,
                 "Write one file per step of a trace into this folder");
  app.add_option("--frame-format", options->frame_format, "Format of --frames: svg, png or pdf")
      ->check(CLI::IsMember({"svg", "png", "pdf"}));
  app.add_option("--scene", options->scene, "The scene of a tree file");
  app.add_option("--step", options->step,
                 "Draw step N of a trace, counted from 1 as the frames are (default: all "
                 "pages of a PDF, else the last)")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()));
  options->theme.add_with_figure_only_to(app);
  return [options] { return run_render(*options); };
}

}  // namespace scenetree::cli
