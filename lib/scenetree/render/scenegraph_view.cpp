// Scene-graph figures and evaluation frames. A frame: the header (step,
// action, semantics), the graph diagram on the left with the current node
// highlighted, the scene drawn so far with the state below it in the middle,
// the transform stack as a column of matrices with their product on the
// right, the caption across the bottom (with theme.figure_only the panels
// alone). The layout depends on the graph and the trace only, so the panels
// stay put from page to page of a PDF. The task sheets of the scene-graph
// exercises reuse the diagram and the scene (render_scenegraph_sheet, at the
// end).
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <variant>

#include <scenetree/core/error.hpp>
#include <scenetree/io/scenegraph_io.hpp>
#include <scenetree/render/canvas.hpp>
#include <scenetree/render/panels.hpp>
#include <scenetree/render/scenegraph.hpp>
#include <scenetree/render/sheet.hpp>
#include <scenetree/render/sheet_page.hpp>

namespace scenetree::render {

namespace {

using namespace detail;

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

// ---------------------------------------------------------------------------
// Colours and numbers

struct NamedColour {
  const char* name;
  const char* hex;
};

// The values of the CSS colours of the same names (colour_names()).
constexpr NamedColour kNamedColours[] = {
    {"black", "#000000"},     {"white", "#ffffff"},   {"grey", "#808080"},   {"gray", "#808080"},
    {"red", "#ff0000"},       {"green", "#008000"},   {"blue", "#0000ff"},   {"yellow", "#ffff00"},
    {"orange", "#ffa500"},    {"brown", "#a52a2a"},   {"purple", "#800080"}, {"pink", "#ffc0cb"},
    {"cyan", "#00ffff"},      {"magenta", "#ff00ff"}, {"olive", "#808000"},  {"navy", "#000080"},
    {"teal", "#008080"},      {"maroon", "#800000"},  {"lime", "#00ff00"},   {"silver", "#c0c0c0"},
    {"gold", "#ffd700"},      {"beige", "#f5f5dc"},   {"tan", "#d2b48c"},    {"sienna", "#a0522d"},
    {"chocolate", "#d2691e"}, {"wheat", "#f5deb3"},
};

bool is_hex_digit(char c) {
  return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

Rgb colour_rgb(const std::optional<std::string>& colour, const std::string& fallback) {
  return parse_color(colour ? colour_hex(*colour, fallback) : fallback);
}

// "2", "-0.5", "0.98": at most two decimals, no trailing zeros, no "-0".
std::string short_number(double value, bool czech) {
  return captions::short_number(value, czech);
}

const std::string& caption_of(const Theme& theme, const EvaluationCaption& caption) {
  if (theme.language == "cs") return caption.cs.empty() ? caption.en : caption.cs;
  return caption.en.empty() ? caption.cs : caption.en;
}

TextStyle text_style(const Theme& theme, double size, bool bold = false) {
  TextStyle style;
  style.size = size;
  style.bold = bold;
  style.color = parse_color(theme.text);
  return style;
}

// ---------------------------------------------------------------------------
// Node kinds: each with its own outline and colour, as the legend shows them

struct KindLook {
  Rgb fill;
  Rgb line;
};

KindLook look_of(GraphNodeType type) {
  switch (type) {
    case GraphNodeType::group:
      return {parse_color("#eeeeee"), parse_color("#666666")};
    case GraphNodeType::separator:
      return {parse_color("#d9d9d9"), parse_color("#333333")};
    case GraphNodeType::transform:
      return {parse_color("#d4eaf7"), parse_color("#0072b2")};
    case GraphNodeType::property:
      return {parse_color("#fbe6c0"), parse_color("#b57800")};
    case GraphNodeType::shape:
      return {parse_color("#c9eee1"), parse_color("#00785a")};
    case GraphNodeType::light:
      return {parse_color("#fbf5b0"), parse_color("#9a8c00")};
    case GraphNodeType::camera:
      return {parse_color("#f5d9ea"), parse_color("#a8447f")};
    case GraphNodeType::use:
      return {parse_color("#ffffff"), parse_color("#d55e00")};
  }
  return {};
}

const char* kind_name(const Theme& theme, GraphNodeType type) {
  switch (type) {
    case GraphNodeType::group:
      return tr(theme, "group", "skupina");
    case GraphNodeType::separator:
      return tr(theme, "separator", "separátor");
    case GraphNodeType::transform:
      return tr(theme, "transform", "transformace");
    case GraphNodeType::property:
      return tr(theme, "property", "vlastnost");
    case GraphNodeType::shape:
      return tr(theme, "shape", "geometrie");
    case GraphNodeType::light:
      return tr(theme, "light", "světlo");
    case GraphNodeType::camera:
      return tr(theme, "camera", "kamera");
    case GraphNodeType::use:
      return tr(theme, "pointer (use)", "ukazatel (use)");
  }
  return "";
}

// The outline of a node of this kind in `b`.
void kind_path(Drawing& pen, GraphNodeType type, const Box& b) {
  const double r = std::min(b.w, b.h) / 2;
  switch (type) {
    case GraphNodeType::group:
    case GraphNodeType::separator:
    case GraphNodeType::use: {
      const double k = std::min(r, b.h * 0.3);
      pen.new_sub_path();
      pen.arc(b.right() - k, b.y + k, k, -std::numbers::pi / 2, 0);
      pen.arc(b.right() - k, b.bottom() - k, k, 0, std::numbers::pi / 2);
      pen.arc(b.x + k, b.bottom() - k, k, std::numbers::pi / 2, std::numbers::pi);
      pen.arc(b.x + k, b.y + k, k, std::numbers::pi, 1.5 * std::numbers::pi);
      pen.close_path();
      break;
    }
    case GraphNodeType::transform:
      pen.rectangle(b.x, b.y, b.w, b.h);
      break;
    case GraphNodeType::property: {  // a hexagon
      const double k = std::min(b.h * 0.4, b.w * 0.25);
      pen.move_to(b.x + k, b.y);
      pen.line_to(b.right() - k, b.y);
      pen.line_to(b.right(), b.cy());
      pen.line_to(b.right() - k, b.bottom());
      pen.line_to(b.x + k, b.bottom());
      pen.line_to(b.x, b.cy());
      pen.close_path();
      break;
    }
    case GraphNodeType::shape: {  // an ellipse: the leaves with geometry
      pen.save();
      pen.translate(b.cx(), b.cy());
      pen.scale(b.w / 2, b.h / 2);
      pen.new_sub_path();
      pen.arc(0, 0, 1, 0, 2 * std::numbers::pi);
      pen.close_path();
      pen.restore();
      break;
    }
    case GraphNodeType::light: {  // a diamond
      pen.move_to(b.cx(), b.y);
      pen.line_to(b.right(), b.cy());
      pen.line_to(b.cx(), b.bottom());
      pen.line_to(b.x, b.cy());
      pen.close_path();
      break;
    }
    case GraphNodeType::camera: {  // a trapezoid, wide side down like a view cone
      const double k = std::min(b.h * 0.35, b.w * 0.2);
      pen.move_to(b.x + k, b.y);
      pen.line_to(b.right() - k, b.y);
      pen.line_to(b.right(), b.bottom());
      pen.line_to(b.x, b.bottom());
      pen.close_path();
      break;
    }
  }
}

// The label of a node in the diagram: its id, or a word for its kind.
std::string diagram_label(const SceneGraph& graph, int index, std::size_t max_chars = 14) {
  const GraphNode& n = graph.node(index);
  std::string label = n.id;
  if (label.empty()) {
    switch (n.type) {
      case GraphNodeType::group:
        label = "G";
        break;
      case GraphNodeType::separator:
        label = "Sep";
        break;
      case GraphNodeType::transform:
        label = "T";
        break;
      case GraphNodeType::property:
        label = "P";
        break;
      case GraphNodeType::shape:
        label = std::visit(
            Overloaded{[](const Rect&) { return "rect"; }, [](const Circle&) { return "circle"; },
                       [](const Polygon&) { return "polygon"; },
                       [](const Segment&) { return "segment"; }},
            n.shape);
        break;
      case GraphNodeType::light:
        label = "L";
        break;
      case GraphNodeType::camera:
        label = "cam";
        break;
      case GraphNodeType::use:
        label = "use";
        break;
    }
  }
  if (label.size() > max_chars) {  // long ids would widen the whole diagram
    std::size_t cut = max_chars > 3 ? max_chars - 2 : 1;
    while (cut > 0 && (static_cast<unsigned char>(label[cut]) & 0xC0) == 0x80) --cut;
    label = label.substr(0, cut) + "…";
  }
  return valid_utf8(label);
}

// ---------------------------------------------------------------------------
// The diagram: a tidy tree, every parent centred over its subtree

struct DiagramLayout {
  std::vector<Box> boxes;      ///< per node, on the page
  double font = 10;            ///< label size
  Box legend;                  ///< where the legend goes (h = 0: none)
  bool fits = true;            ///< false: too many nodes to label legibly
  std::size_t max_chars = 14;  ///< labels cut to this length (a crowded diagram)
};

struct DiagramMarks {
  int current = -1;
  int through = -1;             ///< the pointer the current node is reached by
  std::vector<int> stack;       ///< nodes entered and not left
  std::vector<char> done;       ///< per node: left earlier (faded)
  std::vector<char> drawn_now;  ///< per node: a shape that drew in this step
  const MistakeMarks* mistake = nullptr;  ///< a grader's figure: wrong nodes ringed
};

double legend_height(const Theme& theme) {
  return theme.font_size * 1.5;
}

// The node kinds present in the graph, in the legend's order.
std::vector<GraphNodeType> legend_kinds(const SceneGraph& graph) {
  std::vector<GraphNodeType> kinds;
  for (GraphNodeType t : {GraphNodeType::group, GraphNodeType::separator, GraphNodeType::transform,
                          GraphNodeType::property, GraphNodeType::shape, GraphNodeType::light,
                          GraphNodeType::camera, GraphNodeType::use}) {
    bool present = false;
    for (const GraphNode& n : graph.nodes()) present = present || n.type == t;
    if (present) kinds.push_back(t);
  }
  return kinds;
}

TextStyle legend_style(const Theme& theme) {
  return text_style(theme, legible_size(theme, 0.72));
}

// An entry of the legend: its icon, its name and the space after it.
double legend_entry_width(const Canvas& canvas, const Theme& theme, GraphNodeType type) {
  const TextStyle style = legend_style(theme);
  const double icon_w = style.size * 1.3 * 1.6;
  return icon_w + 4 + canvas.measure(escape_markup(kind_name(theme, type)), style).w + 12;
}

// The rows the legend wraps into at `width`; two at least, so that the
// diagram above it does not move with the graph's kinds.
int legend_rows(const Canvas& canvas, const Theme& theme, const SceneGraph& graph, double width) {
  int rows = 1;
  double x = 0;
  for (GraphNodeType t : legend_kinds(graph)) {
    const double w = legend_entry_width(canvas, theme, t);
    if (x + w > width && x > 0) {
      ++rows;
      x = 0;
    }
    x += w;
  }
  return std::max(2, rows);
}

// How far a small graph may grow beyond its base size in a frame.
constexpr double kFrameDiagramScale = 1.6;

// `max_scale` > 1 lets a small graph grow to fill a page of its own.
DiagramLayout layout_diagram(const Canvas& canvas, const Theme& theme, const SceneGraph& graph,
                             const Box& area, bool with_legend, double max_scale = 1) {
  DiagramLayout out;
  const int count = graph.size();
  out.boxes.resize(static_cast<std::size_t>(count));
  if (count == 0) return out;
  Box box = area;
  if (with_legend) {
    const double lh = legend_height(theme) * legend_rows(canvas, theme, graph, box.w);
    out.legend = {box.x, box.bottom() - lh, box.w, lh};
    box.h = std::max(10.0, box.h - lh - 4);
  }

  // Measured at the base size; scaled down as a whole when too big. A
  // crowded diagram cuts its labels shorter before it shrinks them.
  const double base = theme.font_size * 0.85;
  TextStyle style = text_style(theme, base);
  const double node_h = base * 1.9;
  const double gap = base * 0.7;
  // Depth apart; with leaves in two rows the levels are further apart, so
  // that the edges to the lower leaves run steeply between the upper ones.
  const double flat_row = node_h * 2.1;
  const double rows_row = node_h * 2.3;
  const double lower = node_h * 1.25;
  // A huge graph is drawn as dots: measuring a million labels takes long.
  const bool labelled = count <= 600;
  // The graph's tree (its edges to children; a pointer is a node of its own).
  TreeModel tree;
  tree.nodes.resize(static_cast<std::size_t>(count));
  int levels = 1;
  for (int i = 0; i < count; ++i) {
    tree.nodes[static_cast<std::size_t>(i)].children = graph.node(i).children;
    levels = std::max(levels, graph.depth(i) + 1);
  }
  std::vector<double> width(static_cast<std::size_t>(count));
  TreeLayout placed;
  double scale = 1, total_w = 1, total_h = 1;
  std::vector<double> level_y(static_cast<std::size_t>(levels), 0);
  const double legible = minimum_text_size(theme.width);
  for (const std::size_t max_chars : {std::size_t{14}, std::size_t{9}, std::size_t{6}}) {
    out.max_chars = max_chars;
    for (int i = 0; i < count; ++i) {
      const double text_w =
          labelled ? canvas.measure(escape_markup(diagram_label(graph, i, max_chars)), style).w
                   : base;
      const GraphNodeType type = graph.node(i).type;
      const double pad = type == GraphNodeType::light || type == GraphNodeType::shape ? 1.4 : 1.0;
      width[static_cast<std::size_t>(i)] = std::max(node_h * 1.2, text_w * pad + base * 1.2);
    }
    // Flat first; a diagram whose labels would fall below the legible size
    // tries its leaves in two rows (the tree diagram's rule).
    // Then the nodes closer together, then the leaves in two rows.
    for (const auto& [rows, node_gap] :
         {std::pair{false, gap}, std::pair{false, gap * 0.5}, std::pair{true, gap * 0.5}}) {
      TreeLayout layout = layout_tree(tree, width, node_gap, rows);
      const double r = rows ? rows_row : flat_row;
      std::vector<char> lowered(static_cast<std::size_t>(levels), 0);
      for (int i = 0; i < count; ++i)
        if (layout.lower_row[static_cast<std::size_t>(i)])
          lowered[static_cast<std::size_t>(graph.depth(i))] = 1;
      std::vector<double> y(static_cast<std::size_t>(levels), 0);
      for (int d = 1; d < levels; ++d)
        y[static_cast<std::size_t>(d)] = y[static_cast<std::size_t>(d - 1)] + r +
                                         (lowered[static_cast<std::size_t>(d - 1)] ? lower : 0);
      double lo = 0, hi = 0;
      for (int i = 0; i < count; ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        lo = i == 0 ? layout.x[k] - width[k] / 2 : std::min(lo, layout.x[k] - width[k] / 2);
        hi = i == 0 ? layout.x[k] + width[k] / 2 : std::max(hi, layout.x[k] + width[k] / 2);
      }
      const double w = std::max(1.0, hi - lo);
      // Room below the last row for the pointers' arcs.
      const double h = y.back() + (lowered.back() ? lower : 0) + node_h + node_h * 0.9;
      const double sc = std::min({max_scale, box.w / w, box.h / h});
      if (placed.x.size() == static_cast<std::size_t>(count) && sc <= scale * 1.02) continue;
      for (double& x : layout.x) x -= lo;
      placed = std::move(layout);
      scale = sc;
      total_w = w;
      total_h = h;
      level_y = std::move(y);
      if (base * scale >= legible || !labelled) break;
    }
    if (base * scale >= legible || !labelled) break;
  }
  out.fits = base * scale >= 5;
  out.font = base * scale;
  const double x0 = box.x + (box.w - total_w * scale) / 2;
  const double y0 = box.y + std::max(0.0, (box.h - total_h * scale) / 2) * 0.3;
  for (int i = 0; i < count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double w = width[k] * scale;
    const double h = node_h * scale;
    const double y =
        level_y[static_cast<std::size_t>(graph.depth(i))] + (placed.lower_row[k] ? lower : 0.0);
    out.boxes[k] = {x0 + placed.x[k] * scale - w / 2, y0 + y * scale, w, h};
  }
  return out;
}

void arrow_head(Drawing& pen, double x, double y, double dx, double dy, double size) {
  const double len = std::hypot(dx, dy);
  if (len <= 0) return;
  dx /= len;
  dy /= len;
  pen.move_to(x, y);
  pen.line_to(x - dx * size - dy * size * 0.5, y - dy * size + dx * size * 0.5);
  pen.line_to(x - dx * size + dy * size * 0.5, y - dy * size - dx * size * 0.5);
  pen.close_path();
  pen.fill();
}

void draw_legend(const Canvas& canvas, const Theme& theme, const SceneGraph& graph,
                 const Box& box) {
  const Group group(canvas, "legend");
  if (box.h <= 0) return;
  Drawing& pen = canvas.pen();
  const TextStyle style = legend_style(theme);
  const double icon_h = style.size * 1.3;
  const double icon_w = icon_h * 1.6;
  const double row_h = legend_height(theme);
  double x = box.x;
  double y = box.y + (row_h - icon_h) / 2;
  for (GraphNodeType t : legend_kinds(graph)) {
    const std::string name = kind_name(theme, t);
    const double w = legend_entry_width(canvas, theme, t);
    if (x + w > box.right() && x > box.x) {
      x = box.x;
      y += row_h;
    }
    const Box icon{x, y, icon_w, icon_h};
    const KindLook look = look_of(t);
    kind_path(pen, t, icon);
    canvas.set_color(look.fill);
    pen.fill_preserve();
    canvas.set_color(look.line);
    pen.set_line_width(1);
    if (t == GraphNodeType::use) {
      const double dash[] = {3, 2};
      pen.set_dash(dash);
    }
    pen.stroke();
    pen.set_dash({});
    canvas.draw_text(escape_markup(name), style, x + icon_w + 4, y + icon_h / 2, 0, 0.5);
    x += w;
  }
}

void draw_diagram(const Canvas& canvas, const Theme& theme, const SceneGraph& graph,
                  const DiagramLayout& layout, const DiagramMarks& marks) {
  const Group group(canvas, "graph");
  Drawing& pen = canvas.pen();
  const int count = graph.size();
  if (count == 0) return;
  const double line_w = std::max(0.5, layout.font / 9);
  auto box = [&](int i) { return layout.boxes[static_cast<std::size_t>(i)]; };
  auto faded = [&](int i) {
    return i < static_cast<int>(marks.done.size()) && marks.done[static_cast<std::size_t>(i)];
  };
  auto on_stack = [&](int i) {
    return std::find(marks.stack.begin(), marks.stack.end(), i) != marks.stack.end();
  };

  // Tree edges: solid, the edge into a node on the stack in the stack's colour.
  for (int i = 0; i < count; ++i) {
    const Box p = box(i);
    for (int c : graph.node(i).children) {
      const Box b = box(c);
      const bool active = on_stack(i) && on_stack(c);
      canvas.set_color(active ? parse_color(theme.stack_marker) : parse_color("#8a8a8a"));
      pen.set_line_width(active ? line_w * 2.2 : line_w);
      pen.move_to(p.cx(), p.bottom());
      pen.line_to(b.cx(), b.y);
      pen.stroke();
    }
  }

  // Pointers: dashed arrows from the use to its target, arching below both.
  for (int i = 0; i < count; ++i) {
    const GraphNode& n = graph.node(i);
    if (n.type != GraphNodeType::use || n.target < 0 || n.target >= count) continue;
    const Box u = box(i);
    const Box t = box(n.target);
    const double drop = std::max(u.h, t.h) * 0.9 + std::abs(u.cx() - t.cx()) * 0.08;
    const double low = std::max(u.bottom(), t.bottom()) + drop;
    const bool active = marks.through == i;
    const Rgb colour = look_of(GraphNodeType::use).line;
    canvas.set_color(colour, faded(i) && !active ? 0.45 : 1);
    pen.set_line_width(active ? line_w * 2.4 : line_w * 1.3);
    const double dash[] = {line_w * 5, line_w * 3};
    pen.set_dash(dash);
    const double ex = t.cx() + (u.cx() < t.cx() ? -t.w * 0.2 : t.w * 0.2);
    pen.move_to(u.cx(), u.bottom());
    pen.curve_to(u.cx(), low, ex, low, ex, t.bottom() + line_w);
    pen.stroke();
    pen.set_dash({});
    arrow_head(pen, ex, t.bottom(), 0, -1, std::max(4.0, layout.font * 0.7));
  }

  // The nodes.
  TextStyle style = text_style(theme, layout.font);
  for (int i = 0; i < count; ++i) {
    const GraphNode& n = graph.node(i);
    const Box b = box(i);
    const KindLook look = look_of(n.type);
    const bool current = marks.current == i;
    const bool stacked = on_stack(i);
    const bool fade = faded(i) && !current && !stacked;
    if (current) {  // a halo in the theme's "current" colour
      const double grow = layout.font * 0.45;
      kind_path(pen, n.type, {b.x - grow, b.y - grow, b.w + 2 * grow, b.h + 2 * grow});
      canvas.set_color(parse_color(theme.cell_current));
      pen.fill();
    }
    kind_path(pen, n.type, b);
    canvas.set_color(fade ? mix(look.fill, {1, 1, 1}, 0.55) : look.fill);
    pen.fill_preserve();
    canvas.set_color(stacked ? parse_color(theme.stack_marker) : look.line, fade ? 0.5 : 1);
    pen.set_line_width(stacked || current ? line_w * 2.2 : line_w * 1.1);
    if (n.type == GraphNodeType::use) {
      const double dash[] = {line_w * 3.5, line_w * 2};
      pen.set_dash(dash);
    }
    pen.stroke();
    pen.set_dash({});
    if (n.type == GraphNodeType::separator) {  // a second outline inside
      const double k = std::max(1.5, layout.font * 0.22);
      kind_path(pen, n.type, {b.x + k, b.y + k, b.w - 2 * k, b.h - 2 * k});
      canvas.set_color(look.line, fade ? 0.5 : 1);
      pen.set_line_width(line_w * 0.8);
      pen.stroke();
    }
    if (layout.fits && graph.size() <= 600) {
      TextStyle s = style;
      s.bold = current;
      s.alpha = fade ? 0.55 : 1;
      canvas.draw_text(escape_markup(diagram_label(graph, i, layout.max_chars)), s, b.cx(), b.cy(),
                       0.5, 0.5);
    }
  }
  // A grader's figure: the right nodes ringed dashed, the student's wrong
  // ones solid.
  if (marks.mistake) {
    for (const bool is_wrong : {false, true}) {
      for (int i : is_wrong ? marks.mistake->wrong_nodes : marks.mistake->right_nodes) {
        if (i < 0 || i >= count) continue;
        const double grow = layout.font * 0.5;
        const Box b = box(i);
        kind_path(pen, graph.node(i).type,
                  {b.x - grow, b.y - grow, b.w + 2 * grow, b.h + 2 * grow});
        canvas.set_color(parse_color(is_wrong ? theme.mistake : theme.right));
        const double dash[] = {line_w * 5, line_w * 3};
        if (!is_wrong) pen.set_dash(dash);
        pen.set_line_width(std::max(1.6, line_w * 3));
        pen.stroke();
        pen.set_dash({});
      }
    }
  }
  draw_legend(canvas, theme, graph, layout.legend);
}

// ---------------------------------------------------------------------------
// The scene through the camera

// The inverse of an affine map (identity when it is singular).
Affine2 inverse(const Affine2& m) {
  const double det = m.a * m.d - m.b * m.c;
  if (!std::isfinite(det) || std::abs(det) < 1e-300) return {};
  const double a = m.d / det, b = -m.b / det, c = -m.c / det, d = m.a / det;
  return {a, b, c, d, -(a * m.e + c * m.f), -(b * m.e + d * m.f)};
}

// What the scene panel shows: the camera's view (in the camera's frame) or,
// without a camera, the bounds of everything drawn, with a margin.
struct SceneWindow {
  Rect view;
  Affine2 view_from_world;
  std::optional<Vec2> viewport;
  bool camera = false;
};

bool finite_rect(const Rect& r) {
  return std::isfinite(r.min.x) && std::isfinite(r.min.y) && std::isfinite(r.max.x) &&
         std::isfinite(r.max.y);
}

SceneWindow scene_window(const SceneGraph& graph, const Evaluation& evaluation) {
  SceneWindow w;
  if (const CameraInstance* cam = evaluation.camera()) {
    const GraphCamera& c = graph.node(cam->node).camera;
    w.view = c.view;
    w.view_from_world = inverse(cam->matrix);
    w.viewport = c.viewport;
    w.camera = true;
    if (finite_rect(w.view) && w.view.width() > 0 && w.view.height() > 0) return w;
  }
  w = SceneWindow{};
  bool any = false;
  Rect all{{0, 0}, {1, 1}};
  auto add = [&](Vec2 p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
    if (!any) {
      all = {p, p};
      any = true;
    }
    all.min.x = std::min(all.min.x, p.x);
    all.min.y = std::min(all.min.y, p.y);
    all.max.x = std::max(all.max.x, p.x);
    all.max.y = std::max(all.max.y, p.y);
  };
  for (const Drawable& d : evaluation.drawables) {
    const Rect b = bounds(graph.node(d.node).shape);
    for (Vec2 p : {b.min, b.max, Vec2{b.min.x, b.max.y}, Vec2{b.max.x, b.min.y}})
      add(d.matrix.apply(p));
  }
  for (const LightInstance& l : evaluation.lights) {
    const GraphLight& light = graph.node(l.node).light;
    if (light.position) add(l.matrix.apply(*light.position));
  }
  const double size = std::max(all.width(), all.height());
  const double pad = std::max(size * 0.08, 0.5);
  w.view = {{all.min.x - pad, all.min.y - pad}, {all.max.x + pad, all.max.y + pad}};
  return w;
}

// The page box of the view inside `box`: the viewport's aspect, else the view's.
Box scene_box(const SceneWindow& w, const Box& box) {
  const double aspect = w.viewport && w.viewport->y > 0
                            ? w.viewport->x / w.viewport->y
                            : w.view.width() / std::max(1e-12, w.view.height());
  double bw = box.w, bh = box.w / aspect;
  if (bh > box.h) {
    bh = box.h;
    bw = box.h * aspect;
  }
  return {box.x + (box.w - bw) / 2, box.y + (box.h - bh) / 2, bw, bh};
}

// Page from the camera's frame: the view stretched onto the box (a viewport
// transformation), y up.
Affine2 page_from_view(const Rect& view, const Box& b) {
  const double sx = b.w / view.width();
  const double sy = b.h / view.height();
  return {sx, 0, 0, -sy, b.x - view.min.x * sx, b.bottom() + view.min.y * sy};
}

void set_matrix(Drawing& pen, const Affine2& m) {
  pen.transform({m.a, m.b, m.c, m.d, m.e, m.f});
}

bool invertible(const Affine2& m) {
  const double det = m.a * m.d - m.b * m.c;
  return std::isfinite(det) && std::abs(det) > 1e-12 && std::isfinite(m.e) && std::isfinite(m.f);
}

void local_shape_path(Drawing& pen, const Shape& shape) {
  std::visit(Overloaded{
                 [&](const Rect& r) { pen.rectangle(r.min.x, r.min.y, r.width(), r.height()); },
                 [&](const Circle& c) {
                   pen.new_sub_path();
                   pen.arc(c.center.x, c.center.y, std::max(0.0, c.radius), 0,
                           2 * std::numbers::pi);
                   pen.close_path();
                 },
                 [&](const Polygon& p) {
                   for (std::size_t i = 0; i < p.points.size(); ++i) {
                     if (i == 0)
                       pen.move_to(p.points[i].x, p.points[i].y);
                     else
                       pen.line_to(p.points[i].x, p.points[i].y);
                   }
                   if (!p.points.empty()) pen.close_path();
                 },
                 [&](const Segment& s) {
                   pen.move_to(s.a.x, s.a.y);
                   pen.line_to(s.b.x, s.b.y);
                 },
             },
             shape);
}

struct SceneMarksSG {
  int drawn = -1;    ///< drawables shown: the first `drawn` (-1: all)
  int current = -1;  ///< a drawable made in this step: emphasised
  std::vector<int>
      lights;  ///< lights to show (indices into Evaluation::lights); all when `all_lights`
  bool all_lights = true;
  /// The world's coordinates as a light grid with tick labels (the task
  /// page, so that positions and sizes can be read off).
  bool grid = false;
};

// The world's coordinate lines through an upright window (a camera neither
// turned nor mirrored); none through a turned one, whose lines would slant.
struct WorldGrid {
  double step = 1;
  std::vector<double> xs;  ///< world x of the vertical lines
  std::vector<double> ys;  ///< world y of the horizontal lines
};

std::vector<double> grid_values(double lo, double hi, double step) {
  std::vector<double> out;
  const double first = std::ceil(lo / step - 1e-9);
  for (int k = 0; k < 200; ++k) {
    const double v = (first + k) * step;
    if (v > hi + step * 1e-9) break;
    out.push_back(v);
  }
  return out;
}

std::optional<WorldGrid> world_grid(const SceneWindow& w) {
  const Affine2& m = w.view_from_world;
  if (std::abs(m.b) > 1e-12 || std::abs(m.c) > 1e-12 || !(m.a > 0) || !(m.d > 0))
    return std::nullopt;
  const Affine2 back = inverse(m);
  const Vec2 lo = back.apply(w.view.min);
  const Vec2 hi = back.apply(w.view.max);
  const double range = std::max(hi.x - lo.x, hi.y - lo.y);
  if (!(range > 0) || !std::isfinite(range) || !std::isfinite(lo.x) || !std::isfinite(lo.y))
    return std::nullopt;
  WorldGrid g;
  g.step = nice_step(range, 12);  // about a unit for a piece of furniture
  g.xs = grid_values(lo.x, hi.x, g.step);
  g.ys = grid_values(lo.y, hi.y, g.step);
  return g;
}

TextStyle tick_style(const Theme& theme) {
  TextStyle style = text_style(theme, legible_size(theme, 0.72));
  style.color = mix(parse_color(theme.text), {1, 1, 1}, 0.35);
  return style;
}

void draw_light(const Canvas& canvas, const Theme& theme, const SceneGraph& graph,
                const LightInstance& light, const Affine2& page, const Box& box, int slot) {
  Drawing& pen = canvas.pen();
  const GraphLight& l = graph.node(light.node).light;
  const Rgb sun = parse_color("#e6b800");
  const double r = std::max(3.0, theme.font_size * 0.35);
  TextStyle style = text_style(theme, legible_size(theme, 0.7));
  style.halo = true;
  const std::string name = escape_markup(diagram_label(graph, light.node));
  if (l.position) {
    const Vec2 p = page.apply(light.matrix.apply(*l.position));
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
    canvas.set_color(sun);
    pen.set_line_width(1.2);
    for (int k = 0; k < 8; ++k) {
      const double a = k * std::numbers::pi / 4;
      pen.move_to(p.x + std::cos(a) * r * 1.4, p.y + std::sin(a) * r * 1.4);
      pen.line_to(p.x + std::cos(a) * r * 2.1, p.y + std::sin(a) * r * 2.1);
    }
    pen.stroke();
    pen.arc(p.x, p.y, r, 0, 2 * std::numbers::pi);
    pen.fill_preserve();
    canvas.set_color(parse_color("#8a6d00"));
    pen.set_line_width(0.8);
    pen.stroke();
    canvas.draw_text(name, style, p.x + r * 2.3, p.y, 0, 0.5);
    return;
  }
  if (!l.direction) return;
  // A light from a direction: parallel arrows at the panel's top edge.
  const Vec2 world = {light.matrix.a * l.direction->x + light.matrix.c * l.direction->y,
                      light.matrix.b * l.direction->x + light.matrix.d * l.direction->y};
  Vec2 d = {page.a * world.x + page.c * world.y, page.b * world.x + page.d * world.y};
  const double len = std::hypot(d.x, d.y);
  if (!(len > 0) || !std::isfinite(len)) return;
  d = d * (1 / len);
  const double arrow = theme.font_size * 1.8;
  const double x = box.x + theme.font_size * 1.2 + slot * theme.font_size * 5;
  const double y = box.y + theme.font_size * 1.2;
  canvas.set_color(sun);
  pen.set_line_width(1.6);
  for (int k = 0; k < 3; ++k) {
    const double ox = x + k * r * 1.6 - d.y * 0;
    const double oy = y;
    pen.move_to(ox, oy);
    pen.line_to(ox + d.x * arrow, oy + d.y * arrow);
    pen.stroke();
    arrow_head(pen, ox + d.x * arrow, oy + d.y * arrow, d.x, d.y, r * 1.3);
  }
  canvas.draw_text(name, style, x + r * 4 + std::max(0.0, d.x * arrow) + 2, y, 0, 0.5);
}

void draw_scene(const Canvas& canvas, const Theme& theme, const SceneGraph& graph,
                const Evaluation& evaluation, const SceneWindow& window, const Box& area,
                const SceneMarksSG& marks) {
  const Group group(canvas, "scene");
  Drawing& pen = canvas.pen();
  const bool cs = theme.language == "cs";
  const std::optional<WorldGrid> grid = marks.grid ? world_grid(window) : std::nullopt;
  const TextStyle ticks = tick_style(theme);
  double tick_h = 0;
  Box room = area;
  if (grid) {  // room on the left and below for the tick labels
    double widest = 0;
    for (double y : grid->ys)
      widest = std::max(widest, canvas.measure(short_number(y, cs), ticks).w);
    tick_h = canvas.measure("0", ticks).h;
    room = {area.x + widest + 6, area.y, std::max(1.0, area.w - widest - 6),
            std::max(1.0, area.h - tick_h - 4)};
  }
  const Box b = scene_box(window, room);
  const Affine2 page = page_from_view(window.view, b) * window.view_from_world;
  canvas.fill_box(b, parse_color("#fbfbfb"));
  pen.save();
  pen.rectangle(b.x, b.y, b.w, b.h);
  pen.clip();
  if (grid) {
    canvas.set_color(parse_color("#e3e3e3"));
    pen.set_line_width(0.7);
    for (double x : grid->xs) {
      const double px = page.apply({x, 0}).x;
      pen.move_to(px, b.y);
      pen.line_to(px, b.bottom());
    }
    for (double y : grid->ys) {
      const double py = page.apply({0, y}).y;
      pen.move_to(b.x, py);
      pen.line_to(b.right(), py);
    }
    pen.stroke();
  }

  const int count = static_cast<int>(evaluation.drawables.size());
  const int shown = marks.drawn < 0 ? count : std::min(marks.drawn, count);
  const double line_w = std::max(0.8, theme.font_size * 0.09);
  const std::string default_fill = theme.object_fill;
  for (int i = 0; i < shown; ++i) {
    const Drawable& d = evaluation.drawables[static_cast<std::size_t>(i)];
    const GraphNode& node = graph.node(d.node);
    const Affine2 m = page * d.matrix;
    if (!invertible(m)) continue;  // a shape scaled flat draws nothing (and the backend would fail)
    const bool segment = std::holds_alternative<Segment>(node.shape);
    const Rgb fill = colour_rgb(d.appearance.fill, default_fill);
    const Rgb stroke = d.appearance.stroke ? colour_rgb(d.appearance.stroke, theme.object_line)
                                           : mix(fill, {0, 0, 0}, 0.45);
    pen.save();
    set_matrix(pen, m);
    local_shape_path(pen, node.shape);
    pen.restore();
    if (!segment) {
      canvas.set_color(fill, 0.9);
      pen.fill_preserve();
      if (d.appearance.texture) {
        // The texture as grain in the shape's own frame: it turns with the shape.
        pen.save();  // the clip
        pen.clip();
        pen.save();  // the shape's frame, for the path only
        set_matrix(pen, m);
        const Rect r = bounds(node.shape);
        const double step = std::max(r.height(), 1e-9) / 7;
        for (int k = 0; k < 7; ++k) {  // counted: y += step may not move a huge y
          const double y = r.min.y + step * (k + 0.5);
          pen.move_to(r.min.x, y);
          pen.curve_to(r.min.x + r.width() / 3, y + step * 0.35, r.min.x + r.width() * 2 / 3,
                       y - step * 0.35, r.max.x, y);
        }
        pen.restore();
        canvas.set_color(mix(fill, {0, 0, 0}, 0.35), 0.7);
        pen.set_line_width(line_w * 0.7);
        pen.stroke();
        pen.restore();
        pen.save();
        set_matrix(pen, m);
        local_shape_path(pen, node.shape);
        pen.restore();
      }
    }
    const bool current = marks.current == i;
    if (current) {
      canvas.set_color(parse_color(theme.cell_current));
      pen.set_line_width(line_w * 4.5);
      pen.stroke_preserve();
    }
    canvas.set_color(stroke);
    pen.set_line_width(segment ? line_w * 2 : line_w);
    pen.stroke();
  }

  // Labels after all shapes, so that no shape covers one.
  TextStyle style = text_style(theme, legible_size(theme, 0.72));
  style.halo = true;
  for (int i = 0; i < shown; ++i) {
    const Drawable& d = evaluation.drawables[static_cast<std::size_t>(i)];
    const GraphNode& node = graph.node(d.node);
    const Affine2 m = page * d.matrix;
    const Rect local = bounds(node.shape);
    const Vec2 p = m.apply(local.center());
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    std::string text = node.text.empty() ? diagram_label(graph, d.node) : valid_utf8(node.text);
    if (text.size() > 64) {  // a label, not a paragraph: and the cutting below stays quick
      std::size_t end = 64;
      while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
      text = text.substr(0, end) + "…";
    }
    TextStyle s = style;
    s.bold = marks.current == i;
    // The label across the shape if it fits, along a tall thin one (a leg),
    // else cut to the shape's width so that neighbours' labels do not run together.
    Box on_page{p.x, p.y, 0, 0};
    {
      double x0 = p.x, x1 = p.x, y0 = p.y, y1 = p.y;
      for (Vec2 c :
           {local.min, local.max, Vec2{local.min.x, local.max.y}, Vec2{local.max.x, local.min.y}}) {
        const Vec2 q = m.apply(c);
        x0 = std::min(x0, q.x);
        x1 = std::max(x1, q.x);
        y0 = std::min(y0, q.y);
        y1 = std::max(y1, q.y);
      }
      on_page = {x0, y0, x1 - x0, y1 - y0};
    }
    std::string markup = escape_markup(text);
    const double w = canvas.measure(markup, s).w;
    // Along whenever across would cut it (the same 1.1 as `room`).
    const bool along = w > on_page.w * 1.1 && on_page.h > on_page.w * 1.5;
    const double room = std::max((along ? on_page.h : on_page.w) * 1.1, s.size);
    if (w > room && marks.current != i) {
      // Cut at a character boundary until it fits (at least one character).
      std::string cut = text;
      while (cut.size() > 1) {
        do {
          cut.pop_back();
        } while (!cut.empty() && (static_cast<unsigned char>(cut.back()) & 0xC0) == 0x80);
        if (!cut.empty() && static_cast<unsigned char>(cut.back()) >= 0xC0) cut.pop_back();
        if (cut.empty()) break;
        markup = escape_markup(cut) + "…";
        if (canvas.measure(markup, s).w <= room) break;
      }
    }
    if (along) {
      pen.save();
      pen.translate(p.x, p.y);
      pen.rotate(-std::numbers::pi / 2);
      canvas.draw_text(markup, s, 0, 0, 0.5, 0.5);
      pen.restore();
    } else {
      canvas.draw_text(markup, s, p.x, p.y, 0.5, 0.5);
    }
  }

  int slot = 0;
  for (int i = 0; i < static_cast<int>(evaluation.lights.size()); ++i) {
    if (!marks.all_lights &&
        std::find(marks.lights.begin(), marks.lights.end(), i) == marks.lights.end())
      continue;
    const LightInstance& l = evaluation.lights[static_cast<std::size_t>(i)];
    draw_light(canvas, theme, graph, l, page, b, slot);
    if (!graph.node(l.node).light.position) ++slot;
  }
  pen.restore();
  canvas.stroke_box(b, parse_color(theme.cell_line), 0.8);
  if (grid) {
    for (double x : grid->xs) {
      const double px = page.apply({x, 0}).x;
      canvas.draw_text(short_number(x, cs), ticks, px, b.bottom() + 2, 0.5, 0);
    }
    for (double y : grid->ys) {
      const double py = page.apply({0, y}).y;
      canvas.draw_text(short_number(y, cs), ticks, b.x - 4, py, 1, 0.5);
    }
  }
  if (window.camera) {
    TextStyle note = text_style(theme, legible_size(theme, 0.68));
    note.color = mix(parse_color(theme.text), {1, 1, 1}, 0.35);
    const CameraInstance* cam = evaluation.camera();
    canvas.draw_text(escape_markup(std::string(tr(theme, "through camera ", "pohled kamery ")) +
                                   diagram_label(graph, cam->node)),
                     note, b.right(), b.bottom() + 2 + (grid ? tick_h + 2 : 0), 1, 0);
  }
}

// ---------------------------------------------------------------------------
// The transform stack and the state

std::string transform_name(const SceneGraph& graph, int node) {
  return diagram_label(graph, node);
}

// A 2x3 matrix [a c e; b d f] with brackets, its label on the left; returns its height.
double draw_matrix(const Canvas& canvas, const Theme& theme, const std::string& label,
                   const Affine2& m, double x, double y, double size, bool emphasis,
                   double label_w) {
  Drawing& pen = canvas.pen();
  const bool cs = theme.language == "cs";
  TextStyle style = text_style(theme, size, emphasis);
  TextStyle name_style = style;
  name_style.bold = true;
  const std::string rows[2][3] = {
      {short_number(m.a, cs), short_number(m.c, cs), short_number(m.e, cs)},
      {short_number(m.b, cs), short_number(m.d, cs), short_number(m.f, cs)}};
  double col_w[3] = {0, 0, 0};
  for (const auto& row : rows)
    for (int c = 0; c < 3; ++c) col_w[c] = std::max(col_w[c], canvas.measure(row[c], style).w);
  const double line_h = canvas.measure("0", style).h;
  const double h = line_h * 2;
  canvas.draw_text(escape_markup(label) + " =", name_style, x + label_w, y + h / 2, 1, 0.5);
  double cx = x + label_w + size * 0.8;
  const double bracket = size * 0.35;
  canvas.set_color(parse_color(theme.text));
  pen.set_line_width(1);
  pen.move_to(cx + bracket, y);
  pen.line_to(cx, y);
  pen.line_to(cx, y + h);
  pen.line_to(cx + bracket, y + h);
  pen.stroke();
  cx += size * 0.5;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 2; ++r) {
      canvas.draw_text(rows[r][c], style, cx + col_w[c], y + r * line_h, 1, 0);
    }
    cx += col_w[c] + size * 0.7;
  }
  cx -= size * 0.2;
  canvas.set_color(parse_color(theme.text));
  pen.move_to(cx - bracket, y);
  pen.line_to(cx, y);
  pen.line_to(cx, y + h);
  pen.line_to(cx - bracket, y + h);
  pen.stroke();
  return h;
}

void draw_stack_column(const Canvas& canvas, const Theme& theme, const SceneGraph& graph,
                       const EvaluationStep& step, int max_entries, const Box& box) {
  const Group group(canvas, "stack");
  const double title_h =
      draw_panel_title(canvas, theme, tr(theme, "Transform stack", "Zásobník transformací"), box);
  // Sized for the deepest stack of the trace, so the column does not jump.
  const int rows = std::max(1, max_entries) + 1;
  // Never below the legible size: notes are 0.85 of it.
  const double smallest = minimum_text_size(theme.width) / 0.85;
  double size = std::max(theme.font_size * 0.85, smallest);
  const double room = box.h - title_h - theme.font_size;
  while (size - 0.5 >= smallest && rows * size * 3.4 > room) size -= 0.5;
  double label_w = canvas.measure("<b>T·T =</b>", text_style(theme, size, true)).w;
  for (const TransformEntry& t : step.transforms)
    label_w = std::max(label_w,
                       canvas
                           .measure("<b>" + escape_markup(transform_name(graph, t.node)) + " =</b>",
                                    text_style(theme, size, true))
                           .w);
  label_w = std::min(label_w, box.w * 0.45);
  double y = box.y + title_h + 4;
  TextStyle note = text_style(theme, size * 0.85);
  note.color = mix(parse_color(theme.text), {1, 1, 1}, 0.4);
  if (step.transforms.empty()) {
    canvas.draw_text(tr(theme, "empty: the identity I", "prázdný: identita I"), note, box.x, y);
    y += size * 2.2;
  }
  for (std::size_t i = 0; i < step.transforms.size(); ++i) {
    const TransformEntry& t = step.transforms[i];
    const bool top = i + 1 == step.transforms.size();
    if (top) {
      canvas.fill_box({box.x - 3, y - 3, box.w + 3, size * 2.6 + 4},
                      mix(parse_color(theme.stack_marker), {1, 1, 1}, 0.85));
    }
    y += draw_matrix(canvas, theme, transform_name(graph, t.node), t.matrix, box.x, y, size, false,
                     label_w);
    y += size * 1.2;
  }
  // The product, under a rule, named in the lecture's notation.
  canvas.rule(box.x, y - size * 0.5, box.right(), y - size * 0.5);
  TextStyle caption = text_style(theme, size * 0.85);
  caption.color = mix(parse_color(theme.text), {1, 1, 1}, 0.25);
  caption.wrap_width = box.w;
  const std::string product = product_name(graph, step.transforms);
  const Box c = canvas.draw_text(
      escape_markup(std::string(tr(theme, "product ", "složení ")) + product), caption, box.x, y);
  y += c.h + 3;
  draw_matrix(canvas, theme, tr(theme, "M", "M"), step.matrix, box.x, y, size, true, label_w);
}

std::string appearance_line(const Theme& theme, const Appearance& a) {
  const bool cs = theme.language == "cs";
  std::vector<std::string> parts;
  if (a.fill)
    parts.push_back(std::string(tr(theme, "fill ", "výplň: ")) + colour_words(*a.fill, cs));
  if (a.stroke)
    parts.push_back(std::string(tr(theme, "stroke ", "obrys: ")) + colour_words(*a.stroke, cs));
  if (a.texture) parts.push_back(std::string(tr(theme, "texture ", "textura ")) + *a.texture);
  if (a.kd) parts.push_back("kd " + short_number(*a.kd, cs));
  if (a.ks) parts.push_back("ks " + short_number(*a.ks, cs));
  if (parts.empty()) return tr(theme, "default appearance", "výchozí vzhled");
  // Czech numbers have a decimal comma: "kd 0,8; ks 0,1".
  const char* separator = cs ? "; " : ", ";
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : separator) + p;
  return out;
}

