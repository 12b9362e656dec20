// The bounding-volume figure: every format is written, one object keeps the
// theme's page size, a scene with many objects gets a taller page, the
// Czech theme changes the text, and wrong requests are InputErrors.
#include <cairo.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/render/volumes.hpp>

namespace scenetree::render {
namespace {

namespace fs = std::filesystem;

std::string temp_file(const std::string& name) {
  std::string file = "scenetree-volumes-";
  file += std::to_string(::getpid());
  file += "-";
  file += name;
  return (fs::temp_directory_path() / file).string();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

VolumeFigure figure_of(int count, bool single) {
  VolumeFigure figure;
  figure.title = "test";
  figure.single = single;
  for (int i = 0; i < count; ++i) {
    std::string id = "O";
    id += std::to_string(i);
    const double x = 3.0 * i;
    const Shape shape = i % 3 == 0   ? Shape{Polygon{{{x, 0}, {x + 2, 1}, {x + 1, 3}}}}
                        : i % 3 == 1 ? Shape{Circle{{x, 1}, 1}}
                                     : Shape{Segment{{x, 0}, {x + 2, 2}}};
    figure.objects.push_back(object_volumes({id, shape}, 8, {.rays = 100}));
  }
  return figure;
}

std::pair<int, int> png_size(const std::string& path) {
  cairo_surface_t* surface = cairo_image_surface_create_from_png(path.c_str());
  const std::pair<int, int> size{cairo_image_surface_get_width(surface),
                                 cairo_image_surface_get_height(surface)};
  cairo_surface_destroy(surface);
  return size;
}

TEST(RenderVolumes, WritesEveryFormat) {
  for (const bool single : {true, false}) {
    const VolumeFigure figure = figure_of(single ? 1 : 3, single);
    for (const char* ext : {"svg", "png", "pdf"}) {
      std::string name = single ? "one." : "all.";
      name += ext;
      const std::string path = temp_file(name);
      render_volumes(figure, Theme{}, path);
      const std::string bytes = read_file(path);
      EXPECT_GT(bytes.size(), 1000u) << path;
      if (std::string(ext) == "svg") {
        EXPECT_NE(bytes.find("<svg"), std::string::npos);
      } else if (std::string(ext) == "pdf") {
        EXPECT_EQ(bytes.rfind("%PDF-", 0), 0u);
      }
      fs::remove(path);
    }
  }
}

TEST(RenderVolumes, OneObjectKeepsThePageAndManyGrowIt) {
  const std::string one = temp_file("size-one.png");
  render_volumes(figure_of(1, true), Theme{}, one);
  EXPECT_EQ(png_size(one), (std::pair<int, int>{2048, 1152}));
  const std::string many = temp_file("size-many.png");
  render_volumes(figure_of(15, false), Theme{}, many);
  const auto size = png_size(many);
  EXPECT_EQ(size.first, 2048);
  EXPECT_GT(size.second, 1152);
  fs::remove(one);
  fs::remove(many);
}

TEST(RenderVolumes, CzechChangesTheText) {
  const std::string en = temp_file("en.svg");
  const std::string cs = temp_file("cs.svg");
  Theme czech;
  czech.language = "cs";
  render_volumes(figure_of(2, false), Theme{}, en);
  render_volumes(figure_of(2, false), czech, cs);
  EXPECT_NE(read_file(en), read_file(cs));
  fs::remove(en);
  fs::remove(cs);
}

TEST(RenderVolumes, RejectsAWrongExtensionAndNoObjects) {
  EXPECT_THROW(render_volumes(figure_of(1, true), Theme{}, temp_file("x.txt")), InputError);
  EXPECT_THROW(render_volumes(VolumeFigure{}, Theme{}, temp_file("x.svg")), InputError);
  EXPECT_FALSE(fs::exists(temp_file("x.svg")));
}

}  // namespace
}  // namespace scenetree::render
