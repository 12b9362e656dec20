// The grid's side panel: a grid is no hierarchy, so instead of a tree
// diagram it shows the state of the walk (Amanatides-Woo) at this step: the
// cell, how the walk came to it, t_max and t_delta per axis, the next cell,
// and the cells visited so far.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <scenetree/core/error.hpp>

#include <scenetree/render/canvas.hpp>
#include <scenetree/render/panels.hpp>
#include <scenetree/structures/grid.hpp>

namespace scenetree::render::detail {
namespace {

std::string cell_text(GridCell c) {
  std::string out = "(";
  out += std::to_string(c.ix);
  out += ", ";
  out += std::to_string(c.iy);
  out += ')';
  return out;
}

std::string t_text(double t, bool cs) {
  return std::isfinite(t) ? format_number(t, cs) : "\xE2\x88\x9E";  // ∞
}

const char* entry_text(const Theme& theme, GridEntry entry) {
  switch (entry) {
    case GridEntry::start:
      return tr(theme, "the first cell", "první buňka");
    case GridEntry::start_touch:
      return tr(theme, "touched at the first point", "dotyk v prvním bodě");
    case GridEntry::crossed_x:
      return tr(theme, "across a vertical line", "přes svislou čáru");
    case GridEntry::crossed_y:
      return tr(theme, "across a horizontal line", "přes vodorovnou čáru");
    case GridEntry::crossed_corner:
      return tr(theme, "through a corner", "přes roh");
    case GridEntry::corner_touch:
      return tr(theme, "touched at a corner", "dotyk v rohu");
  }
  return "";
}

}  // namespace

void draw_walk_panel(const Canvas& canvas, const Theme& theme, const Trace& trace, int index,
                     const Box& box) {
  const Group group(canvas, "walk");
  Drawing& pen = canvas.pen();
  pen.save();
  pen.rectangle(box.x, box.y, box.w, box.h);
  pen.clip();
  const bool cs = theme.language == "cs";
  const double title_h =
      draw_panel_title(canvas, theme, tr(theme, "Grid walk", "Průchod mřížkou"), box);
  const Rgb text = parse_color(theme.text);
  const Rgb faint = mix(text, {1, 1, 1}, 0.4);

  // The size of the grid, from its cells.
  GridSize size;
  try {
    if (!trace.tree.nodes.empty()) size = infer_grid_size(trace.tree);
  } catch (const InputError&) {
    size = {static_cast<int>(trace.tree.nodes.size()) - 1,
            1};  // not a grid's cells: say so plainly
  }
  TextStyle style;
  style.size = theme.font_size;
  style.color = text;
  TextStyle key = style;
  key.color = faint;
  double y = box.y + title_h + 4;
  const double line = theme.font_size * 1.55;
  // The values start after the widest name and wrap in what is left.
  double names_w = 0;
  for (const char* name : {tr(theme, "entered", "vstup"), "t_delta (x, y)"})
    names_w = std::max(names_w, canvas.measure(escape_markup(name), key).w);
  const double value_x = box.x + 6 + names_w + theme.font_size;
  TextStyle value_style = style;
  value_style.wrap_width = std::max(20.0, box.right() - value_x - 4);
  auto row = [&](const std::string& name, const std::string& value) {
    canvas.draw_text(escape_markup(name), key, box.x + 6, y);
    const Box b = canvas.draw_text(value, value_style, value_x, y);
    y += std::max(line, b.h + line - theme.font_size * 1.2);
  };
  row(tr(theme, "grid", "mřížka"), std::to_string(size.nx) + " \xC3\x97 " +
                                       std::to_string(size.ny) + tr(theme, " cells", " buněk"));

  const int count = static_cast<int>(trace.steps.size());
  const TraceStep* step = index >= 0 && index < count ? &trace.steps[index] : nullptr;
  if (step && step->grid) {
    const GridStepEvent& g = *step->grid;
    row(tr(theme, "cell", "buňka"), "<b>" + cell_text(g.cell) + "</b>");
    row(tr(theme, "entered", "vstup"), escape_markup(entry_text(theme, g.entry)) +
                                           ", t\u00A0=\u00A0" +
                                           format_number(g.interval.t_enter, cs));
    row(cs ? "t_max (x; y)" : "t_max (x, y)",
        t_text(g.t_max_x, cs) + captions::list_separator(cs) + t_text(g.t_max_y, cs));
    row(cs ? "t_delta (x; y)" : "t_delta (x, y)",
        t_text(g.t_delta_x, cs) + captions::list_separator(cs) + t_text(g.t_delta_y, cs));
    row(tr(theme, "next", "další"),
        g.next.valid() ? cell_text(g.next) : tr(theme, "(leaves the grid)", "(opouští mřížku)"));
    if (g.along_line) row("", tr(theme, "along a grid line", "po čáře mřížky"));
  }

  // The cells visited up to this step, in order.
  std::string visited;
  int shown = 0;
  for (int j = 0; j <= index && j < count; ++j) {
    if (!trace.steps[j].grid) continue;
    if (!visited.empty()) visited += " ";
    const std::string c = cell_text(trace.steps[j].grid->cell);
    visited += j == index ? "<b>" + c + "</b>" : c;
    ++shown;
  }
  if (shown > 0) {
    y += line * 0.4;
    canvas.draw_text(escape_markup(tr(theme, "cells visited", "navštívené buňky")) + " (" +
                         std::to_string(shown) + ")",
                     key, box.x + 6, y);
    y += line;
    TextStyle list = style;
    list.size = theme.font_size * 0.9;
    list.wrap_width = box.w - 12;
    canvas.draw_text(visited, list, box.x + 6, y);
  }
  pen.restore();
}

}  // namespace scenetree::render::detail
