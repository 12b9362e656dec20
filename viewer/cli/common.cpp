#include "common.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string_view>
#include <system_error>

#include <cstdlib>
#include <iostream>
#include <scenetree/core/error.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/structures/grid.hpp>
#include <scenetree/trace/captions.hpp>

#include "player.hpp"

namespace scenetree::cli {

namespace {

// The whole text is one number, as JSON would write it: no spaces, no hex,
// no "inf"; a leading "+" is allowed.
bool parse_number(std::string_view text, double& value) {
  if (text.starts_with('+')) text.remove_prefix(1);
  if (text.empty() || text.front() == '+') return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc{} && end == text.data() + text.size() && std::isfinite(value);
}

bool parse_index(std::string_view text, long& value) {
  if (text.empty() || text.front() < '0' || text.front() > '9') return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc{} && end == text.data() + text.size();
}

// A whole number of digits only.
bool parse_count(std::string_view text, long& value) {
  return parse_index(text, value);
}

}  // namespace

void StructureArgs::add_to(CLI::App& app) {
  std::vector<std::string> names;
  for (const StructureKind kind : structure_kinds()) names.push_back(to_string(kind));
  app.add_option("--structure", structure,
                 "The structure to build: kdtree, quadtree, bvh, grid, bsp, circletree or obbtree")
      ->check(CLI::IsMember(names))
      ->default_str("kdtree");
  max_depth_option =
      app.add_option("--max-depth", max_depth,
                     "A node at this depth is a leaf (root = 0); default: kdtree 8, quadtree 6, "
                     "bvh 64, bsp 8, circletree and obbtree 8")
          ->check(CLI::Range(0, 64));
  app.add_option("--max-objects", max_objects, "A cell with at most this many objects is a leaf")
      ->check(CLI::Range(0, 1000000))
      ->default_val(1);
  app.add_option("--split", split, "kD-tree cut rule: midpoint, median or sah")
      ->check(CLI::IsMember({"midpoint", "median", "sah"}))
      ->default_str("midpoint");
  app.add_option("--method", method, "BVH build: bottom-up (the lecture's), median or sah")
      ->check(CLI::IsMember({"bottom-up", "median", "sah"}))
      ->default_str("bottom-up");
  app.add_option("--cells", cells, "Grid size NX,NY (default: from the object count)");
  app.add_option("--candidates", candidates,
                 "BSP: candidate lines weighed per node (more are sampled down to this)")
      ->check(CLI::Range(1, 100000))
      ->default_val(64);
  volume_option =
      app.add_option("--volume", volume,
                     "BVH: the volume of every node: aabb (its box), circle, obb or kdop8")
          ->check(CLI::IsMember({"aabb", "circle", "obb", "kdop8"}))
          ->default_str("aabb");
  app.add_option("--leaf-edges", leaf_edges,
                 "circletree, obbtree: a node with fewer edges than this is a leaf")
      ->check(CLI::Range(2, 1000000))
      ->default_val(3);
  app.add_option("--density", density, "Grid: cells per object when --cells is not given")
      ->check(CLI::Range(1e-6, 1e6))
      ->default_val(2.0);
}

StructureKind StructureArgs::kind() const {
  // --structure is checked by its option. A name from an exercise's kind that
  // is no structure ("volumes") builds the kD-tree, and the command fails on
  // what the exercise lacks for it (its rays).
  return parse_structure(structure).value_or(StructureKind::kdtree);
}

StructureOptions StructureArgs::options() const {
  StructureOptions options;
  // Not given on the command line: each structure's own default depth.
  const bool depth_given = max_depth_option == nullptr || max_depth_option->count() > 0;
  if (depth_given) options.max_depth = max_depth;
  options.max_objects = max_objects;
  parse_split_rule(split, options.split);
  parse_bvh_build_method(method, options.method);
  parse_volume_kind(volume, options.bvh_volume);
  options.density = density;
  options.candidates = candidates;
  options.leaf_edges = leaf_edges;
  // Read (and refused when wrong) only for a structure of cells.
  if (!cells.empty() && structure_facts(kind()).layout == NodeLayout::cells) {
    const std::size_t comma = cells.find(',');
    long nx = 0;
    long ny = 0;
    const bool ok = comma != std::string::npos &&
                    parse_count(std::string_view(cells).substr(0, comma), nx) &&
                    parse_count(std::string_view(cells).substr(comma + 1), ny);
    if (!ok || nx < 1 || ny < 1 || nx > kMaxGridCellsPerAxis || ny > kMaxGridCellsPerAxis)
      throw InputError("--cells", "",
                       "expected NX,NY (whole numbers from 1 to " +
                           std::to_string(kMaxGridCellsPerAxis) + "), got \"" + cells + "\"");
    options.nx = static_cast<int>(nx);
    options.ny = static_cast<int>(ny);
  }
  return options;
}

Structure StructureArgs::build(const Scene& scene) const {
  return build_structure(kind(), scene, options());
}

void TraversalArgs::add_to(CLI::App& app) {
  app.add_option("--tree", tree_path, "A tree file to use instead of building one");
  ray_option = app.add_option("--ray", ray, "The scene's ray number I (0-based), or ox,oy,dx,dy");
  mode_option = app.add_option("--mode", mode,
                               "lecture: the lecture's stop rule; exact: the true closest hit")
                    ->check(CLI::IsMember({"lecture", "exact"}));
  mailbox_option =
      app.add_flag("--mailbox", mailbox, "Remember tested objects, never test one twice");
}

TraversalOptions TraversalArgs::options() const {
  return {mode == "lecture" ? TraversalMode::lecture : TraversalMode::exact, mailbox};
}

void ThemeArgs::add_to(CLI::App& app) {
  app.add_option("--theme", theme_path, "A theme file (colours, fonts, size, language)");
  app.add_option("--lang", lang, "Caption language: en or cs")->check(CLI::IsMember({"en", "cs"}));
}

void ThemeArgs::add_with_figure_only_to(CLI::App& app) {
  add_to(app);
  app.add_flag("--figure-only", figure_only,
               "Step frames without the header and the caption, for a slide with its own title");
}

render::Theme ThemeArgs::theme() const {
  render::Theme theme = theme_path.empty() ? render::Theme{} : render::load_theme(theme_path);
  if (!lang.empty()) theme.language = lang;
  if (figure_only) theme.figure_only = true;
  return theme;
}

const CLI::Validator& non_empty_path() {
  static const CLI::Validator validator(
      [](const std::string& value) {
        return value.empty() ? std::string("the path must not be empty") : std::string();
      },
      "PATH", "non-empty path");
  return validator;
}

Scene load_scene(const std::string& path) {
  const io::json document = io::read_json_file(path);
  return io::scene_from_json(document, path);
}

Structure structure_from_model(const TreeModel& model, const Scene& scene,
                               const std::vector<bool>& given, const std::string& file,
                               const std::vector<std::string>& node_pointers) {
  try {
    return scenetree::structure_from_model(model, scene, given);
  } catch (const InputError& e) {
    // The structures name a node by its preorder index: point at it in the file.
    std::string where = e.where();
    if (where.starts_with("node ")) {
      long node = -1;
      if (parse_index(std::string_view(where).substr(5), node) && node >= 0 &&
          node < static_cast<long>(node_pointers.size()))
        where = node_pointers[static_cast<std::size_t>(node)];
    }
    throw InputError(file, where, e.what());
  }
}

Structure make_structure(const Scene& scene, const std::string& tree_path,
                         const StructureArgs& args) {
  if (tree_path.empty()) return args.build(scene);
  const io::json document = io::read_json_file(tree_path);
  std::vector<bool> given;
  std::vector<std::string> pointers;
  const TreeModel model = io::tree_from_json(document, scene, tree_path, "", &given, &pointers);
  return structure_from_model(model, scene, given, tree_path, pointers);
}

Ray select_ray(const Scene& scene, const std::string& scene_file, const std::string& ray_arg) {
  if (ray_arg.find(',') != std::string::npos) {
    std::vector<double> values;
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = ray_arg.find(',', start);
      const std::string_view part = std::string_view(ray_arg).substr(
          start, comma == std::string::npos ? std::string::npos : comma - start);
      double v = 0;
      if (!parse_number(part, v))
        throw InputError(
            "--ray", "",
            "\"" + std::string(part) + "\" is not a finite number (expected ox,oy,dx,dy)");
      values.push_back(v);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (values.size() != 4)
      throw InputError("--ray", "",
                       "expected ox,oy,dx,dy (four numbers), got " + std::to_string(values.size()));
    // The limits of a ray in a scene file (io::ray_from_json), so that t
    // never overflows.
    for (const double v : values) {
      if (std::fabs(v) > io::kMaxCoordinate)
        throw InputError(
            "--ray", "",
            "every number must lie between -1e15 and 1e15, got " + io::format_number(v));
    }
    if (values[2] == 0 && values[3] == 0)
      throw InputError("--ray", "", "the direction must not be zero");
    if (std::hypot(values[2], values[3]) < 1e-9)
      throw InputError("--ray", "",
                       "the direction is too short (its length must be at least 1e-9)");
    return Ray{{values[0], values[1]}, {values[2], values[3]}};
  }
  long index = -1;
  if (!parse_index(ray_arg, index))
    throw InputError("--ray", "",
                     "expected a ray number (0, 1, ...) or ox,oy,dx,dy, got \"" + ray_arg + "\"");
  if (scene.rays.empty())
    throw InputError(scene_file, "/rays", "the scene has no rays; give one with --ray ox,oy,dx,dy");
  if (index >= static_cast<long>(scene.rays.size()))
    throw InputError(scene_file, "/rays",
                     "the scene has " + std::to_string(scene.rays.size()) +
                         " ray(s), there is no ray " + std::to_string(index));
  return scene.rays[static_cast<std::size_t>(index)];
}

Vec2 parse_point(const std::string& text, const std::string& option) {
  const std::size_t comma = text.find(',');
  double x = 0;
  double y = 0;
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos ||
      !parse_number(std::string_view(text).substr(0, comma), x) ||
      !parse_number(std::string_view(text).substr(comma + 1), y))
    throw InputError(option, "", "expected x,y (two finite numbers), got \"" + text + "\"");
  if (std::fabs(x) > io::kMaxCoordinate || std::fabs(y) > io::kMaxCoordinate)
    throw InputError(option, "", "every number must lie between -1e15 and 1e15");
  return {x, y};
}

