#include <scenetree/grade/volumes_grade.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade_internal.hpp>
#include <scenetree/grade/volumes_submission.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/structures/volume_tree.hpp>
#include <scenetree/trace/captions.hpp>

namespace scenetree::grade {

namespace {

using detail::where_cs;

double round2(double v) {
  return std::round(v * 100) / 100;
}

// A number of the feedback: two decimals at most, a decimal comma in Czech.
std::string num(double v, bool cs = false) {
  return captions::short_number(v, cs);
}

std::string quote_name(const std::string& name) {
  return io::quote(name);
}

// "(2, 4.5)", in Czech "[2; 4,5]".
std::string point_text(Vec2 p, bool cs = false) {
  return captions::short_point(p, cs);
}

std::string percent(double ratio, bool cs = false) {
  return captions::short_number(ratio * 100, cs, 1) + " %";
}

Caption volume_names(VolumeKind kind) {
  switch (kind) {
    case VolumeKind::circle:
      return {"enclosing circle", "obklopující kružnice"};
    case VolumeKind::aabb:
      return {"AABB", "AABB"};
    case VolumeKind::obb:
      return {"OBB", "OBB"};
    case VolumeKind::kdop:
      return {"8-DOP", "8-DOP"};
    case VolumeKind::hull:
      return {"convex hull", "konvexní obal"};
  }
  return {};
}

double polygon_signed_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return a / 2;
}

double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len2 = dot(d, d);
  const double t = len2 > 0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
  return length(p - (a + d * t));
}

// Counter-clockwise, as the checks below want it.
std::vector<Vec2> counter_clockwise(std::vector<Vec2> points) {
  if (polygon_signed_area(points) < 0) std::reverse(points.begin(), points.end());
  return points;
}

// How far p lies outside a convex counter-clockwise polygon: the largest
// distance beyond an edge's line (exact beside an edge, a little less near
// a corner); a polygon of no area is the segments between its corners.
double outside_polygon(const std::vector<Vec2>& poly, Vec2 p, double size) {
  const bool flat = poly.size() < 3 || std::fabs(polygon_signed_area(poly)) <= 1e-12 * size * size;
  if (flat) {
    double best = length(p - poly.front());
    for (std::size_t i = 0; i + 1 < poly.size(); ++i)
      best = std::min(best, segment_distance(p, poly[i], poly[i + 1]));
    return best;
  }
  double worst = -1e300;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i];
    const Vec2 b = poly[(i + 1) % poly.size()];
    const double len = length(b - a);
    if (len <= 0) continue;
    worst = std::max(worst, -cross(b - a, p - a) / len);
  }
  return worst;
}

// The volume's region for the containment test (aabb as its corners).
std::vector<Vec2> region_polygon(const SubmittedVolume& v) {
  if (v.kind == VolumeKind::aabb)
    return {
        v.points[0], {v.points[1].x, v.points[0].y}, v.points[1], {v.points[0].x, v.points[1].y}};
  return counter_clockwise(v.points);
}

double outside(const SubmittedVolume& v, Vec2 p, double size) {
  if (v.kind == VolumeKind::circle) return length(p - v.circle.center) - v.circle.radius;
  return outside_polygon(region_polygon(v), p, size);
}

// A shape's corner or a point of its boundary, for the feedback.
Caption point_name(bool round_shape, Vec2 p) {
  if (round_shape)
    return {"the point " + point_text(p) + " of its boundary",
            "bod " + point_text(p, true) + " jeho hranice"};
  return {"its corner " + point_text(p), "jeho vrchol " + point_text(p, true)};
}

// Convex within `tol`: every corner on the inner side of every edge.
bool is_convex(const std::vector<Vec2>& poly, double tol) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i];
    const Vec2 b = poly[(i + 1) % poly.size()];
    const double len = length(b - a);
    if (len <= tol) continue;
    for (const Vec2 p : poly)
      if (-cross(b - a, p - a) / len > tol) return false;
  }
  return true;
}

render::VolumeOutline outline_of(const SubmittedVolume& v) {
  render::VolumeOutline o;
  o.kind = v.kind;
  if (v.kind == VolumeKind::circle)
    o.circle = v.circle;
  else
    o.polygon = region_polygon(v);
  return o;
}

render::VolumeOutline circle_outline(const Circle& c) {
  render::VolumeOutline o;
  o.kind = VolumeKind::circle;
  o.circle = c;
  return o;
}

double credit_of(double excess, const io::ExerciseParams& params) {
  if (excess <= params.area_full) return 1;
  if (excess >= params.area_zero) return 0;
  return (params.area_zero - excess) / (params.area_zero - params.area_full);
}

// Excess area over the least one, relative to it (to the size squared when the
// least area is about zero: a segment's hull).
double excess_of(double area, double allowed, double least, double size) {
  return (area - allowed) / std::max(least, 1e-3 * size * size);
}

void check_exercise(const io::Exercise& ex) {
  if (!ex.rubric.is_null())
    throw InputError(ex.file, "/rubric",
                     "a bounding-volume exercise splits its points by fixed shares "
                     "(docs/grading.md): no rubric");
  if (!ex.parts.is_null())
    throw InputError(ex.file, "/parts", "a bounding-volume exercise has no further parts");
  const std::size_t n = ex.scene.objects.size();
  if (ex.kind == "volumes" && (n < 1 || n > 8))
    throw InputError(ex.scene_file, "/objects",
                     "a bounding-volume exercise has 1 to 8 shapes, got " + std::to_string(n));
  if (ex.kind == "circletree-build" && n != 1)
    throw InputError(ex.scene_file, "/objects",
                     "a circle-hierarchy exercise has one body, got " + std::to_string(n));
  for (const SceneObject& o : ex.scene.objects)
    if (ex.kind == "circletree-build" && has_no_area(o.shape))
      throw InputError(ex.scene_file, "/objects/0", "the body must have an area");
}

struct Judged {
  double score = 0;
  std::vector<TestResult> tests;
  std::vector<FeedbackLine> feedback;  ///< each with what Reveal::where shows
  std::optional<Mistake> mistake;
  std::optional<Figure> figure;
};

// A feedback line and what Reveal::where shows of it (the line itself when
// it gives no answer away).
void say(Judged& j, const Caption& line, const std::optional<Caption>& hint = std::nullopt) {
  j.feedback.push_back(FeedbackLine(line, hint ? *hint : line));
}

