// Grading of the bounding-volume exercises (BVC1, CH1): the reference scores
// full marks (also through its JSON and its text); on many random shapes a
// shrunk volume no longer encloses and the point named is really outside by
// the amount said (checked by brute force), an inflated one loses points by
// the documented rule, another way to write the same optimum (an OBB from
// another corner or clockwise, a hull starting elsewhere) keeps full marks;
// malformed volumes are named; the circle hierarchy equals the structures
// layer's circletree; a changed hierarchy is caught at its first wrong node;
// hostile notation is an InputError with its line and column.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/submission.hpp>
#include <scenetree/grade/variants.hpp>
#include <scenetree/grade/volumes_grade.hpp>
#include <scenetree/grade/volumes_submission.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/structures/volume_tree.hpp>

#include "../support/grading.hpp"

namespace scenetree::grade {
namespace {

using namespace scenetree::testing;

double uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

// A random star-shaped polygon (simple; convex or not) around `c`.
Polygon random_polygon(std::mt19937& rng, Vec2 c, double size) {
  const int n = 3 + static_cast<int>(rng() % 8);
  std::vector<double> angles;
  for (int i = 0; i < n; ++i) angles.push_back(uniform(rng, 0, 2 * std::numbers::pi));
  std::sort(angles.begin(), angles.end());
  Polygon p;
  for (int i = 0; i < n; ++i) {
    if (i > 0 &&
        angles[static_cast<std::size_t>(i)] - angles[static_cast<std::size_t>(i) - 1] < 1e-3)
      continue;
    const double r = size * uniform(rng, 0.3, 1.0);
    p.points.push_back(c + Vec2{std::cos(angles[static_cast<std::size_t>(i)]),
                                std::sin(angles[static_cast<std::size_t>(i)])} *
                               r);
  }
  if (p.points.size() < 3) return random_polygon(rng, c, size);
  return p;
}

// A BVC1-like exercise over the given shapes.
GradingExercise volumes_exercise(const std::vector<Shape>& shapes) {
  io::Exercise ex;
  ex.id = "T";
  ex.kind = "volumes";
  ex.points = 10;
  ex.scene.bounds = {{-100, -100}, {100, 100}};
  for (std::size_t i = 0; i < shapes.size(); ++i)
    ex.scene.objects.push_back({std::string(1, static_cast<char>('A' + i)), shapes[i]});
  return prepare(ex);
}

const TestResult& test_named(const GradeResult& r, const std::string& name) {
  for (const TestResult& t : r.tests)
    if (t.name == name) return t;
  throw std::runtime_error("no test " + name);
}

SubmittedVolume& volume_of(Submission& sub, const std::string& object, VolumeKind kind) {
  for (SubmittedObjectVolumes& o : sub.volumes)
    if (o.object == object)
      for (SubmittedVolume& v : o.volumes)
        if (v.kind == kind) return v;
  throw std::runtime_error("no volume");
}

// Brute force: is p inside the convex polygon (either orientation) or circle,
// and how far outside (the largest distance beyond an edge's line).
double brute_outside(const SubmittedVolume& v, Vec2 p) {
  if (v.kind == VolumeKind::circle) return length(p - v.circle.center) - v.circle.radius;
  std::vector<Vec2> poly = v.points;
  if (v.kind == VolumeKind::aabb)
    poly = {
        v.points[0], {v.points[1].x, v.points[0].y}, v.points[1], {v.points[0].x, v.points[1].y}};
  double area = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) area += cross(poly[i], poly[(i + 1) % poly.size()]);
  const double sign = area >= 0 ? 1 : -1;
  double worst = -1e300;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i];
    const Vec2 b = poly[(i + 1) % poly.size()];
    worst = std::max(worst, -sign * cross(b - a, p - a) / length(b - a));
  }
  return worst;
}

