// The renderer: every format is written and readable, a trace PDF has one
// page per step, PNGs have the documented size and are not blank, the Czech
// theme changes the text, themes are checked with JSON pointers. The trace
// is written by hand here, so that these tests depend on no other module's
// traversal or captions.
#include <cairo.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/render/panels.hpp>
#include <scenetree/render/render.hpp>
#include <scenetree/render/text.hpp>

namespace scenetree::render {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ =
        fs::temp_directory_path() / ("scenetree-render-" + std::string(info->test_suite_name()) +
                                     "-" + info->name() + "-" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// "s3.png" (built step by step: GCC 12 warns wrongly on "s" + std::to_string).
std::string numbered(const char* prefix, int n, const char* suffix) {
  std::string out = prefix;
  out += std::to_string(n);
  out += suffix;
  return out;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// The lecture-like scene: 16 x 10 with a box, a circle, a triangle and a segment.
Scene lecture_scene() {
  Scene scene;
  scene.name = "lecture-kd";
  scene.bounds = {{0, 0}, {16, 10}};
  scene.bounds_given = true;
  scene.objects = {
      {"A", Rect{{1, 1}, {3, 4}}},
      {"B", Circle{{8, 6}, 1.5}},
      {"C", Polygon{{{10, 1}, {14, 2}, {12, 5}}}},
      {"D", Segment{{2, 8}, {6, 9}}},
  };
  scene.rays = {Ray{{0.5, 7}, {1, -0.4}}};
  return scene;
}

// Node 0 "1" cuts x = 6; node 1 "2" cuts y = 5 (leaves A, D); node 4 "3"
// cuts x = 10 (leaves B, C). Ids are the preorder index.
TreeModel lecture_tree() {
  TreeModel tree;
  tree.structure = StructureKind::kdtree;
  tree.bounds = {{0, 0}, {16, 10}};
  auto node = [](int id, std::string label, Rect cell, int depth, int parent) {
    TreeNode n;
    n.id = id;
    n.label = std::move(label);
    n.cell = cell;
    n.depth = depth;
    n.parent = parent;
    return n;
  };
  tree.nodes.push_back(node(0, "1", {{0, 0}, {16, 10}}, 0, -1));
  tree.nodes[0].split = AxisSplit{0, 6};
  tree.nodes[0].children = {1, 4};
  tree.nodes.push_back(node(1, "2", {{0, 0}, {6, 10}}, 1, 0));
  tree.nodes[1].split = AxisSplit{1, 5};
  tree.nodes[1].children = {2, 3};
  tree.nodes.push_back(node(2, "A", {{0, 0}, {6, 5}}, 2, 1));
  tree.nodes[2].objects = {0};
  tree.nodes.push_back(node(3, "D", {{0, 5}, {6, 10}}, 2, 1));
  tree.nodes[3].objects = {3};
  tree.nodes.push_back(node(4, "3", {{6, 0}, {16, 10}}, 1, 0));
  tree.nodes[4].split = AxisSplit{0, 10};
  tree.nodes[4].children = {5, 6};
  tree.nodes.push_back(node(5, "B", {{6, 0}, {10, 10}}, 2, 4));
  tree.nodes[5].objects = {1};
  tree.nodes.push_back(node(6, "C", {{10, 0}, {16, 10}}, 2, 4));
  tree.nodes[6].objects = {2};
  return tree;
}

TraceStep inner(int index, int node, std::string label, RayInterval interval, double t_split,
                KdCase kd_case, int near_child, int far_child, std::vector<int> pushed,
                std::vector<int> stack, Caption caption) {
  TraceStep s;
  s.index = index;
  s.action = StepAction::inner;
  s.node = node;
  s.label = std::move(label);
  s.interval = interval;
  s.t_split = t_split;
  s.kd_case = kd_case;
  s.kd_reason = kd_case == KdCase::both ? KdCaseReason::between : KdCaseReason::beyond_far;
  s.near_child = near_child;
  s.far_child = far_child;
  s.pushed = std::move(pushed);
  s.stack = std::move(stack);
  s.caption = std::move(caption);
  return s;
}

TraceStep leaf(int index, int node, std::string label, RayInterval interval,
               std::vector<ObjectTest> tested, RayHit best, int accepted, std::vector<int> stack,
               Caption caption) {
  TraceStep s;
  s.index = index;
  s.action = StepAction::leaf;
  s.node = node;
  s.label = std::move(label);
  s.interval = interval;
  s.tested = std::move(tested);
  s.best = best;
  s.has_accepted = true;
  s.accepted = accepted;
  s.stack = std::move(stack);
  s.caption = std::move(caption);
  return s;
}

// The ray (0.5, 7) + t (1, -0.4) through the tree above, step by step.
Trace lecture_trace() {
  Trace trace;
  trace.structure = StructureKind::kdtree;
  trace.options.mode = TraversalMode::lecture;
  trace.scene = lecture_scene();
  trace.tree = lecture_tree();
  trace.ray = trace.scene.rays[0];
  const Ray& ray = trace.ray;
  const double t_hit = 2.2 / 4.8 * 2 + 10 - 0.5;  // enters C through its edge (10,1)-(12,5)
  const RayHit c_hit{2, t_hit, ray.at(t_hit)};

  TraceStep start;
  start.action = StepAction::start;
  start.stack = {0};
  start.caption = {"Start with the whole space: the root 1 goes on the stack.",
                   "Začneme celým prostorem: kořen 1 vložíme do zásobníku."};
  trace.steps.push_back(start);
  trace.steps.push_back(inner(1, 0, "1", {0, 15.5}, 5.5, KdCase::both, 1, 4, {4, 1}, {4, 1},
                              {"Node 1: P_1 lies between P_N and P_F, so by 6.3 we push the far "
                               "child 3, then the near child 2.",
                               "Uzel 1: P_1 leží mezi P_N a P_F, podle 6.3 vložíme vzdálenější "
                               "uzel 3 a pak bližší uzel 2."}));
  trace.steps.push_back(inner(2, 1, "2", {0, 5.5}, 5, KdCase::both, 3, 2, {2, 3}, {4, 2, 3},
                              {"Node 2: P_2 lies between P_N and P_F (6.3): push the far leaf A, "
                               "then the near leaf D.",
                               "Uzel 2: P_2 leží mezi P_N a P_F (6.3): vložíme vzdálenější list A "
                               "a pak bližší list D."}));
  trace.steps.push_back(leaf(3, 3, "D", {0, 5}, {{3, false, 0, false}}, {}, -1, {4, 2},
                             {"Leaf D: the ray misses D.", "List D: paprsek těleso D mine."}));
  trace.steps.push_back(leaf(4, 2, "A", {5, 5.5}, {{0, false, 0, false}}, {}, -1, {4},
                             {"Leaf A: the ray misses A.", "List A: paprsek těleso A mine."}));
  trace.steps.push_back(inner(5, 4, "3", {5.5, 15.5}, 9.5, KdCase::both, 5, 6, {6, 5}, {6, 5},
                              {"Node 3: P_3 lies between P_N and P_F: by 6.3 push C, then B.",
                               "Uzel 3: P_3 leží mezi P_N a P_F: podle 6.3 vložíme C a pak B."}));
  trace.steps.push_back(
      leaf(6, 5, "B", {5.5, 9.5}, {{1, false, 0, false}}, {}, -1, {6},
           {"Leaf B: the ray misses the circle B.", "List B: paprsek kruh B mine."}));
  trace.steps.push_back(leaf(7, 6, "C", {9.5, 15.5}, {{2, true, t_hit, false}}, c_hit, 2, {},
                             {"Leaf C: the ray hits C at t = 10.42; the hit ends the traversal.",
                              "List C: paprsek zasáhne C v t = 10,42; zásah ukončí průchod."}));
  TraceStep done;
  done.index = 8;
  done.action = StepAction::done;
  done.best = c_hit;
  done.caption = {
      "Done: the nearest hit is C at t = 10.42.",
      "Konec: nejbližší zásah je C v t = 10,42, přičemž žluťoučký kůň úpěl ďábelské ódy."};
  trace.steps.push_back(done);
  trace.result = c_hit;
  trace.stats = {3, 4, 4, 0};
  return trace;
}

struct PngInfo {
  int width = 0;
  int height = 0;
  double non_background = 0;  ///< fraction of pixels that are not the background
  int colours = 0;            ///< distinct colours (capped)
};

PngInfo inspect_png(const std::string& path) {
  PngInfo info;
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(image) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(image);
    return info;
  }
  info.width = cairo_image_surface_get_width(image);
  info.height = cairo_image_surface_get_height(image);
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  std::set<std::uint32_t> colours;
  long other = 0;
  for (int y = 0; y < info.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    for (int x = 0; x < info.width; ++x) {
      const std::uint32_t pixel = row[x] & 0xffffffu;
      if (pixel != 0xffffffu) ++other;
      if (colours.size() < 1000) colours.insert(pixel);
    }
  }
  info.non_background = double(other) / (double(info.width) * info.height);
  info.colours = static_cast<int>(colours.size());
  cairo_surface_destroy(image);
  return info;
}

// Pages of a PDF by poppler's pdfinfo; -1 when it cannot be run.
int pdf_pages(const std::string& path) {
  const std::string command = "pdfinfo '" + path + "' 2>/dev/null";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return -1;
  std::string output;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
  if (::pclose(pipe) != 0) return -1;
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("Pages:", 0) == 0) return std::stoi(line.substr(6));
  }
  return -1;
}

