// The circle hierarchy of a lecture-like body (docs/examples/circle-body.json:
// one polygon of 11 edges and a ray) told step by step, checked by hand, with
// a golden trace; the OBB tree of the same body; a ray starting inside the
// body; traces read back from their files.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <scenetree/io/json_io.hpp>
#include <scenetree/structures/volume_tree.hpp>
#include <scenetree/trace/trace.hpp>

#include "golden/golden.hpp"

namespace scenetree {
namespace {

using testing::check_golden;

Scene body_scene() {
  // Appended, not concatenated: GCC 12 at -O3 warns falsely (-Warray-bounds)
  // about operator+ of a short literal.
  std::string path = SCENETREE_SOURCE_DIR;
  path += "/docs/examples/circle-body.json";
  return io::scene_from_json(io::read_json_file(path), path);
}

TEST(CircleTree, BuildsTheLecturesSphereHierarchy) {
  const Scene scene = body_scene();
  const VolumeTree tree = VolumeTree::build(scene, VolumeTreeKind::circle);
  const auto& nodes = tree.nodes();
  // The root: the body's AABB and its enclosing circle, the body's 11 edges.
  const VolumeTree::Node& root = nodes[0];
  EXPECT_EQ(root.box, (Rect{{1, 1}, {10, 9}}));
  EXPECT_EQ(root.body, 0);
  EXPECT_EQ(root.edges, 11);
  for (const Vec2 p : std::get<Polygon>(scene.objects[0].shape).points)
    EXPECT_TRUE(volume_holds(root.circle, p));
  // Split at the box's centre (5.5, 5): every quadrant holds edges.
  ASSERT_EQ(root.children.size(), 4u);
  const Rect sw = nodes[static_cast<std::size_t>(root.children[0])].box;
  EXPECT_EQ(sw.min, (Vec2{1, 1}));
  EXPECT_LE(sw.max.x, 5.5);
  EXPECT_LE(sw.max.y, 5.0);
  // Each child's circle encloses its part (the clipped edges), which lies in
  // its quadrant; a node with fewer than 3 edges is a leaf.
  for (const VolumeTree::Node& n : nodes) {
    if (n.is_leaf())
      EXPECT_LT(n.edges, 3);
    else
      EXPECT_GE(n.edges, 3);
  }
  const VolumeTreeStats stats = volume_tree_stats(tree);
  EXPECT_EQ(stats.children[1] + stats.children[2] + stats.children[3] + stats.children[4],
            stats.inner);
  EXPECT_EQ(describe_children(stats).rfind("children per inner node: 1 x", 0), 0u);
}

TEST(CircleTree, TraceOfTheRay) {
  const Scene scene = body_scene();
  const VolumeTree tree = VolumeTree::build(scene, VolumeTreeKind::circle);
  const Trace trace = record_trace(tree, StructureKind::circletree, scene, scene.rays.at(0), {});
  // The ray from (11.5, 9.5) along (-1, -0.55) first meets the body on its
  // edge x = 7 (4 <= y <= 8): t = 4.5, y = 9.5 - 0.55 * 4.5 = 7.025.
  ASSERT_TRUE(trace.result.hit());
  EXPECT_NEAR(trace.result.t, 4.5, 1e-12);
  EXPECT_NEAR(trace.result.point.y, 7.025, 1e-12);
  // Step 1 opens the root and tests its four quadrants' circles: the ray
  // misses the SE one (3), enters NE first; NE ends up on top.
  const TraceStep& open = trace.steps.at(1);
  EXPECT_EQ(open.action, StepAction::inner);
  ASSERT_EQ(open.box_tests.size(), 4u);
  EXPECT_TRUE(open.box_tests[0].hit);
  EXPECT_FALSE(open.box_tests[1].hit);
  EXPECT_TRUE(open.box_tests[2].hit);
  EXPECT_TRUE(open.box_tests[3].hit);
  EXPECT_EQ(open.stack.back(), open.box_tests[3].node);
  EXPECT_NE(open.caption.en.find("the circle of node"), std::string::npos);
  EXPECT_NE(open.caption.cs.find("obálka uzlu"), std::string::npos);
  // One body test, then what is left on the stack begins beyond t = 4.5.
  int leaves = 0;
  int pruned = 0;
  for (const TraceStep& s : trace.steps) {
    leaves += s.action == StepAction::leaf;
    pruned += s.action == StepAction::prune;
    if (s.action == StepAction::prune) {
      EXPECT_GT(s.interval->t_enter, 4.5);
      EXPECT_NE(s.caption.en.find("Its circle begins at"), std::string::npos);
    }
  }
  EXPECT_EQ(leaves, 1);
  EXPECT_GE(pruned, 2);
  EXPECT_EQ(trace.stats.object_tests, 1);
  check_golden(trace, "circle-body-exact.trace.json");
}

TEST(CircleTree, ARayFromInsideTestsTheBodyAtItsRoot) {
  const Scene scene = body_scene();
  for (const VolumeTreeKind kind : {VolumeTreeKind::circle, VolumeTreeKind::obb}) {
    const VolumeTree tree = VolumeTree::build(scene, kind);
    const Trace trace = record_trace(tree, tree.structure(), scene, Ray{{5, 5}, {1, 0}}, {});
    ASSERT_GE(trace.steps.size(), 3u);
    const TraceStep& root = trace.steps[1];
    EXPECT_EQ(root.action, StepAction::inner);
    EXPECT_EQ(root.node, 0);
    ASSERT_EQ(root.tested.size(), 1u);
    EXPECT_TRUE(root.tested[0].hit);
    EXPECT_EQ(root.tested[0].t, 0);
    EXPECT_TRUE(root.box_tests.empty());
    EXPECT_NE(root.caption.en.find("starts inside"), std::string::npos);
    EXPECT_NE(root.caption.cs.find("začíná uvnitř"), std::string::npos);
    EXPECT_EQ(trace.result.object, 0);
    EXPECT_EQ(trace.result.t, 0);
  }
}

TEST(ObbTree, HalvesAtTheMedianAlongTheLongAxis) {
  const Scene scene = body_scene();
  const VolumeTree tree = VolumeTree::build(scene, VolumeTreeKind::obb);
  const auto& nodes = tree.nodes();
  ASSERT_EQ(nodes[0].children.size(), 2u);
  // 11 edges: 5 on the low side of the long axis, 6 on the high side.
  EXPECT_EQ(nodes[static_cast<std::size_t>(nodes[0].children[0])].edges, 5);
  EXPECT_EQ(nodes[static_cast<std::size_t>(nodes[0].children[1])].edges, 6);
  // The root is the minimum-area box of the body.
  EXPECT_NEAR(nodes[0].obb.area(), min_area_box(scene.objects[0].shape).area(), 1e-9);
  const Trace trace = record_trace(tree, StructureKind::obbtree, scene, scene.rays.at(0), {});
  EXPECT_NEAR(trace.result.t, 4.5, 1e-12);
  EXPECT_NE(trace.steps.at(1).caption.en.find("the oriented box of"), std::string::npos);
}

TEST(VolumeTreeTrace, ReadBackFromItsFile) {
  const Scene scene = body_scene();
  for (const VolumeTreeKind kind : {VolumeTreeKind::circle, VolumeTreeKind::obb}) {
    const VolumeTree tree = VolumeTree::build(scene, kind);
    for (const TraversalMode mode : {TraversalMode::exact, TraversalMode::lecture}) {
      const Trace trace =
          record_trace(tree, tree.structure(), scene, scene.rays.at(0), {mode, false});
      const io::json written = io::trace_to_json(trace);
      const Trace read = io::trace_from_json(written, "trace.json");
      EXPECT_EQ(io::trace_to_json(read), written);
      EXPECT_EQ(read.tree.nodes.size(), trace.tree.nodes.size());
    }
  }
}

}  // namespace
}  // namespace scenetree
