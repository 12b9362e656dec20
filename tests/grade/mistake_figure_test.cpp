// The figure of a mistake, as a student sees it: what they wrote wrongly in
// the colour reserved for it, at the place of the mistake (the node, the stack
// entry, the leaf and its bodies, the box, the scene-graph node), the right
// one dashed beside it, the heading naming the exercise and the student, and
// no ray on a build's figure. Checked by the pixels of the PNG the grader
// writes, at the places the display list says the labels are.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <scenetree/grade/report.hpp>
#include <scenetree/render/cairo_backend.hpp>

#include "../support/grading.hpp"
#include "../support/test_dir.hpp"

namespace scenetree {
namespace {

using grade::Figure;
using grade::GradeResult;
using render::Box;
using testing::grade_text;
using testing::load;

std::uint32_t rgb_of(const std::string& hex) {
  return static_cast<std::uint32_t>(std::stoul(hex.substr(1), nullptr, 16));
}

// A figure drawn as the grader draws it, with its display list (for where the
// labels are) and its PNG's pixels.
struct Drawn {
  render::DisplayList list;
  std::vector<std::uint32_t> pixels;  // 0xRRGGBB, row by row
  int width = 0, height = 0;

  // Pixels within `tolerance` per channel of `hex`, inside the page box `b`
  // (points; the whole page when empty).
  long count(const std::string& hex, Box b = {}, int tolerance = 30) const {
    const std::uint32_t want = rgb_of(hex);
    const double k = render::kPngScale;
    const bool whole = b.w <= 0 || b.h <= 0;
    const int x0 = whole ? 0 : std::max(0, static_cast<int>(b.x * k));
    const int y0 = whole ? 0 : std::max(0, static_cast<int>(b.y * k));
    const int x1 = whole ? width : std::min(width, static_cast<int>(b.right() * k));
    const int y1 = whole ? height : std::min(height, static_cast<int>(b.bottom() * k));
    long n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const std::uint32_t p = pixels[static_cast<std::size_t>(y * width + x)];
        bool near = true;
        for (int shift : {16, 8, 0})
          near = near && std::abs(static_cast<int>((p >> shift) & 0xff) -
                                  static_cast<int>((want >> shift) & 0xff)) <= tolerance;
        n += near;
      }
    return n;
  }

  // The box of the first text run in `group` whose markup is `text` (a node's
  // label in the diagram, a body's id in the scene), grown by `grow` points.
  Box label(const std::string& group, const std::string& text, double grow) const {
    for (const render::TextRun& run : render::text_runs(list, 0))
      if (run.group == group && run.markup == text)
        return {run.box.x - grow, run.box.y - grow, run.box.w + 2 * grow, run.box.h + 2 * grow};
    ADD_FAILURE() << "no label " << text << " in " << group;
    return {};
  }

