// Scene-graph task sheets, checked on the pictures: every page of every
// scene-graph exercise has ink in both languages; the task page of a build
// or pointer exercise pictures the shapes in their resolved fill and no
// diagram, its solution page the diagram; the order task pictures the
// diagram without the evaluation table, which its solution pages hold; a
// long evaluation continues on more pages at a legible size.
#include <cairo.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include <scenetree/core/error.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/render/scenegraph.hpp>
#include <scenetree/scenegraph/evaluation.hpp>

#include "../support/test_dir.hpp"

namespace scenetree::render {
namespace {

namespace fs = std::filesystem;

// A temporary folder of the case's own.
class SheetDir : public scenetree::testing::TestDir {
 public:
  SheetDir() : TestDir("scenetree-sgsheet-") {}
};

struct Rgb8 {
  int r = 0, g = 0, b = 0;
};

Rgb8 hex(const std::string& text) {
  const auto v = static_cast<std::uint32_t>(std::stoul(text.substr(1), nullptr, 16));
  return {static_cast<int>((v >> 16) & 0xff), static_cast<int>((v >> 8) & 0xff),
          static_cast<int>(v & 0xff)};
}

// `top` drawn with `alpha` over `under`, as cairo paints a translucent fill.
Rgb8 over(Rgb8 top, double alpha, Rgb8 under) {
  auto c = [&](int t, int u) { return static_cast<int>(std::lround(t * alpha + u * (1 - alpha))); };
  return {c(top.r, under.r), c(top.g, under.g), c(top.b, under.b)};
}

// A PNG's pixels, read with cairo.
class Image {
 public:
  explicit Image(const std::string& path) {
    surface_ = cairo_image_surface_create_from_png(path.c_str());
    EXPECT_EQ(cairo_surface_status(surface_), CAIRO_STATUS_SUCCESS) << path;
    cairo_surface_flush(surface_);
    width_ = cairo_image_surface_get_width(surface_);
    height_ = cairo_image_surface_get_height(surface_);
    stride_ = cairo_image_surface_get_stride(surface_);
    data_ = cairo_image_surface_get_data(surface_);
  }
  ~Image() { cairo_surface_destroy(surface_); }
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  Rgb8 at(int x, int y) const {
    const std::uint32_t p = reinterpret_cast<const std::uint32_t*>(data_ + y * stride_)[x];
    return {static_cast<int>((p >> 16) & 0xff), static_cast<int>((p >> 8) & 0xff),
            static_cast<int>(p & 0xff)};
  }
  long pixels() const { return static_cast<long>(width()) * height(); }

  // Pixels within `tolerance` of `colour` in every channel.
  long count(Rgb8 colour, int tolerance) const {
    long n = 0;
    for (int y = 0; y < height(); ++y)
      for (int x = 0; x < width(); ++x) n += near(at(x, y), colour, tolerance);
    return n;
  }
  // The share of pixels that are not the page's white background.
  double ink() const {
    return 1.0 - static_cast<double>(count({255, 255, 255}, 6)) / static_cast<double>(pixels());
  }

  static bool near(Rgb8 a, Rgb8 b, int tolerance) {
    return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance &&
           std::abs(a.b - b.b) <= tolerance;
  }

