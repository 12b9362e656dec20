// The bounding-volume figure. One object: the shape large on the left with
// the five volumes outlined over it, a legend on the right (area, tightness,
// false "maybe"). A scene: a grid of small panels, one per object, the legend
// of the colours, and a table of the measures below.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <scenetree/core/error.hpp>
#include <scenetree/render/canvas.hpp>
#include <scenetree/render/panels.hpp>
#include <scenetree/render/sheet.hpp>
#include <scenetree/render/volumes.hpp>

namespace scenetree::render {
namespace {

using namespace detail;

// Okabe-Ito, as the theme's defaults: distinct for colour-blind readers, and
// each volume has its own dash too, so that a grey print tells them apart.
struct VolumeLook {
  Rgb color;
  std::vector<double> dash;
  double width;
};

VolumeLook look_of(VolumeKind kind) {
  switch (kind) {
    case VolumeKind::circle:
      return {parse_color("#0072b2"), {}, 2.2};
    case VolumeKind::aabb:
      return {parse_color("#d55e00"), {7, 4}, 2.2};
    case VolumeKind::obb:
      return {parse_color("#009e73"), {10, 3, 2, 3}, 2.2};
    case VolumeKind::kdop:
      return {parse_color("#cc79a7"), {2.5, 2.5}, 2.4};
    case VolumeKind::hull:
      return {parse_color("#e69f00"), {}, 1.6};
  }
  return {};
}

std::string volume_title(const Theme& theme, VolumeKind kind, int k) {
  switch (kind) {
    case VolumeKind::circle:
      return tr(theme, "circle", "kruh");
    case VolumeKind::aabb:
      return "AABB";
    case VolumeKind::obb:
      return "OBB";
    case VolumeKind::kdop:
      return std::to_string(k) + "-DOP";
    case VolumeKind::hull:
      return tr(theme, "convex hull", "konvexní obal");
  }
  return "";
}

std::string number_text(const Theme& theme, double value) {
  if (std::fabs(value) < 1e6) return format_number(value, theme.language == "cs");
  // Large areas in three digits and a power of ten: they must fit their column.
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  std::string out = buffer;
  if (theme.language == "cs") std::replace(out.begin(), out.end(), '.', ',');
  return out;
}

std::string percent_text(const std::optional<double>& value) {
  if (!value) return "\xE2\x80\x93";  // an en dash: no ray missed
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.0f\xC2\xA0%%", *value * 100);
  return buffer;
}

std::string ratio_text(const Theme& theme, const std::optional<double>& value) {
  return value ? number_text(theme, *value) : std::string("\xE2\x80\x93");
}

void polygon_path(Drawing& pen, const WorldView& v, const std::vector<Vec2>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i == 0)
      pen.move_to(v.px(points[i].x), v.py(points[i].y));
    else
      pen.line_to(v.px(points[i].x), v.py(points[i].y));
  }
  if (points.size() >= 3) pen.close_path();
}

void shape_path(Drawing& pen, const WorldView& v, const Shape& shape) {
  if (const auto* c = std::get_if<Circle>(&shape)) {
    pen.new_sub_path();
    pen.arc(v.px(c->center.x), v.py(c->center.y), std::max(0.0, c->radius) * v.scale, 0,
            2 * std::numbers::pi);
    pen.close_path();
    return;
  }
  polygon_path(pen, v, outline_points(shape));
}

void volume_path(Drawing& pen, const WorldView& v, const BoundingVolumes& volumes,
                 VolumeKind kind) {
  switch (kind) {
    case VolumeKind::circle:
      shape_path(pen, v, volumes.circle);
      return;
    case VolumeKind::aabb:
      polygon_path(pen, v, outline_points(volumes.aabb));
      return;
    case VolumeKind::obb: {
      const auto corners = volumes.obb.corners();
      polygon_path(pen, v, {corners.begin(), corners.end()});
      return;
    }
    case VolumeKind::kdop:
      polygon_path(pen, v, volumes.kdop.polygon());
      return;
    case VolumeKind::hull:
      polygon_path(pen, v, volumes.hull.points);
      return;
  }
}