// Pages by counting "/Type /Page" objects (not "/Pages"): needs no tool.
int pdf_page_objects(const std::string& pdf) {
  int count = 0;
  for (std::size_t at = pdf.find("/Type /Page"); at != std::string::npos;
       at = pdf.find("/Type /Page", at + 1)) {
    if (pdf.compare(at, 12, "/Type /Pages") != 0) ++count;
  }
  return count;
}

// ---------------------------------------------------------------------------

TEST(RenderPdf, TraceHasOnePagePerStep) {
  TempDir dir;
  const Trace trace = lecture_trace();
  const std::string path = dir.file("trace.pdf");
  render_trace_pdf(trace, Theme{}, path);
  const std::string pdf = read_file(path);
  ASSERT_EQ(pdf.rfind("%PDF-", 0), 0u);
  EXPECT_EQ(pdf_page_objects(pdf), static_cast<int>(trace.steps.size()));
  const int pages = pdf_pages(path);
  if (pages >= 0) {
    EXPECT_EQ(pages, static_cast<int>(trace.steps.size()));
  }
}

TEST(RenderPdf, PagesHaveTheThemeSizeInPoints) {
  TempDir dir;
  const std::string path = dir.file("trace.pdf");
  render_trace_pdf(lecture_trace(), Theme{}, path);
  EXPECT_NE(read_file(path).find("/MediaBox [ 0 0 1024 576 ]"), std::string::npos);
}