void set_mistake(Judged& j, const std::string& part, int step, const std::string& where,
                 const Caption& why, Figure figure) {
  if (j.mistake) return;
  Mistake m;
  m.part = part;
  m.step = step;
  m.where = where;
  m.why = why;
  j.mistake = m;
  j.figure = std::move(figure);
}

// ---------------------------------------------------------------------------
// BVC1

Judged grade_bvc(const GradingExercise& gx, const Submission& sub) {
  const io::Exercise& ex = gx.exercise;
  const io::ExerciseParams& params = gx.parts.front().params;
  const double per_object = ex.points / static_cast<double>(ex.scene.objects.size());
  Judged j;
  for (const SubmittedObjectVolumes& o : sub.volumes) {
    bool known = false;
    for (const SceneObject& s : ex.scene.objects) known = known || s.id == o.object;
    if (!known)
      say(j, {"Object " + quote_name(o.object) + " is not in the picture (" + o.where +
                  "): not graded.",
              "Objekt " + quote_name(o.object) + " na obrázku není (" + where_cs(o.where) +
                  "): nehodnoceno."});
  }
  for (std::size_t index = 0; index < ex.scene.objects.size(); ++index) {
    const SceneObject& object = ex.scene.objects[index];
    const BoundingVolumes reference = bounding_volumes(object.shape, 8);
    const std::vector<Vec2> points = points_to_enclose(object.shape);
    const bool round_shape = std::holds_alternative<Circle>(object.shape);
    const double size = shape_size(points);
    const SubmittedObjectVolumes* given = nullptr;
    for (const SubmittedObjectVolumes& o : sub.volumes)
      if (o.object == object.id) given = &o;
    std::array<double, 5> least{};
    for (const VolumeKind kind : kVolumeKinds)
      least[static_cast<std::size_t>(kind)] = submitted_area(reference_volume(reference, kind));

    auto base_figure = [&](VolumeKind kind) {
      Figure f;
      f.name = object.id + "-" + volume_name(kind);
      render::VolumeCheckFigure v;
      v.shapes = {object.shape};
      v.labels = {object.id};
      v.expected = {outline_of(reference_volume(reference, kind))};
      f.volumes = v;
      return f;
    };

    for (const VolumeKind kind : kVolumeKinds) {
      const Caption name = volume_names(kind);
      const double max = per_object * kVolumeShare;
      TestResult t;
      t.name = object.id + " " + volume_name(kind);
      t.max_score = round2(max);
      const SubmittedVolume* v = nullptr;
      if (given)
        for (const SubmittedVolume& s : given->volumes)
          if (s.kind == kind) v = &s;
      if (!v) {
        t.output = {"missing", "chybí"};
        const Caption why{object.id + ": the " + name.en + " is missing.",
                          object.id + ": " + name.cs + " chybí."};
        say(j, why);
        Figure f = base_figure(kind);
        f.volumes->title = why;
        set_mistake(j, t.name, static_cast<int>(index) + 1, "", why, f);
        j.tests.push_back(t);
        continue;
      }
      const VolumeCheck c =
          check_submitted_volume(*v, points, reference_volume(reference, kind), size, params);
      const double score = round2(max * c.credit);
      t.score = score;
      Caption why;
      if (!c.well_formed) {
        why = {object.id + ": the " + name.en + " (" + v->where + ") " + c.problem.en + ".",
               object.id + ": " + name.cs + " (" + where_cs(v->where) + ") " + c.problem.cs + "."};
      } else if (!c.encloses) {
        const Caption p = point_name(round_shape, c.worst);
        why = {object.id + ": the " + name.en + " (" + v->where + ") does not enclose the shape: " +
                   p.en + " lies " + num(c.outside) + " outside it.",
               object.id + ": " + name.cs + " (" + where_cs(v->where) +
                   ") neobsahuje těleso: " + p.cs + " leží " + num(c.outside, true) + " vně."};
      } else if (c.credit < 1) {
        const Caption least_text{num(least[static_cast<std::size_t>(kind)]),
                                 num(least[static_cast<std::size_t>(kind)], true)};
        why = {object.id + ": the " + name.en + " encloses the shape, but its area " + num(c.area) +
                   " exceeds the least " + least_text.en + " (" + num(c.allowed) +
                   " with the drawing tolerance) by " + percent(c.excess) +
                   " of it (full points up to " + percent(params.area_full) + ", none from " +
                   percent(params.area_zero) + ").",
               object.id + ": " + name.cs + " těleso obsahuje, ale její obsah " +
                   num(c.area, true) + " převyšuje nejmenší " + least_text.cs + " (" +
                   num(c.allowed, true) + " s tolerancí kreslení) o " + percent(c.excess, true) +
                   " z něj (plný počet bodů do " + percent(params.area_full, true) + ", žádné od " +
                   percent(params.area_zero, true) + ")."};
      }
      if (c.credit >= 1) {
        t.output = {"encloses the shape, area " + num(c.area) + " (least " +
                        num(least[static_cast<std::size_t>(kind)]) + ")",
                    "obsahuje těleso, obsah " + num(c.area, true) + " (nejmenší " +
                        num(least[static_cast<std::size_t>(kind)], true) + ")"};
      } else {
        t.output = why;
        say(j, why,
            c.well_formed && c.encloses
                ? std::optional<Caption>(Caption{
                      object.id + ": the " + name.en + " (" + v->where +
                          ") encloses the shape, but it is not the least: its area is more than " +
                          percent(params.area_full) + " above the least.",
                      object.id + ": " + name.cs + " (" + where_cs(v->where) +
                          ") těleso obsahuje, ale není nejmenší: její obsah je o víc než " +
                          percent(params.area_full, true) + " větší než nejmenší."})
                : std::nullopt);
        Figure f = base_figure(kind);
        f.volumes->got = {outline_of(*v)};
        f.volumes->title = why;
        f.volumes->notes = {{"grey: " + object.id + ";  coloured: the least " + name.en +
                                 ";  red dashed: the submitted one",
                             "šedě: " + object.id + ";  barevně: nejmenší " + name.cs +
                                 ";  červeně čárkovaně: odevzdaná"}};
        if (c.well_formed && !c.encloses) f.volumes->marked = c.worst;
        set_mistake(j, t.name, static_cast<int>(index) + 1, v->where, why, f);
      }
      j.score += score;
      j.tests.push_back(t);
    }

    // The order from the tightest: every pair of volumes in the right order
    // counts (areas within area_full of each other in either order).
    TestResult t;
    t.name = object.id + " tightest";
    const double max = per_object * kOrderShare;
    t.max_score = round2(max);
    std::vector<VolumeKind> right(kVolumeKinds.begin(), kVolumeKinds.end());
    std::stable_sort(right.begin(), right.end(), [&](VolumeKind a, VolumeKind b) {
      return least[static_cast<std::size_t>(a)] < least[static_cast<std::size_t>(b)];
    });
    std::string right_text;
    for (const VolumeKind k : right)
      right_text += (right_text.empty() ? "" : " < ") + std::string(volume_name(k));
    const std::vector<VolumeKind> listed = given ? given->tightest : std::vector<VolumeKind>{};
    auto rank = [&](VolumeKind k) {
      for (std::size_t i = 0; i < listed.size(); ++i)
        if (listed[i] == k) return static_cast<int>(i);
      return -1;
    };
    int correct = 0;
    for (std::size_t a = 0; a < 5; ++a)
      for (std::size_t b = a + 1; b < 5; ++b) {
        const int ra = rank(kVolumeKinds[a]);
        const int rb = rank(kVolumeKinds[b]);
        if (ra < 0 && rb < 0) continue;
        // The one listed first (or listed at all) claims the smaller area.
        const bool a_first = rb < 0 || (ra >= 0 && ra < rb);
        const double first = least[a_first ? a : b];
        const double second = least[a_first ? b : a];
        if (first <= second * (1 + params.area_full)) ++correct;
      }
    t.score = round2(max * correct / 10.0);
    j.score += t.score;
    if (correct == 10) {
      t.output = {"right: " + right_text, "správně: " + right_text};
    } else {
      const Caption why =
          listed.empty()
              ? Caption{object.id + ": the order from the tightest is missing (it is " +
                            right_text + ").",
                        object.id + ": pořadí od nejtěsnější chybí (je " + right_text + ")."}
              : Caption{object.id + ": " + std::to_string(correct) +
                            " of 10 pairs in the right order; by area it is " + right_text +
                            " (the least areas, not yours).",
                        object.id + ": " + std::to_string(correct) +
                            " z 10 dvojic ve správném pořadí; podle obsahu je " + right_text +
                            " (nejmenší obsahy, ne vaše)."};
      t.output = why;
      say(j, why,
          listed.empty()
              ? Caption{object.id + ": the order from the tightest is missing.",
                        object.id + ": pořadí od nejtěsnější chybí."}
              : Caption{
                    object.id + ": " + std::to_string(correct) +
                        " of 10 pairs in the right order (by the least areas, not yours).",
                    object.id + ": " + std::to_string(correct) +
                        " z 10 dvojic ve správném pořadí (podle nejmenších obsahů, ne vašich)."});
      Figure f;
      f.name = object.id + "-tightest";
      render::VolumeCheckFigure v;
      v.title = why;
      v.shapes = {object.shape};
      v.labels = {object.id};
      for (const VolumeKind kind : kVolumeKinds)
        v.expected.push_back(outline_of(reference_volume(reference, kind)));
      f.volumes = v;
      set_mistake(j, t.name, static_cast<int>(index) + 1,
                  given ? given->tightest_where : std::string(), why, f);
    }
    j.tests.push_back(t);
  }
  return j;
}