void stroke_with(const Canvas& canvas, const VolumeLook& look, double scale = 1) {
  Drawing& pen = canvas.pen();
  canvas.set_color(look.color);
  pen.set_line_width(look.width * scale);
  std::vector<double> dash = look.dash;
  for (double& d : dash) d *= scale;
  pen.set_dash(dash);
  pen.stroke();
  pen.set_dash({});
}

// Everything a panel shows: the shape and its five volumes.
Rect panel_world(const ObjectVolumes& object) {
  const BoundingVolumes& v = object.volumes;
  Rect world = bounds(object.shape).united(v.aabb).united(bounds(v.circle));
  auto add = [&](Vec2 p) { world = world.united({p, p}); };
  for (const Vec2 p : v.obb.corners()) add(p);
  for (const Vec2 p : v.kdop.polygon()) add(p);
  const double size = std::max({world.width(), world.height(), 1e-9});
  const double pad = size * 0.04;
  world.min = world.min - Vec2{pad, pad};
  world.max = world.max + Vec2{pad, pad};
  return world;
}

// The shape (grey) with the volumes outlined over it, largest first.
void draw_object(const Canvas& canvas, const Theme& theme, const ObjectVolumes& object,
                 const Box& box, double line_scale) {
  Drawing& pen = canvas.pen();
  const WorldView v = fit_world(panel_world(object), box);
  if (v.scale <= 0) return;
  pen.save();
  pen.rectangle(box.x, box.y, box.w, box.h);
  pen.clip();
  const Rgb shape_line = mix(parse_color(theme.text), {1, 1, 1}, 0.2);
  shape_path(pen, v, object.shape);
  if (has_no_area(object.shape)) {
    canvas.set_color(shape_line);
    pen.set_line_width(3.2 * line_scale);
    pen.set_line_cap(LineCap::round);
    pen.stroke();
    pen.set_line_cap(LineCap::butt);
  } else {
    canvas.set_color({0.84, 0.84, 0.84});
    pen.fill_preserve();
    canvas.set_color(shape_line);
    pen.set_line_width(1.4 * line_scale);
    pen.stroke();
  }
  pen.set_line_join(LineJoin::round);
  for (const VolumeKind kind : kVolumeKinds) {
    volume_path(pen, v, object.volumes, kind);
    stroke_with(canvas, look_of(kind), line_scale);
  }
  pen.restore();
}

// A short line in the volume's colour and dash, as in the drawing.
void draw_swatch(const Canvas& canvas, VolumeKind kind, double x, double y, double w) {
  canvas.pen().move_to(x, y);
  canvas.pen().line_to(x + w, y);
  stroke_with(canvas, look_of(kind));
}

TextStyle text_style(const Theme& theme, double size_factor, bool bold = false) {
  TextStyle style;
  style.size = legible_size(theme, size_factor);
  style.bold = bold;
  style.color = parse_color(theme.text);
  return style;
}

std::string shape_kind(const Theme& theme, const Shape& shape) {
  if (std::holds_alternative<Rect>(shape)) return tr(theme, "rectangle", "obdélník");
  if (std::holds_alternative<Circle>(shape)) return tr(theme, "circle", "kruh");
  if (std::holds_alternative<Polygon>(shape)) return tr(theme, "polygon", "mnohoúhelník");
  return tr(theme, "segment", "úsečka");
}

// The note under a legend or a table: what the numbers mean.
std::string measures_note(const Theme& theme, const VolumeMeasures& m, bool one) {
  std::string note = tr(theme, "tightness = area of the volume / area of the shape",
                        "těsnost = obsah obálky / obsah tělesa");
  if (m.rays > 0) {
    note += "\n";
    note += tr(theme,
               "false maybe: of the random rays that miss the shape, the share that the "
               "pre-test still lets through",
               "falešné „možná“: podíl paprsků, které těleso mine, a přesto projdou předtestem");
    if (one) {
      note += " (";
      note += std::to_string(m.misses) + tr(theme, " of ", " z ") + std::to_string(m.rays);
      note += tr(theme, " rays miss)", " paprsků mine)");
    }
  }
  note += "\n";
  note += tr(theme, "hull and OBB see a circle as the 64-gon drawn around it",
             "obal a OBB nahrazují kruh opsaným 64úhelníkem");
  return note;
}

