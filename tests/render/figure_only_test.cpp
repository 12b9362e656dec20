// Frames for a slide with its own title (theme.figure_only): no header and
// no caption, the panels in the freed space; and frames at 4:3 and 16:10,
// with and without it, keep every label on the page and inside its panel.
// Read from display lists, with the font-free measurer.
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <scenetree/core/error.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/scenegraph_io.hpp>
#include <scenetree/render/display_list.hpp>
#include <scenetree/render/render.hpp>
#include <scenetree/render/scenegraph.hpp>

namespace scenetree::render {
namespace {

const ApproximateTextMeasurer kMeasurer;

std::string source_path(const std::string& relative) {
  return std::string(SCENETREE_SOURCE_DIR) + "/" + relative;
}

Trace golden_trace(const std::string& name) {
  const std::string path = source_path("tests/golden/data/" + name + ".trace.json");
  return io::trace_from_json(io::read_json_file(path), path);
}

// One trace of each kind of panel: a kD-tree in both modes, a quadtree, a
// BVH, a BSP tree, a circle tree and a grid (its walk panel in the tree's
// place).
const std::vector<std::string> kTraces = {
    "kd1-lecture",       "kd1-exact-mailbox",      "qt1-lecture", "bt1-exact", "bsp1-exact",
    "circle-body-exact", "sd1-grid-exact-mailbox",
};

struct Evaluated {
  SceneGraph graph;
  Evaluation evaluation;
  EvaluationTrace trace;
};

Evaluated evaluated(const std::string& name) {
  const std::string path = source_path("exercises/scenegraphs/" + name + ".json");
  Evaluated e{io::scenegraph_from_json(io::read_json_file(path), path), {}, {}};
  e.evaluation = evaluate(e.graph, e.trace);
  return e;
}

const std::vector<std::string> kGraphs = {"sg4", "lecture-lights", "lecture-pointer"};

struct PageSize {
  double width;
  double height;
};
const PageSize k16x9{1024, 576};
const PageSize k4x3{1024, 768};
const PageSize k16x10{1024, 640};

Theme theme_of(PageSize size, bool figure_only, const std::string& language = "en") {
  Theme theme;
  theme.width = size.width;
  theme.height = size.height;
  theme.figure_only = figure_only;
  theme.language = language;
  return theme;
}

std::string size_name(PageSize size) {
  return std::to_string(static_cast<int>(size.width)) + " x " +
         std::to_string(static_cast<int>(size.height));
}

// The first group of a run's group path: "scene" of "scene/labels".
std::string top_group(const std::string& group) {
  return group.substr(0, group.find('/'));
}

// Where a panel lies: the rectangle of the first clip drawn in its group
// (each panel clips its drawing to its box).
std::optional<Box> panel_box(const DisplayList& list, std::size_t page, const std::string& group) {
  std::vector<std::string> groups;
  const PathSegment* last_rectangle = nullptr;
  for (const DrawOp& op : list.pages().at(page).ops) {
    if (op.kind == DrawOp::Kind::begin_group) {
      groups.push_back(op.text);
    } else if (op.kind == DrawOp::Kind::end_group) {
      if (!groups.empty()) groups.pop_back();
    } else if (!groups.empty() && groups.front() == group) {
      if (op.kind == DrawOp::Kind::path && !op.path.empty() && op.path.back().verb == 'R')
        last_rectangle = &op.path.back();
      if (op.kind == DrawOp::Kind::clip && last_rectangle != nullptr) {
        const auto& v = last_rectangle->v;
        return Box{v[0], v[1], v[2], v[3]};
      }
    }
  }
  return std::nullopt;
}

double area(const Box& b) {
  return b.w * b.h;
}

bool inside(const Box& inner, const Box& outer, double slack = 0.5) {
  return inner.x >= outer.x - slack && inner.y >= outer.y - slack &&
         inner.right() <= outer.right() + slack && inner.bottom() <= outer.bottom() + slack;
}

bool overlap(const Box& a, const Box& b) {
  return std::min(a.right(), b.right()) - std::max(a.x, b.x) > 0.5 &&
         std::min(a.bottom(), b.bottom()) - std::max(a.y, b.y) > 0.5;
}

std::string describe(const TextRun& run) {
  return "\"" + run.markup + "\" in " + run.group + " at (" + std::to_string(run.box.x) + ", " +
         std::to_string(run.box.y) + ", " + std::to_string(run.box.w) + " x " +
         std::to_string(run.box.h) + ")";
}

// Every page: no text outside the page, none of a panel outside its box,
// the panels apart from each other.
void expect_laid_out(const DisplayList& list, const std::vector<std::string>& panels,
                     const std::string& what) {
  const Box page_box{0, 0, list.width(), list.height()};
  for (std::size_t page = 0; page < list.pages().size(); ++page) {
    SCOPED_TRACE(what + ", page " + std::to_string(page + 1));
    std::vector<std::pair<std::string, Box>> boxes;
    for (const std::string& panel : panels) {
      const std::optional<Box> box = panel_box(list, page, panel);
      ASSERT_TRUE(box.has_value()) << "no " << panel << " panel";
      EXPECT_TRUE(inside(*box, page_box)) << panel << " panel off the page";
      for (const auto& [name, other] : boxes)
        EXPECT_FALSE(overlap(*box, other))
            << "the " << panel << " and " << name << " panels overlap";
      boxes.emplace_back(panel, *box);
    }
    for (const TextRun& run : text_runs(list, page)) {
      if (run.transformed || run.markup.empty()) continue;
      EXPECT_TRUE(inside(run.box, page_box)) << "off the page: " << describe(run);
      for (const auto& [name, box] : boxes) {
        if (top_group(run.group) == name) {
          EXPECT_TRUE(inside(run.box, box)) << "outside its panel: " << describe(run);
        }
      }
    }
  }
}

bool has_group(const DisplayList& list, std::size_t page, const std::string& group) {
  for (const TextRun& run : text_runs(list, page))
    if (top_group(run.group) == group) return true;
  return false;
}

// --- traversal frames ------------------------------------------------------------

TEST(FigureOnly, ThemeDefaultIsFalse) {
  EXPECT_FALSE(Theme{}.figure_only);
}

TEST(FigureOnly, TraversalFramesHaveNoHeaderAndNoCaption) {
  for (const std::string& name : kTraces) {
    SCOPED_TRACE(name);
    const Trace trace = golden_trace(name);
    const DisplayList full = draw_trace(trace, theme_of(k16x9, false), kMeasurer);
    const DisplayList figure = draw_trace(trace, theme_of(k16x9, true), kMeasurer);
    ASSERT_EQ(figure.pages().size(), full.pages().size());
    for (std::size_t page = 0; page < figure.pages().size(); ++page) {
      EXPECT_TRUE(has_group(full, page, "header"));
      EXPECT_TRUE(has_group(full, page, "caption"));
      EXPECT_FALSE(has_group(figure, page, "header")) << "page " << page + 1;
      EXPECT_FALSE(has_group(figure, page, "caption")) << "page " << page + 1;
      EXPECT_TRUE(has_group(figure, page, "scene"));
      EXPECT_TRUE(has_group(figure, page, "stack"));
    }
  }
}

TEST(FigureOnly, TheScenePanelTakesTheFreedSpace) {
  // KD1 on the default 16:9 frame: the scene grows by more than a tenth.
  const Trace kd1 = golden_trace("kd1-lecture");
  const std::optional<Box> kd1_full =
      panel_box(draw_step(kd1, 3, theme_of(k16x9, false), kMeasurer), 0, "scene");
  const std::optional<Box> kd1_figure =
      panel_box(draw_step(kd1, 3, theme_of(k16x9, true), kMeasurer), 0, "scene");
  ASSERT_TRUE(kd1_full && kd1_figure);
  EXPECT_GT(area(*kd1_figure), area(*kd1_full) * 1.1);
  EXPECT_GT(kd1_figure->w, kd1_full->w);

  // Every trace at every size: never smaller. (A scene bounded by its width
  // beside a large tree, QT1's, keeps its size: the tree takes the height.)
  for (const PageSize size : {k16x9, k4x3, k16x10}) {
    for (const std::string& name : kTraces) {
      SCOPED_TRACE(name + " at " + size_name(size));
      const Trace trace = golden_trace(name);
      const std::optional<Box> full =
          panel_box(draw_step(trace, 0, theme_of(size, false), kMeasurer), 0, "scene");
      const std::optional<Box> figure =
          panel_box(draw_step(trace, 0, theme_of(size, true), kMeasurer), 0, "scene");
      ASSERT_TRUE(full && figure);
      EXPECT_GE(figure->w, full->w - 1e-9);
      EXPECT_GE(figure->h, full->h - 1e-9);
    }
  }
}

TEST(FigureOnly, TheSameStepLooksTheSameBesideTheWords) {
  // Without the words the panels move, but they show the same: as many
  // labels in the scene, the tree and the stack.
  const Trace trace = golden_trace("kd1-lecture");
  for (int step = 0; step < static_cast<int>(trace.steps.size()); ++step) {
    const DisplayList full = draw_step(trace, step, theme_of(k16x9, false), kMeasurer);
    const DisplayList figure = draw_step(trace, step, theme_of(k16x9, true), kMeasurer);
    for (const char* group : {"scene", "tree", "stack"}) {
      auto count = [&](const DisplayList& list) {
        const std::vector<TextRun> runs = text_runs(list, 0);
        return std::count_if(runs.begin(), runs.end(),
                             [&](const TextRun& r) { return top_group(r.group) == group; });
      };
      EXPECT_EQ(count(figure), count(full)) << group << ", step " << step;
    }
  }
}

TEST(FigureOnly, TraversalFramesFitAtEverySlideSize) {
  for (const PageSize size : {k16x9, k4x3, k16x10}) {
    for (const bool figure_only : {false, true}) {
      for (const char* language : {"en", "cs"}) {
        for (const std::string& name : kTraces) {
          const Trace trace = golden_trace(name);
          const bool walk = trace.structure == StructureKind::grid;
          // A grid's walk panel stands in the tree's place, in the group "walk".
          const std::vector<std::string> panels = {"scene", walk ? "walk" : "tree", "stack"};
          expect_laid_out(draw_trace(trace, theme_of(size, figure_only, language), kMeasurer),
                          panels,
                          name + " " + language + " at " + size_name(size) +
                              (figure_only ? ", figure only" : ""));
        }
      }
    }
  }
}

// --- scene-graph evaluation frames ------------------------------------------------

TEST(FigureOnly, EvaluationFramesHaveNoHeaderAndNoCaption) {
  for (const std::string& name : kGraphs) {
    SCOPED_TRACE(name);
    const Evaluated e = evaluated(name);
    const DisplayList full =
        draw_evaluation(e.graph, e.evaluation, e.trace, theme_of(k16x9, false), kMeasurer);
    const DisplayList figure =
        draw_evaluation(e.graph, e.evaluation, e.trace, theme_of(k16x9, true), kMeasurer);
    ASSERT_EQ(figure.pages().size(), full.pages().size());
    for (std::size_t page = 0; page < figure.pages().size(); ++page) {
      EXPECT_TRUE(has_group(full, page, "header"));
      EXPECT_TRUE(has_group(full, page, "caption"));
      EXPECT_FALSE(has_group(figure, page, "header")) << "page " << page + 1;
      EXPECT_FALSE(has_group(figure, page, "caption")) << "page " << page + 1;
      EXPECT_TRUE(has_group(figure, page, "graph"));
      EXPECT_TRUE(has_group(figure, page, "stack"));
      EXPECT_TRUE(has_group(figure, page, "state"));
    }
  }
}

TEST(FigureOnly, TheEvaluatedScenePanelTakesTheFreedSpace) {
  // Larger by a tenth on the 16:9 frame; on 4:3 and 16:10 pages, where the
  // scene already spreads over the stack's column, never smaller.
  for (const PageSize size : {k16x9, k4x3, k16x10}) {
    for (const std::string& name : kGraphs) {
      SCOPED_TRACE(name + " at " + size_name(size));
      const Evaluated e = evaluated(name);
      const int last = static_cast<int>(e.trace.steps.size()) - 1;
      const std::optional<Box> full =
          panel_box(draw_evaluation_step(e.graph, e.evaluation, e.trace, last,
                                         theme_of(size, false), kMeasurer),
                    0, "scene");
      const std::optional<Box> figure =
          panel_box(draw_evaluation_step(e.graph, e.evaluation, e.trace, last, theme_of(size, true),
                                         kMeasurer),
                    0, "scene");
      ASSERT_TRUE(full && figure);
      if (size.width == k16x9.width && size.height == k16x9.height) {
        EXPECT_GT(area(*figure), area(*full) * 1.1);
      } else {
        EXPECT_GE(area(*figure), area(*full) - 1e-6);
      }
    }
  }
}

TEST(FigureOnly, EvaluationFramesFitAtEverySlideSize) {
  for (const PageSize size : {k16x9, k4x3, k16x10}) {
    for (const bool figure_only : {false, true}) {
      for (const char* language : {"en", "cs"}) {
        for (const std::string& name : kGraphs) {
          const Evaluated e = evaluated(name);
          // The scene's labels (rooms, the camera) may lie beside its
          // window: only the page bounds the text.
          expect_laid_out(draw_evaluation(e.graph, e.evaluation, e.trace,
                                          theme_of(size, figure_only, language), kMeasurer),
                          {},
                          name + " " + language + " at " + size_name(size) +
                              (figure_only ? ", figure only" : ""));
        }
      }
    }
  }
}

// --- the theme key -------------------------------------------------------------

TEST(FigureOnly, ThemeKeyIsReadAndChecked) {
  EXPECT_TRUE(theme_from_json(nlohmann::ordered_json::parse(R"({"figure_only": true})"), "t.json")
                  .figure_only);
  EXPECT_FALSE(theme_from_json(nlohmann::ordered_json::parse(R"({"figure_only": false})"), "t.json")
                   .figure_only);
  try {
    theme_from_json(nlohmann::ordered_json::parse(R"({"figure_only": "yes"})"), "t.json");
    FAIL() << "a string was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.message(), "t.json: /figure_only: expected true or false");
  }
}

TEST(FigureOnly, ExampleThemesAreFigureOnlyAtTheirSizes) {
  struct Example {
    const char* file;
    double aspect;
  };
  const Trace kd1 = golden_trace("kd1-lecture");
  const Evaluated sg4 = evaluated("sg4");
  for (const Example& example :
       {Example{"theme-figure-16x9.json", 16.0 / 9.0}, Example{"theme-figure-4x3.json", 4.0 / 3.0},
        Example{"theme-figure-16x10.json", 16.0 / 10.0}}) {
    SCOPED_TRACE(example.file);
    Theme theme = load_theme(source_path(std::string("docs/examples/") + example.file));
    EXPECT_TRUE(theme.figure_only);
    EXPECT_NEAR(theme.width / theme.height, example.aspect, 1e-9);
    for (const char* language : {"en", "cs"}) {
      theme.language = language;
      expect_laid_out(draw_trace(kd1, theme, kMeasurer), {"scene", "tree", "stack"},
                      std::string("KD1 ") + language);
      expect_laid_out(draw_evaluation(sg4.graph, sg4.evaluation, sg4.trace, theme, kMeasurer), {},
                      std::string("sg4 ") + language);
    }
  }
}

}  // namespace
}  // namespace scenetree::render
