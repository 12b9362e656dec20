// Variants of an exercise: reproducible from the seed, solvable (the
// reference scores full marks), of the original's character (the same
// bodies and ray kind; the cases 6.1-6.3 contained, a hit kept, steps and
// leaves within their bands); exercise files written back read the same.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/core/point_query.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/variants.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/io/json_io.hpp>

#include "../support/grading.hpp"

namespace scenetree::grade {
namespace {

using namespace scenetree::testing;

io::Exercise original(const std::string& id) {
  return io::read_exercise(kExercises + id + ".json");
}

std::string dump(const io::Exercise& ex) {
  return io::exercise_to_json(ex).dump();
}

const char* kAllExercises[] = {"SD1", "SD2", "KD1",  "KD2", "QT1", "BV1",
                               "BV2", "BT1", "BSP1", "BP1", "QP1"};

TEST(ExerciseWriter, EveryShippedExerciseReadsBackTheSame) {
  for (const char* id : kAllExercises) {
    SCOPED_TRACE(id);
    const io::Exercise ex = original(id);
    const io::json written = io::exercise_to_json(ex);
    const io::Exercise back = io::exercise_from_json(written, "back.json", ".");
    EXPECT_EQ(io::exercise_to_json(back), written);
    EXPECT_EQ(back.id, ex.id);
    EXPECT_EQ(back.kind, ex.kind);
    EXPECT_EQ(back.title.cs, ex.title.cs);
    EXPECT_EQ(back.task.en, ex.task.en);
    ASSERT_EQ(back.scene.objects.size(), ex.scene.objects.size());
    for (std::size_t i = 0; i < ex.scene.objects.size(); ++i) {
      EXPECT_EQ(back.scene.objects[i].id, ex.scene.objects[i].id);
      EXPECT_EQ(back.scene.objects[i].shape.index(), ex.scene.objects[i].shape.index());
      EXPECT_EQ(bounds(back.scene.objects[i].shape), bounds(ex.scene.objects[i].shape));
    }
    EXPECT_EQ(back.scene.bounds, ex.scene.bounds);
    EXPECT_EQ(back.ray, ex.ray);
    EXPECT_EQ(back.tree.has_value(), ex.tree.has_value());
    if (ex.tree) {
      EXPECT_EQ(back.tree->nodes.size(), ex.tree->nodes.size());
    }
    EXPECT_EQ(back.params.max_depth, ex.params.max_depth);
    EXPECT_EQ(back.params.max_objects, ex.params.max_objects);
    EXPECT_EQ(back.params.mode, ex.params.mode);
    EXPECT_EQ(back.params.method, ex.params.method);
    EXPECT_EQ(back.points, ex.points);
    EXPECT_EQ(back.parts, ex.parts);
  }
}

TEST(ExerciseWriter, RandomParametersReadBackTheSame) {
  std::mt19937 engine(11);
  const char* splits[] = {"midpoint", "median", "sah"};
  const char* methods[] = {"bottom-up", "median", "sah"};
  const char* after[] = {"stop", "continue", "resync"};
  for (int round = 0; round < 200; ++round) {
    io::Exercise ex = original("KD2");
    ex.params.max_depth = static_cast<int>(engine() % 65);
    ex.params.max_objects = static_cast<int>(engine() % 10);
    ex.params.split = splits[engine() % 3];
    ex.params.method = methods[engine() % 3];
    ex.params.after_mistake = after[engine() % 3];
    ex.params.mailbox = engine() % 2 == 0;
    ex.params.mode = engine() % 2 == 0 ? TraversalMode::exact : TraversalMode::lecture;
    ex.params.nx = static_cast<int>(engine() % 5);
    ex.params.ny = ex.params.nx == 0 ? 0 : 1 + static_cast<int>(engine() % 4);
    ex.points = static_cast<double>(engine() % 1000) / 8;
    const io::Exercise back = io::exercise_from_json(io::exercise_to_json(ex), "r.json", ".");
    EXPECT_EQ(back.params.max_depth, ex.params.max_depth);
    EXPECT_EQ(back.params.max_objects, ex.params.max_objects);
    EXPECT_EQ(back.params.split, ex.params.split);
    EXPECT_EQ(back.params.method, ex.params.method);
    EXPECT_EQ(back.params.after_mistake, ex.params.after_mistake);
    EXPECT_EQ(back.params.mailbox, ex.params.mailbox);
    EXPECT_EQ(back.params.mode, ex.params.mode);
    EXPECT_EQ(back.params.nx, ex.params.nx);
    EXPECT_EQ(back.params.ny, ex.params.ny);
    EXPECT_EQ(back.points, ex.points);
  }
}

// The cases of step 6 a trace needs, counted here rather than by the module.
std::set<KdCase> cases_of(const Trace& trace) {
  std::set<KdCase> out;
  for (const TraceStep& s : trace.steps)
    if (s.kd_case) out.insert(*s.kd_case);
  return out;
}

class Gradable : public ::testing::TestWithParam<const char*> {};

TEST_P(Gradable, VariantsKeepTheCharacterAndScoreFullMarks) {
  const io::Exercise ex = original(GetParam());
  const GradingExercise reference = prepare(ex);
  const std::vector<Variant> variants = make_variants(ex, 6, 2024);
  ASSERT_EQ(variants.size(), 6u);
  std::set<std::string> scenes;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const Variant& v = variants[i];
    SCOPED_TRACE(v.exercise.id);
    EXPECT_EQ(v.exercise.id, variant_id(ex.id, static_cast<int>(i) + 1));
    EXPECT_NE(v.exercise.title.en.find("variant " + std::to_string(i + 1)), std::string::npos);
    EXPECT_NE(v.exercise.title.cs.find("varianta " + std::to_string(i + 1)), std::string::npos);
    EXPECT_EQ(v.exercise.kind, ex.kind);
    // The same bodies: ids, kinds of shape, sizes within a quarter or so.
    ASSERT_EQ(v.exercise.scene.objects.size(), ex.scene.objects.size());
    EXPECT_EQ(v.exercise.scene.bounds, ex.scene.bounds);
    for (std::size_t k = 0; k < ex.scene.objects.size(); ++k) {
      const SceneObject& a = ex.scene.objects[k];
      const SceneObject& b = v.exercise.scene.objects[k];
      EXPECT_EQ(a.id, b.id);
      EXPECT_EQ(a.shape.index(), b.shape.index());
      const Rect ra = bounds(a.shape), rb = bounds(b.shape);
      const double size_a = std::hypot(ra.width(), ra.height());
      const double size_b = std::hypot(rb.width(), rb.height());
      EXPECT_GT(size_b, size_a * 0.5);
      EXPECT_LT(size_b, size_a * 1.6);
      EXPECT_TRUE(ex.scene.bounds.contains(rb.min) && ex.scene.bounds.contains(rb.max));
    }
    // A ray of the same kind.
    if (!ex.scene.rays.empty()) {
      ASSERT_EQ(v.exercise.scene.rays.size(), 1u);
      const Ray& ro = ex.scene.rays[static_cast<std::size_t>(ex.ray)];
      const Ray& rv = v.exercise.scene.rays[0];
      EXPECT_EQ(ex.scene.bounds.contains(ro.origin), ex.scene.bounds.contains(rv.origin));
      // Never on the border.
      const Rect& b = ex.scene.bounds;
      EXPECT_NE(rv.origin.x, b.min.x);
      EXPECT_NE(rv.origin.x, b.max.x);
      EXPECT_NE(rv.origin.y, b.min.y);
      EXPECT_NE(rv.origin.y, b.max.y);
      EXPECT_EQ(std::signbit(ro.direction.x), std::signbit(rv.direction.x));
      EXPECT_EQ(std::signbit(ro.direction.y), std::signbit(rv.direction.y));
      EXPECT_EQ(std::abs(ro.direction.x) >= std::abs(ro.direction.y),
                std::abs(rv.direction.x) >= std::abs(rv.direction.y));
    }
    scenes.insert(io::scene_to_json(v.exercise.scene).dump());
    // Parts' character, measured here.
    ASSERT_EQ(v.graded.parts.size(), reference.parts.size());
    for (std::size_t p = 0; p < reference.parts.size(); ++p) {
      const Reference& want = reference.parts[p].reference;
      const Reference& got = v.graded.parts[p].reference;
      if (want.trace) {
        ASSERT_TRUE(got.trace);
        const std::set<KdCase> need = cases_of(*want.trace), have = cases_of(*got.trace);
        for (KdCase c : need) EXPECT_TRUE(have.count(c)) << to_string(c);
        if (want.trace->result.hit()) {
          EXPECT_TRUE(got.trace->result.hit());
        }
        const double steps = static_cast<double>(want.trace->steps.size());
        EXPECT_GE(got.trace->steps.size(), std::floor(steps * 0.6));
        EXPECT_LE(got.trace->steps.size(), std::ceil(steps * 1.4));
        // Exact mode finds the true closest hit: brute force agrees.
        if (got.trace->options.mode == TraversalMode::exact) {
          const BruteForceHit truth =
              brute_force_closest_hit(v.exercise.scene, v.exercise.scene.rays[0]);
          EXPECT_EQ(got.trace->result.object, truth.object);
        }
      }
      if (want.tree) {
        ASSERT_TRUE(got.tree);
        const int n = static_cast<int>(ex.scene.objects.size());
        const TreeStats a = compute_stats(*want.tree, n), b = compute_stats(*got.tree, n);
        EXPECT_GE(b.leaves, std::floor(a.leaves * 0.6));
        EXPECT_LE(b.leaves, std::ceil(a.leaves * 1.4));
        EXPECT_LE(std::abs(a.depth - b.depth), 1);
      }
    }
    // Solvable: the written file prepares again and its reference scores full.
    const io::Exercise back =
        io::exercise_from_json(io::exercise_to_json(v.exercise), "v.json", ".");
    const GradingExercise again = prepare(back);
    const GradeResult r = grade_submission(again, solve(again));
    EXPECT_EQ(r.score, r.max_score);
    EXPECT_GT(r.max_score, 0);
    EXPECT_FALSE(r.first_mistake);
  }
  EXPECT_EQ(scenes.size(), variants.size()) << "every student gets another scene";
}

INSTANTIATE_TEST_SUITE_P(Shipped, Gradable,
                         ::testing::Values("SD1", "SD2", "KD1", "KD2", "QT1", "BV1", "BV2", "BT1",
                                           "BSP1", "BP1", "QP1"));

TEST(Variants, APointQueryGetsAPointOfTheSameKindClearOfEveryEdge) {
  for (const char* id : {"BP1", "QP1"}) {
    SCOPED_TRACE(id);
    const io::Exercise ex = original(id);
    const GradingExercise reference = prepare(ex);
    const bool inside =
        !locate_point(*reference.parts[0].reference.tree, ex.scene, *ex.point).objects.empty();
    for (const Variant& v : make_variants(ex, 8, 77)) {
      ASSERT_TRUE(v.exercise.point);
      const Vec2 p = *v.exercise.point;
      EXPECT_TRUE(v.exercise.scene.bounds.contains(p));
      const TreeModel& tree = *v.graded.parts[0].reference.tree;
      const TreePointQuery q = locate_point(tree, v.exercise.scene, p);
      EXPECT_EQ(!q.objects.empty(), inside);
      // Never on an edge of a cell (box): inside or outside is clear.
      for (const TreeNode& n : tree.nodes) {
        const Rect& c = n.cell;
        if (p.y >= c.min.y && p.y <= c.max.y) {
          EXPECT_GT(std::fabs(p.x - c.min.x), 0.01);
          EXPECT_GT(std::fabs(p.x - c.max.x), 0.01);
        }
        if (p.x >= c.min.x && p.x <= c.max.x) {
          EXPECT_GT(std::fabs(p.y - c.min.y), 0.01);
          EXPECT_GT(std::fabs(p.y - c.max.y), 0.01);
        }
      }
    }
  }
}

TEST(Variants, TheSameSeedGivesTheSameVariantsWhateverTheCount) {
  const io::Exercise ex = original("KD2");
  const std::vector<Variant> a = make_variants(ex, 4, 99);
  const std::vector<Variant> b = make_variants(ex, 4, 99);
  const std::vector<Variant> c = make_variants(ex, 2, 99);
  const std::vector<Variant> d = make_variants(ex, 4, 100);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(dump(a[i].exercise), dump(b[i].exercise));
    if (i < c.size()) {
      EXPECT_EQ(dump(a[i].exercise), dump(c[i].exercise));
    }
    EXPECT_NE(io::scene_to_json(a[i].exercise.scene), io::scene_to_json(d[i].exercise.scene));
  }
}

