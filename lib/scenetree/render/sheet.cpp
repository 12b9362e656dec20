// The task sheet: the task page (title, wrapped task text, the figure
// without the answer) and one solution page per part, slide-sized like the
// frames so that a lecturer can show either.
#include <scenetree/render/sheet.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string_view>

#include <scenetree/core/error.hpp>
#include <scenetree/render/canvas.hpp>
#include <scenetree/render/panels.hpp>

namespace scenetree::render {
namespace {

using namespace detail;

double margin_of(const Theme& theme) {
  return std::clamp(std::min(theme.width, theme.height) * 0.03, 6.0, 28.0);
}

const std::string& text_of(const Theme& theme, const Caption& caption) {
  if (theme.language == "cs") return caption.cs.empty() ? caption.en : caption.cs;
  return caption.en.empty() ? caption.cs : caption.en;
}

void draw_rule(const Canvas& canvas, double x0, double y0, double x1, double y1) {
  cairo_t* cr = canvas.cr();
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
  cairo_set_line_width(cr, 0.8);
  cairo_stroke(cr);
}

TextStyle plain_style(const Theme& theme, double size) {
  TextStyle style;
  style.size = size;
  style.color = parse_color(theme.text);
  return style;
}

// A wrapped text at the largest size from `size` down that fits `max_h`.
TextStyle fitted(const Canvas& canvas, const std::string& markup, TextStyle style, double max_h) {
  for (; style.size > 8; style.size -= 0.5)
    if (canvas.measure(markup, style).h <= max_h) break;
  return style;
}

// The heading of a page: bold on the left, the rest after it, `right` at the
// right end. Returns the y below its rule.
double draw_heading(const Canvas& canvas, const Theme& theme, const std::string& bold,
                    const std::string& rest, const std::string& right) {
  const double m = margin_of(theme);
  const double width = theme.width - 2 * m;
  TextStyle right_style = plain_style(theme, theme.font_size * 0.95);
  right_style.color = mix(parse_color(theme.text), {1, 1, 1}, 0.3);
  const std::string right_markup = escape_markup(right);
  const Box r = canvas.measure(right_markup, right_style);
  TextStyle style = plain_style(theme, theme.font_size * 1.3);
  style.wrap_width = width - (right.empty() ? 0 : r.w + 16);
  const std::string markup = "<b>" + bold + "</b>" + (rest.empty() ? "" : "   " + rest);
  style = fitted(canvas, markup, style, theme.height * 0.14);
  const Box drawn = canvas.draw_text(markup, style, m, m);
  if (!right.empty()) canvas.draw_text(right_markup, right_style, theme.width - m, m + 2, 1, 0);
  const double y = std::max(drawn.bottom(), m + r.h) + 5;
  draw_rule(canvas, m, y, theme.width - m, y);
  return y + 8;
}

std::string structure_name(const Theme& theme, StructureKind structure) {
  const Words& noun = structure_facts(structure).noun;
  return tr(theme, noun.en.c_str(), noun.cs.c_str());
}

// Draws the scene panel centred in `box`.
void draw_scene_centred(const Canvas& canvas, const Theme& theme, const Scene& scene,
                        const SceneMarks& marks, Box box) {
  const Box used = scene_panel_extent(canvas, theme, scene, marks, box);
  box.x += std::max(0.0, (box.w - used.w) / 2);
  box.y += std::max(0.0, (box.h - used.h) / 2);
  draw_scene_panel(canvas, theme, scene, marks, box);
}

// Czech typesetting keeps a one-letter preposition or conjunction (v, s,
// k, z, o, u, a, i) off the end of a line: a no-break space after it.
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

void draw_task_page(const Canvas& canvas, const Theme& theme, const Sheet& sheet) {
  const double m = margin_of(theme);
  const double top = draw_heading(canvas, theme, escape_markup(sheet.id),
                                  escape_markup(text_of(theme, sheet.title)), "");
  TextStyle task = plain_style(theme, theme.font_size * 1.05);
  task.wrap_width = theme.width - 2 * m;
  const std::string& text = text_of(theme, sheet.task);
  const std::string markup = caption_markup(theme.language == "cs" ? bind_short_words(text) : text);
  task = fitted(canvas, markup, task, theme.height * 0.3);
  const Box drawn = canvas.draw_text(markup, task, m, top);
  SceneMarks marks;
  if (sheet.tree) marks.tree = &*sheet.tree;
  if (sheet.ray) marks.rays = {*sheet.ray};
  marks.query_point = sheet.point;
  const double figure_top = drawn.bottom() + 10;
  draw_scene_centred(canvas, theme, sheet.scene, marks,
                     {m, figure_top, theme.width - 2 * m, theme.height - m - figure_top});
}

std::string object_name(const Scene& scene, int object) {
  if (object < 0 || object >= static_cast<int>(scene.objects.size())) return "?";
  return scene.objects[object].id;
}

std::string node_list(const TreeModel& tree, const std::vector<int>& nodes) {
  std::string out;
  for (int n : nodes) {
    if (!out.empty()) out += ' ';
    out += node_label(tree, n);
  }
  return out.empty() ? "\xE2\x80\x93" : out;  // an en dash for nothing
}

std::string case_name(const Theme& theme, KdCase c) {
  const bool cs = theme.language == "cs";
  switch (c) {
    case KdCase::near:
      return cs ? "6(1)" : "6.1";
    case KdCase::far:
      return cs ? "6(2)" : "6.2";
    case KdCase::both:
      return cs ? "6(3)" : "6.3";
  }
  return "";
}

// The steps of a trace as table rows (Pango markup), the header first.
std::vector<std::vector<std::string>> step_rows(const Theme& theme, const Trace& trace) {
  const bool cs = theme.language == "cs";
  const std::string none = "\xE2\x80\x93";
  std::vector<std::vector<std::string>> rows;
  rows.push_back({cs ? "krok" : "step", cs ? "uzel" : "node", "t(P<sub>N</sub>)",
                  "t(P<sub>F</sub>)", "t(P)", cs ? "případ" : "case", cs ? "vloženo" : "pushed",
                  cs ? "zásobník" : "stack", cs ? "testováno" : "tested"});
  auto number = [&](const std::optional<double>& v) { return v ? format_number(*v, cs) : none; };
  for (const TraceStep& s : trace.steps) {
    std::vector<std::string> row;
    row.push_back(std::to_string(s.index));
    std::string node;
    switch (s.action) {
      case StepAction::start:
        node = "start";
        break;
      case StepAction::done:
        node = cs ? "konec" : "done";
        break;
      default:
        node = escape_markup(s.label.empty() ? node_label(trace.tree, s.node) : s.label);
        if (s.action == StepAction::prune) node += cs ? " (zahozen)" : " (pruned)";
    }
    row.push_back(node);
    row.push_back(number(s.interval ? std::optional<double>(s.interval->t_enter) : std::nullopt));
    row.push_back(number(s.interval ? std::optional<double>(s.interval->t_exit) : std::nullopt));
    row.push_back(number(s.t_split));
    row.push_back(s.kd_case ? case_name(theme, *s.kd_case) : none);
    row.push_back(escape_markup(s.pushed.empty() ? none : node_list(trace.tree, s.pushed)));
    row.push_back(escape_markup(node_list(trace.tree, s.stack)));
    std::string tested;
    if (s.grid) {
      tested += (cs ? "buňka (" : "cell (") + std::to_string(s.grid->cell.ix) + "," +
                std::to_string(s.grid->cell.iy) + ")";
    }
    for (const BvhBoxTest& b : s.box_tests) {
      if (!tested.empty()) tested += ", ";
      tested += escape_markup(node_label(trace.tree, b.node)) + ": " +
                (b.hit ? "t = " + format_number(b.interval.t_enter, cs) : (cs ? "mine" : "miss"));
    }
    for (const ObjectTest& t : s.tested) {
      if (!tested.empty()) tested += ", ";
      tested += escape_markup(object_name(trace.scene, t.object)) + ": " +
                (t.hit ? "t = " + format_number(t.t, cs) : (cs ? "mine" : "miss"));
    }
    if (s.has_accepted && s.accepted >= 0)
      tested += " \xE2\x87\x92 <b>" + escape_markup(object_name(trace.scene, s.accepted)) + "</b>";
    if (s.action == StepAction::done) {
      tested = trace.result.hit()
                   ? "<b>" + escape_markup(object_name(trace.scene, trace.result.object)) +
                         "</b>, t = " + format_number(trace.result.t, cs)
                   : std::string(cs ? "žádný průsečík" : "no hit");
    }
    row.push_back(tested.empty() ? none : tested);
    rows.push_back(std::move(row));
  }
  // Columns the structure never fills (t(P) and the case of a BVH) go.
  std::vector<std::vector<std::string>> kept(rows.size());
  for (std::size_t c = 0; c < rows.front().size(); ++c) {
    bool used = c < 2;
    for (std::size_t r = 1; r < rows.size() && !used; ++r) used = rows[r][c] != none;
    if (!used) continue;
    for (std::size_t r = 0; r < rows.size(); ++r) kept[r].push_back(rows[r][c]);
  }
  return kept;
}

// A table fitted into `box`: the type shrinks until every column and row fits.
void draw_table(const Canvas& canvas, const Theme& theme,
                const std::vector<std::vector<std::string>>& rows, const Box& box) {
  if (rows.empty()) return;
  const std::size_t columns = rows.front().size();
  const double pad = 8;
  auto measure = [&](double size, std::vector<double>& widths, double& row_h) {
    widths.assign(columns, 0);
    row_h = 0;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      TextStyle style = plain_style(theme, size);
      style.bold = r == 0;
      for (std::size_t c = 0; c < columns && c < rows[r].size(); ++c) {
        const Box b = canvas.measure(rows[r][c], style);
        widths[c] = std::max(widths[c], b.w + 2 * pad * size / theme.font_size);
        row_h = std::max(row_h, b.h * 1.3);
      }
    }
    double total = 0;
    for (double w : widths) total += w;
    return total;
  };
  // Up to a third larger than the body text: the table is read from afar.
  double size = theme.font_size * 1.35;
  std::vector<double> widths;
  double row_h = 0;
  for (int round = 0; round < 4; ++round) {
    const double total = measure(size, widths, row_h);
    const double scale = std::min({1.0, box.w / total, box.h / (row_h * rows.size())});
    if (scale >= 0.995) break;
    size = std::max(5.0, size * scale * 0.98);
  }
  measure(size, widths, row_h);
  const Rgb ink = parse_color(theme.text);
  // A very long trace still fits at the smallest size no more: it is cut
  // at the box rather than drawn over the page's edge.
  cairo_t* cr = canvas.cr();
  cairo_save(cr);
  cairo_rectangle(cr, box.x, box.y, box.w, box.h);
  cairo_clip(cr);
  double y = box.y;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    double total = 0;
    for (double w : widths) total += w;
    const Box line{box.x, y, std::min(total, box.w), row_h};
    if (r == 0)
      canvas.fill_box(line, mix(parse_color(theme.stack_marker), {1, 1, 1}, 0.85));
    else if (r % 2 == 0)
      canvas.fill_box(line, mix(ink, {1, 1, 1}, 0.95));
    double x = box.x;
    TextStyle style = plain_style(theme, size);
    style.bold = r == 0;
    for (std::size_t c = 0; c < columns && c < rows[r].size(); ++c) {
      canvas.draw_text(rows[r][c], style, x + pad * size / theme.font_size, y + row_h / 2, 0, 0.5);
      x += widths[c];
    }
    y += row_h;
  }
  cairo_restore(cr);
}

