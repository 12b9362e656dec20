// The registry of structures: one entry per structure with its facts, its
// build and its conversion from the node model; one type that holds any
// structure and traverses, traces and queries it. Names become kinds here.
//
//   const Structure s = build_structure(StructureKind::kdtree, scene, {.max_depth = 3});
//   const Trace trace = s.trace(scene, scene.rays[0], {.mode = TraversalMode::lecture});
//
// The built-in structures are entries of a table in registry.cpp; a program
// (or a test) adds its own with register_structure(), before it reads or
// builds one.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>
#include <vector>

#include <scenetree/core/point_query.hpp>
#include <scenetree/core/query.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/structure_kind.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/structures/bvh.hpp>
#include <scenetree/structures/kdtree.hpp>
#include <scenetree/structures/volume_tree.hpp>
#include <scenetree/trace/trace.hpp>

namespace scenetree {

/// The build options of every structure at once, as the command line and the
/// exercises give them; each entry takes those it uses.
struct StructureOptions {
  /// None: the structure's own default (kdtree 8, quadtree 6, bvh 64, ...).
  std::optional<int> max_depth{};
  int max_objects = 1;  ///< kdtree, quadtree, bvh, bsp
  KdSplitRule split = KdSplitRule::midpoint;
  BvhBuildMethod method = BvhBuildMethod::bottom_up;
  VolumeTreeKind bvh_volume = VolumeTreeKind::aabb;  ///< bvh: aabb: boxes; else this volume
  int nx = 0;                                        ///< grid: cells per axis; 0: chosen
  int ny = 0;
  double density = 2.0;  ///< grid: cells per object when nx and ny are chosen
  int candidates = 64;   ///< bsp: candidate lines weighed per node
  int leaf_edges = 3;    ///< circletree, obbtree: a node with fewer edges is a leaf
};

/// Any structure, with its kind: built, read from a tree, traversed, traced.
/// A value (copies share the immutable structure).
class Structure {
 public:
  template <class S>
  Structure(StructureKind kind, S structure)
      : kind_(kind), impl_(std::make_shared<const Holder<S>>(std::move(structure))) {}

  StructureKind kind() const { return kind_; }
  const StructureFacts& facts() const { return structure_facts(kind_); }

  /// The structure as the common node model, with labels.
  TreeModel to_model(const Scene& scene) const { return impl_->to_model(scene); }
  TreeStats stats(const Scene& scene) const;
  /// The ray's hit and the counters, untraced.
  TraversalResult traverse(const Scene& scene, const Ray& ray,
                           const TraversalOptions& options = {}) const {
    return impl_->traverse(scene, ray, options);
  }
  /// Casts the ray and records every step (the trace of `scenetree trace`).
  Trace trace(const Scene& scene, const Ray& ray, const TraversalOptions& options) const {
    return impl_->trace(kind_, scene, ray, options);
  }
  /// The point query on the node model (core/point_query.hpp).
  TreePointQuery locate(const Scene& scene, Vec2 p) const;

  /// The structure itself when it is an S (a Bvh, a VolumeTree, ...), else null.
  template <class S>
  const S* get_if() const {
    return static_cast<const S*>(impl_->get(typeid(S)));
  }

 private:
  struct Concept {
    virtual ~Concept() = default;
    virtual TreeModel to_model(const Scene& scene) const = 0;
    virtual TraversalResult traverse(const Scene& scene, const Ray& ray,
                                     const TraversalOptions& options) const = 0;
    virtual Trace trace(StructureKind kind, const Scene& scene, const Ray& ray,
                        const TraversalOptions& options) const = 0;
    virtual const void* get(const std::type_info& type) const = 0;
  };
  // The traversal instantiated once untraced and once with the recorder.
  template <class S>
  struct Holder final : Concept {
    explicit Holder(S s) : value(std::move(s)) {}
    TreeModel to_model(const Scene& scene) const override { return value.to_model(scene); }
    TraversalResult traverse(const Scene& scene, const Ray& ray,
                             const TraversalOptions& options) const override {
      return value.traverse(scene, ray, options);
    }
    Trace trace(StructureKind kind, const Scene& scene, const Ray& ray,
                const TraversalOptions& options) const override {
      return record_trace(value, kind, scene, ray, options);
    }
    const void* get(const std::type_info& type) const override {
      return type == typeid(S) ? &value : nullptr;
    }
    S value;
  };

  StructureKind kind_;
  std::shared_ptr<const Concept> impl_;
};

/// One structure: what is known of it and how it is made.
struct StructureEntry {
  StructureFacts facts;
  /// Builds it over the scene's objects (InputError when the options make no tree).
  Structure (*build)(const Scene& scene, const StructureOptions& options) = nullptr;
  /// Takes an explicit tree of this structure (a teacher's or a student's).
  /// Leaves whose objects were not listed (`leaf_objects_given`) get them by
  /// the overlap rule. InputError at "node N" when the tree is not valid.
  Structure (*from_model)(const TreeModel& model, const Scene& scene,
                          const std::vector<bool>& leaf_objects_given) = nullptr;
};

/// Adds a structure to the table and returns its kind. Register before
/// reading, building or naming one, from one thread (the table grows, it is
/// not locked). std::invalid_argument when the name is taken or a function
/// is missing.
StructureKind register_structure(StructureEntry entry);

/// The entry of a kind (std::out_of_range for a kind never registered).
const StructureEntry& structure_entry(StructureKind kind);
/// Every kind known: the built-in ones in their order, then those registered.
std::vector<StructureKind> structure_kinds();
/// The kind of a name ("kdtree"), or nullopt: for the readers and the command line.
std::optional<StructureKind> parse_structure(std::string_view name);
/// The names joined: "kdtree, quadtree, ..., obbtree" (for messages).
std::string structure_names(std::string_view separator = ", ");

/// Builds a structure of `kind` over the scene.
Structure build_structure(StructureKind kind, const Scene& scene,
                          const StructureOptions& options = {});
/// The structure a tree model describes (its `structure`).
Structure structure_from_model(const TreeModel& model, const Scene& scene,
                               const std::vector<bool>& leaf_objects_given = {});

}  // namespace scenetree