double brute_area(const SubmittedVolume& v) {
  if (v.kind == VolumeKind::circle) return std::numbers::pi * v.circle.radius * v.circle.radius;
  if (v.kind == VolumeKind::aabb)
    return (v.points[1].x - v.points[0].x) * (v.points[1].y - v.points[0].y);
  double a = 0;
  for (std::size_t i = 0; i < v.points.size(); ++i)
    a += cross(v.points[i], v.points[(i + 1) % v.points.size()]);
  return std::fabs(a) / 2;
}

double brute_perimeter(const SubmittedVolume& v) {
  if (v.kind == VolumeKind::circle) return 2 * std::numbers::pi * v.circle.radius;
  if (v.kind == VolumeKind::aabb)
    return 2 * (v.points[1].x - v.points[0].x + v.points[1].y - v.points[0].y);
  double p = 0;
  for (std::size_t i = 0; i < v.points.size(); ++i)
    p += length(v.points[(i + 1) % v.points.size()] - v.points[i]);
  return p;
}

// The volume scaled by `f` about `c`.
SubmittedVolume scaled(SubmittedVolume v, Vec2 c, double f) {
  v.circle.center = c + (v.circle.center - c) * f;
  v.circle.radius *= f;
  for (Vec2& p : v.points) p = c + (p - c) * f;
  return v;
}

Vec2 centre_of(const SubmittedVolume& v) {
  if (v.kind == VolumeKind::circle) return v.circle.center;
  Vec2 s{0, 0};
  for (const Vec2 p : v.points) s = s + p;
  return s * (1.0 / static_cast<double>(v.points.size()));
}

// ---------------------------------------------------------------------------

TEST(VolumesGrade, ReferencesScoreFullThroughJsonAndText) {
  for (const std::string id : {"BVC1", "CH1"}) {
    SCOPED_TRACE(id);
    const GradingExercise gx = load(id);
    const Submission ref = solve(gx);
    const GradeResult direct = grade_submission(gx, ref);
    EXPECT_EQ(direct.score, 10);
    EXPECT_EQ(direct.max_score, 10);
    EXPECT_FALSE(direct.first_mistake.has_value());
    EXPECT_TRUE(direct.figures.empty());
    const Submission from_json =
        parse_submission(submission_to_json(ref).dump(2), "reference.json");
    EXPECT_EQ(grade_submission(gx, from_json).score, 10);
    const Submission from_text = parse_submission(submission_to_text(ref), "reference.txt");
    EXPECT_EQ(grade_submission(gx, from_text).score, 10);
    // The text round trip keeps every number (shortest round-trip form).
    EXPECT_EQ(submission_to_text(from_text), submission_to_text(ref));
  }
}

TEST(VolumesGrade, BvcShapesHaveDistinctVolumes) {
  // The exercise is worth doing: the OBB beats the AABB, and the 8-DOP
  // differs from both the AABB and the hull on every shape.
  const GradingExercise gx = load("BVC1");
  for (const SceneObject& o : gx.exercise.scene.objects) {
    const BoundingVolumes v = bounding_volumes(o.shape, 8);
    EXPECT_LT(v.obb.area(), 0.9 * v.aabb.area()) << o.id;
    EXPECT_LT(v.kdop.area(), 0.9 * v.aabb.area()) << o.id;
    EXPECT_GT(v.kdop.area(), 1.05 * v.hull.area()) << o.id;
  }
}

