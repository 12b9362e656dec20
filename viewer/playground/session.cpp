#include "session.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>

#include <scenetree/core/error.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/render/canvas.hpp>
#include <scenetree/render/panels.hpp>
#include <scenetree/render/render.hpp>
#include <scenetree/structures/bvh.hpp>
#include <scenetree/structures/kdtree.hpp>
#include <scenetree/structures/volume_tree.hpp>

namespace scenetree::playground {

namespace {

int whole_number(const json& value, const std::string& pointer, int lo, int hi) {
  if (!value.is_number_integer() || value.get<long long>() < lo || value.get<long long>() > hi)
    throw InputError("", pointer,
                     "expected a whole number from " + std::to_string(lo) + " to " +
                         std::to_string(hi) + ", got " + io::describe(value));
  return static_cast<int>(value.get<long long>());
}

std::string one_of(const json& value, const std::string& pointer,
                   const std::vector<std::string>& allowed) {
  if (value.is_string()) {
    const std::string text = value.get<std::string>();
    if (std::find(allowed.begin(), allowed.end(), text) != allowed.end()) return text;
  }
  std::string names;
  for (const std::string& name : allowed) names += (names.empty() ? "" : ", ") + name;
  throw InputError("", pointer, "expected one of " + names + ", got " + io::describe(value));
}

// A ray for a scene without one: from near its bottom-left corner towards
// its centre, so that it crosses the structure.
Ray default_ray(const Scene& scene) {
  const Rect b = scene.bounds;
  const Vec2 size{b.max.x - b.min.x, b.max.y - b.min.y};
  const Vec2 origin{b.min.x + 0.04 * size.x, b.min.y + 0.1 * size.y};
  const Vec2 to{b.min.x + 0.9 * size.x, b.min.y + 0.75 * size.y};
  Ray ray;
  ray.origin = origin;
  ray.direction = {to.x - origin.x, to.y - origin.y};
  if (ray.direction.x == 0 && ray.direction.y == 0) ray.direction = {1, 0};
  return ray;
}

// The scene panel's box: draw_scene_panel clips to it first thing in its
// group ("scene": save, the box as a rectangle, clip).
std::optional<render::Box> scene_panel_box(const render::DisplayList& list) {
  const auto& ops = list.pages().front().ops;
  for (std::size_t i = 0; i + 1 < ops.size(); ++i) {
    if (ops[i].kind != render::DrawOp::Kind::begin_group || ops[i].text != "scene") continue;
    for (std::size_t j = i + 1; j < ops.size() && j < i + 4; ++j) {
      if (ops[j].kind == render::DrawOp::Kind::path && !ops[j].path.empty() &&
          ops[j].path.front().verb == 'R') {
        const auto& v = ops[j].path.front().v;
        return render::Box{v[0], v[1], v[2], v[3]};
      }
    }
  }
  return std::nullopt;
}

// The page paints to a thousandth of a pixel (a frame is at most 4000
// wide): seven significant digits are more than it reads.
constexpr int kPageDigits = 7;

// The JSON text of `fields` with one more member, `key`, whose value is JSON
// text already: a display list, written directly (render::to_json_text),
// which is most of a frame's answer.
std::string with_text_member(const json& fields, const char* key, const std::string& value) {
  std::string text = fields.dump();
  text.pop_back();  // its closing brace
  if (text.size() > 1) text += ',';
  text += '"';
  text += key;
  text += "\":";
  text += value;
  text += '}';
  return text;
}

// Where a frame's scene panel maps the world (y up) onto the page (y down):
// page x = left + (x - world[0]) * scale, page y = top + (world[3] - y) *
// scale. The page lays its handles over the frame with it; the display list
// itself goes beside it (with_text_member).
json frame_view(const render::DisplayList& list, const render::Theme& theme, const Scene& scene,
                const render::detail::SceneMarks& marks) {
  json out;
  if (const auto box = scene_panel_box(list)) {
    render::ApproximateTextMeasurer measurer;
    render::DisplayList scratch(theme.width, theme.height, theme.font, measurer);
    const render::detail::Canvas canvas(scratch, theme.width, theme.height);
    const render::detail::WorldView v =
        render::detail::scene_panel_view(canvas, theme, scene, marks, *box);
    out["view"] = {
        {"world", json::array({v.world.min.x, v.world.min.y, v.world.max.x, v.world.max.y})},
        {"scale", v.scale},
        {"left", v.left},
        {"top", v.top},
        {"panel", json::array({box->x, box->y, box->w, box->h})}};
  } else {
    out["view"] = nullptr;
  }
  return out;
}

render::Theme page_theme(const json& request, const Options& options) {
  render::Theme theme;
  theme.language = options.language;
  if (request.contains("width"))
    theme.width = whole_number(request.at("width"), "/width", 200, 4000);
  if (request.contains("height"))
    theme.height = whole_number(request.at("height"), "/height", 200, 4000);
  return theme;
}

}  // namespace

json options_to_json(const Options& o) {
  json out;
  out["max_depth"] = o.max_depth ? json(*o.max_depth) : json(nullptr);
  out["max_objects"] = o.max_objects;
  out["split"] = o.split;
  out["method"] = o.method;
  out["volume"] = o.volume;
  out["cells"] = o.cells ? json::array({o.cells->first, o.cells->second}) : json(nullptr);
  out["candidates"] = o.candidates;
  out["leaf_edges"] = o.leaf_edges;
  out["density"] = o.density;
  out["mode"] = o.mode == TraversalMode::lecture ? "lecture" : "exact";
  out["mailbox"] = o.mailbox;
  out["tree"] = o.exercise_tree ? "exercise" : "build";
  out["language"] = o.language;
  return out;
}

Options options_from_json(const json& value, const Options& base) {
  if (!value.is_object())
    throw InputError("", "/options", "expected an object, got " + io::describe(value));
  Options o = base;
  for (const auto& [key, v] : value.items()) {
    const std::string at = "/options/" + io::escape_pointer_token(key);
    if (key == "max_depth") {
      if (v.is_null())
        o.max_depth.reset();
      else
        o.max_depth = whole_number(v, at, 0, 64);
    } else if (key == "max_objects") {
      o.max_objects = whole_number(v, at, 0, 1000000);
    } else if (key == "split") {
      o.split = one_of(v, at, {"midpoint", "median", "sah"});
    } else if (key == "method") {
      o.method = one_of(v, at, {"bottom-up", "median", "sah"});
    } else if (key == "volume") {
      o.volume = one_of(v, at, {"aabb", "circle", "obb", "kdop8"});
    } else if (key == "cells") {
      if (v.is_null()) {
        o.cells.reset();
      } else if (v.is_array() && v.size() == 2) {
        o.cells = std::pair{whole_number(v[0], at + "/0", 1, 1024),
                            whole_number(v[1], at + "/1", 1, 1024)};
      } else {
        throw InputError("", at, "expected [nx, ny] or null, got " + io::describe(v));
      }
    } else if (key == "candidates") {
      o.candidates = whole_number(v, at, 1, 100000);
    } else if (key == "leaf_edges") {
      o.leaf_edges = whole_number(v, at, 2, 1000000);
    } else if (key == "density") {
      if (!v.is_number() || !(v.get<double>() >= 1e-6 && v.get<double>() <= 1e6))
        throw InputError("", at, "expected a number from 1e-6 to 1e6, got " + io::describe(v));
      o.density = v.get<double>();
    } else if (key == "mode") {
      o.mode = one_of(v, at, {"lecture", "exact"}) == "lecture" ? TraversalMode::lecture
                                                                : TraversalMode::exact;
    } else if (key == "mailbox") {
      if (!v.is_boolean())
        throw InputError("", at, "expected true or false, got " + io::describe(v));
      o.mailbox = v.get<bool>();
    } else if (key == "tree") {
      o.exercise_tree = one_of(v, at, {"exercise", "build"}) == "exercise";
    } else if (key == "language") {
      o.language = one_of(v, at, {"en", "cs"});
    } else {
      throw InputError("", at, "unknown member " + io::quote(key));
    }
  }
  return o;
}

json Session::handle(const json& request) {
  return json::parse(handle(request.dump()));
}

std::string Session::handle(const std::string& text) {
  try {
    const json request = io::parse_json(text, "request");
    if (!request.is_object() || !request.contains("op") || !request.at("op").is_string())
      throw InputError("", "/op", "a request names its \"op\"");
    const std::string op = request.at("op").get<std::string>();
    if (op == "load") return load(request).dump();
    if (op == "update") {
      // With "step": that step's frame too, as "frame".
      const json out = update(request);
      return request.contains("step") ? with_text_member(out, "frame", frame(request)) : out.dump();
    }
    if (op == "frame") return frame(request);
    if (op == "locate") return locate(request);
    if (op == "grade") return grade(request);
    if (op == "state") return state().dump();
    throw InputError(
        "", "/op", "unknown op " + io::quote(op) + " (load, update, frame, locate, grade, state)");
  } catch (const InputError& e) {
    return json{{"error", e.message()}}.dump();
  } catch (const std::exception& e) {
    return json{{"error", e.what()}}.dump();
  }
}

json Session::load(const json& request) {
  if (!request.contains("document")) throw InputError("", "/document", "missing");
  const json& document = request.at("document");
  const std::string format = io::format_of(document);
  Session next;
  if (format == io::kExerciseFormat) {
    io::Exercise ex = io::exercise_from_json(document, "document", "");
    const std::optional<StructureKind> kind = io::structure_kind_of(ex.kind);
    if (!kind)
      throw InputError("document", "/kind", "the playground shows structures, not " + ex.kind);
    next.scene_ = ex.scene;
    next.exercise_scene_ = io::scene_to_json(ex.scene);
    next.structure_ = to_string(*kind);
    next.options_.max_depth = ex.params.max_depth;
    next.options_.max_objects = ex.params.max_objects;
    next.options_.split = ex.params.split;
    next.options_.method = ex.params.method;
    if (ex.params.nx > 0) next.options_.cells = std::pair{ex.params.nx, ex.params.ny};
    next.options_.leaf_edges = ex.params.leaf_edges;
    next.options_.mode = ex.params.mode;
    next.options_.mailbox = ex.params.mailbox;
    next.options_.exercise_tree = ex.tree.has_value();
    next.ray_ = ex.scene.rays.empty() ? default_ray(ex.scene)
                                      : ex.scene.rays.at(static_cast<std::size_t>(ex.ray));
    // Grading is of the exercise as given, whatever the page moves since.
    try {
      next.grading_ = std::make_shared<const grade::GradingExercise>(grade::prepare(ex));
    } catch (const InputError&) {
      // An exercise the grader cannot solve is still shown; it is not graded.
    }
    next.exercise_ = std::move(ex);
  } else {
    next.scene_ = io::scene_from_json(document, "document");
    next.ray_ = next.scene_.rays.empty() ? default_ray(next.scene_) : next.scene_.rays.front();
  }
  if (request.contains("options"))
    next.options_ = options_from_json(request.at("options"), next.options_);
  next.retrace();
  *this = std::move(next);
  json out = state();
  if (exercise_) {
    out["exercise"] = {{"id", exercise_->id},
                       {"kind", exercise_->kind},
                       {"title", {{"en", exercise_->title.en}, {"cs", exercise_->title.cs}}},
                       {"has_tree", exercise_->tree.has_value()},
                       {"gradable", grading_ != nullptr}};
  } else {
    out["exercise"] = nullptr;
  }
  json names = json::array();
  for (const StructureKind kind : structure_kinds()) names.push_back(to_string(kind));
  out["structures"] = names;
  return out;
}

json Session::update(const json& request) {
  // All or nothing: a wrong value leaves the session as it was.
  Session next = *this;
  if (request.contains("scene"))
    next.scene_ = io::scene_from_json(request.at("scene"), "scene", "/scene");
  if (request.contains("structure")) {
    const json& s = request.at("structure");
    if (!s.is_string() || !parse_structure(s.get<std::string>()))
      throw InputError("", "/structure",
                       "expected one of " + structure_names() + ", got " + io::describe(s));
    next.structure_ = s.get<std::string>();
  }
  if (request.contains("options"))
    next.options_ = options_from_json(request.at("options"), next.options_);
  if (request.contains("ray")) next.ray_ = io::ray_from_json(request.at("ray"), "ray", "/ray");
  next.retrace();
  *this = std::move(next);
  return state();
}

void Session::retrace() {
  const StructureKind kind = *parse_structure(structure_);
  const bool own_tree = options_.exercise_tree && exercise_ && exercise_->tree &&
                        io::structure_kind_of(exercise_->kind) == kind;
  if (own_tree) {
    // The exercise's leaf lists hold for its own scene; once a body moves,
    // every leaf takes its bodies by the overlap rule.
    // (An empty list would mean "all given".)
    const bool unchanged = io::scene_to_json(scene_) == exercise_scene_;
    built_ =
        structure_from_model(*exercise_->tree, scene_,
                             unchanged ? exercise_->leaf_objects_given
                                       : std::vector<bool>(exercise_->tree->nodes.size(), false));
  } else {
    StructureOptions s;
    s.max_depth = options_.max_depth;
    s.max_objects = options_.max_objects;
    parse_split_rule(options_.split, s.split);
    parse_bvh_build_method(options_.method, s.method);
    parse_volume_kind(options_.volume, s.bvh_volume);
    s.candidates = options_.candidates;
    s.leaf_edges = options_.leaf_edges;
    s.density = options_.density;
    if (options_.cells && structure_facts(kind).layout == NodeLayout::cells) {
      s.nx = options_.cells->first;
      s.ny = options_.cells->second;
    }
    built_ = build_structure(kind, scene_, s);
  }
  trace_ = built_->trace(scene_, ray_, TraversalOptions{options_.mode, options_.mailbox});
}

json Session::state() const {
  json out;
  out["scene"] = io::scene_to_json(scene_);
  out["structure"] = structure_;
  out["options"] = options_to_json(options_);
  out["ray"] = io::ray_to_json(ray_);
  out["trace"] = io::trace_to_json(trace_);
  return out;
}

std::string Session::frame(const json& request) const {
  int step = 0;
  const int count = static_cast<int>(trace_.steps.size());
  if (request.contains("step")) step = whole_number(request.at("step"), "/step", 0, 1 << 30);
  step = std::clamp(step, 0, std::max(0, count - 1));
  const render::Theme theme = page_theme(request, options_);
  const render::ApproximateTextMeasurer measurer;
  const render::DisplayList list = render::draw_step(trace_, step, theme, measurer);
  render::detail::SceneMarks marks;
  marks.tree = &trace_.tree;
  marks.rays = {trace_.ray};
  json out = frame_view(list, theme, trace_.scene, marks);
  out["step"] = step;
  return with_text_member(out, "display_list", render::to_json_text(list, kPageDigits));
}

std::string Session::locate(const json& request) const {
  if (!request.contains("point")) throw InputError("", "/point", "missing");
  const json& p = request.at("point");
  if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number() ||
      !std::isfinite(p[0].get<double>()) || !std::isfinite(p[1].get<double>()))
    throw InputError("", "/point", "expected [x, y], got " + io::describe(p));
  const Vec2 point{p[0].get<double>(), p[1].get<double>()};
  const TreePointQuery query = built_->locate(scene_, point);
  const render::Theme theme = page_theme(request, options_);
  const render::ApproximateTextMeasurer measurer;
  const render::DisplayList list =
      render::draw_point_query_figure(scene_, trace_.tree, point, query, theme, measurer);
  render::detail::SceneMarks marks;
  marks.tree = &trace_.tree;
  marks.entered_nodes = query.nodes_entered;
  marks.query_point = point;
  json out = frame_view(list, theme, scene_, marks);
  json objects = json::array();
  for (const int o : query.objects)
    objects.push_back(scene_.objects.at(static_cast<std::size_t>(o)).id);
  out["objects"] = objects;
  out["nodes_entered"] = query.nodes_entered;
  out["object_tests"] = query.object_tests;
  return with_text_member(out, "display_list", render::to_json_text(list, kPageDigits));
}

