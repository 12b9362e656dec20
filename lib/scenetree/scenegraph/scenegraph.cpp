#include <scenetree/scenegraph/scenegraph.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace scenetree {

// ===========================================================================
// Transforms and appearance

Transform Transform::translation(Vec2 by) {
  Transform t;
  t.translate = by;
  return t;
}

Transform Transform::rotation(double degrees) {
  Transform t;
  t.rotate = degrees;
  return t;
}

Transform Transform::scaling(Vec2 factors) {
  Transform t;
  t.scale = factors;
  return t;
}

Transform Transform::from_matrix(const Affine2& m) {
  Transform t;
  t.matrix = m;
  return t;
}

namespace {

// cos and sin of an angle in degrees; exact for multiples of 90 (a quarter
// turn gives [0, 1, -1, 0], not 6e-17) and as close as a double gets for
// multiples of 30 and 45 (sin 30 = 0.5), so the lecture's angles give clean
// matrices.
void cos_sin_degrees(double degrees, double& c, double& s) {
  const double turn = std::fmod(degrees, 360.0);
  if (turn == std::trunc(turn) && std::fmod(turn, 15.0) == 0) {
    const int whole = (static_cast<int>(turn) % 360 + 360) % 360;
    const int quarter = whole / 90;
    const int rest = whole % 90;
    double rc = 1, rs = 0;  // cos and sin of `rest`
    if (rest == 30) {
      rc = std::sqrt(3.0) / 2;
      rs = 0.5;
    } else if (rest == 45) {
      rc = rs = std::sqrt(0.5);
    } else if (rest == 60) {
      rc = 0.5;
      rs = std::sqrt(3.0) / 2;
    } else if (rest != 0) {
      const double radians = rest * std::numbers::pi / 180.0;
      rc = std::cos(radians);
      rs = std::sin(radians);
    }
    // Turn by whole quarters: (c, s) -> (-s, c).
    for (int q = 0; q < quarter; ++q) {
      const double t = rc;
      rc = -rs;
      rs = t;
    }
    c = rc;
    s = rs;
    return;
  }
  const double radians = turn * std::numbers::pi / 180.0;
  c = std::cos(radians);
  s = std::sin(radians);
}

}  // namespace

Affine2 Transform::to_matrix() const {
  if (matrix) return *matrix;
  Affine2 m;
  if (scale) m = Affine2{scale->x, 0, 0, scale->y, 0, 0};
  if (rotate) {
    double c = 1, s = 0;
    cos_sin_degrees(*rotate, c, s);
    m = Affine2{c, s, -s, c, 0, 0} * m;
  }
  if (translate) m = Affine2{1, 0, 0, 1, translate->x, translate->y} * m;
  return m;
}

void Appearance::override_with(const Appearance& later) {
  if (later.texture) texture = later.texture;
  if (later.fill) fill = later.fill;
  if (later.stroke) stroke = later.stroke;
  if (later.kd) kd = later.kd;
  if (later.ks) ks = later.ks;
}

// ===========================================================================
// Nodes

namespace {

GraphNode node_of(GraphNodeType type, std::string id) {
  GraphNode n;
  n.type = type;
  n.id = std::move(id);
  return n;
}

}  // namespace

GraphNode GraphNode::make_group(std::string id) {
  return node_of(GraphNodeType::group, std::move(id));
}

GraphNode GraphNode::make_separator(std::string id) {
  return node_of(GraphNodeType::separator, std::move(id));
}

GraphNode GraphNode::make_transform(const Transform& t, std::string id) {
  GraphNode n = node_of(GraphNodeType::transform, std::move(id));
  n.transform = t;
  return n;
}

GraphNode GraphNode::make_property(const Appearance& a, std::string id) {
  GraphNode n = node_of(GraphNodeType::property, std::move(id));
  n.appearance = a;
  return n;
}

GraphNode GraphNode::make_shape(const Shape& s, std::string id) {
  GraphNode n = node_of(GraphNodeType::shape, std::move(id));
  n.shape = s;
  return n;
}

GraphNode GraphNode::make_light(const GraphLight& l, std::string id) {
  GraphNode n = node_of(GraphNodeType::light, std::move(id));
  n.light = l;
  return n;
}