TEST(RenderPdf, OneStepToPdfIsOnePage) {
  TempDir dir;
  const std::string path = dir.file("step.pdf");
  render_step(lecture_trace(), 2, Theme{}, path);
  EXPECT_EQ(pdf_page_objects(read_file(path)), 1);
}

TEST(RenderSvg, StepIsWellFormed) {
  TempDir dir;
  const std::string path = dir.file("step.svg");
  render_step(lecture_trace(), 1, Theme{}, path);
  std::string svg = read_file(path);
  ASSERT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("width=\"1024pt\""), std::string::npos);
  while (!svg.empty() && std::isspace(static_cast<unsigned char>(svg.back()))) svg.pop_back();
  EXPECT_TRUE(svg.ends_with("</svg>"));
  // Tags open and close in balance (a crude well-formedness check).
  EXPECT_EQ(std::count(svg.begin(), svg.end(), '<'), std::count(svg.begin(), svg.end(), '>'));
}

TEST(RenderPng, StepHasTwicePointSizeAndIsNotBlank) {
  TempDir dir;
  const Trace trace = lecture_trace();
  for (int step : {0, 2, 7, 8}) {
    const std::string path = dir.file(numbered("step", step, ".png"));
    render_step(trace, step, Theme{}, path);
    const PngInfo info = inspect_png(path);
    EXPECT_EQ(info.width, 2048) << step;
    EXPECT_EQ(info.height, 1152) << step;
    EXPECT_GT(info.non_background, 0.08) << step;
    EXPECT_GT(info.colours, 30) << step;
  }
}

TEST(RenderPng, FollowsTheThemeSize) {
  TempDir dir;
  Theme theme;
  theme.width = 640;
  theme.height = 480;
  const std::string path = dir.file("small.png");
  render_step(lecture_trace(), 1, theme, path);
  const PngInfo info = inspect_png(path);
  EXPECT_EQ(info.width, 1280);
  EXPECT_EQ(info.height, 960);
}

TEST(RenderPng, StepsLookDifferent) {
  TempDir dir;
  const Trace trace = lecture_trace();
  render_step(trace, 1, Theme{}, dir.file("a.png"));
  render_step(trace, 2, Theme{}, dir.file("b.png"));
  EXPECT_NE(read_file(dir.file("a.png")), read_file(dir.file("b.png")));
}