// ---------------------------------------------------------------------------
// CH1

std::vector<Vec2> cell_points(const std::vector<Segment>& pieces) {
  std::vector<Vec2> points;
  for (const Segment& s : pieces) {
    points.push_back(s.a);
    points.push_back(s.b);
  }
  return points;
}

void build_cells(const std::vector<Segment>& pieces, std::vector<int> path, int leaf_edges,
                 int max_depth, std::vector<CircleCell>& out) {
  CircleCell cell;
  cell.path = path;
  cell.points = cell_points(pieces);
  cell.box = {cell.points.front(), cell.points.front()};
  for (const Vec2 p : cell.points) cell.box = cell.box.united({p, p});
  cell.circle = enclosing_circle(cell.points);
  cell.edges = static_cast<int>(pieces.size());
  const int depth = static_cast<int>(path.size());
  cell.leaf = cell.edges < leaf_edges || depth >= max_depth ||
              (cell.box.width() == 0 && cell.box.height() == 0);
  const Rect box = cell.box;
  const bool leaf = cell.leaf;
  out.push_back(std::move(cell));
  if (leaf) return;
  for (int q = 0; q < 4; ++q) {
    const std::vector<Segment> inside = quadrant_pieces(pieces, box, q);
    if (inside.empty()) continue;
    std::vector<int> child = path;
    child.push_back(q);
    build_cells(inside, child, leaf_edges, max_depth, out);
  }
}

std::string quadrant_name(int q) {
  static const char* const names[] = {"SW", "SE", "NW", "NE"};
  return names[q & 3];
}

std::vector<int> parent_of(const std::vector<int>& path) {
  return {path.begin(), path.end() - 1};
}

