// The bounding-volume figure: the five volumes drawn over their shape, each
// with its area, tightness and false-"maybe" rate; one object large with a
// legend, or a whole scene as a grid of small panels with a table.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <scenetree/core/volumes.hpp>
#include <scenetree/render/render.hpp>

namespace scenetree::render {

struct VolumeFigure {
  std::string title;                   ///< the scene's name (may be empty)
  std::vector<ObjectVolumes> objects;  ///< in the scene's order
  bool single = false;                 ///< one object, large, with its legend
};

/// The figure as a display list; a scene's page grows taller than
/// theme.height when its panels and table need the room.
DisplayList draw_volumes_figure(const VolumeFigure& figure, const Theme& theme,
                                const TextMeasurer& measurer);
/// SVG, PNG or PDF (one page) by the extension. A scene's page grows taller
/// than theme.height when its panels and table need the room.
void render_volumes(const VolumeFigure& figure, const Theme& theme, const std::string& path);

/// One volume as the grading figures draw it: a circle, or a closed polygon
/// (a box's, a k-DOP's or a hull's corners), in the colour and dash of its kind.
struct VolumeOutline {
  VolumeKind kind = VolumeKind::circle;
  std::optional<Circle> circle;
  std::vector<Vec2> polygon;  ///< when there is no circle
  std::string label;          ///< small, at its centre (a hierarchy node's path)
  double weight = 1;          ///< line width factor (deeper hierarchy nodes thinner)
  /// A hierarchy node's depth (the root 0): drawn in its depth's colour and
  /// line (as a BVH's boxes are); -1 outside a hierarchy (the kind's colour).
  int level = -1;
};

/// The figure of an exercise on bounding volumes: the shapes (grey, with
/// their ids) over a coordinate grid to read corners off, the reference's
/// volumes (each in its kind's colour), the student's (red, dashed) and the
/// point that sticks out (a red ring), with a heading and notes below.
struct VolumeCheckFigure {
  Caption title;               ///< in the theme's language
  std::vector<Caption> notes;  ///< plain text lines below the drawing
  std::vector<Shape> shapes;
  std::vector<std::string> labels;  ///< the shapes' ids (may be shorter)
  std::vector<VolumeOutline> expected;
  std::vector<VolumeOutline> got;
  std::vector<Rect> cells;  ///< thin grey boxes: a circle hierarchy's cells
  std::optional<Vec2> marked;
};

/// Grading figures, a page each (none for no figure).
DisplayList draw_volume_pages(const std::vector<VolumeCheckFigure>& pages, const Theme& theme,
                              const TextMeasurer& measurer);
void render_volume_check(const VolumeCheckFigure& figure, const Theme& theme,
                         const std::string& path);
/// Figures as pages: PDF: one file; SVG or PNG: the first to `path`, the
/// others to render::solution_path(path, i - 1). Returns the paths written.
std::vector<std::string> render_volume_pages(const std::vector<VolumeCheckFigure>& pages,
                                             const Theme& theme, const std::string& path);

}  // namespace scenetree::render
