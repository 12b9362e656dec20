// The lecture's five bounding volumes of a shape or of a set of shapes: the
// enclosing circle, the AABB, the oriented box (OBB), the k-DOP and the convex
// hull; for each one point containment, the ray pre-test and the area, and the
// measures that show that no one of them is best (tightness, false "maybe").
//
// Curved shapes stay exact where the volume allows it: a circle is its own
// enclosing circle, and its AABB and k-DOP slabs are exact (center . n +- r).
// The hull and the OBB are polygons, so they see a circle as the regular
// kCircleSamples-gon drawn around it (its edges touch the circle), which still
// encloses it. A set of shapes holding circles gets its enclosing circle from
// those polygons too: within a factor 1 / cos(pi / kCircleSamples) of optimal.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <scenetree/core/geometry.hpp>
#include <scenetree/core/scene.hpp>

namespace scenetree {

/// Corners of the regular polygon drawn around a circle, for the hull and the OBB.
inline constexpr int kCircleSamples = 64;

/// The five volumes, in the order the lecture names them (and files list them).
enum class VolumeKind { circle, aabb, obb, kdop, hull };
inline constexpr std::array<VolumeKind, 5> kVolumeKinds = {
    VolumeKind::circle, VolumeKind::aabb, VolumeKind::obb, VolumeKind::kdop, VolumeKind::hull};
/// "circle", "aabb", "obb", "kdop", "hull" (the member names of volumes@1).
const char* volume_name(VolumeKind kind);

/// A rectangle in any orientation: center + s * axes[0] * half[0] + t * axes[1]
/// * half[1] for s, t in [-1, 1]. axes[0] is the long axis, axes[1] is
/// axes[0] turned counter-clockwise by 90 degrees.
struct OrientedBox {
  Vec2 center;
  std::array<Vec2, 2> axes = {Vec2{1, 0}, Vec2{0, 1}};
  std::array<double, 2> half = {0, 0};

  double area() const { return 4 * half[0] * half[1]; }
  /// Counter-clockwise, starting at -axes[0] - axes[1].
  std::array<Vec2, 4> corners() const;
};

/// The intersection of k/2 slabs min[i] <= p . normal(i) <= max[i], with
/// normal(i) at i * 360/k degrees (k = 4 is the AABB, 8 the box with cut corners).
struct Kdop {
  int k = 8;
  std::vector<double> min;
  std::vector<double> max;

  /// The unit normal of slab i; exact (0 and +-1) at multiples of 90 degrees.
  static Vec2 normal(int k, int i);
  /// The k-DOP as a convex polygon, counter-clockwise (at most k corners).
  std::vector<Vec2> polygon() const;
  double area() const;
};

/// A convex polygon, counter-clockwise, without repeated or collinear points.
/// One point for a point shape, two for a segment.
struct ConvexHull {
  std::vector<Vec2> points;