Judged grade_ch(const GradingExercise& gx, const Submission& sub) {
  const io::Exercise& ex = gx.exercise;
  const io::ExerciseParams& params = gx.parts.front().params;
  const Shape& body = ex.scene.objects.front().shape;
  // Tolerances are relative to the whole body: a leaf's circle is drawn as
  // coarsely as the root's.
  const double body_size = shape_size(points_to_enclose(body));
  const std::vector<CircleCell> cells = circle_hierarchy(body, params.leaf_edges, params.max_depth);
  std::map<std::vector<int>, std::size_t> by_path;
  for (std::size_t i = 0; i < cells.size(); ++i) by_path[cells[i].path] = i;
  std::map<std::vector<int>, const SubmittedCircleNode*> given;
  for (const SubmittedCircleNode& n : sub.circle_nodes) given[n.path] = &n;
  Judged j;

  auto node_figure = [&](const std::string& name, const CircleCell* cell,
                         const SubmittedCircleNode* got, const std::optional<Rect>& box) {
    Figure f;
    f.name = name;
    render::VolumeCheckFigure v;
    v.shapes = {body};
    if (box) v.cells.push_back(*box);
    if (cell) v.expected.push_back(circle_outline(cell->circle));
    if (got) v.got.push_back(circle_outline(got->circle));
    v.notes = {
        {"grey box: the node's cell;  blue: the least circle;  red dashed: the submitted one",
         "šedý obdélník: buňka uzlu;  modře: nejmenší kružnice;  červeně čárkovaně: "
         "odevzdaná"}};
    f.volumes = v;
    return f;
  };

  // The nodes: each reference node present with the right leaf mark; extra nodes cost as much.
  int right_nodes = 0;
  int extra = 0;
  double circle_credit = 0;
  int step = 0;
  for (const CircleCell& cell : cells) {
    ++step;
    const std::string p = path_text(cell.path);
    const auto it = given.find(cell.path);
    if (it == given.end()) {
      const Caption why{"Node " + p + " is missing: its cell holds " + std::to_string(cell.edges) +
                            " edge piece(s) of the body, so it is not empty.",
                        "Uzel " + p + " chybí: jeho buňka obsahuje " + std::to_string(cell.edges) +
                            " kus(y) hran tělesa, není prázdná."};
      say(j, why);
      set_mistake(j, "nodes", step, "", why, node_figure("node-" + p, &cell, nullptr, cell.box));
      j.mistake->expected = p;
      continue;
    }
    const SubmittedCircleNode& n = *it->second;
    if (n.leaf != cell.leaf) {
      const Caption why =
          cell.leaf
              ? Caption{"Node " + p + " (" + n.where + ") is a leaf: its cell holds " +
                            std::to_string(cell.edges) + " edge piece(s), fewer than " +
                            std::to_string(params.leaf_edges) + ".",
                        "Uzel " + p + " (" + where_cs(n.where) + ") je list: jeho buňka obsahuje " +
                            std::to_string(cell.edges) + " kus(y) hran, méně než " +
                            std::to_string(params.leaf_edges) + "."}
              : Caption{"Node " + p + " (" + n.where + ") is no leaf: its cell holds " +
                            std::to_string(cell.edges) + " edge pieces, not fewer than " +
                            std::to_string(params.leaf_edges) + ", so it is split again.",
                        "Uzel " + p + " (" + where_cs(n.where) +
                            ") není list: jeho buňka obsahuje " + std::to_string(cell.edges) +
                            " kusů hran, ne méně než " + std::to_string(params.leaf_edges) +
                            ", dělí se tedy dál."};
      say(j, why);
      set_mistake(j, "nodes", step, n.where, why, node_figure("node-" + p, &cell, &n, cell.box));
    } else {
      ++right_nodes;
    }
    SubmittedVolume v;
    v.kind = VolumeKind::circle;
    v.circle = n.circle;
    SubmittedVolume least;
    least.kind = VolumeKind::circle;
    least.circle = cell.circle;
    const VolumeCheck c = check_submitted_volume(v, cell.points, least, body_size, params);
    circle_credit += c.credit;
    if (c.credit < 1) {
      const Caption why =
          !c.encloses
              ? Caption{"The circle of node " + p + " (" + n.where +
                            ") does not enclose its part of the body: the point " +
                            point_text(c.worst) + " lies " + num(c.outside) + " outside it.",
                        "Kružnice uzlu " + p + " (" + where_cs(n.where) +
                            ") neobsahuje jeho část tělesa: bod " + point_text(c.worst, true) +
                            " leží " + num(c.outside, true) + " vně."}
              : Caption{"The circle of node " + p + " (" + n.where + ") has the area " +
                            num(c.area) + ": it exceeds the least " +
                            num(volume_area(cell.circle)) + " (" + num(c.allowed) +
                            " with the drawing tolerance) by " + percent(c.excess) + " of it.",
                        "Kružnice uzlu " + p + " (" + where_cs(n.where) + ") má obsah " +
                            num(c.area, true) + ": převyšuje nejmenší " +
                            num(volume_area(cell.circle), true) + " (" + num(c.allowed, true) +
                            " s tolerancí kreslení) o " + percent(c.excess, true) + " z něj."};
      say(j, why,
          c.encloses ? std::optional<Caption>(Caption{
                           "The circle of node " + p + " (" + n.where +
                               ") encloses its part of the body, but it is not the least one.",
                           "Kružnice uzlu " + p + " (" + where_cs(n.where) +
                               ") obsahuje jeho část tělesa, ale není nejmenší."})
                     : std::nullopt);
      Figure f = node_figure("node-" + p, &cell, &n, cell.box);
      if (!c.encloses) f.volumes->marked = c.worst;
      set_mistake(j, "circles", step, n.where, why, f);
    }
  }
  for (const SubmittedCircleNode& n : sub.circle_nodes) {
    if (by_path.count(n.path)) continue;
    ++extra;
    const std::string p = path_text(n.path);
    Caption why;
    const auto parent = n.path.empty() ? by_path.end() : by_path.find(parent_of(n.path));
    std::optional<Rect> box;
    if (parent == by_path.end()) {
      why = {"Node " + p + " (" + n.where + ") is not in the hierarchy: its parent is not either.",
             "Uzel " + p + " (" + where_cs(n.where) + ") v hierarchii není: jeho rodič také ne."};
    } else if (cells[parent->second].leaf) {
      const CircleCell& up = cells[parent->second];
      box = up.box;
      why = {"Node " + p + " (" + n.where + ") is not in the hierarchy: its parent " +
                 path_text(up.path) + " holds " + std::to_string(up.edges) +
                 " edge piece(s), fewer than " + std::to_string(params.leaf_edges) +
                 ", and is a leaf.",
             "Uzel " + p + " (" + where_cs(n.where) + ") v hierarchii není: jeho rodič " +
                 path_text(up.path) + " obsahuje " + std::to_string(up.edges) +
                 " kus(y) hran, méně než " + std::to_string(params.leaf_edges) + ", a je list."};
    } else {
      box = cells[parent->second].box;
      why = {"Node " + p + " (" + n.where + ") is not in the hierarchy: the " +
                 quadrant_name(n.path.back()) + " quadrant of node " +
                 path_text(parent_of(n.path)) + " holds no edge of the body.",
             "Uzel " + p + " (" + where_cs(n.where) + ") v hierarchii není: kvadrant " +
                 quadrant_name(n.path.back()) + " uzlu " + path_text(parent_of(n.path)) +
                 " neobsahuje žádnou hranu tělesa."};
    }
    say(j, why);
    set_mistake(j, "nodes", static_cast<int>(cells.size()) + extra, n.where, why,
                node_figure("node-" + p, nullptr, &n, box));
  }
  const double total = ex.points;
  TestResult nodes{"nodes", 0, round2(total * kStructureShare), {}};
  const double node_ratio =
      std::max(0.0, static_cast<double>(right_nodes - extra) / static_cast<double>(cells.size()));
  nodes.score = round2(total * kStructureShare * node_ratio);
  nodes.output = {std::to_string(right_nodes) + " of " + std::to_string(cells.size()) +
                      " nodes right, " + std::to_string(extra) + " extra",
                  std::to_string(right_nodes) + " z " + std::to_string(cells.size()) +
                      " uzlů správně, " + std::to_string(extra) + " navíc"};
  TestResult circles{"circles", 0, round2(total * kCirclesShare), {}};
  circles.score = round2(total * kCirclesShare * circle_credit / static_cast<double>(cells.size()));
  circles.output = {
      "the circles: " + num(100 * circle_credit / static_cast<double>(cells.size())) +
          " % of the credit",
      "kružnice: " + num(100 * circle_credit / static_cast<double>(cells.size()), true) +
          " % bodů"};
  // The question. The lecture answers "2-8": octants, in 3D. In 2D each node's
  // box is the tight box of its piece, so the piece touches all four sides of
  // the box and reaches at least two quadrants: 2 to 4 (docs/volume-trees.md).
  // "1-4" and "2-8" are near: kChildrenNearCredit of the points, with the
  // reason.
  TestResult children{"children", 0, round2(total * kChildrenShare), {}};
  const auto range_is = [&](int lo, int hi) {
    return sub.children_range && (*sub.children_range)[0] == lo && (*sub.children_range)[1] == hi;
  };
  const std::string tight_reason_en =
      "a node's box is the tight box of its piece, so the piece touches all four sides of the "
      "box and reaches at least two quadrants";
  const std::string tight_reason_cs =
      "obdélník uzlu je těsná obálka jeho části, ta se tedy dotýká všech čtyř jeho stran a "
      "zasahuje nejméně do dvou kvadrantů";
  std::optional<Caption> why;
  if (range_is(2, 4)) {
    children.score = children.max_score;
    children.output = {"right", "správně"};
  } else if (range_is(1, 4)) {
    children.score = round2(children.max_score * kChildrenNearCredit);
    why = Caption{"A node has 2 to 4 children, not 1 to 4: " + tight_reason_en +
                      ", so a node never has just 1 child.",
                  "Uzel má 2 až 4 potomky, ne 1 až 4: " + tight_reason_cs +
                      ", jediného potomka tedy uzel nemá nikdy."};
  } else if (range_is(2, 8)) {
    children.score = round2(children.max_score * kChildrenNearCredit);
    why = Caption{
        "A node has 2 to 4 children, not 2 to 8: the lecture's 2 to 8 counts the "
        "octants of a box in 3D; in 2D a box has four quadrants.",
        "Uzel má 2 až 4 potomky, ne 2 až 8: 2 až 8 z přednášky počítá oktanty "
        "kvádru ve 3D; ve 2D má obdélník čtyři kvadranty."};
  } else if (sub.children_range) {
    why = Caption{"A node has 2 to 4 children, not " + std::to_string((*sub.children_range)[0]) +
                      " to " + std::to_string((*sub.children_range)[1]) +
                      ": an empty quadrant gets no node, and " + tight_reason_en + ".",
                  "Uzel má 2 až 4 potomky, ne " + std::to_string((*sub.children_range)[0]) +
                      " až " + std::to_string((*sub.children_range)[1]) +
                      ": prázdný kvadrant uzel nemá a " + tight_reason_cs + "."};
  } else {
    why = Caption{"The answer how many children a node can have is missing (2 to 4).",
                  "Chybí odpověď, kolik potomků může mít uzel (2 až 4)."};
  }
  if (why) {
    children.output = *why;
    say(j, *why,
        Caption{"The number of children a node can have is not right: think of where the pieces "
                "of the body lie in the quadrants of their box.",
                "Počet potomků, které uzel může mít, není správně: uvažte, kde leží části tělesa "
                "v kvadrantech svého obdélníku."});
    if (!j.mistake) {
      Mistake m;
      m.part = "children";
      m.where = sub.children_where;
      m.why = *why;
      j.mistake = m;
    }
  }
  j.score = nodes.score + circles.score + children.score;
  j.tests = {nodes, circles, children};
  return j;
}

}  // namespace

