// Drawing scene graphs: the evaluated scene through the camera, the graph as
// a diagram (tree edges solid, pointers dashed arrows, node kinds by shape and
// colour with a legend), and one frame per evaluation step (the graph with the
// current node, the transform stack as a column of matrices with their
// product, the state and the lights, the scene drawn so far, a caption);
// and the task sheets of the scene-graph exercises. SVG, PNG or PDF by the
// extension; all steps, or all pages of a sheet, as one multi-page PDF.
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
/// `mistake`: a grader's figure (the nodes are the graph's node indices).
DisplayList draw_scenegraph_figure(const SceneGraph& graph, const Evaluation& evaluation,
                                   GraphView view, const Theme& theme, const TextMeasurer& measurer,
                                   const MistakeMarks& mistake = {});
/// One step of an evaluation trace; throws InputError when `step` is out of range.
DisplayList draw_evaluation_step(const SceneGraph& graph, const Evaluation& evaluation,
                                 const EvaluationTrace& trace, int step, const Theme& theme,
                                 const TextMeasurer& measurer);
/// Every step, a page each.
DisplayList draw_evaluation(const SceneGraph& graph, const Evaluation& evaluation,
                            const EvaluationTrace& trace, const Theme& theme,
                            const TextMeasurer& measurer);

/// The same as files: SVG, PNG or PDF by the extension.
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

/// What a scene-graph exercise asks, and so what its task page pictures.
enum class SceneGraphTask {
  build,     ///< the graph of the pictured object (SG1, SG2): the evaluated scene
  pointers,  ///< the same with pointers (SG3): the evaluated scene, copies as drawn
  order,     ///< how the pictured graph is evaluated (SG4): its diagram
};

/// The task of a scene-graph exercise kind ("scenegraph-build",
/// "scenegraph-pointers", "scenegraph-order"); throws InputError for another.
SceneGraphTask scenegraph_task_of(const std::string& kind);

/// A scene-graph exercise's task sheet.
struct SceneGraphSheet {
  std::string id;  ///< "SG1"
  Caption title;
  Caption task;
  SceneGraphTask task_kind = SceneGraphTask::build;
  SceneGraph graph;  ///< the reference graph, evaluated by its own semantics
};

/// The sheet's pages (see render_scenegraph_sheet).
DisplayList draw_scenegraph_sheet(const SceneGraphSheet& sheet, const Theme& theme,
                                  const TextMeasurer& measurer);

/// Page 1 the task: the id and title, the task text and the figure without
/// the answer (build, pointers: the evaluated scene on a coordinate grid;
/// order: the diagram, with what its properties and lights set). Then the
/// solution: the diagram beside the evaluated scene, what every node holds
/// under them, and for order the evaluation as a table, one row per node
/// entered or left, on as many pages as it needs to stay legible (10 pt at
/// the default size). PDF: every page in one file; SVG or PNG: the task to
/// `path`, the solution pages to solution_path(path, 0), solution_path(path,
/// 1), ... (render/sheet.hpp). Returns the paths written. docs/grading.md,
/// "Scene-graph sheets".
std::vector<std::string> render_scenegraph_sheet(const SceneGraphSheet& sheet, const Theme& theme,
                                                 const std::string& path);

/// The RGB of a colour a property may set ("#rrggbb", "#rgb" or one of
/// colour_names()) as "#rrggbb"; `fallback` when it is none of these.
std::string colour_hex(const std::string& colour, const std::string& fallback);

}  // namespace scenetree::render