TEST(VolumesGrade, RandomShapesShrunkInflatedAndRewritten) {
  std::mt19937 rng(20261215);
  const io::ExerciseParams params;  // the defaults: 2 %, 5 %, 30 %
  int shrunk_cases = 0;
  int partial_cases = 0;
  for (int round = 0; round < 150; ++round) {
    SCOPED_TRACE(round);
    std::vector<Shape> shapes;
    const double size = uniform(rng, 1, 20);
    if (round % 10 == 9)
      shapes.push_back(Rect{{0, 0}, {size, size * uniform(rng, 0.2, 1)}});
    else if (round % 10 == 8)
      shapes.push_back(Polygon{{{0, 0}, {size, size * 0.3}, {size * 0.2, size}}});
    else
      shapes.push_back(random_polygon(rng, {uniform(rng, -50, 50), uniform(rng, -50, 50)}, size));
    const GradingExercise gx = volumes_exercise(shapes);
    const Submission ref = solve(gx);
    ASSERT_EQ(grade_submission(gx, ref).score, 10);
    const std::vector<Vec2> points = points_to_enclose(shapes[0]);
    const double tol = params.enclose_tolerance * shape_size(points);

    for (const VolumeKind kind : kVolumeKinds) {
      SCOPED_TRACE(volume_name(kind));
      const std::string test = std::string("A ") + volume_name(kind);
      const SubmittedVolume& best = volume_of(const_cast<Submission&>(ref), "A", kind);
      const double max = test_named(grade_submission(gx, ref), test).max_score;

      // Shrunk by 10 to 40 %: something sticks out, and it is named truly.
      {
        Submission sub = ref;
        SubmittedVolume& v = volume_of(sub, "A", kind);
        v = scaled(best, centre_of(best), uniform(rng, 0.6, 0.9));
        double truly = -1e300;
        for (const Vec2 p : points) truly = std::max(truly, brute_outside(v, p));
        const GradeResult r = grade_submission(gx, sub);
        const TestResult& t = test_named(r, test);
        if (truly > tol) {
          ++shrunk_cases;
          EXPECT_EQ(t.score, 0);
          EXPECT_NE(t.output.en.find("does not enclose"), std::string::npos) << t.output.en;
          ASSERT_TRUE(r.first_mistake.has_value());
          EXPECT_EQ(r.first_mistake->part, test);
          ASSERT_EQ(r.figures.size(), 1u);
          ASSERT_TRUE(r.figures[0].volumes && r.figures[0].volumes->marked);
          const Vec2 named = *r.figures[0].volumes->marked;
          EXPECT_NEAR(brute_outside(v, named), truly, 1e-9);
          const VolumeCheck c = check_submitted_volume(v, points, best, shape_size(points), params);
          EXPECT_NEAR(c.outside, truly, 1e-9);
        }
      }

      // Inflated: the score follows the rule of docs/grading.md exactly.
      {
        Submission sub = ref;
        SubmittedVolume& v = volume_of(sub, "A", kind);
        const double f = uniform(rng, 1.0, 1.5);
        v = scaled(best, centre_of(best), f);
        const double least = brute_area(best);
        const double allowed =
            least +
            brute_perimeter(best) *
                (kind == VolumeKind::hull && best.points.size() == 2 ? 0.5 : 1.0) * tol +
            std::numbers::pi * tol * tol;
        const double excess = std::max(0.0, (brute_area(v) - allowed) / least);
        const double credit = std::clamp(
            (params.area_zero - excess) / (params.area_zero - params.area_full), 0.0, 1.0);
        const GradeResult graded_1 = grade_submission(gx, sub);
        const TestResult& t = test_named(graded_1, test);
        EXPECT_NEAR(t.score, std::round(max * credit * 100) / 100, 0.011)
            << "f " << f << " excess " << excess;
        if (credit > 0 && credit < 1) ++partial_cases;
      }

      // Moved by less than the tolerance: still full marks.
      {
        Submission sub = ref;
        SubmittedVolume& v = volume_of(sub, "A", kind);
        const double a = uniform(rng, 0, 2 * std::numbers::pi);
        const Vec2 shift = Vec2{std::cos(a), std::sin(a)} * (0.4 * tol);
        v.circle.center = v.circle.center + shift;
        for (Vec2& p : v.points) p = p + shift;
        EXPECT_EQ(test_named(grade_submission(gx, sub), test).score, max);
      }

      // The same optimum written another way: from another corner, clockwise.
      if (kind == VolumeKind::obb || kind == VolumeKind::kdop || kind == VolumeKind::hull) {
        Submission sub = ref;
        SubmittedVolume& v = volume_of(sub, "A", kind);
        std::rotate(v.points.begin(),
                    v.points.begin() + static_cast<std::ptrdiff_t>(rng() % v.points.size()),
                    v.points.end());
        if (rng() % 2) std::reverse(v.points.begin(), v.points.end());
        EXPECT_EQ(test_named(grade_submission(gx, sub), test).score, max);
      }
    }
    // An OBB with its axes swapped (the other side first) is the same box.
    {
      Submission sub = ref;
      SubmittedVolume& v = volume_of(sub, "A", VolumeKind::obb);
      std::swap(v.points[1], v.points[3]);
      EXPECT_EQ(test_named(grade_submission(gx, sub), "A obb").score,
                test_named(grade_submission(gx, sub), "A obb").max_score);
    }
  }
  EXPECT_GT(shrunk_cases, 300);
  EXPECT_GT(partial_cases, 50);
}