std::string describe_stats(const TreeStats& s, std::optional<StructureKind> structure) {
  // The space redundancy of volumes that may overlap (a subdivision has none),
  // rounded as the captions round (the tree file keeps the full numbers).
  const auto number = [](double v) { return captions::short_number(v, false); };
  const std::optional<NodeLayout> layout =
      structure ? std::optional(structure_facts(*structure).layout) : std::nullopt;
  return std::to_string(s.nodes) + " nodes (" + std::to_string(s.inner) + " inner, " +
         std::to_string(s.leaves) + " leaves, " + std::to_string(s.empty_leaves) + " empty), " +
         std::to_string(s.references) + " references, " +
         // A BVH's boxes never cut a body: a count of cuts says nothing there (a
         // volume tree's counts the bodies whose edges went to several leaves).
         (layout == NodeLayout::boxes
              ? std::string()
              : std::to_string(s.cut_objects) +
                    (s.cut_objects == 1 ? " cut object, " : " cut objects, ")) +
         "depth " + std::to_string(s.depth) +
         (layout == NodeLayout::boxes ? ", box area " + number(s.total_area) +
                                            ", sibling overlap " + number(s.sibling_overlap)
          : layout == NodeLayout::body_volumes
              ? std::string(structure == StructureKind::circletree ? ", circle area "
                                                                   : ", box area ") +
                    number(s.total_area)
              : std::string());
}

