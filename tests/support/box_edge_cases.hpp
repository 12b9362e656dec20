// Boxes and rays on the edges of the slab test: zero-width and zero-height
// boxes, boxes sharing faces and corners on a lattice, rays along faces,
// through corners, from origins on faces, corners and on the lattice lines
// (where a kD-tree or a BVH splits), with -0.0 and +0.0 direction
// components, axis-parallel, diagonal and nearly parallel directions. Used
// by the property test of BoxBvh and by the benchmark's gate.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <scenetree/core/geometry.hpp>

namespace scenetree::testing {

struct BoxCase {
  std::vector<Rect> boxes;
  std::vector<Ray> rays;
};

inline BoxCase make_box_edge_cases(std::uint32_t seed, int box_count, int ray_count) {
  std::mt19937 engine(seed);
  const auto pick = [&](int n) { return static_cast<int>(engine() % static_cast<unsigned>(n)); };
  // A coarse lattice, so that faces, corners and split planes coincide often.
  constexpr int kLattice = 16;
  const auto coordinate = [&] { return static_cast<double>(pick(kLattice + 1)); };
  BoxCase out;
  for (int i = 0; i < box_count; ++i) {
    double x0 = coordinate();
    double y0 = coordinate();
    double x1 = x0 + static_cast<double>(pick(4));  // 0: zero width
    double y1 = y0 + static_cast<double>(pick(4));  // 0: zero height
    if (pick(8) == 0) {  // off the lattice: the float rounding of a node's box
      x0 += 0.1;
      x1 += 0.1 + 1e-9;
    }
    out.boxes.push_back(Rect{{x0, y0}, {x1, y1}});
  }
  const double kDirections[][2] = {{1, 0},    {-1, 0},   {0, 1},      {0, -1},      {0.0, -0.0},
                                   {-0.0, 1}, {1, -0.0}, {-1, -0.0},  {-0.0, -1},   {1, 1},
                                   {-1, 1},   {1, -1},   {-1, -1},    {1, 1e-300},  {1e-300, -1},
                                   {3, 1},    {-1, 2},   {1, 5e-324}, {-5e-324, 1}, {0.6, -0.8}};
  constexpr int kDirectionCount = sizeof kDirections / sizeof kDirections[0];
  for (int i = 0; i < ray_count; ++i) {
    Vec2 origin;
    switch (pick(4)) {
      case 0: {  // a corner of a box
        const Rect& b = out.boxes[pick(box_count)];
        origin = {pick(2) ? b.min.x : b.max.x, pick(2) ? b.min.y : b.max.y};
        break;
      }
      case 1: {  // on a face of a box
        const Rect& b = out.boxes[pick(box_count)];
        const double s = (engine() % 1024) / 1024.0;
        origin = pick(2) ? Vec2{b.min.x, b.min.y + s * (b.max.y - b.min.y)}
                         : Vec2{b.min.x + s * (b.max.x - b.min.x), b.max.y};
        break;
      }
      case 2:  // a lattice point, also outside the boxes' range
        origin = {coordinate() * 1.25 - 2, coordinate() * 1.25 - 2};
        break;
      default:  // anywhere
        origin = {(engine() % 100000) / 5000.0 - 2, (engine() % 100000) / 5000.0 - 2};
        break;
    }
    const double* d = kDirections[pick(kDirectionCount)];
    out.rays.push_back({origin, {d[0], d[1]}});
  }
  return out;
}

}  // namespace scenetree::testing
