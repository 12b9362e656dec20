// A task sheet: page 1 is the task for the students (the title, the task
// text and the figure without the answer), the pages after it the solution
// (a build: the tree over the scene and its diagram; a traversal: the final
// frame and the steps as a table). docs/grading.md, "Task sheets".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <scenetree/render/render.hpp>

namespace scenetree::render {

/// The solution of one part of an exercise: a trace or a tree.
struct SheetSolution {
  Caption heading;  ///< "kD-tree", ...: names the part when there are several
  std::optional<Trace> trace;
  std::optional<TreeModel> tree;  ///< a build: the reference tree over Sheet::scene
  /// A point query: its point; the tree is drawn with the query (the cells
  /// holding the point filled, the nodes entered marked).
  std::optional<Vec2> point;
};

struct Sheet {
  std::string id;  ///< "KD1"
  Caption title;
  Caption task;
  Scene scene;  ///< drawn with the bodies only; `ray` and `tree` add to it
  std::optional<Ray> ray;
  std::optional<Vec2> point;  ///< a point query's point
  /// Cells the student must use, drawn on the task page (not the answer).
  std::optional<TreeModel> tree;
  std::vector<SheetSolution> solutions;
};

/// The task on page 1, one page per solution after it.
DisplayList draw_sheet(const Sheet& sheet, const Theme& theme, const TextMeasurer& measurer);

/// PDF: the task on page 1, one page per solution after it. SVG or PNG: the
/// task to `path`, the solutions to `<stem>-solution.<ext>` (and
/// `<stem>-solution-2.<ext>`, ... for further parts). Returns the paths
/// written.
std::vector<std::string> render_sheet(const Sheet& sheet, const Theme& theme,
                                      const std::string& path);

/// The file name of solution page `index` (0-based) beside `path`.
std::string solution_path(const std::string& path, int index);

}  // namespace scenetree::render