std::string light_list(const Theme& theme, const SceneGraph& graph, const Evaluation& evaluation,
                       const std::vector<int>& lights) {
  if (lights.empty()) return tr(theme, "none", "žádná");
  std::string out;
  for (int i : lights) {
    if (i < 0 || i >= static_cast<int>(evaluation.lights.size())) continue;
    out += (out.empty() ? "" : ", ") +
           diagram_label(graph, evaluation.lights[static_cast<std::size_t>(i)].node);
  }
  return out;
}

void draw_state_panel(const Canvas& canvas, const Theme& theme, const SceneGraph& graph,
                      const Evaluation& evaluation, const EvaluationStep& step, const Box& box) {
  const Group group(canvas, "state");
  const double title_h = draw_panel_title(canvas, theme, tr(theme, "State", "Stav"), box);
  TextStyle style = text_style(theme, legible_size(theme, 0.78));
  style.wrap_width = box.w - theme.font_size * 1.4;
  double y = box.y + title_h + 2;
  const Appearance& a = step.state.appearance;
  // A swatch of the current fill.
  const double sw = theme.font_size * 0.9;
  const Rgb fill = colour_rgb(a.fill, theme.object_fill);
  canvas.fill_box({box.x, y + 1, sw, sw}, fill);
  canvas.stroke_box({box.x, y + 1, sw, sw}, colour_rgb(a.stroke, "#333333"), 0.8);
  Box t = canvas.draw_text(escape_markup(appearance_line(theme, a)), style, box.x + sw + 6, y);
  y += std::max(t.h, sw) + 3;
  // "1 uložený", "2 uložené", "5 uložených" (stavy).
  const std::size_t count = step.saved.size();
  const char* saved_cs = count == 1                 ? " uložený"
                         : count >= 2 && count <= 4 ? " uložené"
                                                    : " uložených";
  const std::string saved = std::string(tr(theme, "state stack: ", "zásobník stavů: ")) +
                            std::to_string(count) + tr(theme, " saved", saved_cs);
  t = canvas.draw_text(escape_markup(saved), style, box.x + sw + 6, y);
  y += t.h + 3;
  const std::string lights = std::string(tr(theme, "lights in force: ", "působící světla: ")) +
                             light_list(theme, graph, evaluation, step.lights);
  t = canvas.draw_text(escape_markup(lights), style, box.x + sw + 6, y);
}

