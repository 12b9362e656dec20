// The parts every task sheet's page is made of: the heading, the task text,
// tables (sheet_page.hpp).
#include <scenetree/render/sheet_page.hpp>

#include <algorithm>
#include <string_view>

namespace scenetree::render::detail {
namespace {

// A wrapped text at the largest size from `size` down that fits `max_h`.
TextStyle fitted(const Canvas& canvas, const std::string& markup, TextStyle style, double max_h) {
  for (; style.size > 8; style.size -= 0.5)
    if (canvas.measure(markup, style).h <= max_h) break;
  return style;
}

}  // namespace

double sheet_margin(const Theme& theme) {
  return std::clamp(std::min(theme.width, theme.height) * 0.03, 6.0, 28.0);
}

const std::string& caption_text(const Theme& theme, const Caption& caption) {
  if (theme.language == "cs") return caption.cs.empty() ? caption.en : caption.cs;
  return caption.en.empty() ? caption.cs : caption.en;
}

TextStyle sheet_text_style(const Theme& theme, double size) {
  TextStyle style;
  style.size = size;
  style.color = parse_color(theme.text);
  return style;
}

void draw_sheet_rule(const Canvas& canvas, double x0, double y0, double x1, double y1) {
  Drawing& pen = canvas.pen();
  pen.move_to(x0, y0);
  pen.line_to(x1, y1);
  pen.set_color({0.85, 0.85, 0.85});
  pen.set_line_width(0.8);
  pen.stroke();
}

double draw_sheet_heading(const Canvas& canvas, const Theme& theme, const std::string& bold,
                          const std::string& rest, const std::string& right) {
  const Group group(canvas, "heading");
  const double m = sheet_margin(theme);
  const double width = theme.width - 2 * m;
  TextStyle right_style = sheet_text_style(theme, theme.font_size * 0.95);
  right_style.color = mix(parse_color(theme.text), {1, 1, 1}, 0.3);
  const std::string right_markup = escape_markup(right);
  const Box r = canvas.measure(right_markup, right_style);
  TextStyle style = sheet_text_style(theme, theme.font_size * 1.3);
  style.wrap_width = width - (right.empty() ? 0 : r.w + 16);
  const std::string markup = "<b>" + bold + "</b>" + (rest.empty() ? "" : "   " + rest);
  style = fitted(canvas, markup, style, theme.height * 0.14);
  const Box drawn = canvas.draw_text(markup, style, m, m);
  if (!right.empty()) canvas.draw_text(right_markup, right_style, theme.width - m, m + 2, 1, 0);
  const double y = std::max(drawn.bottom(), m + r.h) + 5;
  draw_sheet_rule(canvas, m, y, theme.width - m, y);
  return y + 8;
}

std::string solution_word(const Theme& theme) {
  return tr(theme, "Solution", "Řešení");
}

std::string bind_short_words(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    const bool word_start = i == 0 || text[i - 1] == ' ' || text[i - 1] == '(';
    if (word_start && i + 1 < text.size() && text[i + 1] == ' ' &&
        std::string_view("vskzouaiVSKZOUAI").find(text[i]) != std::string_view::npos) {
      out += "\u00A0";
      ++i;  // the space it replaces
    }
  }
  return out;
}

Box draw_task_text(const Canvas& canvas, const Theme& theme, const Caption& task, double top) {
  const Group group(canvas, "task");
  const double m = sheet_margin(theme);
  TextStyle style = sheet_text_style(theme, theme.font_size * 1.05);
  style.wrap_width = theme.width - 2 * m;
  const std::string& text = caption_text(theme, task);
  const std::string markup = caption_markup(theme.language == "cs" ? bind_short_words(text) : text);
  style = fitted(canvas, markup, style, theme.height * 0.3);
  return canvas.draw_text(markup, style, m, top);
}

double TableLayout::width() const {
  double total = 0;
  for (double w : widths) total += w;
  return total;
}

TableLayout measure_table(const Canvas& canvas, const Theme& theme,
                          const std::vector<std::vector<std::string>>& rows, double size) {
  TableLayout out;
  out.size = size;
  if (rows.empty()) return out;
  const std::size_t columns = rows.front().size();
  const double pad = 8;
  out.widths.assign(columns, 0);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    TextStyle style = sheet_text_style(theme, size);
    style.bold = r == 0;
    for (std::size_t c = 0; c < columns && c < rows[r].size(); ++c) {
      const Box b = canvas.measure(rows[r][c], style);
      out.widths[c] = std::max(out.widths[c], b.w + 2 * pad * size / theme.font_size);
      out.row_h = std::max(out.row_h, b.h * 1.3);
    }
  }
  return out;
}

void draw_table_rows(const Canvas& canvas, const Theme& theme,
                     const std::vector<std::vector<std::string>>& rows, const TableLayout& layout,
                     const Box& box) {
  if (rows.empty()) return;
  const std::size_t columns = layout.widths.size();
  const double pad = 8;
  const double size = layout.size;
  const double row_h = layout.row_h;
  const Rgb ink = parse_color(theme.text);
  // A very long trace still fits at the smallest size no more: it is cut
  // at the box rather than drawn over the page's edge.
  Drawing& pen = canvas.pen();
  pen.save();
  pen.rectangle(box.x, box.y, box.w, box.h);
  pen.clip();
  double y = box.y;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Box line{box.x, y, std::min(layout.width(), box.w), row_h};
    if (r == 0)
      canvas.fill_box(line, mix(parse_color(theme.stack_marker), {1, 1, 1}, 0.85));
    else if (r % 2 == 0)
      canvas.fill_box(line, mix(ink, {1, 1, 1}, 0.95));
    double x = box.x;
    TextStyle style = sheet_text_style(theme, size);
    style.bold = r == 0;
    for (std::size_t c = 0; c < columns && c < rows[r].size(); ++c) {
      canvas.draw_text(rows[r][c], style, x + pad * size / theme.font_size, y + row_h / 2, 0, 0.5);
      x += layout.widths[c];
    }
    y += row_h;
  }
  pen.restore();
}

void draw_table(const Canvas& canvas, const Theme& theme,
                const std::vector<std::vector<std::string>>& rows, const Box& box) {
  const Group group(canvas, "table");
  if (rows.empty()) return;
  // Up to a third larger than the body text: the table is read from afar.
  double size = theme.font_size * 1.35;
  for (int round = 0; round < 4; ++round) {
    const TableLayout at = measure_table(canvas, theme, rows, size);
    const double scale =
        std::min({1.0, box.w / at.width(), box.h / (at.row_h * static_cast<double>(rows.size()))});
    if (scale >= 0.995) break;
    size = std::max(5.0, size * scale * 0.98);
  }
  draw_table_rows(canvas, theme, rows, measure_table(canvas, theme, rows, size), box);
}

}  // namespace scenetree::render::detail