// ---------------------------------------------------------------------------

std::vector<Vec2> points_to_enclose(const Shape& shape) {
  if (const auto* c = std::get_if<Circle>(&shape)) {
    std::vector<Vec2> points;
    for (int i = 0; i < 256; ++i) {
      const double a = 2 * std::numbers::pi * i / 256;
      points.push_back(c->center + Vec2{std::cos(a), std::sin(a)} * c->radius);
    }
    return points;
  }
  return outline_points(shape);
}

double shape_size(const std::vector<Vec2>& points) {
  return 2 * enclosing_circle(points).radius;
}

SubmittedVolume reference_volume(const BoundingVolumes& volumes, VolumeKind kind) {
  SubmittedVolume v;
  v.kind = kind;
  switch (kind) {
    case VolumeKind::circle:
      v.circle = volumes.circle;
      break;
    case VolumeKind::aabb:
      v.points = {volumes.aabb.min, volumes.aabb.max};
      break;
    case VolumeKind::obb: {
      const auto corners = volumes.obb.corners();
      v.points.assign(corners.begin(), corners.end());
      break;
    }
    case VolumeKind::kdop:
      v.points = volumes.kdop.polygon();
      break;
    case VolumeKind::hull:
      v.points = volumes.hull.points;
      break;
  }
  return v;
}

double submitted_area(const SubmittedVolume& v) {
  switch (v.kind) {
    case VolumeKind::circle:
      return std::numbers::pi * v.circle.radius * v.circle.radius;
    case VolumeKind::aabb:
      return (v.points[1].x - v.points[0].x) * (v.points[1].y - v.points[0].y);
    default:
      return std::fabs(polygon_signed_area(v.points));
  }
}

double submitted_perimeter(const SubmittedVolume& v) {
  switch (v.kind) {
    case VolumeKind::circle:
      return 2 * std::numbers::pi * v.circle.radius;
    case VolumeKind::aabb:
      return 2 * ((v.points[1].x - v.points[0].x) + (v.points[1].y - v.points[0].y));
    default: {
      double p = 0;
      for (std::size_t i = 0; i < v.points.size(); ++i)
        p += length(v.points[(i + 1) % v.points.size()] - v.points[i]);
      return v.points.size() == 2 ? p / 2 : p;
    }
  }
}

