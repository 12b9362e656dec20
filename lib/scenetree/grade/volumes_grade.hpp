// Grading the bounding-volume exercises: "volumes" (BVC1: the five volumes
// of each pictured shape and their order by area) and "circletree-build"
// (CH1: the circle hierarchy of a body). A submitted volume is right when it
// encloses the shape, up to a tolerance for coordinates read off a drawing,
// and its area is within a tolerance of the least one of its kind. The rules
// are in docs/grading.md, "Bounding volumes".
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <scenetree/core/volumes.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/render/volumes.hpp>

namespace scenetree::grade {

// The split of an object's points in BVC1: each volume, and the order.
inline constexpr double kVolumeShare = 0.18;
inline constexpr double kOrderShare = 0.10;
// The split of CH1: the nodes (which quadrants, where the threshold stops),
// their circles, and the answer "how many children can a node have".
inline constexpr double kStructureShare = 0.5;
inline constexpr double kCirclesShare = 0.4;
inline constexpr double kChildrenShare = 0.1;
/// The share of the question's points for a near answer: "1-4" (1 never
/// happens with tight boxes) or "2-8" (the lecture's octants, in 3D).
inline constexpr double kChildrenNearCredit = 0.5;

GradingExercise prepare_volumes(const io::Exercise& exercise);
Submission solve_volumes(const GradingExercise& exercise);
GradeResult grade_volumes(const GradingExercise& exercise, const Submission& submission);

/// The points a volume must hold: a polygon's or a rectangle's corners, a
/// segment's ends, 256 points around a circle.
std::vector<Vec2> points_to_enclose(const Shape& shape);
/// The size tolerances are relative to: the diameter of the least circle.
double shape_size(const std::vector<Vec2>& points);

/// The reference's volume of `kind` in the submission's form.
SubmittedVolume reference_volume(const BoundingVolumes& volumes, VolumeKind kind);
/// The area and the perimeter of a submitted volume (after it is checked to be well formed).
double submitted_area(const SubmittedVolume& volume);
double submitted_perimeter(const SubmittedVolume& volume);

/// The judgement of one submitted volume.
struct VolumeCheck {
  bool well_formed = true;  ///< false: `problem` says why (an OBB not a rectangle, ...)
  Caption problem;
  double outside = 0;  ///< how far the worst point lies outside (<= 0: none)
  Vec2 worst;          ///< that point
  bool encloses = true;
  double area = 0;
  double allowed = 0;  ///< the least area grown by the tolerance (Steiner: A + P t + pi t^2)
  double excess = 0;   ///< (area - allowed) / least, at least 0
  double credit = 0;   ///< 0 to 1
};
/// `points` must lie inside (within params.enclose_tolerance * size);
/// `least` is the reference's volume of the same kind.
VolumeCheck check_submitted_volume(const SubmittedVolume& volume, const std::vector<Vec2>& points,
                                   const SubmittedVolume& least, double size,
                                   const io::ExerciseParams& params);

/// One cell of the circle hierarchy as the lecture builds it (preorder).
struct CircleCell {
  std::vector<int> path;     ///< quadrants from the root: 0 SW, 1 SE, 2 NW, 3 NE
  Rect box;                  ///< the tight box of the cell's part of the body
  Circle circle;             ///< the least circle around that part
  std::vector<Vec2> points;  ///< the part's edge ends
  int edges = 0;
  bool leaf = false;
};
std::vector<CircleCell> circle_hierarchy(const Shape& body, int leaf_edges, int max_depth);

/// Variants: every shape turned (up to 30 degrees), scaled (0.85 to 1.15) and
/// moved (up to 1.5) with its corners on the half-unit grid, inside the
/// scene's bounds and clear of the others; kept when it keeps the original's
/// character (BVC1: the OBB beats the AABB where it did, the 8-DOP differs
/// from the AABB and the hull; CH1: a simple polygon whose hierarchy has the
/// original's depth within 1 and its node count within 40 %). The same
/// original, count and seed give the same variants. InputError when no
/// variant is found.
struct VolumeVariant {
  io::Exercise exercise;
  int attempts = 0;
};
std::vector<VolumeVariant> volume_variants(const io::Exercise& original, int count,
                                           std::uint32_t seed);

/// The task sheet's pages: the task (shapes on a grid) and the solution.
/// Texts in both languages: the theme picks one.
std::vector<render::VolumeCheckFigure> volume_sheet(const io::Exercise& exercise);

}  // namespace scenetree::grade
