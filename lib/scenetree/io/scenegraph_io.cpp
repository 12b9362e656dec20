#include <scenetree/io/scenegraph_io.hpp>

#include <algorithm>
#include <optional>
#include <unordered_set>

#include <scenetree/io/json_io.hpp>
#include <scenetree/io/json_reader.hpp>

namespace scenetree::io {

namespace {

// ===========================================================================
// Reading

void check_document_format(const Reader& document, const char* expected) {
  const json& v = document.value();
  if (!v.is_object()) {
    document.fail("expected an object (a document with \"format\": " + quote(expected) + "), got " +
                  describe(v));
  }
  auto it = v.find("format");
  if (it == v.end()) document.fail("missing member \"format\" (expected " + quote(expected) + ")");
  const Reader format(*it, document.file(), pointer_append(document.pointer(), "format"));
  if (!it->is_string()) format.fail("expected " + quote(expected) + ", got " + describe(*it));
  if (it->get_ref<const std::string&>() != expected) {
    format.fail("expected " + quote(expected) + ", got " +
                quote(it->get_ref<const std::string&>()));
  }
}

// The members each node type allows. (ObjectReader reads the list only while
// it is constructed, so each case builds its own.)
ObjectReader node_reader(const Reader& at, GraphNodeType type) {
  switch (type) {
    case GraphNodeType::group:
    case GraphNodeType::separator:
      return ObjectReader(at, {"type", "id", "children"});
    case GraphNodeType::transform:
      return ObjectReader(at, {"type", "id", "children", "translate", "rotate", "scale", "matrix"});
    case GraphNodeType::property:
      return ObjectReader(at, {"type", "id", "texture", "fill", "stroke", "kd", "ks"});
    case GraphNodeType::shape:
      return ObjectReader(at, {"type", "id", "rect", "circle", "polygon", "segment", "text"});
    case GraphNodeType::light:
      return ObjectReader(at, {"type", "id", "position", "direction", "scope"});
    case GraphNodeType::camera:
      return ObjectReader(at, {"type", "id", "view", "viewport"});
    case GraphNodeType::use:
      return ObjectReader(at, {"type", "id", "ref"});
  }
  return ObjectReader(at, {"type", "id"});
}

const char* kTypeList = "group, separator, transform, property, shape, light, camera, use";

GraphNodeType read_type(const Reader& node) {
  const json& v = node.value();
  if (!v.is_object()) node.fail("expected a node (an object with a \"type\"), got " + describe(v));
  auto it = v.find("type");
  if (it == v.end()) node.fail(std::string("missing member \"type\" (one of ") + kTypeList + ")");
  const Reader at(*it, node.file(), pointer_append(node.pointer(), "type"));
  GraphNodeType type;
  if (!parse_node_type(at.string(), type)) {
    at.fail("unknown node type " + quote(at.string()) + " (the types are " + kTypeList + ")");
  }
  return type;
}

double read_unit(const Reader& at) {
  const double v = at.number();
  if (!(v >= 0 && v <= 1)) at.fail("must be a number from 0 to 1, got " + format_number(v));
  return v;
}

std::string read_colour(const Reader& at) {
  const std::string& s = at.string();
  if (!is_colour(s)) {
    at.fail("not a colour: " + quote(s) +
            " (write \"#rrggbb\", \"#rgb\" or a name such as black, white, red, brown)");
  }
  return s;
}

Transform read_transform(const ObjectReader& r) {
  Transform t;
  if (auto at = r.optional("translate")) t.translate = at->point();
  if (auto at = r.optional("rotate")) t.rotate = at->coordinate();
  if (auto at = r.optional("scale")) {
    if (at->value().is_number()) {
      const double s = at->coordinate();
      t.scale = Vec2{s, s};
      t.uniform_scale = true;
    } else if (at->value().is_array()) {
      t.scale = at->point();
    } else {
      at->fail("expected a number or [sx, sy], got " + describe(at->value()));
    }
    if (t.scale->x == 0 || t.scale->y == 0)
      at->fail("a scale of 0 would flatten the subtree to nothing");
  }
  if (auto at = r.optional("matrix")) {
    if (t.translate || t.rotate || t.scale)
      at->fail("a matrix excludes \"translate\", \"rotate\" and \"scale\": give one or the others");
    if (!at->value().is_array())
      at->fail("expected a matrix [a, b, c, d, e, f], got " + describe(at->value()));
    at->array(6, 6);
    double m[6];
    for (std::size_t i = 0; i < 6; ++i) m[i] = at->element(i).coordinate();
    t.matrix = Affine2{m[0], m[1], m[2], m[3], m[4], m[5]};
    if (m[0] * m[3] - m[1] * m[2] == 0) at->fail("the matrix is singular (a*d - b*c = 0)");
  }
  return t;
}

Appearance read_appearance(const ObjectReader& r) {
  Appearance a;
  if (auto at = r.optional("texture")) {
    a.texture = at->string();
    if (a.texture->empty()) at->fail("a texture name must not be empty");
  }
  if (auto at = r.optional("fill")) a.fill = read_colour(*at);
  if (auto at = r.optional("stroke")) a.stroke = read_colour(*at);
  if (auto at = r.optional("kd")) a.kd = read_unit(*at);
  if (auto at = r.optional("ks")) a.ks = read_unit(*at);
  if (a.empty())
    r.self().fail(
        "a property sets at least one of \"texture\", \"fill\", \"stroke\", \"kd\", \"ks\"");
  return a;
}

GraphLight read_light(const ObjectReader& r) {
  GraphLight l;
  const auto position = r.optional("position");
  const auto direction = r.optional("direction");
  if (position && direction)
    direction->fail("a light has a \"position\" or a \"direction\", not both");
  if (!position && !direction)
    r.self().fail("a light needs a \"position\" [x, y] (or a \"direction\" [dx, dy])");
  if (position) l.position = position->point();
  if (direction) {
    l.direction = direction->point();
    if (l.direction->x == 0 && l.direction->y == 0) direction->fail("must not be zero");
  }
  if (auto at = r.optional("scope")) {
    if (!parse_light_scope(at->string(), l.scope))
      at->fail("unknown scope " + quote(at->string()) + " (subtree, following or global)");
  }
  return l;
}

GraphCamera read_camera(const ObjectReader& r) {
  GraphCamera c;
  const Reader view = r.required("view");
  c.view = view.rect();
  if (!(c.view.width() > 0 && c.view.height() > 0))
    view.fail("the view must have a width and a height (xmin < xmax, ymin < ymax)");
  if (auto at = r.optional("viewport")) {
    const Vec2 size = at->point();
    if (!(size.x > 0 && size.y > 0))
      at->fail("expected [width, height], both > 0, got " + describe(at->value()));
    c.viewport = size;
  }
  return c;
}

class GraphReader {
 public:
  GraphReader(SceneGraphBuilder& builder, std::vector<std::string>& pointers)
      : builder_(builder), pointers_(pointers) {}

