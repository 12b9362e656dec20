// What the subcommands share: reading the inputs, building the structure,
// choosing the ray, writing files.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <scenetree/core/scene.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/render/render.hpp>
#include <scenetree/structures/kdtree.hpp>
#include <scenetree/trace/trace.hpp>

namespace scenetree::cli {

/// The build options of `build`, `trace` and `walkthrough`.
struct StructureArgs {
  std::string structure = "kdtree";
  int max_depth = 8;
  int max_objects = 1;
  std::string split = "midpoint";

  void add_to(CLI::App& app);
  KdBuildOptions kd_options() const;
};

/// The traversal options of `trace` and `walkthrough`.
struct TraversalArgs {
  std::string tree_path;
  std::string ray = "0";
  std::string mode = "exact";
  bool mailbox = false;
  CLI::Option* mode_option = nullptr;
  CLI::Option* mailbox_option = nullptr;
  CLI::Option* ray_option = nullptr;

  void add_to(CLI::App& app);
  TraversalOptions options() const;
};

/// The look of frames: a theme file and the caption language.
struct ThemeArgs {
  std::string theme_path;
  std::string lang;

  void add_to(CLI::App& app);
  render::Theme theme() const;
};

/// For -o and other paths: an empty one is a mistake (it would write into
/// the working directory, or to stdout), not a choice.
const CLI::Validator& non_empty_path();

Scene load_scene(const std::string& path);
/// The structure over the scene: read from a tree file, or built.
KdTree make_kdtree(const Scene& scene, const std::string& tree_path, const StructureArgs& args);
/// "I" (the scene's ray number I) or "ox,oy,dx,dy".
Ray select_ray(const Scene& scene, const std::string& scene_file, const std::string& ray_arg);
/// The stats line that `build` prints.
std::string describe_stats(const TreeStats& stats);

void create_directories(const std::string& dir);
void write_text_file(const std::string& path, const std::string& text);

/// The files of a walkthrough: frames/step-NN.svg, walkthrough.pdf,
/// trace.json and index.html.
void write_walkthrough(const Trace& trace, const render::Theme& theme, const std::string& dir,
                       const std::string& title, bool png_frames);

/// The exercise files shipped with scenetree, compiled in (`demo` uses KD1).
io::Exercise builtin_exercise(const std::string& id);
/// A built-in exercise by id (KD1), or an exercise file by path.
io::Exercise load_exercise(const std::string& arg);

}  // namespace scenetree::cli