TEST(RenderPng, CzechChangesTheText) {
  TempDir dir;
  const Trace trace = lecture_trace();
  Theme cs;
  cs.language = "cs";
  // The done step: empty stack label, header and caption all change.
  render_step(trace, 8, Theme{}, dir.file("en.png"));
  render_step(trace, 8, cs, dir.file("cs.png"));
  EXPECT_NE(read_file(dir.file("en.png")), read_file(dir.file("cs.png")));
  // Rendering is deterministic: the same input gives the same bytes.
  render_step(trace, 8, cs, dir.file("cs2.png"));
  EXPECT_EQ(read_file(dir.file("cs.png")), read_file(dir.file("cs2.png")));
}

TEST(RenderPng, EmptyStackLabelDependsOnLanguage) {
  // Only the stack label differs between the two: no caption, no header text.
  TempDir dir;
  Trace trace = lecture_trace();
  trace.steps.resize(1);
  trace.steps[0].stack.clear();
  trace.steps[0].caption = {};
  Theme en, cs;
  cs.language = "cs";
  render_step(trace, 0, en, dir.file("en.png"));
  render_step(trace, 0, cs, dir.file("cs.png"));
  EXPECT_NE(read_file(dir.file("en.png")), read_file(dir.file("cs.png")));
}

TEST(RenderScene, WritesEveryFormat) {
  TempDir dir;
  const Scene scene = lecture_scene();
  render_scene(scene, Theme{}, dir.file("scene.svg"));
  render_scene(scene, Theme{}, dir.file("scene.pdf"));
  render_scene(scene, Theme{}, dir.file("scene.png"));
  EXPECT_EQ(read_file(dir.file("scene.svg")).rfind("<?xml", 0), 0u);
  EXPECT_EQ(read_file(dir.file("scene.pdf")).rfind("%PDF-", 0), 0u);
  const PngInfo info = inspect_png(dir.file("scene.png"));
  EXPECT_EQ(info.width, 2048);
  EXPECT_GT(info.non_background, 0.05);
}

TEST(RenderTree, DrawsCellsAndDiagram) {
  TempDir dir;
  render_tree(lecture_scene(), lecture_tree(), Theme{}, dir.file("tree.png"));
  const PngInfo info = inspect_png(dir.file("tree.png"));
  EXPECT_EQ(info.width, 2048);
  EXPECT_EQ(info.height, 1152);
  EXPECT_GT(info.non_background, 0.05);
}

TEST(RenderTree, CellsWithoutCutsAndEmptyTrees) {
  // A quadtree-like tree (cells, no splits, four children) and a tree
  // without nodes are drawn too.
  TempDir dir;
  const Scene scene = lecture_scene();
  TreeModel quad;
  quad.structure = StructureKind::quadtree;
  quad.bounds = scene.bounds;
  TreeNode root;
  root.label = "1";
  root.cell = scene.bounds;
  root.children = {1, 2, 3, 4};
  quad.nodes.push_back(root);
  const Rect cells[] = {{{0, 0}, {8, 5}}, {{8, 0}, {16, 5}}, {{0, 5}, {8, 10}}, {{8, 5}, {16, 10}}};
  for (int i = 0; i < 4; ++i) {
    TreeNode leaf;
    leaf.id = i + 1;
    leaf.label = i == 3 ? kEmptyLeafLabel : std::string(1, char('A' + i));
    leaf.cell = cells[i];
    leaf.depth = 1;
    leaf.parent = 0;
    quad.nodes.push_back(leaf);
  }
  render_tree(scene, quad, Theme{}, dir.file("quad.png"));
  EXPECT_GT(inspect_png(dir.file("quad.png")).non_background, 0.05);
  render_tree(scene, TreeModel{}, Theme{}, dir.file("empty.svg"));
  EXPECT_EQ(read_file(dir.file("empty.svg")).rfind("<?xml", 0), 0u);
}

TEST(RenderPng, PortraitFramesStackThePanels) {
  TempDir dir;
  Theme theme;
  theme.width = 600;
  theme.height = 800;
  render_step(lecture_trace(), 2, theme, dir.file("tall.png"));
  const PngInfo info = inspect_png(dir.file("tall.png"));
  EXPECT_EQ(info.width, 1200);
  EXPECT_EQ(info.height, 1600);
  EXPECT_GT(info.non_background, 0.05);
}

