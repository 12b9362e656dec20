// A shared library built on scenetree::core: the id of the box a ray hits first.
#include <string>

#include <scenetree/structures/bvh.hpp>

extern "C" int nearest_box(double ox, double oy, double dx, double dy) {
  using namespace scenetree;
  Scene scene;
  scene.objects = {{"0", Rect{{2, 0}, {3, 1}}}, {"1", Rect{{6, 0}, {7, 1}}}};
  scene.bounds = objects_bounds(scene.objects);
  const Bvh bvh = Bvh::build(scene, {});
  const TraversalResult r = bvh.traverse(scene, Ray{{ox, oy}, {dx, dy}});
  return r.hit.hit() ? std::stoi(scene.objects[r.hit.object].id) : -1;
}
