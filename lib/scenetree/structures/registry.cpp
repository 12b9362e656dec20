#include <scenetree/structures/registry.hpp>

#include <deque>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include <scenetree/core/error.hpp>
#include <scenetree/structures/bsp.hpp>
#include <scenetree/structures/grid.hpp>
#include <scenetree/structures/quadtree.hpp>

namespace scenetree {

namespace {

// ---------------------------------------------------------------------------
// The built-in structures, one entry each, in the order of StructureKind.

StructureEntry kdtree_entry() {
  StructureEntry e;
  e.facts = {.name = "kdtree",
             .layout = NodeLayout::axis_cuts,
             .title = {"kD-tree", "kD-strom"},
             .noun = {"kD-tree", "kD-strom"},
             .child_names = {"low", "high"},
             .near_far = true,
             .traversal_graded = true,
             .build_graded = true,
             .point_query_graded = true};
  e.build = [](const Scene& scene, const StructureOptions& o) {
    KdBuildOptions options;
    if (o.max_depth) options.max_depth = *o.max_depth;
    options.max_objects = o.max_objects;
    options.split = o.split;
    return Structure(StructureKind::kdtree, KdTree::build(scene, options));
  };
  e.from_model = [](const TreeModel& model, const Scene& scene, const std::vector<bool>& given) {
    return Structure(StructureKind::kdtree, KdTree::from_model(model, scene, given));
  };
  return e;
}

StructureEntry quadtree_entry() {
  StructureEntry e;
  e.facts = {.name = "quadtree",
             .layout = NodeLayout::quadrants,
             .title = {"Quadtree", "Kvadrantový strom"},
             .noun = {"quadtree", "kvadrantový strom"},
             .child_names = {"SW", "SE", "NW", "NE"},
             .traversal_graded = true,
             .build_graded = true,
             .point_query_graded = true};
  e.build = [](const Scene& scene, const StructureOptions& o) {
    QuadBuildOptions options;
    if (o.max_depth) options.max_depth = *o.max_depth;
    options.max_objects = o.max_objects;
    return Structure(StructureKind::quadtree, QuadTree::build(scene, options));
  };
  e.from_model = [](const TreeModel& model, const Scene& scene, const std::vector<bool>& given) {
    return Structure(StructureKind::quadtree, QuadTree::from_model(model, scene, given));
  };
  return e;
}

StructureEntry bvh_entry() {
  StructureEntry e;
  e.facts = {.name = "bvh",
             .layout = NodeLayout::boxes,
             .title = {"BVH", "hierarchie obálek (BVH)"},
             .noun = {"BVH", "hierarchie obálek (BVH)"},
             .bounding_volumes = true,
             .traversal_graded = true,
             .build_graded = true,
             .point_query_graded = true};
  e.build = [](const Scene& scene, const StructureOptions& o) {
    BvhBuildOptions options;
    if (o.max_depth) options.max_depth = *o.max_depth;
    options.max_objects = o.max_objects;
    options.method = o.method;
    Bvh bvh = Bvh::build(scene, options);
    // Other volumes than boxes: the same nodes, each bounded by its volume.
    if (o.bvh_volume != VolumeTreeKind::aabb)
      return Structure(StructureKind::bvh, VolumeTree::from_bvh(bvh, scene, o.bvh_volume));
    return Structure(StructureKind::bvh, std::move(bvh));
  };
  e.from_model = [](const TreeModel& model, const Scene& scene, const std::vector<bool>&) {
    const bool other_volumes = !model.nodes.empty() &&
                               (model.nodes[0].circle || model.nodes[0].obb || model.nodes[0].kdop);
    if (other_volumes) return Structure(StructureKind::bvh, VolumeTree::from_model(model, scene));
    return Structure(StructureKind::bvh, Bvh::from_model(model, scene));
  };
  return e;
}

StructureEntry grid_entry() {
  StructureEntry e;
  e.facts = {.name = "grid",
             .layout = NodeLayout::cells,
             .title = {"Grid", "Mřížka"},
             .noun = {"grid", "mřížka"},
             .cell_walk = true};
  e.build = [](const Scene& scene, const StructureOptions& o) {
    GridBuildOptions options;
    options.nx = o.nx;
    options.ny = o.ny;
    options.density = o.density;
    return Structure(StructureKind::grid, Grid::build(scene, options));
  };
  e.from_model = [](const TreeModel& model, const Scene& scene, const std::vector<bool>& given) {
    return Structure(StructureKind::grid, Grid::from_model(model, scene, given));
  };
  return e;
}

StructureEntry bsp_entry() {
  StructureEntry e;
  e.facts = {.name = "bsp",
             .layout = NodeLayout::lines,
             .title = {"BSP tree", "strom BSP"},
             .noun = {"BSP tree", "strom BSP"},
             .child_names = {"back", "front"},
             .near_far = true,
             .traversal_graded = true,
             .point_query_graded = true};
  e.build = [](const Scene& scene, const StructureOptions& o) {
    BspBuildOptions options;
    if (o.max_depth) options.max_depth = *o.max_depth;
    options.max_objects = o.max_objects;
    options.max_candidates = o.candidates;
    return Structure(StructureKind::bsp, BspTree::build(scene, options));
  };
  e.from_model = [](const TreeModel& model, const Scene& scene, const std::vector<bool>& given) {
    return Structure(StructureKind::bsp, BspTree::from_model(model, scene, given));
  };
  return e;
}

// The circle and the oriented-box hierarchies differ in their volume only.
template <StructureKind kind, VolumeTreeKind volume>
StructureEntry volume_tree_entry(StructureFacts facts) {
  StructureEntry e;
  e.facts = std::move(facts);
  e.facts.layout = NodeLayout::body_volumes;
  e.facts.bounding_volumes = true;
  e.build = [](const Scene& scene, const StructureOptions& o) {
    VolumeTreeBuildOptions options;
    if (o.max_depth) options.max_depth = *o.max_depth;
    options.leaf_edges = o.leaf_edges;
    return Structure(kind, VolumeTree::build(scene, volume, options));
  };
  e.from_model = [](const TreeModel& model, const Scene& scene, const std::vector<bool>&) {
    return Structure(kind, VolumeTree::from_model(model, scene));
  };
  return e;
}

StructureEntry circletree_entry() {
  return volume_tree_entry<StructureKind::circletree, VolumeTreeKind::circle>(
      {.name = "circletree",
       .title = {"Circle hierarchy", "hierarchie kružnic"},
       .noun = {"circletree", "circletree"},
       .volume_word = "circle",
       .volume_words = "circles"});
}

StructureEntry obbtree_entry() {
  return volume_tree_entry<StructureKind::obbtree, VolumeTreeKind::obb>(
      {.name = "obbtree",
       .title = {"OBB tree", "strom OBB"},
       .noun = {"obbtree", "obbtree"},
       .volume_word = "oriented box",
       .volume_words = "oriented boxes"});
}

// The table: the built-in entries first, at the index of their kind; a deque,
// so that an entry stays where it is when others are registered.
std::deque<StructureEntry>& table() {
  static std::deque<StructureEntry> entries{kdtree_entry(), quadtree_entry(), bvh_entry(),
                                            grid_entry(),   bsp_entry(),      circletree_entry(),
                                            obbtree_entry()};
  return entries;
}

}  // namespace

StructureKind register_structure(StructureEntry entry) {
  std::deque<StructureEntry>& entries = table();
  if (entry.facts.name.empty() || !entry.build || !entry.from_model)
    throw std::invalid_argument("scenetree: a structure needs a name, a build and a from_model");
  if (parse_structure(entry.facts.name))
    throw std::invalid_argument("scenetree: structure \"" + entry.facts.name +
                                "\" is registered already");
  if (entries.size() > std::numeric_limits<std::underlying_type_t<StructureKind>>::max())
    throw std::invalid_argument("scenetree: too many structures");
  entries.push_back(std::move(entry));
  return static_cast<StructureKind>(entries.size() - 1);
}

const StructureEntry& structure_entry(StructureKind kind) {
  return table().at(static_cast<std::size_t>(kind));
}

const StructureFacts& structure_facts(StructureKind kind) {
  return structure_entry(kind).facts;
}

const std::string& to_string(StructureKind kind) {
  return structure_facts(kind).name;
}

std::vector<StructureKind> structure_kinds() {
  std::vector<StructureKind> kinds;
  for (std::size_t i = 0; i < table().size(); ++i) kinds.push_back(static_cast<StructureKind>(i));
  return kinds;
}

std::optional<StructureKind> parse_structure(std::string_view name) {
  const std::deque<StructureEntry>& entries = table();
  for (std::size_t i = 0; i < entries.size(); ++i)
    if (entries[i].facts.name == name) return static_cast<StructureKind>(i);
  return std::nullopt;
}

std::string structure_names(std::string_view separator) {
  std::string out;
  for (const StructureEntry& e : table()) {
    if (!out.empty()) out += separator;
    out += e.facts.name;
  }
  return out;
}

Structure build_structure(StructureKind kind, const Scene& scene, const StructureOptions& options) {
  return structure_entry(kind).build(scene, options);
}

Structure structure_from_model(const TreeModel& model, const Scene& scene,
                               const std::vector<bool>& leaf_objects_given) {
  return structure_entry(model.structure).from_model(model, scene, leaf_objects_given);
}

TreeStats Structure::stats(const Scene& scene) const {
  return compute_stats(to_model(scene), static_cast<int>(scene.objects.size()));
}

TreePointQuery Structure::locate(const Scene& scene, Vec2 p) const {
  return locate_point(to_model(scene), scene, p);
}

}  // namespace scenetree
