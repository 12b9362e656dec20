// Builds a kD-tree over two boxes and casts a ray: prints the id of the box hit.
#include <cstdio>

#include <scenetree/structures/kdtree.hpp>

int main() {
  using namespace scenetree;
  Scene scene;
  scene.objects = {{"near", Rect{{2, 0}, {3, 1}}}, {"far", Rect{{6, 0}, {7, 1}}}};
  scene.bounds = objects_bounds(scene.objects);
  const KdTree tree = KdTree::build(scene, {.max_depth = 4, .max_objects = 1});
  const TraversalResult r = tree.traverse(scene, Ray{{0, 0.5}, {1, 0}});
  if (!r.hit.hit()) return 1;
  std::printf("%s %.1f\n", scene.objects[r.hit.object].id.c_str(), r.hit.t);
  return scene.objects[r.hit.object].id == "near" && r.hit.t == 2 ? 0 : 1;
}