TEST(VolumesGrade, MalformedVolumesAreNamed) {
  const GradingExercise gx = load("BVC1");
  const Submission ref = solve(gx);
  {
    // Corners out of order: two of them swapped.
    Submission sub = ref;
    SubmittedVolume& v = volume_of(sub, "A", VolumeKind::obb);
    std::swap(v.points[0], v.points[1]);
    const GradeResult graded_2 = grade_submission(gx, sub);
    const TestResult& t = test_named(graded_2, "A obb");
    EXPECT_EQ(t.score, 0);
    EXPECT_NE(t.output.en.find("not a rectangle"), std::string::npos) << t.output.en;
  }
  {
    // A parallelogram around the shape is no box.
    Submission sub = ref;
    SubmittedVolume& v = volume_of(sub, "A", VolumeKind::obb);
    v.points[0].x -= 2;
    v.points[3].x -= 2;
    v.points[1].x += 2;
    v.points[2].x += 2;
    v.points[2].y += 1;
    v.points[3].y += 1;
    EXPECT_EQ(test_named(grade_submission(gx, sub), "A obb").score, 0);
  }
  {
    // An 8-DOP with a side at 30 degrees.
    Submission sub = ref;
    SubmittedVolume& v = volume_of(sub, "B", VolumeKind::kdop);
    v.points = {{11, 1}, {19, 1}, {19, 6}, {14, 9}, {11, 9}};
    const GradeResult graded_3 = grade_submission(gx, sub);
    const TestResult& t = test_named(graded_3, "B kdop");
    EXPECT_EQ(t.score, 0);
    EXPECT_NE(t.output.en.find("45 degrees"), std::string::npos) << t.output.en;
  }
  {
    // A hull that is not convex.
    Submission sub = ref;
    SubmittedVolume& v = volume_of(sub, "A", VolumeKind::hull);
    v.points = {{0, 0}, {10, 0}, {5, 3}, {10, 9}, {0, 9}};
    const GradeResult graded_4 = grade_submission(gx, sub);
    const TestResult& t = test_named(graded_4, "A hull");
    EXPECT_EQ(t.score, 0);
    EXPECT_NE(t.output.en.find("not convex"), std::string::npos) << t.output.en;
  }
  {
    // A volume left out and an order half right.
    Submission sub = ref;
    sub.volumes[0].volumes.erase(sub.volumes[0].volumes.begin());
    sub.volumes[1].tightest = {VolumeKind::circle, VolumeKind::hull};
    const GradeResult r = grade_submission(gx, sub);
    EXPECT_EQ(test_named(r, "A circle").score, 0);
    EXPECT_EQ(test_named(r, "A circle").output.en, "missing");
    ASSERT_TRUE(r.first_mistake);
    EXPECT_EQ(r.first_mistake->part, "A circle");
    // circle listed first: wrong against all 4; hull second: right against the 3 unlisted.
    EXPECT_NEAR(test_named(r, "B tightest").score, 0.5 * 3 / 10, 0.011);
  }
}