// ---------------------------------------------------------------------------
// Frames

struct FrameLayout {
  Box header;
  Box diagram;
  Box scene;
  Box state;
  Box stack;
  Box caption;
  double caption_size = 14;
  int max_entries = 0;
  DiagramLayout graph;
  SceneWindow window;
};

FrameLayout layout_frame(const Canvas& canvas, const Theme& theme, const SceneGraph& graph,
                         const Evaluation& evaluation, const EvaluationTrace& trace) {
  FrameLayout f;
  const double m = frame_margin(theme);
  const double W = theme.width, H = theme.height;
  double top = m;
  double bottom = H - m;
  if (!theme.figure_only) {
    const double header_h = canvas.measure("Krok 1", frame_header_style(theme)).h + 4;
    f.header = {m, m, W - 2 * m, header_h};

    // Measuring every caption of a long trace would take long: the longest few.
    std::vector<const EvaluationCaption*> longest;
    for (const EvaluationStep& s : trace.steps) longest.push_back(&s.caption);
    std::sort(longest.begin(), longest.end(), [&](const auto* x, const auto* y) {
      return caption_of(theme, *x).size() > caption_of(theme, *y).size();
    });
    if (longest.size() > 8) longest.resize(8);
    std::vector<std::string> captions;
    for (const EvaluationCaption* c : longest)
      captions.push_back(caption_markup(caption_of(theme, *c)));
    const CaptionFit fit = fit_captions(canvas, captions, std::max(14.0, theme.font_size * 1.1),
                                        W - 2 * m, H, 0.2, 0.25);
    const double caption_h = fit.height;
    f.caption_size = fit.size;
    f.caption = {m, H - m - caption_h, W - 2 * m, caption_h};
    top = f.header.bottom() + 8;
    bottom = f.caption.y - 10;
  }
  const Box region{m, top, W - 2 * m, std::max(10.0, bottom - top)};
  const double gap = 14;
  for (const EvaluationStep& s : trace.steps)
    f.max_entries = std::max(f.max_entries, static_cast<int>(s.transforms.size()));

  // The diagram takes 40 % of the width, more (up to 52 %, from the scene)
  // when its labels would otherwise fall below the legible size or be cut
  // short: the narrowest share that keeps the labels whole and legible, else
  // legible with the longest labels.
  double diagram_w = region.w * 0.40;
  // The chosen share's layout is the frame's (the same box): kept, not made
  // again below.
  std::optional<DiagramLayout> chosen;
  if (graph.size() <= 600) {
    const double legible = minimum_text_size(theme.width);
    double best_w = diagram_w;
    std::size_t best_chars = 0;
    bool best_legible = false;
    for (const double share : {0.40, 0.44, 0.48, 0.52}) {
      const double w = region.w * share;
      DiagramLayout d = layout_diagram(
          canvas, theme, graph,
          {region.x, region.y + theme.font_size * 1.4, w, region.h - theme.font_size * 1.4}, true,
          kFrameDiagramScale);
      const bool ok = d.font >= legible;
      const bool stop = ok && d.max_chars >= 14;
      if ((ok && !best_legible) || (ok == best_legible && d.max_chars > best_chars)) {
        best_w = w;
        best_chars = d.max_chars;
        best_legible = ok;
        chosen = std::move(d);
      }
      if (stop) break;
    }
    diagram_w = best_w;
  }
  const double stack_w = std::clamp(theme.font_size * 17, region.w * 0.22, region.w * 0.3);
  f.diagram = {region.x, region.y, diagram_w, region.h};
  f.stack = {region.right() - stack_w, region.y, stack_w, region.h};
  const double mid_x = f.diagram.right() + gap;
  const double mid_w = f.stack.x - gap - mid_x;
  const double state_h = theme.font_size * 5.2;
  f.window = scene_window(graph, evaluation);
  // The scene as tall as its aspect needs, the state right under it.
  const double title_h = theme.font_size * 1.4;
  const Box room{mid_x, region.y + title_h, mid_w,
                 region.h - state_h - 8 - title_h - theme.font_size * 0.9};
  const Box used = scene_box(f.window, room);
  const double scene_h = used.h + title_h + theme.font_size * 0.9;
  const double top_y = region.y + std::max(0.0, (region.h - scene_h - state_h - 8) / 3);
  f.scene = {mid_x, top_y, mid_w, scene_h};
  f.state = {mid_x, f.scene.bottom() + 8, mid_w, state_h};

  // A figure alone, or a page less wide than 16:9, has height to spare: the
  // scene may take the width of the middle and the stack's column together,
  // the state and the stack side by side under it, when that draws it larger.
  if (theme.figure_only || W < H * 1.7) {
    const double right_w = region.right() - mid_x;
    const int rows = std::max(1, f.max_entries) + 1;
    const double stack_need = rows * theme.font_size * 0.85 * 3.4 + theme.font_size * 2 + 4;
    const double band_h = std::min(std::max(state_h, stack_need), region.h * 0.45);
    const Box wide_room{mid_x, region.y + title_h, right_w,
                        region.h - band_h - 8 - title_h - theme.font_size * 0.9};
    const Box wide = scene_box(f.window, wide_room);
    if (wide.w * wide.h > used.w * used.h * 1.05) {
      const double wide_h = wide.h + title_h + theme.font_size * 0.9;
      const double y = region.y + std::max(0.0, (region.h - wide_h - band_h - 8) / 3);
      f.scene = {mid_x, y, right_w, wide_h};
      f.stack = {region.right() - stack_w, f.scene.bottom() + 8, stack_w, band_h};
      f.state = {mid_x, f.stack.y, f.stack.x - gap - mid_x, state_h};
    }
  }
  // A small graph grows to fill its panel (SG4's ten nodes at full size
  // take a third of it), up to the scale of a sheet's diagram.
  f.graph = chosen ? std::move(*chosen)
                   : layout_diagram(canvas, theme, graph,
                                    {f.diagram.x, f.diagram.y + theme.font_size * 1.4, f.diagram.w,
                                     f.diagram.h - theme.font_size * 1.4},
                                    true, kFrameDiagramScale);
  return f;
}

