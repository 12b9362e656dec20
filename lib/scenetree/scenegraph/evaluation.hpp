// Evaluation of a scene graph as the lecture describes it: depth-first, left
// to right, with a transform stack (pushed on the way down, popped on the
// way up) and a state stack for the appearance. A pointer evaluates its
// target, target node included, at the pointer's place. The result is every
// drawn shape with its world matrix, appearance and lights; the trace is one
// step per node entered and left, with everything a frame needs to draw it.
//
//   const Evaluation e = evaluate(graph);              // no trace: nothing recorded
//   EvaluationTrace trace;
//   const Evaluation same = evaluate(graph, trace);    // and every step
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <scenetree/core/geometry.hpp>
#include <scenetree/scenegraph/scenegraph.hpp>

namespace scenetree {

/// Limits that keep a hostile graph from running away: pointers to pointers
/// can multiply the work exponentially, so it is counted and bounded.
struct EvaluationOptions {
  std::optional<Semantics> semantics;  ///< overrides the graph's own
  int max_drawables = 1'000'000;
  long long max_visits = 10'000'000;  ///< nodes entered, pointers' copies included
  int max_depth = 1000;               ///< nested nodes entered, through pointers too
  int max_trace_steps = 100'000;      ///< only when tracing
  /// Only when tracing: the stacks, paths and saved states of all steps
  /// together (each step copies them, so a deep graph fills memory fast).
  long long max_trace_entries = 4'000'000;
};

/// One entry of the transform stack: the transform node and its matrix.
struct TransformEntry {
  int node = -1;
  Affine2 matrix;
};

/// A drawn shape: one per path, so an instanced shape appears once per pointer.
struct Drawable {
  int node = -1;            ///< the shape node
  std::vector<int> path;    ///< nodes from the root; a pointer's target stands as the use
  Affine2 matrix;           ///< world = T_root * ... * T_parent
  Appearance appearance;    ///< resolved: the last value found for each key
  std::vector<int> lights;  ///< indices into Evaluation::lights, in evaluation order
};

/// A light where evaluation met it (an instanced light once per pointer).
struct LightInstance {
  int node = -1;
  std::vector<int> path;
  Affine2 matrix;  ///< places its position (or turns its direction)
};

/// A camera where evaluation met it, placed by the transforms above it.
struct CameraInstance {
  int node = -1;
  std::vector<int> path;
  Affine2 matrix;
};

/// The counters every evaluation returns beside its answer.
struct EvaluationStats {
  long long nodes_visited = 0;  ///< nodes entered (a pointer's target and its subtree count again)
  int pointers_followed = 0;
  int max_depth = 0;       ///< the deepest node stack
  int max_transforms = 0;  ///< the deepest transform stack
};

struct Evaluation {
  Semantics semantics = Semantics::scoped;
  std::vector<Drawable> drawables;      ///< in evaluation order
  std::vector<LightInstance> lights;    ///< every light met, in evaluation order
  std::vector<CameraInstance> cameras;  ///< every camera met; the first is the active one
  EvaluationStats stats;

  const CameraInstance* camera() const { return cameras.empty() ? nullptr : &cameras.front(); }
};

enum class EvaluationAction { start, enter, leave, done };

struct EvaluationCaption {
  std::string en;
  std::string cs;
};

/// The state the state stack saves: the appearance and the lights that act
/// like properties (scope `following`).
struct GraphState {
  Appearance appearance;
  std::vector<int> following_lights;  ///< indices into Evaluation::lights
  bool operator==(const GraphState&) const = default;
};

/// A saved state and the node that will restore it when left.
struct SavedState {
  int node = -1;
  GraphState state;
};

/// One step: everything is the situation after the step.
struct EvaluationStep {
  int index = 0;
  EvaluationAction action = EvaluationAction::start;
  int node = -1;           ///< enter, leave: the node
  int through = -1;        ///< the use whose target this node is evaluated as, or -1
  std::vector<int> path;   ///< the node's path, as in Drawable::path
  std::vector<int> stack;  ///< nodes entered and not yet left, root first
  std::vector<TransformEntry> transforms;  ///< the transform stack, bottom first
  Affine2 matrix;                          ///< their product
  GraphState state;                        ///< the current state
  std::vector<SavedState> saved;           ///< the state stack, bottom first
  std::vector<int> lights;  ///< the lights in force here (indices into Evaluation::lights)
  int drawable = -1;        ///< enter of a shape: the drawable it made
  int drawn = 0;            ///< drawables made so far
  bool restored = false;    ///< leave: the node restored the saved state
  EvaluationCaption caption;
};

struct EvaluationTrace {
  std::vector<EvaluationStep> steps;
};

/// Evaluates a graph. Throws SceneGraphError (too_many_drawables,
/// too_many_visits, evaluation_too_deep, not_finite) when a limit is passed.
Evaluation evaluate(const SceneGraph& graph, const EvaluationOptions& options = {});
/// The same, recording every step (too_many_steps past max_trace_steps).
Evaluation evaluate(const SceneGraph& graph, EvaluationTrace& trace,
                    const EvaluationOptions& options = {});

/// "T1·T2", the product of a transform stack in the lecture's notation
/// ("I" when empty). Transforms are named by id, or by path without one.
std::string product_name(const SceneGraph& graph, const std::vector<TransformEntry>& stack);

std::string to_string(EvaluationAction action);

}  // namespace scenetree
