// The BSP tree's exact traversal and point location equal brute force on
// many random scenes, rays and points, the degenerate ones included: rays
// along cut lines, origins on them, rays through region corners, origins
// inside bodies, touching and zero-size bodies. The regions partition their
// parents, the leaves hold exactly the bodies that reach in, and the model
// reads back to the same tree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include <scenetree/structures/bsp.hpp>

#include "support/random_scene.hpp"

namespace scenetree {
namespace {

BspBuildOptions random_options(testing::SceneGenerator& gen) {
  constexpr int kCandidates[] = {1, 2, 4, 8, 64};
  constexpr double kWeights[][2] = {{2, 1}, {0, 1}, {1, 0}, {5, 0.5}};
  BspBuildOptions options;
  options.max_depth = gen.integer(0, 9);
  options.max_objects = gen.integer(0, 3);
  options.max_candidates = kCandidates[gen.integer(0, 4)];
  const int w = gen.integer(0, 3);
  options.cut_weight = kWeights[w][0];
  options.balance_weight = kWeights[w][1];
  return options;
}

// Points that lie exactly on an inner node's line (region corners where the
// line meets the cell's edges, and bodies' vertices on it), per inner node.
std::vector<std::vector<Vec2>> points_on_lines(const Scene& scene, const BspTree& tree) {
  std::vector<std::vector<Vec2>> on(tree.nodes().size());
  for (std::size_t i = 0; i < tree.nodes().size(); ++i) {
    const BspTree::Node& n = tree.nodes()[i];
    if (n.is_leaf()) continue;
    std::vector<Vec2> candidates(tree.region(n.back).begin(), tree.region(n.back).end());
    for (const SceneObject& o : scene.objects) {
      if (const auto* p = std::get_if<Polygon>(&o.shape))
        candidates.insert(candidates.end(), p->points.begin(), p->points.end());
      if (const auto* s = std::get_if<Segment>(&o.shape))
        candidates.insert(candidates.end(), {s->a, s->b});
      const Rect b = bounds(o.shape);
      candidates.insert(candidates.end(), {b.min, b.max, {b.min.x, b.max.y}, {b.max.x, b.min.y}});
    }
    for (Vec2 p : candidates)
      if (n.line.side(p) == 0) on[i].push_back(p);
  }
  return on;
}

std::vector<Vec2> special_points(const Scene& scene, const BspTree& tree,
                                 const std::vector<std::vector<Vec2>>& on_lines) {
  std::vector<Vec2> points;
  for (const SceneObject& o : scene.objects) {
    const Rect b = bounds(o.shape);
    points.insert(points.end(), {b.min, b.max, {b.min.x, b.max.y}, b.center()});
    if (const auto* p = std::get_if<Polygon>(&o.shape))
      points.insert(points.end(), p->points.begin(), p->points.end());
  }
  for (std::size_t i = 0; i < tree.nodes().size(); ++i) {
    const std::span<const Vec2> r = tree.region(static_cast<int>(i));
    points.insert(points.end(), r.begin(), r.end());
    points.insert(points.end(), on_lines[i].begin(), on_lines[i].end());
  }
  return points;
}

// Rays that the generator does not make for general lines: inside a cut
// line (either way, exactly or up to rounding), and from a point on one in
// any direction.
std::vector<Ray> rays_on_lines(testing::SceneGenerator& gen, const BspTree& tree,
                               const std::vector<std::vector<Vec2>>& on_lines, int count) {
  std::vector<int> inner;
  for (std::size_t i = 0; i < on_lines.size(); ++i)
    if (!on_lines[i].empty()) inner.push_back(static_cast<int>(i));
  std::vector<Ray> rays;
  if (inner.empty()) return rays;
  for (int k = 0; k < count; ++k) {
    const int node = inner[gen.integer(0, static_cast<int>(inner.size()) - 1)];
    const std::vector<Vec2>& on = on_lines[node];
    const LineSplit& line = tree.nodes()[node].line;
    Ray ray{on[gen.integer(0, static_cast<int>(on.size()) - 1)], {}};
    // The corners where the line meets the cell's edges: on it up to rounding.
    std::vector<Vec2> ends;
    for (Vec2 p : tree.region(tree.nodes()[node].back))
      if (std::abs(line.side(p)) <=
          1e-9 * (std::abs(line.a * p.x) + std::abs(line.b * p.y) + std::abs(line.c)))
        ends.push_back(p);
    if (k % 3 == 0) {
      const double sign = gen.chance(0.5) ? 1 : -1;
      ray.direction = {line.b * sign, -line.a * sign};  // along the line
    } else if (k % 3 == 1 && ends.size() >= 2) {
      // From one end of the cut to the other: along it up to rounding.
      const int from = gen.integer(0, 1);
      ray = {ends[from], ends[1 - from] - ends[from]};
      if (ray.direction.x == 0 && ray.direction.y == 0) ray.direction = {1, 0};
    } else {
      ray.direction = {gen.coordinate(-1, 1, false), gen.coordinate(-1, 1, false)};
      if (ray.direction.x == 0 && ray.direction.y == 0) ray.direction = {1, 0};
    }
    rays.push_back(ray);
  }
  return rays;
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double ee = dot(e, e);
  const double t = ee > 0 ? std::clamp(dot(p - a, e) / ee, 0.0, 1.0) : 0.0;
  return length(p - (a + e * t));
}

// How far p lies from the filled shape (0 inside or on it).
double distance_to(const Shape& shape, Vec2 p) {
  if (contains(shape, p)) return 0;
  if (const auto* c = std::get_if<Circle>(&shape))
    return std::max(0.0, length(p - c->center) - c->radius);
  std::vector<Vec2> ring;
  if (const auto* r = std::get_if<Rect>(&shape)) ring = rect_region(*r);
  if (const auto* poly = std::get_if<Polygon>(&shape)) ring = poly->points;
  if (const auto* g = std::get_if<Segment>(&shape)) ring = {g->a, g->b};
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
    best = std::min(best, distance_to_segment(p, ring[j], ring[i]));
  return best;
}

std::string describe(const Ray& ray) {
  std::ostringstream out;
  out.precision(17);
  out << "origin (" << ray.origin.x << ", " << ray.origin.y << ") direction (" << ray.direction.x
      << ", " << ray.direction.y << ")";
  return out.str();
}

TEST(BspProperty, ExactModeMatchesBruteForce) {
  testing::SceneGenerator gen(20261215);
  int rays = 0;
  int hits = 0;
  int on_line_rays = 0;
  int unreliable = 0;
  for (int scene_index = 0; scene_index < 250; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 14));
    const BspTree tree = BspTree::build(scene, random_options(gen));
    const auto on_lines = points_on_lines(scene, tree);
    const std::vector<Vec2> specials = special_points(scene, tree, on_lines);
    std::vector<Ray> cast;
    for (int k = 0; k < 48; ++k) cast.push_back(gen.ray(scene, specials));
    const std::vector<Ray> extra = rays_on_lines(gen, tree, on_lines, 12);
    on_line_rays += static_cast<int>(extra.size());
    cast.insert(cast.end(), extra.begin(), extra.end());
    for (std::size_t k = 0; k < cast.size(); ++k) {
      const Ray& ray = cast[k];
      const BruteForceHit truth = brute_force_closest_hit(scene, ray);
      // The reference itself: its hit point lies on the body, also for rays
      // along a polygon's edge up to rounding (a near-zero denominator in the
      // segment test once gave such rays a t off the body).
      if (truth.object >= 0 &&
          distance_to(scene.objects[truth.object].shape, ray.at(truth.t)) > 1e-9) {
        ++unreliable;
        ADD_FAILURE() << "brute force's hit point is off the body: scene " << scene_index << " ray "
                      << k << " " << describe(ray);
        continue;
      }
      for (bool mailbox : {false, true}) {
        const TraversalResult r =
            tree.traverse(scene, ray, {.mode = TraversalMode::exact, .mailbox = mailbox});
        ASSERT_EQ(r.hit.hit(), truth.object >= 0)
            << "scene " << scene_index << " ray " << k << " " << describe(ray);
        // Equal t, up to rounding where two bodies meet the ray in the same point.
        if (truth.object >= 0) {
          ASSERT_NEAR(r.hit.t, truth.t, 1e-9 * std::max(1.0, truth.t))
              << "scene " << scene_index << " ray " << k << " " << describe(ray);
        }
      }
      ++rays;
      hits += truth.object >= 0;
    }
  }
  EXPECT_GE(rays, 10000);
  EXPECT_GT(on_line_rays, 1000);
  EXPECT_EQ(unreliable, 0);
  EXPECT_GT(hits, rays / 4);  // the test means something only if rays hit
}