TEST(RenderFrames, OneFilePerStepNumberedLikeThePages) {
  TempDir dir;
  const Trace trace = lecture_trace();
  const auto paths = render_frames(trace, Theme{}, dir.file("frames"), Format::svg);
  ASSERT_EQ(paths.size(), trace.steps.size());
  EXPECT_EQ(fs::path(paths.front()).filename(), "step-01.svg");
  EXPECT_EQ(fs::path(paths.back()).filename(), "step-09.svg");
  for (const auto& path : paths) EXPECT_TRUE(fs::exists(path)) << path;
  // A frame of the set is the same picture as the step rendered alone.
  const auto pngs = render_frames(trace, Theme{}, dir.file("png"), Format::png);
  render_step(trace, 4, Theme{}, dir.file("alone.png"));
  EXPECT_EQ(read_file(pngs[4]), read_file(dir.file("alone.png")));
}

TEST(RenderErrors, UnwritablePathIsAnEnvironmentError) {
  TempDir dir;
  const std::string path = dir.file("no/such/dir/step.svg");
  try {
    render_step(lecture_trace(), 0, Theme{}, path);
    FAIL() << "no error";
  } catch (const EnvironmentError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cannot write " + path + ": ", 0), 0u) << e.what();
  }
  EXPECT_THROW(render_trace_pdf(lecture_trace(), Theme{}, path), EnvironmentError);
  EXPECT_THROW(render_scene(lecture_scene(), Theme{}, dir.file("no/scene.png")), EnvironmentError);
}

TEST(RenderErrors, FullDiskIsAnEnvironmentError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  TempDir dir;
  for (const char* name : {"full.svg", "full.png", "full.pdf"}) {
    const std::string path = dir.file(name);
    fs::create_symlink("/dev/full", path);
    try {
      render_step(lecture_trace(), 1, Theme{}, path);
      FAIL() << "no error for " << name;
    } catch (const EnvironmentError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("cannot write " + path + ": ", 0), 0u) << e.what();
    }
  }
}

TEST(RenderErrors, StepOutOfRangeIsAnInputError) {
  TempDir dir;
  EXPECT_THROW(render_step(lecture_trace(), 9, Theme{}, dir.file("x.svg")), InputError);
  EXPECT_THROW(render_step(lecture_trace(), -1, Theme{}, dir.file("x.svg")), InputError);
  EXPECT_FALSE(fs::exists(dir.file("x.svg")));
}

TEST(RenderErrors, BrokenTraceDoesNotCrash) {
  // Ids out of range, a missing tree, NaN-free but odd values: drawn as far as possible.
  TempDir dir;
  Trace trace = lecture_trace();
  trace.steps[2].node = 99;
  trace.steps[2].stack = {-3, 42, 1};
  trace.steps[3].tested = {{17, true, 1.0, false}, {-1, false, 0, false}};
  trace.steps[3].best = {55, 1.0, {}};
  trace.result = {77, 3.0, {}};
  trace.tree.nodes[1].children = {1, 99, 0};  // a self-loop and a cycle
  for (int step = 0; step < static_cast<int>(trace.steps.size()); ++step) {
    render_step(trace, step, Theme{}, dir.file(numbered("s", step, ".png")));
  }
  Trace empty;
  render_trace_pdf(empty, Theme{}, dir.file("empty.pdf"));
  EXPECT_EQ(pdf_page_objects(read_file(dir.file("empty.pdf"))), 1);
  Scene degenerate;
  degenerate.objects = {{"p", Segment{{1, 1}, {1, 1}}}};
  degenerate.bounds = {{1, 1}, {1, 1}};
  render_scene(degenerate, Theme{}, dir.file("degenerate.svg"));
}

TEST(RenderFormat, ByExtension) {
  EXPECT_EQ(format_for_path("a/b.svg"), Format::svg);
  EXPECT_EQ(format_for_path("x.PNG"), Format::png);
  EXPECT_EQ(format_for_path("slides.pdf"), Format::pdf);
  EXPECT_THROW(format_for_path("a.gif"), InputError);
  EXPECT_THROW(format_for_path("dir.svg/file"), InputError);
  try {
    format_for_path("out.jpeg");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "out.jpeg");
    EXPECT_NE(std::string(e.what()).find(".svg, .png or .pdf"), std::string::npos);
  }
}

// ---------------------------------------------------------------------------
// Themes

