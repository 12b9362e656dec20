// Labels a lecture room can read: over the whole catalogue (every sheet,
// every walkthrough, in English and Czech), every text run of every page is
// at least the minimum size at projector width, and no two labels overlap.
// The renderer knows every label's box: the display list records it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/sheets.hpp>
#include <scenetree/grade/volumes_grade.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/render/cairo_backend.hpp>
#include <scenetree/render/display_list.hpp>
#include <scenetree/render/panels.hpp>
#include <scenetree/render/scenegraph.hpp>
#include <scenetree/render/sheet.hpp>
#include <scenetree/render/volumes.hpp>
#include <scenetree/scenegraph/evaluation.hpp>

#include "../support/grading.hpp"

namespace scenetree {
namespace {

using testing::kExercises;

// A figure of the catalogue, laid out with Pango's measurements (the sizes
// the files have).
struct Figure {
  std::string name;  ///< "KD1 sheet (cs)"
  render::DisplayList list;
};

std::vector<Figure> catalogue_figures(const render::TextMeasurer& measurer) {
  std::vector<Figure> out;
  const io::json catalogue = io::read_json_file(kExercises + "catalogue.json");
  for (const char* language : {"en", "cs"}) {
    render::Theme theme;
    theme.language = language;
    const std::string in = std::string(" (") + language + ")";
    for (const auto& entry : catalogue.at("exercises")) {
      const std::string id = entry.at("id").get<std::string>();
      const io::Exercise ex = io::read_exercise(kExercises + id + ".json");
      if (io::is_volume_kind(ex.kind)) {
        out.push_back({id + " sheet" + in,
                       render::draw_volume_pages(grade::volume_sheet(ex), theme, measurer)});
        continue;
      }
      if (io::is_scenegraph_kind(ex.kind)) {
        const render::SceneGraphSheet sheet = grade::scenegraph_sheet(ex);
        out.push_back({id + " sheet" + in, render::draw_scenegraph_sheet(sheet, theme, measurer)});
        EvaluationTrace trace;
        const Evaluation evaluation = evaluate(sheet.graph, trace);
        out.push_back({id + " walkthrough" + in,
                       render::draw_evaluation(sheet.graph, evaluation, trace, theme, measurer)});
        continue;
      }
      const grade::GradingExercise gx = grade::prepare(ex);
      out.push_back(
          {id + " sheet" + in,
           render::draw_sheet(grade::task_sheet(ex, grade::sheet_solutions(gx)), theme, measurer)});
      for (const grade::Part& part : gx.parts)
        if (part.reference.trace)
          out.push_back({id + " walkthrough" + in,
                         render::draw_trace(*part.reference.trace, theme, measurer)});
    }
  }
  return out;
}

// Boxes overlap when they share more than a sliver: the logical boxes of
// two lines set one under the other touch, and a label may sit on a rule.
bool overlap(const render::Box& a, const render::Box& b) {
  const double slack = 0.12 * std::min(a.h, b.h);
  const double w = std::min(a.right(), b.right()) - std::max(a.x, b.x);
  const double h = std::min(a.bottom(), b.bottom()) - std::max(a.y, b.y);
  return w > slack && h > slack;
}

std::string describe(const render::TextRun& run) {
  std::ostringstream out;
  out << '"' << run.markup.substr(0, 40) << "\" (" << run.group << ", " << run.style.size
      << " pt at " << run.box.x << ", " << run.box.y << ")";
  return out.str();
}

class CatalogueLabels : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    measurer_ = new render::PangoTextMeasurer("DejaVu Sans");
    figures_ = new std::vector<Figure>(catalogue_figures(*measurer_));
  }
  static void TearDownTestSuite() {
    delete figures_;
    delete measurer_;
  }
  static render::PangoTextMeasurer* measurer_;
  static std::vector<Figure>* figures_;
};
render::PangoTextMeasurer* CatalogueLabels::measurer_ = nullptr;
std::vector<Figure>* CatalogueLabels::figures_ = nullptr;

TEST_F(CatalogueLabels, EveryFigureHasText) {
  ASSERT_GT(figures_->size(), 40u);
  for (const Figure& f : *figures_)
    for (std::size_t page = 0; page < f.list.pages().size(); ++page)
      EXPECT_FALSE(render::text_runs(f.list, page).empty()) << f.name << ", page " << page + 1;
}

bool too_small(const render::TextRun& run, double page_width) {
  const double line = run.style.size * render::kLineHeight * render::kProjectorWidth / page_width;
  return line + 1e-9 < render::kMinimumLabelPixels;
}