GraphNode GraphNode::make_camera(const GraphCamera& c, std::string id) {
  GraphNode n = node_of(GraphNodeType::camera, std::move(id));
  n.camera = c;
  return n;
}

GraphNode GraphNode::make_use(std::string ref, std::string id) {
  GraphNode n = node_of(GraphNodeType::use, std::move(id));
  n.ref = std::move(ref);
  return n;
}

bool GraphNode::can_have_children() const {
  return type == GraphNodeType::group || type == GraphNodeType::separator ||
         type == GraphNodeType::transform;
}

// ===========================================================================
// The graph

int SceneGraph::find(std::string_view id) const {
  if (id.empty()) return -1;
  for (int i = 0; i < size(); ++i)
    if (nodes_[static_cast<std::size_t>(i)].id == id) return i;
  return -1;
}

int SceneGraph::index_in_parent(int node) const {
  return index_in_parent_.at(static_cast<std::size_t>(node));
}

void SceneGraph::index_nodes() {
  const std::size_t n = nodes_.size();
  // In preorder a subtree ends where its last child's subtree ends, and a
  // parent comes before its children.
  subtree_end_.assign(n, 0);
  for (std::size_t i = n; i-- > 0;) {
    const GraphNode& node = nodes_[i];
    subtree_end_[i] = node.children.empty()
                          ? static_cast<int>(i) + 1
                          : subtree_end_[static_cast<std::size_t>(node.children.back())];
  }
  index_in_parent_.assign(n, 0);
  depth_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const GraphNode& node = nodes_[i];
    for (std::size_t k = 0; k < node.children.size(); ++k) {
      const auto child = static_cast<std::size_t>(node.children[k]);
      index_in_parent_[child] = static_cast<int>(k);
      depth_[child] = depth_[i] + 1;
    }
  }
}

std::vector<int> SceneGraph::ancestors_and_self(int node) const {
  std::vector<int> chain;
  for (int n = node; n >= 0; n = this->node(n).parent) chain.push_back(n);
  std::reverse(chain.begin(), chain.end());
  return chain;
}

bool SceneGraph::is_ancestor_or_self(int ancestor, int node) const {
  // Preorder: the subtree of `ancestor` is the range [ancestor, subtree_end).
  return ancestor <= node && node < subtree_end(ancestor);
}

std::string SceneGraph::label(int node) const {
  const GraphNode& n = this->node(node);
  return n.id.empty() ? std::to_string(index_in_parent(node)) : n.id;
}

std::string SceneGraph::display_path(int node) const {
  std::string out;
  for (int n : ancestors_and_self(node)) {
    if (!out.empty()) out += '/';
    out += label(n);
  }
  return out;
}

std::string SceneGraph::describe(int node) const {
  const GraphNode& n = this->node(node);
  std::string out = to_string(n.type);
  if (!n.id.empty()) out += " \"" + n.id + "\"";
  return out + " at " + display_path(node);
}

// ===========================================================================
// Rules

