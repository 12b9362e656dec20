// The scene graph of the lecture: an n-ary tree of groups, transforms,
// properties, shapes, lights and cameras, with pointers (`use` nodes) that
// turn it into a collapsed tree. This module holds the nodes, the builder for
// graphs made in code, and the rules that keep a graph evaluable.
//
//   SceneGraphBuilder b;
//   const int room = b.add(-1, GraphNode::make_group("room"));
//   const int t1 = b.add(room, GraphNode::make_transform(Transform::translation({2, 1}), "T1"));
//   b.add(t1, GraphNode::make_shape(Rect{{0, 0}, {2, 3}}, "chair"));
//   b.add(room, GraphNode::make_use("chair", "copy"));
//   SceneGraph graph = b.build();  // throws SceneGraphError naming the broken rule
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <scenetree/core/geometry.hpp>

namespace scenetree {

enum class GraphNodeType { group, separator, transform, property, shape, light, camera, use };

/// Where a property's value ends. `scoped`: every group, transform and
/// separator saves and restores the state, so a property reaches its later
/// siblings and their subtrees only. `sequential` (Open Inventor, VRML 1.0):
/// only a separator restores it, so a property leaks out of a group or a
/// transform to what follows.
enum class Semantics { scoped, sequential };

/// `subtree`: every shape under the light's parent, before or after it;
/// `following`: like a property; `global`: the whole scene.
enum class LightScope { subtree, following, global };

/// A transform node: scale first, then rotate, then translate; or a matrix.
struct Transform {
  std::optional<Vec2> translate;
  std::optional<double> rotate;  ///< degrees, counter-clockwise
  std::optional<Vec2> scale;
  bool uniform_scale = false;     ///< the scale was given as one number
  std::optional<Affine2> matrix;  ///< instead of the three above

  static Transform translation(Vec2 by);
  static Transform rotation(double degrees);
  static Transform scaling(Vec2 factors);
  static Transform from_matrix(const Affine2& m);

  /// T * R * S, or the matrix. Multiples of 90 degrees rotate exactly.
  Affine2 to_matrix() const;
};

/// The appearance a property node sets. Values are not composed: the last
/// value found applies; a key a property does not set is inherited.
struct Appearance {
  std::optional<std::string> texture;
  std::optional<std::string> fill;    ///< a colour: "#rrggbb", "#rgb" or a name (is_colour)
  std::optional<std::string> stroke;  ///< a colour
  std::optional<double> kd;           ///< diffuse reflection coefficient, 0..1
  std::optional<double> ks;           ///< specular reflection coefficient, 0..1

  /// Every key `later` sets replaces this one's.
  void override_with(const Appearance& later);
  bool empty() const { return !texture && !fill && !stroke && !kd && !ks; }
  bool operator==(const Appearance&) const = default;
};

struct GraphLight {
  std::optional<Vec2> position;   ///< a point light
  std::optional<Vec2> direction;  ///< or a light from a direction only
  LightScope scope = LightScope::subtree;
  bool operator==(const GraphLight&) const = default;
};

struct GraphCamera {
  Rect view;                     ///< the part of the plane it shows, in its own coordinates
  std::optional<Vec2> viewport;  ///< the picture's size [width, height], > 0
  bool operator==(const GraphCamera&) const = default;
};

/// One node. Which members mean something depends on `type`.
struct GraphNode {
  GraphNodeType type = GraphNodeType::group;
  std::string id;             ///< optional, but unique; a `use` names its target by it
  int parent = -1;            ///< index into SceneGraph::nodes(), -1 for the root
  std::vector<int> children;  ///< group, separator, transform
  Transform transform;        ///< transform
  Appearance appearance;      ///< property
  Shape shape;                ///< shape
  std::string text;           ///< shape: a label drawn with it (optional)
  GraphLight light;           ///< light
  GraphCamera camera;         ///< camera
  std::string ref;            ///< use: the target's id
  int target = -1;            ///< use: the target's index, set by validation
  int copy_of = -1;           ///< expanded graphs: the node this one copies

  static GraphNode make_group(std::string id = "");
  static GraphNode make_separator(std::string id = "");
  static GraphNode make_transform(const Transform& t, std::string id = "");
  static GraphNode make_property(const Appearance& a, std::string id = "");
  static GraphNode make_shape(const Shape& s, std::string id = "");
  static GraphNode make_light(const GraphLight& l, std::string id = "");
  static GraphNode make_camera(const GraphCamera& c, std::string id = "");
  static GraphNode make_use(std::string ref, std::string id = "");

  /// Group, separator and transform hold children.
  bool can_have_children() const;
};

/// Sanity limits: hostile or careless input must never crash or hang.
inline constexpr int kMaxGraphNodes = 1'000'000;
inline constexpr int kMaxGraphDepth = 200;  ///< a node's depth in the tree (root = 0)

/// The rules a scene graph must keep; every violation names its rule.
enum class GraphRule {
  no_root,               ///< the graph has no node
  second_root,           ///< a node without a parent besides the root
  bad_parent,            ///< a parent index that is no node
  children_not_allowed,  ///< a child under a property, shape, light, camera or use
  duplicate_id,          ///< two nodes with the same id
  missing_ref,           ///< a use without a target id
  unknown_target,        ///< a use naming an id no node has
  target_is_ancestor,    ///< a use pointing to itself or an ancestor: a cycle
  target_to_the_right,   ///< a use pointing to a node whose subtree is not complete before it
  bad_value,             ///< a value out of range (a colour, kd, a scale of 0, ...)
  too_many_nodes,        ///< more than kMaxGraphNodes nodes
  too_deep,              ///< a node deeper than kMaxGraphDepth
  // Found by evaluation:
  too_many_drawables,   ///< pointers multiply the drawables beyond the limit
  too_many_visits,      ///< pointers multiply the nodes visited beyond the limit
  too_many_steps,       ///< the trace would be longer than its limit
  evaluation_too_deep,  ///< pointers nest the evaluation deeper than its limit
  not_finite,           ///< a world matrix overflowed
};

/// The rule's name in messages and docs: "duplicate-id", "target-is-ancestor", ...
std::string to_string(GraphRule rule);

/// One broken rule: the node where it shows (the use, the second node with
/// an id, ...), the other node involved (the target, the first node), and
/// the member of the node that is wrong ("ref", "id", "fill", ...; "" for the
/// node itself). `message` names both nodes, their paths and the rule.
struct GraphProblem {
  GraphRule rule = GraphRule::bad_value;
  int node = -1;
  int other = -1;
  std::string member;
  std::string message;
};

/// A scene graph breaks a rule (from the builder, validation or evaluation).
class SceneGraphError : public std::runtime_error {
 public:
  explicit SceneGraphError(GraphProblem problem)
      : std::runtime_error(problem.message), problem_(std::move(problem)) {}
  const GraphProblem& problem() const { return problem_; }

