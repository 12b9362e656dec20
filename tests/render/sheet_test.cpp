// Task sheets: a PDF has the task page and one page per solution; SVG and
// PNG put the solutions beside the task; the task page never shows the
// answer (no cells unless given, the traversal's result not marked), the
// solution page does; the Czech sheet differs from the English one.
#include <cairo.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/render/sheet.hpp>
#include <scenetree/structures/kdtree.hpp>

#include "../support/test_dir.hpp"

namespace scenetree::render {
namespace {

namespace fs = std::filesystem;

// A temporary folder of the case's own.
class SheetDir : public scenetree::testing::TestDir {
 public:
  SheetDir() : TestDir("scenetree-sheet-") {}
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int page_objects(const std::string& pdf) {
  int count = 0;
  for (std::size_t at = pdf.find("/Type /Page"); at != std::string::npos;
       at = pdf.find("/Type /Page", at + 1))
    if (pdf.compare(at, 12, "/Type /Pages") != 0) ++count;
  return count;
}

Scene lecture_scene() {
  Scene scene;
  scene.name = "sheet";
  scene.bounds = {{0, 0}, {16, 10}};
  scene.bounds_given = true;
  scene.objects = {{"A", Rect{{1, 2.8}, {4, 5.5}}},
                   {"B", Rect{{12.5, 4}, {15, 5.5}}},
                   {"C", Polygon{{{6, 0.8}, {14.5, 0.5}, {13.8, 2.9}, {6, 2}}}},
                   {"D", Circle{{9, 8}, 1.5}}};
  scene.rays = {Ray{{0.5, 8}, {1, -0.5}}};
  return scene;
}

Sheet traversal_sheet() {
  const Scene scene = lecture_scene();
  const KdTree tree = KdTree::build(scene, {.max_depth = 4, .max_objects = 1});
  Sheet sheet;
  sheet.id = "T1";
  sheet.title = {"A traversal", "Průchod paprsku"};
  sheet.task = {"Simulate the traversal of the pictured ray: which body is hit first?",
                "Simulujte průchod zobrazeného paprsku: které těleso paprsek protne jako první?"};
  sheet.scene = scene;
  sheet.scene.rays.clear();
  sheet.ray = scene.rays[0];
  SheetSolution solution;
  solution.trace = record_trace(tree, StructureKind::kdtree, scene, scene.rays[0], {});
  sheet.solutions.push_back(solution);
  return sheet;
}

// Pixels of a PNG that differ from white.
int inked_pixels(const std::string& path) {
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS) << path;
  const int w = cairo_image_surface_get_width(image), h = cairo_image_surface_get_height(image);
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  int inked = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const unsigned char* p = data + y * stride + x * 4;
      if (p[0] < 240 || p[1] < 240 || p[2] < 240) ++inked;
    }
  cairo_surface_destroy(image);
  return inked;
}

TEST(Sheet, PdfHasTheTaskAndOnePagePerSolution) {
  SheetDir dir;
  Sheet sheet = traversal_sheet();
  const std::string one = dir.file("one.pdf");
  EXPECT_EQ(render_sheet(sheet, Theme{}, one), std::vector<std::string>{one});
  EXPECT_EQ(page_objects(slurp(one)), 2);
  // A second part (a build) adds a page.
  SheetSolution build;
  build.tree = KdTree::build(sheet.scene, {.max_depth = 4, .max_objects = 1}).to_model(sheet.scene);
  sheet.solutions.push_back(build);
  const std::string two = dir.file("two.pdf");
  render_sheet(sheet, Theme{}, two);
  EXPECT_EQ(page_objects(slurp(two)), 3);
}

TEST(Sheet, PngAndSvgWriteTheSolutionBeside) {
  SheetDir dir;
  Sheet sheet = traversal_sheet();
  SheetSolution build;
  build.tree = KdTree::build(sheet.scene, {.max_depth = 4, .max_objects = 1}).to_model(sheet.scene);
  sheet.solutions.push_back(build);
  const std::vector<std::string> png = render_sheet(sheet, Theme{}, dir.file("task.png"));
  ASSERT_EQ(png.size(), 3u);
  EXPECT_EQ(png[1], dir.file("task-solution.png"));
  EXPECT_EQ(png[2], dir.file("task-solution-2.png"));
  for (const std::string& p : png) EXPECT_GT(inked_pixels(p), 20000) << p;
  const std::vector<std::string> svg = render_sheet(sheet, Theme{}, dir.file("task.svg"));
  ASSERT_EQ(svg.size(), 3u);
  for (const std::string& p : svg) EXPECT_NE(slurp(p).find("<svg"), std::string::npos) << p;
}

TEST(Sheet, TheTaskPageHoldsLessThanTheSolution) {
  // The solution adds the cells, the tree, the table: more ink than the task.
  SheetDir dir;
  const std::vector<std::string> files =
      render_sheet(traversal_sheet(), Theme{}, dir.file("t.png"));
  ASSERT_EQ(files.size(), 2u);
  EXPECT_LT(inked_pixels(files[0]), inked_pixels(files[1]));
  // Given cells add ink to the task page.
  Sheet with_cells = traversal_sheet();
  with_cells.tree = with_cells.solutions[0].trace->tree;
  const std::vector<std::string> cells = render_sheet(with_cells, Theme{}, dir.file("c.png"));
  EXPECT_GT(inked_pixels(cells[0]), inked_pixels(files[0]));
}

TEST(Sheet, CzechDiffersFromEnglish) {
  SheetDir dir;
  Theme cs;
  cs.language = "cs";
  const auto en_files = render_sheet(traversal_sheet(), Theme{}, dir.file("en.svg"));
  const auto cs_files = render_sheet(traversal_sheet(), cs, dir.file("cs.svg"));
  ASSERT_EQ(en_files.size(), cs_files.size());
  for (std::size_t i = 0; i < en_files.size(); ++i)
    EXPECT_NE(slurp(en_files[i]), slurp(cs_files[i])) << i;
}

TEST(Sheet, SolutionPathsAndErrors) {
  EXPECT_EQ(solution_path("out/task.pdf", 0), "out/task-solution.pdf");
  EXPECT_EQ(solution_path("task.png", 2), "task-solution-3.png");
  SheetDir dir;
  EXPECT_THROW(render_sheet(traversal_sheet(), Theme{}, dir.file("task.gif")), InputError);
  EXPECT_THROW(render_sheet(traversal_sheet(), Theme{}, dir.file("missing/dir/task.pdf")),
               EnvironmentError);
  Theme zero;
  zero.width = 0;
  EXPECT_THROW(render_sheet(traversal_sheet(), zero, dir.file("z.pdf")), InputError);
}

}  // namespace
}  // namespace scenetree::render