namespace {

bool finite(Vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

bool finite(const Affine2& m) {
  return std::isfinite(m.a) && std::isfinite(m.b) && std::isfinite(m.c) && std::isfinite(m.d) &&
         std::isfinite(m.e) && std::isfinite(m.f);
}

bool finite(const Shape& shape) {
  if (const auto* r = std::get_if<Rect>(&shape)) return finite(r->min) && finite(r->max);
  if (const auto* c = std::get_if<Circle>(&shape))
    return finite(c->center) && std::isfinite(c->radius);
  if (const auto* s = std::get_if<Segment>(&shape)) return finite(s->a) && finite(s->b);
  const auto& p = std::get<Polygon>(shape);
  return std::all_of(p.points.begin(), p.points.end(), [](Vec2 q) { return finite(q); });
}

// The first value of a node that is out of range: the member and why.
struct BadValue {
  std::string member;
  std::string why;
};

std::optional<BadValue> check_values(const GraphNode& n) {
  switch (n.type) {
    case GraphNodeType::transform: {
      const Transform& t = n.transform;
      if (t.matrix && (t.translate || t.rotate || t.scale))
        return BadValue{"matrix", "a matrix excludes translate, rotate and scale"};
      if (t.translate && !finite(*t.translate))
        return BadValue{"translate", "must be finite numbers"};
      if (t.rotate && !std::isfinite(*t.rotate)) return BadValue{"rotate", "must be finite"};
      if (t.scale) {
        if (!finite(*t.scale)) return BadValue{"scale", "must be finite numbers"};
        if (t.scale->x == 0 || t.scale->y == 0)
          return BadValue{"scale", "a scale of 0 would flatten the subtree to nothing"};
      }
      if (t.matrix) {
        if (!finite(*t.matrix)) return BadValue{"matrix", "must be finite numbers"};
        if (t.matrix->a * t.matrix->d - t.matrix->b * t.matrix->c == 0)
          return BadValue{"matrix", "the matrix is singular (a*d - b*c = 0)"};
      }
      return std::nullopt;
    }
    case GraphNodeType::property: {
      const Appearance& a = n.appearance;
      if (a.empty()) return BadValue{"", "a property sets at least one key"};
      if (a.texture && a.texture->empty()) return BadValue{"texture", "must not be empty"};
      if (a.fill && !is_colour(*a.fill))
        return BadValue{"fill", "not a colour (\"#rrggbb\", \"#rgb\" or a colour name)"};
      if (a.stroke && !is_colour(*a.stroke))
        return BadValue{"stroke", "not a colour (\"#rrggbb\", \"#rgb\" or a colour name)"};
      if (a.kd && !(*a.kd >= 0 && *a.kd <= 1)) return BadValue{"kd", "must be from 0 to 1"};
      if (a.ks && !(*a.ks >= 0 && *a.ks <= 1)) return BadValue{"ks", "must be from 0 to 1"};
      return std::nullopt;
    }
    case GraphNodeType::shape: {
      if (!finite(n.shape)) return BadValue{"", "the geometry must be finite numbers"};
      if (const auto* c = std::get_if<Circle>(&n.shape); c && c->radius < 0)
        return BadValue{"circle", "the radius must be >= 0"};
      if (const auto* r = std::get_if<Rect>(&n.shape);
          r && (r->min.x > r->max.x || r->min.y > r->max.y))
        return BadValue{"rect", "xmin must not exceed xmax, nor ymin ymax"};
      if (const auto* p = std::get_if<Polygon>(&n.shape); p && p->points.size() < 3)
        return BadValue{"polygon", "a polygon needs at least 3 points"};
      return std::nullopt;
    }
    case GraphNodeType::light: {
      const GraphLight& l = n.light;
      if (l.position.has_value() == l.direction.has_value())
        return BadValue{"", "a light has either a \"position\" or a \"direction\""};
      if (l.position && !finite(*l.position)) return BadValue{"position", "must be finite"};
      if (l.direction) {
        if (!finite(*l.direction)) return BadValue{"direction", "must be finite"};
        if (l.direction->x == 0 && l.direction->y == 0)
          return BadValue{"direction", "must not be zero"};
      }
      return std::nullopt;
    }
    case GraphNodeType::camera: {
      const Rect& v = n.camera.view;
      if (!finite(v.min) || !finite(v.max)) return BadValue{"view", "must be finite"};
      if (!(v.min.x < v.max.x && v.min.y < v.max.y))
        return BadValue{"view", "the view must have a width and a height"};
      if (n.camera.viewport) {
        const Vec2 p = *n.camera.viewport;
        if (!finite(p) || !(p.x > 0 && p.y > 0))
          return BadValue{"viewport", "width and height must be > 0"};
      }
      return std::nullopt;
    }
    default:
      return std::nullopt;
  }
}

GraphProblem problem(GraphRule rule, int node, int other, std::string member, std::string message) {
  return GraphProblem{rule, node, other, std::move(member), std::move(message)};
}

// Checks the rules on a graph already in preorder, and resolves the pointers.
std::vector<GraphProblem> check_rules(std::vector<GraphNode>& nodes, const SceneGraph& g) {
  std::vector<GraphProblem> problems;
  std::unordered_map<std::string, int> first_with_id;
  first_with_id.reserve(nodes.size());
  for (int i = 0; i < g.size(); ++i) {
    GraphNode& n = nodes[static_cast<std::size_t>(i)];
    if (g.depth(i) > kMaxGraphDepth) {
      problems.push_back(problem(GraphRule::too_deep, i, -1, "",
                                 g.describe(i) + " lies deeper than " +
                                     std::to_string(kMaxGraphDepth) +
                                     " levels; the rule: a scene graph is at most " +
                                     std::to_string(kMaxGraphDepth) + " levels deep"));
      return problems;  // the rest would be checked on a graph cut short
    }
    if (!n.id.empty() && !g.expanded()) {
      auto [it, inserted] = first_with_id.emplace(n.id, i);
      if (!inserted) {
        problems.push_back(problem(GraphRule::duplicate_id, i, it->second, "id",
                                   "duplicate id \"" + n.id + "\": " + g.describe(i) + " and " +
                                       g.describe(it->second) +
                                       "; the rule: every id names one node"));
      }
    }
    if (auto bad = check_values(n)) {
      problems.push_back(problem(
          GraphRule::bad_value, i, -1, bad->member,
          g.describe(i) + ": " + (bad->member.empty() ? "" : bad->member + ": ") + bad->why));
    }
  }
  // Pointers after the ids are known.
  for (int i = 0; i < g.size(); ++i) {
    GraphNode& n = nodes[static_cast<std::size_t>(i)];
    if (n.type != GraphNodeType::use) continue;
    n.target = -1;
    if (n.ref.empty()) {
      problems.push_back(problem(GraphRule::missing_ref, i, -1, "ref",
                                 g.describe(i) + " names no target; the rule: a pointer names "
                                                 "the node it points to by its id"));
      continue;
    }
    auto it = first_with_id.find(n.ref);
    if (it == first_with_id.end()) {
      problems.push_back(problem(GraphRule::unknown_target, i, -1, "ref",
                                 g.describe(i) + " points to \"" + n.ref +
                                     "\", and no node has that id; the rule: a pointer "
                                     "names the node it points to by its id"));
      continue;
    }
    const int target = it->second;
    if (target == i) {
      problems.push_back(problem(GraphRule::target_is_ancestor, i, target, "ref",
                                 g.describe(i) +
                                     " points to itself; the rule: a pointer never points to "
                                     "itself or an ancestor (that would be a cycle)"));
    } else if (g.is_ancestor_or_self(target, i)) {
      problems.push_back(problem(GraphRule::target_is_ancestor, i, target, "ref",
                                 g.describe(i) + " points to " + g.describe(target) +
                                     ", its own ancestor; the rule: a pointer never points to "
                                     "an ancestor (that would be a cycle), only to a node whose "
                                     "subtree is complete before it"));
    } else if (target > i) {
      problems.push_back(problem(GraphRule::target_to_the_right, i, target, "ref",
                                 g.describe(i) + " points to " + g.describe(target) +
                                     ", which lies to its right; the rule: a pointer points "
                                     "only to a node whose subtree is complete before it in "
                                     "left-to-right order"));
    } else {
      n.target = target;
    }
  }
  std::stable_sort(problems.begin(), problems.end(),
                   [](const GraphProblem& a, const GraphProblem& b) { return a.node < b.node; });
  return problems;
}

[[noreturn]] void throw_problem(GraphProblem p) {
  throw SceneGraphError(std::move(p));
}

}  // namespace

// ===========================================================================
// Builder

int SceneGraphBuilder::add(int parent, GraphNode node) {
  const int index = size();
  if (index >= kMaxGraphNodes) {
    throw_problem(problem(GraphRule::too_many_nodes, -1, -1, "",
                          "more than " + std::to_string(kMaxGraphNodes) +
                              " nodes; the rule: a scene graph has at most " +
                              std::to_string(kMaxGraphNodes) + " nodes"));
  }
  node.children.clear();
  node.target = -1;
  node.copy_of = -1;
  if (parent < 0) {
    if (!nodes_.empty()) {
      throw_problem(problem(GraphRule::second_root, -1, -1, "",
                            "a second root: the graph has its root already; the rule: one "
                            "root (put a group above several trees)"));
    }
  } else {
    if (parent >= index) {
      throw_problem(problem(GraphRule::bad_parent, -1, -1, "",
                            "parent " + std::to_string(parent) + " is no node of the builder"));
    }
    GraphNode& p = nodes_[static_cast<std::size_t>(parent)];
    if (!p.can_have_children()) {
      throw_problem(problem(GraphRule::children_not_allowed, -1, -1, "children",
                            "a " + to_string(p.type) +
                                (p.id.empty() ? std::string() : " \"" + p.id + "\"") +
                                " cannot have children; the rule: only a group, a separator "
                                "and a transform have children"));
    }
    p.children.push_back(index);
  }
  node.parent = parent;
  nodes_.push_back(std::move(node));
  return index;
}

namespace {

// The builder's nodes renumbered in preorder (children left to right).
std::vector<GraphNode> in_preorder(const std::vector<GraphNode>& nodes) {
  std::vector<int> order;
  order.reserve(nodes.size());
  std::vector<int> todo = {0};
  while (!todo.empty()) {
    const int n = todo.back();
    todo.pop_back();
    order.push_back(n);
    const auto& children = nodes[static_cast<std::size_t>(n)].children;
    for (auto it = children.rbegin(); it != children.rend(); ++it) todo.push_back(*it);
  }
  std::vector<int> new_index(nodes.size(), -1);
  for (std::size_t i = 0; i < order.size(); ++i)
    new_index[static_cast<std::size_t>(order[i])] = static_cast<int>(i);
  std::vector<GraphNode> out;
  out.reserve(order.size());
  for (int old : order) {
    GraphNode n = nodes[static_cast<std::size_t>(old)];
    if (n.parent >= 0) n.parent = new_index[static_cast<std::size_t>(n.parent)];
    for (int& c : n.children) c = new_index[static_cast<std::size_t>(c)];
    out.push_back(std::move(n));
  }
  return out;
}

}  // namespace

std::vector<GraphProblem> SceneGraphBuilder::problems() const {
  if (nodes_.empty()) {
    return {problem(GraphRule::no_root, -1, -1, "", "the scene graph has no node (no root)")};
  }
  SceneGraph g;
  g.nodes_ = in_preorder(nodes_);
  g.index_nodes();
  return check_rules(g.nodes_, g);
}

SceneGraph SceneGraphBuilder::build() const {
  if (nodes_.empty())
    throw_problem(problem(GraphRule::no_root, -1, -1, "", "the scene graph has no node (no root)"));
  SceneGraph g;
  g.nodes_ = in_preorder(nodes_);
  g.index_nodes();
  g.semantics_ = semantics_;
  g.name_ = name_;
  std::vector<GraphProblem> found = check_rules(g.nodes_, g);
  if (!found.empty()) throw_problem(std::move(found.front()));
  return g;
}

// ===========================================================================
// Expanding the collapsed tree

SceneGraph expand_pointers(const SceneGraph& graph, int max_nodes) {
  SceneGraph out;
  out.semantics_ = graph.semantics_;
  out.name_ = graph.name_;
  out.expanded_ = true;
  std::vector<GraphNode>& nodes = out.nodes_;
  // Explicit stack: each entry copies `source` under `parent` in the output;
  // a use is replaced by its target (following chains), keeping the use's id.
  struct Copy {
    int source;
    int parent;
    std::string id;
  };
  std::vector<Copy> todo = {{0, -1, graph.node(0).id}};
  while (!todo.empty()) {
    Copy c = std::move(todo.back());
    todo.pop_back();
    int source = c.source;
    while (graph.node(source).type == GraphNodeType::use) source = graph.node(source).target;
    if (static_cast<int>(nodes.size()) >= max_nodes) {
      throw_problem(problem(
          GraphRule::too_many_nodes, c.source, -1, "",
          "expanding the pointers gives more than " + std::to_string(max_nodes) + " nodes"));
    }
    GraphNode n = graph.node(source);
    n.id = std::move(c.id);
    n.parent = c.parent;
    n.children.clear();
    n.copy_of = source;
    const int index = static_cast<int>(nodes.size());
    if (c.parent >= 0) nodes[static_cast<std::size_t>(c.parent)].children.push_back(index);
    const std::vector<int>& children = graph.node(source).children;
    for (auto it = children.rbegin(); it != children.rend(); ++it)
      todo.push_back({*it, index, graph.node(*it).id});
    nodes.push_back(std::move(n));
  }
  // Children were numbered as they were popped: that is preorder already.
  out.index_nodes();
  return out;
}

// ===========================================================================
// Colours and names

const std::vector<std::string_view>& colour_names() {
  static const std::vector<std::string_view> names = {
      "black", "white",  "grey", "gray",  "red",     "green",  "blue",      "yellow", "orange",
      "brown", "purple", "pink", "cyan",  "magenta", "olive",  "navy",      "teal",   "maroon",
      "lime",  "silver", "gold", "beige", "tan",     "sienna", "chocolate", "wheat"};
  return names;
}

std::string colour_words(std::string_view colour, bool czech) {
  // In the order of colour_names().
  static constexpr std::string_view kCzech[] = {
      "černá",   "bílá",         "šedá",        "šedá",       "červená",   "zelená",   "modrá",
      "žlutá",   "oranžová",     "hnědá",       "fialová",    "růžová",    "azurová",  "purpurová",
      "olivová", "tmavomodrá",   "modrozelená", "kaštanová",  "limetková", "stříbrná", "zlatá",
      "béžová",  "světle hnědá", "siena",       "čokoládová", "pšeničná"};
  if (czech) {
    const auto& names = colour_names();
    for (std::size_t i = 0; i < names.size() && i < std::size(kCzech); ++i)
      if (names[i] == colour) return std::string(kCzech[i]);
  }
  return std::string(colour);
}

bool is_colour(std::string_view text) {
  if (text.starts_with('#')) {
    const std::string_view hex = text.substr(1);
    if (hex.size() != 3 && hex.size() != 6) return false;
    return std::all_of(hex.begin(), hex.end(), [](char c) {
      return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
    });
  }
  const auto& names = colour_names();
  return std::find(names.begin(), names.end(), text) != names.end();
}

namespace {

constexpr std::pair<GraphNodeType, const char*> kTypeNames[] = {
    {GraphNodeType::group, "group"},         {GraphNodeType::separator, "separator"},
    {GraphNodeType::transform, "transform"}, {GraphNodeType::property, "property"},
    {GraphNodeType::shape, "shape"},         {GraphNodeType::light, "light"},
    {GraphNodeType::camera, "camera"},       {GraphNodeType::use, "use"}};

}  // namespace

std::string to_string(GraphNodeType type) {
  for (const auto& [t, name] : kTypeNames)
    if (t == type) return name;
  return "?";
}

std::string to_string(Semantics semantics) {
  return semantics == Semantics::scoped ? "scoped" : "sequential";
}

std::string to_string(LightScope scope) {
  switch (scope) {
    case LightScope::subtree:
      return "subtree";
    case LightScope::following:
      return "following";
    case LightScope::global:
      return "global";
  }
  return "?";
}

std::string to_string(GraphRule rule) {
  switch (rule) {
    case GraphRule::no_root:
      return "no-root";
    case GraphRule::second_root:
      return "second-root";
    case GraphRule::bad_parent:
      return "bad-parent";
    case GraphRule::children_not_allowed:
      return "children-not-allowed";
    case GraphRule::duplicate_id:
      return "duplicate-id";
    case GraphRule::missing_ref:
      return "missing-ref";
    case GraphRule::unknown_target:
      return "unknown-target";
    case GraphRule::target_is_ancestor:
      return "target-is-ancestor";
    case GraphRule::target_to_the_right:
      return "target-to-the-right";
    case GraphRule::bad_value:
      return "bad-value";
    case GraphRule::too_many_nodes:
      return "too-many-nodes";
    case GraphRule::too_deep:
      return "too-deep";
    case GraphRule::too_many_drawables:
      return "too-many-drawables";
    case GraphRule::too_many_visits:
      return "too-many-visits";
    case GraphRule::too_many_steps:
      return "too-many-steps";
    case GraphRule::evaluation_too_deep:
      return "evaluation-too-deep";
    case GraphRule::not_finite:
      return "not-finite";
  }
  return "?";
}

bool parse_node_type(std::string_view text, GraphNodeType& type) {
  for (const auto& [t, name] : kTypeNames) {
    if (text == name) {
      type = t;
      return true;
    }
  }
  return false;
}

bool parse_semantics(std::string_view text, Semantics& semantics) {
  if (text == "scoped") {
    semantics = Semantics::scoped;
  } else if (text == "sequential") {
    semantics = Semantics::sequential;
  } else {
    return false;
  }
  return true;
}

bool parse_light_scope(std::string_view text, LightScope& scope) {
  if (text == "subtree") {
    scope = LightScope::subtree;
  } else if (text == "following") {
    scope = LightScope::following;
  } else if (text == "global") {
    scope = LightScope::global;
  } else {
    return false;
  }
  return true;
}

}  // namespace scenetree