std::string action_markup(const Theme& theme, const SceneGraph& graph, const Evaluation& evaluation,
                          const EvaluationStep& step) {
  const std::string dot = "  \xC2\xB7  ";
  switch (step.action) {
    case EvaluationAction::start:
      return tr(theme, "start at the root", "začátek v kořeni");
    case EvaluationAction::done:
      return std::string(tr(theme, "done", "konec")) + dot +
             shapes_drawn_text(evaluation.drawables.size(), theme.language == "cs");
    case EvaluationAction::enter:
    case EvaluationAction::leave:
      break;
  }
  if (step.node < 0 || step.node >= graph.size()) return "";
  const GraphNode& n = graph.node(step.node);
  std::string out = step.action == EvaluationAction::enter ? tr(theme, "enter ", "vstup: ")
                                                           : tr(theme, "leave ", "odchod: ");
  out += std::string(kind_name(theme, n.type)) + " <b>" +
         escape_markup(diagram_label(graph, step.node)) + "</b>";
  if (step.through >= 0 && step.through < graph.size())
    out += dot + tr(theme, "through pointer ", "přes ukazatel ") +
           escape_markup(diagram_label(graph, step.through));
  return out;
}

std::string semantics_text(const Theme& theme, Semantics s) {
  return s == Semantics::scoped ? tr(theme, "scoped semantics", "sémantika s platností v podstromu")
                                : tr(theme, "sequential semantics", "sekvenční sémantika");
}

