// The benchmarks' workload: a large random scene of rectangles and random
// rays from fixed seeds, the same for every structure's benchmark
// (kdtree_bench.cpp, structures_bench.cpp). docs/performance.md describes it.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <scenetree/core/geometry.hpp>
#include <scenetree/core/scene.hpp>

namespace scenetree::bench {

constexpr double kDomainSize = 1000;  // the scene is [0, 1000] x [0, 1000]
constexpr double kMinRectSide = 0.5;  // rectangle sides are uniform in [0.5, 2.5]
constexpr double kMaxRectSide = 2.5;
constexpr double kAxisParallelShare = 0.10;  // rays along +x, -x, +y or -y
constexpr int kLargeSceneSize = 100'000;
constexpr int kRayCount = 100'000;
constexpr std::uint32_t kLargeSceneSeed = 20'250'101;
constexpr std::uint32_t kRaySeed = 20'250'103;

// A uniform double in [lo, hi) from the raw engine output: the standard fixes
// mt19937's sequence but not uniform_real_distribution's, so this keeps the
// workload the same with every standard library.
inline double uniform(std::mt19937& engine, double lo, double hi) {
  constexpr double kEngineRange = 4294967296.0;  // 2^32
  return lo + (hi - lo) * (static_cast<double>(engine()) / kEngineRange);
}

inline Scene make_rectangle_scene(int count, std::uint32_t seed) {
  std::mt19937 engine(seed);
  Scene scene;
  scene.name = "random-rectangles-";
  scene.name += std::to_string(count);
  scene.bounds = {{0, 0}, {kDomainSize, kDomainSize}};
  scene.bounds_given = true;
  scene.objects.reserve(count);
  for (int i = 0; i < count; ++i) {
    const double width = uniform(engine, kMinRectSide, kMaxRectSide);
    const double height = uniform(engine, kMinRectSide, kMaxRectSide);
    // Whole rectangles: the lower left corner is drawn so that they fit.
    const double x = uniform(engine, 0, kDomainSize - width);
    const double y = uniform(engine, 0, kDomainSize - height);
    // Appended, not "r" + ...: GCC 12 warns falsely (-Wrestrict) on that form.
    std::string id = "r";
    id += std::to_string(i);
    scene.objects.push_back({std::move(id), Rect{{x, y}, {x + width, y + height}}});
  }
  return scene;
}

inline std::vector<Ray> make_rays(int count, std::uint32_t seed) {
  std::mt19937 engine(seed);
  std::vector<Ray> rays;
  rays.reserve(count);
  for (int i = 0; i < count; ++i) {
    const Vec2 origin{uniform(engine, 0, kDomainSize), uniform(engine, 0, kDomainSize)};
    Vec2 direction;
    if (uniform(engine, 0, 1) < kAxisParallelShare) {
      // Axis-parallel rays take the traversals' d == 0 branches.
      constexpr Vec2 kAxisDirections[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      direction = kAxisDirections[static_cast<int>(uniform(engine, 0, 4))];
    } else {
      const double angle = uniform(engine, 0, 2 * std::numbers::pi);
      direction = {std::cos(angle), std::sin(angle)};
    }
    rays.push_back({origin, direction});
  }
  return rays;
}

}  // namespace scenetree::bench
