// BoxBvh's closest hit equals brute force's to the bit (the same t, and a
// box that clip_ray hits at that t) on the slab test's edge cases and on
// random scenes, for several leaf sizes, with and without a
// t_max; every node's float box holds its boxes; the recording tracer sees
// the same answer and counts as the untraced query.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string_view>
#include <thread>
#include <vector>

#include <scenetree/core/geometry.hpp>
#include <scenetree/structures/box_bvh.hpp>

#include "support/box_edge_cases.hpp"

namespace scenetree {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

BoxHit brute_force(const std::vector<Rect>& boxes, const Ray& ray, double t_max) {
  BoxHit best;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const auto in = clip_ray(ray, boxes[i]);
    if (in && in->t_enter <= t_max && (!best.hit() || in->t_enter < best.t))
      best = {static_cast<int>(i), in->t_enter};
  }
  return best;
}

// Every child box holds what is below it: its node's children's boxes or
// its leaf boxes, each float leaf box holds its box, and every box is in
// exactly one leaf.
void expect_nodes_hold_boxes(const BoxBvh& bvh, const std::vector<Rect>& boxes) {
  const auto holds = [](const BoxBvh::Node& n, int k, double lx, double ly, double hx, double hy) {
    return n.bound[BoxBvh::kLoX][k] <= lx && n.bound[BoxBvh::kLoY][k] <= ly &&
           n.bound[BoxBvh::kHiX][k] >= hx && n.bound[BoxBvh::kHiY][k] >= hy;
  };
  std::vector<int> seen(boxes.size(), 0);
  std::vector<int> parents(bvh.nodes().size(), 0);
  for (std::size_t i = 0; i < bvh.nodes().size(); ++i) {
    const BoxBvh::Node& n = bvh.nodes()[i];
    for (int k = 0; k < BoxBvh::kWidth; ++k) {
      const std::int32_t link = n.link[k];
      if (BoxBvh::is_leaf(link)) {
        const std::int32_t first = BoxBvh::leaf_first(link);
        for (std::int32_t j = first; j < first + BoxBvh::leaf_count(link); ++j) {
          const BoxBvh::LeafBox& b = bvh.leaf_boxes()[static_cast<std::size_t>(j)];
          ASSERT_TRUE(holds(n, k, b.lo[0], b.lo[1], b.hi[0], b.hi[1]));
          const Rect& exact = boxes[static_cast<std::size_t>(b.id)];
          ASSERT_TRUE(b.lo[0] <= exact.min.x && b.lo[1] <= exact.min.y && b.hi[0] >= exact.max.x &&
                      b.hi[1] >= exact.max.y);
          ++seen[static_cast<std::size_t>(b.id)];
        }
        continue;
      }
      // Depth first: a child comes after its parent.
      ASSERT_GT(static_cast<std::size_t>(link), i);
      ASSERT_LT(static_cast<std::size_t>(link), bvh.nodes().size());
      ++parents[static_cast<std::size_t>(link)];
      const BoxBvh::Node& kid = bvh.nodes()[static_cast<std::size_t>(link)];
      for (int c = 0; c < BoxBvh::kWidth; ++c) {
        if (!(kid.bound[BoxBvh::kLoX][c] <= kid.bound[BoxBvh::kHiX][c])) continue;  // unused
        ASSERT_TRUE(holds(n, k, kid.bound[BoxBvh::kLoX][c], kid.bound[BoxBvh::kLoY][c],
                          kid.bound[BoxBvh::kHiX][c], kid.bound[BoxBvh::kHiY][c]));
      }
    }
  }
  for (std::size_t i = 1; i < parents.size(); ++i) ASSERT_EQ(parents[i], 1) << "node " << i;
  for (std::size_t i = 0; i < boxes.size(); ++i) ASSERT_EQ(seen[i], 1) << "box " << i;
  EXPECT_EQ(bvh.leaf_boxes().size(), boxes.size());
  ASSERT_LE(bvh.stack_bound(), 3 * static_cast<std::size_t>(bvh.depth()) + 1);
}