void check_size(const Theme& theme) {
  const auto ok = [](double v) { return std::isfinite(v) && v > 0 && v <= 10000; };
  if (!ok(theme.width) || !ok(theme.height))
    throw InputError("", "/width", "the frame size must be greater than 0 and at most 10000");
  if (!(std::isfinite(theme.font_size) && theme.font_size > 0 && theme.font_size <= 200))
    throw InputError("", "/font_size", "the font size must be greater than 0 and at most 200");
}

double margin_of(const Theme& theme) {
  return std::clamp(std::min(theme.width, theme.height) * 0.025, 6.0, 24.0);
}

// --- one object ----------------------------------------------------------------------------

void draw_single(const Canvas& canvas, const Theme& theme, const VolumeFigure& figure) {
  const Group group(canvas, "figure");
  const ObjectVolumes& object = figure.objects.front();
  const VolumeMeasures& m = object.measures;
  const double W = theme.width, H = theme.height, margin = margin_of(theme);
  const TextStyle title = text_style(theme, 1.15, true);
  std::string heading = figure.title.empty() ? std::string() : escape_markup(figure.title) + ": ";
  heading += escape_markup(object.id) + " (" + shape_kind(theme, object.shape) + ")";
  std::string markup = "<b>";
  markup += heading;
  markup += "</b>  \xC2\xB7  ";
  markup += tr(theme, "bounding volumes", "obalová tělesa");
  const Box head = canvas.draw_text(markup, title, margin, margin);
  canvas.rule(margin, head.bottom() + 4, W - margin, head.bottom() + 4, 0.8);

  const double top = head.bottom() + 12;
  const double legend_w = std::min(W * 0.45, theme.font_size * 33);
  const Box drawing{margin, top, W - 2 * margin - legend_w - 16, H - top - margin};
  draw_object(canvas, theme, object, drawing, 1.2);

  // The legend: a row per volume, columns aligned at the widest entry.
  const double x0 = W - margin - legend_w;
  const TextStyle cell = text_style(theme, 0.95);
  const TextStyle bold = text_style(theme, 0.95, true);
  const double row = canvas.measure("Xg", cell).h * 1.55;
  const double swatch = theme.font_size * 2.2;
  std::vector<std::string> header = {tr(theme, "volume", "obálka"), tr(theme, "area", "obsah"),
                                     tr(theme, "tightness", "těsnost")};
  if (m.rays > 0) header.push_back(tr(theme, "false maybe", "fal. možná"));
  // Column right edges: the name left-aligned after the swatch, numbers right-aligned.
  const double name_w = theme.font_size * 7.5;
  const double num_w = (legend_w - swatch - 8 - name_w) / static_cast<double>(header.size() - 1);
  auto column_right = [&](std::size_t c) { return x0 + swatch + 8 + name_w + num_w * c; };
  double y = top + 4;
  canvas.draw_text(escape_markup(header[0]), bold, x0 + swatch + 8, y);
  for (std::size_t c = 1; c < header.size(); ++c)
    canvas.draw_text(escape_markup(header[c]), bold, column_right(c), y, 1, 0);
  y += row;
  canvas.rule(x0, y - row * 0.2, x0 + legend_w, y - row * 0.2, 0.8);
  auto row_text = [&](const std::string& name, const std::vector<std::string>& values,
                      const TextStyle& style) {
    canvas.draw_text(escape_markup(name), style, x0 + swatch + 8, y);
    for (std::size_t c = 0; c < values.size(); ++c)
      canvas.draw_text(escape_markup(values[c]), style, column_right(c + 1), y, 1, 0);
  };
  row_text(tr(theme, "the shape", "těleso"), {number_text(theme, m.shape_area)}, cell);
  y += row;
  for (const VolumeKind kind : kVolumeKinds) {
    const auto i = static_cast<std::size_t>(kind);
    draw_swatch(canvas, kind, x0, y + row * 0.32, swatch);
    std::vector<std::string> values = {number_text(theme, m.area[i]),
                                       ratio_text(theme, m.tightness[i])};
    if (m.rays > 0) values.push_back(percent_text(m.false_maybe[i]));
    row_text(volume_title(theme, kind, object.volumes.kdop.k), values, cell);
    y += row;
  }
  TextStyle note = text_style(theme, 0.78);
  note.color = mix(note.color, {1, 1, 1}, 0.3);
  note.wrap_width = legend_w;
  canvas.draw_text(escape_markup(measures_note(theme, m, true)), note, x0, y + row * 0.5);
}