// Every text run: fixed-size labels and the labels of diagrams fitted to
// their panel alike (trees, scene graphs, stacks: the layout rule keeps them).
TEST_F(CatalogueLabels, NoTextBelowTheMinimumAtProjectorSize) {
  int small = 0;
  for (const Figure& f : *figures_)
    for (std::size_t page = 0; page < f.list.pages().size(); ++page)
      for (const render::TextRun& run : render::text_runs(f.list, page)) {
        if (!too_small(run, f.list.width())) continue;
        if (++small <= 25)
          ADD_FAILURE() << f.name << ", page " << page + 1 << ": " << describe(run) << " is below "
                        << render::kMinimumLabelPixels << " px at " << render::kProjectorWidth
                        << " px";
      }
  EXPECT_EQ(small, 0);
}

TEST_F(CatalogueLabels, NoTwoLabelsOverlap) {
  int collisions = 0;
  for (const Figure& f : *figures_)
    for (std::size_t page = 0; page < f.list.pages().size(); ++page) {
      std::vector<render::TextRun> runs = render::text_runs(f.list, page);
      std::erase_if(runs, [](const render::TextRun& r) { return r.transformed; });
      for (std::size_t i = 0; i < runs.size(); ++i)
        for (std::size_t j = i + 1; j < runs.size(); ++j) {
          if (!overlap(runs[i].box, runs[j].box)) continue;
          if (++collisions <= 25)
            ADD_FAILURE() << f.name << ", page " << page + 1 << ": " << describe(runs[i])
                          << " overlaps " << describe(runs[j]);
        }
    }
  EXPECT_EQ(collisions, 0);
}

// Nested volumes tell apart by depth: the solution page of BV1 (boxes) and
// of CH1 (circles) strokes in the colour of every depth the hierarchy has,
// and a BVH box's name is written in its box's colour.
bool strokes_in(const render::DisplayPage& page, render::Rgb colour) {
  bool current = false;
  for (const render::DrawOp& op : page.ops) {
    if (op.kind == render::DrawOp::Kind::color)
      current = std::abs(op.v[0] - colour.r) < 1e-9 && std::abs(op.v[1] - colour.g) < 1e-9 &&
                std::abs(op.v[2] - colour.b) < 1e-9;
    if (op.kind == render::DrawOp::Kind::stroke && current) return true;
  }
  return false;
}

TEST_F(CatalogueLabels, NestedVolumesInTheColoursOfTheirDepth) {
  const render::Theme theme;
  for (const char* name : {"BV1 sheet (en)", "CH1 sheet (cs)"}) {
    const auto f = std::find_if(figures_->begin(), figures_->end(),
                                [&](const Figure& x) { return x.name == name; });
    ASSERT_NE(f, figures_->end()) << name;
    const render::DisplayPage& solution = f->list.pages().back();
    for (int depth = 0; depth <= 2; ++depth)
      EXPECT_TRUE(strokes_in(solution, render::detail::level_style(theme, depth).color))
          << name << ": no volume of depth " << depth << " in its colour";
  }
  // The two depth-1 colours differ from the root's and from each other.
  const render::Rgb a = render::detail::level_style(theme, 0).color;
  const render::Rgb b = render::detail::level_style(theme, 1).color;
  const render::Rgb c = render::detail::level_style(theme, 2).color;
  EXPECT_FALSE(a.r == b.r && a.g == b.g && a.b == b.b);
  EXPECT_FALSE(b.r == c.r && b.g == c.g && b.b == c.b);
  // BV1: node 2 (depth 1) is named in purple, node 3 (depth 2) in brown.
  const auto bv1 = std::find_if(figures_->begin(), figures_->end(),
                                [](const Figure& x) { return x.name == "BV1 sheet (en)"; });
  int named = 0;
  for (const render::TextRun& run : render::text_runs(bv1->list, bv1->list.pages().size() - 1)) {
    const int depth = run.markup == "2" ? 1 : run.markup == "3" ? 2 : -1;
    if (depth < 0 || run.group != "scene" || !run.style.bold) continue;  // not a tick
    const render::Rgb want = render::detail::level_style(theme, depth).color;
    EXPECT_NEAR(run.style.color.r, want.r, 1e-9) << run.markup;
    EXPECT_NEAR(run.style.color.g, want.g, 1e-9) << run.markup;
    ++named;
  }
  EXPECT_EQ(named, 2);
}

}  // namespace
}  // namespace scenetree