TEST(VolumesGrade, CircleHierarchyIsTheStructuresCircletree) {
  std::mt19937 rng(8);
  for (int round = 0; round < 200; ++round) {
    SCOPED_TRACE(round);
    Scene scene;
    const Shape body = round % 7 == 6
                           ? Shape{Rect{{0, 0}, {uniform(rng, 1, 9), uniform(rng, 1, 9)}}}
                           : Shape{random_polygon(rng, {5, 5}, uniform(rng, 1, 9))};
    scene.objects.push_back({"A", body});
    scene.bounds = bounds(body);
    VolumeTreeBuildOptions options;
    options.leaf_edges = 1 + static_cast<int>(rng() % 4);
    options.max_depth = 1 + static_cast<int>(rng() % 6);
    const VolumeTree tree = VolumeTree::build(scene, VolumeTreeKind::circle, options);
    const std::vector<CircleCell> cells =
        circle_hierarchy(body, options.leaf_edges, options.max_depth);
    ASSERT_EQ(cells.size(), tree.nodes().size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const VolumeTree::Node& n = tree.nodes()[i];
      EXPECT_EQ(cells[i].leaf, n.is_leaf()) << i;
      EXPECT_EQ(cells[i].edges, n.edges) << i;
      EXPECT_EQ(static_cast<int>(cells[i].path.size()), n.depth) << i;
      EXPECT_NEAR(cells[i].circle.radius, n.circle.radius, 1e-9) << i;
      EXPECT_NEAR(length(cells[i].circle.center - n.circle.center), 0, 1e-9) << i;
      // Every edge end of the cell lies in its circle.
      for (const Vec2 p : cells[i].points)
        EXPECT_LE(length(p - cells[i].circle.center), cells[i].circle.radius * (1 + 1e-9) + 1e-12);
    }
    // Children come in quadrant order with the parent's path before them.
    for (std::size_t i = 1; i < cells.size(); ++i) {
      const std::vector<int>& p = cells[i].path;
      ASSERT_FALSE(p.empty());
      bool parent_before = false;
      for (std::size_t k = 0; k < i; ++k)
        parent_before =
            parent_before ||
            (cells[k].path == std::vector<int>(p.begin(), p.end() - 1) && !cells[k].leaf);
      EXPECT_TRUE(parent_before) << path_text(p);
    }
  }
}