std::string result_text(const Theme& theme, const Trace& trace) {
  if (!trace.result.hit()) return tr(theme, "no hit", "žádný průsečík");
  return std::string(tr(theme, "nearest hit ", "nejbližší průsečík ")) +
         object_name(trace.scene, trace.result.object) +
         ", t = " + format_number(trace.result.t, theme.language == "cs");
}

std::string solution_word(const Theme& theme) {
  return tr(theme, "Solution", "Řešení");
}

void draw_trace_solution(const Canvas& canvas, const Theme& theme, const Sheet& sheet,
                         const SheetSolution& solution) {
  const Trace& trace = *solution.trace;
  const double m = margin_of(theme);
  const std::string heading = text_of(theme, solution.heading).empty()
                                  ? structure_name(theme, trace.structure)
                                  : text_of(theme, solution.heading);
  const double top =
      draw_heading(canvas, theme, escape_markup(solution_word(theme) + " \xC2\xB7 " + sheet.id),
                   escape_markup(heading), result_text(theme, trace));
  const Box region{m, top, theme.width - 2 * m, theme.height - m - top};

  // The final frame: every leaf visited faded, the result marked.
  std::vector<char> done(trace.tree.nodes.size(), 0);
  int result_leaf = -1;
  for (const TraceStep& s : trace.steps) {
    if (s.action != StepAction::leaf || s.node < 0 ||
        s.node >= static_cast<int>(trace.tree.nodes.size()))
      continue;
    done[s.node] = 1;
    if (s.accepted >= 0) result_leaf = s.node;
  }
  SceneMarks scene;
  scene.tree = &trace.tree;
  scene.rays = {trace.ray};
  scene.done_nodes = done;
  if (trace.result.hit()) scene.best = trace.result;
  scene.final_result = true;
  const double left_w = region.w * 0.42;
  // A grid has no tree diagram: its scene takes the whole column.
  const bool diagram = !structure_facts(trace.structure).cell_walk;
  const Box scene_box{region.x, region.y, left_w, diagram ? region.h * 0.58 : region.h};
  draw_scene_centred(canvas, theme, trace.scene, scene, scene_box);
  if (diagram) {
    const Box tree_box{region.x, scene_box.bottom() + 8, left_w,
                       region.bottom() - scene_box.bottom() - 8};
    draw_rule(canvas, tree_box.x, tree_box.y - 4, tree_box.right(), tree_box.y - 4);
    TreeMarks tree;
    tree.done_nodes = done;
    tree.result_leaf = result_leaf;
    draw_tree_panel(canvas, theme, trace.tree, tree, tree_box);
  }
  const Box table{region.x + left_w + 16, region.y, region.w - left_w - 16, region.h};
  draw_rule(canvas, table.x - 8, table.y, table.x - 8, table.bottom());
  draw_table(canvas, theme, step_rows(theme, trace), table);
}

