// The scene panel: the world (y up) fitted into a box, the cells of the tree
// as their cuts, the objects with their ids, the ray, and the lecture's
// points P_N, P_F and P of the step being shown.
#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <numbers>

#include <scenetree/render/canvas.hpp>
#include <scenetree/render/panels.hpp>

namespace scenetree::render::detail {

double nice_step(double range, int target) {
  const double raw = range / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * magnitude >= raw) return m * magnitude;
  }
  return 10 * magnitude;
}

namespace {

constexpr double kPad = 10;  // page space around the world, for labels at its edge

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

bool finite_rect(const Rect& r) {
  return std::isfinite(r.min.x) && std::isfinite(r.min.y) && std::isfinite(r.max.x) &&
         std::isfinite(r.max.y) && r.min.x <= r.max.x && r.min.y <= r.max.y;
}

// Everything the panel must show: bounds, tree bounds, objects, ray origins.
Rect view_world(const Scene& scene, const SceneMarks& marks) {
  Rect world = scene.bounds;
  bool have = finite_rect(world);
  auto add = [&](const Rect& r) {
    if (!finite_rect(r)) return;
    world = have ? world.united(r) : r;
    have = true;
  };
  if (marks.tree && !marks.tree->nodes.empty()) add(marks.tree->bounds);
  for (const SceneObject& object : scene.objects) add(bounds(object.shape));
  for (const Ray& ray : marks.rays) add(Rect{ray.origin, ray.origin});
  if (marks.query_point) add(Rect{*marks.query_point, *marks.query_point});
  if (!have) world = {{0, 0}, {1, 1}};
  // A world without width or height still gets a square of room.
  const double size = std::max({world.width(), world.height(), 1e-9});
  if (world.width() < size * 1e-3) {
    world.min.x -= size / 2;
    world.max.x += size / 2;
  }
  if (world.height() < size * 1e-3) {
    world.min.y -= size / 2;
    world.max.y += size / 2;
  }
  return world;
}

// The rectangle the cells and the ray are clipped to.
Rect scene_frame(const Scene& scene, const SceneMarks& marks) {
  if (marks.tree && !marks.tree->nodes.empty() && finite_rect(marks.tree->bounds)) {
    return marks.tree->bounds;
  }
  return scene.bounds;
}

std::string tick_text(double value, double step, bool czech) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return captions::number(std::abs(value) < step * 1e-6 ? 0.0 : value, czech, decimals);
}

std::vector<double> ticks(double lo, double hi) {
  std::vector<double> out;
  if (!(hi > lo) || !std::isfinite(hi - lo)) return out;
  const double step = nice_step(hi - lo, 8);
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9 && out.size() < 64;
       v += step) {
    out.push_back(v);
  }
  return out;
}

struct TickMargins {
  double left = 0;
  double bottom = 0;
};

TickMargins tick_margins(const Canvas& canvas, const Theme& theme, const Rect& frame) {
  if (!theme.show_grid_labels) return {};
  TextStyle style;
  style.size = legible_size(theme, 0.72);
  double widest = 0;
  const auto ys = ticks(frame.min.y, frame.max.y);
  const double step = ys.size() > 1 ? ys[1] - ys[0] : 1;
  for (double y : ys)
    widest = std::max(widest, canvas.measure(tick_text(y, step, theme.language == "cs"), style).w);
  const double height = canvas.measure("0", style).h;
  return {widest + 7, height + 5};
}

// Labels find a free spot among candidates, so that they do not cover each other.
class Placer {
 public:
  explicit Placer(Box area) : area_(area) {
    if (finite_box(area)) {
      origin_ = {area.x, area.y};
      if (const double side = std::max(area.w, area.h); side > 0) cell_ = side / kCells;
    }
  }

  void reserve(const Box& box) { add(box); }

  // Candidates are anchor points with the text's anchor fractions; returns
  // the first free one, or else the one that covers the least.
  struct Spot {
    double x, y, ax, ay;
  };
  Box place(double w, double h, const std::vector<Spot>& spots) {
    Box best{};
    double best_cost = 0;
    for (std::size_t i = 0; i < spots.size(); ++i) {
      const Box b{spots[i].x - spots[i].ax * w, spots[i].y - spots[i].ay * h, w, h};
      const double c = cost(b);
      if (c == 0) {
        best = b;
        break;
      }
      // Later candidates must be clearly better to win over earlier ones.
      if (i == 0 || c < best_cost * 0.8) {
        best = b;
        best_cost = c;
      }
    }
    add(best);
    return best;
  }

 private:
  // The boxes taken are kept in buckets of a grid over the area, so that a
  // candidate meets only its neighbours (a scene of 1,000 bodies has 1,000
  // labels). A box beyond the grid counts in its border cells.
  static constexpr int kCells = 32;