TEST(BspProperty, MailboxChangesTheWorkNotTheAnswer) {
  testing::SceneGenerator gen(11);
  int skips = 0;
  for (int scene_index = 0; scene_index < 100; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(2, 14));
    const BspTree tree = BspTree::build(scene, random_options(gen));
    const auto on_lines = points_on_lines(scene, tree);
    const std::vector<Vec2> specials = special_points(scene, tree, on_lines);
    for (int k = 0; k < 30; ++k) {
      const Ray ray = gen.ray(scene, specials);
      for (TraversalMode mode : {TraversalMode::lecture, TraversalMode::exact}) {
        const TraversalResult plain = tree.traverse(scene, ray, {mode, false});
        const TraversalResult boxed = tree.traverse(scene, ray, {mode, true});
        ASSERT_EQ(plain.hit.object, boxed.hit.object) << describe(ray);
        ASSERT_EQ(plain.hit.t, boxed.hit.t);
        EXPECT_EQ(plain.stats.leaves_visited, boxed.stats.leaves_visited);
        EXPECT_EQ(plain.stats.object_tests, boxed.stats.object_tests + boxed.stats.mailbox_skips);
        skips += boxed.stats.mailbox_skips;
      }
    }
  }
  EXPECT_GT(skips, 0);
}

// Records the steps and checks each against the stack it leaves.
struct CheckingTracer {
  static constexpr bool enabled = true;