void draw_tree_solution(const Canvas& canvas, const Theme& theme, const Sheet& sheet,
                        const SheetSolution& solution) {
  const TreeModel& tree = *solution.tree;
  const double m = margin_of(theme);
  const TreeStats stats = compute_stats(tree, static_cast<int>(sheet.scene.objects.size()));
  std::optional<TreePointQuery> query;
  if (solution.point) query = locate_point(tree, sheet.scene, *solution.point);
  std::string bodies;
  if (query)
    for (int o : query->objects) {
      if (!bodies.empty()) bodies += ", ";
      bodies += sheet.scene.objects[static_cast<std::size_t>(o)].id;
    }
  const bool cs = theme.language == "cs";
  const std::string summary =
      query ? (cs ? std::string("navštíveno uzlů: ") : std::string("nodes entered: ")) +
                  node_list(tree, query->nodes_entered) +
                  (cs ? "; bod leží v: " : "; the point lies in: ") +
                  (bodies.empty() ? std::string(cs ? "žádném tělese" : "no body") : bodies)
      : theme.language == "cs"
          ? "listy: " + std::to_string(stats.leaves) +
                " (prázdné: " + std::to_string(stats.empty_leaves) +
                "), hloubka: " + std::to_string(stats.depth) +
                ", rozdělená tělesa: " + std::to_string(stats.cut_objects)
          : std::to_string(stats.leaves) + " leaves (" + std::to_string(stats.empty_leaves) +
                " empty), depth " + std::to_string(stats.depth) +
                ", bodies cut: " + std::to_string(stats.cut_objects);
  const std::string heading = text_of(theme, solution.heading).empty()
                                  ? structure_name(theme, tree.structure)
                                  : text_of(theme, solution.heading);
  const double top =
      draw_heading(canvas, theme, escape_markup(solution_word(theme) + " \xC2\xB7 " + sheet.id),
                   escape_markup(heading), summary);
  const Box region{m, top, theme.width - 2 * m, theme.height - m - top};
  SceneMarks marks;
  marks.tree = &tree;
  TreeMarks tree_marks;
  if (query) {
    marks.entered_nodes = query->nodes_entered;
    marks.query_point = solution.point;
    tree_marks.highlighted = query->nodes_entered;
  }
  const Box room{region.x, region.y, region.w * 0.6, region.h};
  const Box used = scene_panel_extent(canvas, theme, sheet.scene, marks, room);
  const Box scene_box{region.x, region.y + (region.h - used.h) / 2, used.w, used.h};
  draw_scene_panel(canvas, theme, sheet.scene, marks, scene_box);
  const Box tree_box{scene_box.right() + 16, region.y, region.right() - scene_box.right() - 16,
                     region.h};
  draw_rule(canvas, tree_box.x - 8, tree_box.y, tree_box.x - 8, tree_box.bottom());
  draw_tree_panel(canvas, theme, tree, tree_marks, tree_box);
}

