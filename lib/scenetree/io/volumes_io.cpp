#include <scenetree/io/volumes_io.hpp>

#include <cmath>

namespace scenetree::io {
namespace {

constexpr int kCoordinateDecimals = 6;
constexpr int kRatioDecimals = 4;

// Rounding that only ever moves away from the volume's inside (down for a
// lower bound, up for an upper one), so that the written volume still holds
// the shape. Values beyond 1e9 keep every digit they have.
double round_down(double value) {
  if (!(std::fabs(value) < 1e9)) return value;
  const double scale = std::pow(10.0, kCoordinateDecimals);
  // A value on the grid but for rounding noise stays there, not a step out.
  const double nearest = std::round(value * scale) / scale;
  if (nearest <= value || nearest - value < 1e-9) return nearest + 0.0;
  return std::floor(value * scale) / scale + 0.0;
}
double round_up(double value) {
  if (!(std::fabs(value) < 1e9)) return value;
  const double scale = std::pow(10.0, kCoordinateDecimals);
  const double nearest = std::round(value * scale) / scale;
  if (nearest >= value || value - nearest < 1e-9) return nearest + 0.0;
  return std::ceil(value * scale) / scale + 0.0;
}

json coordinate(double value) {
  return number_to_json(round_for_output(value, kCoordinateDecimals));
}
json point(Vec2 p) {
  return json::array({coordinate(p.x), coordinate(p.y)});
}
json ratio(double value) {
  return number_to_json(round_for_output(value, kRatioDecimals));
}
json optional_ratio(const std::optional<double>& value) {
  return value ? ratio(*value) : json(nullptr);
}

}  // namespace

double round_for_output(double value, int decimals) {
  if (!std::isfinite(value) || !(std::fabs(value) < 1e9)) return value;
  const double scale = std::pow(10.0, decimals);
  return std::round(value * scale) / scale + 0.0;  // + 0.0 turns -0 into 0
}

json circle_to_json(const Circle& circle) {
  return {{"center", point(circle.center)}, {"radius", number_to_json(round_up(circle.radius))}};
}

json oriented_box_to_json(const OrientedBox& box) {
  return {{"center", point(box.center)},
          {"axes", json::array({point(box.axes[0]), point(box.axes[1])})},
          {"half", json::array({number_to_json(round_up(box.half[0])),
                                number_to_json(round_up(box.half[1]))})}};
}

json kdop_to_json(const Kdop& kdop) {
  json min = json::array();
  json max = json::array();
  for (const double v : kdop.min) min.push_back(number_to_json(round_down(v)));
  for (const double v : kdop.max) max.push_back(number_to_json(round_up(v)));
  return {{"k", kdop.k}, {"min", std::move(min)}, {"max", std::move(max)}};
}

json hull_to_json(const ConvexHull& hull) {
  json points = json::array();
  for (const Vec2 p : hull.points) points.push_back(point(p));
  return points;
}

json object_volumes_to_json(const ObjectVolumes& object) {
  const BoundingVolumes& v = object.volumes;
  const VolumeMeasures& m = object.measures;
  json j;
  j["id"] = object.id;
  j["circle"] = circle_to_json(v.circle);
  j["aabb"] = json::array(
      {number_to_json(round_down(v.aabb.min.x)), number_to_json(round_down(v.aabb.min.y)),
       number_to_json(round_up(v.aabb.max.x)), number_to_json(round_up(v.aabb.max.y))});
  j["obb"] = oriented_box_to_json(v.obb);
  j["kdop"] = kdop_to_json(v.kdop);
  j["hull"] = hull_to_json(v.hull);
  json areas;
  areas["shape"] = ratio(m.shape_area);
  json tightness;
  for (const VolumeKind kind : kVolumeKinds) {
    const auto i = static_cast<std::size_t>(kind);
    areas[volume_name(kind)] = ratio(m.area[i]);
    tightness[volume_name(kind)] = optional_ratio(m.tightness[i]);
  }
  j["area"] = std::move(areas);
  j["tightness"] = std::move(tightness);
  if (m.rays > 0) {
    json rate;
    for (const VolumeKind kind : kVolumeKinds)
      rate[volume_name(kind)] = optional_ratio(m.false_maybe[static_cast<std::size_t>(kind)]);
    j["measures"] = {{"rays", m.rays}, {"misses", m.misses}, {"false_maybe", std::move(rate)}};
  }
  return j;
}

json volumes_to_json(const std::vector<ObjectVolumes>& objects) {
  json j;
  j["format"] = kVolumesFormat;
  json list = json::array();
  for (const ObjectVolumes& object : objects) list.push_back(object_volumes_to_json(object));
  j["objects"] = std::move(list);
  return j;
}

}  // namespace scenetree::io