  std::vector<int> stack;  // node ids, as the tracer saw them
  int starts = 0;
  int inner_steps = 0;
  int leaf_steps = 0;
  int dones = 0;
  RayHit result;

  void start(std::span<const StackEntry> s) {
    ++starts;
    for (const StackEntry& e : s) stack.push_back(e.node);
  }
  void bsp_inner(const KdInnerEvent& e, std::span<const StackEntry> s) {
    ++inner_steps;
    ASSERT_FALSE(stack.empty());
    EXPECT_EQ(stack.back(), e.node);  // the popped node
    stack.pop_back();
    stack.insert(stack.end(), e.pushed.begin(), e.pushed.end());
    ASSERT_EQ(stack.size(), s.size());
    for (std::size_t k = 0; k < s.size(); ++k) EXPECT_EQ(stack[k], s[k].node);
    if (e.kd_case == KdCase::both) {
      EXPECT_EQ(e.pushed, (std::vector<int>{e.far_child, e.near_child}));
      EXPECT_EQ(s.back().node, e.near_child);  // near is popped first
    }
    EXPECT_NE(e.near_child, e.far_child);
    // No P only for a ray parallel to the line (beside it or inside it).
    if (!e.t_split) {
      EXPECT_TRUE(e.reason == KdCaseReason::parallel || e.reason == KdCaseReason::along_cut);
    }
  }
  void leaf(const LeafEvent& e, std::span<const StackEntry> s) {
    ++leaf_steps;
    ASSERT_FALSE(stack.empty());
    EXPECT_EQ(stack.back(), e.node);
    stack.pop_back();
    EXPECT_EQ(stack.size(), s.size());
  }
  void done(const RayHit& hit, const TraversalStats&) {
    ++dones;
    result = hit;
  }
};