void draw_frame(const Canvas& canvas, const Theme& theme, const SceneGraph& graph,
                const Evaluation& evaluation, const EvaluationTrace& trace,
                const FrameLayout& layout, int index) {
  canvas.fill_box({0, 0, theme.width, theme.height}, parse_color(theme.background));
  const int count = static_cast<int>(trace.steps.size());
  const EvaluationStep& step = trace.steps[static_cast<std::size_t>(index)];

  DiagramMarks marks;
  marks.current = step.node;
  marks.through = step.through;
  marks.stack = step.stack;
  marks.done.assign(static_cast<std::size_t>(graph.size()), 0);
  for (int j = 0; j < index; ++j) {
    const EvaluationStep& s = trace.steps[static_cast<std::size_t>(j)];
    if (s.action == EvaluationAction::leave && s.node >= 0 && s.node < graph.size())
      marks.done[static_cast<std::size_t>(s.node)] = 1;
  }
  if (step.action == EvaluationAction::done) marks.done.assign(marks.done.size(), 0);

  if (!theme.figure_only) {
    const std::string number = std::to_string(index + 1) + " / " + std::to_string(count);
    draw_header(canvas, theme, layout.header, tr(theme, "Step ", "Krok ") + number,
                action_markup(theme, graph, evaluation, step),
                semantics_text(theme, evaluation.semantics));
    canvas.rule(layout.header.x, layout.header.bottom() + 3, layout.header.right(),
              layout.header.bottom() + 3);
  }

  draw_panel_title(canvas, theme, tr(theme, "Scene graph", "Graf scény"), layout.diagram);
  draw_diagram(canvas, theme, graph, layout.graph, marks);
  canvas.rule(layout.diagram.right() + 7, layout.diagram.y, layout.diagram.right() + 7,
            layout.diagram.bottom());

  const double title_h =
      draw_panel_title(canvas, theme, tr(theme, "Drawn so far", "Dosud vykresleno"), layout.scene);
  SceneMarksSG scene;
  scene.drawn = step.drawn;
  scene.current = step.drawable;
  scene.all_lights = step.action == EvaluationAction::done;
  scene.lights = step.lights;
  draw_scene(canvas, theme, graph, evaluation, layout.window,
             {layout.scene.x, layout.scene.y + title_h, layout.scene.w,
              layout.scene.h - title_h - theme.font_size * 0.9},
             scene);
  draw_state_panel(canvas, theme, graph, evaluation, step, layout.state);
  canvas.rule(layout.stack.x - 7, layout.stack.y, layout.stack.x - 7, layout.stack.bottom());
  draw_stack_column(canvas, theme, graph, step, layout.max_entries, layout.stack);
  if (theme.figure_only) return;  // the slide's own text says what the caption would

  canvas.rule(layout.caption.x, layout.caption.y - 5, layout.caption.right(),
            layout.caption.y - 5);
  TextStyle style = text_style(theme, layout.caption_size);
  style.wrap_width = layout.caption.w;
  const Group group(canvas, "caption");
  Drawing& pen = canvas.pen();
  pen.save();
  pen.rectangle(layout.caption.x, layout.caption.y - 2, layout.caption.w, layout.caption.h + 4);
  pen.clip();
  canvas.draw_text(caption_markup(caption_of(theme, step.caption)), style, layout.caption.x,
                   layout.caption.y);
  pen.restore();
}