  void read(const Reader& at, int parent, int depth) {
    const GraphNodeType type = read_type(at);
    GraphNode node;
    node.type = type;
    if (!node.can_have_children() && at.value().contains("children")) {
      throw InputError(at.file(), pointer_append(at.pointer(), "children"),
                       "a " + to_string(type) +
                           " has no children (only a group, a separator and a transform do)");
    }
    if (depth > kMaxGraphDepth) {
      at.fail("nodes nested deeper than " + std::to_string(kMaxGraphDepth) +
              " levels: a scene graph is at most " + std::to_string(kMaxGraphDepth) +
              " levels deep");
    }
    if (builder_.size() >= kMaxGraphNodes) {
      at.fail("more than " + std::to_string(kMaxGraphNodes) +
              " nodes: a scene graph has at most that many");
    }
    const ObjectReader r = node_reader(at, type);
    if (auto id = r.optional("id")) {
      node.id = id->string();
      if (node.id.empty()) id->fail("an id must not be empty (leave it out instead)");
    }
    switch (type) {
      case GraphNodeType::transform:
        node.transform = read_transform(r);
        break;
      case GraphNodeType::property:
        node.appearance = read_appearance(r);
        break;
      case GraphNodeType::shape:
        node.shape = shape_from_json(r, "a shape", "geometry");
        if (auto text = r.optional("text")) node.text = text->string();
        break;
      case GraphNodeType::light:
        node.light = read_light(r);
        break;
      case GraphNodeType::camera:
        node.camera = read_camera(r);
        break;
      case GraphNodeType::use: {
        const Reader ref = r.required("ref");
        node.ref = ref.string();
        if (node.ref.empty()) ref.fail("a pointer names its target's id, and this one is empty");
        break;
      }
      default:
        break;
    }
    const int index = builder_.add(parent, std::move(node));
    pointers_.push_back(at.pointer());
    if (auto children = r.optional("children")) {
      const std::size_t n = children->array();
      for (std::size_t i = 0; i < n; ++i) read(children->element(i), index, depth + 1);
    }
  }