const std::vector<std::string>& figure_formats() {
  static const std::vector<std::string> formats{"svg", "pdf", "png"};
  return formats;
}

FigureOutput::FigureOutput(std::string output, std::string format) : output_(std::move(output)) {
  if (output_.empty()) return;
  const std::string extension = std::filesystem::path(output_).extension().string();
  const bool named = extension == ".svg" || extension == ".pdf" || extension == ".png";
  if (output_ != "-" && format.empty()) {
    render::format_for_path(output_);  // a name that does not say the format: the error
    path_ = output_;
    return;
  }
  if (format.empty()) format = "svg";
  if (output_ != "-" && named && extension != "." + format)
    throw InputError(
        "--format", "",
        output_ + " names a " + extension.substr(1) + " file, --format says " + format);
  if (output_ != "-" && named) {
    path_ = output_;
    return;
  }
  // Drawn under a temporary name that says the format, then moved or copied.
  std::string pattern = (std::filesystem::temp_directory_path() / "scenetree-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw EnvironmentError("cannot make a temporary folder");
  temporary_dir_ = pattern;
  path_ = (std::filesystem::path(temporary_dir_) / ("figure." + format)).string();
}

FigureOutput::~FigureOutput() {
  if (temporary_dir_.empty()) return;
  std::error_code ignored;
  std::filesystem::remove_all(temporary_dir_, ignored);
}

void FigureOutput::commit() const {
  if (temporary_dir_.empty()) return;
  std::ifstream in(path_, std::ios::binary);
  if (!in) throw EnvironmentError("cannot read " + path_);
  if (output_ == "-") {
    std::cout << in.rdbuf();
    return;
  }
  std::ofstream out(output_, std::ios::binary | std::ios::trunc);
  if (!(out << in.rdbuf()) || !out.flush()) throw EnvironmentError("cannot write " + output_);
}

void create_directories(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw EnvironmentError("cannot create directory " + dir + ": " + error.message());
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw EnvironmentError("cannot write " + path);
}

void write_walkthrough(const Trace& trace, const render::Theme& theme, const std::string& dir,
                       const std::string& title, bool png_frames) {
  const std::filesystem::path root(dir);
  create_directories((root / "frames").string());
  const int count = static_cast<int>(trace.steps.size());
  std::vector<std::string> frames;
  for (int i = 0; i < count; ++i) {
    const std::string name = "frames/" + render::step_file_stem(i + 1, count);
    render::render_step(trace, i, theme, (root / (name + ".svg")).string());
    if (png_frames) render::render_step(trace, i, theme, (root / (name + ".png")).string());
    frames.push_back((root / (name + ".svg")).string());
  }
  render::render_trace_pdf(trace, theme, (root / "walkthrough.pdf").string());
  const io::json trace_json = io::trace_to_json(trace);
  io::write_json_file(trace_json, (root / "trace.json").string());
  // The player holds every frame in both languages, inline: one file.
  const std::vector<PlayerFrame> pictures = player_frames(trace, theme, frames, dir);
  write_text_file((root / "index.html").string(),
                  player_html(trace, trace_json, pictures, title, theme.language));
}

}  // namespace scenetree::cli
