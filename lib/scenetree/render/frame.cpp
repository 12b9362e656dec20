// A frame is one step of a trace: a header line (step number, action, mode),
// the scene panel on the left, the tree diagram and the stack on the right,
// the caption across the bottom (with theme.figure_only the panels alone).
// The layout depends on the trace only, not on the step, so that the panels
// stay put from page to page of a PDF.
#include <algorithm>
#include <cmath>

#include <scenetree/core/error.hpp>
#include <scenetree/render/canvas.hpp>
#include <scenetree/render/panels.hpp>

namespace scenetree::render {

namespace {

using namespace detail;

struct FrameLayout {
  Box header;
  Box scene;
  Box tree;
  Box stack;
  Box caption;
  double caption_size = 15;
  int max_stack = 0;
};

const std::string& caption_text(const Theme& theme, const Caption& caption) {
  if (theme.language == "cs") return caption.cs.empty() ? caption.en : caption.cs;
  return caption.en.empty() ? caption.cs : caption.en;
}

SceneMarks base_marks(const Trace& trace) {
  SceneMarks marks;
  marks.tree = &trace.tree;
  marks.rays = {trace.ray};
  return marks;
}

FrameLayout layout_frame(const Canvas& canvas, const Theme& theme, const Trace& trace,
                         const TreeDiagramCache& tree_diagram) {
  FrameLayout f;
  const double m = frame_margin(theme);
  const double W = theme.width, H = theme.height;

  double top = m;
  double bottom = H - m;
  if (!theme.figure_only) {
    const double header_h = canvas.measure("Krok 1", frame_header_style(theme)).h + 4;
    f.header = {m, m, W - 2 * m, header_h};

    // The caption: as tall as the longest one of the trace; smaller type when
    // that would take more than a quarter of the frame.
    std::vector<std::string> captions;
    for (const TraceStep& step : trace.steps)
      captions.push_back(caption_markup(caption_text(theme, step.caption)));
    const CaptionFit fit = fit_captions(canvas, captions, std::max(15.0, theme.font_size * 1.15),
                                        W - 2 * m, H, 0.25, 0.3);
    const double caption_h = fit.height;
    f.caption_size = fit.size;
    f.caption = {m, H - m - caption_h, W - 2 * m, caption_h};
    top = f.header.bottom() + 8;
    bottom = f.caption.y - 10;
  }
  const Box region{m, top, W - 2 * m, std::max(10.0, bottom - top)};

  for (const TraceStep& step : trace.steps) {
    f.max_stack = std::max(f.max_stack, static_cast<int>(step.stack.size()));
  }
  const double gap = 14;
  const double entry = theme.font_size * 1.9;
  const double stack_need = theme.font_size * 1.6 + std::max(1, f.max_stack) * entry;

  if (region.h > region.w * 0.9) {
    // Portrait: the scene on top, the tree and the stack side by side below.
    const Box scene_room{region.x, region.y, region.w, region.h * 0.55};
    const Box used = scene_panel_extent(canvas, theme, trace.scene, base_marks(trace), scene_room);
    f.scene = {region.x + (region.w - used.w) / 2, region.y, used.w, used.h};
    const double below = f.scene.bottom() + gap;
    const double h = region.bottom() - below;
    const double stack_w = std::clamp(theme.font_size * 16, region.w * 0.3, region.w * 0.45);
    f.tree = {region.x, below, region.w - stack_w - gap, h};
    f.stack = {f.tree.right() + gap, below, stack_w, h};
    return f;
  }

  // Landscape: the scene takes up to 71% of the width, as much as its aspect
  // allows, centred in the height; the tree and the stack share the rest.
  // On a 4:3 or 16:10 page, or without the header and the caption, a scene
  // bounded by its width leaves room above and below it, and a fixed share
  // would squeeze the diagram or widen it past its size: there the column
  // is as wide as the diagram at full size (the stack fits into less), and
  // the scene has the rest. On a 16:9 page the scene keeps at least the
  // share it has beside a header and a caption, so that leaving them out
  // never makes it smaller.
  double scene_share = 0.71;
  const bool wide_page = W >= H * 1.7;
  if (!wide_page || theme.figure_only) {
    const double diagram = structure_facts(trace.structure).cell_walk
                               ? theme.font_size * 18
                               : tree_panel_width(canvas, theme, trace.tree, &tree_diagram);
    const double column = std::max(diagram, theme.font_size * 12);
    scene_share = std::clamp((region.w - gap - column) / region.w, wide_page ? 0.71 : 0.55, 0.8);
  }
  // A diagram too wide for the column to keep its labels legible takes room
  // from the scene, down to 58 % of the width (the layout rule's last step).
  if (wide_page && !theme.figure_only && !structure_facts(trace.structure).cell_walk) {
    const double legible = tree_legible_width(canvas, theme, trace.tree, &tree_diagram);
    const double column = region.w * (1 - scene_share) - gap;
    if (legible > column) scene_share = std::max(0.58, (region.w - gap - legible) / region.w);
  }
  const Box scene_room{region.x, region.y, region.w * scene_share, region.h};
  const Box used = scene_panel_extent(canvas, theme, trace.scene, base_marks(trace), scene_room);
  f.scene = {region.x, region.y + (region.h - used.h) / 2, used.w, used.h};
  const Box right{f.scene.right() + gap, region.y, region.right() - f.scene.right() - gap,
                  region.h};
  const double stack_h = std::clamp(stack_need, region.h * 0.28, region.h * 0.48);
  f.stack = {right.x, right.bottom() - stack_h, right.w, stack_h};
  f.tree = {right.x, right.y, right.w, right.h - stack_h - 8};
  return f;
}

std::string case_text(const Theme& theme, const TraceStep& step) {
  if (!step.kd_case) return "";
  const KdCaseReason reason = step.kd_reason.value_or(KdCaseReason::between);
  switch (*step.kd_case) {
    case KdCase::near:
      if (reason == KdCaseReason::behind_origin) {
        return tr(theme, "t(P) \xE2\x89\xA4 0: near child", "t(P) \xE2\x89\xA4 0: bližší uzel");
      }
      if (reason == KdCaseReason::parallel) {
        return tr(theme, "ray \xE2\x88\xA5 cut: near child",
                  "paprsek \xE2\x88\xA5 řez: bližší uzel");
      }
      return tr(theme, "6.1: near child", "6(1): bližší uzel");
    case KdCase::far:
      return tr(theme, "6.2: far child", "6(2): vzdálenější uzel");
    case KdCase::both:
      if (reason == KdCaseReason::along_cut) {
        return tr(theme, "ray along the cut: both children", "paprsek v řezu: oba uzly");
      }
      return tr(theme, "6.3: far, then near child", "6(3): vzdálenější, pak bližší uzel");
  }
  return "";
}

std::string object_name(const Trace& trace, int object) {
  if (object < 0 || object >= static_cast<int>(trace.scene.objects.size())) return "?";
  return trace.scene.objects[object].id;
}

// "inner node 1 · 6.3: far, then near child", ..., as Pango markup.
std::string action_text(const Theme& theme, const Trace& trace, const TraceStep& step) {
  const std::string dot = "  \xC2\xB7  ";
  const std::string label =
      escape_markup(step.label.empty() ? node_label(trace.tree, step.node) : step.label);
  switch (step.action) {
    case StepAction::start:
      return step.stack.empty()
                 ? tr(theme, "start: the ray misses the tree", "začátek: paprsek mine strom")
                 : tr(theme, "start: the root on the stack", "začátek: kořen na zásobník");
    case StepAction::inner: {
      std::string out =
          std::string(tr(theme, "inner node ", "vnitřní uzel ")) + "<b>" + label + "</b>";
      const std::string c = case_text(theme, step);
      return c.empty() ? out : out + dot + escape_markup(c);
    }
    case StepAction::leaf: {
      // A grid's cell is named by its column and row, its bodies after it.
      std::string out =
          step.grid ? std::string(tr(theme, "cell ", "buňka ")) + "<b>(" +
                          std::to_string(step.grid->cell.ix) + ", " +
                          std::to_string(step.grid->cell.iy) + ")</b> " + label + dot
                    : std::string(tr(theme, "leaf ", "list ")) + "<b>" + label + "</b>" + dot;
      if (step.tested.empty()) {
        out += tr(theme, "nothing to test", "nic k testování");
      } else {
        out += objects_tested_text(theme, step.tested);
      }
      if (step.accepted >= 0) {
        out += dot + tr(theme, "accepted ", "přijato ") +
               escape_markup(object_name(trace, step.accepted));
      }
      return out;
    }
    case StepAction::prune:
      return std::string(tr(theme, "pruned ", "zahozeno ")) + "<b>" + label + "</b>" + dot +
             tr(theme, "its box begins beyond the nearest hit",
                "obálka začíná za nejbližším průsečíkem");
    case StepAction::done: {
      std::string out = tr(theme, "done", "konec");
      if (trace.result.hit()) {
        out += dot + tr(theme, "nearest hit ", "nejbližší průsečík ") + "<b>" +
               escape_markup(object_name(trace, trace.result.object)) +
               "</b>, t = " + format_number(trace.result.t, theme.language == "cs");
      } else {
        out += dot + tr(theme, "no hit", "žádný průsečík");
      }
      return out;
    }
  }
  return "";
}

std::string mode_text(const Theme& theme, const Trace& trace) {
  std::string out = tr(theme, "mode: ", "režim: ");
  out += trace.options.mode == TraversalMode::lecture ? tr(theme, "lecture", "podle přednášky")
                                                      : tr(theme, "exact", "přesný");
  if (trace.options.mailbox) out += "  \xC2\xB7  mailbox";
  return out;
}

void draw_background(const Canvas& canvas, const Theme& theme) {
  canvas.fill_box({0, 0, theme.width, theme.height}, parse_color(theme.background));
}

void draw_frame(const Canvas& canvas, const Theme& theme, const Trace& trace,
                const FrameLayout& layout, const TreeDiagramCache& diagram, int index,
                const MistakeMarks& mistake = {}) {
  draw_background(canvas, theme);
  const int count = static_cast<int>(trace.steps.size());
  const TraceStep fallback;
  const TraceStep& step = index >= 0 && index < count ? trace.steps[index] : fallback;
  const int node_count = static_cast<int>(trace.tree.nodes.size());
  auto valid_node = [&](int id) { return id >= 0 && id < node_count; };

  // Leaves processed before this step fade; the last accepted leaf is the result's.
  std::vector<char> done(trace.tree.nodes.size(), 0);
  int result_leaf = -1;
  for (int j = 0; j < index && j < count; ++j) {
    const TraceStep& s = trace.steps[j];
    if (s.action != StepAction::leaf || !valid_node(s.node)) continue;
    done[s.node] = 1;
    if (s.accepted >= 0) result_leaf = s.node;
  }

  SceneMarks scene = base_marks(trace);
  scene.done_nodes = done;
  TreeMarks tree;
  tree.stack = step.stack;
  tree.done_nodes = done;
  StackMarks stack;
  stack.stack = step.stack;
  stack.max_size = layout.max_stack;
  if (!mistake.empty()) scene.mistake = tree.mistake = stack.mistake = &mistake;

  switch (step.action) {
    case StepAction::start:
      scene.interval = step.interval;
      break;
    case StepAction::inner:
      scene.current_node = step.node;
      scene.interval = step.interval;
      scene.show_split = true;
      scene.t_split = step.t_split;
      // Exact mode: a hit found earlier outside its cell is still the best known.
      if (step.best.hit()) scene.best = step.best;
      scene.split_label = step.label.empty() ? node_label(trace.tree, step.node) : step.label;
      tree.current = step.node;
      tree.near_child = step.near_child;
      tree.far_child = step.far_child;
      stack.pushed = step.pushed;
      scene.box_tests = step.box_tests;
      break;
    case StepAction::leaf:
      scene.current_node = step.node;
      scene.interval = step.interval;
      scene.tested = step.tested;
      if (step.best.hit()) scene.best = step.best;
      tree.current = step.node;
      break;
    case StepAction::prune:
      scene.pruned = true;
      scene.current_node = step.node;
      scene.interval = step.interval;
      if (step.best.hit()) scene.best = step.best;
      tree.current = step.node;
      break;
    case StepAction::done:
      if (trace.result.hit()) scene.best = trace.result;
      scene.final_result = true;
      tree.result_leaf = result_leaf;
      break;
  }

  if (!theme.figure_only) {
    const std::string number = std::to_string(std::min(index, std::max(0, count - 1)) + 1) + " / " +
                               std::to_string(std::max(1, count));
    const bool legend = mistake.marks_anything();
    draw_header(
        canvas, theme, layout.header, mistake_title(mistake, tr(theme, "Step ", "Krok ") + number),
        action_text(theme, trace, step), legend ? "" : mode_text(theme, trace),
        legend
            ? draw_mistake_legend(canvas, theme, mistake, layout.header.right(), layout.header.cy())
                  .w
            : 0);
    canvas.rule(layout.header.x, layout.header.bottom() + 3, layout.header.right(),
              layout.header.bottom() + 3);
  }

  draw_scene_panel(canvas, theme, trace.scene, scene, layout.scene);
  if (layout.stack.x > layout.tree.x) {
    // Portrait: a rule above the two panels and one between them.
    canvas.rule(layout.tree.x, layout.tree.y - 7, layout.stack.right(), layout.tree.y - 7);
    canvas.rule(layout.stack.x - 7, layout.stack.y, layout.stack.x - 7,
              layout.stack.bottom());
  } else {
    canvas.rule(layout.tree.x - 7, layout.tree.y, layout.tree.x - 7, layout.stack.bottom());
    canvas.rule(layout.stack.x, layout.stack.y - 4, layout.stack.right(), layout.stack.y - 4);
  }
  if (structure_facts(trace.structure).cell_walk)
    draw_walk_panel(canvas, theme, trace, index, layout.tree);
  else
    draw_tree_panel(canvas, theme, trace.tree, tree, layout.tree, &diagram);
  draw_stack_panel(canvas, theme, trace.tree, stack, layout.stack);
  if (theme.figure_only) return;  // the slide's own text says what the caption would

  canvas.rule(layout.caption.x, layout.caption.y - 5, layout.caption.right(),
            layout.caption.y - 5);
  TextStyle style;
  style.size = layout.caption_size;
  style.color = parse_color(theme.text);
  style.wrap_width = layout.caption.w;
  const Group group(canvas, "caption");
  Drawing& pen = canvas.pen();
  pen.save();
  pen.rectangle(layout.caption.x, layout.caption.y - 2, layout.caption.w, layout.caption.h + 4);
  pen.clip();
  canvas.draw_text(caption_markup(caption_text(theme, step.caption)), style, layout.caption.x,
                   layout.caption.y);
  pen.restore();
}

void check_step(const Trace& trace, int step) {
  if (step < 0 || step >= static_cast<int>(trace.steps.size())) {
    throw InputError("", "/steps",
                     "step " + std::to_string(step) + " is out of range: the trace has " +
                         std::to_string(trace.steps.size()) + " steps");
  }
}

void check_theme(const Theme& theme) {
  // A Theme made in code skips load_theme's checks; a bad size would give
  // an empty or enormous surface.
  const auto ok = [](double v) { return std::isfinite(v) && v > 0 && v <= 10000; };
  if (!ok(theme.width) || !ok(theme.height)) {
    throw InputError("", "/width", "the frame size must be greater than 0 and at most 10000");
  }
  if (!(std::isfinite(theme.font_size) && theme.font_size > 0 && theme.font_size <= 200)) {
    throw InputError("", "/font_size", "the font size must be greater than 0 and at most 200");
  }
}

}  // namespace

DisplayList draw_step(const Trace& trace, int step, const Theme& theme,
                      const TextMeasurer& measurer, const MistakeMarks& mistake) {
  check_theme(theme);
  check_step(trace, step);
  DisplayList list(theme.width, theme.height, theme.font, measurer);
  const Canvas canvas(list, theme.width, theme.height);
  const TreeDiagramCache diagram(trace.tree);
  const FrameLayout layout = layout_frame(canvas, theme, trace, diagram);
  draw_frame(canvas, theme, trace, layout, diagram, step, mistake);
  return list;
}

DisplayList draw_trace(const Trace& trace, const Theme& theme, const TextMeasurer& measurer) {
  check_theme(theme);
  DisplayList list(theme.width, theme.height, theme.font, measurer);
  const Canvas canvas(list, theme.width, theme.height);
  // One layout for all frames, so that the panels stay put from page to page
  // (and captions are measured once, not once per frame); the tree diagram
  // too is laid out once, the first time it is drawn.
  const TreeDiagramCache diagram(trace.tree);
  const FrameLayout layout = layout_frame(canvas, theme, trace, diagram);
  const int count = std::max<int>(1, static_cast<int>(trace.steps.size()));
  for (int i = 0; i < count; ++i) {
    if (i > 0) canvas.next_page();
    draw_frame(canvas, theme, trace, layout, diagram, i);
  }
  return list;
}

DisplayList draw_scene_figure(const Scene& scene, const Theme& theme,
                              const TextMeasurer& measurer) {
  check_theme(theme);
  DisplayList list(theme.width, theme.height, theme.font, measurer);
  const Canvas canvas(list, theme.width, theme.height);
  draw_background(canvas, theme);
  const double m = frame_margin(theme);
  Box body{m, m, theme.width - 2 * m, theme.height - 2 * m};
  if (!scene.name.empty()) {
    const Box header{m, m, theme.width - 2 * m,
                     canvas.measure("X", frame_header_style(theme)).h + 4};
    draw_header(canvas, theme, header, escape_markup(scene.name), "",
                theme.language == "cs" ? "tělesa: " + std::to_string(scene.objects.size())
                                       : std::to_string(scene.objects.size()) + " objects");
    body.y = header.bottom() + 8;
    body.h = theme.height - m - body.y;
  }
  SceneMarks marks;
  marks.rays = scene.rays;
  marks.label_rays = true;
  // Centre the scene horizontally in the frame.
  const Box used = scene_panel_extent(canvas, theme, scene, marks, body);
  body.x += std::max(0.0, (body.w - used.w) / 2);
  draw_scene_panel(canvas, theme, scene, marks, body);
  return list;
}

namespace {

// A figure of a scene with its tree: the heading, the scene panel with the
// cells and the diagram beside it (draw_tree_figure, draw_point_query_figure).
DisplayList scene_and_tree_figure(const Scene& scene, const TreeModel& tree,
                                  const std::string& summary, const SceneMarks& marks,
                                  const TreeMarks& tree_marks, const Theme& theme,
                                  const TextMeasurer& measurer, const MistakeMarks& mistake) {
  check_theme(theme);
  DisplayList list(theme.width, theme.height, theme.font, measurer);
  const Canvas canvas(list, theme.width, theme.height);
  draw_background(canvas, theme);
  const double m = frame_margin(theme);
  const Box header{m, m, theme.width - 2 * m, canvas.measure("X", frame_header_style(theme)).h + 4};
  // A grader's figure is titled by the exercise and the student, not by the
  // scene's name.
  const std::string title = mistake_title(mistake, "");
  draw_header(canvas, theme, header,
              !title.empty()
                  ? title
                  : escape_markup(scene.name.empty() ? to_string(tree.structure) : scene.name),
              escape_markup(summary), "",
              mistake.marks_anything()
                  ? draw_mistake_legend(canvas, theme, mistake, header.right(), header.cy()).w
                  : 0);
  canvas.rule(header.x, header.bottom() + 3, header.right(), header.bottom() + 3);

  const Box region{m, header.bottom() + 8, theme.width - 2 * m,
                   theme.height - m - header.bottom() - 8};
  const Box used = scene_panel_extent(canvas, theme, scene, marks,
                                      {region.x, region.y, region.w * 0.64, region.h});
  const Box scene_box{region.x, region.y + (region.h - used.h) / 2, used.w, used.h};
  SceneMarks scene_marks = marks;
  TreeMarks diagram_marks = tree_marks;
  if (!mistake.empty()) scene_marks.mistake = diagram_marks.mistake = &mistake;
  if (!mistake.show_rays) scene_marks.rays.clear();
  draw_scene_panel(canvas, theme, scene, scene_marks, scene_box);
  const Box tree_box{scene_box.right() + 14, region.y, region.right() - scene_box.right() - 14,
                     region.h};
  canvas.rule(tree_box.x - 7, tree_box.y, tree_box.x - 7, tree_box.bottom());
  draw_tree_panel(canvas, theme, tree, diagram_marks, tree_box);
  return list;
}

}  // namespace

DisplayList draw_tree_figure(const Scene& scene, const TreeModel& tree, const Theme& theme,
                             const TextMeasurer& measurer, const MistakeMarks& mistake) {
  const TreeStats stats = compute_stats(tree, static_cast<int>(scene.objects.size()));
  const std::string summary =
      theme.language == "cs"
          ? "uzly: " + std::to_string(stats.nodes) + ", listy: " + std::to_string(stats.leaves) +
                " (prázdné: " + std::to_string(stats.empty_leaves) +
                "), hloubka: " + std::to_string(stats.depth)
          : std::to_string(stats.nodes) + " nodes, " + std::to_string(stats.leaves) + " leaves (" +
                std::to_string(stats.empty_leaves) + " empty), depth " +
                std::to_string(stats.depth);
  SceneMarks marks;
  marks.tree = &tree;
  marks.rays = scene.rays;
  return scene_and_tree_figure(scene, tree, summary, marks, TreeMarks{}, theme, measurer, mistake);
}

DisplayList draw_point_query_figure(const Scene& scene, const TreeModel& tree, Vec2 point,
                                    const TreePointQuery& query, const Theme& theme,
                                    const TextMeasurer& measurer, const MistakeMarks& mistake) {
  const bool cs = theme.language == "cs";
  std::string bodies;
  for (int o : query.objects) {
    if (!bodies.empty()) bodies += ", ";
    bodies += scene.objects[static_cast<std::size_t>(o)].id;
  }
  std::string where = "(";
  where += format_number(point.x, cs);
  where += cs ? "; " : ", ";
  where += format_number(point.y, cs);
  where += ")";
  std::string summary = cs ? "bod " : "point ";
  summary += where;
  summary += ": ";
  if (bodies.empty()) {
    summary += cs ? "v žádném tělese" : "in no body";
  } else {
    summary += cs ? "v " : "in ";
    summary += bodies;
  }
  const std::string entered = std::to_string(query.nodes_entered.size());
  const std::string tests = std::to_string(query.object_tests);
  if (cs) {
    summary += "; navštíveno uzlů: ";
    summary += entered;
    summary += ", testů těles: ";
    summary += tests;
  } else {
    summary += "; ";
    summary += entered;
    summary += " nodes entered, ";
    summary += tests;
    summary += query.object_tests == 1 ? " body test" : " body tests";
  }
  SceneMarks marks;
  marks.tree = &tree;
  marks.entered_nodes = query.nodes_entered;
  marks.query_point = point;
  TreeMarks tree_marks;
  tree_marks.highlighted = query.nodes_entered;
  return scene_and_tree_figure(scene, tree, summary, marks, tree_marks, theme, measurer, mistake);
}

namespace detail {

// Draws the header: bold text on the left, plain text after it, `right` at
// the right end; the left part shrinks when the line is too long.
// `reserved`: the width already taken at the right end (a legend).
void draw_header(const Canvas& canvas, const Theme& theme, const Box& box, const std::string& bold,
                 const std::string& rest, const std::string& right, double reserved) {
  const Group group(canvas, "header");
  TextStyle style = frame_header_style(theme);
  TextStyle right_style = style;
  right_style.size = theme.font_size * 0.95;
  right_style.color = mix(parse_color(theme.text), {1, 1, 1}, 0.3);
  Box r{box.right(), box.y, 0, 0};
  if (!right.empty())
    r = canvas.draw_text(escape_markup(right), right_style, box.right() - reserved, box.cy(), 1,
                         0.5);
  const std::string markup = "<b>" + bold + "</b>" + (rest.empty() ? "" : "     " + rest);
  const double room = box.w - r.w - reserved - 16;
  Box size = canvas.measure(markup, style);
  if (size.w > room && size.w > 0) style.size *= std::max(0.6, room / size.w);
  canvas.draw_text(markup, style, box.x, box.cy(), 0, 0.5);
}

// A grader's figure names the exercise and the student before its own title:
// "KD1 · Jan Novák · Step 4 / 12".
std::string mistake_title(const MistakeMarks& mistake, const std::string& title) {
  std::string out;
  for (const std::string& part :
       {escape_markup(mistake.exercise), escape_markup(mistake.student), title})
    if (!part.empty()) out += (out.empty() ? "" : "  \xC2\xB7  ") + part;
  return out;
}

Box draw_mistake_legend(const Canvas& canvas, const Theme& theme, const MistakeMarks& mistake,
                        double right, double cy) {
  const Group group(canvas, "legend");
  Drawing& pen = canvas.pen();
  TextStyle style;
  style.size = std::max(theme.font_size * 0.9, minimum_text_size(theme.width));
  style.color = parse_color(theme.text);
  const double swatch = style.size * 1.6;
  // Only the colours the figure uses: a figure without the right answer
  // (Reveal::where) names none.
  std::vector<std::pair<bool, std::string>> entries;
  if (mistake.marks_wrong()) entries.emplace_back(true, tr(theme, "your answer", "vaše odpověď"));
  if (mistake.marks_right()) entries.emplace_back(false, tr(theme, "right", "správně"));
  // From the right end leftwards, each text anchored at its right end, so
  // that the legend ends at `right` whatever the glyphs' overhang.
  double x = right;
  double height = 0;
  for (auto it = entries.rbegin(); it != entries.rend(); ++it) {
    const auto& [is_wrong, text] = *it;
    const Box t = canvas.draw_text(text, style, x, cy, 1, 0.5);
    height = std::max(height, t.h);
    const double end = t.x - 5;
    pen.move_to(end - swatch, cy);
    pen.line_to(end, cy);
    canvas.set_color(parse_color(is_wrong ? theme.mistake : theme.right));
    pen.set_line_width(is_wrong ? 3.4 : 2.8);
    pen.set_dash(is_wrong ? std::vector<double>{} : std::vector<double>{5, 3});
    pen.stroke();
    pen.set_dash({});
    x = end - swatch - 14;
  }
  const double left = x + 14;
  return {left, cy - height / 2, right - left, height};
}

std::string objects_tested_text(const Theme& theme, const std::vector<ObjectTest>& tested) {
  const auto cached = static_cast<std::size_t>(
      std::count_if(tested.begin(), tested.end(), [](const ObjectTest& t) { return t.cached; }));
  std::string out =
      tr(theme, "objects tested: ", "testovaná tělesa: ") + std::to_string(tested.size() - cached);
  if (cached > 0)
    out += theme.language == "cs" ? ", z paměti: " + std::to_string(cached)
                                  : ", " + std::to_string(cached) + " cached";
  return out;
}

}  // namespace detail

}  // namespace scenetree::render
