// Internal to the grade layer: the exercise's structure built by a part's
// params (or read from the exercise's tree), its reference trace, and the
// lecture's traversal continued from any stack a student wrote. One place
// per structure, so that the grader itself speaks only of the node model.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <scenetree/core/tree_model.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/trace/trace.hpp>

namespace scenetree::grade::detail {

/// kdtree for "kdtree-traversal"; nullopt when the kind names no structure.
std::optional<StructureKind> structure_of_kind(const std::string& kind);

/// Whether the grader grades the traversals, builds and point queries of the
/// structure an exercise kind names ("bsp-traversal").
bool traversal_gradable(const std::string& kind);
bool build_gradable(const std::string& kind);
bool point_query_gradable(const std::string& kind);

/// The tree the part's params build over the exercise's scene.
TreeModel built_tree(const io::Exercise& exercise, const Part& part);
/// The tree a traversal or point query runs on: the exercise's own tree when it
/// gives one of the part's structure, else built_tree().
TreeModel query_tree(const io::Exercise& exercise, const Part& part);

/// The reference trace of a traversal part: the exercise's ray through the
/// exercise's tree (or the tree the params build) in the params' mode.
Trace reference_trace(const io::Exercise& exercise, const Part& part);

/// Traces `ray` through an explicit tree of any structure (all leaves'
/// objects as listed).
Trace trace_model(const TreeModel& tree, const Scene& scene, const Ray& ray,
                  const TraversalOptions& options);

/// The part of the ray inside a node's cell (a BSP node: its convex region;
/// a BVH node: its box), or nullopt when the ray misses it.
std::optional<RayInterval> node_interval(const TreeModel& tree, int node, const Ray& ray);

/// What an inner node does when it is popped: the same for every stack (the
/// case and the children pushed depend on the node and the ray alone).
struct InnerStep {
  std::optional<KdCase> kd_case;
  std::vector<int> pushed;  ///< push order
  Caption caption;
};
/// From the reference trace when it opens the node; else by tracing the tree
/// cut down to the path from the root to the node.
InnerStep inner_step(const Trace& reference, int node);

}  // namespace scenetree::grade::detail
