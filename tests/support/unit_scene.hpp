// Small hand-made scenes for the unit tests: named shapes in given bounds.
#pragma once

#include <string>
#include <vector>

#include <scenetree/core/scene.hpp>

namespace scenetree::testing {

struct Named {
  std::string id;
  Shape shape;
};

inline Scene make_scene(Rect bounds, const std::vector<Named>& objects) {
  Scene scene;
  scene.name = "unit";
  scene.bounds = bounds;
  scene.bounds_given = true;
  for (const Named& o : objects) scene.objects.push_back({o.id, o.shape});
  return scene;
}

}  // namespace scenetree::testing
