// The renderer draws a structure it was never told of: the tests' strip
// (tests/unit/strip.hpp), registered at run time, drawn as a tree and as the
// steps of its traversal, through the facts of its registry entry.
#include <cairo.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include <scenetree/render/render.hpp>
#include <scenetree/structures/registry.hpp>

#include "../unit/strip.hpp"

namespace scenetree::render {
namespace {

namespace fs = std::filesystem;

// The size of a PNG and whether anything but the background is drawn.
struct Png {
  int width = 0;
  int height = 0;
  bool drawn = false;
};

Png read_png(const std::string& path) {
  Png png;
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(image) == CAIRO_STATUS_SUCCESS) {
    png.width = cairo_image_surface_get_width(image);
    png.height = cairo_image_surface_get_height(image);
    const int stride = cairo_image_surface_get_stride(image);
    const unsigned char* data = cairo_image_surface_get_data(image);
    for (int y = 0; y < png.height && !png.drawn; ++y)
      for (int x = 0; x < png.width && !png.drawn; ++x)
        png.drawn =
            (reinterpret_cast<const std::uint32_t*>(data + y * stride)[x] & 0xffffffu) != 0xffffffu;
  }
  cairo_surface_destroy(image);
  return png;
}

TEST(StripRender, DrawsTheTreeAndEveryStepOfItsTrace) {
  const fs::path dir =
      fs::temp_directory_path() / ("scenetree-strip-render-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  Scene scene;
  scene.name = "strips";
  scene.bounds = Rect{{0, 0}, {16, 10}};
  scene.bounds_given = true;
  scene.objects = {{"A", Rect{{1, 1}, {3, 4}}}, {"B", Circle{{11, 6}, 1.5}}};
  scene.rays = {Ray{{0, 2}, {1, 0.35}}};
  const Structure strip = build_structure(testing::strip_kind(), scene, {.nx = 4});

  const std::string tree_png = (dir / "tree.png").string();
  render_tree(scene, strip.to_model(scene), Theme{}, tree_png);
  const Png tree = read_png(tree_png);
  EXPECT_GT(tree.width, 0);
  EXPECT_TRUE(tree.drawn);

  const Trace trace = strip.trace(scene, scene.rays[0], {.mode = TraversalMode::exact});
  for (int step = 0; step < static_cast<int>(trace.steps.size()); ++step) {
    std::string name = "step-";  // appended: GCC 12 warns falsely on "step-" + string
    name += std::to_string(step);
    name += ".png";
    const std::string path = (dir / name).string();
    render_step(trace, step, Theme{}, path);
    EXPECT_TRUE(read_png(path).drawn) << "step " << step;
  }
  render_trace_pdf(trace, Theme{}, (dir / "trace.pdf").string());
  EXPECT_GT(fs::file_size(dir / "trace.pdf"), 0u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace scenetree::render
