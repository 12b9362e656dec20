// The task sheet: the task page (title, wrapped task text, the figure
// without the answer) and one solution page per part, slide-sized like the
// frames so that a lecturer can show either.
#include <scenetree/render/sheet.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <scenetree/core/error.hpp>
#include <scenetree/render/canvas.hpp>
#include <scenetree/render/panels.hpp>
#include <scenetree/render/sheet_page.hpp>

namespace scenetree::render {
namespace {

using namespace detail;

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

void draw_task_page(const Canvas& canvas, const Theme& theme, const Sheet& sheet) {
  const double m = sheet_margin(theme);
  const double top = draw_sheet_heading(canvas, theme, escape_markup(sheet.id),
                                        escape_markup(caption_text(theme, sheet.title)), "");
  const Box drawn = draw_task_text(canvas, theme, sheet.task, top);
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
    row.push_back(std::to_string(s.index + 1));  // steps count from 1, as the frames do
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
      tested +=
          escape_markup(node_label(trace.tree, b.node)) + ": " +
          (b.hit ? "t = " + format_number(b.interval.t_enter, cs) : (cs ? "neprotnuto" : "miss"));
    }
    for (const ObjectTest& t : s.tested) {
      if (!tested.empty()) tested += ", ";
      tested += escape_markup(object_name(trace.scene, t.object)) + ": " +
                (t.hit ? "t = " + format_number(t.t, cs) : (cs ? "neprotnuto" : "miss"));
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

std::string result_text(const Theme& theme, const Trace& trace) {
  if (!trace.result.hit()) return tr(theme, "no hit", "žádný průsečík");
  return std::string(tr(theme, "nearest hit ", "nejbližší průsečík ")) +
         object_name(trace.scene, trace.result.object) +
         ", t = " + format_number(trace.result.t, theme.language == "cs");
}

void draw_trace_solution(const Canvas& canvas, const Theme& theme, const Sheet& sheet,
                         const SheetSolution& solution) {
  const Trace& trace = *solution.trace;
  const double m = sheet_margin(theme);
  const std::string heading = caption_text(theme, solution.heading).empty()
                                  ? structure_name(theme, trace.structure)
                                  : caption_text(theme, solution.heading);
  const double top = draw_sheet_heading(
      canvas, theme, escape_markup(solution_word(theme) + " \xC2\xB7 " + sheet.id),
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
  // The scene as large as the column's width allows in 58 % of the height;
  // the tree diagram takes what the scene leaves (its labels need the room).
  Box scene_box{region.x, region.y, left_w, diagram ? region.h * 0.58 : region.h};
  if (diagram) scene_box.h = scene_panel_extent(canvas, theme, trace.scene, scene, scene_box).h;
  draw_scene_centred(canvas, theme, trace.scene, scene, scene_box);
  if (diagram) {
    const Box tree_box{region.x, scene_box.bottom() + 8, left_w,
                       region.bottom() - scene_box.bottom() - 8};
    draw_sheet_rule(canvas, tree_box.x, tree_box.y - 4, tree_box.right(), tree_box.y - 4);
    TreeMarks tree;
    tree.done_nodes = done;
    tree.result_leaf = result_leaf;
    draw_tree_panel(canvas, theme, trace.tree, tree, tree_box);
  }
  const Box table{region.x + left_w + 16, region.y, region.w - left_w - 16, region.h};
  draw_sheet_rule(canvas, table.x - 8, table.y, table.x - 8, table.bottom());
  draw_table(canvas, theme, step_rows(theme, trace), table);
}

void draw_tree_solution(const Canvas& canvas, const Theme& theme, const Sheet& sheet,
                        const SheetSolution& solution) {
  const TreeModel& tree = *solution.tree;
  const double m = sheet_margin(theme);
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
  // Bodies cut tell a subdivision's cost; bounding volumes never cut a body.
  const std::string cut =
      structure_facts(tree.structure).bounding_volumes
          ? std::string()
          : (cs ? ", protnutá tělesa: " : ", bodies cut: ") + std::to_string(stats.cut_objects);
  const std::string summary =
      query ? (cs ? std::string("navštíveno uzlů: ") : std::string("nodes entered: ")) +
                  node_list(tree, query->nodes_entered) +
                  (cs ? "; bod leží v: " : "; the point lies in: ") +
                  (bodies.empty() ? std::string(cs ? "žádném tělese" : "no body") : bodies)
      : theme.language == "cs"
          ? "listy: " + std::to_string(stats.leaves) +
                " (prázdné: " + std::to_string(stats.empty_leaves) +
                "), hloubka: " + std::to_string(stats.depth) + cut
          : std::to_string(stats.leaves) + " leaves (" + std::to_string(stats.empty_leaves) +
                " empty), depth " + std::to_string(stats.depth) + cut;
  const std::string heading = caption_text(theme, solution.heading).empty()
                                  ? structure_name(theme, tree.structure)
                                  : caption_text(theme, solution.heading);
  const double top = draw_sheet_heading(
      canvas, theme, escape_markup(solution_word(theme) + " \xC2\xB7 " + sheet.id),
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
  draw_sheet_rule(canvas, tree_box.x - 8, tree_box.y, tree_box.x - 8, tree_box.bottom());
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

DisplayList draw_sheet(const Sheet& sheet, const Theme& theme, const TextMeasurer& measurer) {
  if (!(std::isfinite(theme.width) && std::isfinite(theme.height) && theme.width > 0 &&
        theme.height > 0 && theme.width <= 10000 && theme.height <= 10000))
    throw InputError("", "/width", "the frame size must be greater than 0 and at most 10000");
  DisplayList list(theme.width, theme.height, theme.font, measurer);
  const Canvas canvas(list, theme.width, theme.height);
  canvas.fill_box({0, 0, theme.width, theme.height}, parse_color(theme.background));
  draw_task_page(canvas, theme, sheet);
  for (const SheetSolution& solution : sheet.solutions) {
    canvas.next_page();
    draw_solution(canvas, theme, sheet, solution);
  }
  return list;
}

}  // namespace scenetree::render
