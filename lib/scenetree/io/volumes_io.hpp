// The bounding-volume file, "scenetree/volumes@1": per object of a scene its
// five volumes, their areas and tightness, and the measures of the pre-tests,
// every number at full precision (it reads back to the same double).
#pragma once

#include <vector>

#include <scenetree/core/volumes.hpp>
#include <scenetree/io/json_io.hpp>

namespace scenetree::io {

inline constexpr const char* kVolumesFormat = "scenetree/volumes@1";

/// A value rounded to `decimals` places (and -0 as 0), for text that people
/// read. The files written here keep every number at full precision.
double round_for_output(double value, int decimals = 6);

json circle_to_json(const Circle& circle);
/// {"center": [x, y], "axes": [[ux, uy], [vx, vy]], "half": [hu, hv]}
json oriented_box_to_json(const OrientedBox& box);
/// {"k": K, "min": [...], "max": [...]}
json kdop_to_json(const Kdop& kdop);
/// [[x, y], ...] counter-clockwise
json hull_to_json(const ConvexHull& hull);

/// One object: "id", the five volumes, "area", "tightness" (null for a shape
/// without area) and "measures" (the false-"maybe" rate of each pre-test).
/// Coordinates are rounded outwards where that keeps a volume enclosing
/// (radius, half sizes, box and slab bounds: to 1e-6), areas and ratios to 4
/// decimals.
json object_volumes_to_json(const ObjectVolumes& object);
json volumes_to_json(const std::vector<ObjectVolumes>& objects);

}  // namespace scenetree::io