 private:
  SceneGraphBuilder& builder_;
  std::vector<std::string>& pointers_;
};

}  // namespace

SceneGraph scenegraph_from_json(const json& value, const std::string& file,
                                const std::string& pointer,
                                std::vector<std::string>* node_pointers) {
  const Reader document(value, file, pointer);
  check_document_format(document, kSceneGraphFormat);
  const ObjectReader r(document, {"format", "name", "semantics", "root"});
  Semantics semantics = Semantics::scoped;
  if (auto at = r.optional("semantics")) {
    if (!parse_semantics(at->string(), semantics))
      at->fail("unknown semantics " + quote(at->string()) + " (scoped or sequential)");
  }
  SceneGraphBuilder builder(semantics);
  if (auto name = r.optional("name")) builder.set_name(name->string());
  std::vector<std::string> pointers;
  GraphReader reader(builder, pointers);
  reader.read(r.required("root"), -1, 0);
  // Read in preorder: the builder's indices are the graph's.
  const std::vector<GraphProblem> problems = builder.problems();
  if (!problems.empty()) throw to_input_error(SceneGraphError(problems.front()), file, pointers);
  SceneGraph graph = builder.build();
  if (node_pointers) *node_pointers = std::move(pointers);
  return graph;
}

InputError to_input_error(const SceneGraphError& error, const std::string& file,
                          const std::vector<std::string>& node_pointers) {
  const GraphProblem& p = error.problem();
  std::string where;
  if (p.node >= 0 && static_cast<std::size_t>(p.node) < node_pointers.size()) {
    where = node_pointers[static_cast<std::size_t>(p.node)];
    if (!p.member.empty()) where = pointer_append(where, p.member);
    if (where.empty()) where = "/";  // the document itself has the empty pointer
  }
  return InputError(file, where, p.message);
}

// ===========================================================================
// Writing

json matrix_to_json(const Affine2& m) {
  return json::array({number_to_json(m.a), number_to_json(m.b), number_to_json(m.c),
                      number_to_json(m.d), number_to_json(m.e), number_to_json(m.f)});
}

json appearance_to_json(const Appearance& a) {
  json j = json::object();
  if (a.texture) j["texture"] = *a.texture;
  if (a.fill) j["fill"] = *a.fill;
  if (a.stroke) j["stroke"] = *a.stroke;
  if (a.kd) j["kd"] = number_to_json(*a.kd);
  if (a.ks) j["ks"] = number_to_json(*a.ks);
  return j;
}

namespace {

json node_to_json(const SceneGraph& g, int index) {
  const GraphNode& n = g.node(index);
  json j = json::object();
  j["type"] = to_string(n.type);
  if (!n.id.empty()) j["id"] = n.id;
  switch (n.type) {
    case GraphNodeType::transform: {
      const Transform& t = n.transform;
      if (t.matrix) {
        j["matrix"] = matrix_to_json(*t.matrix);
        break;
      }
      if (t.translate) j["translate"] = point_to_json(*t.translate);
      if (t.rotate) j["rotate"] = number_to_json(*t.rotate);
      if (t.scale)
        j["scale"] = t.uniform_scale ? number_to_json(t.scale->x) : point_to_json(*t.scale);
      break;
    }
    case GraphNodeType::property:
      j.update(appearance_to_json(n.appearance));
      break;
    case GraphNodeType::shape:
      j.update(shape_to_json(n.shape));
      if (!n.text.empty()) j["text"] = n.text;
      break;
    case GraphNodeType::light:
      if (n.light.position) j["position"] = point_to_json(*n.light.position);
      if (n.light.direction) j["direction"] = point_to_json(*n.light.direction);
      j["scope"] = to_string(n.light.scope);
      break;
    case GraphNodeType::camera:
      j["view"] = rect_to_json(n.camera.view);
      if (n.camera.viewport) j["viewport"] = point_to_json(*n.camera.viewport);
      break;
    case GraphNodeType::use:
      j["ref"] = n.ref;
      break;
    default:
      break;
  }
  if (n.can_have_children()) {
    json children = json::array();
    for (int c : n.children) children.push_back(node_to_json(g, c));
    j["children"] = std::move(children);
  }
  return j;
}

json stats_to_json(const EvaluationStats& s, std::size_t drawables) {
  return {{"drawables", drawables},
          {"nodes_visited", s.nodes_visited},
          {"pointers_followed", s.pointers_followed},
          {"max_depth", s.max_depth},
          {"max_transforms", s.max_transforms}};
}

// The lights' names, each once, in the order given.
json light_names_to_json(const SceneGraph& g, const Evaluation& e, const std::vector<int>& lights) {
  json out = json::array();
  std::unordered_set<std::string> seen;
  for (int l : lights) {
    std::string name = light_name(g, e.lights[static_cast<std::size_t>(l)]);
    if (seen.insert(name).second) out.push_back(std::move(name));
  }
  return out;
}

json id_or_null(const GraphNode& n) {
  return n.id.empty() ? json(nullptr) : json(n.id);
}

}  // namespace

json scenegraph_to_json(const SceneGraph& graph) {
  json j = json::object();
  j["format"] = kSceneGraphFormat;
  if (!graph.name().empty()) j["name"] = graph.name();
  j["semantics"] = to_string(graph.semantics());
  j["root"] = node_to_json(graph, 0);
  return j;
}

json path_to_json(const SceneGraph& graph, const std::vector<int>& path) {
  json out = json::array();
  for (int n : path) {
    const GraphNode& node = graph.node(n);
    if (node.id.empty())
      out.push_back(graph.index_in_parent(n));
    else
      out.push_back(node.id);
  }
  return out;
}

std::string light_name(const SceneGraph& graph, const LightInstance& light) {
  const GraphNode& n = graph.node(light.node);
  if (!n.id.empty()) return n.id;
  std::string out;
  for (int p : light.path) {
    if (!out.empty()) out += '/';
    out += graph.label(p);
  }
  return out;
}

json evaluation_to_json(const SceneGraph& graph, const Evaluation& e) {
  json drawables = json::array();
  for (const Drawable& d : e.drawables) {
    const GraphNode& n = graph.node(d.node);
    json j = json::object();
    j["shape"] = id_or_null(n);
    j["path"] = path_to_json(graph, d.path);
    j["matrix"] = matrix_to_json(d.matrix);
    j["appearance"] = appearance_to_json(d.appearance);
    j["lights"] = light_names_to_json(graph, e, d.lights);
    j["node"] = d.node;
    j["geometry"] = shape_to_json(n.shape);
    if (!n.text.empty()) j["text"] = n.text;
    drawables.push_back(std::move(j));
  }
  json lights = json::array();
  for (const LightInstance& l : e.lights) {
    const GraphNode& n = graph.node(l.node);
    json j = json::object();
    j["name"] = light_name(graph, l);
    j["id"] = id_or_null(n);
    j["path"] = path_to_json(graph, l.path);
    j["scope"] = to_string(n.light.scope);
    if (n.light.position) j["position"] = point_to_json(l.matrix.apply(*n.light.position));
    if (n.light.direction) {
      const Vec2 d = *n.light.direction;
      j["direction"] =
          point_to_json({l.matrix.a * d.x + l.matrix.c * d.y, l.matrix.b * d.x + l.matrix.d * d.y});
    }
    j["node"] = l.node;
    lights.push_back(std::move(j));
  }
  json out = json::object();
  out["format"] = kEvaluationFormat;
  out["semantics"] = to_string(e.semantics);
  out["drawables"] = std::move(drawables);
  if (const CameraInstance* c = e.camera()) {
    const GraphNode& n = graph.node(c->node);
    json camera = json::object();
    camera["id"] = id_or_null(n);
    camera["matrix"] = matrix_to_json(c->matrix);
    camera["path"] = path_to_json(graph, c->path);
    camera["view"] = rect_to_json(n.camera.view);
    if (n.camera.viewport) camera["viewport"] = point_to_json(*n.camera.viewport);
    camera["node"] = c->node;
    out["camera"] = std::move(camera);
  } else {
    out["camera"] = nullptr;
  }
  out["lights"] = std::move(lights);
  out["stats"] = stats_to_json(e.stats, e.drawables.size());
  return out;
}

namespace {

json state_to_json(const SceneGraph& g, const Evaluation& e, const GraphState& s) {
  return {{"appearance", appearance_to_json(s.appearance)},
          {"lights", light_names_to_json(g, e, s.following_lights)}};
}

json step_to_json(const SceneGraph& g, const Evaluation& e, const EvaluationStep& s) {
  json j = json::object();
  j["index"] = s.index;
  j["action"] = to_string(s.action);
  if (s.node >= 0) {
    const GraphNode& n = g.node(s.node);
    j["node"] = s.node;
    j["id"] = id_or_null(n);
    j["type"] = to_string(n.type);
    j["path"] = path_to_json(g, s.path);
    if (s.through >= 0) j["through"] = s.through;
  }
  j["stack"] = s.stack;
  json transforms = json::array();
  for (const TransformEntry& t : s.transforms)
    transforms.push_back({{"node", t.node},
                          {"id", id_or_null(g.node(t.node))},
                          {"matrix", matrix_to_json(t.matrix)}});
  j["transforms"] = std::move(transforms);
  j["matrix"] = matrix_to_json(s.matrix);
  j["product"] = product_name(g, s.transforms);
  j["state"] = state_to_json(g, e, s.state);
  json saved = json::array();
  for (const SavedState& v : s.saved) {
    json entry = {{"node", v.node}};
    entry.update(state_to_json(g, e, v.state));
    saved.push_back(std::move(entry));
  }
  j["saved"] = std::move(saved);
  j["lights"] = light_names_to_json(g, e, s.lights);
  if (s.drawable >= 0) j["drawable"] = s.drawable;
  j["drawn"] = s.drawn;
  if (s.action == EvaluationAction::leave) j["restored"] = s.restored;
  j["caption"] = {{"en", s.caption.en}, {"cs", s.caption.cs}};
  return j;
}

}  // namespace

json evaluation_trace_to_json(const SceneGraph& graph, const Evaluation& evaluation,
                              const EvaluationTrace& trace) {
  json steps = json::array();
  for (const EvaluationStep& s : trace.steps) steps.push_back(step_to_json(graph, evaluation, s));
  json out = json::object();
  out["format"] = kTraceFormat;
  out["structure"] = kSceneGraphTraceStructure;
  out["semantics"] = to_string(evaluation.semantics);
  out["graph"] = scenegraph_to_json(graph);
  out["steps"] = std::move(steps);
  out["result"] = evaluation_to_json(graph, evaluation);
  return out;
}

}  // namespace scenetree::io
