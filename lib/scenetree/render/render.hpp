// A frame is one step of a trace (the scene with the cells and the ray, the
// tree diagram, the stack, the caption); scenes and trees alone are drawn
// too. The draw_* functions lay a figure out as a display list (data, no
// Cairo: display_list.hpp); the render_* functions write it with Cairo and
// Pango as SVG, PNG or multi-page PDF.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <scenetree/core/point_query.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/render/display_list.hpp>
#include <scenetree/trace/trace.hpp>

namespace scenetree::render {

/// Colours are "#rrggbb"; sizes in points (1/72 in). The default palette is
/// colour-blind safe (Okabe-Ito).
struct Theme {
  std::string language = "en";  ///< caption language: "en" or "cs"
  double width = 1024;          ///< frame width (16:9 at slide size)
  double height = 576;
  std::string font = "DejaVu Sans";
  double font_size = 13;  ///< base size; titles and captions scale from it
  std::string background = "#ffffff";
  std::string text = "#1a1a1a";
  std::string cell_line = "#555555";
  std::string cell_current = "#f0e442";  ///< the cell of the node being processed
  std::string cell_done = "#e8e8e8";     ///< cells already processed (faded)
  std::string object_fill = "#56b4e9";
  std::string object_line = "#0b5c8a";
  std::string ray = "#d55e00";
  std::string hit = "#009e73";
  std::string miss = "#cc79a7";
  std::string stack_marker = "#0072b2";
  std::string split_point = "#e69f00";
  /// A grader's figure of a mistake: what the student wrote wrongly. No
  /// other mark uses it (MistakeMarks).
  std::string mistake = "#c0152f";
  /// ... and the right one beside it, dashed.
  std::string right = "#1b7837";
  bool show_grid_labels = true;
  /// Step frames (traversals, scene-graph evaluations) without the header
  /// line and the caption band: a figure for a slide with its own title and
  /// text. Task sheets and the other figures keep their headings.
  bool figure_only = false;
};

/// Reads a theme JSON file ({"language": "cs", "width": 1280, ...}); unknown
/// keys are an error. Throws InputError with the JSON pointer.
Theme load_theme(const std::string& path);
/// The same from a JSON value already read (a theme embedded in another file):
/// keys absent keep `base`'s values; `pointer` is where `value` sits in `file`.
/// An optional "format" member must be "scenetree/theme@1".
Theme theme_from_json(const nlohmann::ordered_json& value, const std::string& file,
                      const std::string& pointer = "", const Theme& base = {});

/// PNG pixels per point: a PNG is (2 * theme.width) x (2 * theme.height) pixels,
/// crisp on a projector and on high-density screens; SVG and PDF are in points.
inline constexpr double kPngScale = 2.0;

/// Legible at projector size: a figure shown kProjectorWidth pixels wide (a
/// lecture room's projector) has no line of text lower than
/// kMinimumLabelPixels there. A line is kLineHeight times its type size
/// (DejaVu Sans); minimum_text_size gives the smallest type size in points
/// on a page `page_width` points wide (9.6 pt on the default 1024-pt frame).
inline constexpr double kProjectorWidth = 1280;
inline constexpr double kMinimumLabelPixels = 14;
inline constexpr double kLineHeight = 1.164;
inline constexpr double minimum_text_size(double page_width) {
  return kMinimumLabelPixels / kLineHeight * page_width / kProjectorWidth;
}

enum class Format { svg, png, pdf };

/// What a grader's figure of a mistake marks: what the student wrote that
/// is wrong, in theme.mistake (solid, thick), and the right one beside it, in
/// theme.right (dashed); a heading that names the exercise and the student,
/// and a legend of the two colours. Empty: an ordinary figure.
struct MistakeMarks {
  std::string exercise;          ///< "KD1"
  std::string student;           ///< as the submission names them
  std::vector<int> wrong_nodes;  ///< tree nodes (a scene graph's nodes): ringed in the diagram
  std::vector<int> right_nodes;
  std::vector<int> wrong_stack;    ///< positions in the stack drawn (0 = bottom)
  std::vector<int> wrong_objects;  ///< scene objects: outlined in the scene
  std::vector<int> right_objects;
  /// World rectangles (a box as written); where given, the scene draws
  /// them instead of the nodes' cells of the same colour.
  std::vector<Rect> wrong_boxes;
  std::vector<Rect> right_boxes;
  bool show_rays = true;  ///< false: a build figure (no ray in it)

