// The render_* functions: a figure laid out as a display list (the draw_*
// functions), with text measured by Pango, then painted into its files by the
// Cairo backend. Which page goes to which file is decided here.
#include <algorithm>
#include <filesystem>
#include <system_error>

#include <scenetree/core/error.hpp>
#include <scenetree/render/cairo_backend.hpp>
#include <scenetree/render/render.hpp>
#include <scenetree/render/scenegraph.hpp>
#include <scenetree/render/sheet.hpp>
#include <scenetree/render/volumes.hpp>

namespace scenetree::render {

namespace {

// Sheets and grading figures made from one exercise (or one seed) must be the
// same files, byte for byte: their PDFs carry a fixed date.
const std::string kFixedDate = "2000-01-01T00:00:00Z";

// PDF: every page in `path`; SVG or PNG: page 0 to `path`, page i to
// solution_path(path, i - 1).
std::vector<std::string> write_sheet_pages(const DisplayList& list, Format format,
                                           const std::string& path) {
  if (format == Format::pdf) {
    write_pdf(list, path, kFixedDate);
    return {path};
  }
  std::vector<std::string> written;
  for (std::size_t i = 0; i < list.pages().size(); ++i) {
    const std::string out = i == 0 ? path : solution_path(path, static_cast<int>(i) - 1);
    write_page(list, i, format, out);
    written.push_back(out);
  }
  return written;
}

}  // namespace

void render_step(const Trace& trace, int step, const Theme& theme, const std::string& path,
                 const MistakeMarks& mistake) {
  const Format format = format_for_path(path);
  const PangoTextMeasurer measurer(theme.font);
  write_page(draw_step(trace, step, theme, measurer, mistake), 0, format, path);
}

void render_trace_pdf(const Trace& trace, const Theme& theme, const std::string& path) {
  const PangoTextMeasurer measurer(theme.font);
  write_pdf(draw_trace(trace, theme, measurer), path);
}

std::vector<std::string> render_frames(const Trace& trace, const Theme& theme,
                                       const std::string& dir, Format format) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw EnvironmentError("cannot write " + dir + ": " + error.message());
  const int count = static_cast<int>(trace.steps.size());
  const char* ext = format == Format::svg ? ".svg" : format == Format::png ? ".png" : ".pdf";
  const PangoTextMeasurer measurer(theme.font);
  const DisplayList frames = draw_trace(trace, theme, measurer);
  std::vector<std::string> paths;
  for (int i = 0; i < count; ++i) {
    const std::string path =
        (std::filesystem::path(dir) / (step_file_stem(i + 1, count) + ext)).string();
    write_page(frames, static_cast<std::size_t>(i), format, path);
    paths.push_back(path);
  }
  return paths;
}

void render_scene(const Scene& scene, const Theme& theme, const std::string& path) {
  const Format format = format_for_path(path);
  const PangoTextMeasurer measurer(theme.font);
  write_page(draw_scene_figure(scene, theme, measurer), 0, format, path);
}

void render_tree(const Scene& scene, const TreeModel& tree, const Theme& theme,
                 const std::string& path, const MistakeMarks& mistake) {
  const Format format = format_for_path(path);
  const PangoTextMeasurer measurer(theme.font);
  write_page(draw_tree_figure(scene, tree, theme, measurer, mistake), 0, format, path);
}

void render_point_query(const Scene& scene, const TreeModel& tree, Vec2 point,
                        const TreePointQuery& query, const Theme& theme, const std::string& path,
                        const MistakeMarks& mistake) {
  const Format format = format_for_path(path);
  const PangoTextMeasurer measurer(theme.font);
  write_page(draw_point_query_figure(scene, tree, point, query, theme, measurer, mistake), 0,
             format, path);
}

std::vector<std::string> render_sheet(const Sheet& sheet, const Theme& theme,
                                      const std::string& path) {
  const Format format = format_for_path(path);
  const PangoTextMeasurer measurer(theme.font);
  return write_sheet_pages(draw_sheet(sheet, theme, measurer), format, path);
}

void render_scenegraph(const SceneGraph& graph, const Evaluation& evaluation, GraphView view,
                       const Theme& theme, const std::string& path) {
  const Format format = format_for_path(path);
  const PangoTextMeasurer measurer(theme.font);
  write_page(draw_scenegraph_figure(graph, evaluation, view, theme, measurer), 0, format, path);
}

void render_evaluation_step(const SceneGraph& graph, const Evaluation& evaluation,
                            const EvaluationTrace& trace, int step, const Theme& theme,
                            const std::string& path) {
  const Format format = format_for_path(path);
  const PangoTextMeasurer measurer(theme.font);
  write_page(draw_evaluation_step(graph, evaluation, trace, step, theme, measurer), 0, format,
             path);
}

void render_evaluation_pdf(const SceneGraph& graph, const Evaluation& evaluation,
                           const EvaluationTrace& trace, const Theme& theme,
                           const std::string& path) {
  const PangoTextMeasurer measurer(theme.font);
  write_pdf(draw_evaluation(graph, evaluation, trace, theme, measurer), path);
}

std::vector<std::string> render_scenegraph_sheet(const SceneGraphSheet& sheet, const Theme& theme,
                                                 const std::string& path) {
  const Format format = format_for_path(path);
  const PangoTextMeasurer measurer(theme.font);
  return write_sheet_pages(draw_scenegraph_sheet(sheet, theme, measurer), format, path);
}

void render_volumes(const VolumeFigure& figure, const Theme& theme, const std::string& path) {
  const Format format = format_for_path(path);
  const PangoTextMeasurer measurer(theme.font);
  write_page(draw_volumes_figure(figure, theme, measurer), 0, format, path);
}

void render_volume_check(const VolumeCheckFigure& figure, const Theme& theme,
                         const std::string& path) {
  render_volume_pages({figure}, theme, path);
}

std::vector<std::string> render_volume_pages(const std::vector<VolumeCheckFigure>& pages,
                                             const Theme& theme, const std::string& path) {
  const Format format = format_for_path(path);
  const PangoTextMeasurer measurer(theme.font);
  const DisplayList list = draw_volume_pages(pages, theme, measurer);
  if (pages.empty()) return {};
  return write_sheet_pages(list, format, path);
}

}  // namespace scenetree::render
