// scenetree volumes SCENE [--object ID] [--rays N] [--k K] [-o OUT.json | -o FIG.(svg|pdf|png)]
// The five bounding volumes of every object (or of one), their areas,
// tightness and false-"maybe" rates: as a volumes@1 file (stdout without -o),
// or as a figure with the volumes drawn over the shapes and a table.
#include <algorithm>
#include <cctype>
#include <iostream>
#include <memory>

#include <scenetree/core/error.hpp>
#include <scenetree/core/volumes.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/io/volumes_io.hpp>
#include <scenetree/render/volumes.hpp>

#include "commands.hpp"
#include "common.hpp"

namespace scenetree::cli {
namespace {

struct VolumesOptions {
  std::string scene;
  std::string output;
  std::string object;
  int rays = 1000;
  int k = 8;
  ThemeArgs theme;
};

bool is_json_path(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return false;
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == "json";
}

int run_volumes(const VolumesOptions& options) {
  if (options.k % 2 != 0)
    throw InputError("--k", "",
                     "the k of a k-DOP is even (k/2 slabs), got " + std::to_string(options.k));
  const bool to_json = options.output.empty() || is_json_path(options.output);
  // A wrong extension is found before the work is done.
  if (!to_json) render::format_for_path(options.output);
  const render::Theme theme = options.theme.theme();
  const Scene scene = load_scene(options.scene);

  std::vector<SceneObject> objects = scene.objects;
  if (!options.object.empty()) {
    const int index = scene.find(options.object);
    if (index < 0) {
      std::string ids;
      for (const SceneObject& o : scene.objects) {
        if (!ids.empty()) ids += ", ";
        ids += o.id;
      }
      throw InputError("--object", "",
                       "no object " + io::quote(options.object) + " in " + options.scene +
                           (ids.empty() ? std::string(" (it has no objects)")
                                        : " (its objects are " + ids + ")"));
    }
    objects = {scene.objects[index]};
  }
  if (objects.empty()) throw InputError(options.scene, "/objects", "the scene has no objects");

  const MeasureOptions measure{.rays = options.rays};
  std::vector<ObjectVolumes> volumes;
  for (const SceneObject& object : objects) {
    volumes.push_back(object_volumes(object, options.k, measure));
    const VolumeMeasures& m = volumes.back().measures;
    if (m.rays < m.rays_requested)
      std::cerr << "scenetree: note: " << object.id << ": " << m.rays << " rays instead of "
                << m.rays_requested << " (the shape has too many edges for more)\n";
  }

  if (to_json) {
    io::write_json_file(io::volumes_to_json(volumes),
                        options.output.empty() ? "-" : options.output);
    return 0;
  }
  render::VolumeFigure figure;
  figure.title = scene.name;
  figure.objects = std::move(volumes);
  figure.single = !options.object.empty();
  render::render_volumes(figure, theme, options.output);
  return 0;
}

}  // namespace

Run register_volumes(CLI::App& app) {
  auto options = std::make_shared<VolumesOptions>();
  app.add_option("SCENE", options->scene, "A scene file")->required();
  app.add_option("-o,--output", options->output,
                 "OUT.json (the volumes file; stdout if none) or FIG.svg, FIG.pdf, FIG.png")
      ->check(non_empty_path());
  app.add_option("--object", options->object,
                 "Only this object (a figure: its shape with all five volumes, larger)");
  app.add_option("--rays", options->rays,
                 "Random rays for the false-\"maybe\" rate of the pre-tests (0: skip it)")
      ->check(CLI::Range(0, 1'000'000));
  app.add_option("--k", options->k, "The k of the k-DOP: an even number from 4 to 360")
      ->check(CLI::Range(4, 360));
  options->theme.add_to(app);
  return [options] { return run_volumes(*options); };
}

}  // namespace scenetree::cli
