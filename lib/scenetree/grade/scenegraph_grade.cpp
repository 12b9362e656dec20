#include <scenetree/grade/scenegraph_grade.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade_internal.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/io/scenegraph_io.hpp>
#include <scenetree/render/scenegraph.hpp>
#include <scenetree/trace/captions.hpp>

namespace scenetree::grade {

namespace {

using json = nlohmann::ordered_json;
using io::quote;
using io::Reader;

double round2(double v) {
  return std::round(v * 100) / 100;
}

// A number of the feedback: two decimals at most, a decimal comma in Czech.
std::string num(double v, bool cs = false) {
  return captions::short_number(v, cs);
}

// "(9.3, 0)", in Czech "[9,3; 0]".
std::string point_text(Vec2 p, bool cs = false) {
  return captions::short_point(p, cs);
}

// A submitted graph may multiply its shapes with pointers: a hand-made answer
// needs few, so the limits are tight and a hostile one fails fast.
EvaluationOptions submission_limits() {
  EvaluationOptions o;
  o.max_drawables = 10'000;
  o.max_visits = 1'000'000;
  o.max_trace_steps = 20'000;
  return o;
}

const std::string& kind_of(const GradingExercise& gx) {
  return gx.exercise.kind;
}

// ---------------------------------------------------------------------------
// The rubric

SceneGraphRubric default_rubric(const std::string& kind, double points) {
  SceneGraphRubric r;
  if (kind == "scenegraph-order") {
    r.order = points * 0.5;
    r.stacks = points * 0.3;
    r.drawn = points * 0.2;
  } else if (kind == "scenegraph-pointers") {
    r.geometry = points * 0.5;
    r.appearance = points * 0.2;
    r.nodes = points * 0.3;
  } else {
    r.geometry = points * 0.7;
    r.appearance = points * 0.3;
  }
  return r;
}

SceneGraphRubric read_rubric(const io::Exercise& ex) {
  SceneGraphRubric r = default_rubric(ex.kind, ex.points);
  if (ex.rubric.is_null()) return r;
  const Reader root(ex.rubric, ex.file, "/rubric");
  const bool order = ex.kind == "scenegraph-order";
  const bool pointers = ex.kind == "scenegraph-pointers";
  const io::ObjectReader o = order ? io::ObjectReader(root, {"order", "stacks", "drawn"})
                             : pointers
                                 ? io::ObjectReader(root, {"geometry", "appearance", "nodes"})
                                 : io::ObjectReader(root, {"geometry", "appearance"});
  // Either every weight or none: the weights must add up to the points.
  SceneGraphRubric given;
  double total = 0;
  const auto read = [&](const char* key, double& slot) {
    const Reader v = o.required(key);
    slot = v.number_at_least(0);
    total += slot;
  };
  if (order) {
    read("order", given.order);
    read("stacks", given.stacks);
    read("drawn", given.drawn);
  } else {
    read("geometry", given.geometry);
    read("appearance", given.appearance);
    if (pointers) read("nodes", given.nodes);
  }
  if (std::abs(total - ex.points) > 1e-9)
    root.fail("the weights add up to " + num(total) + ", the exercise has " + num(ex.points) +
              " points");
  return given;
}

// ---------------------------------------------------------------------------
// Names

// How the order exercise names a node: its id, or its path without one.
std::string node_name(const SceneGraph& g, int node) {
  const std::string& id = g.node(node).id;
  return id.empty() ? g.display_path(node) : id;
}

std::string normal_colour(const std::optional<std::string>& c) {
  if (!c) return "";
  std::string hex = render::colour_hex(*c, *c);
  std::transform(hex.begin(), hex.end(), hex.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return hex;
}

bool is_identity(const Affine2& m) {
  const double eps = 1e-9;
  return std::abs(m.a - 1) <= eps && std::abs(m.b) <= eps && std::abs(m.c) <= eps &&
         std::abs(m.d - 1) <= eps && std::abs(m.e) <= eps && std::abs(m.f) <= eps;
}

bool same_number(const std::optional<double>& a, const std::optional<double>& b) {
  if (!a || !b) return !a && !b;
  return std::abs(*a - *b) <= 1e-6;
}

std::string appearance_text(const Appearance& a, bool cs) {
  std::vector<std::string> parts;
  if (a.fill) parts.push_back(std::string(cs ? "výplň: " : "fill ") + colour_words(*a.fill, cs));
  if (a.stroke) parts.push_back(std::string(cs ? "obrys " : "stroke ") + *a.stroke);
  if (a.texture) parts.push_back(std::string(cs ? "textura " : "texture ") + *a.texture);
  if (a.kd) parts.push_back("kd " + num(*a.kd, cs));
  if (a.ks) parts.push_back("ks " + num(*a.ks, cs));
  if (parts.empty()) return cs ? "výchozí vzhled" : "the default appearance";
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : captions::list_separator(cs)) + p;
  return out;
}

std::string names_text(const std::vector<std::string>& names) {
  std::string out = "[";
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out + "]";
}

using detail::where_cs;

// A node reached through a pointer (itself the pointer's target, or inside
// it) takes the state in force at the pointer.
Caption pointer_state(const SceneGraph& g, const EvaluationTrace& trace, std::size_t at) {
  const EvaluationStep& step = trace.steps[at];
  int through = step.through;
  for (std::size_t r = at; through < 0 && r-- > 0;) {
    const EvaluationStep& s = trace.steps[r];
    if (s.action == EvaluationAction::enter && s.through >= 0 &&
        std::find(step.stack.begin(), step.stack.end(), s.node) != step.stack.end())
      through = s.through;
  }
  if (through < 0) return {};
  const std::string use = node_name(g, through);
  return {" This " + node_name(g, step.node) + " is reached through pointer " + use +
              ": it is evaluated with the state in force at " + use +
              "'s place, not with the state where it is written.",
          " K uzlu " + node_name(g, step.node) + " se tu dojde přes ukazatel " + use +
              ": vyhodnotí se se stavem platným v místě ukazatele " + use +
              ", ne se stavem v místě, kde je zapsán."};
}

// ---------------------------------------------------------------------------
// Reading the submitted graph

struct ReadGraph {
  std::optional<SceneGraph> graph;
  Evaluation evaluation;
  Caption error;  ///< why it cannot be graded
};

ReadGraph read_graph(const Submission& sub) {
  ReadGraph out;
  if (sub.graph.is_null()) {
    out.error = {"The submission has no scene graph (\"graph\", or a scenetree/scenegraph@1 file).",
                 "Odevzdání neobsahuje graf scény (\"graph\" nebo soubor scenetree/scenegraph@1)."};
    return out;
  }
  const std::string& where = sub.graph_pointer;
  std::vector<std::string> pointers;
  try {
    out.graph = io::scenegraph_from_json(sub.graph, sub.file, where, &pointers);
    out.evaluation = evaluate(*out.graph, submission_limits());
  } catch (const InputError& e) {
    out.graph.reset();
    out.error = {"The scene graph breaks a rule: " + e.message(),
                 "Graf scény porušuje pravidlo: " + e.message()};
  } catch (const SceneGraphError& e) {
    const InputError error = io::to_input_error(e, sub.file, pointers);
    out.graph.reset();
    out.error = {"The scene graph cannot be evaluated: " + error.message(),
                 "Graf scény nelze vyhodnotit: " + error.message()};
  }
  return out;
}

Rect world_bounds(const SceneGraph& g, const Evaluation& e) {
  Rect all{{0, 0}, {0, 0}};
  bool any = false;
  for (const Drawable& d : e.drawables) {
    const WorldShape w = world_shape(g.node(d.node).shape, d.matrix);
    for (Vec2 p : w.points) {
      if (!any) all = {p, p};
      any = true;
      all.min = {std::min(all.min.x, p.x), std::min(all.min.y, p.y)};
      all.max = {std::max(all.max.x, p.x), std::max(all.max.y, p.y)};
    }
  }
  return all;
}

double tolerance_of(const SceneGraph& g, const Evaluation& e) {
  const Rect b = world_bounds(g, e);
  return 1e-3 * std::max({1.0, b.width(), b.height()});
}

std::string shape_where(const WorldShape& w, bool cs = false) {
  if (w.points.empty()) return "";
  if (w.kind == WorldShape::Kind::circle) return point_text(w.points[0], cs);
  std::string out;
  for (std::size_t i = 0; i < w.points.size() && i < 4; ++i)
    out += (i ? " " : "") + point_text(w.points[i], cs);
  if (w.points.size() > 4) out += " …";
  return out;
}

// ---------------------------------------------------------------------------
// Grading a built graph

void add_test(GradeResult& r, const std::string& name, double score, double max,
              const Caption& output) {
  r.tests.push_back({name, round2(score), round2(max), output});
}

void grade_graph(const GradingExercise& gx, const Submission& sub, GradeResult& result) {
  const SceneGraphRubric rubric = scenegraph_rubric(gx);
  const SceneGraph& ref = *gx.exercise.graph;
  const Evaluation want = evaluate(ref);
  const ReadGraph got = read_graph(sub);
  const bool pointers = kind_of(gx) == "scenegraph-pointers";
  if (!got.graph) {
    result.feedback.push_back(got.error);
    add_test(result, "graph", 0, result.max_score, got.error);
    result.first_mistake =
        Mistake{gx.exercise.id, 0,       sub.graph.is_null() ? "" : sub.graph_pointer,
                nullptr,        nullptr, got.error};
    return;
  }
  const SceneGraph& g = *got.graph;
  const Evaluation& have = got.evaluation;
  const double tol = tolerance_of(ref, want);

  // Each reference shape with the first unused submitted one of the same geometry.
  std::vector<int> match(want.drawables.size(), -1);
  std::vector<char> used(have.drawables.size(), 0);
  std::vector<WorldShape> have_shapes;
  for (const Drawable& d : have.drawables)
    have_shapes.push_back(world_shape(g.node(d.node).shape, d.matrix));
  for (std::size_t i = 0; i < want.drawables.size(); ++i) {
    const Drawable& w = want.drawables[i];
    const WorldShape ws = world_shape(ref.node(w.node).shape, w.matrix);
    // Prefer a shape that also looks the same, so that swapped colours show as such.
    int fallback = -1;
    for (std::size_t j = 0; j < have.drawables.size(); ++j) {
      if (used[j] || !same_geometry(ws, have_shapes[j], tol)) continue;
      if (same_appearance(w.appearance, have.drawables[j].appearance)) {
        match[i] = static_cast<int>(j);
        break;
      }
      if (fallback < 0) fallback = static_cast<int>(j);
    }
    if (match[i] < 0) match[i] = fallback;
    if (match[i] >= 0) used[static_cast<std::size_t>(match[i])] = 1;
  }
  const std::size_t n_want = want.drawables.size();
  const std::size_t n_have = have.drawables.size();
  std::size_t placed = 0, looks = 0;
  for (std::size_t i = 0; i < n_want; ++i) {
    if (match[i] < 0) continue;
    ++placed;
    looks += same_appearance(want.drawables[i].appearance,
                             have.drawables[static_cast<std::size_t>(match[i])].appearance);
  }
  // Each part in its own local coordinates, placed by a transformation: a
  // shape in place with no transformation above it, where the reference
  // places its part by one, is modelled in world coordinates (half its share).
  std::vector<std::string> in_world;
  std::vector<int> in_world_nodes;
  for (std::size_t i = 0; i < n_want; ++i) {
    if (match[i] < 0) continue;
    const Drawable& h = have.drawables[static_cast<std::size_t>(match[i])];
    if (is_identity(h.matrix) && !is_identity(want.drawables[i].matrix)) {
      in_world.push_back(node_name(g, h.node));
      in_world_nodes.push_back(h.node);
    }
  }
  const double denominator = static_cast<double>(std::max<std::size_t>({n_want, n_have, 1}));
  const double geometry =
      rubric.geometry * (static_cast<double>(placed) - 0.5 * static_cast<double>(in_world.size())) /
      denominator;
  const double appearance = rubric.appearance * static_cast<double>(looks) /
                            static_cast<double>(std::max<std::size_t>(n_want, 1));

  // Feedback: the first reference shape missing, then a shape drawn where none
  // should be, then the first wrong appearance. The figures mark its node:
  // the student's in their graph, the right one in the reference's.
  std::optional<Mistake> first;
  std::optional<Caption> first_hint;  // what Reveal::where says of it
  std::vector<int> wrong_in_given, right_in_expected;
  for (std::size_t i = 0; i < n_want && !first; ++i) {
    if (match[i] >= 0) continue;
    const Drawable& w = want.drawables[i];
    const std::string name = node_name(ref, w.node);
    const WorldShape shape = world_shape(ref.node(w.node).shape, w.matrix);
    const std::string at = shape_where(shape);
    const std::string at_cs = shape_where(shape, true);
    first = Mistake{
        gx.exercise.id,
        static_cast<int>(i) + 1,
        "/graph",
        json(name),
        nullptr,
        {"No drawn shape lies where the reference draws " + name + " (world " + at +
             "): a missing shape, or a wrong transformation above it.",
         "Žádná vykreslená geometrie neleží tam, kde vzorové řešení kreslí " + name +
             " (ve světě " + at_cs + "): geometrie chybí nebo je nad ní špatná transformace."}};
    right_in_expected = {w.node};
    first_hint = Caption{
        "A shape the task asks for is not drawn where it belongs: a missing shape, or a wrong "
        "transformation above it.",
        "Geometrie, kterou úloha žádá, se nevykreslí na své místo: geometrie chybí nebo je nad "
        "ní špatná transformace."};
  }
  for (std::size_t j = 0; j < n_have && !first; ++j) {
    if (used[j]) continue;
    const Drawable& d = have.drawables[j];
    const std::string name = node_name(g, d.node);
    const std::string at = shape_where(have_shapes[j]);
    const std::string at_cs = shape_where(have_shapes[j], true);
    first = Mistake{
        gx.exercise.id,
        static_cast<int>(j) + 1,
        "/graph",
        nullptr,
        json(name),
        {"Your shape " + name + " is drawn at " + at + ", where the reference draws nothing.",
         "Vaše geometrie " + name + " se vykreslí v " + at_cs +
             ", kde vzorové řešení nic nekreslí."}};
    wrong_in_given = {d.node};
    first_hint = Caption{"Your shape " + name + " is drawn where the task draws nothing.",
                         "Vaše geometrie " + name + " se vykreslí tam, kde úloha nic nekreslí."};
  }
  for (std::size_t i = 0; i < n_want && !first; ++i) {
    if (match[i] < 0) continue;
    const Drawable& w = want.drawables[i];
    const Drawable& h = have.drawables[static_cast<std::size_t>(match[i])];
    if (same_appearance(w.appearance, h.appearance)) continue;
    const std::string name = node_name(g, h.node);
    first = Mistake{
        gx.exercise.id,
        static_cast<int>(i) + 1,
        "/graph",
        json(appearance_text(w.appearance, false)),
        json(appearance_text(h.appearance, false)),
        {"Your shape " + name + " is drawn with " + appearance_text(h.appearance, false) +
             "; it should have " + appearance_text(w.appearance, false) +
             " (the last value found above it applies).",
         "Vaše geometrie " + name + " se vykreslí s: " + appearance_text(h.appearance, true) +
             "; má mít: " + appearance_text(w.appearance, true) +
             " (platí poslední nalezená hodnota nad ním)."}};
    wrong_in_given = {h.node};
    right_in_expected = {w.node};
    first_hint = Caption{
        "Your shape " + name + " is drawn with " + appearance_text(h.appearance, false) +
            ": not the appearance the task asks for (the last value found above "
            "it applies).",
        "Vaše geometrie " + name + " se vykreslí s: " + appearance_text(h.appearance, true) +
            ", to není vzhled, který úloha žádá (platí poslední nalezená hodnota "
            "nad ní)."};
  }

  std::optional<Mistake> world_mistake;
  if (!in_world.empty()) {
    const std::string names = names_text(in_world);
    const bool one = in_world.size() == 1;
    world_mistake = Mistake{
        gx.exercise.id,
        0,
        "/graph",
        json("local coordinates"),
        json(in_world),
        {(one ? "Your shape " + names + " is" : "Your shapes " + names + " are") +
             " written in world coordinates, with no transformation above " +
             (one ? "it" : "them") +
             ": the task asks for each part in its own local coordinates, placed by a "
             "transformation (" +
             (one ? "it earns half of its" : "they earn half of their") + " geometry share).",
         (one ? "Vaše geometrie " + names + " je zapsána"
              : "Vaše geometrie " + names + " jsou zapsány") +
             " ve světových souřadnicích, bez transformace nad " + (one ? "ní" : "nimi") +
             ": úloha žádá každou část v jejích lokálních souřadnicích, umístěnou "
             "transformací (" +
             (one ? "dostane" : "dostanou") + " jen polovinu svého podílu bodů za umístění)."}};
    if (!first) first = world_mistake;
    for (int node : in_world_nodes)
      if (std::find(wrong_in_given.begin(), wrong_in_given.end(), node) == wrong_in_given.end())
        wrong_in_given.push_back(node);
  }
  const std::string local_en =
      in_world.empty() ? std::string()
                       : ", " + std::to_string(in_world.size()) + " in world coordinates";
  const std::string local_cs =
      in_world.empty() ? std::string()
                       : ", ve světových souřadnicích " + std::to_string(in_world.size());
  const std::string counts_en =
      std::to_string(placed) + " of " + std::to_string(n_want) + " shapes in place" +
      (n_have > placed ? ", " + std::to_string(n_have - placed) + " extra" : std::string()) +
      local_en;
  const std::string counts_cs =
      "na místě " + std::to_string(placed) + " z " + std::to_string(n_want) + " geometrií" +
      (n_have > placed ? ", navíc " + std::to_string(n_have - placed) : std::string()) + local_cs;
  add_test(result, "geometry", geometry, rubric.geometry, {counts_en, counts_cs});
  add_test(result, "appearance", appearance, rubric.appearance,
           {std::to_string(looks) + " of " + std::to_string(n_want) + " with the right appearance",
            "správný vzhled: " + std::to_string(looks) + " z " + std::to_string(n_want)});
  double score = geometry + appearance;

  if (pointers) {
    // Instancing: the geometry written once, the copies by pointers.
    auto count = [](const SceneGraph& graph, GraphNodeType type) {
      int n = 0;
      for (const GraphNode& node : graph.nodes()) n += node.type == type;
      return n;
    };
    const int ref_shapes = count(ref, GraphNodeType::shape);
    const int shapes = count(g, GraphNodeType::shape);
    const int uses = count(g, GraphNodeType::use);
    double nodes = 0;
    Caption why;
    if (uses == 0) {
      why = {
          "The graph has no pointer (use): every copy is written out as its own geometry node (" +
              std::to_string(shapes) + ", the reference needs " + std::to_string(ref_shapes) + ").",
          "Graf nemá žádný ukazatel (use): každá kopie je zapsána jako vlastní uzel s geometrií (" +
              std::to_string(shapes) + ", vzorové řešení potřebuje " + std::to_string(ref_shapes) +
              ")."};
    } else if (shapes > ref_shapes) {
      nodes = rubric.nodes * static_cast<double>(ref_shapes) / shapes;
      why = {std::to_string(shapes) + " geometry nodes; with pointers " +
                 std::to_string(ref_shapes) + " are enough.",
             "Uzlů s geometrií je " + std::to_string(shapes) + "; s ukazateli jich stačí " +
                 std::to_string(ref_shapes) + "."};
    } else {
      nodes = rubric.nodes;
      why = {std::to_string(shapes) + " geometry nodes, " + std::to_string(uses) +
                 " pointers: as few as the reference.",
             "Uzlů s geometrií: " + std::to_string(shapes) +
                 ", ukazatelů: " + std::to_string(uses) + ", tolik co ve vzorovém řešení."};
    }
    if (nodes < rubric.nodes && !first) {
      first = Mistake{gx.exercise.id, 0, "/graph", json(ref_shapes), json(shapes), why};
      first_hint = uses == 0 ? Caption{"The graph has no pointer (use): every copy is written out "
                                       "as its own geometry node.",
                                       "Graf nemá žádný ukazatel (use): každá kopie je zapsána "
                                       "jako vlastní uzel s geometrií."}
                             : Caption{"More geometry nodes than needed: with pointers fewer are "
                                       "enough.",
                                       "Uzlů s geometrií je víc, než je třeba: s ukazateli jich "
                                       "stačí méně."};
    }
    add_test(result, "nodes", nodes, rubric.nodes, why);
    score += nodes;
  }
  if (first) {
    // The world-coordinates line says where and why, no answer: its own hint.
    const Caption hint = first_hint ? *first_hint : first->why;
    result.feedback.push_back(FeedbackLine(first->why, hint));
    // Shapes in world coordinates are said even after another mistake.
    if (world_mistake && first->why.en != world_mistake->why.en) {
      result.feedback.push_back(FeedbackLine::open(world_mistake->why));
    }
    result.first_mistake = first;
    result.first_mistake_hint = hint;
    // The reference's graph and scene, and the student's beside them.
    Figure expected;
    expected.name = gx.exercise.id + "-expected";
    expected.graph = ref;
    expected.evaluation = want;
    expected.mistake.right_nodes = right_in_expected;
    Figure given;
    given.name = gx.exercise.id + "-given";
    given.graph = g;
    given.evaluation = have;
    given.mistake.wrong_nodes = wrong_in_given;
    result.figures.push_back(std::move(expected));
    result.figures.push_back(std::move(given));
  } else {
    result.feedback.push_back(
        {"Right: the graph evaluates to the reference's drawn shapes, each with its appearance.",
         "Správně: graf se vyhodnotí na tytéž geometrie jako vzorové řešení, každou se svým "
         "vzhledem."});
    result.feedback.back().hint = result.feedback.back().caption();
  }
  result.score = round2(std::clamp(score, 0.0, result.max_score));
}

// ---------------------------------------------------------------------------
// The evaluation order

struct OrderStep {
  bool enter = true;
  std::string node;
  std::optional<std::vector<std::string>> transforms;
  std::optional<std::string> fill, stroke, texture;  ///< "" = not set
  bool state_given = false;
  std::optional<std::vector<std::string>> lights;
  std::string where;
};

struct DrawnEntry {
  std::string shape;
  std::optional<std::vector<std::string>> product;
  std::optional<std::string> fill;
  std::optional<std::vector<std::string>> lights;
  std::string where;
};

std::vector<std::string> name_list(const Reader& r) {
  std::vector<std::string> out;
  const std::size_t n = r.array(0, 1000);
  for (std::size_t i = 0; i < n; ++i) out.push_back(r.element(i).string());
  return out;
}

std::vector<OrderStep> read_order(const json& value, const std::string& file) {
  const Reader root(value, file, "/order");
  std::vector<OrderStep> out;
  const std::size_t n = root.array(0, kMaxSteps);
  for (std::size_t i = 0; i < n; ++i) {
    const Reader at = root.element(i);
    const io::ObjectReader o(
        at, {"enter", "leave", "transforms", "fill", "stroke", "texture", "lights"});
    OrderStep s;
    s.where = at.pointer();
    const bool has_enter = o.has("enter"), has_leave = o.has("leave");
    if (has_enter == has_leave)
      at.fail("a step has either \"enter\" or \"leave\": the node's name");
    s.enter = has_enter;
    s.node = o.required(has_enter ? "enter" : "leave").string();
    if (auto v = o.optional("transforms")) s.transforms = name_list(*v);
    for (auto [key, slot] : {std::pair{"fill", &s.fill}, std::pair{"stroke", &s.stroke},
                             std::pair{"texture", &s.texture}}) {
      if (auto v = o.optional(key)) {
        s.state_given = true;
        *slot = v->is_null() ? std::string() : v->string();
      }
    }
    if (auto v = o.optional("lights")) s.lights = name_list(*v);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<DrawnEntry> read_drawn(const json& value, const std::string& file) {
  std::vector<DrawnEntry> out;
  if (value.is_null()) return out;
  const Reader root(value, file, "/drawn");
  const std::size_t n = root.array(0, kMaxSteps);
  for (std::size_t i = 0; i < n; ++i) {
    const Reader at = root.element(i);
    const io::ObjectReader o(at, {"shape", "product", "fill", "lights"});
    DrawnEntry d;
    d.where = at.pointer();
    d.shape = o.required("shape").string();
    if (auto v = o.optional("product")) d.product = product_factors(v->string());
    if (auto v = o.optional("fill")) d.fill = v->is_null() ? std::string() : v->string();
    if (auto v = o.optional("lights")) d.lights = name_list(*v);
    out.push_back(std::move(d));
  }
  return out;
}

// The reference's steps in the submission's form.
std::vector<OrderStep> reference_order(const SceneGraph& g, const Evaluation& e,
                                       const EvaluationTrace& trace) {
  std::vector<OrderStep> out;
  for (const EvaluationStep& s : trace.steps) {
    if (s.action != EvaluationAction::enter && s.action != EvaluationAction::leave) continue;
    OrderStep o;
    o.enter = s.action == EvaluationAction::enter;
    o.node = node_name(g, s.node);
    std::vector<std::string> t;
    for (const TransformEntry& entry : s.transforms) t.push_back(node_name(g, entry.node));
    o.transforms = t;
    o.fill = s.state.appearance.fill.value_or("");
    o.stroke = s.state.appearance.stroke.value_or("");
    o.texture = s.state.appearance.texture.value_or("");
    o.state_given = true;
    std::vector<std::string> lights;
    for (int l : s.lights)
      lights.push_back(io::light_name(g, e.lights[static_cast<std::size_t>(l)]));
    o.lights = lights;
    out.push_back(std::move(o));
  }
  return out;
}

std::vector<DrawnEntry> reference_drawn(const SceneGraph& g, const Evaluation& e,
                                        const EvaluationTrace& trace) {
  std::vector<DrawnEntry> out;
  for (const EvaluationStep& s : trace.steps) {
    if (s.drawable < 0) continue;
    const Drawable& d = e.drawables[static_cast<std::size_t>(s.drawable)];
    DrawnEntry entry;
    entry.shape = node_name(g, d.node);
    entry.product = product_factors(product_name(g, s.transforms));
    entry.fill = d.appearance.fill.value_or("");
    std::vector<std::string> lights;
    for (int l : d.lights)
      lights.push_back(io::light_name(g, e.lights[static_cast<std::size_t>(l)]));
    entry.lights = lights;
    out.push_back(std::move(entry));
  }
  return out;
}

std::string step_text(const OrderStep& s, bool cs) {
  return std::string(s.enter ? (cs ? "vstup do " : "enter ") : (cs ? "odchod z " : "leave ")) +
         s.node;
}

bool same_colour_text(const std::optional<std::string>& a, const std::optional<std::string>& b) {
  const std::string x = a.value_or(""), y = b.value_or("");
  if (x.empty() || y.empty()) return x.empty() && y.empty();
  return normal_colour(x) == normal_colour(y);
}

bool same_set(std::vector<std::string> a, std::vector<std::string> b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return a == b;
}

// The longest common subsequence of the two orders, as pairs (ref, sub).
std::vector<std::pair<std::size_t, std::size_t>> align(const std::vector<OrderStep>& ref,
                                                       const std::vector<OrderStep>& sub) {
  const std::size_t n = ref.size(), m = sub.size();
  std::vector<std::vector<int>> table(n + 1, std::vector<int>(m + 1, 0));
  auto same = [&](std::size_t i, std::size_t j) {
    return ref[i].enter == sub[j].enter && ref[i].node == sub[j].node;
  };
  for (std::size_t i = n; i-- > 0;)
    for (std::size_t j = m; j-- > 0;)
      table[i][j] =
          same(i, j) ? table[i + 1][j + 1] + 1 : std::max(table[i + 1][j], table[i][j + 1]);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0, j = 0; i < n && j < m;) {
    if (same(i, j)) {
      pairs.push_back({i, j});
      ++i;
      ++j;
    } else if (table[i + 1][j] >= table[i][j + 1]) {
      ++i;
    } else {
      ++j;
    }
  }
  return pairs;
}

void grade_order(const GradingExercise& gx, const Submission& sub, GradeResult& result) {
  const SceneGraphRubric rubric = scenegraph_rubric(gx);
  const SceneGraph& g = *gx.exercise.graph;
  EvaluationTrace trace;
  const Evaluation e = evaluate(g, trace);
  const std::vector<OrderStep> ref = reference_order(g, e, trace);
  const std::vector<DrawnEntry> ref_drawn = reference_drawn(g, e, trace);
  std::vector<OrderStep> got;
  std::vector<DrawnEntry> got_drawn;
  try {
    if (sub.order.is_null())
      throw InputError(sub.file, "",
                       "the submission has no \"order\": the steps of the evaluation");
    got = read_order(sub.order, sub.file);
    got_drawn = read_drawn(sub.drawn, sub.file);
    // Written in the text notation: its lines, not JSON pointers.
    if (sub.order_where.size() == got.size())
      for (std::size_t k = 0; k < got.size(); ++k) got[k].where = sub.order_where[k];
    if (sub.drawn_where.size() == got_drawn.size())
      for (std::size_t k = 0; k < got_drawn.size(); ++k) got_drawn[k].where = sub.drawn_where[k];
  } catch (const InputError& error) {
    const Caption why{"The submission could not be read: " + error.message(),
                      "Odevzdání nelze přečíst: " + error.message()};
    result.feedback.push_back(FeedbackLine::open(why));  // where it failed gives no answer away
    add_test(result, "order", 0, result.max_score, why);
    result.first_mistake = Mistake{gx.exercise.id, 0, "/order", nullptr, nullptr, why};
    return;
  }

  // The trace step of each reference step: its caption says why.
  std::vector<std::size_t> ref_trace;
  for (std::size_t t = 0; t < trace.steps.size(); ++t)
    if (trace.steps[t].action == EvaluationAction::enter ||
        trace.steps[t].action == EvaluationAction::leave)
      ref_trace.push_back(t);
  const auto pairs = align(ref, got);
  const double steps = static_cast<double>(std::max<std::size_t>({ref.size(), got.size(), 1}));
  const double order = rubric.order * static_cast<double>(pairs.size()) / steps;
  // Every mistake in the order they are found: the order, the stacks and
  // states, the drawn shapes. The first is the report's first mistake.
  std::vector<Mistake> mistakes;
  std::optional<Mistake> first;
  // Per mistake, what Reveal::where shows: where and which rule.
  std::vector<Caption> mistake_hints;
  std::optional<Caption> first_hint;
  // The figure marks the node of the report's first mistake: the one the
  // student wrote (wrong) and the one the step should have (right).
  std::string marked_wrong, marked_right;
  bool marked = false;
  const auto mark = [&](const std::string& wrong, const std::string& right) {
    if (marked) return;
    marked = true;
    marked_wrong = wrong;
    marked_right = right;
  };
  // The first place where the orders part. Steps are numbered as the frames
  // number them: step 1 is the start, the first node entered step 2.
  for (std::size_t k = 0; k < std::max(ref.size(), got.size()) && !first; ++k) {
    if (k < ref.size() && k < got.size() && ref[k].enter == got[k].enter &&
        ref[k].node == got[k].node)
      continue;
    const std::string number = std::to_string(k + 2);
    mark(k < got.size() ? got[k].node : "", k < ref.size() ? ref[k].node : "");
    if (k >= got.size()) {
      first = Mistake{gx.exercise.id,
                      static_cast<int>(k) + 2,
                      "/order",
                      json(step_text(ref[k], false)),
                      nullptr,
                      {"Step " + number + " is missing: " + step_text(ref[k], false) + ".",
                       "Chybí krok " + number + ": " + step_text(ref[k], true) + "."}};
      first_hint = Caption{"Step " + number + " is missing: the evaluation is not over yet.",
                           "Chybí krok " + number + ": vyhodnocení ještě nekončí."};
    } else if (k >= ref.size()) {
      first = Mistake{gx.exercise.id,
                      static_cast<int>(k) + 2,
                      got[k].where,
                      nullptr,
                      json(step_text(got[k], false)),
                      {"Step " + number + " (" + step_text(got[k], false) +
                           ") comes after the evaluation has ended.",
                       "Krok " + number + " (" + step_text(got[k], true) +
                           ") následuje po konci vyhodnocení."}};
      first_hint = first->why;
    } else {
      first = Mistake{gx.exercise.id,
                      static_cast<int>(k) + 2,
                      got[k].where,
                      json(step_text(ref[k], false)),
                      json(step_text(got[k], false)),
                      {"Step " + number + ": expected " + step_text(ref[k], false) + ", got " +
                           step_text(got[k], false) +
                           " (depth first, children left to right; a pointer evaluates its "
                           "target at its own place).",
                       "Krok " + number + ": očekáváno " + step_text(ref[k], true) + ", je " +
                           step_text(got[k], true) +
                           " (do hloubky, potomci zleva doprava; ukazatel vyhodnotí svůj cíl na "
                           "svém místě)."}};
      first_hint = Caption{"Step " + number + " (" + got[k].where +
                               "): this is not the step that comes next (depth first, children "
                               "left to right; a pointer evaluates its target at its own place).",
                           "Krok " + number + " (" + where_cs(got[k].where) +
                               "): tohle není krok, který následuje (do hloubky, potomci zleva "
                               "doprava; ukazatel vyhodnotí svůj cíl na svém místě)."};
    }
  }

  // The stacks after each step that both have.
  std::size_t stacks_right = 0;
  for (const auto& [i, j] : pairs) {
    const OrderStep& r = ref[i];
    const OrderStep& s = got[j];
    const bool transforms = s.transforms && *s.transforms == *r.transforms;
    const bool state = s.state_given && same_colour_text(s.fill, r.fill) &&
                       same_colour_text(s.stroke, r.stroke) &&
                       s.texture.value_or("") == r.texture.value_or("");
    stacks_right += transforms;
    stacks_right += state;
    if (transforms && state) continue;
    mark(s.node, "");
    if (first) {
      mistakes.push_back(*first);
      mistake_hints.push_back(first_hint ? *first_hint : first->why);
    }
    first.reset();
    first_hint.reset();
    const std::string number = std::to_string(j + 2);  // as the frames: 1 is the start
    // "Step N (line L, enter X): ..." in both languages.
    const auto at_step = [&](const std::string& en, const std::string& cs) {
      return Caption{"Step " + number + " (" + s.where + ", " + step_text(s, false) + "): " + en,
                     "Krok " + number + " (" + where_cs(s.where) + ", " + step_text(s, true) +
                         "): " + cs};
    };
    if (!transforms) {
      first = Mistake{
          gx.exercise.id,
          static_cast<int>(j) + 2,
          s.where.rfind("/", 0) == 0 ? s.where + "/transforms" : s.where,
          json(*r.transforms),
          s.transforms ? json(*s.transforms) : json(nullptr),
          {"Step " + number + " (" + s.where + ", " + step_text(s, false) +
               "): the transform stack should be " + names_text(*r.transforms) +
               (s.transforms ? ", you have " + names_text(*s.transforms) : ", you left it out") +
               ".",
           "Krok " + number + " (" + where_cs(s.where) + ", " + step_text(s, true) +
               "): zásobník transformací má být " + names_text(*r.transforms) +
               (s.transforms ? ", máte " + names_text(*s.transforms) : ", chybí") + "."}};
      first_hint = at_step("the transformation stack is not right (a transformation stays on it "
                           "from its node's entry to its exit).",
                           "zásobník transformací není správně (transformace je na něm od vstupu "
                           "do svého uzlu po jeho opuštění).");
    } else if (!state) {
      Appearance want;
      if (!r.fill->empty()) want.fill = r.fill;
      if (!r.stroke->empty()) want.stroke = r.stroke;
      if (!r.texture->empty()) want.texture = r.texture;
      Appearance have;
      if (s.fill && !s.fill->empty()) have.fill = s.fill;
      if (s.stroke && !s.stroke->empty()) have.stroke = s.stroke;
      if (s.texture && !s.texture->empty()) have.texture = s.texture;
      const EvaluationStep& step = trace.steps[ref_trace[i]];
      const Caption through = pointer_state(g, trace, ref_trace[i]);
      first = Mistake{gx.exercise.id,
                      static_cast<int>(j) + 2,
                      s.where,
                      json(appearance_text(want, false)),
                      s.state_given ? json(appearance_text(have, false)) : json(nullptr),
                      {"Step " + number + " (" + s.where + ", " + step_text(s, false) +
                           "): the state should be " + appearance_text(want, false) +
                           (s.state_given ? ", you have " + appearance_text(have, false)
                                          : ", you left it out") +
                           "." + through.en + " " + step.caption.en,
                       "Krok " + number + " (" + where_cs(s.where) + ", " + step_text(s, true) +
                           "): stav má být " + appearance_text(want, true) +
                           (s.state_given ? ", máte " + appearance_text(have, true) : ", chybí") +
                           "." + through.cs + " " + step.caption.cs}};
      first_hint = at_step("the state is not right (the last value found above a node applies; a "
                           "pointer's copy keeps its own place).",
                           "stav není správně (platí poslední hodnota nalezená nad uzlem; kopie "
                           "přes ukazatel má své vlastní místo).");
    }
  }
  if (first) {
    mistakes.push_back(*first);
    mistake_hints.push_back(first_hint ? *first_hint : first->why);
  }
  first.reset();
  first_hint.reset();
  const double stacks = rubric.stacks * static_cast<double>(stacks_right) / (2 * steps);

  // The drawn shapes, in order.
  std::size_t drawn_right = 0;
  const std::size_t n_drawn = std::max<std::size_t>({ref_drawn.size(), got_drawn.size(), 1});
  for (std::size_t k = 0; k < std::max(ref_drawn.size(), got_drawn.size()); ++k) {
    const bool both = k < ref_drawn.size() && k < got_drawn.size();
    bool right = both;
    if (both) {
      const DrawnEntry& r = ref_drawn[k];
      const DrawnEntry& s = got_drawn[k];
      right = s.shape == r.shape && s.product && *s.product == *r.product &&
              same_colour_text(s.fill, r.fill) && s.lights && same_set(*s.lights, *r.lights);
    }
    drawn_right += right;
    if (right) continue;
    if (first) {
      mistakes.push_back(*first);
      mistake_hints.push_back(first_hint ? *first_hint : first->why);
    }
    first.reset();
    first_hint.reset();
    const std::string number = std::to_string(k + 1);
    if (k < ref_drawn.size()) {
      const DrawnEntry& r = ref_drawn[k];
      std::string product;
      for (std::size_t f = 0; f < r.product->size(); ++f)
        product += (f ? "·" : "") + (*r.product)[f];
      if (product.empty()) product = "I";
      const std::string lights = names_text(*r.lights);
      // What the student wrote for it, so that the line says what differs.
      std::string wrote_en, wrote_cs;
      if (k < got_drawn.size()) {
        const DrawnEntry& d = got_drawn[k];
        std::string theirs;
        if (d.product)
          for (std::size_t f = 0; f < d.product->size(); ++f)
            theirs += (f ? "·" : "") + (*d.product)[f];
        if (theirs.empty()) theirs = "I";
        const bool fill_set = d.fill && !d.fill->empty();
        wrote_en = "; you wrote " + d.shape + " with " + theirs + ", fill " +
                   (fill_set ? *d.fill : std::string("default")) + ", lights " +
                   (d.lights ? names_text(*d.lights) : std::string("[]"));
        wrote_cs = "; uvedeno " + d.shape + " s " + theirs +
                   ", výplň: " + (fill_set ? colour_words(*d.fill, true) : std::string("výchozí")) +
                   ", světla " + (d.lights ? names_text(*d.lights) : std::string("[]"));
      }
      first = Mistake{
          gx.exercise.id,
          static_cast<int>(k) + 1,
          k < got_drawn.size() ? got_drawn[k].where : "/drawn",
          json(r.shape),
          k < got_drawn.size() ? json(got_drawn[k].shape) : json(nullptr),
          {"Drawn shape " + number +
               (k < got_drawn.size() ? " (" + got_drawn[k].where + ")" : std::string()) +
               " should be " + r.shape + " with " + product + ", fill " +
               (r.fill->empty() ? "default" : *r.fill) + ", lights " + lights + wrote_en + ".",
           "Vykreslená geometrie " + number +
               (k < got_drawn.size() ? " (" + where_cs(got_drawn[k].where) + ")" : std::string()) +
               " má být " + r.shape + " s " + product +
               ", výplň: " + (r.fill->empty() ? "výchozí" : colour_words(*r.fill, true)) +
               ", světla " + lights + wrote_cs + "."}};
      first_hint = Caption{
          "Drawn shape " + number +
              (k < got_drawn.size() ? " (" + got_drawn[k].where + ")" : std::string()) +
              " is not right (its shape, the product of the transformations above it, its fill and "
              "the lights that reach it).",
          "Vykreslená geometrie " + number +
              (k < got_drawn.size() ? " (" + where_cs(got_drawn[k].where) + ")" : std::string()) +
              " není správně (její tvar, součin transformací nad ní, výplň a světla, která na ni "
              "dosáhnou)."};
    } else {
      first =
          Mistake{gx.exercise.id,
                  static_cast<int>(k) + 1,
                  got_drawn[k].where,
                  nullptr,
                  json(got_drawn[k].shape),
                  {"Drawn shape " + number + " (" + got_drawn[k].shape +
                       ") is one more than the evaluation draws.",
                   "Vykreslená geometrie " + number + " (" + got_drawn[k].shape + ") je navíc."}};
      first_hint = first->why;
    }
  }
  if (first) {
    mistakes.push_back(*first);
    mistake_hints.push_back(first_hint ? *first_hint : first->why);
  }
  first.reset();
  first_hint.reset();
  const double drawn =
      rubric.drawn * static_cast<double>(drawn_right) / static_cast<double>(n_drawn);

  add_test(result, "order", order, rubric.order,
           {std::to_string(pairs.size()) + " of " + std::to_string(ref.size()) + " steps in order",
            "kroků ve správném pořadí: " + std::to_string(pairs.size()) + " z " +
                std::to_string(ref.size())});
  add_test(result, "stacks", stacks, rubric.stacks,
           {std::to_string(stacks_right) + " of " + std::to_string(2 * ref.size()) +
                " stacks and states right",
            "správných zásobníků a stavů: " + std::to_string(stacks_right) + " z " +
                std::to_string(2 * ref.size())});
  add_test(result, "drawn", drawn, rubric.drawn,
           {std::to_string(drawn_right) + " of " + std::to_string(ref_drawn.size()) +
                " drawn shapes right",
            "správně vykreslených geometrií: " + std::to_string(drawn_right) + " z " +
                std::to_string(ref_drawn.size())});
  if (!mistakes.empty()) {
    // The first mistake, then every later one its own line (at most 5).
    constexpr std::size_t kLater = 5;
    for (std::size_t k = 0; k < mistakes.size() && k <= kLater; ++k) {
      result.feedback.push_back(FeedbackLine(mistakes[k].why, mistake_hints[k]));
    }
    if (mistakes.size() > kLater + 1) {
      const std::size_t more = mistakes.size() - kLater - 1;
      result.feedback.push_back(
          {"... and " + std::to_string(more) + " more " + (more == 1 ? "mistake." : "mistakes."),
           "... a " + std::to_string(more) +
               (more == 1   ? " další chyba."
                : more <= 4 ? " další chyby."
                            : " dalších chyb.")});
      result.feedback.back().hint = result.feedback.back().caption();
    }
    result.first_mistake = mistakes.front();
    result.first_mistake_hint = mistake_hints.front();
    // The reference's graph and its evaluation, to read the right order from.
    Figure expected;
    expected.name = gx.exercise.id + "-expected";
    expected.graph = g;
    expected.evaluation = e;
    const auto index_of = [&](const std::string& name) {
      if (name.empty()) return -1;
      for (int i = 0; i < g.size(); ++i)
        if (node_name(g, i) == name) return i;
      return g.find(name);
    };
    if (const int i = index_of(marked_wrong); i >= 0 && marked_wrong != marked_right)
      expected.mistake.wrong_nodes = {i};
    if (const int i = index_of(marked_right); i >= 0) expected.mistake.right_nodes = {i};
    result.figures.push_back(std::move(expected));
  } else {
    result.feedback.push_back(
        {"Right: every step, every stack and every drawn shape.",
         "Správně: každý krok, každý zásobník i každá vykreslená geometrie."});
    result.feedback.back().hint = result.feedback.back().caption();
  }
  result.score = round2(std::clamp(order + stacks + drawn, 0.0, result.max_score));
}

json names_json(const std::vector<std::string>& names) {
  json out = json::array();
  for (const std::string& n : names) out.push_back(n);
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------

WorldShape world_shape(const Shape& shape, const Affine2& m) {
  WorldShape w;
  if (const auto* r = std::get_if<Rect>(&shape)) {
    w.kind = WorldShape::Kind::area;
    for (Vec2 p : {r->min, Vec2{r->max.x, r->min.y}, r->max, Vec2{r->min.x, r->max.y}})
      w.points.push_back(m.apply(p));
  } else if (const auto* p = std::get_if<Polygon>(&shape)) {
    w.kind = WorldShape::Kind::area;
    for (Vec2 q : p->points) w.points.push_back(m.apply(q));
  } else if (const auto* s = std::get_if<Segment>(&shape)) {
    w.kind = WorldShape::Kind::segment;
    w.points = {m.apply(s->a), m.apply(s->b)};
  } else if (const auto* c = std::get_if<Circle>(&shape)) {
    w.kind = WorldShape::Kind::circle;
    w.points = {m.apply(c->center)};
    // The image of the circle is the ellipse {x : (x-c)ᵀ Q⁻¹ (x-c) = 1}, Q = r²·L·Lᵀ:
    // the same for every rotation of the circle in its own frame.
    const double r2 = c->radius * c->radius;
    w.qa = r2 * (m.a * m.a + m.c * m.c);
    w.qb = r2 * (m.a * m.b + m.c * m.d);
    w.qc = r2 * (m.b * m.b + m.d * m.d);
  }
  return w;
}

bool same_geometry(const WorldShape& a, const WorldShape& b, double tolerance) {
  if (a.kind != b.kind || a.points.size() != b.points.size()) return false;
  auto near = [&](Vec2 p, Vec2 q) {
    return std::abs(p.x - q.x) <= tolerance && std::abs(p.y - q.y) <= tolerance;
  };
  if (a.kind == WorldShape::Kind::circle) {
    const double scale = std::max({1.0, std::abs(a.qa), std::abs(a.qc)});
    return near(a.points[0], b.points[0]) && std::abs(a.qa - b.qa) <= tolerance * scale &&
           std::abs(a.qb - b.qb) <= tolerance * scale && std::abs(a.qc - b.qc) <= tolerance * scale;
  }
  // Corners in any order: each of a's has its own near one among b's.
  std::vector<char> taken(b.points.size(), 0);
  for (Vec2 p : a.points) {
    bool found = false;
    for (std::size_t j = 0; j < b.points.size() && !found; ++j) {
      if (taken[j] || !near(p, b.points[j])) continue;
      taken[j] = 1;
      found = true;
    }
    if (!found) return false;
  }
  return true;
}

bool same_appearance(const Appearance& a, const Appearance& b) {
  return normal_colour(a.fill) == normal_colour(b.fill) &&
         normal_colour(a.stroke) == normal_colour(b.stroke) && a.texture == b.texture &&
         same_number(a.kd, b.kd) && same_number(a.ks, b.ks);
}

std::vector<std::string> product_factors(const std::string& product) {
  std::vector<std::string> out;
  std::string current;
  auto flush = [&] {
    if (!current.empty() && current != "I") out.push_back(current);
    current.clear();
  };
  for (std::size_t i = 0; i < product.size(); ++i) {
    const char c = product[i];
    if (c == ' ' || c == '*' || c == '\t') {
      flush();
    } else if (product.compare(i, 2, "\xC2\xB7") == 0) {  // "·"
      flush();
      ++i;
    } else if (product.compare(i, 3, "\xE2\x8B\x85") == 0 ||  // "⋅"
               product.compare(i, 3, "\xE2\x88\x98") == 0) {  // "∘"
      flush();
      i += 2;
    } else {
      current += c;
    }
  }
  flush();
  return out;
}

SceneGraphRubric scenegraph_rubric(const GradingExercise& gx) {
  return read_rubric(gx.exercise);
}

GradingExercise prepare_scenegraph(const io::Exercise& exercise) {
  if (!exercise.graph)
    throw InputError(exercise.file, "/graph", "a scene-graph exercise needs its graph");
  GradingExercise gx;
  gx.exercise = exercise;
  Part part;
  part.id = exercise.id;
  part.kind = exercise.kind;
  part.points = exercise.points;
  gx.parts.push_back(part);
  read_rubric(exercise);  // checked now, so that a wrong rubric fails before grading
  try {
    EvaluationTrace trace;
    evaluate(*exercise.graph, trace);
  } catch (const SceneGraphError& error) {
    throw InputError(exercise.graph_file, "/graph",
                     std::string("the reference graph cannot be evaluated: ") + error.what());
  }
  return gx;
}

Submission solve_scenegraph(const GradingExercise& gx) {
  Submission sub;
  sub.exercise = gx.exercise.id;
  sub.student = "reference";
  const SceneGraph& g = *gx.exercise.graph;
  if (kind_of(gx) != "scenegraph-order") {
    sub.graph = io::scenegraph_to_json(g);
    return sub;
  }
  EvaluationTrace trace;
  const Evaluation e = evaluate(g, trace);
  json order = json::array();
  for (const OrderStep& s : reference_order(g, e, trace)) {
    json step = json::object();
    step[s.enter ? "enter" : "leave"] = s.node;
    step["transforms"] = names_json(*s.transforms);
    step["fill"] = s.fill->empty() ? json(nullptr) : json(*s.fill);
    if (!s.stroke->empty()) step["stroke"] = *s.stroke;
    if (!s.texture->empty()) step["texture"] = *s.texture;
    step["lights"] = names_json(*s.lights);
    order.push_back(std::move(step));
  }
  json drawn = json::array();
  for (const DrawnEntry& d : reference_drawn(g, e, trace)) {
    std::string product;
    for (std::size_t f = 0; f < d.product->size(); ++f) product += (f ? "·" : "") + (*d.product)[f];
    drawn.push_back({{"shape", d.shape},
                     {"product", product.empty() ? "I" : product},
                     {"fill", d.fill->empty() ? json(nullptr) : json(*d.fill)},
                     {"lights", names_json(*d.lights)}});
  }
  sub.order = std::move(order);
  sub.drawn = std::move(drawn);
  return sub;
}

GradeResult grade_scenegraph(const GradingExercise& gx, const Submission& sub) {
  GradeResult result;
  result.exercise = gx.exercise.id;
  result.student = sub.student;
  result.submission_file = sub.file;
  result.max_score = round2(gx.max_score());
  if (!sub.exercise.empty() && sub.exercise != gx.exercise.id)
    result.feedback.push_back({"Note: the submission names exercise " + quote(sub.exercise) +
                                   ", graded as " + gx.exercise.id + ".",
                               "Pozor: odevzdání uvádí úlohu " + quote(sub.exercise) +
                                   ", hodnoceno jako " + gx.exercise.id + "."});
  if (kind_of(gx) == "scenegraph-order")
    grade_order(gx, sub, result);
  else
    grade_graph(gx, sub, result);
  return result;
}

}  // namespace scenetree::grade
