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
  // Its number legible at projector size, however small the diagram.
  size = std::max(size, minimum_text_size(theme.width) / 0.62);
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

namespace {

// A subtree's outline: the leftmost and rightmost extent of its nodes in
// every row from its root's row down, relative to its root's centre. Rows are
// a depth's nodes, and with leaf rows also the lower row of each depth (its
// leaves and the edges that cross it to the next depth).
struct Outline {
  int first_row = 0;
  std::vector<double> left, right;

  void add(int row, double l, double r) {
    const int i = row - first_row;
    if (i >= static_cast<int>(left.size())) {
      left.resize(i + 1, 1e300);
      right.resize(i + 1, -1e300);
    }
    left[i] = std::min(left[i], l);
    right[i] = std::max(right[i], r);
  }
  void merge(const Outline& o, double offset) {
    for (std::size_t i = 0; i < o.left.size(); ++i)
      if (o.left[i] <= o.right[i])
        add(o.first_row + static_cast<int>(i), o.left[i] + offset, o.right[i] + offset);
  }
  // How far right `o` must go to clear this outline by `gap` in every row
  // both have.
  double clearance(const Outline& o, double gap) const {
    double shift = -1e300;
    for (std::size_t i = 0; i < o.left.size(); ++i) {
      const int j = o.first_row + static_cast<int>(i) - first_row;
      if (j < 0 || j >= static_cast<int>(left.size())) continue;
      if (o.left[i] > o.right[i] || left[j] > right[j]) continue;
      shift = std::max(shift, right[j] + gap - o.left[i]);
    }
    return shift;
  }
};

}  // namespace

