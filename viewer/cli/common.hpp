// What the subcommands share: reading the inputs, building the structure,
// choosing the ray, writing files.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <CLI/CLI.hpp>

#include <scenetree/core/scene.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/render/render.hpp>
#include <scenetree/structures/registry.hpp>
#include <scenetree/trace/trace.hpp>

namespace scenetree::cli {

/// The build options of `build`, `trace` and `walkthrough`, as typed; the
/// registry's names and options are made of them here.
struct StructureArgs {
  std::string structure = "kdtree";
  int max_depth = 8;
  int max_objects = 1;
  std::string split = "midpoint";
  std::string method = "bottom-up";
  std::string cells;  ///< grid: "NX,NY"; empty: chosen from the object count
  double density = 2.0;
  int candidates = 64;          ///< bsp: candidate lines weighed per node
  int leaf_edges = 3;           ///< circletree, obbtree: fewer edges make a leaf
  std::string volume = "aabb";  ///< bvh: aabb, circle, obb or kdop8
  CLI::Option* max_depth_option = nullptr;
  CLI::Option* volume_option = nullptr;

  void add_to(CLI::App& app);
  StructureKind kind() const;
  StructureOptions options() const;
  /// Builds args.structure over the scene.
  Structure build(const Scene& scene) const;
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

/// The look of frames: a theme file, the caption language and, for the
/// commands that draw step frames, --figure-only.
struct ThemeArgs {
  std::string theme_path;
  std::string lang;
  bool figure_only = false;

  /// --theme and --lang.
  void add_to(CLI::App& app);
  /// --theme, --lang and --figure-only (the theme's "figure_only"): for the
  /// commands that draw the step frames of a traversal or an evaluation.
  void add_with_figure_only_to(CLI::App& app);
  render::Theme theme() const;
};

/// For -o and other paths: an empty one is a mistake (it would write into
/// the working directory, or to stdout), not a choice.
const CLI::Validator& non_empty_path();

Scene load_scene(const std::string& path);
/// The structure a tree model describes (its `structure`), errors of the
/// structure's checks pointed at the node in `file` (by `node_pointers`).
Structure structure_from_model(const TreeModel& model, const Scene& scene,
                               const std::vector<bool>& leaf_objects_given, const std::string& file,
                               const std::vector<std::string>& node_pointers = {});
/// Read from a tree file (its own structure), or built by the args.
Structure make_structure(const Scene& scene, const std::string& tree_path,
                         const StructureArgs& args);
/// "I" (the scene's ray number I) or "ox,oy,dx,dy".
Ray select_ray(const Scene& scene, const std::string& scene_file, const std::string& ray_arg);
/// "x,y": a finite point within the coordinate limits; errors name `option`.
Vec2 parse_point(const std::string& text, const std::string& option);
/// The stats line that `build` prints.
/// For a BVH also its space redundancy (box area, sibling overlap).
std::string describe_stats(const TreeStats& stats, std::optional<StructureKind> structure = {});

/// A figure's output: `-o OUT.svg|pdf|png`, or any name with `--format`, or
/// `-o -` for standard output (the format from `--format`, else SVG). The
/// figure is drawn to path(); commit() puts it where it belongs (a file
/// drawn under a temporary name is moved there, or copied to stdout).
class FigureOutput {
 public:
  FigureOutput(std::string output, std::string format);
  FigureOutput(const FigureOutput&) = delete;
  FigureOutput& operator=(const FigureOutput&) = delete;
  ~FigureOutput();
  const std::string& path() const { return path_; }
  bool empty() const { return output_.empty(); }
  void commit() const;

 private:
  std::string output_;
  std::string path_;
  std::string temporary_dir_;
};
/// The values --format takes.
const std::vector<std::string>& figure_formats();

void create_directories(const std::string& dir);
void write_text_file(const std::string& path, const std::string& text);

/// The files of a walkthrough: frames/step-NN.svg, walkthrough.pdf,
/// trace.json and index.html.
void write_walkthrough(const Trace& trace, const render::Theme& theme, const std::string& dir,
                       const std::string& title, bool png_frames);

/// `scenetree render` of a scene-graph trace (scenetree/trace@1 with
/// "structure": "scenegraph"): the embedded graph evaluated again with the
/// trace's semantics, drawn as the spatial traces are (cmd_scenegraph.cpp).
int render_scenegraph_trace(const nlohmann::ordered_json& document, const std::string& file,
                            const std::string& output, int step, const std::string& frames_dir,
                            const std::string& frame_format, const render::Theme& theme);

/// The exercise files shipped with scenetree, compiled in (`demo` uses KD1).
io::Exercise builtin_exercise(const std::string& id);
/// A built-in exercise by id (KD1), or an exercise file by path.
io::Exercise load_exercise(const std::string& arg);

}  // namespace scenetree::cli