  std::string texts() const {
    std::string all;
    for (const render::TextRun& run : render::text_runs(list, 0)) all += run.markup + "\n";
    return all;
  }
};

Drawn draw(const GradeResult& result, const std::string& name, const std::string& lang = "en") {
  const auto f = std::find_if(result.figures.begin(), result.figures.end(),
                              [&](const Figure& x) { return x.name == name; });
  // The list keeps its measurer: one for the whole run.
  static const render::PangoTextMeasurer measurer("DejaVu Sans");
  render::Theme theme;
  theme.language = lang;
  if (f == result.figures.end()) {
    ADD_FAILURE() << "no figure " << name;
    return {render::DisplayList(1, 1, theme.font, measurer), {}, 0, 0};
  }
  Drawn d{grade::draw_figure(grade::figure_for_student(*f, result), theme, measurer), {}, 0, 0};
  const testing::TestDir dir("mistake-figure");
  const std::string path = dir.file("figure.png");
  render::write_page(d.list, 0, render::Format::png, path);
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(image);
  d.width = cairo_image_surface_get_width(image);
  d.height = cairo_image_surface_get_height(image);
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  d.pixels.resize(static_cast<std::size_t>(d.width * d.height));
  for (int y = 0; y < d.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    for (int x = 0; x < d.width; ++x)
      d.pixels[static_cast<std::size_t>(y * d.width + x)] = row[x] & 0xffffff;
  }
  cairo_surface_destroy(image);
  return d;
}

const render::Theme kTheme;

// KD1, case 6.3 taken at node 2 where 6.2 holds: the student's stack has the
// near child D pushed on top. Their figure rings D in the diagram, outlines
// the stack's top entry in red, and names the exercise and the student.
TEST(MistakeFigure, Kd1WrongPushIsRedAtTheNodeAndTheStackEntry) {
  const GradeResult r = grade_text(load("KD1"), testing::example_submission("xnovak01.txt"));
  const Drawn given = draw(r, "KD1-step-04-given");
  // The ring around leaf D in the diagram, none around node 3 (rightly pushed).
  EXPECT_GT(given.count(kTheme.mistake, given.label("tree", "D", 14)), 150);
  EXPECT_EQ(given.count(kTheme.mistake, given.label("tree", "3", 6)), 0);
  // The stack entry of D (top) red; the entry of 3 not.
  EXPECT_GT(given.count(kTheme.mistake, given.label("stack", "D", 12)), 100);
  EXPECT_EQ(given.count(kTheme.mistake, given.label("stack", "3", 6)), 0);
  // The heading names the exercise and the student; the legend says the colours.
  const std::string texts = given.texts();
  EXPECT_NE(texts.find("KD1"), std::string::npos);
  EXPECT_NE(texts.find("xnovak01"), std::string::npos);
  EXPECT_NE(texts.find("your answer"), std::string::npos);
  // The reference's frame marks nothing in the mistake's colour.
  const Drawn expected = draw(r, "KD1-step-04");
  EXPECT_EQ(expected.count(kTheme.mistake), 0);
  EXPECT_NE(expected.texts().find("xnovak01"), std::string::npos);
  // Only the colours used: nothing of the right answer is missing here.
  EXPECT_EQ(texts.find("right"), std::string::npos);
  // Czech: the legend in Czech.
  const Drawn cs = draw(r, "KD1-step-04-given", "cs");
  EXPECT_NE(cs.texts().find("vaše odpověď"), std::string::npos);
}

// KD1: leaf A tested with C, which is not in it: C outlined red in the scene.
TEST(MistakeFigure, Kd1BodyTestedOutsideItsLeafIsRed) {
  const GradeResult r = grade_text(load("KD1"), testing::example_submission("kd1-two-mistakes.txt"));
  const Drawn given = draw(r, "KD1-step-03-given");
  const Box c = given.label("scene", "C", 0);
  EXPECT_GT(given.count(kTheme.mistake, {c.x - 150, c.y - 60, 300, 120}), 300);
  const Box a = given.label("scene", "A", 0);
  EXPECT_EQ(given.count(kTheme.mistake, {a.x - 20, a.y - 20, a.w + 40, a.h + 40}), 0);
}

// SD1: the leaf that should list C lists nothing. The student's kD-tree has
// that leaf ringed red; C, the body it misses, is outlined dashed in the
// right colour; the figure carries no ray (a build).
TEST(MistakeFigure, Sd1LeafWithoutItsBodyIsRedAndTheBodyRight) {
  const GradeResult r = grade_text(load("SD1"), testing::example_submission("sd1-missing-reference.txt"));
  const Drawn given = draw(r, "kdtree-given");
  EXPECT_GT(given.count(kTheme.mistake, given.label("tree", "\xE2\x88\x85", 14)), 150);
  // C's outline in the scene: the right colour near its label.
  const Box c = given.label("scene", "C", 0);
  EXPECT_GT(given.count(kTheme.right, {c.x - 140, c.y - 60, 280, 120}), 100);
  // No ray on a build figure (KD1's scene has one).
  EXPECT_EQ(given.count(kTheme.ray, {}, 12), 0);
  EXPECT_EQ(draw(r, "kdtree-expected").count(kTheme.ray, {}, 12), 0);
  const std::string texts = given.texts();
  EXPECT_NE(texts.find("SD1"), std::string::npos);
  const std::string cs = draw(r, "kdtree-given", "cs").texts();
  EXPECT_NE(cs.find("vaše odpověď"), std::string::npos);
  EXPECT_NE(cs.find("správně"), std::string::npos);
  EXPECT_EQ(texts.find("sd1"), std::string::npos);  // not the scene's name
}

// Reveal::where keeps the student's figure with the mistake marked, but not
// the right answer beside it.
TEST(MistakeFigure, WhereMarksTheMistakeButNotTheAnswer) {
  const GradeResult full = grade_text(load("SD1"), testing::example_submission("sd1-missing-reference.txt"));
  const GradeResult where = grade::revealed(full, grade::Reveal::where);
  const Drawn given = draw(where, "kdtree-given");
  EXPECT_GT(given.count(kTheme.mistake, given.label("tree", "\xE2\x88\x85", 14)), 150);
  EXPECT_EQ(given.count(kTheme.right), 0) << "the right body would be the answer";
  EXPECT_EQ(given.texts().find("right"), std::string::npos);  // nor the legend's entry
  EXPECT_GT(draw(full, "kdtree-given").count(kTheme.right), 1000);
}

// BV1: a box drawn larger than its members' tight box. The student's box is
// red; the tight one is dashed in the right colour inside it.
TEST(MistakeFigure, Bv1LooseBoxIsRedWithTheTightOneBeside) {
  const std::string text =
      "exercise BV1\nstudent xbvh\ntree bvh\n"
      "  group [0, 0, 16, 10]\n"
      "    group [1, 4.8, 11, 9]\n      A\n      group [7, 4.8, 11, 9]\n"
      "        group [7, 6.5, 11, 9]\n          B\n          C\n        D\n"
      "    group [1.5, 0.8, 15, 3.5]\n      group [1.5, 0.8, 6.5, 3]\n        E\n        F\n"
      "      G\n";
  const GradeResult r = grade_text(load("BV1"), text);
  ASSERT_TRUE(r.first_mistake);
  const Drawn given = draw(r, "bvh-given");
  EXPECT_GT(given.count(kTheme.mistake), 1500);
  EXPECT_GT(given.count(kTheme.right), 800);
  EXPECT_EQ(draw(r, "bvh-expected").count(kTheme.mistake), 0);
}

// SG1: legs modelled in world coordinates, each ringed in the student's graph.
TEST(MistakeFigure, Sg1ShapesInWorldCoordinatesAreRinged) {
  const GradeResult r = grade::grade_submission(
      load("SG1"), grade::read_submission(std::string(SCENETREE_SOURCE_DIR) +
                                          "/docs/examples/grading/sg1-world-legs.json"));
  const Drawn given = draw(r, "SG1-given");
  for (const char* leg : {"leg-1", "leg-2", "leg-3", "leg-4"})
    EXPECT_GT(given.count(kTheme.mistake, given.label("graph", leg, 16)), 100) << leg;
  EXPECT_EQ(given.count(kTheme.mistake, given.label("graph", "board", 4)), 0);
}

}  // namespace
}  // namespace scenetree