TEST(Variants, CharacterChecksEachRule) {
  PartCharacter o;
  o.kind = "kdtree-traversal";
  o.cases = {KdCase::near, KdCase::both};
  o.hit = true;
  o.steps = 10;
  PartCharacter v = o;
  v.cases.insert(KdCase::far);
  EXPECT_TRUE(keeps_character({o}, {v}));  // more cases is fine
  v.cases = {KdCase::near};
  EXPECT_FALSE(keeps_character({o}, {v}));
  v = o;
  v.hit = false;
  EXPECT_FALSE(keeps_character({o}, {v}));
  v = o;
  v.steps = 14;
  EXPECT_TRUE(keeps_character({o}, {v}));
  v.steps = 15;
  EXPECT_FALSE(keeps_character({o}, {v}));
  v.steps = 6;
  EXPECT_TRUE(keeps_character({o}, {v}));
  v.steps = 5;
  EXPECT_FALSE(keeps_character({o}, {v}));
  PartCharacter miss = o;
  miss.hit = false;
  v = o;
  EXPECT_TRUE(keeps_character({miss}, {v}));  // a miss may become a hit
  PartCharacter build;
  build.kind = "quadtree-build";
  build.leaves = 10;
  build.depth = 3;
  PartCharacter b = build;
  b.depth = 5;
  EXPECT_FALSE(keeps_character({build}, {b}));
  b.depth = 4;
  b.leaves = 5;
  EXPECT_FALSE(keeps_character({build}, {b}));
  EXPECT_FALSE(keeps_character({build}, {}));
}

TEST(Variants, BadCountUngradableKindAndNoRoomAreInputErrors) {
  const io::Exercise ex = original("KD1");
  EXPECT_THROW(make_variants(ex, 0, 1), InputError);
  EXPECT_THROW(make_variants(ex, 100, 1), InputError);
  io::Exercise grid = ex;
  grid.kind = "grid-traversal";
  grid.tree.reset();
  EXPECT_THROW(make_variants(grid, 1, 1), InputError);
  // Two bodies that each fill most of the scene can never be placed apart.
  io::Exercise full = original("KD2");
  full.scene.objects = {{"A", Rect{{0.2, 0.2}, {15.8, 9.8}}}, {"B", Rect{{0.5, 0.5}, {15, 9}}}};
  full.scene.rays = {Ray{{-1, 5}, {1, 0.1}}};
  try {
    make_variants(full, 1, 1);
    ADD_FAILURE() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("keeps its character"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace scenetree::grade
