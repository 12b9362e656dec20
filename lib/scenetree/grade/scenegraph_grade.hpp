// Grading the scene-graph exercises (SG1-SG4 and their companions). A
// submitted graph is right when it evaluates to the same drawn shapes as the
// reference: the same world geometry (within a tolerance) and the same
// resolved appearance, in any order and built in any way. The pointer
// exercises also count the geometry nodes (and a graph breaking the pointer
// rule is not read at all); the evaluation-order exercise compares the nodes
// entered and left, the stacks after each step and the drawn shapes. The
// rules are in docs/grading.md, "Scene graphs".
#pragma once

#include <string>
#include <vector>

#include <scenetree/grade/grade.hpp>
#include <scenetree/scenegraph/evaluation.hpp>

namespace scenetree::grade {

/// The weights of a scene-graph exercise's score, in points.
struct SceneGraphRubric {
  // scenegraph-build and scenegraph-pointers
  double geometry = 0;    ///< every drawn shape where the reference draws one
  double appearance = 0;  ///< with the reference's colour, texture, kd, ks
  double nodes = 0;       ///< pointers: no more geometry nodes than the reference
  // scenegraph-order
  double order = 0;   ///< the nodes entered and left, in order
  double stacks = 0;  ///< the transform stack and the state after each step
  double drawn = 0;   ///< each drawn shape with its product, colour and lights
};

/// The rubric of a prepared scene-graph exercise (its "rubric" or the defaults).
SceneGraphRubric scenegraph_rubric(const GradingExercise& exercise);

/// prepare() for the kinds "scenegraph-...": checks the rubric and that the
/// reference graph evaluates (InputError naming the exercise file).
GradingExercise prepare_scenegraph(const io::Exercise& exercise);
/// The reference as a submission: the graph, or the order and the drawn shapes.
Submission solve_scenegraph(const GradingExercise& exercise);
GradeResult grade_scenegraph(const GradingExercise& exercise, const Submission& submission);

/// Drawn shapes as the grader compares them: the shape in world coordinates.
struct WorldShape {
  enum class Kind { area, circle, segment } kind = Kind::area;
  std::vector<Vec2> points;  ///< area: the corners; segment: the end points; circle: the centre
  double qa = 0, qb = 0, qc = 0;  ///< circle: the ellipse r²·L·Lᵀ = [qa qb; qb qc]
};
WorldShape world_shape(const Shape& shape, const Affine2& matrix);
/// Same geometry within `tolerance` (corners in any order and orientation).
bool same_geometry(const WorldShape& a, const WorldShape& b, double tolerance);
/// Same resolved appearance (colours compared by value: "red" = "#f00" = "#ff0000").
bool same_appearance(const Appearance& a, const Appearance& b);

/// "T3·T2", "T3*T2", "T3 T2" -> {"T3", "T2"}; "I" or "" -> {}.
std::vector<std::string> product_factors(const std::string& product);

}  // namespace scenetree::grade