TEST(BspProperty, TracedAndUntracedRunsAgree) {
  testing::SceneGenerator gen(5);
  for (int scene_index = 0; scene_index < 60; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 10));
    const BspTree tree = BspTree::build(scene, random_options(gen));
    const auto on_lines = points_on_lines(scene, tree);
    const std::vector<Vec2> specials = special_points(scene, tree, on_lines);
    for (int k = 0; k < 20; ++k) {
      const Ray ray = gen.ray(scene, specials);
      for (TraversalMode mode : {TraversalMode::lecture, TraversalMode::exact}) {
        const TraversalOptions options{mode, k % 2 == 0};
        const TraversalResult plain = tree.traverse(scene, ray, options);
        CheckingTracer tracer;
        const TraversalResult traced = tree.traverse(scene, ray, options, tracer);
        ASSERT_EQ(plain.hit.object, traced.hit.object);
        ASSERT_EQ(plain.hit.t, traced.hit.t);
        EXPECT_EQ(plain.stats.object_tests, traced.stats.object_tests);
        EXPECT_EQ(tracer.starts, 1);
        EXPECT_EQ(tracer.dones, 1);
        EXPECT_EQ(tracer.inner_steps, plain.stats.inner_visited);
        EXPECT_EQ(tracer.leaf_steps, plain.stats.leaves_visited);
        EXPECT_EQ(tracer.result.object, plain.hit.object);
      }
    }
  }
}

TEST(BspProperty, LectureModeNeverBeatsTheTruth) {
  // The lecture's rule may stop too early, never find something nearer than
  // the closest hit.
  testing::SceneGenerator gen(99);
  int wrong = 0;
  for (int scene_index = 0; scene_index < 150; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(2, 12));
    const BspTree tree = BspTree::build(scene, random_options(gen));
    const auto on_lines = points_on_lines(scene, tree);
    const std::vector<Vec2> specials = special_points(scene, tree, on_lines);
    for (int k = 0; k < 30; ++k) {
      const Ray ray = gen.ray(scene, specials);
      const BruteForceHit truth = brute_force_closest_hit(scene, ray);
      const TraversalResult lecture = tree.traverse(scene, ray, {.mode = TraversalMode::lecture});
      if (!lecture.hit.hit()) continue;  // it may miss a body touched along a cut
      ASSERT_GE(truth.object, 0);
      EXPECT_GE(lecture.hit.t, truth.t);
      wrong += lecture.hit.t > truth.t;
    }
  }
  EXPECT_GT(wrong, 0) << "random scenes should show the lecture rule going wrong at least once";
}

TEST(BspProperty, PointLocationMatchesBruteForce) {
  testing::SceneGenerator gen(4242);
  int points = 0;
  int inside = 0;
  for (int scene_index = 0; scene_index < 200; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 12));
    const BspTree tree = BspTree::build(scene, random_options(gen));
    const std::vector<Vec2> specials = special_points(scene, tree, points_on_lines(scene, tree));
    for (int k = 0; k < 60; ++k) {
      const Vec2 p = k % 2 ? specials[gen.integer(0, static_cast<int>(specials.size()) - 1)]
                           : Vec2{gen.coordinate(scene.bounds.min.x, scene.bounds.max.x, false),
                                  gen.coordinate(scene.bounds.min.y, scene.bounds.max.y, false)};
      std::vector<int> expected;
      if (scene.bounds.contains(p))
        for (std::size_t o = 0; o < scene.objects.size(); ++o)
          if (contains(scene.objects[o].shape, p)) expected.push_back(static_cast<int>(o));
      const PointQueryResult r = tree.locate(scene, p);
      ASSERT_EQ(r.objects, expected)
          << "scene " << scene_index << " point (" << p.x << ", " << p.y << ")";
      EXPECT_EQ(r.leaves.empty(), !scene.bounds.contains(p));
      for (int leaf : r.leaves) EXPECT_TRUE(tree.nodes()[leaf].is_leaf());
      ++points;
      inside += !expected.empty();
    }
  }
  EXPECT_GE(points, 10000);
  EXPECT_GT(inside, points / 10);
}

// The region shrunk towards its vertex mean by a relative `amount`: inside it.
std::vector<Vec2> shrunk(std::span<const Vec2> region, double amount) {
  Vec2 mean;
  for (Vec2 v : region) mean = mean + v;
  mean = mean * (1.0 / static_cast<double>(region.size()));
  std::vector<Vec2> out;
  for (Vec2 v : region) out.push_back(mean + (v - mean) * (1 - amount));
  return out;
}