VolumeCheck check_submitted_volume(const SubmittedVolume& v, const std::vector<Vec2>& points,
                                   const SubmittedVolume& least, double size,
                                   const io::ExerciseParams& params) {
  VolumeCheck c;
  size = std::max(size, 1e-12);
  const double tol = params.enclose_tolerance * size;
  if (v.kind == VolumeKind::obb) {
    // A rectangle: its diagonals bisect each other and are equally long.
    const Vec2 m1 = (v.points[0] + v.points[2]) * 0.5;
    const Vec2 m2 = (v.points[1] + v.points[3]) * 0.5;
    const double d1 = length(v.points[2] - v.points[0]);
    const double d2 = length(v.points[3] - v.points[1]);
    if (length(m1 - m2) > tol || std::fabs(d1 - d2) > 2 * tol) {
      c.well_formed = false;
      c.problem = {"is not a rectangle with its corners in order around it",
                   "není obdélník s vrcholy popořadě kolem něj"};
    }
  }
  if (v.kind == VolumeKind::kdop || v.kind == VolumeKind::hull) {
    const std::vector<Vec2> poly = counter_clockwise(v.points);
    if (!is_convex(poly, tol)) {
      c.well_formed = false;
      c.problem = {"is not convex, or its corners are not in order around it",
                   "není konvexní nebo nemá vrcholy popořadě kolem sebe"};
    } else if (v.kind == VolumeKind::kdop) {
      for (std::size_t i = 0; i < poly.size() && c.well_formed; ++i) {
        const Vec2 d = poly[(i + 1) % poly.size()] - poly[i];
        if (length(d) <= 2 * tol) continue;
        const double angle = std::atan2(d.y, d.x) * 180 / std::numbers::pi;
        const double off = std::fabs(angle / 45 - std::round(angle / 45)) * 45;
        if (off > 4) {
          c.well_formed = false;
          c.problem = {"has a side " + point_text(poly[i]) + " - " +
                           point_text(poly[(i + 1) % poly.size()]) +
                           " that is not horizontal, vertical or at 45 degrees",
                       "má stranu " + point_text(poly[i], true) + " - " +
                           point_text(poly[(i + 1) % poly.size()], true) +
                           ", která není vodorovná, svislá ani pod 45 stupni"};
        }
      }
    }
  }
  if (!c.well_formed) return c;
  c.outside = -1e300;
  for (const Vec2 p : points) {
    const double d = outside(v, p, size);
    if (d > c.outside) {
      c.outside = d;
      c.worst = p;
    }
  }
  c.encloses = c.outside <= tol;
  c.area = submitted_area(v);
  // Read off a drawing, every side may lie up to the tolerance further out:
  // the least volume grown by it has the area A + P t + pi t^2 (Steiner).
  const double least_area = submitted_area(least);
  c.allowed = least_area + submitted_perimeter(least) * tol + std::numbers::pi * tol * tol;
  c.excess = std::max(0.0, excess_of(c.area, c.allowed, least_area, size));
  c.credit = c.encloses ? credit_of(c.excess, params) : 0;
  return c;
}

std::vector<CircleCell> circle_hierarchy(const Shape& body, int leaf_edges, int max_depth) {
  std::vector<CircleCell> cells;
  const std::vector<Segment> edges = outline_edges(body);
  if (edges.empty()) return cells;
  build_cells(edges, {}, leaf_edges, max_depth, cells);
  return cells;
}

GradingExercise prepare_volumes(const io::Exercise& exercise) {
  check_exercise(exercise);
  GradingExercise gx;
  gx.exercise = exercise;
  Part part;
  part.id = exercise.id;
  part.kind = exercise.kind;
  part.params = exercise.params;
  part.points = exercise.points;
  gx.parts.push_back(part);
  return gx;
}

// The reference as a student would write it: coordinates without the last
// bits of rounding noise (2.9999999999999996 -> 3).
double clean(double v) {
  return std::fabs(v) < 1e6 ? std::round(v * 1e9) / 1e9 + 0.0 : v;
}

SubmittedVolume cleaned(SubmittedVolume v) {
  v.circle = {{clean(v.circle.center.x), clean(v.circle.center.y)}, clean(v.circle.radius)};
  for (Vec2& p : v.points) p = {clean(p.x), clean(p.y)};
  return v;
}

