// Drawing scene graphs: the evaluated scene through the camera, the graph as
// a diagram (tree edges solid, pointers dashed arrows, node kinds by shape and
// colour with a legend), and one frame per evaluation step (the graph with the
// current node, the transform stack as a column of matrices with their
// product, the state and the lights, the scene drawn so far, a caption).
// SVG, PNG or PDF by the extension; all steps as one multi-page PDF.
#pragma once

#include <string>
#include <vector>

#include <scenetree/render/render.hpp>
#include <scenetree/scenegraph/evaluation.hpp>
#include <scenetree/scenegraph/scenegraph.hpp>

namespace scenetree::render {

/// What a scene-graph figure shows without steps.
enum class GraphView {
  overview,  ///< the diagram and the scene side by side
  scene,     ///< the evaluated scene alone, through the camera
  graph,     ///< the diagram alone
};

/// A figure of the graph and its evaluation (made by evaluate(graph)).
void render_scenegraph(const SceneGraph& graph, const Evaluation& evaluation, GraphView view,
                       const Theme& theme, const std::string& path);

/// One step of an evaluation trace; throws InputError when `step` is out of range.
void render_evaluation_step(const SceneGraph& graph, const Evaluation& evaluation,
                            const EvaluationTrace& trace, int step, const Theme& theme,
                            const std::string& path);
/// Every step, one page each, in one PDF (page N shows step N-1), for Beamer.
void render_evaluation_pdf(const SceneGraph& graph, const Evaluation& evaluation,
                           const EvaluationTrace& trace, const Theme& theme,
                           const std::string& path);

/// The RGB of a colour a property may set ("#rrggbb", "#rgb" or one of
/// colour_names()) as "#rrggbb"; `fallback` when it is none of these.
std::string colour_hex(const std::string& colour, const std::string& fallback);

}  // namespace scenetree::render
