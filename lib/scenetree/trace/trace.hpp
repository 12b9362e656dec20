// A trace is data: every step of a traversal with the stack after it and a
// caption in English and Czech. Frames, the player, the PDF and the grader
// are all views of it.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include <scenetree/core/bvh_events.hpp>
#include <scenetree/core/grid_events.hpp>
#include <scenetree/core/query.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>

namespace scenetree {

struct Caption {
  std::string en;
  std::string cs;
};

/// `prune`: a BVH node popped and dropped, its box beginning beyond the
/// nearest hit so far.
enum class StepAction { start, inner, leaf, prune, done };

struct TraceStep {
  int index = 0;
  StepAction action = StepAction::start;
  int node = -1;  ///< inner, leaf: the node popped
  std::string label;
  std::optional<RayInterval> interval;  ///< [t_enter, t_exit]: P_N and P_F
  std::optional<double> t_split;        ///< kd inner: P
  std::optional<KdCase> kd_case;
  std::optional<KdCaseReason> kd_reason;
  int near_child = -1;
  int far_child = -1;
  std::vector<int> pushed;             ///< push order
  std::vector<ChildCrossing> crossed;  ///< quadtree inner: children the ray enters, in order
  std::vector<BvhBoxTest> box_tests;   ///< bvh inner: every child's box test, in child order
  std::optional<GridStepEvent> grid;   ///< grid leaf: the cell and the walk's state there
  std::vector<int> stack;              ///< after the step, bottom first
  std::vector<ObjectTest> tested;
  bool has_accepted = false;  ///< leaf: whether "accepted" is meaningful (null otherwise)
  int accepted = -1;          ///< object index ending the traversal here, or -1
  RayHit best;                ///< nearest hit known after this step
  bool best_outside_cell = false;
  bool stack_blocks = false;
  Caption caption;
};

struct Trace {
  StructureKind structure = StructureKind::kdtree;
  TraversalOptions options;
  Scene scene;
  TreeModel tree;
  Ray ray;
  std::vector<TraceStep> steps;
  RayHit result;
  TraversalStats stats;
  /// Lecture mode: the exact mode's answer, when it differs (for captions).
  std::optional<RayHit> exact_result;
};

/// The recording tracer: turns traversal events into TraceSteps with
/// captions. Give it the scene and the tree (for labels) before traversing.
class TraceRecorder {
 public:
  static constexpr bool enabled = true;

  TraceRecorder(const Scene& scene, const TreeModel& tree, const Ray& ray,
                TraversalOptions options);

  void start(std::span<const StackEntry> stack);
  void kd_inner(const KdInnerEvent& event, std::span<const StackEntry> stack);
  void quad_inner(const QuadInnerEvent& event, std::span<const StackEntry> stack);
  void leaf(const LeafEvent& event, std::span<const StackEntry> stack);
  /// BSP: the kD-tree's near/far step along a general line.
  void bsp_inner(const KdInnerEvent& event, std::span<const StackEntry> stack) {
    kd_inner(event, stack);
  }
  /// BVH: a node opened (its children's boxes tested) or pruned.
  void bvh_node(const BvhNodeEvent& event, std::span<const StackEntry> stack);
  void bvh_leaf(const BvhLeafEvent& event, std::span<const StackEntry> stack);
  /// Grid: the walk reached a cell; the leaf() that follows becomes its step.
  void grid_step(const GridStepEvent& event, std::span<const StackEntry> stack);
  void done(const RayHit& result, const TraversalStats& stats);

  /// Lecture mode: tell the recorder the true closest hit, so the final
  /// captions can say where the lecture's rule went wrong. Call before traversing.
  void set_exact_result(const RayHit& exact) { exact_result_ = exact; }

  std::vector<TraceStep>& steps() { return steps_; }
  const RayHit& result() const { return result_; }
  const TraversalStats& stats() const { return stats_; }

 private:
  std::vector<int> stack_nodes(std::span<const StackEntry> stack) const;
  /// The fields of a leaf step (the grid's and the BVH's too), caption aside.
  TraceStep leaf_step(const LeafEvent& event, std::span<const StackEntry> stack) const;
  /// " A is hit at t = 1.00; B is missed." in both languages.
  void append_tests(const std::vector<ObjectTest>& tested, std::string& en, std::string& cs) const;
  const std::string& label(int node) const;
  std::string object_id(int object) const;

  const Scene& scene_;
  const TreeModel& tree_;
  Ray ray_;
  TraversalOptions options_;
  std::optional<RayHit> exact_result_;
  std::vector<TraceStep> steps_;
  // Which ancestor's split point became a node's P_N or P_F (by node id).
  std::map<int, std::string> enter_from_;
  std::map<int, std::string> exit_from_;
  std::set<int> fresh_;                        ///< nodes whose P_N or P_F is their parent's P
  std::optional<GridStepEvent> pending_grid_;  ///< grid: the cell whose leaf step comes next
  RayHit result_;
  TraversalStats stats_;
};

/// Casts `ray` through a structure (anything with to_model() and a templated
/// traverse(), such as KdTree) and records every step: the trace that
/// `scenetree trace` writes. In lecture mode the exact answer is computed too,
/// so the captions can say where the lecture's rule goes wrong.
template <class S>
Trace record_trace(const S& structure, StructureKind kind, const Scene& scene, const Ray& ray,
                   const TraversalOptions& options) {
  Trace trace;
  trace.structure = kind;
  trace.options = options;
  trace.scene = scene;
  trace.tree = structure.to_model(scene);
  trace.ray = ray;
  TraceRecorder recorder(trace.scene, trace.tree, ray, options);
  if (options.mode == TraversalMode::lecture) {
    TraversalOptions exact = options;
    exact.mode = TraversalMode::exact;
    const RayHit truth = structure.traverse(scene, ray, exact).hit;
    recorder.set_exact_result(truth);
    trace.exact_result = truth;
  }
  structure.traverse(scene, ray, options, recorder);
  trace.steps = std::move(recorder.steps());
  trace.result = recorder.result();
  trace.stats = recorder.stats();
  return trace;
}

std::string to_string(StepAction action);
std::string to_string(KdCase kd_case);
std::string to_string(TraversalMode mode);

/// A readable table of the steps (`scenetree trace --text`).
std::string format_trace_table(const Trace& trace, const std::string& lang = "en");

}  // namespace scenetree