  static double overlap(const Box& a, const Box& b) {
    const double w = std::min(a.right(), b.right()) - std::max(a.x, b.x);
    const double h = std::min(a.bottom(), b.bottom()) - std::max(a.y, b.y);
    return w > 0 && h > 0 ? w * h : 0;
  }
  static bool finite_box(const Box& b) {
    return std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.w) && std::isfinite(b.h);
  }
  int cell_of(double v, double from) const {
    const double c = std::floor((v - from) / cell_);
    return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(kCells - 1)));
  }
  struct CellRange {
    int x0, x1, y0, y1;
  };
  CellRange cells_of(const Box& b) const {
    return {cell_of(b.x, origin_.x), cell_of(b.right(), origin_.x), cell_of(b.y, origin_.y),
            cell_of(b.bottom(), origin_.y)};
  }
  void add(const Box& box) {
    const int index = static_cast<int>(taken_.size());
    taken_.push_back(box);
    if (!finite_box(box)) {
      anywhere_.push_back(index);
      return;
    }
    const CellRange r = cells_of(box);
    for (int y = r.y0; y <= r.y1; ++y)
      for (int x = r.x0; x <= r.x1; ++x) buckets_[y * kCells + x].push_back(index);
  }
  // The area covered of other labels, plus the area outside the panel
  // (worse). The overlaps are added in the order the boxes were taken, as
  // if every box were visited: the same sum to the last bit.
  double cost(const Box& b) const {
    double c = 3 * (b.w * b.h - overlap(b, area_));
    if (!finite_box(b)) {
      for (const Box& t : taken_) c += overlap(b, t);
      return c;
    }
    // The buckets' lists are in the order taken: their union, merged, is too.
    near_.assign(anywhere_.begin(), anywhere_.end());
    const CellRange r = cells_of(b);
    for (int y = r.y0; y <= r.y1; ++y)
      for (int x = r.x0; x <= r.x1; ++x) {
        const std::vector<int>& bucket = buckets_[y * kCells + x];
        merged_.clear();
        std::set_union(near_.begin(), near_.end(), bucket.begin(), bucket.end(),
                       std::back_inserter(merged_));
        near_.swap(merged_);
      }
    for (const int i : near_) c += overlap(b, taken_[static_cast<std::size_t>(i)]);
    return c;
  }

  Box area_;
  Vec2 origin_;  ///< the grid's corner and its cells' side, in page units
  double cell_ = 1;
  std::vector<Box> taken_;
  std::array<std::vector<int>, kCells * kCells> buckets_;
  std::vector<int> anywhere_;               ///< boxes with a coordinate that is not finite
  mutable std::vector<int> near_, merged_;  ///< scratch of cost()
};

void shape_path(Drawing& pen, const WorldView& v, const Shape& shape) {
  std::visit(Overloaded{
                 [&](const Rect& r) {
                   pen.rectangle(v.px(r.min.x), v.py(r.max.y), r.width() * v.scale,
                                 r.height() * v.scale);
                 },
                 [&](const Circle& c) {
                   pen.new_sub_path();
                   pen.arc(v.px(c.center.x), v.py(c.center.y), std::max(0.0, c.radius) * v.scale, 0,
                           2 * std::numbers::pi);
                   pen.close_path();
                 },
                 [&](const Polygon& p) {
                   for (std::size_t i = 0; i < p.points.size(); ++i) {
                     const double x = v.px(p.points[i].x);
                     const double y = v.py(p.points[i].y);
                     if (i == 0)
                       pen.move_to(x, y);
                     else
                       pen.line_to(x, y);
                   }
                   if (!p.points.empty()) pen.close_path();
                 },
                 [&](const Segment& s) {
                   pen.move_to(v.px(s.a.x), v.py(s.a.y));
                   pen.line_to(v.px(s.b.x), v.py(s.b.y));
                 },
             },
             shape);
}

bool is_segment(const Shape& shape) {
  return std::holds_alternative<Segment>(shape);
}

// Where the id goes: the middle of the shape (a polygon's area centroid).
Vec2 label_point(const Shape& shape) {
  if (const auto* p = std::get_if<Polygon>(&shape)) {
    const double a = signed_area(p->points);
    if (std::abs(a) > 1e-12 && p->points.size() >= 3) {
      Vec2 c;
      for (std::size_t i = 0, j = p->points.size() - 1; i < p->points.size(); j = i++) {
        const Vec2 pj = p->points[j];
        const Vec2 pi = p->points[i];
        const double k = cross(pj, pi);
        c = c + (pj + pi) * k;
      }
      return c * (1.0 / (6 * a));
    }
  }
  if (const auto* s = std::get_if<Segment>(&shape)) return (s->a + s->b) * 0.5;
  if (const auto* c = std::get_if<Circle>(&shape)) return c->center;
  return bounds(shape).center();
}

Box page_box_of(const WorldView& v, const Rect& r) {
  return {v.px(r.min.x), v.py(r.max.y), r.width() * v.scale, r.height() * v.scale};
}

// A BSP node's convex region as a path.
void region_path(Drawing& pen, const WorldView& v, const std::vector<Vec2>& region) {
  for (std::size_t i = 0; i < region.size(); ++i) {
    const double x = v.px(region[i].x), y = v.py(region[i].y);
    if (i == 0)
      pen.move_to(x, y);
    else
      pen.line_to(x, y);
  }
  pen.close_path();
}

// The part of a BSP node's line inside its region: where the region's edges
// change sides. Nothing when the line misses the region.
std::optional<Segment> line_in_region(const LineSplit& line, const std::vector<Vec2>& region) {
  std::vector<Vec2> points;
  for (std::size_t i = 0; i < region.size(); ++i) {
    const Vec2 a = region[i];
    const Vec2 b = region[(i + 1) % region.size()];
    const double sa = line.side(a);
    const double sb = line.side(b);
    if (sa == 0) points.push_back(a);
    if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) points.push_back(a + (b - a) * (sa / (sa - sb)));
  }
  if (points.size() < 2) return std::nullopt;
  // The two extremes along the line's direction (-b, a).
  const Vec2 dir{-line.b, line.a};
  auto lo = points.front(), hi = points.front();
  for (const Vec2 p : points) {
    if (dot(p, dir) < dot(lo, dir)) lo = p;
    if (dot(p, dir) > dot(hi, dir)) hi = p;
  }
  return Segment{lo, hi};
}

// A unit vector across the ray on the page, on its upper side (or right of
// a vertical ray): labels of P_N and P_F go there, the label of P opposite.
Vec2 upper_normal(Vec2 page_dir) {
  Vec2 n{page_dir.y, -page_dir.x};
  if (n.y > 1e-6 || (std::abs(n.y) <= 1e-6 && n.x < 0)) n = -n;
  return n;
}

void draw_dot(const Canvas& canvas, double x, double y, double r, Rgb fill) {
  Drawing& pen = canvas.pen();
  pen.new_sub_path();
  pen.arc(x, y, r, 0, 2 * std::numbers::pi);
  canvas.set_color(fill);
  pen.fill_preserve();
  pen.set_color({1, 1, 1});
  pen.set_line_width(1.5);
  pen.stroke();
}

