// The task sheets of the exercises as the renderer draws them: the task page's
// figure (what the task pictures, never the answer) and the reference
// solutions. docs/grading.md, "Task sheets".
//
//   const io::Exercise ex = io::read_exercise("KD1.json");
//   render::render_sheet(grade::task_sheet(ex, grade::sheet_solutions(grade::prepare(ex))),
//                        theme, "kd1.pdf");
#pragma once

#include <vector>

#include <scenetree/grade/grade.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/render/scenegraph.hpp>
#include <scenetree/render/sheet.hpp>

namespace scenetree::grade {

/// The reference solution of every part of a prepared exercise.
std::vector<render::SheetSolution> sheet_solutions(const GradingExercise& exercise);

/// The sheet of a spatial exercise (a build, traversal or point query). The
/// task page's figure is the scene, with the ray for a traversal and the
/// point for a point query; a tree's cells appear only where the student
/// cannot derive them by a stated rule: the BSP tree's lines (any body edge
/// may be chosen). kD-trees, quadtrees and BVHs follow the rule the task
/// states (KD1: "build the kD-tree"), so their cells would give the answer away.
render::Sheet task_sheet(const io::Exercise& exercise,
                         std::vector<render::SheetSolution> solutions);

/// The sheet of a scene-graph exercise: what its task pictures follows its kind.
/// Throws InputError when the exercise has no graph.
render::SceneGraphSheet scenegraph_sheet(const io::Exercise& exercise);

}  // namespace scenetree::grade
