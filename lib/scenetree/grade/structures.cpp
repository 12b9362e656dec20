#include <scenetree/grade/structures.hpp>

#include <algorithm>
#include <map>

#include <scenetree/core/error.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/structures/registry.hpp>

namespace scenetree::grade::detail {

std::optional<StructureKind> structure_of_kind(const std::string& kind) {
  return io::structure_kind_of(kind);
}

bool traversal_gradable(const std::string& kind) {
  const std::optional<StructureKind> s = structure_of_kind(kind);
  return s && structure_facts(*s).traversal_graded;
}
bool build_gradable(const std::string& kind) {
  const std::optional<StructureKind> s = structure_of_kind(kind);
  return s && structure_facts(*s).build_graded;
}
bool point_query_gradable(const std::string& kind) {
  const std::optional<StructureKind> s = structure_of_kind(kind);
  return s && structure_facts(*s).point_query_graded;
}

namespace {

// The part's structure, built by its params as `scenetree build` would.
Structure build_by_params(const io::Exercise& ex, const Part& part) {
  const io::ExerciseParams& p = part.params;
  const StructureKind s = structure_of_kind(part.kind).value_or(StructureKind::kdtree);
  StructureOptions options;
  options.max_depth = p.max_depth;
  options.max_objects = p.max_objects;
  parse_split_rule(p.split, options.split);
  if (!parse_bvh_build_method(p.method, options.method) && s == StructureKind::bvh)
    throw InputError(ex.file, "/params/method",
                     "method must be \"bottom-up\", \"median\" or \"sah\"");
  options.nx = p.nx;
  options.ny = p.ny;
  return build_structure(s, ex.scene, options);
}

}  // namespace

TreeModel built_tree(const io::Exercise& ex, const Part& part) {
  return build_by_params(ex, part).to_model(ex.scene);
}

TreeModel query_tree(const io::Exercise& ex, const Part& part) {
  if (ex.tree && ex.tree->structure == structure_of_kind(part.kind)) return *ex.tree;
  return built_tree(ex, part);
}

Trace trace_model(const TreeModel& tree, const Scene& scene, const Ray& ray,
                  const TraversalOptions& options) {
  const std::vector<bool> given(tree.nodes.size(), true);
  return structure_from_model(tree, scene, given).trace(scene, ray, options);
}

Trace reference_trace(const io::Exercise& ex, const Part& part) {
  if (ex.scene.rays.empty())
    throw InputError(ex.file, "/scene", "a traversal exercise needs a ray in its scene");
  const TraversalOptions options{part.params.mode, part.params.mailbox};
  const Ray& ray = ex.scene.rays.at(static_cast<std::size_t>(ex.ray));
  try {
    if (ex.tree && ex.tree->structure == structure_of_kind(part.kind))
      return structure_from_model(*ex.tree, ex.scene, ex.leaf_objects_given)
          .trace(ex.scene, ray, options);
    // Built structures are traced as built (not through their model), so the
    // reference is the trace `scenetree walkthrough` shows for the exercise.
    return build_by_params(ex, part).trace(ex.scene, ray, options);
  } catch (InputError& e) {
    if (e.file().empty()) e.set_file(ex.tree_file.empty() ? ex.file : ex.tree_file);
    throw;
  }
}

std::optional<RayInterval> node_interval(const TreeModel& tree, int node, const Ray& ray) {
  const TreeNode& n = tree.nodes[static_cast<std::size_t>(node)];
  if (n.region.size() < 3) return clip_ray(ray, n.cell);
  // A convex region, counter-clockwise: clip against each edge's inner side
  // (Cyrus-Beck), the boundary included.
  double lo = 0, hi = std::numeric_limits<double>::infinity();
  const std::size_t count = n.region.size();
  for (std::size_t i = 0; i < count; ++i) {
    const Vec2 a = n.region[i];
    const Vec2 b = n.region[(i + 1) % count];
    const Vec2 e{b.x - a.x, b.y - a.y};
    // inside: cross(e, x - a) >= 0 with x = origin + t * direction
    const double at_origin = e.x * (ray.origin.y - a.y) - e.y * (ray.origin.x - a.x);
    const double rate = e.x * ray.direction.y - e.y * ray.direction.x;
    const double slack = 1e-12 * (std::fabs(e.x) + std::fabs(e.y)) *
                         (1 + std::fabs(ray.origin.x - a.x) + std::fabs(ray.origin.y - a.y));
    if (rate == 0) {
      if (at_origin < -slack) return std::nullopt;
      continue;
    }
    const double t = -at_origin / rate;
    if (rate > 0)
      lo = std::max(lo, t);
    else
      hi = std::min(hi, t);
  }
  if (!(lo <= hi) || !std::isfinite(hi)) return std::nullopt;
  return RayInterval{lo, hi};
}

namespace {

/// The tree cut down to what the traversal needs to reach `node`: the path
/// from the root to it and its subtree; every other child of a node on the
/// path becomes an empty leaf. `old_ids[new]` is the original id.
TreeModel cut_to_path(const TreeModel& tree, int node, std::vector<int>& old_ids) {
  std::vector<char> on_path(tree.nodes.size(), 0);
  for (int n = node; n >= 0; n = tree.nodes[static_cast<std::size_t>(n)].parent)
    on_path[static_cast<std::size_t>(n)] = 1;
  std::vector<char> below(tree.nodes.size(), 0);  // the node's subtree
  {
    std::vector<int> todo{node};
    while (!todo.empty()) {
      const int n = todo.back();
      todo.pop_back();
      below[static_cast<std::size_t>(n)] = 1;
      for (int c : tree.nodes[static_cast<std::size_t>(n)].children) todo.push_back(c);
    }
  }
  TreeModel cut;
  cut.structure = tree.structure;
  cut.bounds = tree.bounds;
  old_ids.clear();
  // Preorder over the kept nodes; a node off the path is kept as an empty leaf.
  struct Item {
    int old_id;
    int new_parent;
  };
  std::vector<Item> todo{{0, -1}};
  while (!todo.empty()) {
    const Item item = todo.back();
    todo.pop_back();
    const auto o = static_cast<std::size_t>(item.old_id);
    TreeNode copy = tree.nodes[o];
    copy.id = static_cast<int>(cut.nodes.size());
    copy.parent = item.new_parent;
    const bool keep = on_path[o] || below[o];
    std::vector<int> children = keep ? copy.children : std::vector<int>{};
    copy.children.clear();
    if (!keep) {
      copy.objects.clear();
      copy.split.reset();
      copy.line.reset();
    }
    if (item.new_parent >= 0)
      cut.nodes[static_cast<std::size_t>(item.new_parent)].children.push_back(copy.id);
    old_ids.push_back(item.old_id);
    cut.nodes.push_back(std::move(copy));
    const int me = static_cast<int>(cut.nodes.size()) - 1;
    for (auto it = children.rbegin(); it != children.rend(); ++it) todo.push_back({*it, me});
  }
  // Children were appended in pop order, which is their own order (pushed
  // reversed, popped in order); the ids are preorder.
  return cut;
}

}  // namespace

InnerStep inner_step(const Trace& reference, int node) {
  InnerStep out;
  for (const TraceStep& s : reference.steps)
    if (s.action == StepAction::inner && s.node == node) {
      out.kd_case = s.kd_case;
      out.pushed = s.pushed;
      out.caption = s.caption;
      return out;
    }
  const TreeModel& tree = reference.tree;
  if (structure_facts(tree.structure).layout == NodeLayout::boxes) {
    // Every child whose box the ray meets, the one entered first on top
    // (ties: the earlier child on top), as the BVH's traversal pushes them.
    struct Met {
      int child;
      double t;
    };
    std::vector<Met> met;
    for (int c : tree.nodes[static_cast<std::size_t>(node)].children)
      if (auto in = clip_ray(reference.ray, tree.nodes[static_cast<std::size_t>(c)].cell))
        met.push_back({c, in->t_enter});
    std::stable_sort(met.begin(), met.end(), [](const Met& a, const Met& b) { return a.t > b.t; });
    // Equal t: the later child goes below, so reverse each run of ties.
    for (std::size_t i = 0; i < met.size();) {
      std::size_t j = i;
      while (j < met.size() && met[j].t == met[i].t) ++j;
      std::reverse(met.begin() + static_cast<std::ptrdiff_t>(i),
                   met.begin() + static_cast<std::ptrdiff_t>(j));
      i = j;
    }
    for (const Met& m : met) out.pushed.push_back(m.child);
    const std::string& label = tree.nodes[static_cast<std::size_t>(node)].label;
    out.caption = {"Open node " + label +
                       ": test its children's boxes and push those the ray "
                       "meets, the nearest on top.",
                   "Otevřeme uzel " + label +
                       ": otestujeme obálky jeho potomků a vložíme ty, "
                       "které paprsek protíná, nejbližší navrch."};
    return out;
  }
  std::vector<int> old_ids;
  const TreeModel cut = cut_to_path(tree, node, old_ids);
  TraversalOptions options = reference.options;
  options.mode = TraversalMode::exact;  // no leaf on the way has a body: no early end
  const Trace t = trace_model(cut, reference.scene, reference.ray, options);
  int target = -1;
  for (std::size_t i = 0; i < old_ids.size(); ++i)
    if (old_ids[i] == node) target = static_cast<int>(i);
  for (const TraceStep& s : t.steps)
    if (s.action == StepAction::inner && s.node == target) {
      out.kd_case = s.kd_case;
      for (int c : s.pushed) out.pushed.push_back(old_ids[static_cast<std::size_t>(c)]);
      out.caption = s.caption;
      return out;
    }
  // The ray does not pass through the node's cell: nothing is pushed.
  const std::string& label = tree.nodes[static_cast<std::size_t>(node)].label;
  out.caption = {"The ray does not pass through the cell of node " + label + ": nothing is pushed.",
                 "Paprsek buňkou uzlu " + label + " neprochází: nic nevkládáme."};
  return out;
}

}  // namespace scenetree::grade::detail