TEST(BspProperty, LeavesHoldTheObjectsThatReachIn) {
  // A leaf lists a body iff it overlaps the leaf's region. Regions with a
  // corner made by a general cut are exact only up to rounding, so a body
  // may be said to overlap one by a sliver along an edge that its parent's
  // region did not show: a body left out must then miss the region shrunk
  // by a billionth.
  testing::SceneGenerator gen(8);
  int checked = 0;
  int slivers = 0;
  for (int scene_index = 0; scene_index < 100; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 12));
    const BspTree tree = BspTree::build(scene, random_options(gen));
    for (std::size_t i = 0; i < tree.nodes().size(); ++i) {
      const BspTree::Node& n = tree.nodes()[i];
      if (!n.is_leaf()) continue;
      const std::span<const Vec2> region = tree.region(static_cast<int>(i));
      std::vector<bool> listed(scene.objects.size(), false);
      for (int k = 0; k < n.count; ++k) listed[tree.object_refs()[n.first + k]] = true;
      for (std::size_t o = 0; o < scene.objects.size(); ++o) {
        const Shape& shape = scene.objects[o].shape;
        const bool overlaps = overlaps_region(shape, region);
        ++checked;
        if (listed[o]) {
          EXPECT_TRUE(overlaps) << "scene " << scene_index << " leaf " << i << " object " << o;
        } else if (overlaps) {
          ++slivers;
          EXPECT_TRUE(!has_no_area(shape) && !overlaps_region(shape, shrunk(region, 1e-9)))
              << "scene " << scene_index << " leaf " << i << " object " << o;
        }
      }
    }
  }
  EXPECT_LT(slivers, checked / 100);
}

double region_area(std::span<const Vec2> r) {
  double twice = 0;
  for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) twice += cross(r[j], r[i]);
  return r.size() < 3 ? 0 : twice / 2;
}

TEST(BspProperty, RegionsAreConvexAndPartitionTheirParents) {
  testing::SceneGenerator gen(77);
  int inner = 0;
  for (int scene_index = 0; scene_index < 150; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 14));
    const BspTree tree = BspTree::build(scene, random_options(gen));
    EXPECT_EQ(region_bounds(tree.region(0)), scene.bounds);
    for (std::size_t i = 0; i < tree.nodes().size(); ++i) {
      const std::span<const Vec2> r = tree.region(static_cast<int>(i));
      ASSERT_FALSE(r.empty());
      // Counter-clockwise and convex: every turn is to the left (or straight).
      const double scale = std::max(1.0, scene.bounds.width() + scene.bounds.height());
      for (std::size_t k = 0; r.size() >= 3 && k < r.size(); ++k) {
        const Vec2 a = r[k];
        const Vec2 b = r[(k + 1) % r.size()];
        const Vec2 c = r[(k + 2) % r.size()];
        EXPECT_GE(cross(b - a, c - b), -1e-9 * scale * scale) << "node " << i;
      }
      const BspTree::Node& n = tree.nodes()[i];
      if (n.is_leaf()) continue;
      ++inner;
      EXPECT_TRUE(line_crosses_region(r, n.line)) << "scene " << scene_index << " node " << i;
      const double parent = region_area(r);
      const double back = region_area(tree.region(n.back));
      const double front = region_area(tree.region(n.front));
      EXPECT_NEAR(back + front, parent, 1e-9 * std::max(1.0, parent));
      const Rect box = region_bounds(r);
      for (int child : {n.back, n.front}) {
        const Rect c = region_bounds(tree.region(child));
        EXPECT_TRUE(box.contains(c.min) && box.contains(c.max)) << "node " << child;
      }
    }
  }
  EXPECT_GT(inner, 500);
}

