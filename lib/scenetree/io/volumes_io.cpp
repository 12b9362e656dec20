#include <scenetree/io/volumes_io.hpp>

#include <cmath>

namespace scenetree::io {
namespace {

// Every number at full precision (the shortest text that reads back to the
// same double): a volume read back holds its shape exactly as computed, and
// an area is the optimum itself, not its first six digits.
json coordinate(double value) {
  return number_to_json(value + 0.0);  // + 0.0 turns -0 into 0
}
json point(Vec2 p) {
  return json::array({coordinate(p.x), coordinate(p.y)});
}
json optional_number(const std::optional<double>& value) {
  return value ? coordinate(*value) : json(nullptr);
}

}  // namespace

double round_for_output(double value, int decimals) {
  if (!std::isfinite(value) || !(std::fabs(value) < 1e9)) return value;
  const double scale = std::pow(10.0, decimals);
  return std::round(value * scale) / scale + 0.0;  // + 0.0 turns -0 into 0
}

json circle_to_json(const Circle& circle) {
  return {{"center", point(circle.center)}, {"radius", coordinate(circle.radius)}};
}

json oriented_box_to_json(const OrientedBox& box) {
  return {{"center", point(box.center)},
          {"axes", json::array({point(box.axes[0]), point(box.axes[1])})},
          {"half", json::array({coordinate(box.half[0]), coordinate(box.half[1])})}};
}

json kdop_to_json(const Kdop& kdop) {
  json min = json::array();
  json max = json::array();
  for (const double v : kdop.min) min.push_back(coordinate(v));
  for (const double v : kdop.max) max.push_back(coordinate(v));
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
  j["aabb"] = rect_to_json(v.aabb);
  j["obb"] = oriented_box_to_json(v.obb);
  j["kdop"] = kdop_to_json(v.kdop);
  j["hull"] = hull_to_json(v.hull);
  json areas;
  areas["shape"] = coordinate(m.shape_area);
  json tightness;
  for (const VolumeKind kind : kVolumeKinds) {
    const auto i = static_cast<std::size_t>(kind);
    areas[volume_name(kind)] = coordinate(m.area[i]);
    tightness[volume_name(kind)] = optional_number(m.tightness[i]);
  }
  j["area"] = std::move(areas);
  j["tightness"] = std::move(tightness);
  if (m.rays > 0) {
    json rate;
    for (const VolumeKind kind : kVolumeKinds)
      rate[volume_name(kind)] = optional_number(m.false_maybe[static_cast<std::size_t>(kind)]);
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