 private:
  GraphProblem problem_;
};

/// A valid scene graph: nodes in preorder (root = 0, children left to right),
/// every pointer resolved and keeping the pointer rule. Only the builder and
/// expand_pointers() make one, so evaluation never meets a cycle.
class SceneGraph {
 public:
  const std::vector<GraphNode>& nodes() const { return nodes_; }
  const GraphNode& node(int index) const { return nodes_.at(static_cast<std::size_t>(index)); }
  int size() const { return static_cast<int>(nodes_.size()); }
  Semantics semantics() const { return semantics_; }
  void set_semantics(Semantics s) { semantics_ = s; }
  /// The graph's name ("" when none).
  const std::string& name() const { return name_; }
  void set_name(std::string name) { name_ = std::move(name); }

  /// The node with this id, or -1.
  int find(std::string_view id) const;
  /// The node's position among its parent's children (0 for the root).
  int index_in_parent(int node) const;
  /// The nodes from the root down to `node`, both included.
  std::vector<int> ancestors_and_self(int node) const;
  /// True when `ancestor` is `node` or lies above it.
  bool is_ancestor_or_self(int ancestor, int node) const;
  /// One past the last node of `node`'s subtree in preorder.
  int subtree_end(int node) const { return subtree_end_.at(static_cast<std::size_t>(node)); }
  /// A node's depth (root = 0).
  int depth(int node) const { return depth_.at(static_cast<std::size_t>(node)); }
  /// The node's id, or its index in its parent's children when it has none.
  std::string label(int node) const;
  /// "room/T1/T2/chair": the labels from the root, as messages show a node.
  std::string display_path(int node) const;
  /// `use "table" at room/T1/T3/table`: how messages name a node.
  std::string describe(int node) const;
  /// True for a graph made by expand_pointers() (its copies repeat ids).
  bool expanded() const { return expanded_; }

 private:
  friend class SceneGraphBuilder;
  friend SceneGraph expand_pointers(const SceneGraph& graph, int max_nodes);

  // Fills subtree_end_, index_in_parent_ and depth_ from nodes_ (in preorder).
  void index_nodes();

  std::vector<GraphNode> nodes_;
  std::vector<int> subtree_end_;
  std::vector<int> index_in_parent_;
  std::vector<int> depth_;
  Semantics semantics_ = Semantics::scoped;
  std::string name_;
  bool expanded_ = false;
};

/// Builds a graph in code: add the root with parent -1, then children under
/// their parents (in left-to-right order). build() renumbers the nodes in
/// preorder and checks every rule; the indices add() returns are the
/// builder's own.
class SceneGraphBuilder {
 public:
  explicit SceneGraphBuilder(Semantics semantics = Semantics::scoped) : semantics_(semantics) {}

  /// Adds a node under `parent` (-1: the root) and returns its index in the
  /// builder. Throws SceneGraphError when the parent cannot hold children,
  /// does not exist, or a second root is added.
  int add(int parent, GraphNode node);
  void set_name(std::string name) { name_ = std::move(name); }
  int size() const { return static_cast<int>(nodes_.size()); }

  /// Every broken rule, the graph's order (preorder), each once.
  std::vector<GraphProblem> problems() const;
  /// The graph; throws SceneGraphError with the first problem.
  SceneGraph build() const;

 private:
  std::vector<GraphNode> nodes_;
  Semantics semantics_;
  std::string name_;
};

/// The full tree behind a collapsed one: every `use` replaced by a copy of
/// its target's subtree (target node included) that takes the use's id. The
/// copies keep their originals' ids and `copy_of`; the result has no
/// pointers and evaluates exactly as `graph` does. Throws SceneGraphError
/// (too_many_nodes) when the copies would exceed `max_nodes`.
SceneGraph expand_pointers(const SceneGraph& graph, int max_nodes = kMaxGraphNodes);

/// "#rrggbb", "#rgb" or one of the colour names the renderer knows (black,
/// white, red, green, blue, yellow, brown, ...; see colour_names()).
bool is_colour(std::string_view text);
const std::vector<std::string_view>& colour_names();
/// A colour as a caption writes it: a named colour in Czech when `czech`
/// ("red" -> "červená"), anything else ("#c8965a", English) as given.
std::string colour_words(std::string_view colour, bool czech);

std::string to_string(GraphNodeType type);
std::string to_string(Semantics semantics);
std::string to_string(LightScope scope);
/// Parses a name; false when unknown.
bool parse_node_type(std::string_view text, GraphNodeType& type);
bool parse_semantics(std::string_view text, Semantics& semantics);
bool parse_light_scope(std::string_view text, LightScope& scope);

}  // namespace scenetree