TreeLayout layout_tree(const TreeModel& tree, const std::vector<double>& widths, double gap,
                       bool leaf_rows) {
  const int n = static_cast<int>(tree.nodes.size());
  TreeLayout out;
  out.x.assign(n, 0);
  out.lower_row.assign(n, 0);
  if (n == 0) return out;
  const auto width = [&](int id) { return id < static_cast<int>(widths.size()) ? widths[id] : 0; };
  const int rows_per_depth = leaf_rows ? 2 : 1;

  // Post-order with an explicit stack (a broken tree may be deep or have
  // cycles: every node is laid out once, under the first parent reaching it).
  std::vector<char> seen(n, 0);
  std::vector<Outline> outline(n);
  std::vector<double> offset(n, 0);  // a child's centre relative to its parent's
  std::vector<std::vector<int>> kids(n);
  std::vector<int> depth(n, 0);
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
      kids[top.node].push_back(c);
      depth[c] = depth[top.node] + 1;
      todo.push_back({c, 0, children_of(tree, c)});
      continue;
    }
    const int id = top.node;
    todo.pop_back();
    const std::vector<int>& children = kids[id];
    const int row = depth[id] * rows_per_depth;
    // In a run of neighbouring leaves among the children, the inner ones go
    // a row down (the outer ones stay up): the edges to the lower leaves then
    // run steeply between the upper ones, never through them (a quadtree's
    // four leaves take three widths instead of four).
    if (leaf_rows) {
      std::size_t i = 0;
      while (i < children.size()) {
        std::size_t j = i;
        while (j < children.size() && kids[children[j]].empty() &&
               tree.nodes[children[j]].is_leaf())
          ++j;
        for (std::size_t k = i + 1; k + 1 < j; ++k) out.lower_row[children[k]] = 1;
        if (j - i == 2) out.lower_row[children[i + 1]] = 1;
        i = std::max(j, i + 1);
      }
    }
    // A lower leaf's outline is its own a row down.
    const auto outline_of = [&](int c) {
      if (!out.lower_row[c]) return outline[c];
      Outline lowered = outline[c];
      ++lowered.first_row;
      return lowered;
    };
    // The edge to a lower leaf crosses the upper row on its last half (the
    // levels are at least that far apart): where it passes, relative to the
    // parent's centre.
    const auto edge_span = [&](int c) {
      return std::pair{std::min(offset[c] * 0.5, offset[c]) - 1,
                       std::max(offset[c] * 0.5, offset[c]) + 1};
    };
    // Extra room before a child: where the edge to a lower leaf would run
    // through an upper sibling, the two move apart.
    std::vector<double> extra(children.size(), 0.0);
    double centre = 0;
    Outline together;
    for (int attempt = 0;; ++attempt) {
      together = Outline{};
      together.first_row = row + rows_per_depth;
      for (std::size_t i = 0; i < children.size(); ++i) {
        const int c = children[i];
        const Outline o = outline_of(c);
        offset[c] = 0;
        if (i > 0) {
          // Clear of the siblings before it in every row they share, and
          // never left of half a step from the one before (leaves in two
          // rows share no row with their neighbour, but keep the order).
          const int before = children[i - 1];
          const double half_step = (width(before) + width(c)) / 4 + gap;
          offset[c] = std::max(together.clearance(o, gap), offset[before] + half_step) + extra[i];
        }
        together.merge(o, offset[c]);
      }
      centre = children.empty() ? 0.0 : (offset[children.front()] + offset[children.back()]) / 2;
      // The first lower leaf whose edge runs through an upper sibling.
      std::size_t lower = 0, upper = 0;
      double overlap = 0;
      for (std::size_t i = 0; i < children.size() && overlap <= 0; ++i) {
        const int c = children[i];
        if (!out.lower_row[c]) continue;
        // Where its edge crosses the upper row (the parent is not yet at 0).
        const double half_way = centre + (offset[c] - centre) * 0.5;
        const double from = std::min(half_way, offset[c]) - 1;
        const double to = std::max(half_way, offset[c]) + 1;
        for (std::size_t j = 0; j < children.size() && overlap <= 0; ++j) {
          const int u = children[j];
          if (j == i || out.lower_row[u]) continue;
          const double l = offset[u] - width(u) / 2 - gap / 2,
                       r = offset[u] + width(u) / 2 + gap / 2;
          if (r <= from || l >= to) continue;
          lower = i;
          upper = j;
          overlap = j < i ? r - from : to - l;
        }
      }
      if (overlap <= 0) break;
      if (attempt < 16) {
        // Room between the two: the crossing shrinks by 3/4 of it (the
        // parent's centre moves half as far).
        extra[std::max(lower, upper)] += overlap / 0.75 + 0.5;
      } else {
        out.lower_row[children[lower]] = 0;  // still in the way: it goes up
      }
    }
    Outline mine;
    mine.first_row = row;
    mine.add(row, -width(id) / 2, width(id) / 2);
    if (!children.empty()) {
      for (int c : children) offset[c] -= centre;
      mine.merge(together, -centre);
      // The edges to the next depth cross the lower row: a neighbour's lower
      // leaf keeps clear of them.
      if (leaf_rows) {
        mine.add(row + 1, std::min(0.0, offset[children.front()]),
                 std::max(0.0, offset[children.back()]));
        // And a neighbour's node keeps clear of the edges to lower leaves.
        for (int c : children)
          if (out.lower_row[c]) {
            const auto [lo, hi] = edge_span(c);
            mine.add(row + 2, lo, hi);
          }
      }
    }
    outline[id] = std::move(mine);
    // A child's outline lives on in its parent's (a large tree keeps
    // memory in proportion to its depth, not to its size).
    for (int c : children) outline[c] = Outline{};
  }

  // Absolute centres, pre-order; then the leftmost edge to 0.
  std::vector<int> order{0};
  while (!order.empty()) {
    const int id = order.back();
    order.pop_back();
    for (int c : kids[id]) {
      out.x[c] = out.x[id] + offset[c];
      order.push_back(c);
    }
  }
  double min_left = 1e300;
  for (std::size_t i = 0; i < outline[0].left.size(); ++i)
    min_left = std::min(min_left, outline[0].left[i]);
  for (int id = 0; id < n; ++id)
    if (seen[id]) out.x[id] -= min_left;
  return out;
}