// A small tag in a white rounded box with a coloured border.
void draw_tag(const Canvas& canvas, const std::string& markup, const TextStyle& style,
              const Box& box, Rgb border) {
  Drawing& pen = canvas.pen();
  canvas.rounded_box_path(box, 3);
  pen.set_color({1, 1, 1}, 0.92);
  pen.fill_preserve();
  canvas.set_color(border);
  pen.set_line_width(1.3);
  pen.stroke();
  canvas.draw_text(markup, style, box.cx(), box.cy(), 0.5, 0.5);
}

}  // namespace

WorldView fit_world(const Rect& world, const Box& box) {
  WorldView v;
  v.world = world;
  const double w = std::max(world.width(), 1e-12);
  const double h = std::max(world.height(), 1e-12);
  v.scale = std::max(0.0, std::min(box.w / w, box.h / h));
  if (!std::isfinite(v.scale)) v.scale = 0;
  v.left = box.x + (box.w - w * v.scale) / 2;
  v.top = box.y + (box.h - h * v.scale) / 2;
  return v;
}

namespace {

// The world fitted into the panel, leaving room for the tick labels.
WorldView panel_view(const Canvas& canvas, const Theme& theme, const Scene& scene,
                     const SceneMarks& marks, const Box& box) {
  const Rect world = view_world(scene, marks);
  const TickMargins m = tick_margins(canvas, theme, scene_frame(scene, marks));
  const Box inner{box.x + kPad + m.left, box.y + kPad, std::max(1.0, box.w - 2 * kPad - m.left),
                  std::max(1.0, box.h - 2 * kPad - m.bottom)};
  WorldView v = fit_world(world, inner);
  // Keep the drawing at the panel's top-left; frame.cpp gives the rest away.
  v.left = inner.x;
  v.top = inner.y;
  return v;
}

}  // namespace

LevelStyle level_style(const Theme& theme, int depth) {
  static const Rgb kLevelColors[] = {{0.42, 0.24, 0.60}, {0.55, 0.34, 0.16}, {0.10, 0.40, 0.42}};
  LevelStyle out;
  const int d = std::max(0, depth);
  out.color = d == 0 ? parse_color(theme.cell_line) : kLevelColors[(d - 1) % 3];
  out.width = std::max(0.9, 2.0 - 0.25 * d);
  out.dashed = d >= 4;
  return out;
}

std::vector<int> subtree_heights(const TreeModel& tree) {
  const int n = static_cast<int>(tree.nodes.size());
  std::vector<int> height(n, 0);
  if (n == 0) return height;
  // Post-order with an explicit stack; a node is entered once.
  std::vector<char> seen(n, 0);
  std::vector<std::pair<int, std::size_t>> todo{{0, 0}};
  seen[0] = 1;
  while (!todo.empty()) {
    auto& [id, next] = todo.back();
    const std::vector<int>& children = tree.nodes[id].children;
    if (next < children.size()) {
      const int c = children[next++];
      if (c < 0 || c >= n || seen[c]) continue;
      seen[c] = 1;
      todo.push_back({c, 0});
      continue;
    }
    const int done = id;
    todo.pop_back();
    if (!todo.empty())
      height[todo.back().first] = std::max(height[todo.back().first], height[done] + 1);
  }
  return height;
}

Box scene_panel_extent(const Canvas& canvas, const Theme& theme, const Scene& scene,
                       const SceneMarks& marks, const Box& box) {
  const WorldView v = panel_view(canvas, theme, scene, marks, box);
  const Box world = v.page_box();
  const TickMargins m = tick_margins(canvas, theme, scene_frame(scene, marks));
  return {box.x, box.y, std::min(box.w, world.right() - box.x + kPad),
          std::min(box.h, world.bottom() - box.y + kPad + m.bottom)};
}

WorldView scene_panel_view(const Canvas& canvas, const Theme& theme, const Scene& scene,
                           const SceneMarks& marks, const Box& box) {
  return panel_view(canvas, theme, scene, marks, box);
}

