// The bounding-volume figure: the five volumes drawn over their shape, each
// with its area, tightness and false-"maybe" rate; one object large with a
// legend, or a whole scene as a grid of small panels with a table.
#pragma once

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

/// SVG, PNG or PDF (one page) by the extension. A scene's page grows taller
/// than theme.height when its panels and table need the room.
void render_volumes(const VolumeFigure& figure, const Theme& theme, const std::string& path);

}  // namespace scenetree::render
