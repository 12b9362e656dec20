// The text notation of scene-graph submissions (docs/notation.md, "Scene
// graphs"): the graph as an indented tree, one node a line, and the
// evaluation order as one step a line. The text is turned into exactly the
// JSON a student would hand in (a scenegraph@1 document, "order", "drawn"),
// so the grader reads both forms the same way. Errors are InputError with
// "line L, column C".
#pragma once

#include <string>

#include <scenetree/grade/submission.hpp>

namespace scenetree::grade {

/// Whether a text submission is a scene graph or an evaluation order: its
/// first line after "exercise" and "student" starts with a node type, "name",
/// "semantics", "enter", "leave" or "drawn".
bool is_scenegraph_text(const std::string& text);

/// Reads the notation; the graph is checked as the JSON reader checks it,
/// and its errors point at the line and column of the node or attribute.
Submission scenegraph_submission_from_text(const std::string& text, const std::string& file);

/// Writes the graph, the order and the drawn shapes of `submission` in the
/// notation; reading the text back gives the same JSON.
std::string scenegraph_submission_to_text(const Submission& submission);

}  // namespace scenetree::grade