  bool marks_wrong() const {
    return !wrong_nodes.empty() || !wrong_stack.empty() || !wrong_objects.empty() ||
           !wrong_boxes.empty();
  }
  bool marks_right() const {
    return !right_nodes.empty() || !right_objects.empty() || !right_boxes.empty();
  }
  bool marks_anything() const { return marks_wrong() || marks_right(); }
  bool empty() const {
    return !marks_anything() && exercise.empty() && student.empty() && show_rays;
  }
};

/// The file name of step `number` (from 1) of `count` without extension:
/// "step-01", ..., "step-100" (two digits, more when `count` needs them).
std::string step_file_stem(int number, int count);
/// By file extension; throws InputError for an unknown extension.
Format format_for_path(const std::string& path);

// --- as display lists (one page each, unless said) ---------------------------------

/// One step of a trace (`step`: the trace's step index, 0 = "Step 1").
DisplayList draw_step(const Trace& trace, int step, const Theme& theme,
                      const TextMeasurer& measurer, const MistakeMarks& mistake = {});
/// Every step of a trace, a page each (one page for a trace without steps).
DisplayList draw_trace(const Trace& trace, const Theme& theme, const TextMeasurer& measurer);
DisplayList draw_scene_figure(const Scene& scene, const Theme& theme, const TextMeasurer& measurer);
DisplayList draw_tree_figure(const Scene& scene, const TreeModel& tree, const Theme& theme,
                             const TextMeasurer& measurer, const MistakeMarks& mistake = {});
DisplayList draw_point_query_figure(const Scene& scene, const TreeModel& tree, Vec2 point,
                                    const TreePointQuery& query, const Theme& theme,
                                    const TextMeasurer& measurer, const MistakeMarks& mistake = {});

// --- as files -------------------------------------------------------------------

/// One step of a trace to SVG or PNG (PDF: one page).
void render_step(const Trace& trace, int step, const Theme& theme, const std::string& path,
                 const MistakeMarks& mistake = {});
/// Every step of a trace, one page each, in one PDF. Page N shows step N-1
/// (headed "Step N / total"), for Beamer's \includegraphics[page=N].
void render_trace_pdf(const Trace& trace, const Theme& theme, const std::string& path);
/// Every step of a trace as its own file in `dir` (created when missing):
/// step-01.svg, step-02.svg, ... (step-NN is "Step NN / total", PDF page NN,
/// as everywhere a person reads a step number), zero-padded to two digits, or
/// more for 100 steps and beyond. Returns the paths written, in step order.
std::vector<std::string> render_frames(const Trace& trace, const Theme& theme,
                                       const std::string& dir, Format format = Format::svg);
/// A scene alone (objects and rays).
void render_scene(const Scene& scene, const Theme& theme, const std::string& path);
/// A scene with its tree (cells, and the tree diagram beside it).
void render_tree(const Scene& scene, const TreeModel& tree, const Theme& theme,
                 const std::string& path, const MistakeMarks& mistake = {});
/// The lecture's point query on a tree: the cells (boxes) that hold the
/// point filled, the nodes entered marked in the diagram, the point labelled,
/// the bodies that hold it named in the heading.
void render_point_query(const Scene& scene, const TreeModel& tree, Vec2 point,
                        const TreePointQuery& query, const Theme& theme, const std::string& path,
                        const MistakeMarks& mistake = {});

}  // namespace scenetree::render