std::vector<double> layout_tree_x(const TreeModel& tree, const std::vector<double>& widths,
                                  double gap) {
  return layout_tree(tree, widths, gap, false).x;
}

namespace {

TextStyle node_label_style(const Theme& theme) {
  TextStyle style;
  style.size = theme.font_size * 0.95;
  style.bold = true;
  style.color = parse_color(theme.text);
  return style;
}

}  // namespace

// The diagram at full scale: the nodes' labels and widths, their x centres,
// and the extent of the whole.
struct FullScaleTree {
  double node_h = 0;
  std::vector<std::string> labels;
  std::vector<double> widths;
  std::vector<double> x;
  std::vector<char> lower_row;  ///< leaves set half a row lower (leaf rows)
  bool leaf_rows = false;
  double min_x = 0;
  double total_w = 1;
};

namespace {

FullScaleTree full_scale_tree(const Canvas& canvas, const Theme& theme, const TreeModel& tree,
                              const std::vector<int>& depth, bool leaf_rows, double gap_share) {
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
  const double gap = out.node_h * gap_share;
  TreeLayout layout = layout_tree(tree, out.widths, gap, leaf_rows);
  out.x = std::move(layout.x);
  out.lower_row = std::move(layout.lower_row);
  out.leaf_rows = leaf_rows;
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

// The layout rule's forms: the plain layout, the nodes closer together,
// and closer with the leaves in two rows.
enum TreeForm { kPlainForm = 0, kCloserForm = 1, kLeafRowsForm = 2 };

}  // namespace

struct TreeDiagramCache::Forms {
  std::vector<int> depth;
  std::optional<FullScaleTree> form[3];
};

TreeDiagramCache::TreeDiagramCache(const TreeModel& tree)
    : tree_(tree), forms_(std::make_unique<Forms>()) {
  forms_->depth = node_depths(tree);
}

TreeDiagramCache::~TreeDiagramCache() = default;

namespace {

// The cache's form, laid out the first time it is asked for.
const FullScaleTree& tree_form(const Canvas& canvas, const Theme& theme,
                               const TreeDiagramCache& cache, TreeForm which) {
  TreeDiagramCache::Forms& forms = cache.forms();
  std::optional<FullScaleTree>& form = forms.form[which];
  if (!form)
    form = full_scale_tree(canvas, theme, cache.tree(), forms.depth, which == kLeafRowsForm,
                           which == kPlainForm ? 0.5 : 0.2);
  return *form;
}

// The given cache when it holds this tree, else `local`, made for it.
const TreeDiagramCache& cache_for(const TreeModel& tree, const TreeDiagramCache* given,
                                  std::optional<TreeDiagramCache>& local) {
  if (given != nullptr && &given->tree() == &tree) return *given;
  return local.emplace(tree);
}

}  // namespace

double tree_legible_width(const Canvas& canvas, const Theme& theme, const TreeModel& tree,
                          const TreeDiagramCache* given) {
  if (tree.nodes.empty()) return 0;
  std::optional<TreeDiagramCache> local;
  const TreeDiagramCache& cache = cache_for(tree, given, local);
  const double shrink =
      std::min(1.0, minimum_text_size(theme.width) / node_label_style(theme).size);
  double narrowest = tree_form(canvas, theme, cache, kPlainForm).total_w;
  for (const TreeForm form : {kCloserForm, kLeafRowsForm})
    narrowest = std::min(narrowest, tree_form(canvas, theme, cache, form).total_w);
  return narrowest * shrink + 8;
}

double tree_panel_width(const Canvas& canvas, const Theme& theme, const TreeModel& tree,
                        const TreeDiagramCache* given) {
  if (tree.nodes.empty()) return 0;
  std::optional<TreeDiagramCache> local;
  return tree_form(canvas, theme, cache_for(tree, given, local), kPlainForm).total_w + 8;
}

void draw_tree_panel(const Canvas& canvas, const Theme& theme, const TreeModel& tree,
                     const TreeMarks& marks, const Box& box, const TreeDiagramCache* given) {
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
  const double badge = theme.font_size * 2.0 * 0.62;
  const double tag_h = canvas.measure("far", tag_style).h + 2;
  // Room above for the badges, below for two lines of near/far tags.
  const Box area{box.x + 4, box.y + title_h + badge * 0.5 + 2, box.w - 8,
                 box.h - title_h - badge * 0.5 - 2 * tag_h - 6};
  // The lower row of leaf rows sits this many node heights under its depth.
  constexpr double kLowerRow = 1.25;
  constexpr double kMinLevelGap = 0.5;
  constexpr double kMinLevelGapWithRows = 1.3;
  // The depths with leaves in a lower row: each takes a row more.
  const auto lowered_depths = [&](const FullScaleTree& t) {
    std::vector<char> lowered(levels, 0);
    for (std::size_t id = 0; id < t.lower_row.size(); ++id)
      if (t.lower_row[id] && depth[id] >= 0) lowered[depth[id]] = 1;
    return lowered;
  };
  const auto fit = [&](const FullScaleTree& t) {
    const double h = t.node_h;
    const std::vector<char> lowered = lowered_depths(t);
    // Leaves in two rows need levels further apart: the edges to the lower
    // row pass between the upper leaves, steep enough to clear them.
    const double gap = t.leaf_rows ? kMinLevelGapWithRows : kMinLevelGap;
    const double need_h = levels * h + (levels - 1) * gap * h +
                          std::count(lowered.begin(), lowered.end(), 1) * kLowerRow * h;
    return std::clamp(std::min(area.w / t.total_w, area.h / need_h), 0.05, 1.4);
  };
  // A tree too wide for its labels to stay legible sets neighbouring leaves
  // in two rows when that lets it grow: the layout rule for large diagrams.
  std::optional<TreeDiagramCache> local;
  const TreeDiagramCache& cache = cache_for(tree, given, local);
  const FullScaleTree* chosen = &tree_form(canvas, theme, cache, kPlainForm);
  double s = fit(*chosen);
  // First the nodes closer together, then the leaves in two rows.
  if (label_style.size * s < minimum_text_size(theme.width)) {
    for (const TreeForm form : {kCloserForm, kLeafRowsForm}) {
      const FullScaleTree& other = tree_form(canvas, theme, cache, form);
      const double s_other = fit(other);
      if (s_other > s * 1.02) {
        chosen = &other;
        s = s_other;
      }
      if (label_style.size * s >= minimum_text_size(theme.width)) break;
    }
  }
  const FullScaleTree& full = *chosen;
  const double node_h = full.node_h;
  const std::vector<std::string>& labels = full.labels;
  const std::vector<double>& widths = full.widths;
  const std::vector<double>& x = full.x;
  const double min_x = full.min_x;
  const double total_w = full.total_w;
  const double nh = node_h * s;
  const double row_h = kLowerRow * nh;
  const std::vector<char> lowered = lowered_depths(full);
  const double lower_rows = static_cast<double>(std::count(lowered.begin(), lowered.end(), 1));
  // A tree squeezed by its width still spreads over the height: levels stay
  // apart even when the nodes are small.
  const double level_h = levels > 1 ? std::min(std::max(nh, node_h) * (full.leaf_rows ? 3.0 : 2.6),
                                               (area.h - nh - lower_rows * row_h) / (levels - 1))
                                    : 0.0;
  // The top of every depth's row: a depth with a lower row pushes the rest down.
  std::vector<double> level_y(levels, 0);
  for (int d = 1; d < levels; ++d)
    level_y[d] = level_y[d - 1] + level_h + (lowered[d - 1] ? row_h : 0.0);
  const double tree_h = level_y[levels - 1] + nh + (lowered[levels - 1] ? row_h : 0.0);
  const double ox = area.x + (area.w - total_w * s) / 2 - min_x * s;
  const double oy = area.y + std::max(0.0, (area.h - tree_h) * 0.3);
  auto node_box = [&](int id) {
    const double w = widths[id] * s;
    return Box{ox + x[id] * s - w / 2, oy + level_y[depth[id]] + full.lower_row[id] * row_h, w, nh};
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

  // A grader's figure: the right nodes ringed dashed, the student's wrong
  // ones solid, a little outside the node so that its own outline shows.
  if (marks.mistake) {
    for (const bool is_wrong : {false, true}) {
      for (int id : is_wrong ? marks.mistake->wrong_nodes : marks.mistake->right_nodes) {
        if (id < 0 || id >= n || depth[id] < 0) continue;
        node_path(canvas, tree.nodes[id].is_leaf(), grow(node_box(id), std::max(2.0, 3.5 * s)));
        canvas.set_color(parse_color(is_wrong ? theme.mistake : theme.right));
        pen.set_dash(is_wrong ? std::vector<double>{} : std::vector<double>{5, 3});
        pen.set_line_width(std::max(1.6, 3.0 * s));
        pen.stroke();
      }
    }
    pen.set_dash({});
  }

  // Near and far child of the inner step, tagged beside the node: under a
  // leaf (nothing hangs below it), to the right or left of an inner node
  // (its edges leave from its bottom); the first place that covers no node
  // and no other tag, inside the panel.
  std::vector<Box> tags;
  const auto covers = [&](const Box& t, int self) {
    const auto hit = [&](const Box& o) {
      return t.x < o.right() + 2 && o.x < t.right() + 2 && t.y < o.bottom() && o.y < t.bottom();
    };
    for (const Box& other : tags)
      if (hit(other)) return true;
    for (int other = 0; other < n; ++other)
      if (other != self && depth[other] >= 0 && hit(node_box(other))) return true;
    return t.x < box.x || t.right() > box.right();
  };
  for (auto [id, en, cs] : {std::tuple{marks.near_child, "near", "bližší"},
                            std::tuple{marks.far_child, "far", "vzdálenější"}}) {
    if (id < 0 || id >= n || depth[id] < 0) continue;
    const Box b = node_box(id);
    TextStyle style = tag_style;
    style.color = mix(text, white, 0.2);
    style.halo = true;
    const Box size = canvas.measure(tr(theme, en, cs), style);
    const Box below{std::max(box.x, std::min(b.cx() - size.w / 2, box.right() - size.w)),
                    b.bottom() + 1, size.w, size.h};
    const Box right{b.right() + 3, b.cy() - size.h / 2, size.w, size.h};
    const Box left{b.x - 3 - size.w, b.cy() - size.h / 2, size.w, size.h};
    const std::vector<Box> places = tree.nodes[id].is_leaf() ? std::vector<Box>{below, right, left}
                                                             : std::vector<Box>{right, left, below};
    Box t = places.front();
    bool free = false;
    for (const Box& place : places)
      if (!covers(place, id)) {
        t = place;
        free = true;
        break;
      }
    // Nowhere free: under the node, a line lower for each tag in the way.
    if (!free) {
      t = below;
      for (const Box& other : tags)
        if (t.x < other.right() + 4 && other.x < t.right() + 4 && t.y < other.bottom() &&
            other.y < t.bottom())
          t.y = other.bottom();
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
  // Never so small that the label inside falls below the legible size (a
  // stack taller than the panel shows its top entries).
  const double smallest = std::max(theme.font_size * 1.3, minimum_text_size(theme.width) / 0.62);
  const double box_h = std::clamp((area.h - gap * (capacity - 1)) / capacity, smallest,
                                  std::max(smallest, theme.font_size * 2.1));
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
    // A grader's figure: a stack entry the student wrote wrongly in the
    // mistake's colour.
    const bool wrong = marks.mistake && std::find(marks.mistake->wrong_stack.begin(),
                                                  marks.mistake->wrong_stack.end(),
                                                  index) != marks.mistake->wrong_stack.end();
    canvas.set_color(wrong ? parse_color(theme.mistake) : marker);
    pen.set_line_width(wrong ? 3.2 : k == 0 ? 2.2 : 1.3);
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