void expect_matches(const std::vector<Rect>& boxes, const std::vector<Ray>& rays,
                    const BoxBvhBuildOptions& options, double t_max, int& hits) {
  const BoxBvh bvh = BoxBvh::build(boxes, options);
  expect_nodes_hold_boxes(bvh, boxes);
  for (const Ray& ray : rays) {
    const BoxHit truth = brute_force(boxes, ray, t_max);
    BoxQueryStats stats;
    const BoxHit hit = bvh.closest_hit(boxes, ray, t_max, stats);
    // The build of the untraced query chosen for this CPU (AVX2 or the
    // baseline) gives what this file's baseline instance of it gives.
    NullTracer null_tracer;
    BoxQueryStats inline_stats;
    const BoxHit inline_hit = bvh.closest_hit(boxes, ray, t_max, inline_stats, null_tracer);
    ASSERT_EQ(inline_hit.box, hit.box);
    ASSERT_EQ(inline_hit.t, hit.t);
    ASSERT_EQ(inline_stats.nodes_visited, stats.nodes_visited);
    ASSERT_EQ(inline_stats.boxes_tested, stats.boxes_tested);
    ASSERT_EQ(inline_stats.exact_tests, stats.exact_tests);
    ASSERT_EQ(hit.hit(), truth.hit()) << "ray (" << ray.origin.x << ", " << ray.origin.y << ") ("
                                      << ray.direction.x << ", " << ray.direction.y << ")";
    if (!hit.hit()) continue;
    ++hits;
    ASSERT_EQ(hit.t, truth.t);
    const auto in = clip_ray(ray, boxes[hit.box]);
    ASSERT_TRUE(in.has_value());
    ASSERT_EQ(in->t_enter, truth.t);

    BoxBvhRecorder recorder;
    BoxQueryStats traced_stats;
    const BoxHit traced = bvh.closest_hit(boxes, ray, t_max, traced_stats, recorder);
    ASSERT_EQ(traced.box, hit.box);
    ASSERT_EQ(traced_stats.nodes_visited, stats.nodes_visited);
    ASSERT_EQ(traced_stats.boxes_tested, stats.boxes_tested);
    ASSERT_EQ(
        recorder.steps.size(),
        static_cast<std::size_t>(stats.nodes_visited - stats.leaves_visited + stats.boxes_tested));
  }
}

TEST(BoxBvhBruteForce, EdgeCasesMatchToTheBit) {
  int hits = 0;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    const testing::BoxCase c =
        testing::make_box_edge_cases(seed, 1 + static_cast<int>(seed % 40), 300);
    for (const int leaf : {1, 2, 4, 8, 15}) {
      const BoxBvhBuildOptions options{.max_leaf_boxes = leaf};
      expect_matches(c.boxes, c.rays, options, kInfinity, hits);
      expect_matches(c.boxes, c.rays, options, 2.5, hits);
      expect_matches(c.boxes, c.rays, options, 0, hits);
    }
  }
  EXPECT_GT(hits, 10000);  // the set is not vacuous
}

TEST(BoxBvhBruteForce, RandomScenesMatchToTheBit) {
  std::mt19937 engine(7);
  std::uniform_real_distribution<double> unit(0, 1);
  int hits = 0;
  for (int scene = 0; scene < 40; ++scene) {
    const int n = 1 + scene * 25;
    std::vector<Rect> boxes;
    for (int i = 0; i < n; ++i) {
      const double x = unit(engine) * 100;
      const double y = unit(engine) * 100;
      const double w = scene % 3 == 0 ? unit(engine) * 40 : unit(engine) * 4;
      const double h = scene % 5 == 0 ? w / 100 : unit(engine) * 4;
      boxes.push_back(Rect{{x, y}, {x + w, y + h}});
    }
    std::vector<Ray> rays;
    for (int i = 0; i < 400; ++i) {
      const double angle = unit(engine) * 6.283185307179586;
      Vec2 origin{unit(engine) * 120 - 10, unit(engine) * 120 - 10};
      if (i % 4 == 0) origin = boxes[i % n].center();  // inside a box
      Vec2 direction{std::cos(angle), std::sin(angle)};
      if (i % 10 == 0) direction = i % 20 == 0 ? Vec2{-0.0, 1} : Vec2{1, 0};
      rays.push_back({origin, direction});
    }
    expect_matches(boxes, rays, {.max_leaf_boxes = 1 + scene % 6}, kInfinity, hits);
    expect_matches(boxes, rays, {}, 5, hits);
  }
  EXPECT_GT(hits, 5000);
}