// --- a scene ------------------------------------------------------------------------------

struct SceneLayout {
  int columns = 1;
  int rows = 1;
  double panel_w = 0;
  double panel_h = 0;
  double height = 0;  ///< of the page
};

void draw_scene(const Canvas& canvas, const Theme& theme, const VolumeFigure& figure,
                const SceneLayout& layout) {
  const Group group(canvas, "figure");
  const double W = theme.width, margin = margin_of(theme);
  const TextStyle title = text_style(theme, 1.15, true);
  const std::string heading =
      figure.title.empty() ? std::string(tr(theme, "scene", "scéna")) : escape_markup(figure.title);
  std::string markup = "<b>";
  markup += heading;
  markup += "</b>  \xC2\xB7  ";
  markup += tr(theme, "bounding volumes of every object", "obalová tělesa všech objektů");
  const Box head = canvas.draw_text(markup, title, margin, margin);
  canvas.rule(margin, head.bottom() + 4, W - margin, head.bottom() + 4, 0.8);

  // The panels, each under its object's id.
  const TextStyle id_style = text_style(theme, 0.95, true);
  const double id_h = canvas.measure("Xg", id_style).h;
  const double gap = 12;
  double y = head.bottom() + 12;
  for (std::size_t i = 0; i < figure.objects.size(); ++i) {
    const int c = static_cast<int>(i) % layout.columns;
    const int r = static_cast<int>(i) / layout.columns;
    const Box cell{margin + c * (layout.panel_w + gap), y + r * (layout.panel_h + id_h + gap),
                   layout.panel_w, layout.panel_h + id_h};
    const ObjectVolumes& object = figure.objects[i];
    canvas.draw_text(escape_markup(object.id), id_style, cell.cx(), cell.y, 0.5, 0);
    canvas.stroke_box(cell, {0.88, 0.88, 0.88}, 0.8);
    draw_object(canvas, theme, object, {cell.x + 4, cell.y + id_h, cell.w - 8, cell.h - id_h - 4},
                0.8);
  }
  y += layout.rows * (layout.panel_h + id_h + gap);

  // The legend of the colours, in one line.
  const TextStyle cell = text_style(theme, 0.9);
  const TextStyle bold = text_style(theme, 0.9, true);
  const double row = canvas.measure("Xg", cell).h * 1.5;
  const int k = figure.objects.front().volumes.kdop.k;
  double x = margin;
  for (const VolumeKind kind : kVolumeKinds) {
    draw_swatch(canvas, kind, x, y + row * 0.35, theme.font_size * 2);
    x += theme.font_size * 2 + 6;
    x = canvas.draw_text(escape_markup(volume_title(theme, kind, k)), cell, x, y).right() + 18;
  }
  y += row * 1.4;

  // The table: per object, the tightness and the false-"maybe" rate of each volume.
  const bool rays = figure.objects.front().measures.rays > 0;
  const double first_w = theme.font_size * 9;
  const double col_w = (W - 2 * margin - first_w) / 6;
  auto right_of = [&](int c) { return margin + first_w + col_w * (c + 1) - 8; };
  canvas.draw_text(tr(theme, "object", "objekt"), bold, margin, y);
  canvas.draw_text(tr(theme, "shape area", "obsah tělesa"), bold, right_of(0), y, 1, 0);
  for (const VolumeKind kind : kVolumeKinds)
    canvas.draw_text(escape_markup(volume_title(theme, kind, k)), bold,
                     right_of(static_cast<int>(kind) + 1), y, 1, 0);
  y += row;
  canvas.rule(margin, y - row * 0.2, W - margin, y - row * 0.2, 0.8);
  for (const ObjectVolumes& object : figure.objects) {
    const VolumeMeasures& m = object.measures;
    canvas.draw_text(escape_markup(object.id), cell, margin, y);
    canvas.draw_text(number_text(theme, m.shape_area), cell, right_of(0), y, 1, 0);
    for (const VolumeKind kind : kVolumeKinds) {
      const auto i = static_cast<std::size_t>(kind);
      std::string text = ratio_text(theme, m.tightness[i]);
      if (rays) text += "  \xC2\xB7  " + percent_text(m.false_maybe[i]);
      canvas.draw_text(escape_markup(text), cell, right_of(static_cast<int>(kind) + 1), y, 1, 0);
    }
    y += row;
  }
  TextStyle note = text_style(theme, 0.78);
  note.color = mix(note.color, {1, 1, 1}, 0.3);
  note.wrap_width = W - 2 * margin;
  std::string text = tr(theme, "each cell: tightness", "v buňce: těsnost");
  if (rays) text += tr(theme, "  ·  false maybe", "  ·  falešné „možná“");
  text += '\n';
  text += measures_note(theme, figure.objects.front().measures, false);
  canvas.draw_text(escape_markup(text), note, margin, y + row * 0.3);
}

