#include <scenetree/grade/sheets.hpp>

#include <scenetree/core/error.hpp>

namespace scenetree::grade {

std::vector<render::SheetSolution> sheet_solutions(const GradingExercise& exercise) {
  std::vector<render::SheetSolution> out;
  for (const Part& part : exercise.parts) {
    render::SheetSolution solution;
    solution.trace = part.reference.trace;
    solution.tree = part.reference.tree;
    if (part.kind.ends_with("-point-query")) solution.point = exercise.exercise.point;
    out.push_back(std::move(solution));
  }
  return out;
}

render::Sheet task_sheet(const io::Exercise& exercise,
                         std::vector<render::SheetSolution> solutions) {
  render::Sheet sheet;
  sheet.id = exercise.id;
  sheet.title = exercise.title;
  sheet.task = exercise.task;
  sheet.scene = exercise.scene;
  sheet.scene.rays.clear();
  const bool traversal = exercise.kind.ends_with("-traversal");
  if (traversal && !exercise.scene.rays.empty())
    sheet.ray = exercise.scene.rays.at(static_cast<std::size_t>(exercise.ray));
  sheet.point = exercise.point;
  if (traversal && io::structure_kind_of(exercise.kind) == StructureKind::bsp &&
      !solutions.empty() && solutions[0].trace)
    sheet.tree = solutions[0].trace->tree;
  sheet.solutions = std::move(solutions);
  return sheet;
}

render::SceneGraphSheet scenegraph_sheet(const io::Exercise& exercise) {
  if (!exercise.graph)
    throw InputError(exercise.file, "/graph", "a scene-graph exercise needs its \"graph\"");
  render::SceneGraphSheet sheet;
  sheet.id = exercise.id;
  sheet.title = exercise.title;
  sheet.task = exercise.task;
  sheet.task_kind = render::scenegraph_task_of(exercise.kind);
  sheet.graph = *exercise.graph;
  return sheet;
}

}  // namespace scenetree::grade
