// Scene-graph files (scenetree/scenegraph@1), the evaluation output
// (scenetree/evaluation@1) and the evaluation trace (scenetree/trace@1 with
// "structure": "scenegraph"). Every value is checked; every broken rule is an
// InputError with the JSON pointer of the offending value (see docs/scenegraph.md).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <scenetree/core/error.hpp>
#include <scenetree/scenegraph/evaluation.hpp>
#include <scenetree/scenegraph/scenegraph.hpp>

namespace scenetree::io {

using json = nlohmann::ordered_json;

inline constexpr const char* kSceneGraphFormat = "scenetree/scenegraph@1";
inline constexpr const char* kEvaluationFormat = "scenetree/evaluation@1";
/// The trace's "structure" member: its format is scenetree/trace@1.
inline constexpr const char* kSceneGraphTraceStructure = "scenegraph";

/// Reads a scene graph and checks every rule (ids unique, the pointer rule,
/// values in range, at most kMaxGraphNodes nodes, kMaxGraphDepth levels).
/// Unknown members are rejected, except names starting with "_" or "x-".
/// `node_pointers` (optional) receives each node's JSON pointer, by the
/// graph's node index (preorder), for errors found later by evaluation.
SceneGraph scenegraph_from_json(const json& value, const std::string& file,
                                const std::string& pointer = "",
                                std::vector<std::string>* node_pointers = nullptr);
/// The graph as a file; reading it back gives the same graph.
json scenegraph_to_json(const SceneGraph& graph);

/// A broken rule as the error of the file it came from: the pointer of the
/// node (and of its member, "…/ref", "…/id"), the problem's message.
InputError to_input_error(const SceneGraphError& error, const std::string& file,
                          const std::vector<std::string>& node_pointers);

/// A path as the contract writes it: ids, or the index in the parent's
/// children (a number) for a node without id.
json path_to_json(const SceneGraph& graph, const std::vector<int>& path);
/// The name by which drawables list a light: its id, or its path joined by "/".
std::string light_name(const SceneGraph& graph, const LightInstance& light);

/// The evaluation file: drawables, the camera, and (extensions) each
/// drawable's node, geometry and text, every light, the counters.
json evaluation_to_json(const SceneGraph& graph, const Evaluation& evaluation);

/// The trace file: the graph embedded, one step per node entered and left
/// (the transform stack with each matrix and their product, the state, the
/// state stack, the lights in force, the drawables so far), and the
/// evaluation as its result.
json evaluation_trace_to_json(const SceneGraph& graph, const Evaluation& evaluation,
                              const EvaluationTrace& trace);

json matrix_to_json(const Affine2& m);
json appearance_to_json(const Appearance& a);

}  // namespace scenetree::io
