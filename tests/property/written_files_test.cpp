// Every kind of file that programs read, written and read back: its numbers
// are the doubles computed (the text reads back to the same value), and it
// keeps what it promises: a volume encloses its shape, an oriented box's
// area is the least, a tree read back gives the same hits as the tree built,
// a trace and an evaluation read back are the same documents.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <scenetree/core/volumes.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/scenegraph_io.hpp>
#include <scenetree/io/volumes_io.hpp>
#include <scenetree/structures/registry.hpp>

#include "support/random_scene.hpp"

namespace scenetree {
namespace {

// The document as a file holds it, read back.
io::json read_back(const io::json& written) {
  return io::parse_json(io::to_pretty_json(written), "written.json");
}

Vec2 point_of(const io::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>()};
}

// Rounding of the computation itself (not of the file): a few ulps of the size.
double slack(double size) {
  return 1e-12 * std::max(1.0, size);
}

// A random convex polygon: points on a circle at random angles, and the
// shapes of the random scenes (boxes, circles, segments, polygons).
std::vector<Shape> shapes(testing::SceneGenerator& gen) {
  std::vector<Shape> out;
  for (int i = 0; i < 30; ++i) {
    const int n = gen.integer(3, 9);
    std::vector<double> angles;
    for (int k = 0; k < n; ++k) angles.push_back(gen.coordinate(0, 6.283185307179586, false));
    std::sort(angles.begin(), angles.end());
    const Vec2 c{gen.coordinate(-50, 50, false), gen.coordinate(-50, 50, false)};
    const double r = gen.coordinate(0.1, 20, false);
    Polygon p;
    for (const double a : angles)
      p.points.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
    out.push_back(p);
  }
  for (int i = 0; i < 30; ++i) out.push_back(gen.shape(gen.chance(0.3)));
  return out;
}

std::vector<Vec2> corners(const Shape& shape) {
  if (const auto* p = std::get_if<Polygon>(&shape)) return p->points;
  if (const auto* s = std::get_if<Segment>(&shape)) return {s->a, s->b};
  if (const auto* r = std::get_if<Rect>(&shape))
    return {r->min, r->max, {r->min.x, r->max.y}, {r->max.x, r->min.y}};
  // A circle: points around it.
  const auto& c = std::get<Circle>(shape);
  std::vector<Vec2> out;
  for (int k = 0; k < 64; ++k)
    out.push_back({c.center.x + c.radius * std::cos(k * 0.0981747704246810387),
                   c.center.y + c.radius * std::sin(k * 0.0981747704246810387)});
  return out;
}

TEST(WrittenFiles, VolumesEncloseTheirShapeAndTheBoxIsTheLeast) {
  testing::SceneGenerator gen(20261221);
  Scene scene;
  int polygons = 0;
  for (const Shape& s : shapes(gen))
    scene.objects.push_back({"o" + std::to_string(scene.objects.size()), s});
  const std::vector<ObjectVolumes> computed = scene_volumes(scene, 8, {.rays = 0});
  const io::json file = read_back(io::volumes_to_json(computed));
  ASSERT_EQ(file["objects"].size(), computed.size());
  for (std::size_t i = 0; i < computed.size(); ++i) {
    const io::json& o = file["objects"][i];
    const Shape& shape = scene.objects[i].shape;
    const BoundingVolumes& v = computed[i].volumes;
    const std::string id = o["id"];
    polygons += std::holds_alternative<Polygon>(shape);
    // The circle: as computed, around every corner.
    const Vec2 c = point_of(o["circle"]["center"]);
    const double r = o["circle"]["radius"];
    EXPECT_EQ(c.x, v.circle.center.x) << id;
    EXPECT_EQ(c.y, v.circle.center.y) << id;
    EXPECT_EQ(r, v.circle.radius) << id;
    // The AABB: exactly the shape's bounds.
    const Rect b = bounds(shape);
    EXPECT_EQ(o["aabb"], io::json::array({b.min.x, b.min.y, b.max.x, b.max.y})) << id;
    // The OBB: as computed, around every corner, its area the least.
    const Vec2 center = point_of(o["obb"]["center"]);
    const Vec2 axes[2] = {point_of(o["obb"]["axes"][0]), point_of(o["obb"]["axes"][1])};
    const double half[2] = {o["obb"]["half"][0], o["obb"]["half"][1]};
    EXPECT_EQ(center.x, v.obb.center.x) << id;
    EXPECT_EQ(axes[0].x, v.obb.axes[0].x) << id;
    EXPECT_EQ(axes[1].y, v.obb.axes[1].y) << id;
    EXPECT_EQ(half[1], v.obb.half[1]) << id;
    EXPECT_EQ(o["area"]["obb"].get<double>(), min_area_box(shape).area()) << id;
    EXPECT_EQ(o["area"]["obb"].get<double>(), 4 * half[0] * half[1]) << id;
    // The k-DOP's slabs and the hull: as computed.
    for (std::size_t k = 0; k < v.kdop.min.size(); ++k) {
      EXPECT_EQ(o["kdop"]["min"][k].get<double>(), v.kdop.min[k]) << id;
      EXPECT_EQ(o["kdop"]["max"][k].get<double>(), v.kdop.max[k]) << id;
    }
    ASSERT_EQ(o["hull"].size(), v.hull.points.size()) << id;
    for (std::size_t k = 0; k < v.hull.points.size(); ++k) {
      EXPECT_EQ(point_of(o["hull"][k]).x, v.hull.points[k].x) << id;
      EXPECT_EQ(point_of(o["hull"][k]).y, v.hull.points[k].y) << id;
    }
    for (const Vec2 p : corners(shape)) {
      const double size = std::max({r, half[0], half[1], std::fabs(p.x), std::fabs(p.y)});
      EXPECT_LE(length(p - c), r + slack(size)) << id << ": a corner outside the circle";
      for (int a = 0; a < 2; ++a)
        EXPECT_LE(std::fabs(dot(p - center, axes[a])), half[a] + slack(size))
            << id << ": a corner outside the oriented box";
      for (std::size_t k = 0; k < v.kdop.min.size(); ++k) {
        const double d = dot(p, Kdop::normal(v.kdop.k, static_cast<int>(k)));
        EXPECT_GE(d, o["kdop"]["min"][k].get<double>() - slack(size)) << id;
        EXPECT_LE(d, o["kdop"]["max"][k].get<double>() + slack(size)) << id;
      }
    }
  }
  EXPECT_GE(polygons, 30);
}

TEST(WrittenFiles, TreesAndScenesReadBackGiveTheSameHits) {
  testing::SceneGenerator gen(8);
  int compared = 0;
  for (int scene_index = 0; scene_index < 12; ++scene_index) {
    Scene scene = gen.scene(gen.integer(2, 12));
    for (int k = 0; k < 4; ++k) scene.rays.push_back(gen.ray(scene, {}));
    // The scene itself: the same document read back, the same objects.
    const io::json scene_file = read_back(io::scene_to_json(scene));
    const Scene scene_back = io::scene_from_json(scene_file, "scene.json");
    EXPECT_EQ(io::scene_to_json(scene_back), io::scene_to_json(scene));
    for (const StructureKind kind : structure_kinds()) {
      const Structure built = build_structure(kind, scene);
      const TreeModel model = built.to_model(scene);
      const io::json tree_file = read_back(io::tree_to_json(model, scene));
      EXPECT_EQ(tree_file, io::tree_to_json(model, scene)) << to_string(kind);
      std::vector<bool> given;
      const TreeModel back = io::tree_from_json(tree_file, scene_back, "tree.json", "", &given);
      const Structure read = structure_from_model(back, scene_back, given);
      for (int k = 0; k < 24; ++k) {
        const Ray ray = gen.ray(scene, {});
        for (const TraversalMode mode : {TraversalMode::lecture, TraversalMode::exact}) {
          const TraversalResult a = built.traverse(scene, ray, {.mode = mode});
          const TraversalResult b = read.traverse(scene_back, ray, {.mode = mode});
          ASSERT_EQ(a.hit.object, b.hit.object) << to_string(kind) << " scene " << scene_index;
          if (a.hit.hit()) {
            EXPECT_EQ(a.hit.t, b.hit.t) << to_string(kind);
          }
          ++compared;
        }
      }
      // The trace of the first ray: the same document read back, its hit as cast.
      const Trace trace = built.trace(scene, scene.rays[0], {.mode = TraversalMode::exact});
      const io::json trace_file = read_back(io::trace_to_json(trace));
      EXPECT_EQ(trace_file, io::trace_to_json(trace)) << to_string(kind);
      EXPECT_EQ(io::trace_to_json(io::trace_from_json(trace_file, "trace.json")), trace_file)
          << to_string(kind);
    }
  }
  EXPECT_GT(compared, 1000);
}

TEST(WrittenFiles, EvaluationsReadBackToTheSameNumbers) {
  int graphs = 0;
  for (const char* name : {"lecture-furniture", "lecture-lights", "lecture-pointer", "lecture-wood",
                           "sg1", "sg2", "sg3", "sg4"}) {
    const std::string path =
        std::string(SCENETREE_SOURCE_DIR) + "/exercises/scenegraphs/" + name + ".json";
    const SceneGraph graph = io::scenegraph_from_json(io::read_json_file(path), path);
    EvaluationTrace trace;
    const Evaluation e = evaluate(graph, trace);
    const io::json written = io::evaluation_to_json(graph, e);
    EXPECT_EQ(read_back(written), written) << name;
    const io::json trace_written = io::evaluation_trace_to_json(graph, e, trace);
    EXPECT_EQ(read_back(trace_written), trace_written) << name;
    EXPECT_EQ(io::scenegraph_to_json(
                  io::scenegraph_from_json(read_back(io::scenegraph_to_json(graph)), name)),
              io::scenegraph_to_json(graph))
        << name;
    ++graphs;
  }
  EXPECT_EQ(graphs, 8);
}

TEST(WrittenFiles, NumbersReadBackToTheSameDouble) {
  // Thirds, tenths, tiny and huge values: the text of each reads back to it.
  testing::SceneGenerator gen(3);
  for (int i = 0; i < 2000; ++i) {
    const double v = (gen.coordinate(-1, 1, false) / 3) * std::pow(10.0, gen.integer(-12, 14));
    const io::json j =
        read_back(io::json::array({io::number_to_json(v), io::point_to_json({v, -v})}));
    ASSERT_EQ(j[0].get<double>(), v);
    ASSERT_EQ(j[1][1].get<double>(), -v);
  }
}

}  // namespace
}  // namespace scenetree