TEST(Theme, ReadsEveryKey) {
  const Theme theme =
      theme_from_json(nlohmann::ordered_json::parse(
                          R"({"format": "scenetree/theme@1", "language": "cs", "width": 1280,
          "height": 720, "font": "DejaVu Sans", "font_size": 16, "background": "#FFFFFF",
          "text": "#000000", "cell_line": "#111111", "cell_current": "#222222",
          "cell_done": "#333333", "object_fill": "#444444", "object_line": "#555555",
          "ray": "#666666", "hit": "#777777", "miss": "#888888", "stack_marker": "#999999",
          "split_point": "#aaaaaa", "show_grid_labels": false})"),
                      "theme.json");
  EXPECT_EQ(theme.language, "cs");
  EXPECT_EQ(theme.width, 1280);
  EXPECT_EQ(theme.height, 720);
  EXPECT_EQ(theme.font_size, 16);
  EXPECT_EQ(theme.background, "#FFFFFF");
  EXPECT_EQ(theme.split_point, "#aaaaaa");
  EXPECT_FALSE(theme.show_grid_labels);
}

TEST(Theme, MissingKeysKeepTheBase) {
  Theme base;
  base.ray = "#123456";
  const Theme theme =
      theme_from_json(nlohmann::ordered_json::parse(R"({"hit": "#00ff00"})"), "t", "", base);
  EXPECT_EQ(theme.ray, "#123456");
  EXPECT_EQ(theme.hit, "#00ff00");
  EXPECT_EQ(theme.language, "en");
}

void expect_theme_error(const std::string& text, const std::string& where,
                        const std::string& what_part) {
  try {
    theme_from_json(nlohmann::ordered_json::parse(text), "theme.json", "/theme");
    FAIL() << "no error for " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "theme.json") << text;
    EXPECT_EQ(e.where(), where) << text;
    EXPECT_NE(std::string(e.what()).find(what_part), std::string::npos) << e.what();
  }
}

TEST(Theme, ErrorsNameTheKey) {
  expect_theme_error(R"({"colour": "#ffffff"})", "/theme/colour", "unknown theme key");
  expect_theme_error(R"({"a/b~c": 1})", "/theme/a~1b~0c", "unknown theme key");
  expect_theme_error(R"({"ray": "red"})", "/theme/ray", "#rrggbb");
  expect_theme_error(R"({"ray": "#12345g"})", "/theme/ray", "#rrggbb");
  expect_theme_error(R"({"hit": 255})", "/theme/hit", "#rrggbb");
  expect_theme_error(R"({"language": "de"})", "/theme/language", "\"en\" or \"cs\"");
  expect_theme_error(R"({"width": 0})", "/theme/width", "greater than 0");
  expect_theme_error(R"({"height": 10001})", "/theme/height", "at most 4000");
  expect_theme_error(R"({"width": "1024"})", "/theme/width", "expected a number");
  expect_theme_error(R"({"show_grid_labels": 1})", "/theme/show_grid_labels", "true or false");
  expect_theme_error(R"({"font": ""})", "/theme/font", "empty");
  expect_theme_error(R"({"format": "scenetree/scene@1"})", "/theme/format", "scenetree/theme@1");
  expect_theme_error(R"([1, 2])", "/theme", "JSON object");
}

TEST(Theme, LoadsAFile) {
  TempDir dir;
  const std::string path = dir.file("theme.json");
  write_file(path, R"({"language": "cs", "width": 800, "height": 450})");
  const Theme theme = load_theme(path);
  EXPECT_EQ(theme.language, "cs");
  EXPECT_EQ(theme.width, 800);
  EXPECT_EQ(theme.height, 450);
}

TEST(Theme, FileErrorsNameTheFileAndPointer) {
  TempDir dir;
  const std::string path = dir.file("theme.json");
  write_file(path, R"({"language": "en", "miss": "#zzzzzz"})");
  try {
    load_theme(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.where(), "/miss");
  }
  EXPECT_THROW(load_theme(dir.file("missing.json")), InputError);
  write_file(path, "{\"language\": ");
  EXPECT_THROW(load_theme(path), InputError);
}

TEST(Theme, ThemeMadeInCodeIsCheckedToo) {
  TempDir dir;
  Theme theme;
  theme.width = 0;
  EXPECT_THROW(render_step(lecture_trace(), 0, theme, dir.file("x.png")), InputError);
}

// ---------------------------------------------------------------------------
// The pieces

TEST(TreeLayout, LeavesInOrderParentsCentred) {
  const TreeModel tree = lecture_tree();
  const std::vector<double> widths(tree.nodes.size(), 10);
  const auto x = detail::layout_tree_x(tree, widths, 5);
  // Leaves A, D, B, C left to right, 15 apart.
  EXPECT_DOUBLE_EQ(x[2], 5);
  EXPECT_DOUBLE_EQ(x[3], 20);
  EXPECT_DOUBLE_EQ(x[5], 35);
  EXPECT_DOUBLE_EQ(x[6], 50);
  EXPECT_DOUBLE_EQ(x[1], (x[2] + x[3]) / 2);
  EXPECT_DOUBLE_EQ(x[4], (x[5] + x[6]) / 2);
  EXPECT_DOUBLE_EQ(x[0], (x[1] + x[4]) / 2);
}

TEST(TreeLayout, CyclesEnd) {
  TreeModel tree = lecture_tree();
  tree.nodes[4].children = {0, 4, 5};
  const auto x = detail::layout_tree_x(tree, std::vector<double>(tree.nodes.size(), 10), 5);
  EXPECT_EQ(x.size(), tree.nodes.size());
}

// A random tree: inner nodes with 2 or 4 children (kD-tree, quadtree),
// leaves when out of depth or by chance.
TreeModel random_tree(std::uint32_t seed, int arity) {
  std::uint32_t state = seed * 2654435761u + 1;
  const auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
  };
  TreeModel tree;
  tree.nodes.push_back({});
  std::vector<std::pair<int, int>> todo{{0, 0}};
  while (!todo.empty()) {
    const auto [id, depth] = todo.back();
    todo.pop_back();
    if (depth >= 4 || (depth > 0 && next() % 3 == 0)) continue;
    for (int k = 0; k < arity; ++k) {
      tree.nodes[id].children.push_back(static_cast<int>(tree.nodes.size()));
      tree.nodes.push_back({});
      todo.push_back({tree.nodes[id].children.back(), depth + 1});
    }
  }
  return tree;
}

std::vector<int> depths_of(const TreeModel& tree) {
  std::vector<int> depth(tree.nodes.size(), 0);
  for (std::size_t id = 0; id < tree.nodes.size(); ++id)
    for (int c : tree.nodes[id].children) depth[c] = depth[id] + 1;
  return depth;
}

// Over many random trees, with and without leaf rows: nodes of one row keep
// the gap, siblings stay in order, parents are centred over their children,
// and an edge never runs through a node it does not join.
TEST(TreeLayout, TidyOnRandomTrees) {
  const double gap = 5, node_h = 10, level = 30, lower = 12.5;
  for (int arity : {2, 4})
    for (std::uint32_t seed = 0; seed < 150; ++seed)
      for (bool rows : {false, true}) {
        const TreeModel tree = random_tree(seed, arity);
        std::vector<double> widths;
        for (std::size_t id = 0; id < tree.nodes.size(); ++id) widths.push_back(10 + (id * 7) % 13);
        const detail::TreeLayout layout = detail::layout_tree(tree, widths, gap, rows);
        const std::vector<int> depth = depths_of(tree);
        const auto box = [&](std::size_t id) {
          return std::array<double, 4>{layout.x[id] - widths[id] / 2,
                                       depth[id] * level + layout.lower_row[id] * lower,
                                       layout.x[id] + widths[id] / 2,
                                       depth[id] * level + layout.lower_row[id] * lower + node_h};
        };
        const std::string where = "arity " + std::to_string(arity) + ", seed " +
                                  std::to_string(seed) + (rows ? ", leaf rows" : "");
        for (std::size_t a = 0; a < tree.nodes.size(); ++a) {
          const auto& kids = tree.nodes[a].children;
          if (!kids.empty()) {
            EXPECT_NEAR(layout.x[a], (layout.x[kids.front()] + layout.x[kids.back()]) / 2, 1e-9)
                << where;
          }
          for (std::size_t k = 1; k < kids.size(); ++k)
            EXPECT_LT(layout.x[kids[k - 1]], layout.x[kids[k]]) << where;
          for (std::size_t b = a + 1; b < tree.nodes.size(); ++b) {
            const auto p = box(a), q = box(b);
            if (p[1] != q[1]) continue;  // another row
            EXPECT_GE(std::max(q[0] - p[2], p[0] - q[2]), gap - 1e-9)
                << where << ": nodes " << a << " and " << b;
          }
          // The edges from `a` to its children, sampled, against every other node.
          for (int c : kids)
            for (std::size_t o = 0; o < tree.nodes.size(); ++o) {
              if (o == a || static_cast<int>(o) == c) continue;
              const auto q = box(o);
              for (int i = 1; i < 20; ++i) {
                const double t = i / 20.0;
                const double ex = layout.x[a] + t * (layout.x[c] - layout.x[a]);
                const double ey = box(a)[3] + t * (box(c)[1] - box(a)[3]);
                EXPECT_FALSE(ex > q[0] + 0.5 && ex < q[2] - 0.5 && ey > q[1] + 0.5 &&
                             ey < q[3] - 0.5)
                    << where << ": edge " << a << "-" << c << " crosses node " << o;
              }
            }
        }
      }
}

// A quadtree level of leaves in two rows: the inner two of every four a row
// down, three widths instead of four.
TEST(TreeLayout, LeafRowsNarrowAFlatTree) {
  TreeModel tree;
  tree.nodes.resize(1);
  for (int k = 0; k < 4; ++k) {
    tree.nodes[0].children.push_back(static_cast<int>(tree.nodes.size()));
    const int inner = static_cast<int>(tree.nodes.size());
    tree.nodes.push_back({});
    for (int j = 0; j < 4; ++j) {
      tree.nodes[inner].children.push_back(static_cast<int>(tree.nodes.size()));
      tree.nodes.push_back({});
    }
  }
  const std::vector<double> widths(tree.nodes.size(), 20);
  const auto extent = [&](const detail::TreeLayout& l) {
    const auto [lo, hi] = std::minmax_element(l.x.begin(), l.x.end());
    return *hi - *lo + 20;
  };
  const detail::TreeLayout flat = detail::layout_tree(tree, widths, 10, false);
  const detail::TreeLayout rows = detail::layout_tree(tree, widths, 10, true);
  EXPECT_DOUBLE_EQ(extent(flat), 16 * 20 + 15 * 10);
  // A group: two half steps (10 + 10) and a full step (20 + 10) between
  // centres, plus a width; four groups a gap apart.
  EXPECT_DOUBLE_EQ(extent(rows), 4 * (3 * 20 + 3 * 10) + 3 * 10);
  for (int inner = 1; inner < 21; inner += 5)
    for (int j = 0; j < 4; ++j) EXPECT_EQ(rows.lower_row[inner + 1 + j], j == 1 || j == 2);
}

TEST(CaptionMarkup, SubscriptsAndEscapes) {
  EXPECT_EQ(detail::caption_markup("P_N and P_F, P_12 < P"),
            "P<sub>N</sub> and P<sub>F</sub>, P<sub>12</sub> &lt; P");
  EXPECT_EQ(detail::caption_markup("AP_N P_ x_P_1"), "AP_N P_ x_P_1");
  EXPECT_EQ(detail::caption_markup("Uzel 2: P_2 leží před P_N"),
            "Uzel 2: P<sub>2</sub> leží před P<sub>N</sub>");
  EXPECT_EQ(detail::escape_markup("a & b"), "a &amp; b");
}

TEST(FormatNumber, TwoDecimalsCzechComma) {
  EXPECT_EQ(detail::format_number(4.2), "4.20");
  EXPECT_EQ(detail::format_number(4.2, true), "4,20");
  EXPECT_EQ(detail::format_number(-0.0001), "0.00");
}

TEST(FrameHeader, MailboxAnswersAreNotCountedAsTests) {
  Theme en;
  Theme cs;
  cs.language = "cs";
  ObjectTest real;
  real.object = 0;
  ObjectTest cached;
  cached.object = 1;
  cached.cached = true;
  EXPECT_EQ(detail::objects_tested_text(en, {real, real}), "objects tested: 2");
  EXPECT_EQ(detail::objects_tested_text(en, {cached}), "objects tested: 0, 1 cached");
  EXPECT_EQ(detail::objects_tested_text(en, {real, cached, cached}), "objects tested: 1, 2 cached");
  EXPECT_EQ(detail::objects_tested_text(cs, {cached}), "testovaná tělesa: 0, z paměti: 1");
  EXPECT_EQ(detail::objects_tested_text(cs, {real}), "testovaná tělesa: 1");
}

TEST(SceneGraphCounts, ShapesDrawnSingularAndPlural) {
  EXPECT_EQ(detail::shapes_drawn_text(1, false), "1 shape drawn");
  EXPECT_EQ(detail::shapes_drawn_text(0, false), "0 shapes drawn");
  EXPECT_EQ(detail::shapes_drawn_text(4, false), "4 shapes drawn");
  EXPECT_EQ(detail::shapes_drawn_text(1, true), "1 vykreslená geometrie");
  for (std::size_t n : {2, 3, 4})
    EXPECT_EQ(detail::shapes_drawn_text(n, true), std::to_string(n) + " vykreslené geometrie");
  for (std::size_t n : {0, 5, 12})
    EXPECT_EQ(detail::shapes_drawn_text(n, true), std::to_string(n) + " vykreslených geometrií");
}

}  // namespace
}  // namespace scenetree::render