// Rays aimed exactly at box corners from random origins: where the ray only
// grazes the corner, t_near and t_far are equal in exact arithmetic and the
// node test's products differ from clip_ray's quotients by an ulp either
// way; without the padded far distance such a box is lost.
TEST(BoxBvhBruteForce, RaysThroughCornersMatchToTheBit) {
  std::mt19937 engine(11);
  std::uniform_real_distribution<double> unit(0, 1);
  int hits = 0;
  for (int scene = 0; scene < 30; ++scene) {
    // Corners exact in float, so that the float boxes add no slack.
    const auto exact = [&](double scale) { return std::round(unit(engine) * scale * 1024) / 1024; };
    std::vector<Rect> boxes;
    for (int i = 0; i < 64; ++i) {
      const double x = exact(50);
      const double y = exact(50);
      boxes.push_back(Rect{{x, y}, {x + 0.125 + exact(1), y + 0.125 + exact(1)}});
    }
    std::vector<Ray> rays;
    for (int i = 0; i < 2000; ++i) {
      const Rect& b = boxes[engine() % boxes.size()];
      const Vec2 corner{engine() % 2 ? b.min.x : b.max.x, engine() % 2 ? b.min.y : b.max.y};
      const Vec2 origin{unit(engine) * 70 - 10, unit(engine) * 70 - 10};  // any double
      rays.push_back({origin, corner - origin});  // not normalised: t = 1 at the corner
    }
    // One box per leaf, so that the leaf's node box is the box itself (in float).
    expect_matches(boxes, rays, {.max_leaf_boxes = 1}, kInfinity, hits);
    expect_matches(boxes, rays, {}, 1.0, hits);
  }
  EXPECT_GT(hits, 30000);
}

// Where a product (bound - origin) / d would overflow, or 1 / d does, the
// slab test leaves the axis free: far-flung boxes (up to 1e306) with rays
// whose components are tiny (1e-300, subnormal) or zero of either sign.
TEST(BoxBvhBruteForce, HugeScenesAndTinyDirectionsMatchToTheBit) {
  std::mt19937 engine(23);
  std::uniform_real_distribution<double> unit(-1, 1);
  const double scales[] = {1, 1e150, 1e306};
  const double tiny[] = {0.0, -0.0, 1e-300, -1e-300, 5e-324, -5e-324, 1e-310};
  int hits = 0;
  for (const double scale : scales) {
    std::vector<Rect> boxes;
    for (int i = 0; i < 200; ++i) {
      const double x = unit(engine) * scale;
      const double y = unit(engine) * scale;
      const double w = (unit(engine) + 1) * scale / 20;
      const double h = i % 3 == 0 ? 0 : (unit(engine) + 1) * scale / 20;
      boxes.push_back(Rect{{x, y}, {x + w, y + h}});
    }
    std::vector<Ray> rays;
    for (int i = 0; i < 3000; ++i) {
      const Rect& b = boxes[engine() % boxes.size()];
      Vec2 origin{unit(engine) * scale, unit(engine) * scale};
      if (i % 3 == 0) origin = {b.min.x, unit(engine) * scale};  // on a box's face
      const double small = tiny[engine() % std::size(tiny)];
      const double big = unit(engine) < 0 ? -1.0 : 1.0;
      const Vec2 direction = i % 2 ? Vec2{small, big} : Vec2{big, small};
      rays.push_back({origin, direction});
    }
    for (const int leaf : {1, 8})
      expect_matches(boxes, rays, {.max_leaf_boxes = leaf}, kInfinity, hits);
  }
  EXPECT_GT(hits, 2000);
}