TEST(BspProperty, OverlapRuleAgreesWithTheCellRuleOnRectangles) {
  testing::SceneGenerator gen(123);
  int overlapping = 0;
  for (int k = 0; k < 20000; ++k) {
    const bool lattice = gen.chance(0.7);
    const Shape shape = gen.shape(lattice);
    const double x = gen.coordinate(0, 14, lattice);
    const double y = gen.coordinate(0, 8, lattice);
    const Rect cell{{x, y},
                    {x + (gen.chance(0.05) ? 0 : gen.coordinate(0.5, 6, lattice)),
                     y + (gen.chance(0.05) ? 0 : gen.coordinate(0.5, 6, lattice))}};
    const bool expected = overlaps_cell(shape, cell);
    ASSERT_EQ(overlaps_region(shape, rect_region(cell)), expected) << "case " << k;
    overlapping += expected;
  }
  EXPECT_GT(overlapping, 2000);
}

TEST(BspProperty, OverlapRuleMissesNoSampledCommonPoint) {
  // A region cut from a rectangle by random lines; a body said not to overlap
  // it must have no sample point well inside both.
  testing::SceneGenerator gen(321);
  int checked = 0;
  for (int k = 0; k < 1500; ++k) {
    std::vector<Vec2> region = rect_region({{0, 0}, {16, 10}});
    for (int cut = gen.integer(1, 3); cut > 0 && region.size() >= 3; --cut) {
      const Vec2 p{gen.coordinate(0, 16, true), gen.coordinate(0, 10, true)};
      const Vec2 q{gen.coordinate(0, 16, true), gen.coordinate(0, 10, true)};
      if (p == q) continue;
      const LineSplit line{q.y - p.y, p.x - q.x, (q.y - p.y) * p.x + (p.x - q.x) * p.y};
      if (line_crosses_region(region, line)) region = clip_region(region, line, gen.chance(0.5));
    }
    const Shape shape = gen.shape(gen.chance(0.5));
    if (overlaps_region(shape, region) || has_no_area(shape)) continue;
    ++checked;
    constexpr double kMargin = 1e-6;
    const Rect box = region_bounds(region);
    for (int sx = 0; sx <= 40; ++sx) {
      for (int sy = 0; sy <= 40; ++sy) {
        const Vec2 p{box.min.x + box.width() * sx / 40, box.min.y + box.height() * sy / 40};
        bool deep = true;  // inside the region by a margin
        for (std::size_t i = 0, j = region.size() - 1; i < region.size(); j = i++) {
          const Vec2 e = region[i] - region[j];
          deep &= cross(e, p - region[j]) > kMargin * length(e);
        }
        if (!deep) continue;
        const bool in_shape = contains(shape, p) && contains(shape, p + Vec2{kMargin, 0}) &&
                              contains(shape, p - Vec2{kMargin, 0}) &&
                              contains(shape, p + Vec2{0, kMargin}) &&
                              contains(shape, p - Vec2{0, kMargin});
        ASSERT_FALSE(in_shape) << "case " << k << " point (" << p.x << ", " << p.y << ")";
      }
    }
  }
  EXPECT_GT(checked, 300);
}

TEST(BspProperty, ModelReadsBackToTheSameTree) {
  testing::SceneGenerator gen(2718);
  for (int scene_index = 0; scene_index < 100; ++scene_index) {
    const Scene scene = gen.scene(gen.integer(1, 12));
    const BspBuildOptions options = random_options(gen);
    const BspTree tree = BspTree::build(scene, options);
    const TreeModel model = tree.to_model(scene);
    const BspTree again = BspTree::from_model(model, scene);
    ASSERT_EQ(again.nodes().size(), tree.nodes().size());
    EXPECT_EQ(again.object_refs(), tree.object_refs());
    for (std::size_t i = 0; i < tree.nodes().size(); ++i) {
      const std::span<const Vec2> a = tree.region(static_cast<int>(i));
      const std::span<const Vec2> b = again.region(static_cast<int>(i));
      ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << "node " << i;
      EXPECT_EQ(model.nodes[i].cell, region_bounds(a));
    }
    // The same build twice gives the same tree.
    const BspTree twice = BspTree::build(scene, options);
    ASSERT_EQ(twice.nodes().size(), tree.nodes().size());
    EXPECT_EQ(twice.object_refs(), tree.object_refs());
  }
}

}  // namespace
}  // namespace scenetree