// ---------------------------------------------------------------------------
// Figures without steps: the diagram, the evaluated scene, both side by side

void draw_graph_panel(const Canvas& canvas, const Theme& theme, const SceneGraph& graph,
                      const Box& box, double max_scale = 1, const MistakeMarks* mistake = nullptr) {
  const double t = draw_panel_title(canvas, theme, tr(theme, "Scene graph", "Graf scény"), box);
  const DiagramLayout layout =
      layout_diagram(canvas, theme, graph, {box.x, box.y + t, box.w, box.h - t}, true, max_scale);
  DiagramMarks marks;
  marks.mistake = mistake;
  draw_diagram(canvas, theme, graph, layout, marks);
}

void draw_evaluated_panel(const Canvas& canvas, const Theme& theme, const SceneGraph& graph,
                          const Evaluation& evaluation, const Box& box) {
  const double t =
      draw_panel_title(canvas, theme, tr(theme, "Evaluated scene", "Vyhodnocená scéna"), box);
  draw_scene(canvas, theme, graph, evaluation, scene_window(graph, evaluation),
             {box.x, box.y + t, box.w, box.h - t - theme.font_size}, {});
}

void draw_overview(const Canvas& canvas, const Theme& theme, const SceneGraph& graph,
                   const Evaluation& evaluation, const Box& region,
                   const MistakeMarks* mistake = nullptr) {
  const Box left{region.x, region.y, region.w * 0.52, region.h};
  const Box right{left.right() + 16, region.y, region.right() - left.right() - 16, region.h};
  draw_graph_panel(canvas, theme, graph, left, 1, mistake);
  canvas.rule(right.x - 8, right.y, right.x - 8, right.bottom());
  draw_evaluated_panel(canvas, theme, graph, evaluation, right);
}

void check_theme(const Theme& theme) {
  const auto ok = [](double v) { return std::isfinite(v) && v > 0 && v <= 10000; };
  if (!ok(theme.width) || !ok(theme.height))
    throw InputError("", "/width", "the frame size must be greater than 0 and at most 10000");
  if (!(std::isfinite(theme.font_size) && theme.font_size > 0 && theme.font_size <= 200))
    throw InputError("", "/font_size", "the font size must be greater than 0 and at most 200");
}

void check_trace(const EvaluationTrace& trace) {
  if (trace.steps.empty()) throw InputError("", "/steps", "the evaluation trace has no steps");
}

// ---------------------------------------------------------------------------
// Task sheets: the task page, the solution (the overview), the evaluation's table

// A node as the student names it (as the grader and the text notation do):
// its id, or its path without one.
std::string node_name(const SceneGraph& graph, int node) {
  const std::string& id = graph.node(node).id;
  return valid_utf8(id.empty() ? graph.display_path(node) : id);
}

// "[2, 0.5]", in Czech "[2; 0,5]" (a decimal comma, so a semicolon between).
std::string point_text(Vec2 p, bool cs) {
  std::string out = "[";  // appended, not "[" + ...: GCC 12 warns of that falsely (-Wrestrict)
  out += short_number(p.x, cs);
  out += cs ? "; " : ", ";
  out += short_number(p.y, cs);
  out += ']';
  return out;
}

std::string scope_text(const Theme& theme, LightScope scope) {
  switch (scope) {
    case LightScope::subtree:
      return tr(theme, "subtree: under its parent", "subtree: pod svým rodičem");
    case LightScope::following:
      return tr(theme, "following: like a property", "following: jako vlastnost");
    case LightScope::global:
      return tr(theme, "global: the whole scene", "global: celá scéna");
  }
  return "";
}

std::string shape_text(const Theme& theme, const Shape& shape) {
  const bool cs = theme.language == "cs";
  return std::visit(Overloaded{
                        [&](const Rect& r) {
                          return std::string(tr(theme, "rectangle ", "obdélník ")) +
                                 point_text(r.min, cs) + "\xE2\x80\x93" + point_text(r.max, cs);
                        },
                        [&](const Circle& c) {
                          return std::string(tr(theme, "circle, centre ", "kruh, střed ")) +
                                 point_text(c.center, cs) +
                                 std::string(tr(theme, ", radius ", ", poloměr ")) +
                                 short_number(c.radius, cs);
                        },
                        [&](const Polygon& p) {
                          std::string out = tr(theme, "polygon", "mnohoúhelník");
                          for (std::size_t i = 0; i < p.points.size() && i < 6; ++i) {
                            out += ' ';
                            out += point_text(p.points[i], cs);
                          }
                          if (p.points.size() > 6) out += " …";
                          return out;
                        },
                        [&](const Segment& s) {
                          return std::string(tr(theme, "segment ", "úsečka ")) +
                                 point_text(s.a, cs) + "\xE2\x80\x93" + point_text(s.b, cs);
                        },
                    },
                    shape);
}

std::string transform_text(const Theme& theme, const Transform& t) {
  const bool cs = theme.language == "cs";
  if (t.matrix) {
    const Affine2& m = *t.matrix;
    return std::string(tr(theme, "matrix [", "matice [")) + short_number(m.a, cs) + " " +
           short_number(m.c, cs) + " " + short_number(m.e, cs) + " / " + short_number(m.b, cs) +
           " " + short_number(m.d, cs) + " " + short_number(m.f, cs) + "]";
  }
  std::vector<std::string> parts;
  if (t.translate)
    parts.push_back(std::string(tr(theme, "translate ", "posun ")) + point_text(*t.translate, cs));
  if (t.rotate)
    parts.push_back(std::string(tr(theme, "rotate ", "otočení ")) + short_number(*t.rotate, cs) +
                    "°");
  if (t.scale)
    parts.push_back(std::string(tr(theme, "scale ", "měřítko ")) +
                    (t.uniform_scale ? short_number(t.scale->x, cs) : point_text(*t.scale, cs)));
  if (parts.empty()) return tr(theme, "identity", "identita");
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : cs ? "; " : ", ") + p;
  return out;
}

// What a node holds, in words ("" for groups and separators, whose diagram
// shape says all): what the diagram's labels leave out.
std::string node_contents(const Theme& theme, const SceneGraph& graph, int index) {
  const bool cs = theme.language == "cs";
  const GraphNode& n = graph.node(index);
  switch (n.type) {
    case GraphNodeType::group:
    case GraphNodeType::separator:
      return "";
    case GraphNodeType::transform:
      return transform_text(theme, n.transform);
    case GraphNodeType::property:
      return appearance_line(theme, n.appearance);
    case GraphNodeType::shape:
      return shape_text(theme, n.shape);
    case GraphNodeType::light: {
      std::string out = tr(theme, "light", "světlo");
      if (n.light.position)
        out += std::string(tr(theme, " at ", " v ")) + point_text(*n.light.position, cs);
      else if (n.light.direction)
        out += std::string(tr(theme, " from direction ", " ze směru ")) +
               point_text(*n.light.direction, cs);
      return out + " (" + scope_text(theme, n.light.scope) + ")";
    }
    case GraphNodeType::camera:
      return std::string(tr(theme, "camera, view ", "kamera, pohled ")) +
             point_text(n.camera.view.min, cs) + "\xE2\x80\x93" + point_text(n.camera.view.max, cs);
    case GraphNodeType::use:
      return n.target >= 0 && n.target < graph.size()
                 ? std::string(tr(theme, "pointer to ", "ukazatel na ")) +
                       node_name(graph, n.target)
                 : std::string(tr(theme, "pointer", "ukazatel"));
  }
  return "";
}

std::string contents_entry(const Theme& theme, const SceneGraph& graph, int index) {
  return "<b>" + escape_markup(node_name(graph, index)) + "</b>  " +
         escape_markup(node_contents(theme, graph, index));
}

// What a solution's diagram leaves out: every node's contents, in preorder;
// or, for the order task, what the diagram must say to be evaluated: the
// semantics, what each property sets and how far each light reaches.
std::vector<std::string> contents_entries(const Theme& theme, const SceneGraph& graph,
                                          bool task_key) {
  std::vector<std::string> out;
  if (task_key)
    out.push_back("<b>" + escape_markup(semantics_text(theme, graph.semantics())) + "</b>");
  for (int i = 0; i < graph.size(); ++i) {
    const GraphNodeType type = graph.node(i).type;
    const bool wanted = task_key ? type == GraphNodeType::property || type == GraphNodeType::light
                                 : !node_contents(theme, graph, i).empty();
    if (wanted) out.push_back(contents_entry(theme, graph, i));
  }
  return out;
}

// Entries in columns, filled column by column, each column as wide as its
// widest entry.
struct ContentsBlock {
  std::vector<std::string> entries;
  TextStyle style;
  int rows = 0;
  std::vector<double> column_x;  ///< from the block's left edge
  double line_h = 0;
  double height() const { return rows * line_h; }
};

