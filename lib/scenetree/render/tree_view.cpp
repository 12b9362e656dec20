// The tree diagram (a tidy layout: leaves left to right in order, every
// parent centred over its children; inner nodes as boxes, leaves as circles,
// as the lecture draws them) and the stack as a column of boxes.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include <scenetree/render/canvas.hpp>
#include <scenetree/render/panels.hpp>

namespace scenetree::render::detail {

namespace {

// Valid children of a node (ids in range, not the node itself).
std::vector<int> children_of(const TreeModel& tree, int id) {
  std::vector<int> out;
  const int n = static_cast<int>(tree.nodes.size());
  for (int c : tree.nodes[id].children) {
    if (c >= 0 && c < n && c != id) out.push_back(c);
  }
  return out;
}

// Depth of every node reached from the root by a walk that visits each node
// once (so a broken tree with cycles still ends); -1 when not reached.
std::vector<int> node_depths(const TreeModel& tree) {
  std::vector<int> depth(tree.nodes.size(), -1);
  if (tree.nodes.empty()) return depth;
  std::vector<int> todo{0};
  depth[0] = 0;
  while (!todo.empty()) {
    const int id = todo.back();
    todo.pop_back();
    for (int c : children_of(tree, id)) {
      if (depth[c] >= 0) continue;
      depth[c] = depth[id] + 1;
      todo.push_back(c);
    }
  }
  return depth;
}

std::string structure_title(const Theme& theme, StructureKind structure) {
  const Words& title = structure_facts(structure).title;
  return tr(theme, title.en.c_str(), title.cs.c_str());
}

// The stack position(s) of a node, 1 = bottom, as a badge text ("3", "1,3").
std::string stack_positions(const std::vector<int>& stack, int node) {
  std::string out;
  for (std::size_t i = 0; i < stack.size(); ++i) {
    if (stack[i] != node) continue;
    if (!out.empty()) out += ",";
    out += std::to_string(i + 1);
  }
  return out;
}

void draw_badge(const Canvas& canvas, const Theme& theme, const std::string& text, double x,
                double y, double size) {
  Drawing& pen = canvas.pen();
  TextStyle style;
  style.size = size * 0.62;
  style.bold = true;
  style.color = {1, 1, 1};
  const Box t = canvas.measure(text, style);
  const double h = size;
  const double w = std::max(h, t.w + size * 0.45);
  const Box box{x - w / 2, y - h / 2, w, h};
  canvas.rounded_box_path(box, h / 2);
  canvas.set_color(parse_color(theme.stack_marker));
  pen.fill_preserve();
  pen.set_color({1, 1, 1});
  pen.set_line_width(1.2);
  pen.stroke();
  canvas.draw_text(text, style, box.cx(), box.cy(), 0.5, 0.5);
}

// A node's shape: a box for an inner node, a circle (a stadium for long
// labels) for a leaf.
void node_path(const Canvas& canvas, bool leaf, const Box& b) {
  if (leaf)
    canvas.rounded_box_path(b, b.h / 2);
  else
    canvas.rounded_box_path(b, 2);
}

}  // namespace

std::string node_label(const TreeModel& tree, int node) {
  if (node < 0 || node >= static_cast<int>(tree.nodes.size())) return "?";
  const std::string& label = tree.nodes[node].label;
  return label.empty() ? std::to_string(node) : label;
}

double draw_panel_title(const Canvas& canvas, const Theme& theme, const std::string& title,
                        const Box& box) {
  TextStyle style;
  style.size = theme.font_size * 0.85;
  style.bold = true;
  style.color = mix(parse_color(theme.text), {1, 1, 1}, 0.35);
  const Box b = canvas.draw_text(escape_markup(title), style, box.x, box.y);
  return b.h + 4;
}

std::vector<double> layout_tree_x(const TreeModel& tree, const std::vector<double>& widths,
                                  double gap) {
  const int n = static_cast<int>(tree.nodes.size());
  std::vector<double> x(n, 0);
  if (n == 0) return x;
  std::vector<char> seen(n, 0);
  std::vector<char> placed(n, 0);
  double cursor = 0;
  bool first_leaf = true;
  // Post-order walk with an explicit stack: leaves get the next slot, a
  // parent the middle of its first and last child.
  struct Frame {
    int node;
    std::size_t next;
    std::vector<int> children;
  };
  std::vector<Frame> todo;
  todo.push_back({0, 0, children_of(tree, 0)});
  seen[0] = 1;
  while (!todo.empty()) {
    Frame& top = todo.back();
    if (top.next < top.children.size()) {
      const int c = top.children[top.next++];
      if (seen[c]) continue;
      seen[c] = 1;
      todo.push_back({c, 0, children_of(tree, c)});
      continue;
    }
    const int id = top.node;
    const double w = id < static_cast<int>(widths.size()) ? widths[id] : 0;
    double lo = 0, hi = 0;
    bool any = false;
    for (int c : top.children) {
      if (!placed[c]) continue;
      if (!any) lo = x[c];
      hi = x[c];
      any = true;
    }
    // A placed child belongs to this node only if this walk placed it here;
    // with the `seen` guard every child is placed once, by its first parent.
    if (any) {
      x[id] = (lo + hi) / 2;
    } else {
      if (!first_leaf) cursor += gap;
      first_leaf = false;
      x[id] = cursor + w / 2;
      cursor += w;
    }
    placed[id] = 1;
    todo.pop_back();
  }
  return x;
}

namespace {

TextStyle node_label_style(const Theme& theme) {
  TextStyle style;
  style.size = theme.font_size * 0.95;
  style.bold = true;
  style.color = parse_color(theme.text);
  return style;
}

// The diagram at full scale: the nodes' labels and widths, their x centres,
// and the extent of the whole.
struct FullScaleTree {
  double node_h = 0;
  std::vector<std::string> labels;
  std::vector<double> widths;
  std::vector<double> x;
  double min_x = 0;
  double total_w = 1;
};

FullScaleTree full_scale_tree(const Canvas& canvas, const Theme& theme, const TreeModel& tree,
                              const std::vector<int>& depth) {
  const int n = static_cast<int>(tree.nodes.size());
  const TextStyle label_style = node_label_style(theme);
  FullScaleTree out;
  out.node_h = theme.font_size * 2.0;
  out.widths.assign(n, out.node_h);
  out.labels.resize(n);
  for (int id = 0; id < n; ++id) {
    out.labels[id] = escape_markup(node_label(tree, id));
    const double tw = canvas.measure(out.labels[id], label_style).w;
    out.widths[id] = std::max(out.node_h, tw + (tree.nodes[id].is_leaf() ? 14 : 10));
  }
  const double gap = out.node_h * 0.5;
  out.x = layout_tree_x(tree, out.widths, gap);
  double max_x = 0;
  bool any = false;
  for (int id = 0; id < n; ++id) {
    if (depth[id] < 0) continue;
    const double l = out.x[id] - out.widths[id] / 2, r = out.x[id] + out.widths[id] / 2;
    out.min_x = any ? std::min(out.min_x, l) : l;
    max_x = any ? std::max(max_x, r) : r;
    any = true;
  }
  out.total_w = std::max(1.0, max_x - out.min_x);
  return out;
}

}  // namespace

double tree_panel_width(const Canvas& canvas, const Theme& theme, const TreeModel& tree) {
  if (tree.nodes.empty()) return 0;
  return full_scale_tree(canvas, theme, tree, node_depths(tree)).total_w + 8;
}

void draw_tree_panel(const Canvas& canvas, const Theme& theme, const TreeModel& tree,
                     const TreeMarks& marks, const Box& box) {
  const Group group(canvas, "tree");
  Drawing& pen = canvas.pen();
  pen.save();
  pen.rectangle(box.x, box.y, box.w, box.h);
  pen.clip();
  const double title_h =
      draw_panel_title(canvas, theme, structure_title(theme, tree.structure), box);
  const int n = static_cast<int>(tree.nodes.size());
  if (n == 0) {
    pen.restore();
    return;
  }

  const Rgb text = parse_color(theme.text);
  const Rgb black{0, 0, 0};
  const Rgb white{1, 1, 1};
  const std::vector<int> depth = node_depths(tree);
  const int levels = 1 + *std::max_element(depth.begin(), depth.end());

  // Sizes at full scale, then one factor so that the tree fits the panel.
  const TextStyle label_style = node_label_style(theme);
  TextStyle tag_style;
  tag_style.size = legible_size(theme, 0.72);
  tag_style.italic = true;
  const FullScaleTree full = full_scale_tree(canvas, theme, tree, depth);
  const double node_h = full.node_h;
  const std::vector<std::string>& labels = full.labels;
  const std::vector<double>& widths = full.widths;
  const std::vector<double>& x = full.x;
  const double min_x = full.min_x;
  const double total_w = full.total_w;

  const double badge = node_h * 0.62;
  const double tag_h = canvas.measure("far", tag_style).h + 2;
  // Room above for the badges, below for two lines of near/far tags.
  const Box area{box.x + 4, box.y + title_h + badge * 0.5 + 2, box.w - 8,
                 box.h - title_h - badge * 0.5 - 2 * tag_h - 6};
  const double min_level_gap = node_h * 0.8;
  const double need_h = levels * node_h + (levels - 1) * min_level_gap;
  const double s = std::clamp(std::min(area.w / total_w, area.h / need_h), 0.05, 1.4);
  const double nh = node_h * s;
  // A tree squeezed by its width still spreads over the height: levels stay
  // apart even when the nodes are small.
  const double level_h =
      levels > 1 ? std::min(std::max(nh, node_h) * 2.6, (area.h - nh) / (levels - 1)) : 0.0;
  const double tree_h = nh + level_h * (levels - 1);
  const double ox = area.x + (area.w - total_w * s) / 2 - min_x * s;
  const double oy = area.y + std::max(0.0, (area.h - tree_h) * 0.3);
  auto node_box = [&](int id) {
    const double w = widths[id] * s;
    return Box{ox + x[id] * s - w / 2, oy + depth[id] * level_h, w, nh};
  };

  // Edges first, under the nodes.
  canvas.set_color(parse_color(theme.cell_line));
  pen.set_line_width(std::max(0.6, 1.4 * s));
  for (int id = 0; id < n; ++id) {
    if (depth[id] < 0) continue;
    const Box p = node_box(id);
    for (int c : children_of(tree, id)) {
      if (depth[c] != depth[id] + 1) continue;
      const Box q = node_box(c);
      pen.move_to(p.cx(), p.bottom());
      pen.line_to(q.cx(), q.y);
    }
  }
  pen.stroke();

  const bool show_labels = label_style.size * s >= 4;
  TextStyle scaled_label = label_style;
  scaled_label.size = label_style.size * s;
  for (int id = 0; id < n; ++id) {
    if (depth[id] < 0) continue;
    const Box b = node_box(id);
    const bool leaf = tree.nodes[id].is_leaf();
    const bool done = id < static_cast<int>(marks.done_nodes.size()) && marks.done_nodes[id];
    const bool current =
        id == marks.current || std::find(marks.highlighted.begin(), marks.highlighted.end(), id) !=
                                   marks.highlighted.end();
    node_path(canvas, leaf, b);
    if (current)
      canvas.set_color(parse_color(theme.cell_current));
    else if (done)
      canvas.set_color(parse_color(theme.cell_done));
    else
      canvas.set_color(white);
    pen.fill_preserve();
    if (id == marks.result_leaf) {
      canvas.set_color(parse_color(theme.hit));
      pen.set_line_width(std::max(1.0, 3.2 * s));
    } else if (current) {
      canvas.set_color(mix(parse_color(theme.cell_current), black, 0.55));
      pen.set_line_width(std::max(1.0, 3.0 * s));
    } else {
      canvas.set_color(done ? mix(text, white, 0.45) : text);
      pen.set_line_width(std::max(0.6, 1.4 * s));
    }
    pen.stroke();
    if (show_labels) {
      TextStyle style = scaled_label;
      if (done && !current) style.color = mix(text, white, 0.45);
      canvas.draw_text(labels[id], style, b.cx(), b.cy(), 0.5, 0.5);
    }
  }

  // Near and far child of the inner step, tagged under the node; when the
  // two tags would touch (neighbouring leaves), the second goes a line lower.
  std::vector<Box> tags;
  for (auto [id, en, cs] : {std::tuple{marks.near_child, "near", "bližší"},
                            std::tuple{marks.far_child, "far", "vzdálenější"}}) {
    if (id < 0 || id >= n || depth[id] < 0) continue;
    const Box b = node_box(id);
    TextStyle style = tag_style;
    style.size = tag_style.size * std::clamp(s, 0.7, 1.0);
    style.color = mix(text, white, 0.2);
    style.halo = true;
    const Box size = canvas.measure(tr(theme, en, cs), style);
    // Centred under the node, but inside the panel ("vzdálenější" under a
    // node at its edge would be cut).
    const double x = std::max(box.x, std::min(b.cx() - size.w / 2, box.right() - size.w));
    Box t{x, b.bottom() + 1, size.w, size.h};
    for (const Box& other : tags) {
      if (t.x < other.right() + 4 && other.x < t.right() + 4 && t.y < other.bottom() &&
          other.y < t.bottom()) {
        t.y = other.bottom();
      }
    }
    canvas.draw_text(tr(theme, en, cs), style, t.x, t.y);
    tags.push_back(t);
  }

  // Stack positions as badges on the nodes' top-right corners.
  for (int id = 0; id < n; ++id) {
    if (depth[id] < 0) continue;
    const std::string pos = stack_positions(marks.stack, id);
    if (pos.empty()) continue;
    const Box b = node_box(id);
    const double size = badge * std::max(s, 0.6);
    // On a small diagram the badge would cover the label: it sits above the corner.
    const double lift = std::max(0.0, size * 0.5 - nh * 0.3);
    draw_badge(canvas, theme, pos, b.right() - nh * 0.08 + lift * 0.6, b.y + nh * 0.02 - lift,
               size);
  }
  pen.restore();
}

void draw_stack_panel(const Canvas& canvas, const Theme& theme, const TreeModel& tree,
                      const StackMarks& marks, const Box& box) {
  const Group group(canvas, "stack");
  Drawing& pen = canvas.pen();
  pen.save();
  pen.rectangle(box.x, box.y, box.w, box.h);
  pen.clip();
  const double title_h =
      draw_panel_title(canvas, theme, tr(theme, "Stack (1 = bottom)", "Zásobník (1 = dno)"), box);
  const Rgb text = parse_color(theme.text);
  const Rgb marker = parse_color(theme.stack_marker);
  const Rgb white{1, 1, 1};

  const Box area{box.x + 4, box.y + title_h + 2, box.w - 8, box.h - title_h - 4};
  if (marks.stack.empty()) {
    TextStyle style;
    style.size = theme.font_size;
    style.italic = true;
    style.color = mix(text, white, 0.35);
    canvas.draw_text(tr(theme, "(empty)", "(prázdný)"), style, area.x + 8, area.y + 4);
    pen.restore();
    return;
  }

  // The size of a box comes from the largest stack of the trace, so that
  // the boxes keep their size from frame to frame.
  const int capacity = std::max<int>({1, marks.max_size, static_cast<int>(marks.stack.size())});
  const double gap = 4;
  const double box_h = std::clamp((area.h - gap * (capacity - 1)) / capacity, theme.font_size * 1.3,
                                  theme.font_size * 2.1);
  const int fits = std::max(1, static_cast<int>((area.h + gap) / (box_h + gap)));
  const double box_w = std::min(area.w * 0.45, theme.font_size * 8);

  TextStyle label_style;
  label_style.size = std::min(theme.font_size * 1.05, box_h * 0.62);
  label_style.bold = true;
  label_style.color = text;
  TextStyle note_style;
  note_style.size = std::min(theme.font_size * 0.85, box_h * 0.55);
  note_style.color = marker;
  note_style.bold = true;

  const int count = static_cast<int>(marks.stack.size());
  // When the stack is taller than the panel, the top entries are shown.
  const int shown = count > fits ? fits - 1 : count;
  for (int k = 0; k < shown; ++k) {
    const int index = count - 1 - k;  // top of the stack first
    const int node = marks.stack[index];
    const Box b{area.x, area.y + k * (box_h + gap), box_w, box_h};
    canvas.rounded_box_path(b, 3);
    canvas.set_color(k == 0 ? mix(marker, white, 0.85) : white);
    pen.fill_preserve();
    canvas.set_color(marker);
    pen.set_line_width(k == 0 ? 2.2 : 1.3);
    pen.stroke();
    draw_badge(canvas, theme, std::to_string(index + 1), b.x + box_h * 0.5, b.cy(), box_h * 0.62);
    const bool leaf =
        node >= 0 && node < static_cast<int>(tree.nodes.size()) && tree.nodes[node].is_leaf();
    // The node's kind as in the diagram: a small box or circle around the label.
    const std::string label = escape_markup(node_label(tree, node));
    const Box t = canvas.measure(label, label_style);
    const double sh = box_h * 0.74;
    const double sw = std::max(sh, t.w + 10);
    const Box shape{b.x + box_h + (b.w - box_h - sw) / 2, b.cy() - sh / 2, sw, sh};
    node_path(canvas, leaf, shape);
    pen.set_color({1, 1, 1});
    pen.fill_preserve();
    canvas.set_color(text);
    pen.set_line_width(1.1);
    pen.stroke();
    canvas.draw_text(label, label_style, shape.cx(), shape.cy(), 0.5, 0.5);

    std::string note;
    if (k == 0) note = tr(theme, "\xE2\x86\x90 top", "\xE2\x86\x90 vrchol");
    const bool pushed =
        std::find(marks.pushed.begin(), marks.pushed.end(), node) != marks.pushed.end();
    if (pushed) {
      note += std::string(note.empty() ? "" : "  ") + tr(theme, "(new)", "(nový)");
    }
    if (!note.empty()) {
      // Smaller type when the note does not fit beside the box.
      TextStyle style = note_style;
      const double room = area.right() - b.right() - 8;
      const double w = canvas.measure(note, style).w;
      if (w > room && w > 0) style.size *= std::max(0.6, room / w);
      canvas.draw_text(note, style, b.right() + 8, b.cy(), 0, 0.5);
    }
  }
  if (shown < count) {
    TextStyle style = note_style;
    style.color = mix(text, white, 0.3);
    style.bold = false;
    const std::string more = "\xE2\x80\xA6 +" + std::to_string(count - shown);
    canvas.draw_text(more, style, area.x + box_w / 2, area.y + shown * (box_h + gap) + box_h / 2,
                     0.5, 0.5);
  }
  pen.restore();
}

}  // namespace scenetree::render::detail
