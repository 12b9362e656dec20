// Scene-graph figures: every view and format is written, the PDF has one page
// per evaluation step, the scene panel shows the shapes with their resolved
// colour (and only those drawn so far in a step), the camera decides what is
// seen, colour names resolve as documented, and wrong requests are InputErrors.
#include <cairo.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/render/scenegraph.hpp>

namespace scenetree::render {
namespace {

namespace fs = std::filesystem;

std::string temp_file(const std::string& name) {
  std::string file = "scenetree-sg-";
  file += std::to_string(::getpid());
  file += "-";
  file += name;
  return (fs::temp_directory_path() / file).string();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int pdf_page_objects(const std::string& pdf) {
  int count = 0;
  for (std::size_t at = pdf.find("/Type /Page"); at != std::string::npos;
       at = pdf.find("/Type /Page", at + 1)) {
    if (pdf.compare(at, 12, "/Type /Pages") != 0) ++count;
  }
  return count;
}

// Pixels of a PNG close to an RGB colour (within `tolerance` per channel).
long count_pixels(const std::string& path, std::uint32_t rgb, int tolerance = 40) {
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(image);
  const int w = cairo_image_surface_get_width(image);
  const int h = cairo_image_surface_get_height(image);
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  long count = 0;
  for (int y = 0; y < h; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    for (int x = 0; x < w; ++x) {
      const std::uint32_t p = row[x];
      bool near = true;
      for (int shift : {16, 8, 0}) {
        const int a = static_cast<int>((p >> shift) & 0xff);
        const int b = static_cast<int>((rgb >> shift) & 0xff);
        near = near && std::abs(a - b) <= tolerance;
      }
      count += near;
    }
  }
  cairo_surface_destroy(image);
  return count;
}

constexpr std::uint32_t kRed = 0xff0000;

// A row of `n` unit squares, each under its own transform, all red.
SceneGraph red_squares(int n) {
  SceneGraphBuilder b;
  const int root = b.add(-1, GraphNode::make_group("root"));
  Appearance red;
  red.fill = "red";
  b.add(root, GraphNode::make_property(red, "red"));
  for (int i = 0; i < n; ++i) {
    const int t = b.add(root, GraphNode::make_transform(Transform::translation({2.0 * i, 0}),
                                                        std::string("T") + std::to_string(i)));
    b.add(t, GraphNode::make_shape(Rect{{0, 0}, {1, 1}}, std::string("S") + std::to_string(i)));
  }
  return b.build();
}

TEST(RenderSceneGraph, EveryViewAndFormatIsWritten) {
  const SceneGraph graph = red_squares(3);
  const Evaluation e = evaluate(graph);
  for (const GraphView view : {GraphView::overview, GraphView::scene, GraphView::graph}) {
    for (const char* ext : {".svg", ".png", ".pdf"}) {
      const std::string path =
          temp_file(std::string("view") + std::to_string(static_cast<int>(view)) + ext);
      render_scenegraph(graph, e, view, Theme{}, path);
      const std::string bytes = read_file(path);
      ASSERT_FALSE(bytes.empty()) << path;
      if (std::string(ext) == ".svg") {
        EXPECT_NE(bytes.find("<svg"), std::string::npos);
      }
      if (std::string(ext) == ".pdf") {
        EXPECT_EQ(pdf_page_objects(bytes), 1);
      }
      fs::remove(path);
    }
  }
}

TEST(RenderSceneGraph, PdfHasOnePagePerEvaluationStep) {
  const SceneGraph graph = red_squares(4);
  EvaluationTrace trace;
  const Evaluation e = evaluate(graph, trace);
  const std::string path = temp_file("steps.pdf");
  render_evaluation_pdf(graph, e, trace, Theme{}, path);
  EXPECT_EQ(pdf_page_objects(read_file(path)), static_cast<int>(trace.steps.size()));
  fs::remove(path);
}

TEST(RenderSceneGraph, TheSceneShowsTheResolvedColour) {
  const SceneGraph graph = red_squares(2);
  const Evaluation e = evaluate(graph);
  const std::string path = temp_file("scene.png");
  render_scenegraph(graph, e, GraphView::scene, Theme{}, path);
  EXPECT_GT(count_pixels(path, kRed), 10000);
  // The diagram alone has no red shape.
  render_scenegraph(graph, e, GraphView::graph, Theme{}, path);
  EXPECT_LT(count_pixels(path, kRed), 50);
  fs::remove(path);
}

TEST(RenderSceneGraph, AStepShowsOnlyTheShapesDrawnSoFar) {
  // More red at every step that draws one more square, the same otherwise.
  const SceneGraph graph = red_squares(4);
  EvaluationTrace trace;
  const Evaluation e = evaluate(graph, trace);
  const std::string path = temp_file("step.png");
  long previous = -1;
  int previous_drawn = -1;
  for (int i = 0; i < static_cast<int>(trace.steps.size()); ++i) {
    render_evaluation_step(graph, e, trace, i, Theme{}, path);
    const long red = count_pixels(path, kRed);
    const int drawn = trace.steps[static_cast<std::size_t>(i)].drawn;
    if (drawn == 0) {
      EXPECT_LT(red, 2000) << "step " << i;  // the state's swatch at most
    }
    if (previous >= 0 && drawn > previous_drawn) {
      EXPECT_GT(red, previous + 1000) << "step " << i;
    }
    previous = red;
    previous_drawn = drawn;
  }
  fs::remove(path);
}

TEST(RenderSceneGraph, TheCameraDecidesWhatIsSeen) {
  for (const bool sees : {true, false}) {
    SceneGraphBuilder b;
    const int root = b.add(-1, GraphNode::make_group("root"));
    Appearance red;
    red.fill = "#f00";
    b.add(root, GraphNode::make_property(red));
    b.add(root, GraphNode::make_shape(Rect{{0, 0}, {1, 1}}, "square"));
    GraphCamera camera;
    camera.view = sees ? Rect{{-1, -1}, {2, 2}} : Rect{{10, 10}, {13, 13}};
    b.add(root, GraphNode::make_camera(camera, "cam"));
    const SceneGraph graph = b.build();
    const std::string path = temp_file("camera.png");
    render_scenegraph(graph, evaluate(graph), GraphView::scene, Theme{}, path);
    if (sees)
      EXPECT_GT(count_pixels(path, kRed), 10000);
    else
      EXPECT_LT(count_pixels(path, kRed), 50);
    fs::remove(path);
  }
}

TEST(RenderSceneGraph, LanguagesAndStepsDiffer) {
  const SceneGraph graph = red_squares(2);
  EvaluationTrace trace;
  const Evaluation e = evaluate(graph, trace);
  const std::string en = temp_file("en.svg"), cs = temp_file("cs.svg"), other = temp_file("o.svg");
  Theme czech;
  czech.language = "cs";
  render_evaluation_step(graph, e, trace, 3, Theme{}, en);
  render_evaluation_step(graph, e, trace, 3, czech, cs);
  render_evaluation_step(graph, e, trace, 4, Theme{}, other);
  EXPECT_NE(read_file(en), read_file(cs));
  EXPECT_NE(read_file(en), read_file(other));
  for (const std::string& p : {en, cs, other}) fs::remove(p);
}

TEST(RenderSceneGraph, WrongRequestsAreInputErrors) {
  const SceneGraph graph = red_squares(1);
  EvaluationTrace trace;
  const Evaluation e = evaluate(graph, trace);
  const int steps = static_cast<int>(trace.steps.size());
  EXPECT_THROW(render_evaluation_step(graph, e, trace, steps, Theme{}, temp_file("x.svg")),
               InputError);
  EXPECT_THROW(render_evaluation_step(graph, e, trace, -1, Theme{}, temp_file("x.svg")),
               InputError);
  EXPECT_THROW(render_scenegraph(graph, e, GraphView::scene, Theme{}, temp_file("x.gif")),
               InputError);
  EXPECT_THROW(render_evaluation_pdf(graph, e, EvaluationTrace{}, Theme{}, temp_file("x.pdf")),
               InputError);
  Theme tiny;
  tiny.width = 0;
  EXPECT_THROW(render_scenegraph(graph, e, GraphView::scene, tiny, temp_file("x.svg")), InputError);
}

TEST(RenderSceneGraph, ColourNamesResolve) {
  EXPECT_EQ(colour_hex("red", "#123456"), "#ff0000");
  EXPECT_EQ(colour_hex("sienna", "#123456"), "#a0522d");
  EXPECT_EQ(colour_hex("#abc", "#123456"), "#aabbcc");
  EXPECT_EQ(colour_hex("#A0b1C2", "#123456"), "#A0b1C2");
  EXPECT_EQ(colour_hex("nocolour", "#123456"), "#123456");
  EXPECT_EQ(colour_hex("#12345", "#123456"), "#123456");
  // Every name a property may use has a value of its own.
  for (std::string_view name : colour_names())
    EXPECT_NE(colour_hex(std::string(name), "none"), "none") << name;
}

TEST(RenderSceneGraph, RandomGraphsWithPointersDrawWithoutFailing) {
  // Random transforms (also singular ones), shapes and pointers: every step draws.
  std::mt19937 random(7);
  for (int round = 0; round < 12; ++round) {
    SceneGraphBuilder b;
    std::vector<int> holders{b.add(-1, GraphNode::make_group("root"))};
    std::vector<std::string> ids;
    const int count = 3 + static_cast<int>(random() % 10);
    for (int i = 0; i < count; ++i) {
      const int parent = holders[random() % holders.size()];
      const std::string id = std::string("n") + std::to_string(i);
      switch (random() % 4) {
        case 0: {
          Transform t;
          t.rotate = static_cast<double>(random() % 360);
          t.scale = Vec2{static_cast<double>(random() % 3), 1.0};  // 0: flat
          if (t.scale->x == 0) t.scale->x = 1e-9;
          holders.push_back(b.add(parent, GraphNode::make_transform(t, id)));
          break;
        }
        case 1:
          b.add(parent, GraphNode::make_shape(Circle{{0, 0}, 1}, id));
          ids.push_back(id);
          break;
        case 2:
          b.add(parent, GraphNode::make_shape(Segment{{0, 0}, {1, 2}}, id));
          ids.push_back(id);
          break;
        default:
          // A pointer to a shape made before it: the pointer rule holds.
          if (!ids.empty()) b.add(parent, GraphNode::make_use(ids[random() % ids.size()]));
      }
    }
    if (!b.problems().empty()) continue;  // a pointer to the right: the builder's tests cover it
    const SceneGraph graph = b.build();
    EvaluationTrace trace;
    const Evaluation e = evaluate(graph, trace);
    const std::string path = temp_file("random.pdf");
    render_evaluation_pdf(graph, e, trace, Theme{}, path);
    EXPECT_EQ(pdf_page_objects(read_file(path)), static_cast<int>(trace.steps.size()));
    render_scenegraph(graph, e, GraphView::overview, Theme{}, temp_file("random.svg"));
    fs::remove(path);
    fs::remove(temp_file("random.svg"));
  }
}

}  // namespace
}  // namespace scenetree::render