// The largest type from `size` down to 10 pt (at the default font size) at
// which the entries fit `width` x `max_h`, in the columns that need the
// fewest rows; none when they do not fit even then.
std::optional<ContentsBlock> layout_contents(const Canvas& canvas, const Theme& theme,
                                             std::vector<std::string> entries, double size,
                                             double width, double max_h) {
  ContentsBlock block;
  block.entries = std::move(entries);
  // A page holds a few dozen at 10 pt: thousands need not be measured.
  if (block.entries.empty() || block.entries.size() > 200) return std::nullopt;
  const int count = static_cast<int>(block.entries.size());
  const double gap = theme.font_size * 1.8;
  for (; size >= theme.font_size * 10 / 13 - 0.01; size -= 0.5) {
    block.style = text_style(theme, size);
    block.line_h = canvas.measure("Xy", block.style).h * 1.15;
    const int most_rows = static_cast<int>(max_h / block.line_h);
    if (most_rows < 1) continue;
    std::vector<double> widths;
    for (const std::string& e : block.entries) widths.push_back(canvas.measure(e, block.style).w);
    // Fewest rows first: as many columns as the width has room for.
    for (int rows = 1; rows <= most_rows; ++rows) {
      std::vector<double> x{0};
      double right = 0;
      for (int first = 0; first < count; first += rows) {
        double column = 0;
        for (int i = first; i < std::min(count, first + rows); ++i)
          column = std::max(column, widths[static_cast<std::size_t>(i)]);
        right = x.back() + column;
        x.push_back(right + gap);
      }
      if (right <= width) {
        block.rows = rows;
        x.pop_back();
        block.column_x = std::move(x);
        return block;
      }
    }
  }
  return std::nullopt;
}

void draw_contents(const Canvas& canvas, const ContentsBlock& block, double x, double y) {
  for (std::size_t i = 0; i < block.entries.size(); ++i) {
    const std::size_t column = i / static_cast<std::size_t>(block.rows);
    const int row = static_cast<int>(i % static_cast<std::size_t>(block.rows));
    canvas.draw_text(block.entries[i], block.style, x + block.column_x[column],
                     y + row * block.line_h);
  }
}

// The width of the diagram at its frame size, every label whole.
double diagram_width(const Canvas& canvas, const Theme& theme, const SceneGraph& graph) {
  const DiagramLayout layout = layout_diagram(canvas, theme, graph, {0, 0, 1e6, 1e6}, false);
  double lo = 1e6, hi = 0;
  for (const Box& b : layout.boxes) {
    lo = std::min(lo, b.x);
    hi = std::max(hi, b.right());
  }
  return std::max(0.0, hi - lo);
}

int count_of(const SceneGraph& graph, GraphNodeType type) {
  int count = 0;
  for (const GraphNode& n : graph.nodes()) count += n.type == type;
  return count;
}

// The solution's heading: what the task asks to count or name.
std::string solution_summary(const Theme& theme, const SceneGraphSheet& sheet,
                             const Evaluation& evaluation, int steps) {
  const bool cs = theme.language == "cs";
  const SceneGraph& graph = sheet.graph;
  const std::string nodes = std::to_string(graph.size());
  const std::string shapes = std::to_string(count_of(graph, GraphNodeType::shape));
  const std::string pointers = std::to_string(count_of(graph, GraphNodeType::use));
  const std::string drawn = shapes_drawn_text(evaluation.drawables.size(), cs);
  switch (sheet.task_kind) {
    case SceneGraphTask::build:
      return cs ? "uzly: " + nodes + ", uzly geometrie: " + shapes
                : nodes + " nodes, " + shapes + " geometry nodes";
    case SceneGraphTask::pointers:
      return cs ? "uzly geometrie: " + shapes + ", ukazatele: " + pointers + ", " + drawn
                : shapes + " geometry nodes, " + pointers + " pointers, " + drawn;
    case SceneGraphTask::order:
      return (cs ? "kroky: " + std::to_string(steps) + ", " + drawn
                 : std::to_string(steps) + " steps, " + drawn) +
             " \xC2\xB7 " + semantics_text(theme, graph.semantics());
  }
  return "";
}

std::string solution_bold(const Theme& theme, const SceneGraphSheet& sheet) {
  return escape_markup(solution_word(theme) + " \xC2\xB7 " + sheet.id);
}

// A diagram on a page of its own may grow to half again its frame size.
constexpr double kSheetDiagramScale = 1.5;

void draw_task_page(const Canvas& canvas, const Theme& theme, const SceneGraphSheet& sheet,
                    const Evaluation& evaluation) {
  const double m = sheet_margin(theme);
  canvas.fill_box({0, 0, theme.width, theme.height}, parse_color(theme.background));
  const double top = draw_sheet_heading(canvas, theme, escape_markup(sheet.id),
                                        escape_markup(caption_text(theme, sheet.title)), "");
  const Box text = draw_task_text(canvas, theme, sheet.task, top);
  const double figure_top = text.bottom() + 12;
  const Box figure{m, figure_top, theme.width - 2 * m,
                   std::max(10.0, theme.height - m - figure_top)};
  if (sheet.task_kind == SceneGraphTask::order) {
    // The graph to evaluate, what its nodes set under it; no step marked.
    const std::vector<std::string> entries = contents_entries(theme, sheet.graph, true);
    const auto key =
        layout_contents(canvas, theme, entries, theme.font_size * 0.95, figure.w, figure.h * 0.4);
    // Too many to list in columns: one wrapped paragraph.
    TextStyle paragraph = text_style(theme, theme.font_size * 0.85);
    paragraph.wrap_width = figure.w;
    std::string markup;
    for (const std::string& e : entries) markup += (markup.empty() ? "" : "   \xC2\xB7   ") + e;
    const double key_h = key ? key->height() : canvas.measure(markup, paragraph).h;
    const Box diagram{figure.x, figure.y, figure.w, std::max(10.0, figure.h - key_h - 14)};
    draw_diagram(canvas, theme, sheet.graph,
                 layout_diagram(canvas, theme, sheet.graph, diagram, true, kSheetDiagramScale), {});
    draw_sheet_rule(canvas, figure.x, diagram.bottom() + 5, figure.right(), diagram.bottom() + 5);
    if (key)
      draw_contents(canvas, *key, figure.x, figure.bottom() - key_h);
    else
      canvas.draw_text(markup, paragraph, figure.x, figure.bottom() - key_h);
    return;
  }
  // The pictured object: the shapes as drawn, on the world's grid.
  SceneMarksSG marks;
  marks.grid = true;
  draw_scene(canvas, theme, sheet.graph, evaluation, scene_window(sheet.graph, evaluation),
             {figure.x, figure.y, figure.w, figure.h - theme.font_size * 0.5}, marks);
}

void draw_overview_solution(const Canvas& canvas, const Theme& theme, const SceneGraphSheet& sheet,
                            const Evaluation& evaluation, int steps) {
  const double m = sheet_margin(theme);
  canvas.fill_box({0, 0, theme.width, theme.height}, parse_color(theme.background));
  const double top = draw_sheet_heading(canvas, theme, solution_bold(theme, sheet),
                                        escape_markup(caption_text(theme, sheet.title)),
                                        solution_summary(theme, sheet, evaluation, steps));
  Box region{m, top, theme.width - 2 * m, theme.height - m - top};
  if (sheet.task_kind == SceneGraphTask::pointers) {
    // The other half of the pointer task's question, in the lecture's words.
    TextStyle style = text_style(theme, theme.font_size * 0.95);
    style.wrap_width = region.w;
    const std::string rule =
        tr(theme,
           "A pointer must not point to an ancestor nor to a node to its right in the tree: "
           "evaluation would meet a cycle.",
           "Ukazatel nesmí ukazovat na předchůdce ani na uzel ve stromu vpravo: při vyhodnocení "
           "by vznikl cyklus.");
    const std::string markup =
        escape_markup(theme.language == "cs" ? bind_short_words(rule) : rule);
    const double h = canvas.measure(markup, style).h;
    canvas.draw_text(markup, style, region.x, region.bottom() - h);
    draw_sheet_rule(canvas, region.x, region.bottom() - h - 6, region.right(),
                    region.bottom() - h - 6);
    region.h -= h + 12;
  }
  // The nodes' contents across the foot of the page, the diagram and the
  // scene above them. Contents too many to list legibly are left out
  // (`exercise solve --text` writes them all).
  if (const auto contents =
          layout_contents(canvas, theme, contents_entries(theme, sheet.graph, false),
                          theme.font_size * 0.85, region.w, region.h * 0.3)) {
    region.h -= contents->height() + 14;
    draw_sheet_rule(canvas, region.x, region.bottom() + 5, region.right(), region.bottom() + 5);
    draw_contents(canvas, *contents, region.x, region.bottom() + 14);
  }
  // A wide graph takes more of the width (its labels stay whole), up to a
  // share that leaves the scene room.
  const double left_w =
      std::clamp(diagram_width(canvas, theme, sheet.graph) + 16, region.w * 0.45, region.w * 0.62);
  const Box left{region.x, region.y, left_w, region.h};
  const Box right{left.right() + 16, region.y, region.right() - left.right() - 16, region.h};
  draw_graph_panel(canvas, theme, sheet.graph, left, kSheetDiagramScale);
  canvas.rule(right.x - 8, right.y, right.x - 8, right.bottom());
  draw_evaluated_panel(canvas, theme, sheet.graph, evaluation, right);
}

// The evaluation as the grader reads it: one row per node entered or left,
// numbered from 1 as the feedback's "Step N" (and `scenegraph render --step N`).
std::vector<std::vector<std::string>> order_rows(const Theme& theme, const SceneGraph& graph,
                                                 const Evaluation& evaluation,
                                                 const EvaluationTrace& trace) {
  const std::string none = "\xE2\x80\x93";  // an en dash, as the notation's "-"
  std::vector<std::vector<std::string>> rows;
  rows.push_back({tr(theme, "step", "krok"), tr(theme, "node", "uzel"),
                  tr(theme, "transform stack", "zásobník transformací"), tr(theme, "state", "stav"),
                  tr(theme, "drawn", "vykresleno")});
  // Numbered as the frames are: step 1 is the start (nothing entered yet),
  // the last the end of the evaluation.
  int number = 0;
  for (const EvaluationStep& s : trace.steps) {
    ++number;
    if (s.action == EvaluationAction::start || s.action == EvaluationAction::done) {
      rows.push_back({std::to_string(number),
                      s.action == EvaluationAction::start ? tr(theme, "start", "začátek")
                                                          : tr(theme, "done", "konec"),
                      none, none, none});
      continue;
    }
    if (s.node < 0 || s.node >= graph.size()) continue;
    std::vector<std::string> row;
    row.push_back(std::to_string(number));
    std::string node = s.action == EvaluationAction::enter ? tr(theme, "enter ", "vstup do ")
                                                           : tr(theme, "leave ", "odchod z ");
    node += "<b>" + escape_markup(node_name(graph, s.node)) + "</b>";
    if (s.through >= 0 && s.through < graph.size())
      node += escape_markup(std::string(tr(theme, " (through ", " (přes ")) +
                            node_name(graph, s.through) + ")");
    row.push_back(node);
    row.push_back(s.transforms.empty() ? none : escape_markup(product_name(graph, s.transforms)));
    const Appearance& a = s.state.appearance;
    row.push_back(a.empty() ? none : escape_markup(appearance_line(theme, a)));
    std::string drawn = none;
    if (s.drawable >= 0 && s.drawable < static_cast<int>(evaluation.drawables.size())) {
      const Drawable& d = evaluation.drawables[static_cast<std::size_t>(s.drawable)];
      std::string lights;
      for (int l : d.lights) {
        if (l < 0 || l >= static_cast<int>(evaluation.lights.size())) continue;
        if (!lights.empty()) lights += ", ";
        lights += io::light_name(graph, evaluation.lights[static_cast<std::size_t>(l)]);
      }
      drawn = "<b>" + escape_markup(node_name(graph, d.node)) + "</b>" +
              escape_markup(std::string(tr(theme, ", lights: ", ", světla: ")) +
                            (lights.empty() ? tr(theme, "none", "žádná") : lights));
    }
    row.push_back(drawn);
    rows.push_back(std::move(row));
  }
  return rows;
}