 private:
  cairo_surface_t* surface_ = nullptr;
  int width_ = 0;
  int height_ = 0;
  int stride_ = 0;
  const unsigned char* data_ = nullptr;
};

// Every scene-graph exercise of exercises/, by its kind (new ones included).
std::vector<io::Exercise> scenegraph_exercises() {
  std::vector<io::Exercise> out;
  for (const auto& entry : fs::directory_iterator(fs::path(SCENETREE_SOURCE_DIR) / "exercises")) {
    const fs::path& p = entry.path();
    if (p.extension() != ".json" || p.filename() == "catalogue.json") continue;
    io::Exercise ex = io::read_exercise(p.string());
    if (io::is_scenegraph_kind(ex.kind)) out.push_back(std::move(ex));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
}

SceneGraphSheet sheet_of(const io::Exercise& ex) {
  SceneGraphSheet sheet;
  sheet.id = ex.id;
  sheet.title = ex.title;
  sheet.task = ex.task;
  sheet.task_kind = scenegraph_task_of(ex.kind);
  sheet.graph = *ex.graph;
  return sheet;
}

Theme theme_in(const std::string& language) {
  Theme theme;
  theme.language = language;
  return theme;
}

// The diagram's node fills (scenegraph_view.cpp), none of which a task
// picture of shapes uses.
const Rgb8 kTransformFill = hex("#d4eaf7");
const Rgb8 kShapeNodeFill = hex("#c9eee1");
const Rgb8 kPropertyFill = hex("#fbe6c0");
// The scene panel's paper, under the shapes' 0.9-opaque fills.
const Rgb8 kScenePaper = hex("#fbfbfb");

// The evaluation table's header row: the stack colour lightened (sheet_page.cpp).
Rgb8 table_header(const Theme& theme) {
  return over(hex(theme.stack_marker), 0.15, {255, 255, 255});
}

// A fill as the scene panel paints it.
Rgb8 painted_fill(const Drawable& d, const Theme& theme) {
  const std::string fill =
      d.appearance.fill ? colour_hex(*d.appearance.fill, theme.object_fill) : theme.object_fill;
  return over(hex(fill), 0.9, kScenePaper);
}

TEST(SceneGraphSheet, EveryPageOfEveryExerciseHasInk) {
  const SheetDir dir;
  const std::vector<io::Exercise> exercises = scenegraph_exercises();
  ASSERT_GE(exercises.size(), 11u);
  double least = 1;
  for (const io::Exercise& ex : exercises) {
    std::string task_en;
    for (const std::string language : {"en", "cs"}) {
      const std::string path = dir.file(ex.id + "-" + language + ".png");
      const std::vector<std::string> pages =
          render_scenegraph_sheet(sheet_of(ex), theme_in(language), path);
      ASSERT_GE(pages.size(), 2u) << ex.id;
      EXPECT_EQ(pages.front(), path);
      for (const std::string& page : pages) {
        const double ink = Image(page).ink();
        least = std::min(least, ink);
        // Real pages have 5.6 % or more; the blank pages this replaced had
        // 0 % (a solution) and 1 to 1.5 % (a task: the heading and the text).
        EXPECT_GT(ink, 0.025) << page;
      }
      std::ifstream in(path, std::ios::binary);
      const std::string bytes{std::istreambuf_iterator<char>(in), {}};
      if (language == "en")
        task_en = bytes;
      else
        EXPECT_NE(bytes, task_en) << ex.id << ": the Czech task page is the English one";
    }
  }
  std::cout << "least ink on a page: " << least * 100 << " %\n";
}

TEST(SceneGraphSheet, TheTaskPicturesTheShapesAndTheSolutionTheDiagram) {
  const SheetDir dir;
  for (const io::Exercise& ex : scenegraph_exercises()) {
    if (scenegraph_task_of(ex.kind) == SceneGraphTask::order) continue;
    const Theme theme;
    const std::vector<std::string> pages =
        render_scenegraph_sheet(sheet_of(ex), theme, dir.file(ex.id + ".png"));
    ASSERT_EQ(pages.size(), 2u) << ex.id;
    const Image task(pages[0]);
    const Image solution(pages[1]);
    // Every resolved fill is on the task page, in more than a sliver; a
    // segment has no inside, its line is drawn in the stroke.
    std::set<std::string> seen;
    for (const Drawable& d : evaluate(*ex.graph).drawables) {
      if (std::holds_alternative<Segment>(ex.graph->node(d.node).shape)) {
        const std::string stroke = colour_hex(d.appearance.stroke.value_or(""), "");
        if (stroke.empty() || !seen.insert("stroke " + stroke).second) continue;
        EXPECT_GT(task.count(hex(stroke), 4), 300) << ex.id << ": stroke " << stroke;
        continue;
      }
      const std::string fill = d.appearance.fill.value_or(theme.object_fill);
      if (!seen.insert(fill).second) continue;
      EXPECT_GT(task.count(painted_fill(d, theme), 4), 2000) << ex.id << ": fill " << fill;
    }
    // No diagram on the task page: a node is thousands of pixels, the few
    // here are the light edges of blue shapes on the paper.
    for (const Rgb8& node : {kTransformFill, kShapeNodeFill, kPropertyFill})
      EXPECT_LT(task.count(node, 3), 1000) << ex.id << ": a diagram node's colour on the task";
    EXPECT_GT(solution.count(kTransformFill, 3), 2000) << ex.id;
    EXPECT_GT(solution.count(kShapeNodeFill, 3), 2000) << ex.id;
  }
}

TEST(SceneGraphSheet, TheOrderTaskPicturesTheGraphAndNotItsEvaluation) {
  const SheetDir dir;
  for (const io::Exercise& ex : scenegraph_exercises()) {
    if (scenegraph_task_of(ex.kind) != SceneGraphTask::order) continue;
    for (const std::string language : {"en", "cs"}) {
      const Theme theme = theme_in(language);
      const std::vector<std::string> pages =
          render_scenegraph_sheet(sheet_of(ex), theme, dir.file(ex.id + "-" + language + ".png"));
      ASSERT_GE(pages.size(), 3u) << ex.id;
      const Image task(pages[0]);
      EXPECT_GT(task.count(kTransformFill, 3), 2000) << ex.id;
      EXPECT_GT(task.count(kShapeNodeFill, 3), 2000) << ex.id;
      EXPECT_GT(task.count(kPropertyFill, 3), 2000) << ex.id;
      // The table's header row is a band across the page; none on the task.
      EXPECT_LT(task.count(table_header(theme), 1), 100) << ex.id;
      // No drawn shape either (the evaluated scene is part of the answer):
      // its coloured fills, that is; greys are also the diagram's lines.
      for (const Drawable& d : evaluate(*ex.graph).drawables) {
        const Rgb8 fill = painted_fill(d, theme);
        if (std::max({fill.r, fill.g, fill.b}) - std::min({fill.r, fill.g, fill.b}) < 30) continue;
        EXPECT_LT(task.count(fill, 4), 300) << ex.id;
      }
      for (std::size_t i = 2; i < pages.size(); ++i)
        EXPECT_GT(Image(pages[i]).count(table_header(theme), 1), 10000) << pages[i];
    }
  }
}

// The height in pixels of a row of the table: the longest run of the
// striped rows' grey down any column of the page's left half (text cuts
// the runs at other columns short).
int stripe_height(const Image& image, Rgb8 stripe) {
  int longest = 0;
  for (int x = 0; x < image.width() / 2; x += 3) {
    int run = 0;
    for (int y = 0; y < image.height(); ++y) {
      run = Image::near(image.at(x, y), stripe, 1) ? run + 1 : 0;
      longest = std::max(longest, run);
    }
  }
  return longest;
}

TEST(SceneGraphSheet, ALongEvaluationContinuesLegiblyOnMorePages) {
  // 60 shapes under one transform: 124 steps, more than one page holds at 10 pt.
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group("root"));
  const int t = b.add(root, GraphNode::make_transform(Transform::translation({1, 0}), "T"));
  for (int i = 0; i < 60; ++i) {
    std::string id = "S";  // appended: GCC 12 warns of "S" + ... falsely (-Wrestrict)
    id += std::to_string(i);
    b.add(t, GraphNode::make_shape(Rect{{1.0 * i, 0}, {1.0 * i + 0.5, 1}}, id));
  }
  SceneGraphSheet sheet;
  sheet.id = "L1";
  sheet.title = {"Long", "Dlouhé"};
  sheet.task = {"Describe the evaluation.", "Popište vyhodnocení."};
  sheet.task_kind = SceneGraphTask::order;
  sheet.graph = b.build();
  const SheetDir dir;
  const Theme theme;
  const std::vector<std::string> pages = render_scenegraph_sheet(sheet, theme, dir.file("l1.png"));
  ASSERT_GE(pages.size(), 2u + 3u);  // the task, the overview, the table on 3 pages or more
  // Rows of 10 pt type or more: a row is 1.3 lines, a line 1.1 times the
  // type's size at least (DejaVu Sans: 1.16).
  const Rgb8 stripe = over(hex(theme.text), 0.05, {255, 255, 255});
  for (std::size_t i = 2; i < pages.size(); ++i) {
    const Image page(pages[i]);
    EXPECT_GT(page.count(table_header(theme), 1), 10000) << pages[i];
    const int row = stripe_height(page, stripe);
    std::cout << pages[i] << ": rows " << row / kPngScale << " pt\n";
    EXPECT_GE(row, kPngScale * 1.3 * 10 * 1.1 - 2) << pages[i];
  }
  // The PDF holds the same pages.
  const std::string pdf = dir.file("l1.pdf");
  EXPECT_EQ(render_scenegraph_sheet(sheet, theme, pdf), std::vector<std::string>{pdf});
  std::ifstream in(pdf, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  std::size_t count = 0;
  for (std::size_t at = bytes.find("/Type /Page"); at != std::string::npos;
       at = bytes.find("/Type /Page", at + 1))
    count += bytes.compare(at, 12, "/Type /Pages") != 0;
  EXPECT_EQ(count, pages.size());
}

TEST(SceneGraphSheet, OtherKindsAreInputErrors) {
  EXPECT_EQ(scenegraph_task_of("scenegraph-build"), SceneGraphTask::build);
  EXPECT_EQ(scenegraph_task_of("scenegraph-pointers"), SceneGraphTask::pointers);
  EXPECT_EQ(scenegraph_task_of("scenegraph-order"), SceneGraphTask::order);
  EXPECT_THROW(scenegraph_task_of("kdtree-build"), InputError);
}

}  // namespace
}  // namespace scenetree::render
