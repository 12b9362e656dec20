// The five bounding volumes of a triangle, and the pre-test of a ray against
// each, as `scenetree volumes` computes them.
#include <cstdio>

#include <scenetree/core/volumes.hpp>

int main() {
  using namespace scenetree;
  const Shape triangle = Polygon{{{0, 0}, {4, 0}, {0, 3}}};
  const BoundingVolumes v = bounding_volumes(triangle);
  std::printf("circle r %.2f, aabb %.2f, obb %.2f, 8-dop %.2f, hull %.2f\n", v.circle.radius,
              v.aabb.width() * v.aabb.height(), v.obb.area(), v.kdop.area(), v.hull.area());
  // Every volume holds every corner of the triangle.
  for (const Vec2 p : {Vec2{0, 0}, Vec2{4, 0}, Vec2{0, 3}})
    if (!volume_contains(v.circle, p) || !volume_contains(v.aabb, p) ||
        !volume_contains(v.obb, p) || !volume_contains(v.kdop, p) || !volume_contains(v.hull, p))
      return 1;
  return 0;
}