Submission solve_volumes(const GradingExercise& gx) {
  const io::Exercise& ex = gx.exercise;
  Submission sub;
  sub.exercise = ex.id;
  sub.student = "reference";
  if (ex.kind == "volumes") {
    for (const SceneObject& o : ex.scene.objects) {
      const BoundingVolumes reference = bounding_volumes(o.shape, 8);
      SubmittedObjectVolumes entry;
      entry.object = o.id;
      std::vector<std::pair<double, VolumeKind>> by_area;
      for (const VolumeKind kind : kVolumeKinds) {
        entry.volumes.push_back(cleaned(reference_volume(reference, kind)));
        by_area.push_back({submitted_area(entry.volumes.back()), kind});
      }
      std::stable_sort(by_area.begin(), by_area.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      for (const auto& [area, kind] : by_area) entry.tightest.push_back(kind);
      sub.volumes.push_back(std::move(entry));
    }
    return sub;
  }
  for (const CircleCell& c :
       circle_hierarchy(ex.scene.objects.front().shape, ex.params.leaf_edges, ex.params.max_depth))
    sub.circle_nodes.push_back(
        {c.path, c.leaf, cleaned(SubmittedVolume{VolumeKind::circle, c.circle, {}, ""}).circle,
         ""});
  sub.children_range = std::array<int, 2>{2, 4};
  return sub;
}

GradeResult grade_volumes(const GradingExercise& gx, const Submission& sub) {
  GradeResult result;
  result.exercise = gx.exercise.id;
  result.student = sub.student;
  result.submission_file = sub.file;
  result.max_score = round2(gx.max_score());
  if (!sub.exercise.empty() && sub.exercise != gx.exercise.id)
    result.feedback.push_back({"Note: the submission names exercise " + io::quote(sub.exercise) +
                                   ", graded as " + gx.exercise.id + ".",
                               "Pozor: odevzdání uvádí úlohu " + io::quote(sub.exercise) +
                                   ", hodnoceno jako " + gx.exercise.id + "."});
  const bool bvc = gx.exercise.kind == "volumes";
  if (bvc && (!sub.circle_nodes.empty() || sub.children_range))
    result.feedback.push_back(
        {"A circle hierarchy that the exercise does not ask for was not "
         "graded.",
         "Hierarchie kružnic, kterou úloha nežádá, nebyla hodnocena."});
  if (!bvc && !sub.volumes.empty())
    result.feedback.push_back(
        {"Volumes of objects that the exercise does not ask for were not "
         "graded.",
         "Obálky objektů, které úloha nežádá, nebyly hodnoceny."});
  Judged j = bvc ? grade_bvc(gx, sub) : grade_ch(gx, sub);
  result.score = round2(std::clamp(j.score, 0.0, gx.max_score()));
  result.tests = std::move(j.tests);
  // The notes above give nothing away: their hints are themselves.
  for (FeedbackLine& line : result.feedback) line.hint = line.caption();
  for (FeedbackLine& line : j.feedback) {
    if (j.mistake && line.en == j.mistake->why.en && !result.first_mistake_hint)
      result.first_mistake_hint = line.hint;
    result.feedback.push_back(std::move(line));
  }
  if (j.mistake) result.first_mistake = j.mistake;
  if (j.figure) {
    if (j.figure->volumes && j.figure->volumes->title.en.empty() && j.mistake)
      j.figure->volumes->title = j.mistake->why;
    result.figures.push_back(std::move(*j.figure));
  }
  if (!result.first_mistake) {
    result.feedback.push_back({"Everything is right.", "Vše je správně."});
    result.feedback.back().hint = result.feedback.back().caption();
  }
  return result;
}

std::vector<render::VolumeCheckFigure> volume_sheet(const io::Exercise& ex) {
  render::VolumeCheckFigure task;
  task.title = {ex.id + ": " + ex.title.en, ex.id + ": " + ex.title.cs};
  task.notes = {ex.task};
  for (const SceneObject& o : ex.scene.objects) {
    task.shapes.push_back(o.shape);
    task.labels.push_back(o.id);
  }
  if (ex.kind != "volumes") task.labels.clear();  // the body alone: no id over its middle
  render::VolumeCheckFigure solution = task;
  solution.title = {ex.id + ": solution", ex.id + ": řešení"};
  solution.notes.clear();
  if (ex.kind == "volumes") {
    for (const SceneObject& o : ex.scene.objects) {
      const BoundingVolumes reference = bounding_volumes(o.shape, 8);
      std::vector<std::pair<double, VolumeKind>> by_area;
      for (const VolumeKind kind : kVolumeKinds) {
        const SubmittedVolume v = reference_volume(reference, kind);
        solution.expected.push_back(outline_of(v));
        by_area.push_back({submitted_area(v), kind});
      }
      std::stable_sort(by_area.begin(), by_area.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      Caption line{o.id + ":", o.id + ":"};
      for (std::size_t i = 0; i < by_area.size(); ++i) {
        const Caption name = volume_names(by_area[i].second);
        const Caption area{num(by_area[i].first), num(by_area[i].first, true)};
        for (auto [text, word, number] :
             {std::tuple{&line.en, &name.en, &area.en}, std::tuple{&line.cs, &name.cs, &area.cs}}) {
          text->append(i == 0 ? " " : " < ");
          text->append(*word);
          text->append(" ");
          text->append(*number);
        }
      }
      solution.notes.push_back(line);
    }
    solution.notes.push_back(
        {"blue: circle, orange: AABB, green: OBB, pink: 8-DOP, yellow: convex hull",
         "modře kružnice, oranžově AABB, zeleně OBB, růžově 8-DOP, žlutě konvexní obal"});
  } else {
    const std::vector<CircleCell> cells =
        circle_hierarchy(ex.scene.objects.front().shape, ex.params.leaf_edges, ex.params.max_depth);
    int leaves = 0;
    int depth = 0;
    std::string list;
    solution.labels.clear();
    for (const CircleCell& c : cells) {
      render::VolumeOutline o = circle_outline(c.circle);
      o.label = path_text(c.path);
      o.weight = std::max(0.35, 1.0 - 0.3 * static_cast<double>(c.path.size()));
      o.level = static_cast<int>(c.path.size());
      solution.expected.push_back(o);
      solution.cells.push_back(c.box);
      leaves += c.leaf ? 1 : 0;
      depth = std::max(depth, static_cast<int>(c.path.size()));
      if (!list.empty()) list += ", ";
      list += path_text(c.path);
      if (c.leaf) list += '*';
    }
    const std::string n = std::to_string(cells.size());
    const std::string l = std::to_string(leaves);
    const std::string d = std::to_string(depth);
    solution.notes = {
        {"nodes (* a leaf): " + list, "uzly (* list): " + list},
        {n + " nodes, " + l + " leaves, depth " + d +
             "; a node has 2 to 4 children (the lecture's 2 to 8 counts octants, in 3D)",
         n + " uzlů, " + l + " listů, hloubka " + d +
             "; uzel má 2 až 4 potomky (2 až 8 z přednášky počítá oktanty ve 3D)"},
        // The colours of render::detail::level_style.
        {"circles by depth: the root grey, depth 1 purple, depth 2 brown, depth 3 teal",
         "kružnice podle hloubky: kořen šedě, hloubka 1 fialově, hloubka 2 hnědě, hloubka 3 "
         "tyrkysově"}};
  }
  return {task, solution};
}

// ---------------------------------------------------------------------------
// Variants

namespace {

// std::mt19937's raw output only: the same numbers on every platform.
struct VariantDice {
  std::mt19937 engine;
  VariantDice(std::uint32_t seed, int index)
      : engine(seed * 2654435761u + static_cast<std::uint32_t>(index) * 40503u + 17u) {}
  double unit() { return static_cast<double>(engine()) / 4294967296.0; }
  double between(double lo, double hi) { return lo + (hi - lo) * unit(); }
};

double snap_half(double v) {
  return std::round(v * 2) / 2;
}

bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = cross(b - a, c - a);
  const double d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c);
  const double d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0) || d1 == 0 || d2 == 0) &&
         ((d3 > 0) != (d4 > 0) || d3 == 0 || d4 == 0);
}

// No two edges meet except neighbours at their shared corner, no repeated corner.
bool is_simple(const std::vector<Vec2>& p) {
  const std::size_t n = p.size();
  if (n < 3 || std::fabs(polygon_signed_area(p)) <= 0) return false;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = i + 1; k < n; ++k) {
      if (p[i] == p[k]) return false;
      const bool neighbours = k == i + 1 || (i == 0 && k == n - 1);
      if (neighbours) continue;
      if (segments_cross(p[i], p[(i + 1) % n], p[k], p[(k + 1) % n])) return false;
    }
  // A corner on a neighbour's line folds the outline back.
  for (std::size_t i = 0; i < n; ++i)
    if (cross(p[(i + 1) % n] - p[i], p[(i + 2) % n] - p[(i + 1) % n]) == 0) return false;
  return true;
}