// The table's pages: the largest type that needs no more pages than the
// smallest legible one (10 pt at the default size), the steps shared out
// evenly, every page with the header row.
struct OrderPages {
  TableLayout layout;
  std::vector<std::pair<std::size_t, std::size_t>> ranges;  ///< body rows [first, last)
};

Box table_box(const Theme& theme, double top) {
  const double m = sheet_margin(theme);
  return {m, top, theme.width - 2 * m, theme.height - m - top};
}

// Where a table page's body starts (draw_sheet_heading of one line).
double table_top(const Canvas& canvas, const Theme& theme) {
  const double m = sheet_margin(theme);
  const double h = canvas.measure("<b>Xy</b>", sheet_text_style(theme, theme.font_size * 1.3)).h;
  const double right = canvas.measure("Xy", sheet_text_style(theme, theme.font_size * 0.95)).h;
  return std::max(m + h, m + right) + 13;
}

OrderPages paginate_order(const Canvas& canvas, const Theme& theme,
                          const std::vector<std::vector<std::string>>& rows, const Box& box) {
  const std::size_t steps = rows.size() - 1;
  const double largest = theme.font_size * 1.1;
  const double smallest = theme.font_size * 10 / 13;
  auto per_page = [&](const TableLayout& t) {
    const double fit = t.row_h > 0 ? std::floor(box.h / t.row_h) - 1 : 1;
    return static_cast<std::size_t>(std::max(1.0, fit));
  };
  auto pages_at = [&](const TableLayout& t) {
    return std::max<std::size_t>(1, (steps + per_page(t) - 1) / per_page(t));
  };
  OrderPages out;
  out.layout = measure_table(canvas, theme, rows, smallest);
  // Long ids: narrower type rather than columns cut off at the edge.
  if (out.layout.width() > box.w)
    out.layout = measure_table(canvas, theme, rows, smallest * box.w / out.layout.width() * 0.98);
  const std::size_t pages = pages_at(out.layout);
  for (double size = largest; size > out.layout.size + 0.01; size -= 0.5) {
    const TableLayout t = measure_table(canvas, theme, rows, size);
    if (t.width() <= box.w && pages_at(t) <= pages) {
      out.layout = t;
      break;
    }
  }
  const std::size_t each = std::max<std::size_t>(1, (steps + pages - 1) / pages);
  for (std::size_t first = 0; first < steps; first += each)
    out.ranges.push_back({first, std::min(steps, first + each)});
  if (out.ranges.empty()) out.ranges.push_back({0, 0});
  return out;
}

void draw_order_page(const Canvas& canvas, const Theme& theme, const SceneGraphSheet& sheet,
                     const std::vector<std::vector<std::string>>& rows, const OrderPages& pages,
                     std::size_t page) {
  canvas.fill_box({0, 0, theme.width, theme.height}, parse_color(theme.background));
  const auto [first, last] = pages.ranges[page];
  const std::size_t steps = rows.size() - 1;
  const bool cs = theme.language == "cs";
  std::string right;
  if (pages.ranges.size() > 1)
    right = (cs ? "kroky " : "steps ") + std::to_string(first + 1) + "\xE2\x80\x93" +
            std::to_string(last) + (cs ? " z " : " of ") + std::to_string(steps);
  else
    right = cs ? "kroky: " + std::to_string(steps) : std::to_string(steps) + " steps";
  right += " \xC2\xB7 " + semantics_text(theme, sheet.graph.semantics());
  const double top =
      draw_sheet_heading(canvas, theme, solution_bold(theme, sheet),
                         escape_markup(tr(theme, "Evaluation order", "Pořadí vyhodnocení")), right);
  const Box box = table_box(theme, top);
  std::vector<std::vector<std::string>> shown{rows.front()};
  shown.insert(shown.end(), rows.begin() + static_cast<std::ptrdiff_t>(first) + 1,
               rows.begin() + static_cast<std::ptrdiff_t>(last) + 1);
  draw_table_rows(canvas, theme, shown, pages.layout, box);
  // A narrow table leaves room for the graph beside it, to follow the steps on.
  const double gap = 24;
  const double free = box.w - pages.layout.width() - gap;
  if (free >= box.w * 0.3) {
    const Box graph{box.right() - free, box.y, free, box.h};
    canvas.rule(graph.x - gap / 2, graph.y, graph.x - gap / 2, graph.bottom());
    draw_graph_panel(canvas, theme, sheet.graph, graph, kSheetDiagramScale);
  }
}

}  // namespace

std::string colour_hex(const std::string& colour, const std::string& fallback) {
  if (colour.size() == 7 && colour[0] == '#' &&
      std::all_of(colour.begin() + 1, colour.end(), is_hex_digit))
    return colour;
  if (colour.size() == 4 && colour[0] == '#' &&
      std::all_of(colour.begin() + 1, colour.end(), is_hex_digit))
    return std::string("#") + colour[1] + colour[1] + colour[2] + colour[2] + colour[3] + colour[3];
  for (const NamedColour& named : kNamedColours)
    if (colour == named.name) return named.hex;
  return fallback;
}

DisplayList draw_scenegraph_figure(const SceneGraph& graph, const Evaluation& evaluation,
                                   GraphView view, const Theme& theme, const TextMeasurer& measurer,
                                   const MistakeMarks& mistake) {
  check_theme(theme);
  DisplayList list(theme.width, theme.height, theme.font, measurer);
  const Canvas canvas(list, theme.width, theme.height);
  canvas.fill_box({0, 0, theme.width, theme.height}, parse_color(theme.background));
  const double m = frame_margin(theme);
  const Box header{m, m, theme.width - 2 * m, canvas.measure("X", frame_header_style(theme)).h + 4};
  std::size_t pointers = 0;
  for (const GraphNode& n : graph.nodes()) pointers += n.type == GraphNodeType::use;
  const std::string summary =
      theme.language == "cs"
          ? "uzly: " + std::to_string(graph.size()) + ", ukazatele: " + std::to_string(pointers) +
                ", " + shapes_drawn_text(evaluation.drawables.size(), true)
          : std::to_string(graph.size()) + " nodes, " + std::to_string(pointers) +
                (pointers == 1 ? " pointer, " : " pointers, ") +
                shapes_drawn_text(evaluation.drawables.size(), false);
  // A grader's figure is titled by the exercise and the student.
  const std::string title = mistake_title(mistake, "");
  const bool legend = mistake.marks_anything();
  draw_header(
      canvas, theme, header,
      !title.empty() ? title
                     : escape_markup(graph.name().empty() ? tr(theme, "Scene graph", "Graf scény")
                                                          : valid_utf8(graph.name())),
      escape_markup(summary), legend ? "" : semantics_text(theme, evaluation.semantics),
      legend ? draw_mistake_legend(canvas, theme, mistake, header.right(), header.cy()).w : 0);
  canvas.rule(header.x, header.bottom() + 3, header.right(), header.bottom() + 3);
  const Box region{m, header.bottom() + 10, theme.width - 2 * m,
                   theme.height - m - header.bottom() - 10};
  switch (view) {
    case GraphView::graph:
      draw_graph_panel(canvas, theme, graph, region, 1, mistake.empty() ? nullptr : &mistake);
      break;
    case GraphView::scene:
      draw_evaluated_panel(canvas, theme, graph, evaluation, region);
      break;
    case GraphView::overview:
      draw_overview(canvas, theme, graph, evaluation, region, mistake.empty() ? nullptr : &mistake);
      break;
  }
  return list;
}

DisplayList draw_evaluation_step(const SceneGraph& graph, const Evaluation& evaluation,
                                 const EvaluationTrace& trace, int step, const Theme& theme,
                                 const TextMeasurer& measurer) {
  check_theme(theme);
  check_trace(trace);
  if (step < 0 || step >= static_cast<int>(trace.steps.size()))
    throw InputError("", "/steps",
                     "step " + std::to_string(step) + " is out of range: the trace has " +
                         std::to_string(trace.steps.size()) + " steps");
  DisplayList list(theme.width, theme.height, theme.font, measurer);
  const Canvas canvas(list, theme.width, theme.height);
  const FrameLayout layout = layout_frame(canvas, theme, graph, evaluation, trace);
  draw_frame(canvas, theme, graph, evaluation, trace, layout, step);
  return list;
}

DisplayList draw_evaluation(const SceneGraph& graph, const Evaluation& evaluation,
                            const EvaluationTrace& trace, const Theme& theme,
                            const TextMeasurer& measurer) {
  check_theme(theme);
  check_trace(trace);
  DisplayList list(theme.width, theme.height, theme.font, measurer);
  const Canvas canvas(list, theme.width, theme.height);
  const FrameLayout layout = layout_frame(canvas, theme, graph, evaluation, trace);
  for (int i = 0; i < static_cast<int>(trace.steps.size()); ++i) {
    if (i > 0) canvas.next_page();
    draw_frame(canvas, theme, graph, evaluation, trace, layout, i);
  }
  return list;
}

SceneGraphTask scenegraph_task_of(const std::string& kind) {
  if (kind == "scenegraph-build") return SceneGraphTask::build;
  if (kind == "scenegraph-pointers") return SceneGraphTask::pointers;
  if (kind == "scenegraph-order") return SceneGraphTask::order;
  throw InputError("", "/kind", "\"" + kind + "\" is no scene-graph exercise kind");
}

DisplayList draw_scenegraph_sheet(const SceneGraphSheet& sheet, const Theme& theme,
                                  const TextMeasurer& measurer) {
  check_theme(theme);
  const bool order = sheet.task_kind == SceneGraphTask::order;
  EvaluationTrace trace;
  const Evaluation evaluation = order ? evaluate(sheet.graph, trace) : evaluate(sheet.graph);

  DisplayList list(theme.width, theme.height, theme.font, measurer);
  const Canvas canvas(list, theme.width, theme.height);
  std::vector<std::vector<std::string>> rows;
  OrderPages pages;
  if (order) {
    rows = order_rows(theme, sheet.graph, evaluation, trace);
    pages = paginate_order(canvas, theme, rows, table_box(theme, table_top(canvas, theme)));
  }
  const int steps = rows.empty() ? 0 : static_cast<int>(rows.size()) - 1;
  const std::size_t solution_pages = 1 + (order ? pages.ranges.size() : 0);

  draw_task_page(canvas, theme, sheet, evaluation);
  for (std::size_t i = 0; i < solution_pages; ++i) {
    canvas.next_page();
    if (i == 0)
      draw_overview_solution(canvas, theme, sheet, evaluation, steps);
    else
      draw_order_page(canvas, theme, sheet, rows, pages, i - 1);
  }
  return list;
}

namespace detail {

std::string shapes_drawn_text(std::size_t count, bool czech) {
  const std::string n = std::to_string(count);
  if (!czech) return n + (count == 1 ? " shape drawn" : " shapes drawn");
  if (count == 1) return n + " vykreslená geometrie";
  if (count >= 2 && count <= 4) return n + " vykreslené geometrie";
  return n + " vykreslených geometrií";
}

}  // namespace detail

}  // namespace scenetree::render
