// The registry of structures: names and kinds, the facts, building and
// reading through one entry; and a structure that the tests add themselves
// (strip.hpp), built, traced, checked against brute force and round-tripped
// through JSON like the built-in ones.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <scenetree/io/json_io.hpp>
#include <scenetree/structures/kdtree.hpp>
#include <scenetree/structures/registry.hpp>

#include "strip.hpp"
#include "support/random_scene.hpp"

namespace scenetree {
namespace {

using testing::strip_kind;

Scene two_boxes() {
  Scene scene;
  scene.bounds = Rect{{0, 0}, {16, 10}};
  scene.bounds_given = true;
  scene.objects = {{"A", Rect{{1, 1}, {3, 4}}}, {"B", Rect{{10, 5}, {14, 8}}}};
  scene.rays = {Ray{{0, 2}, {1, 0.4}}};
  return scene;
}

TEST(Registry, NamesAndKindsGoBothWays) {
  for (const StructureKind kind : structure_kinds())
    EXPECT_EQ(parse_structure(to_string(kind)), kind) << to_string(kind);
  EXPECT_EQ(parse_structure("kdtree"), StructureKind::kdtree);
  EXPECT_EQ(parse_structure("obbtree"), StructureKind::obbtree);
  EXPECT_FALSE(parse_structure("octree"));
  EXPECT_FALSE(parse_structure(""));
  EXPECT_TRUE(
      structure_names().starts_with("kdtree, quadtree, bvh, grid, bsp, circletree, obbtree"));
}

TEST(Registry, FactsSayWhatTheNamesWereAskedFor) {
  EXPECT_EQ(structure_facts(StructureKind::quadtree).child_names,
            (std::vector<std::string>{"SW", "SE", "NW", "NE"}));
  EXPECT_EQ(structure_facts(StructureKind::bsp).child_names,
            (std::vector<std::string>{"back", "front"}));
  for (const StructureKind kind : {StructureKind::kdtree, StructureKind::bsp})
    EXPECT_TRUE(structure_facts(kind).near_far);
  for (const StructureKind kind :
       {StructureKind::bvh, StructureKind::circletree, StructureKind::obbtree})
    EXPECT_TRUE(structure_facts(kind).bounding_volumes) << to_string(kind);
  EXPECT_TRUE(structure_facts(StructureKind::grid).cell_walk);
  EXPECT_FALSE(structure_facts(StructureKind::kdtree).cell_walk);
  EXPECT_EQ(structure_facts(StructureKind::circletree).volume_words, "circles");
}

TEST(Registry, BuildsAsTheStructureItself) {
  const Scene scene = two_boxes();
  const Structure built =
      build_structure(StructureKind::kdtree, scene, {.max_depth = 3, .max_objects = 1});
  EXPECT_EQ(built.kind(), StructureKind::kdtree);
  ASSERT_NE(built.get_if<KdTree>(), nullptr);
  EXPECT_EQ(built.get_if<Bvh>(), nullptr);
  const TreeModel own = KdTree::build(scene, {.max_depth = 3, .max_objects = 1}).to_model(scene);
  EXPECT_EQ(io::tree_to_json(built.to_model(scene), scene), io::tree_to_json(own, scene));
  // Every built-in structure builds, converts to the model and back, and traces.
  for (const StructureKind kind : structure_kinds()) {
    const Structure s = build_structure(kind, scene);
    const TreeModel model = s.to_model(scene);
    EXPECT_EQ(model.structure, kind);
    const Structure again = structure_from_model(model, scene);
    EXPECT_EQ(again.trace(scene, scene.rays[0], {}).result.object,
              s.traverse(scene, scene.rays[0]).hit.object)
        << to_string(kind);
  }
}

TEST(Registry, RefusesATakenNameAndAnEntryWithoutFunctions) {
  StructureEntry taken = structure_entry(StructureKind::kdtree);
  EXPECT_THROW(register_structure(taken), std::invalid_argument);
  StructureEntry empty;
  empty.facts.name = "nothing";
  EXPECT_THROW(register_structure(empty), std::invalid_argument);
  EXPECT_FALSE(parse_structure("nothing"));
}

// ---------------------------------------------------------------------------
// The strip: a structure that is not the library's.

TEST(StripStructure, IsRegisteredUnderItsName) {
  const StructureKind kind = strip_kind();
  EXPECT_EQ(parse_structure("strip"), kind);
  EXPECT_EQ(to_string(kind), "strip");
  EXPECT_GT(static_cast<int>(kind), static_cast<int>(StructureKind::obbtree));
  EXPECT_TRUE(structure_facts(kind).near_far);
}

TEST(StripStructure, CutsTheSceneIntoSlabs) {
  const Scene scene = two_boxes();
  const TreeModel model = build_structure(strip_kind(), scene, {.nx = 4}).to_model(scene);
  ASSERT_EQ(model.nodes.size(), 7u);  // 3 cuts, 4 slabs
  EXPECT_EQ(model.structure, strip_kind());
  EXPECT_EQ(model.root().split->at, 8);
  EXPECT_EQ(model.nodes[2].label, "A");
  EXPECT_EQ(model.nodes[3].label, kEmptyLeafLabel);
  EXPECT_EQ(model.nodes[6].label, "B");
  EXPECT_EQ(compute_stats(model, 2).leaves, 4);
}

TEST(StripStructure, TraversalFindsTheClosestHitAsBruteForce) {
  testing::SceneGenerator generator(15);
  for (int s = 0; s < 40; ++s) {
    const Scene scene = generator.scene(generator.integer(1, 12));
    const Structure strip = build_structure(strip_kind(), scene, {.nx = generator.integer(1, 9)});
    for (int r = 0; r < 30; ++r) {
      const Ray ray{{generator.coordinate(-2, 18, false), generator.coordinate(-2, 12, false)},
                    {generator.coordinate(-1, 1, false), generator.coordinate(-1, 1, false)}};
      if (ray.direction.x == 0 && ray.direction.y == 0) continue;
      double best = std::numeric_limits<double>::infinity();
      for (const SceneObject& o : scene.objects)
        if (auto t = intersect(ray, o.shape)) best = std::min(best, *t);
      const TraversalResult got = strip.traverse(scene, ray, {.mode = TraversalMode::exact});
      if (std::isinf(best)) {
        EXPECT_FALSE(got.hit.hit()) << "scene " << s << " ray " << r;
      } else {
        ASSERT_TRUE(got.hit.hit()) << "scene " << s << " ray " << r;
        EXPECT_EQ(got.hit.t, best) << "scene " << s << " ray " << r;
      }
    }
  }
}

TEST(StripStructure, TracesEveryStepWithCaptions) {
  const Scene scene = two_boxes();
  const Structure strip = build_structure(strip_kind(), scene, {.nx = 4});
  const Trace trace = strip.trace(scene, scene.rays[0], {.mode = TraversalMode::lecture});
  EXPECT_EQ(trace.structure, strip_kind());
  ASSERT_GE(trace.steps.size(), 3u);
  EXPECT_EQ(trace.steps.front().action, StepAction::start);
  EXPECT_EQ(trace.steps[1].action, StepAction::inner);
  EXPECT_EQ(trace.steps[1].kd_case, KdCase::both);
  EXPECT_EQ(trace.steps.back().action, StepAction::done);
  for (const TraceStep& step : trace.steps) {
    EXPECT_FALSE(step.caption.en.empty()) << step.index;
    EXPECT_FALSE(step.caption.cs.empty()) << step.index;
  }
  EXPECT_EQ(trace.result.object, 0);  // A
  EXPECT_EQ(trace.result.object, strip.traverse(scene, scene.rays[0]).hit.object);
}

TEST(StripStructure, RoundTripsThroughJson) {
  const Scene scene = two_boxes();
  const Structure strip = build_structure(strip_kind(), scene, {.nx = 5});
  const io::json tree = io::tree_to_json(strip.to_model(scene), scene);
  EXPECT_EQ(tree["structure"], "strip");
  std::vector<bool> given;
  const TreeModel read = io::tree_from_json(tree, scene, "strip.json", "", &given);
  EXPECT_EQ(read.structure, strip_kind());
  const Structure again = structure_from_model(read, scene, given);
  EXPECT_EQ(io::tree_to_json(again.to_model(scene), scene), tree);

  const Trace trace = strip.trace(scene, scene.rays[0], {});
  const io::json once = io::trace_to_json(trace);
  const Trace back = io::trace_from_json(once, "trace.json");
  EXPECT_EQ(back.structure, strip_kind());
  EXPECT_EQ(io::trace_to_json(back), once);
}

TEST(StripStructure, RefusesATreeThatCutsAcrossY) {
  const Scene scene = two_boxes();
  TreeModel model = build_structure(strip_kind(), scene, {.nx = 2}).to_model(scene);
  model.nodes[0].split = AxisSplit{1, 5};
  EXPECT_THROW(structure_from_model(model, scene), InputError);
}

}  // namespace
}  // namespace scenetree