TEST(VolumesGrade, HierarchyMistakesAreFoundAtTheFirstWrongNode) {
  const GradingExercise gx = load("CH1");
  const Submission ref = solve(gx);
  const std::size_t n = ref.circle_nodes.size();
  ASSERT_GE(n, 10u);
  std::mt19937 rng(3);
  for (int round = 0; round < 60; ++round) {
    SCOPED_TRACE(round);
    std::size_t k = 1 + rng() % (n - 1);
    // A circle shrunk by less than the drawing tolerance still counts: shrink
    // only those that can lose twice the tolerance.
    const double tol = gx.exercise.params.enclose_tolerance *
                       shape_size(points_to_enclose(gx.exercise.scene.objects[0].shape));
    while (round % 4 == 2 && ref.circle_nodes[k].circle.radius < 3 * tol) k = 1 + rng() % (n - 1);
    const std::string name = path_text(ref.circle_nodes[k].path);
    Submission sub = ref;
    std::string want_part;
    switch (round % 4) {
      case 0:  // left out
        sub.circle_nodes.erase(sub.circle_nodes.begin() + static_cast<std::ptrdiff_t>(k));
        want_part = "nodes";
        break;
      case 1:  // the leaf mark wrong
        sub.circle_nodes[k].leaf = !sub.circle_nodes[k].leaf;
        want_part = "nodes";
        break;
      case 2:  // a circle too small: a point of the part sticks out
        sub.circle_nodes[k].circle.radius -= 2 * tol;
        want_part = "circles";
        break;
      default:  // a circle far too big
        sub.circle_nodes[k].circle.radius = sub.circle_nodes[k].circle.radius * 2 + 1;
        want_part = "circles";
    }
    const GradeResult r = grade_submission(gx, sub);
    EXPECT_LT(r.score, 10);
    ASSERT_TRUE(r.first_mistake);
    EXPECT_EQ(r.first_mistake->part, want_part);
    EXPECT_NE(r.first_mistake->why.en.find("ode " + name), std::string::npos)
        << r.first_mistake->why.en;
    ASSERT_EQ(r.figures.size(), 1u);
    EXPECT_TRUE(r.figures[0].volumes.has_value());
  }
  {
    // A child of a leaf, and a node in an empty quadrant.
    Submission sub = ref;
    std::vector<int> under_leaf;
    for (const SubmittedCircleNode& c : ref.circle_nodes)
      if (c.leaf) {
        under_leaf = c.path;
        break;
      }
    under_leaf.push_back(0);
    sub.circle_nodes.push_back({under_leaf, true, {{5, 5}, 1}, "line 99"});
    const GradeResult r = grade_submission(gx, sub);
    ASSERT_TRUE(r.first_mistake);
    EXPECT_NE(r.first_mistake->why.en.find("is a leaf"), std::string::npos)
        << r.first_mistake->why.en;
    EXPECT_LT(test_named(r, "nodes").score, test_named(r, "nodes").max_score);
  }
  {
    // The question: 2 to 4 is right; 1 to 4 (1 never happens with tight
    // boxes) and 2 to 8 (the lecture's octants, in 3D) earn
    // kChildrenNearCredit of the question's points, with their reason.
    struct Case {
      int lo, hi;
      double credit;
      const char* en;
      const char* cs;
    };
    for (const Case& c :
         {Case{2, 4, 1.0, "", ""},
          Case{1, 4, kChildrenNearCredit, "never has just 1 child",
               "jediného potomka tedy uzel nemá nikdy"},
          Case{2, 8, kChildrenNearCredit, "octants of a box in 3D", "oktanty kvádru ve 3D"},
          Case{1, 8, 0.0, "not 1 to 8", "ne 1 až 8"}, Case{4, 4, 0.0, "not 4 to 4", "ne 4 až 4"}}) {
      Submission sub = ref;
      sub.children_range = std::array<int, 2>{c.lo, c.hi};
      const GradeResult r = grade_submission(gx, sub);
      const TestResult& t = test_named(r, "children");
      EXPECT_DOUBLE_EQ(t.max_score, 10 * kChildrenShare);
      EXPECT_DOUBLE_EQ(t.score, 10 * kChildrenShare * c.credit) << c.lo << "-" << c.hi;
      EXPECT_DOUBLE_EQ(r.score, 10 - t.max_score + t.score) << c.lo << "-" << c.hi;
      if (c.credit == 1.0) {
        EXPECT_EQ(t.output.en, "right");
        EXPECT_FALSE(r.first_mistake);
        continue;
      }
      EXPECT_NE(t.output.en.find(c.en), std::string::npos) << t.output.en;
      EXPECT_NE(t.output.cs.find(c.cs), std::string::npos) << t.output.cs;
      EXPECT_NE(t.output.en.find("2 to 4"), std::string::npos) << t.output.en;
      ASSERT_TRUE(r.first_mistake) << c.lo << "-" << c.hi;
      EXPECT_EQ(r.first_mistake->part, "children");
      ASSERT_FALSE(r.feedback.empty());
      EXPECT_EQ(r.feedback.back().en, t.output.en);
    }
  }
}