void draw_scene_panel(const Canvas& canvas, const Theme& theme, const Scene& scene,
                      const SceneMarks& marks, const Box& box) {
  const Group group(canvas, "scene");
  Drawing& pen = canvas.pen();
  const WorldView v = panel_view(canvas, theme, scene, marks, box);
  if (v.scale <= 0) return;
  const Rect frame = scene_frame(scene, marks);

  const Rgb text = parse_color(theme.text);
  const Rgb cell_line = parse_color(theme.cell_line);
  const Rgb cell_current = parse_color(theme.cell_current);
  const Rgb object_fill = parse_color(theme.object_fill);
  const Rgb object_line = parse_color(theme.object_line);
  const Rgb ray_color = parse_color(theme.ray);
  const Rgb hit = parse_color(theme.hit);
  const Rgb miss = parse_color(theme.miss);
  const Rgb split_point = parse_color(theme.split_point);
  const Rgb black{0, 0, 0};

  pen.save();
  pen.rectangle(box.x, box.y, box.w, box.h);
  pen.clip();

  // Tick labels along the bottom and the left of the scene's frame; labels
  // placed later keep clear of them.
  std::vector<Box> tick_boxes;
  if (theme.show_grid_labels && finite_rect(frame)) {
    const bool cs = theme.language == "cs";
    TextStyle style;
    style.size = legible_size(theme, 0.72);
    style.color = mix(text, {1, 1, 1}, 0.35);
    const Box fb = page_box_of(v, frame);
    pen.set_line_width(0.8);
    const auto xs = ticks(frame.min.x, frame.max.x);
    for (double x : xs) {
      canvas.set_color(cell_line);
      pen.move_to(v.px(x), fb.bottom());
      pen.line_to(v.px(x), fb.bottom() + 3);
      pen.stroke();
      tick_boxes.push_back(canvas.draw_text(tick_text(x, xs.size() > 1 ? xs[1] - xs[0] : 1, cs),
                                            style, v.px(x), fb.bottom() + 4, 0.5, 0));
    }
    const auto ys = ticks(frame.min.y, frame.max.y);
    for (double y : ys) {
      canvas.set_color(cell_line);
      pen.move_to(fb.x, v.py(y));
      pen.line_to(fb.x - 3, v.py(y));
      pen.stroke();
      tick_boxes.push_back(canvas.draw_text(tick_text(y, ys.size() > 1 ? ys[1] - ys[0] : 1, cs),
                                            style, fb.x - 5, v.py(y), 1, 0.5));
    }
  }

  // Cells: the ones processed before faded, the current one highlighted.
  const TreeModel* tree = marks.tree;
  const int node_count = tree ? static_cast<int>(tree->nodes.size()) : 0;
  auto valid_node = [&](int id) { return id >= 0 && id < node_count; };
  // A circle or OBB hierarchy's node is its volume: the path of it.
  auto volume_path = [&](const TreeNode& node) {
    if (node.circle) {
      const double r =
          std::abs(v.px(node.circle->center.x + node.circle->radius) - v.px(node.circle->center.x));
      pen.new_sub_path();
      pen.arc(v.px(node.circle->center.x), v.py(node.circle->center.y), r, 0,
              2 * 3.14159265358979323846);
      pen.close_path();
    } else if (node.obb) {
      const auto corners = node.obb->corners();
      pen.move_to(v.px(corners[0].x), v.py(corners[0].y));
      for (int k = 1; k < 4; ++k) pen.line_to(v.px(corners[k].x), v.py(corners[k].y));
      pen.close_path();
    } else if (node.kdop && node.kdop->polygon().size() >= 3) {
      region_path(pen, v, node.kdop->polygon());
    } else {
      const Box b = page_box_of(v, node.cell);
      pen.rectangle(b.x, b.y, b.w, b.h);
    }
  };
  // A cell is its rectangle, or a BSP node's convex region.
  auto fill_cell = [&](const TreeNode& node, Rgb color, double alpha) {
    if (node.circle || node.obb || node.kdop) {
      volume_path(node);
      canvas.set_color(color, alpha);
      pen.fill();
    } else if (node.region.size() >= 3) {
      region_path(pen, v, node.region);
      canvas.set_color(color, alpha);
      pen.fill();
    } else {
      canvas.fill_box(page_box_of(v, node.cell), color, alpha);
    }
  };
  for (int id = 0; id < node_count; ++id) {
    if (id < static_cast<int>(marks.done_nodes.size()) && marks.done_nodes[id])
      fill_cell(tree->nodes[id], parse_color(theme.cell_done), 1);
  }
  if (valid_node(marks.current_node))
    fill_cell(tree->nodes[marks.current_node], cell_current, 0.45);
  // A point query: every cell (box) that holds the point, lightly; nested
  // boxes add up, so the deeper the darker.
  for (int id : marks.entered_nodes)
    if (valid_node(id)) fill_cell(tree->nodes[id], cell_current, 0.3);

  // The cuts, each clipped to its node's cell; cells of other structures as outlines.
  auto cut_line = [&](const TreeNode& node) {
    const Rect& c = node.cell;
    if (node.line) {
      if (const auto seg = line_in_region(*node.line, node.region)) {
        pen.move_to(v.px(seg->a.x), v.py(seg->a.y));
        pen.line_to(v.px(seg->b.x), v.py(seg->b.y));
      }
    } else if (node.split->axis == 0) {
      pen.move_to(v.px(node.split->at), v.py(c.min.y));
      pen.line_to(v.px(node.split->at), v.py(c.max.y));
    } else {
      pen.move_to(v.px(c.min.x), v.py(node.split->at));
      pen.line_to(v.px(c.max.x), v.py(node.split->at));
    }
  };
  canvas.set_color(cell_line);
  pen.set_line_width(1.3);
  const bool hierarchy = tree != nullptr && structure_facts(tree->structure).bounding_volumes;
  const std::vector<int> heights = hierarchy ? subtree_heights(*tree) : std::vector<int>{};
  const auto nesting_margin = [&](int id) {
    return id < static_cast<int>(heights.size()) ? 1.2 * heights[id] : 0.0;
  };
  for (int id = 0; id < node_count; ++id) {
    const TreeNode& node = tree->nodes[id];
    if ((node.split || node.line) && !node.is_leaf())
      cut_line(node);
    else if (!hierarchy && (id > 0 || node.circle || node.obb || node.kdop) && !node.split &&
             node.region.empty())
      volume_path(node);
  }
  pen.stroke();
  // A hierarchy's volumes nest and share edges: each depth has its colour
  // and line (level_style), and a box is drawn a little outside its
  // children's, so that an edge shared by a parent and its child shows both.
  if (hierarchy) {
    for (int id = 0; id < node_count; ++id) {
      const TreeNode& node = tree->nodes[id];
      if (node.split || !node.region.empty()) continue;
      const LevelStyle level = level_style(theme, node.depth);
      canvas.set_color(level.color);
      pen.set_line_width(level.width);
      if (level.dashed) pen.set_dash(std::array{5.0, 3.0});
      if (node.circle || node.obb || node.kdop) {
        volume_path(node);
      } else {
        const Box b = grow(page_box_of(v, node.cell), nesting_margin(id));
        pen.rectangle(b.x, b.y, b.w, b.h);
      }
      pen.stroke();
      if (level.dashed) pen.set_dash({});
    }
  }

  // The scene's frame.
  if (finite_rect(frame)) canvas.stroke_box(page_box_of(v, frame), cell_line, 1.6);

  // Objects: filled, outlined.
  for (const SceneObject& object : scene.objects) {
    shape_path(pen, v, object.shape);
    if (is_segment(object.shape)) {
      canvas.set_color(object_line);
      pen.set_line_width(3.2);
      pen.stroke();
    } else {
      canvas.set_color(object_fill, 0.6);
      pen.fill_preserve();
      canvas.set_color(object_line);
      pen.set_line_width(1.5);
      pen.stroke();
    }
  }

  // The current cell's outline and cut, over the objects.
  if (valid_node(marks.current_node)) {
    const TreeNode& node = tree->nodes[marks.current_node];
    if (node.region.size() >= 3 || node.circle || node.obb || node.kdop) {
      if (node.circle || node.obb || node.kdop)
        volume_path(node);
      else
        region_path(pen, v, node.region);
      canvas.set_color(mix(cell_current, black, 0.45));
      pen.set_line_width(2.6);
      pen.stroke();
    } else {
      canvas.stroke_box(page_box_of(v, node.cell), mix(cell_current, black, 0.45), 2.6);
    }
    if ((node.split || node.line) && !node.is_leaf()) {
      cut_line(node);
      canvas.set_color(mix(cell_line, black, 0.5));
      pen.set_line_width(3.2);
      pen.stroke();
    }
  }

  // A BVH node opened: its children's boxes in the colour of their test,
  // a missed one dashed; a pruned box dashed and grey.
  const double box_dash[] = {6, 4};
  for (const BvhBoxTest& test : marks.box_tests) {
    if (!valid_node(test.node)) continue;
    volume_path(tree->nodes[test.node]);
    canvas.set_color(test.hit ? hit : miss);
    pen.set_line_width(test.hit ? 2.6 : 2.2);
    if (!test.hit) pen.set_dash(box_dash);
    pen.stroke();
    pen.set_dash({});
  }
  if (marks.pruned && valid_node(marks.current_node)) {
    volume_path(tree->nodes[marks.current_node]);
    canvas.set_color(parse_color(theme.cell_done), 0.7);
    pen.fill_preserve();
    canvas.set_color(mix(cell_line, black, 0.3));
    pen.set_line_width(2.4);
    pen.set_dash(box_dash);
    pen.stroke();
    pen.set_dash({});
  }

  // The tested objects, outlined in the colour of their answer.
  const int object_count = static_cast<int>(scene.objects.size());
  for (const ObjectTest& test : marks.tested) {
    if (test.object < 0 || test.object >= object_count) continue;
    shape_path(pen, v, scene.objects[test.object].shape);
    canvas.set_color(test.hit ? hit : miss);
    pen.set_line_width(is_segment(scene.objects[test.object].shape) ? 5 : 3.6);
    pen.stroke();
  }
  const bool result_shown = marks.final_result && marks.best.hit() && marks.best.object >= 0 &&
                            marks.best.object < object_count;
  if (result_shown) {
    shape_path(pen, v, scene.objects[marks.best.object].shape);
    canvas.set_color(hit);
    pen.set_line_width(4.5);
    pen.stroke();
  }

  // Where the rays run on the page, and the points to mark: all known before
  // any label is placed, so that labels keep clear of them.
  struct PageRay {
    std::size_t index;
    Ray ray;
    double t_end;
    Vec2 a, b;   // page points of the origin and of the end
    Vec2 dir;    // unit page direction
    double len;  // page length
  };
  std::vector<PageRay> rays;
  for (std::size_t r = 0; r < marks.rays.size(); ++r) {
    const Ray& ray = marks.rays[r];
    if (length(ray.direction) == 0) continue;
    const Rect view_rect = v.world;
    double t_end = 0;
    if (auto in = clip_ray(ray, frame); in && in->t_exit > 0)
      t_end = in->t_exit;
    else if (auto all = clip_ray(ray, view_rect); all && all->t_exit > 0)
      t_end = all->t_exit;
    else
      t_end = 0.15 * length(view_rect.max - view_rect.min) / length(ray.direction);
    const Vec2 end = ray.at(t_end);
    PageRay pr{r,  ray, t_end, {v.px(ray.origin.x), v.py(ray.origin.y)}, {v.px(end.x), v.py(end.y)},
               {}, 0};
    pr.len = length(pr.b - pr.a);
    pr.dir = pr.len > 0 ? (pr.b - pr.a) * (1 / pr.len)
                        : Vec2{ray.direction.x, -ray.direction.y} * (1 / length(ray.direction));
    rays.push_back(pr);
  }
  const PageRay* main_ray = !rays.empty() && rays.front().index == 0 ? &rays.front() : nullptr;
  auto page_at = [&](double t) {
    const Vec2 p = main_ray->ray.at(t);
    return Vec2{v.px(p.x), v.py(p.y)};
  };
  std::optional<Vec2> pn, pf, p, hit_point;
  if (main_ray && marks.interval) {
    pn = page_at(std::max(0.0, marks.interval->t_enter));
    pf = page_at(std::max(0.0, marks.interval->t_exit));
    if (marks.show_split && marks.t_split && *marks.t_split > 0 &&
        *marks.t_split <= main_ray->t_end * 1.0001) {
      p = page_at(*marks.t_split);
    }
  }
  if (main_ray && marks.best.hit()) hit_point = page_at(marks.best.t);
  const double hit_r = result_shown ? 10 : 7.5;
  const Vec2 up = main_ray ? upper_normal(main_ray->dir) : Vec2{0, -1};

  Placer placer(Box{box.x + 2, box.y + 2, box.w - 4, box.h - 4});
  for (const Box& b : tick_boxes) placer.reserve(b);
  for (const PageRay& pr : rays) {
    for (double d = 0; d <= pr.len; d += 5) {
      placer.reserve({pr.a.x + pr.dir.x * d - 2, pr.a.y + pr.dir.y * d - 2, 4, 4});
    }
    placer.reserve({pr.a.x - 5, pr.a.y - 5, 10, 10});
  }
  for (const auto& q : {pn, pf}) {
    if (q) placer.reserve({q->x - 5, q->y - 5, 10, 10});
  }
  if (p) placer.reserve({p->x - 7, p->y - 7, 14, 14});
  if (hit_point) placer.reserve({hit_point->x - hit_r, hit_point->y - hit_r, 2 * hit_r, 2 * hit_r});

  // Each cut is named by its node, in a small box like the diagram's inner
  // nodes: at the top end of an x cut, at the left end of a y cut.
  TextStyle cut_style;
  cut_style.size = legible_size(theme, 0.72);
  cut_style.bold = true;
  cut_style.color = mix(cell_line, black, 0.3);
  const bool boxes = tree != nullptr && structure_facts(tree->structure).bounding_volumes;
  for (int id = 0; id < node_count; ++id) {
    const TreeNode& node = tree->nodes[id];
    // A BVH's inner boxes are named at their top-left corner, inside.
    if ((!node.split && !node.line && !boxes) || node.is_leaf() || node.label.empty()) continue;
    const std::string markup = escape_markup(node.label);
    const Box size = canvas.measure(markup, cut_style);
    const double w = std::max(size.h, size.w + 6), h = size.h + 1;
    Box b;
    if (node.line) {
      // At the line's upper (or left) end inside the region.
      const auto seg = line_in_region(*node.line, node.region);
      if (!seg) continue;
      Vec2 end =
          seg->a.y > seg->b.y || (seg->a.y == seg->b.y && seg->a.x < seg->b.x) ? seg->a : seg->b;
      const Vec2 other = end == seg->a ? seg->b : seg->a;
      const Vec2 along = other - end;
      const double len = length(along);
      const Vec2 page{v.px(end.x), v.py(end.y)};
      const Vec2 step = len > 0 ? Vec2{along.x / len, -along.y / len} * (h * 0.9) : Vec2{};
      b = {page.x + step.x - w / 2, page.y + step.y - h / 2, w, h};
    } else if (!node.split) {
      // Nested boxes share corners: the first free corner, inside the box.
      const Box c = grow(page_box_of(v, node.cell), nesting_margin(id));
      // Along the top edge from the left first, so that the labels of boxes
      // nested in one corner stand in a row, outermost first.
      b = placer.place(w, h,
                       {{c.x + 2, c.y + 2, 0, 0},
                        {c.x + 2 + (w + 2), c.y + 2, 0, 0},
                        {c.x + 2 + 2 * (w + 2), c.y + 2, 0, 0},
                        {c.x + 2, c.bottom() - 2, 0, 1},
                        {c.right() - 2, c.bottom() - 2, 1, 1}});
    } else if (node.split->axis == 0) {
      b = {v.px(node.split->at) - w / 2, v.py(node.cell.max.y) + 3, w, h};
    } else {
      b = {v.px(node.cell.min.x) + 3, v.py(node.split->at) - h / 2, w, h};
    }
    const bool current = id == marks.current_node;
    canvas.rounded_box_path(b, 1.5);
    canvas.set_color(current ? cell_current : Rgb{1, 1, 1});
    pen.fill_preserve();
    // A hierarchy's badge in the colour of its box's depth.
    TextStyle badge_style = cut_style;
    if (boxes) badge_style.color = level_style(theme, node.depth).color;
    canvas.set_color(badge_style.color);
    pen.set_line_width(current ? 1.6 : 0.9);
    pen.stroke();
    canvas.draw_text(markup, badge_style, b.cx(), b.cy(), 0.5, 0.5);
    placer.reserve(b);
  }

  // Object ids: in the middle of the shape, moved aside within it when the
  // ray or a marked point is there; a segment's beside it.
  TextStyle id_style;
  id_style.size = theme.font_size * 1.05;
  id_style.bold = true;
  id_style.color = text;
  id_style.halo = true;
  struct PlacedText {
    std::string markup;
    Box box;
  };
  std::vector<PlacedText> ids;
  for (const SceneObject& object : scene.objects) {
    const std::string markup = escape_markup(object.id);
    const Box size = canvas.measure(markup, id_style);
    const Vec2 c = label_point(object.shape);
    const double x = v.px(c.x), y = v.py(c.y);
    std::vector<Placer::Spot> spots;
    if (const auto* seg = std::get_if<Segment>(&object.shape)) {
      Vec2 d{seg->b.x - seg->a.x, -(seg->b.y - seg->a.y)};
      const double len = length(d);
      Vec2 n = len > 0 ? Vec2{d.y / len, -d.x / len} : Vec2{0, -1};
      if (n.y > 0) n = -n;
      const double off = size.h * 0.5 + 5;
      spots = {{x + n.x * off, y + n.y * off, 0.5, 0.5}, {x - n.x * off, y - n.y * off, 0.5, 0.5}};
    } else {
      const Box ob = page_box_of(v, bounds(object.shape));
      const double dy = std::min(size.h * 1.1, ob.h * 0.3), dx = std::min(size.w * 1.2, ob.w * 0.3);
      spots = {{x, y, 0.5, 0.5},           {x, y - dy, 0.5, 0.5},      {x, y + dy, 0.5, 0.5},
               {x - dx, y, 0.5, 0.5},      {x + dx, y, 0.5, 0.5},      {x - dx, y - dy, 0.5, 0.5},
               {x + dx, y - dy, 0.5, 0.5}, {x - dx, y + dy, 0.5, 0.5}, {x + dx, y + dy, 0.5, 0.5}};
    }
    ids.push_back({markup, placer.place(size.w, size.h, spots)});
  }

  // The ray: from the origin to where it leaves the scene, with an arrowhead.
  // The part inside the current cell (P_N to P_F) as a band under it.
  if (pn && pf) {
    pen.move_to(pn->x, pn->y);
    pen.line_to(pf->x, pf->y);
    canvas.set_color(ray_color, 0.28);
    pen.set_line_width(8);
    pen.stroke();
  }
  for (const PageRay& pr : rays) {
    // On the done step the ray is solid up to the hit and faint beyond it.
    const double arrow = 11;
    const double shaft_end = std::max(0.0, pr.len - arrow * 0.8);
    double solid = shaft_end;
    if (result_shown && &pr == main_ray && hit_point && marks.best.t < pr.t_end) {
      solid = std::min(shaft_end, length(*hit_point - pr.a));
    }
    pen.set_line_width(2.2);
    canvas.set_color(ray_color);
    pen.move_to(pr.a.x, pr.a.y);
    pen.line_to(pr.a.x + pr.dir.x * solid, pr.a.y + pr.dir.y * solid);
    pen.stroke();
    if (solid < shaft_end) {
      const double dash[] = {5, 4};
      pen.set_dash(dash);
      canvas.set_color(ray_color, 0.45);
      pen.move_to(pr.a.x + pr.dir.x * solid, pr.a.y + pr.dir.y * solid);
      pen.line_to(pr.a.x + pr.dir.x * shaft_end, pr.a.y + pr.dir.y * shaft_end);
      pen.stroke();
      pen.set_dash({});
    }
    if (pr.len > 0) {
      const Vec2 n{-pr.dir.y, pr.dir.x};
      const Vec2 back = pr.b - pr.dir * arrow;
      pen.move_to(pr.b.x, pr.b.y);
      pen.line_to(back.x + n.x * arrow * 0.42, back.y + n.y * arrow * 0.42);
      pen.line_to(back.x - n.x * arrow * 0.42, back.y - n.y * arrow * 0.42);
      pen.close_path();
      canvas.set_color(ray_color, solid < shaft_end ? 0.45 : 1);
      pen.fill();
    }
    draw_dot(canvas, pr.a.x, pr.a.y, 4.5, ray_color);
  }

  // P_N and P_F where the ray enters and leaves the cell; P where it crosses
  // the cut, as a diamond, so that it stands apart.
  for (const auto& q : {pn, pf}) {
    if (q) draw_dot(canvas, q->x, q->y, 4.2, text);
  }
  if (p) {
    const double sd = 7;
    pen.move_to(p->x, p->y - sd);
    pen.line_to(p->x + sd, p->y);
    pen.line_to(p->x, p->y + sd);
    pen.line_to(p->x - sd, p->y);
    pen.close_path();
    canvas.set_color(split_point);
    pen.fill_preserve();
    canvas.set_color(mix(split_point, black, 0.55));
    pen.set_line_width(1.4);
    pen.stroke();
  }
  // A hit: a target marker at the point.
  if (hit_point) {
    pen.new_sub_path();
    pen.arc(hit_point->x, hit_point->y, hit_r, 0, 2 * std::numbers::pi);
    pen.set_color({1, 1, 1}, 0.85);
    pen.fill_preserve();
    canvas.set_color(hit);
    pen.set_line_width(result_shown ? 3.2 : 2.4);
    pen.stroke();
    draw_dot(canvas, hit_point->x, hit_point->y, result_shown ? 4.2 : 3.2, mix(hit, black, 0.2));
  }

  for (const PlacedText& id : ids) canvas.draw_text(id.markup, id_style, id.box.x, id.box.y);

  // Labels of the points, on the upper side of the ray (P on the lower side).
  TextStyle point_style;
  point_style.size = theme.font_size;
  point_style.bold = true;
  point_style.color = text;
  point_style.halo = true;
  auto place_label = [&](const std::string& markup, Vec2 at, double side, const TextStyle& style) {
    const Box size = canvas.measure(markup, style);
    const double off = 8;
    const Vec2 n = up * side;
    const Vec2 d = main_ray->dir;
    const Box b = placer.place(
        size.w, size.h,
        {{at.x + n.x * off, at.y + n.y * off, 0.5 - 0.5 * n.x, 0.5 - 0.5 * n.y},
         {at.x - n.x * off, at.y - n.y * off, 0.5 + 0.5 * n.x, 0.5 + 0.5 * n.y},
         {at.x + n.x * off + d.x * off, at.y + n.y * off + d.y * off, 0.5 - 0.5 * n.x,
          0.5 - 0.5 * n.y},
         {at.x + n.x * off - d.x * off, at.y + n.y * off - d.y * off, 0.5 - 0.5 * n.x,
          0.5 - 0.5 * n.y},
         {at.x + n.x * off * 2.5, at.y + n.y * off * 2.5, 0.5 - 0.5 * n.x, 0.5 - 0.5 * n.y}});
    canvas.draw_text(markup, style, b.x, b.y);
  };
  if (pn) place_label("P<sub>N</sub>", *pn, 1, point_style);
  if (pf) place_label("P<sub>F</sub>", *pf, 1, point_style);
  if (p) {
    TextStyle style = point_style;
    style.color = mix(split_point, black, 0.45);
    const std::string sub = marks.split_label.empty()
                                ? std::string("P")
                                : "P<sub>" + escape_markup(marks.split_label) + "</sub>";
    place_label(sub, *p, -1, style);
  }

  // The scene alone: "ray 0", "ray 1", ... behind the origins.
  if (marks.label_rays) {
    for (const PageRay& pr : rays) {
      TextStyle style = point_style;
      style.size = theme.font_size * 0.85;
      style.color = ray_color;
      const std::string markup =
          std::string(tr(theme, "ray ", "paprsek ")) + std::to_string(pr.index);
      const Box size = canvas.measure(markup, style);
      const Vec2 u = upper_normal(pr.dir);
      const Box b =
          placer.place(size.w, size.h,
                       {{pr.a.x - pr.dir.x * 8, pr.a.y - pr.dir.y * 8, 0.5 + 0.5 * pr.dir.x,
                         0.5 + 0.5 * pr.dir.y},
                        {pr.a.x + u.x * 9, pr.a.y + u.y * 9, 0.5 - 0.5 * u.x, 0.5 - 0.5 * u.y},
                        {pr.a.x - u.x * 9, pr.a.y - u.y * 9, 0.5 + 0.5 * u.x, 0.5 + 0.5 * u.y}});
      canvas.draw_text(markup, style, b.x, b.y);
    }
  }

  // The done step: the result, named beside its point.
  if (hit_point && result_shown) {
    TextStyle style = point_style;
    style.size = theme.font_size * 0.9;
    style.color = mix(hit, black, 0.35);
    style.halo = false;
    const std::string markup = std::string(tr(theme, "nearest hit: ", "nejbližší průsečík: ")) +
                               escape_markup(scene.objects[marks.best.object].id) +
                               ", t = " + format_number(marks.best.t, theme.language == "cs");
    const Box size = canvas.measure(markup, style);
    const double w = size.w + 10, h = size.h + 4, off = hit_r + 4;
    const double x = hit_point->x, y = hit_point->y;
    const Box b =
        placer.place(w, h,
                     {{x - up.x * off, y - up.y * off, 0.5 + 0.5 * up.x, 0.5 + 0.5 * up.y},
                      {x + up.x * off, y + up.y * off, 0.5 - 0.5 * up.x, 0.5 - 0.5 * up.y},
                      {x + off, y, 0, 0.5},
                      {x - off, y, 1, 0.5}});
    draw_tag(canvas, markup, style, b, hit);
  }

  // Tags on the tested objects: "hit t=4.20" or "miss".
  TextStyle tag_style;
  tag_style.size = theme.font_size * 0.8;
  tag_style.bold = true;
  for (const ObjectTest& test : marks.tested) {
    if (test.object < 0 || test.object >= object_count) continue;
    const Shape& shape = scene.objects[test.object].shape;
    const Rgb color = test.hit ? hit : miss;
    TextStyle style = tag_style;
    style.color = mix(color, black, 0.35);
    std::string markup = test.hit ? std::string(tr(theme, "hit", "průsečík")) +
                                        " t=" + format_number(test.t, theme.language == "cs")
                                  : std::string(tr(theme, "miss", "mimo"));
    if (test.cached) markup += tr(theme, " (cached)", " (z paměti)");
    const Box size = canvas.measure(markup, style);
    const double w = size.w + 10, h = size.h + 4;
    const Box ob = page_box_of(v, bounds(shape));
    // A hit is tagged beside its point first (above or below the ray), a
    // miss beside the body.
    std::vector<Placer::Spot> spots;
    if (test.hit && main_ray) {
      // The box grows away from the point diagonally, off the ray: above
      // and behind, above and ahead, then below.
      const Vec2 at = page_at(test.t);
      const Vec2 d = main_ray->dir;
      for (const Vec2 away : {up - d, up + d, -up - d, -up + d}) {
        const double off = 8;
        spots.push_back({at.x + away.x * off, at.y + away.y * off, away.x > 0 ? 0.0 : 1.0,
                         away.y > 0 ? 0.0 : 1.0});
      }
    }
    const Placer::Spot around[] = {
        {ob.cx(), ob.y - 4, 0.5, 1},       {ob.cx(), ob.bottom() + 4, 0.5, 0},
        {ob.right() + 4, ob.cy(), 0, 0.5}, {ob.x - 4, ob.cy(), 1, 0.5},
        {ob.right() + 4, ob.y - 4, 0, 1},  {ob.x - 4, ob.bottom() + 4, 1, 0},
        {ob.x - 4, ob.y - 4, 1, 1},        {ob.right() + 4, ob.bottom() + 4, 0, 0}};
    for (const Placer::Spot& spot : around) spots.push_back(spot);
    const Box b = placer.place(w, h, spots);
    draw_tag(canvas, markup, style, b, color);
  }

  // A point query's point: a ringed dot with its coordinates.
  if (marks.query_point) {
    const double x = v.px(marks.query_point->x), y = v.py(marks.query_point->y);
    pen.new_sub_path();
    pen.arc(x, y, 6.5, 0, 2 * std::numbers::pi);
    pen.set_color({1, 1, 1}, 0.9);
    pen.fill_preserve();
    canvas.set_color(ray_color);
    pen.set_line_width(2.4);
    pen.stroke();
    draw_dot(canvas, x, y, 3, ray_color);
    TextStyle style = tag_style;
    style.size = theme.font_size * 0.9;
    style.color = mix(ray_color, black, 0.35);
    const bool cs = theme.language == "cs";
    std::string markup = "(";
    markup += format_number(marks.query_point->x, cs);
    markup += cs ? "; " : ", ";
    markup += format_number(marks.query_point->y, cs);
    markup += ")";
    const Box size = canvas.measure(markup, style);
    const double w = size.w + 10, h = size.h + 4;
    const Box b = placer.place(
        w, h,
        {{x + 9, y - 9, 0, 1}, {x - 9, y - 9, 1, 1}, {x + 9, y + 9, 0, 0}, {x - 9, y + 9, 1, 0}});
    draw_tag(canvas, markup, style, b, ray_color);
  }

  // A grader's figure: the right cells, boxes and bodies dashed, then the
  // student's wrong ones solid over them (where both are one, the red shows).
  if (const MistakeMarks* mistake = marks.mistake) {
    const Rgb wrong = parse_color(theme.mistake);
    const Rgb right = parse_color(theme.right);
    const auto cell_path = [&](int id) {
      const TreeNode& node = tree->nodes[static_cast<std::size_t>(id)];
      if (node.region.size() >= 3 && !(node.circle || node.obb || node.kdop))
        region_path(pen, v, node.region);
      else
        volume_path(node);
    };
    const auto rect_path = [&](const Rect& r) {
      const Box b = page_box_of(v, r);
      pen.rectangle(b.x, b.y, b.w, b.h);
    };
    for (const bool is_wrong : {false, true}) {
      canvas.set_color(is_wrong ? wrong : right);
      pen.set_line_join(LineJoin::round);
      pen.set_dash(is_wrong ? std::vector<double>{} : std::vector<double>{7, 4});
      pen.set_line_width(is_wrong ? 3.4 : 2.8);
      // A node with boxes of its own (a BVH's box as written) is drawn by them.
      const bool by_boxes = !(is_wrong ? mistake->wrong_boxes : mistake->right_boxes).empty();
      for (int id : is_wrong ? mistake->wrong_nodes : mistake->right_nodes)
        if (valid_node(id) && !by_boxes) cell_path(id);
      for (const Rect& r : is_wrong ? mistake->wrong_boxes : mistake->right_boxes)
        if (finite_rect(r)) rect_path(r);
      pen.stroke();
      for (int o : is_wrong ? mistake->wrong_objects : mistake->right_objects) {
        if (o < 0 || o >= object_count) continue;
        shape_path(pen, v, scene.objects[static_cast<std::size_t>(o)].shape);
        pen.set_line_width(is_segment(scene.objects[static_cast<std::size_t>(o)].shape) ? 6 : 4.2);
        pen.stroke();
      }
    }
    pen.set_dash({});
  }

  pen.restore();
}

}  // namespace scenetree::render::detail