// The page's height must be known before the canvas exists: lines are
// estimated at 1.3 times their type size, a little more than Pango gives.
SceneLayout layout_scene(const Theme& theme, const VolumeFigure& figure) {
  SceneLayout l;
  const int n = static_cast<int>(figure.objects.size());
  const double W = theme.width, margin = margin_of(theme), gap = 12;
  l.columns = std::min(n, std::max(1, static_cast<int>(std::floor((W - 2 * margin) / 180))));
  l.rows = (n + l.columns - 1) / l.columns;
  l.panel_w = (W - 2 * margin - (l.columns - 1) * gap) / l.columns;
  l.panel_h = std::min(l.panel_w * 0.85, theme.font_size * 18);
  const double line = theme.font_size * 0.95 * 1.3;
  const double head = theme.font_size * 1.15 * 1.3 + 12;
  const double grid = l.rows * (l.panel_h + line + gap);
  const double table = (n + 3) * line * 1.5 + 4 * line;
  l.height = std::max(theme.height, margin * 2 + head + grid + table);
  return l;
}

}  // namespace

DisplayList draw_volumes_figure(const VolumeFigure& figure, const Theme& theme,
                                const TextMeasurer& measurer) {
  check_size(theme);
  if (figure.objects.empty()) throw InputError("", "/objects", "there is no object to draw");
  double height = theme.height;
  SceneLayout layout;
  if (!figure.single) {
    layout = layout_scene(theme, figure);
    height = std::min(10000.0, layout.height);
  }
  DisplayList list(theme.width, height, theme.font, measurer);
  const Canvas canvas(list, theme.width, height);
  canvas.fill_box({0, 0, theme.width, height}, parse_color(theme.background));
  if (figure.single)
    draw_single(canvas, theme, figure);
  else
    draw_scene(canvas, theme, figure, layout);
  return list;
}

// --- the grading figure -------------------------------------------------------------------