  double area() const;
};

/// All five volumes of one shape or set.
struct BoundingVolumes {
  Circle circle;
  Rect aabb;
  OrientedBox obb;
  Kdop kdop;
  ConvexHull hull;
};

// --- building ------------------------------------------------------------------

/// The points the polygonal volumes see: a polygon's or a segment's vertices,
/// a rectangle's corners, a circle's kCircleSamples-gon drawn around it.
std::vector<Vec2> outline_points(const Shape& shape);

/// The smallest circle holding every point: Welzl's algorithm (the iterative
/// form: a point outside the circle so far lies on the new one's boundary),
/// after a shuffle with a fixed seed, so expected linear time and the same
/// answer on every run. Radius 0 at the origin for no points.
Circle enclosing_circle(const std::vector<Vec2>& points);
/// A circle is its own enclosing circle; other shapes by their outline points.
Circle enclosing_circle(const Shape& shape);
Circle enclosing_circle(const std::vector<Shape>& shapes);
/// The smallest circle holding both (exact: used when merging hierarchy nodes).
Circle enclosing_circle(const Circle& a, const Circle& b);

/// The union of the shapes' bounds (a unit square at the origin for none).
Rect aabb(const std::vector<Shape>& shapes);

/// Andrew's monotone chain: the hull counter-clockwise from the leftmost (lowest)
/// point, collinear points dropped.
ConvexHull convex_hull(std::vector<Vec2> points);
ConvexHull convex_hull(const Shape& shape);
ConvexHull convex_hull(const std::vector<Shape>& shapes);

/// The box of least area holding the hull: rotating calipers (one side of the
/// best box lies along a hull edge, so every edge is tried, with the three
/// other extreme points carried along as the edges turn): O(n) after the hull.
OrientedBox min_area_box(const ConvexHull& hull);
OrientedBox min_area_box(const Shape& shape);
OrientedBox min_area_box(const std::vector<Shape>& shapes);

/// The k-DOP for an even k >= 4 (throws std::invalid_argument otherwise).
Kdop kdop(const Shape& shape, int k = 8);
Kdop kdop(const std::vector<Shape>& shapes, int k = 8);

// Merging two volumes of one kind into one that holds both (a hierarchy's
// parent from its children; Rect::united does it for the AABB). The circle's
// merge is exact and the hull's is the hull of both; the k-DOPs must share k
// (throws std::invalid_argument otherwise); the box is the least box around
// both boxes' corners, which holds them, though a box around the children's
// shapes could be smaller.
Kdop united(const Kdop& a, const Kdop& b);
ConvexHull united(const ConvexHull& a, const ConvexHull& b);
OrientedBox united(const OrientedBox& a, const OrientedBox& b);

BoundingVolumes bounding_volumes(const Shape& shape, int k = 8);
BoundingVolumes bounding_volumes(const std::vector<Shape>& shapes, int k = 8);

// --- queries ---------------------------------------------------------------------
// The boundary counts as inside, and every test allows a rounding margin of
// 1e-12 relative to the volume's size and position: a pre-test may err towards
// "maybe", never towards "miss".

bool volume_contains(const Circle& volume, Vec2 p);
bool volume_contains(const Rect& volume, Vec2 p);
bool volume_contains(const OrientedBox& volume, Vec2 p);
bool volume_contains(const Kdop& volume, Vec2 p);
bool volume_contains(const ConvexHull& volume, Vec2 p);

/// The lecture's pre-test: nullopt for "miss" (the shape inside cannot be
/// hit), else "maybe" with the t >= 0 where the ray enters the volume (0 when
/// the origin lies inside). Robust for axis-parallel rays (also -0.0) and for
/// rays through corners and along edges.
std::optional<double> pretest(const Ray& ray, const Circle& volume);
std::optional<double> pretest(const Ray& ray, const Rect& volume);
std::optional<double> pretest(const Ray& ray, const OrientedBox& volume);
std::optional<double> pretest(const Ray& ray, const Kdop& volume);
std::optional<double> pretest(const Ray& ray, const ConvexHull& volume);

double volume_area(const Circle& volume);
double volume_area(const Rect& volume);
double volume_area(const OrientedBox& volume);
double volume_area(const Kdop& volume);
double volume_area(const ConvexHull& volume);

/// The same three, picking the volume of `volumes` by kind.
bool volume_contains(const BoundingVolumes& volumes, VolumeKind kind, Vec2 p);
std::optional<double> pretest(const Ray& ray, const BoundingVolumes& volumes, VolumeKind kind);
double volume_area(const BoundingVolumes& volumes, VolumeKind kind);

// --- measures --------------------------------------------------------------------

struct MeasureOptions {
  int rays = 1000;         ///< random rays for the false-"maybe" rate; 0 skips it
  std::uint64_t seed = 1;  ///< the same rays on every run and every platform
  /// A cap on the rays' work: each ray tests every edge of the shape and of
  /// the hull, so a huge polygon gets fewer rays (at least kMinMeasureRays),
  /// such that rays * (edges + hull corners) stays within this budget.
  std::int64_t work_budget = 100'000'000;
};

/// The fewest rays a capped measure still casts.
inline constexpr int kMinMeasureRays = 100;

/// How well each volume fits, indexed by VolumeKind.
struct VolumeMeasures {
  double shape_area = 0;
  std::array<double, 5> area{};
  /// Volume area / shape area; nullopt for a shape without area.
  std::array<std::optional<double>, 5> tightness{};
  /// The rays: origin uniform on the circle of radius 2R around the enclosing
  /// circle (centre c, radius R), aimed at a point uniform in the disc of
  /// radius 2R around c. `misses` of them miss the shape.
  int rays = 0;
  int misses = 0;
  /// The rays asked for; more than `rays` when the work budget capped them.
  int rays_requested = 0;
  /// Of the rays that miss the shape, the part the volume's pre-test still
  /// calls "maybe" (wasted exact tests); nullopt when no ray missed.
  std::array<std::optional<double>, 5> false_maybe{};
};

VolumeMeasures measure_volumes(const Shape& shape, const BoundingVolumes& volumes,
                               const MeasureOptions& options = {});

/// One object of a scene with its volumes and their measures.
struct ObjectVolumes {
  std::string id;
  Shape shape;
  BoundingVolumes volumes;
  VolumeMeasures measures;
};

/// Every object of the scene, in order (k: the k-DOP's k).
std::vector<ObjectVolumes> scene_volumes(const Scene& scene, int k = 8,
                                         const MeasureOptions& options = {});
ObjectVolumes object_volumes(const SceneObject& object, int k = 8,
                             const MeasureOptions& options = {});

}  // namespace scenetree