TEST(VolumesGrade, HostileNotationIsOneLineWithItsPlace) {
  const std::vector<std::string> bad = {
      "circle A center 1, 2",
      "circle A center 1, 2 radius -1",
      "circle A center nan, 2 radius 1",
      "circle A center inf, 2 radius 1",
      "circle A center 1e400, 2 radius 1",
      "circle A center 1e16, 2 radius 1",
      "aabb A 1 2 0 0",
      "aabb A 1 2 3",
      "obb A (1, 2) (3, 4)",
      "obb A (1, 2) (3, 4) (5, 6) (7",
      "kdop A (1, 2) (3, 4)",
      "hull A",
      "hull A corners",
      "hull",
      "hull 3 (1, 2)",
      "tightest A foo",
      "tightest A hull hull",
      "tightest A",
      "circle A center 1, 2 radius 3\ncircle A center 1, 2 radius 3",
      "node 0.5 center 1, 2 radius 3",
      "node 0..1 center 1, 2 radius 3",
      "node x center 1, 2 radius 3",
      "node root center 1, 2",
      "leaf 0 center 1, 2 radius 3 4",
      "node root center 1, 2 radius 1\nnode root center 1, 2 radius 1",
      "children 5-2",
      "children 2",
      "children two-four",
      "children 2-99",
      std::string("circle A center 1, 2 radius \x01"),
  };
  for (const std::string& text : bad) {
    SCOPED_TRACE(text);
    try {
      parse_submission("student x\n" + text + "\n", "s.txt");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      const std::string m = e.message();
      EXPECT_NE(m.find("s.txt: line "), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  }
  const std::vector<std::string> bad_json = {
      R"({"volumes": [{"object": "A", "obb": [[0, 0]]}]})",
      R"({"volumes": [{"object": "A", "hull": []}]})",
      R"({"volumes": [{"object": "A", "circle": {"center": [0, 0], "radius": -1}}]})",
      R"({"volumes": [{"object": "A", "aabb": [3, 3, 0, 0]}]})",
      R"({"volumes": [{"object": "A", "tightest": ["hull", "hull"]}]})",
      R"({"volumes": [{"object": "A", "sphere": 1}]})",
      R"({"volumes": [{"object": "A"}, {"object": "A"}]})",
      R"({"volumes": []})",
      R"({"hierarchy": [{"node": "7", "circle": {"center": [0, 0], "radius": 1}}]})",
      R"({"hierarchy": [{"node": "root", "circle": {"center": [0, 0]}}]})",
      R"({"children": [4, 2]})",
      R"({"children": [2]})",
  };
  for (const std::string& body : bad_json) {
    SCOPED_TRACE(body);
    std::string text = body;
    text.insert(1, R"("format": "scenetree/submission@1", )");
    try {
      parse_submission(text, "s.json");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      const std::string m = e.message();
      EXPECT_NE(m.find("s.json: /"), std::string::npos) << m;
    }
  }
  // Huge but finite numbers are read and graded without trouble.
  const GradingExercise gx = load("BVC1");
  const Submission big = parse_submission(
      "circle A center 1e15, -1e15 radius 1e15\nobb A (1e15, 1e15) (-1e15, 1e15) (-1e15, -1e15) "
      "(1e15, -1e15)\nhull A (0, 0)\n",
      "big.txt");
  const GradeResult r = grade_submission(gx, big);
  EXPECT_GE(r.score, 0);
  EXPECT_LT(r.score, 10);
}

TEST(VolumesGrade, VariantsAreReproducibleAndSolvable) {
  for (const std::string id : {"BVC1", "CH1"}) {
    SCOPED_TRACE(id);
    const io::Exercise original = io::read_exercise(kExercises + id + ".json");
    const std::vector<Variant> a = make_variants(original, 4, 11);
    const std::vector<Variant> b = make_variants(original, 4, 11);
    ASSERT_EQ(a.size(), 4u);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(io::exercise_to_json(a[i].exercise).dump(),
                io::exercise_to_json(b[i].exercise).dump());
      EXPECT_EQ(grade_submission(a[i].graded, solve(a[i].graded)).score, 10);
      for (const SceneObject& o : a[i].exercise.scene.objects) {
        const Rect box = bounds(o.shape);
        EXPECT_TRUE(original.scene.bounds.contains(box.min) &&
                    original.scene.bounds.contains(box.max));
      }
      // Not the original.
      EXPECT_NE(io::exercise_to_json(a[i].exercise)["scene"]["objects"].dump(),
                io::exercise_to_json(original)["scene"]["objects"].dump());
    }
  }
}

}  // namespace
}  // namespace scenetree::grade