void draw_solution(const Canvas& canvas, const Theme& theme, const Sheet& sheet,
                   const SheetSolution& solution) {
  canvas.fill_box({0, 0, theme.width, theme.height}, parse_color(theme.background));
  if (solution.trace)
    draw_trace_solution(canvas, theme, sheet, solution);
  else if (solution.tree)
    draw_tree_solution(canvas, theme, sheet, solution);
}

}  // namespace

std::string solution_path(const std::string& path, int index) {
  const std::filesystem::path p(path);
  std::string name = p.stem().string() + "-solution";
  if (index > 0) {
    name += '-';
    name += std::to_string(index + 1);
  }
  return (p.parent_path() / (name + p.extension().string())).string();
}

std::vector<std::string> render_sheet(const Sheet& sheet, const Theme& theme,
                                      const std::string& path) {
  const Format format = format_for_path(path);
  if (!(std::isfinite(theme.width) && std::isfinite(theme.height) && theme.width > 0 &&
        theme.height > 0 && theme.width <= 10000 && theme.height <= 10000))
    throw InputError("", "/width", "the frame size must be greater than 0 and at most 10000");
  std::vector<std::string> written;
  if (format == Format::pdf) {
    Canvas canvas(format, path, theme.width, theme.height, theme.font);
    // Variants made from one seed must be the same files, byte for byte.
    canvas.set_pdf_creation_date("2000-01-01T00:00:00Z");
    canvas.fill_box({0, 0, theme.width, theme.height}, parse_color(theme.background));
    draw_task_page(canvas, theme, sheet);
    for (const SheetSolution& solution : sheet.solutions) {
      canvas.next_page();
      draw_solution(canvas, theme, sheet, solution);
    }
    canvas.finish();
    written.push_back(path);
    return written;
  }
  {
    Canvas canvas(format, path, theme.width, theme.height, theme.font);
    canvas.fill_box({0, 0, theme.width, theme.height}, parse_color(theme.background));
    draw_task_page(canvas, theme, sheet);
    canvas.finish();
    written.push_back(path);
  }
  for (std::size_t i = 0; i < sheet.solutions.size(); ++i) {
    const std::string out = solution_path(path, static_cast<int>(i));
    Canvas canvas(format, out, theme.width, theme.height, theme.font);
    draw_solution(canvas, theme, sheet, sheet.solutions[i]);
    canvas.finish();
    written.push_back(out);
  }
  return written;
}

}  // namespace scenetree::render