TEST(BoxBvhBruteForce, QueryBuildIsNamed) {
  const std::string_view build = BoxBvh::query_build();
  EXPECT_TRUE(build == "baseline" || build == "avx2-fma") << build;
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  EXPECT_EQ(build == "avx2-fma", __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"));
#endif
}

TEST(BoxBvhBruteForce, EmptyAndSingle) {
  const BoxBvh empty = BoxBvh::build({});
  EXPECT_FALSE(empty.closest_hit({}, {{0, 0}, {1, 0}}).hit());
  const std::vector<Rect> one{Rect{{1, -1}, {1, 1}}};  // zero width
  const BoxBvh bvh = BoxBvh::build(one);
  const BoxHit hit = bvh.closest_hit(one, {{0, 0}, {1, -0.0}});
  ASSERT_TRUE(hit.hit());
  EXPECT_EQ(hit.t, 1.0);
  EXPECT_FALSE(bvh.closest_hit(one, {{0, 0}, {1, 0}}, 0.5).hit());
  EXPECT_FALSE(bvh.closest_hit(one, {{0, 2}, {1, 0}}).hit());
}

// The build keeps its scratch arrays per thread for small builds: a build
// after a larger one, or beside one on another thread, is the tree a build
// alone makes (the same nodes and leaf boxes, byte for byte), and every
// float leaf box is its box rounded outwards by one float step at most.
bool same_tree(const BoxBvh& a, const BoxBvh& b) {
  const auto bytes_equal = [](const auto& x, const auto& y) {
    return x.size() == y.size() &&
           std::memcmp(x.data(), y.data(), x.size() * sizeof(x.front())) == 0;
  };
  return bytes_equal(a.nodes(), b.nodes()) && bytes_equal(a.leaf_boxes(), b.leaf_boxes()) &&
         a.depth() == b.depth();
}

TEST(BoxBvhBuild, ScratchReuseAndThreadsGiveTheSameTree) {
  std::mt19937 engine(41);
  std::uniform_real_distribution<double> at(-500, 500);
  std::uniform_real_distribution<double> side(0.01, 9);
  const auto scene = [&](int n) {
    std::vector<Rect> boxes;
    for (int i = 0; i < n; ++i) {
      const double x = at(engine);
      const double y = at(engine);
      boxes.push_back(Rect{{x, y}, {x + side(engine), y + side(engine)}});
    }
    return boxes;
  };
  const std::vector<Rect> small = scene(300);
  const std::vector<Rect> large = scene(9000);
  const BoxBvh small_first = BoxBvh::build(small);
  const BoxBvh large_first = BoxBvh::build(large);
  EXPECT_TRUE(same_tree(BoxBvh::build(small), small_first));  // after a larger build
  EXPECT_TRUE(same_tree(BoxBvh::build(large), large_first));
  BoxBvh small_there;
  BoxBvh large_there;
  std::thread other([&] {
    small_there = BoxBvh::build(small);
    large_there = BoxBvh::build(large);
  });
  BoxBvh large_here = BoxBvh::build(large);
  other.join();
  EXPECT_TRUE(same_tree(small_there, small_first));
  EXPECT_TRUE(same_tree(large_there, large_first));
  EXPECT_TRUE(same_tree(large_here, large_first));
  for (const BoxBvh::LeafBox& b : large_first.leaf_boxes()) {
    const Rect& exact = large[static_cast<std::size_t>(b.id)];
    const double bound[4] = {exact.min.x, exact.min.y, exact.max.x, exact.max.y};
    const float rounded[4] = {b.lo[0], b.lo[1], b.hi[0], b.hi[1]};
    for (int k = 0; k < 4; ++k) {
      const bool below = k < 2;
      ASSERT_TRUE(below ? rounded[k] <= bound[k] : rounded[k] >= bound[k]);
      constexpr float kFloatInfinity = std::numeric_limits<float>::infinity();
      const float inward = std::nextafter(rounded[k], below ? kFloatInfinity : -kFloatInfinity);
      ASSERT_TRUE(below ? inward > bound[k] : inward < bound[k]) << bound[k];  // the tightest
    }
  }
}

}  // namespace
}  // namespace scenetree
