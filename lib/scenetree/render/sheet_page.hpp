// Internal to the renderer: what the pages of every task sheet share, the
// spatial ones (sheet.cpp) and the scene-graph ones (scenegraph_view.cpp):
// the margin, the heading over its rule, the wrapped task text, tables.
#pragma once

#include <string>
#include <vector>

#include <scenetree/render/canvas.hpp>

namespace scenetree::render::detail {

/// The margin around a sheet's page.
double sheet_margin(const Theme& theme);
/// The caption in the theme's language, the other one when that is empty.
const std::string& caption_text(const Theme& theme, const Caption& caption);
/// Body text of a sheet in the theme's colour.
TextStyle sheet_text_style(const Theme& theme, double size);
/// A light horizontal or vertical rule between the parts of a page.
void draw_sheet_rule(const Canvas& canvas, double x0, double y0, double x1, double y1);

/// The heading of a page: `bold` (markup) on the left, `rest` (markup) after
/// it, the plain text `right` at the right end, a rule under all. Returns
/// the y where the page's body starts.
double draw_sheet_heading(const Canvas& canvas, const Theme& theme, const std::string& bold,
                          const std::string& rest, const std::string& right);
/// "Solution" or "Řešení", the first word of a solution page's heading.
std::string solution_word(const Theme& theme);

/// Czech typesetting keeps a one-letter preposition or conjunction (v, s,
/// k, z, o, u, a, i) off the end of a line: a no-break space after it.
std::string bind_short_words(const std::string& text);
/// The task text of a task page from `top`, wrapped across the page, at most
/// 30 % of the page high; returns the box it took.
Box draw_task_text(const Canvas& canvas, const Theme& theme, const Caption& task, double top);

/// A table's rows (Pango markup, the header row first) measured at one size:
/// the widths of the columns and the height of every row.
struct TableLayout {
  double size = 13;
  std::vector<double> widths;
  double row_h = 0;

  double width() const;
};
TableLayout measure_table(const Canvas& canvas, const Theme& theme,
                          const std::vector<std::vector<std::string>>& rows, double size);
/// Draws the rows (the first one as the header) from the top of `box` with
/// `layout`, which may be measured over more rows than these (the pages of
/// one long table keep their columns); anything beyond `box` is cut off.
void draw_table_rows(const Canvas& canvas, const Theme& theme,
                     const std::vector<std::vector<std::string>>& rows, const TableLayout& layout,
                     const Box& box);
/// A table fitted into `box`: the type shrinks until every column and row fits.
void draw_table(const Canvas& canvas, const Theme& theme,
                const std::vector<std::vector<std::string>>& rows, const Box& box);

}  // namespace scenetree::render::detail