namespace {

void outline_path(Drawing& pen, const WorldView& v, const VolumeOutline& o) {
  if (o.circle)
    shape_path(pen, v, *o.circle);
  else
    polygon_path(pen, v, o.polygon);
}

Rect check_world(const VolumeCheckFigure& f) {
  std::optional<Rect> world;
  auto add = [&](const Rect& r) { world = world ? world->united(r) : r; };
  for (const Shape& s : f.shapes) add(bounds(s));
  for (const auto* list : {&f.expected, &f.got})
    for (const VolumeOutline& o : *list) {
      if (o.circle) add(bounds(*o.circle));
      for (const Vec2 p : o.polygon) add({p, p});
    }
  for (const Rect& c : f.cells) add(c);
  if (f.marked) add({*f.marked, *f.marked});
  Rect r = world.value_or(Rect{{0, 0}, {1, 1}});
  const double size = std::max({r.width(), r.height(), 1e-9});
  const double pad = size * 0.06;
  r.min = r.min - Vec2{pad, pad};
  r.max = r.max + Vec2{pad, pad};
  return r;
}

// Grid numbers as short as they are: "2", "2.5" (a decimal comma in Czech).
std::string grid_number(const Theme& theme, double v) {
  return captions::short_number(std::fabs(v) < 1e-9 ? 0.0 : v, theme.language == "cs", 6);
}

// A grid of whole units (or 2, 5, 10, ...) with numbers, so that corners can
// be read off the printed page.
void draw_grid(const Canvas& canvas, const Theme& theme, const WorldView& v) {
  Drawing& pen = canvas.pen();
  const Rect& w = v.world;
  const double span = std::max(w.width(), w.height());
  double step = 1;
  while (span / step > 30) step *= step == 1 || step == 10 || step == 100 ? 2 : 2.5;
  while (span / step < 6 && step > 1e-6) step /= 2;
  const double x0 = std::ceil(w.min.x / step) * step;
  const double y0 = std::ceil(w.min.y / step) * step;
  TextStyle label = text_style(theme, 0.7);
  label.color = mix(label.color, {1, 1, 1}, 0.45);
  pen.set_line_width(0.5);
  pen.set_color({0.86, 0.88, 0.92});
  for (double x = x0; x <= w.max.x; x += step) {
    pen.move_to(v.px(x), v.py(w.min.y));
    pen.line_to(v.px(x), v.py(w.max.y));
  }
  for (double y = y0; y <= w.max.y; y += step) {
    pen.move_to(v.px(w.min.x), v.py(y));
    pen.line_to(v.px(w.max.x), v.py(y));
  }
  pen.stroke();
  const int every = span / step > 15 ? 2 : 1;
  int k = 0;
  for (double x = x0; x <= w.max.x; x += step, ++k)
    if (k % every == 0)
      canvas.draw_text(escape_markup(grid_number(theme, x)), label, v.px(x), v.py(w.min.y) + 2, 0.5,
                       0);
  k = 0;
  for (double y = y0; y <= w.max.y; y += step, ++k)
    if (k % every == 0)
      canvas.draw_text(escape_markup(grid_number(theme, y)), label, v.px(w.min.x) - 3, v.py(y), 1,
                       0.5);
}

void draw_check(const Canvas& canvas, const Theme& theme, const VolumeCheckFigure& f) {
  const Group group(canvas, "figure");
  Drawing& pen = canvas.pen();
  const double W = theme.width, H = theme.height, margin = margin_of(theme);
  const TextStyle title = text_style(theme, 1.15, true);
  const bool cs = theme.language == "cs";
  const Box head =
      canvas.draw_text(escape_markup(cs ? f.title.cs : f.title.en), title, margin, margin);
  canvas.rule(margin, head.bottom() + 4, W - margin, head.bottom() + 4, 0.8);
  TextStyle note = text_style(theme, 0.9);
  note.wrap_width = W - 2 * margin;
  std::string notes;
  for (const Caption& line : f.notes) {
    if (!notes.empty()) notes += '\n';
    notes += cs ? line.cs : line.en;
  }
  const double notes_h = notes.empty() ? 0 : canvas.measure(escape_markup(notes), note).h + 8;
  const double label_room = theme.font_size * 2.2;
  const Box drawing{margin + label_room, head.bottom() + 12, W - 2 * margin - 2 * label_room,
                    H - head.bottom() - 12 - margin - notes_h - theme.font_size * 1.2};
  const WorldView v = fit_world(check_world(f), drawing);
  if (v.scale > 0) {
    draw_grid(canvas, theme, v);
    const Rgb shape_line = mix(parse_color(theme.text), {1, 1, 1}, 0.2);
    for (const Shape& shape : f.shapes) {
      shape_path(pen, v, shape);
      if (has_no_area(shape)) {
        canvas.set_color(shape_line);
        pen.set_line_width(3.2);
        pen.stroke();
      } else {
        canvas.set_color({0.84, 0.84, 0.84}, 0.85);
        pen.fill_preserve();
        canvas.set_color(shape_line);
        pen.set_line_width(1.4);
        pen.stroke();
      }
    }
    pen.set_line_join(LineJoin::round);
    for (const Rect& c : f.cells) {
      pen.rectangle(v.px(c.min.x), v.py(c.max.y), c.width() * v.scale, c.height() * v.scale);
      pen.set_color({0.45, 0.45, 0.5}, 0.6);
      pen.set_line_width(0.7);
      pen.stroke();
    }
    for (const VolumeOutline& o : f.expected) {
      outline_path(pen, v, o);
      VolumeLook look = look_of(o.kind);
      if (o.level >= 0) {
        // Nested circles tell apart by their depth's colour and line.
        const detail::LevelStyle level = detail::level_style(theme, o.level);
        look.color = level.color;
        if (level.dashed) look.dash = {5, 3};
      }
      stroke_with(canvas, look, 1.1 * o.weight);
    }
    for (const VolumeOutline& o : f.got) {
      outline_path(pen, v, o);
      VolumeLook red{parse_color(theme.mistake), {6, 3}, 2.6};
      stroke_with(canvas, red, 1);
    }
    TextStyle id = text_style(theme, 1.0, true);
    id.halo = true;
    std::vector<Box> placed;  // the labels drawn so far
    for (std::size_t i = 0; i < f.shapes.size() && i < f.labels.size(); ++i) {
      const Vec2 c = bounds(f.shapes[i]).center();
      placed.push_back(
          canvas.draw_text(escape_markup(f.labels[i]), id, v.px(c.x), v.py(c.y), 0.5, 0.5));
    }
    TextStyle small = text_style(theme, 0.75, true);
    small.color = look_of(VolumeKind::circle).color;
    small.halo = true;
    // A hierarchy's node labels: the smallest circles first at their centres
    // (they have the least room), each larger one moved inside its circle,
    // off its centre, where it covers no label placed before it.
    std::vector<const VolumeOutline*> labelled;
    for (const VolumeOutline& o : f.expected)
      if (!o.label.empty() && o.circle) labelled.push_back(&o);
    std::stable_sort(labelled.begin(), labelled.end(),
                     [](const VolumeOutline* a, const VolumeOutline* b) {
                       return a->circle->radius < b->circle->radius;
                     });
    const auto overlaps = [&](const Box& b) {
      for (const Box& p : placed)
        if (b.x < p.right() + 2 && p.x < b.right() + 2 && b.y < p.bottom() + 1 &&
            p.y < b.bottom() + 1)
          return true;
      return false;
    };
    for (const VolumeOutline* o : labelled) {
      const std::string text = escape_markup(o->label);
      const Box size = canvas.measure(text, small);
      const double cx = v.px(o->circle->center.x);
      const double cy = v.py(o->circle->center.y);
      const double r = o->circle->radius * v.scale;
      Box chosen{cx - size.w / 2, cy - size.h / 2, size.w, size.h};
      bool found = !overlaps(chosen);
      for (const double reach : {0.45, 0.75}) {
        for (int k = 0; k < 8 && !found; ++k) {
          const double a = std::numbers::pi / 2 + k * std::numbers::pi / 4;
          const Box b{cx + reach * r * std::cos(a) - size.w / 2,
                      cy - reach * r * std::sin(a) - size.h / 2, size.w, size.h};
          if (!overlaps(b)) {
            chosen = b;
            found = true;
          }
        }
      }
      placed.push_back(chosen);
      TextStyle style = small;
      if (o->level >= 0) style.color = detail::level_style(theme, o->level).color;
      canvas.draw_text(text, style, chosen.cx(), chosen.cy(), 0.5, 0.5);
    }
    if (f.marked) {
      pen.new_sub_path();
      pen.arc(v.px(f.marked->x), v.py(f.marked->y), 7, 0, 2 * std::numbers::pi);
      canvas.set_color(parse_color(theme.mistake));
      pen.set_line_width(2.4);
      pen.stroke();
      pen.arc(v.px(f.marked->x), v.py(f.marked->y), 2.2, 0, 2 * std::numbers::pi);
      pen.fill();
    }
  }
  if (!notes.empty())
    canvas.draw_text(escape_markup(notes), note, margin, H - margin - notes_h + 8);
}

}  // namespace

DisplayList draw_volume_pages(const std::vector<VolumeCheckFigure>& pages, const Theme& theme,
                              const TextMeasurer& measurer) {
  check_size(theme);
  DisplayList list(theme.width, theme.height, theme.font, measurer);
  const Canvas canvas(list, theme.width, theme.height);
  for (std::size_t i = 0; i < pages.size(); ++i) {
    if (i > 0) canvas.next_page();
    canvas.fill_box({0, 0, theme.width, theme.height}, parse_color(theme.background));
    draw_check(canvas, theme, pages[i]);
  }
  return list;
}

}  // namespace scenetree::render