std::string Session::grade(const json& request) const {
  if (!grading_)
    throw InputError("", "/op", "only an exercise is graded, and this page shows a scene");
  if (!request.contains("submission") || !request.at("submission").is_string())
    throw InputError("", "/submission", "expected the submission's text (the notation or JSON)");
  const std::string lang = request.contains("language")
                               ? one_of(request.at("language"), "/language", {"en", "cs"})
                               : options_.language;
  // Through a file, as `scenetree grade` reads one: the same reader, the
  // same messages ("submission.txt: line 2, ..."), the same name for a
  // submission that names no student. In the page the file lives in
  // emscripten's memory file system, whose working folder is "/".
  const std::filesystem::path path = "submission.txt";
  {
    std::ofstream out(path, std::ios::binary);
    out << request.at("submission").get<std::string>();
    if (!out) throw EnvironmentError("cannot write " + path.string());
  }
  grade::GradeResult result = grade::grade_file(*grading_, path.string());
  std::filesystem::remove(path);
  result = grade::revealed(result, grading_->reveal);
  json out;
  out["grade"] = grade::grade_to_json(result, lang);
  out["feedback"] = grade::feedback_text(result, lang);
  out["reveal"] = grade::to_string(grading_->reveal);
  // The first figure (the step of the first mistake, or the tree), drawn
  // by the library as the grader's files are: the mistake marked, headed by
  // the exercise and the student.
  std::string figure = "null";
  if (!result.figures.empty()) {
    const grade::Figure& f = result.figures.front();
    render::Theme theme = page_theme(request, options_);
    theme.language = lang;
    const render::ApproximateTextMeasurer measurer;
    const render::DisplayList list =
        grade::draw_figure(grade::figure_for_student(f, result), theme, measurer);
    figure = with_text_member({{"name", f.name}}, "display_list",
                              render::to_json_text(list, kPageDigits));
  }
  return with_text_member(out, "figure", figure);
}

}  // namespace scenetree::playground