std::optional<Shape> moved_shape(const Shape& shape, VariantDice& dice) {
  const Vec2 c = bounds(shape).center();
  const double angle = dice.between(-30, 30) * std::numbers::pi / 180;
  const double scale = dice.between(0.85, 1.15);
  const Vec2 shift{dice.between(-1.5, 1.5), dice.between(-1.5, 1.5)};
  auto move = [&](Vec2 p) {
    const Vec2 d = (p - c) * scale;
    const Vec2 turned{d.x * std::cos(angle) - d.y * std::sin(angle),
                      d.x * std::sin(angle) + d.y * std::cos(angle)};
    const Vec2 q = c + turned + shift;
    return Vec2{snap_half(q.x), snap_half(q.y)};
  };
  if (const auto* poly = std::get_if<Polygon>(&shape)) {
    Polygon out = *poly;
    for (Vec2& p : out.points) p = move(p);
    if (!is_simple(out.points)) return std::nullopt;
    return out;
  }
  if (const auto* circle = std::get_if<Circle>(&shape)) {
    Circle out = *circle;
    out.center = move(circle->center);
    out.radius = std::max(0.5, snap_half(circle->radius * scale));
    return out;
  }
  if (const auto* seg = std::get_if<Segment>(&shape)) {
    const Segment out{move(seg->a), move(seg->b)};
    if (out.a == out.b) return std::nullopt;
    return out;
  }
  if (const auto* rect = std::get_if<Rect>(&shape)) {
    // A rectangle stays axis-parallel: moved and scaled only.
    const Vec2 lo = move(c + (rect->min - c));
    const Vec2 size{snap_half(rect->width() * scale), snap_half(rect->height() * scale)};
    if (size.x <= 0 || size.y <= 0) return std::nullopt;
    return Rect{lo, lo + size};
  }
  return std::nullopt;
}

struct ShapeCharacter {
  bool obb_beats_aabb = false;
  bool kdop_differs = false;
};

ShapeCharacter character_of_shape(const Shape& shape) {
  const BoundingVolumes v = bounding_volumes(shape, 8);
  ShapeCharacter c;
  c.obb_beats_aabb = v.obb.area() < 0.95 * v.aabb.area();
  c.kdop_differs = v.kdop.area() < 0.97 * v.aabb.area() && v.kdop.area() > 1.03 * v.hull.area();
  return c;
}

}  // namespace

std::vector<VolumeVariant> volume_variants(const io::Exercise& original, int count,
                                           std::uint32_t seed) {
  if (count < 1 || count > 99)
    throw InputError("", "--count", "must be from 1 to 99, got " + std::to_string(count));
  prepare_volumes(original);
  const bool bvc = original.kind == "volumes";
  std::vector<ShapeCharacter> wanted;
  for (const SceneObject& o : original.scene.objects) wanted.push_back(character_of_shape(o.shape));
  std::size_t original_nodes = 0;
  int original_depth = 0;
  if (!bvc)
    for (const CircleCell& c :
         circle_hierarchy(original.scene.objects.front().shape, original.params.leaf_edges,
                          original.params.max_depth)) {
      ++original_nodes;
      original_depth = std::max(original_depth, static_cast<int>(c.path.size()));
    }
  std::vector<VolumeVariant> out;
  constexpr int kAttempts = 4000;
  for (int index = 1; index <= count; ++index) {
    VariantDice dice(seed, index);
    bool found = false;
    for (int attempt = 1; attempt <= kAttempts && !found; ++attempt) {
      Scene scene = original.scene;
      bool ok = true;
      std::vector<Rect> taken;
      for (std::size_t i = 0; i < scene.objects.size() && ok; ++i) {
        const std::optional<Shape> moved = moved_shape(scene.objects[i].shape, dice);
        if (!moved) {
          ok = false;
          break;
        }
        const Rect b = bounds(*moved);
        // Inside the bounds with room for the circle, and clear of the others.
        const Circle around = enclosing_circle(points_to_enclose(*moved));
        const Rect& sb = scene.bounds;
        ok = around.center.x - around.radius >= sb.min.x &&
             around.center.x + around.radius <= sb.max.x &&
             around.center.y - around.radius >= sb.min.y &&
             around.center.y + around.radius <= sb.max.y;
        for (const Rect& t : taken)
          ok = ok && (b.max.x + 0.5 < t.min.x || t.max.x + 0.5 < b.min.x ||
                      b.max.y + 0.5 < t.min.y || t.max.y + 0.5 < b.min.y);
        if (!ok) break;
        if (bvc) {
          const ShapeCharacter c = character_of_shape(*moved);
          ok = (!wanted[i].obb_beats_aabb || c.obb_beats_aabb) &&
               (!wanted[i].kdop_differs || c.kdop_differs);
        }
        taken.push_back(b);
        scene.objects[i].shape = *moved;
      }
      if (!ok) continue;
      if (!bvc) {
        std::size_t nodes = 0;
        int depth = 0;
        for (const CircleCell& c :
             circle_hierarchy(scene.objects.front().shape, original.params.leaf_edges,
                              original.params.max_depth)) {
          ++nodes;
          depth = std::max(depth, static_cast<int>(c.path.size()));
        }
        if (std::abs(depth - original_depth) > 1 ||
            std::fabs(static_cast<double>(nodes) - static_cast<double>(original_nodes)) >
                0.4 * static_cast<double>(original_nodes))
          continue;
      }
      io::Exercise candidate = original;
      candidate.file.clear();
      char id[16];
      std::snprintf(id, sizeof id, "-v%02d", index);
      candidate.id = original.id + id;
      candidate.title.en += " (variant " + std::to_string(index) + ")";
      candidate.title.cs += " (varianta " + std::to_string(index) + ")";
      scene.name = candidate.id;
      candidate.scene = std::move(scene);
      candidate.scene_file.clear();
      candidate = io::exercise_from_json(io::exercise_to_json(candidate), "", ".");
      out.push_back({std::move(candidate), attempt});
      found = true;
    }
    if (!found)
      throw InputError(original.file, "",
                       "no variant " + std::to_string(index) + " of " + original.id +
                           " keeps its character after " + std::to_string(kAttempts) + " attempts");
  }
  return out;
}

}  // namespace scenetree::grade
