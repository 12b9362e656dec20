// The drawing interface and its display list: what is recorded, its JSON,
// replay, text runs with their groups, the font-free measurer, and that a
// figure painted from a replayed list is the same file (a PNG: an SVG holds
// ids counted per process).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include <scenetree/io/json_io.hpp>
#include <scenetree/render/cairo_backend.hpp>
#include <scenetree/render/display_list.hpp>
#include <scenetree/render/render.hpp>

namespace scenetree::render {
namespace {

const ApproximateTextMeasurer kMeasurer;

TEST(DisplayList, PathOperationsShareOnePathOp) {
  DisplayList list(100, 50, "DejaVu Sans", kMeasurer);
  list.move_to(1, 2);
  list.line_to(3, 4);
  list.close_path();
  list.set_color({1, 0, 0}, 0.5);
  list.fill_preserve();
  list.set_line_width(2);
  list.stroke();
  const std::vector<DrawOp>& ops = list.pages().at(0).ops;
  ASSERT_EQ(ops.size(), 5u);
  EXPECT_EQ(ops[0].kind, DrawOp::Kind::path);
  ASSERT_EQ(ops[0].path.size(), 3u);
  EXPECT_EQ(ops[0].path[1].verb, 'L');
  EXPECT_EQ(ops[0].path[1].v[0], 3);
  EXPECT_EQ(ops[1].kind, DrawOp::Kind::color);
  EXPECT_EQ(ops[1].v[3], 0.5);
  EXPECT_EQ(ops[2].kind, DrawOp::Kind::fill_preserve);
  EXPECT_EQ(ops[4].kind, DrawOp::Kind::stroke);
}

TEST(DisplayList, JsonNamesEveryOperation) {
  DisplayList list(100, 50, "DejaVu Sans", kMeasurer);
  list.begin_group("scene");
  list.rectangle(0, 0, 10, 10);
  const double dash[] = {3, 2};
  list.set_dash(dash, 1);
  list.stroke_preserve();
  list.end_group();
  list.next_page();
  TextStyle style;
  style.bold = true;
  list.text("<b>A</b>", style, {5, 6, 7, 8});
  const nlohmann::ordered_json j = to_json(list);
  EXPECT_EQ(j["format"], kDisplayListFormat);
  EXPECT_EQ(j["width"], 100);
  ASSERT_EQ(j["pages"].size(), 2u);
  EXPECT_EQ(j["pages"][0][0]["op"], "group");
  EXPECT_EQ(j["pages"][0][0]["id"], "scene");
  EXPECT_EQ(j["pages"][0][1]["d"][0], nlohmann::ordered_json::parse(R"(["R", 0, 0, 10, 10])"));
  EXPECT_EQ(j["pages"][0][2]["dashes"], nlohmann::ordered_json::parse("[3, 2]"));
  EXPECT_EQ(j["pages"][0][2]["offset"], 1);
  EXPECT_EQ(j["pages"][0][3]["preserve"], true);
  EXPECT_EQ(j["pages"][1][0]["op"], "text");
  EXPECT_EQ(j["pages"][1][0]["markup"], "<b>A</b>");
  EXPECT_EQ(j["pages"][1][0]["box"], nlohmann::ordered_json::parse("[5, 6, 7, 8]"));
  EXPECT_EQ(j["pages"][1][0]["bold"], true);
}

Trace lecture_trace() {
  const std::string path =
      std::string(SCENETREE_SOURCE_DIR) + "/tests/golden/data/kd1-lecture.trace.json";
  return io::trace_from_json(io::read_json_file(path), path);
}

TEST(DisplayList, ReplayRecordsTheSameList) {
  const DisplayList frames = draw_trace(lecture_trace(), Theme{}, kMeasurer);
  DisplayList copy(frames.width(), frames.height(), frames.font(), kMeasurer);
  for (std::size_t i = 0; i < frames.pages().size(); ++i) {
    if (i > 0) copy.next_page();
    replay(frames, i, copy);
  }
  EXPECT_EQ(to_json(copy), to_json(frames));
}

// The text is written directly, without a JSON value: it must be what
// nlohmann's dump() writes of the same list (numbers, escapes, order), and
// read back as the list's values.
TEST(DisplayList, JsonTextIsTheDumpOfTheJson) {
  DisplayList list(100.5, 50, "DejaVu \"Sans\"", kMeasurer);
  list.move_to(0.1, 1e-7);
  list.line_to(1e21, -2.5e-300);
  list.curve_to(1, 2, 3, 4, 5, 6);
  list.arc(1, 1, 0.3333333333333333, 0, 6.283185307179586);
  list.close_path();
  list.new_sub_path();
  list.set_line_width(std::numeric_limits<double>::quiet_NaN());
  list.set_line_cap(LineCap::square);
  list.set_line_join(LineJoin::bevel);
  list.translate(-0.0, 3);
  list.rotate(1.25);
  list.transform({1, 0, 0, 1, 1e16, 123456789.123});
  list.save();
  list.clip();
  list.restore();
  list.fill();
  TextStyle style;
  style.italic = true;
  style.halo = true;
  style.align = 2;
  style.wrap_width = 80;
  // Quotes, a backslash, control characters, Czech letters, a line break,
  // and bytes that are not UTF-8 (written as U+FFFD).
  list.text("\"Č\\ř\" \t\x01\x1f\nž \xff\xc3 \xe2\x82\xac", style, {5, 6, 7, 8});
  list.begin_group("a\"b");
  list.end_group();
  const std::string text = to_json_text(list);
  const nlohmann::ordered_json value = to_json(list);
  EXPECT_EQ(text, value.dump());
  EXPECT_EQ(value["font"], "DejaVu \"Sans\"");
  EXPECT_EQ(value["pages"][0][0]["d"][1][1], 1e21);
  EXPECT_EQ(value["pages"][0][0]["d"][1][2], -2.5e-300);
  EXPECT_TRUE(value["pages"][0][1]["width"].is_null()) << "a number that is not finite";
  const nlohmann::ordered_json& label = value["pages"][0].at(value["pages"][0].size() - 3);
  EXPECT_EQ(label["markup"], "\"Č\\ř\" \t\x01\x1f\nž \xef\xbf\xbd\xef\xbf\xbd \xe2\x82\xac");
  EXPECT_EQ(label["align"], "right");
  EXPECT_EQ(label["wrap"], 80);

  // Rounded for a page that paints: seven significant digits, the rest the same.
  const nlohmann::ordered_json rounded = nlohmann::ordered_json::parse(to_json_text(list, 7));
  EXPECT_EQ(rounded["pages"][0][0]["d"][3][3], 0.3333333);
  EXPECT_EQ(rounded["pages"][0][0]["d"][3][5], 6.283185);
  EXPECT_EQ(rounded["pages"][0][0]["d"][1][1], 1e21);
  EXPECT_EQ(rounded["pages"][0][0]["d"][1][2], -2.5e-300);
  EXPECT_EQ(rounded["pages"][0][6]["matrix"][5], 123456800.0);
  EXPECT_EQ(rounded["font"], value["font"]);
  EXPECT_EQ(rounded["pages"][0].size(), value["pages"][0].size());

  // A whole walkthrough: every kind of frame the traversal draws.
  const DisplayList frames = draw_trace(lecture_trace(), Theme{}, kMeasurer);
  EXPECT_EQ(to_json_text(frames), to_json(frames).dump());
  EXPECT_GT(to_json(frames)["pages"].size(), 5u);
}

TEST(DisplayList, TextRunsKnowTheirGroups) {
  const DisplayList frame = draw_step(lecture_trace(), 2, Theme{}, kMeasurer);
  const std::vector<TextRun> runs = text_runs(frame, 0);
  ASSERT_FALSE(runs.empty());
  bool header = false, scene = false, tree = false, stack = false, caption = false;
  for (const TextRun& run : runs) {
    header |= run.group == "header" && run.markup.find("Step 3 / ") != std::string::npos;
    scene |= run.group.starts_with("scene");
    tree |= run.group.starts_with("tree");
    stack |= run.group.starts_with("stack");
    caption |= run.group == "caption";
    EXPECT_GT(run.box.w, 0) << run.markup;
    EXPECT_GT(run.box.h, 0) << run.markup;
  }
  EXPECT_TRUE(header && scene && tree && stack && caption);
}

TEST(ApproximateTextMeasurer, MeasuresCharactersNotMarkup) {
  TextStyle style;
  style.size = 10;
  const Box plain = kMeasurer.measure("P_N", style);
  EXPECT_DOUBLE_EQ(kMeasurer.measure("<b></b>P_N", style).w, plain.w);
  EXPECT_DOUBLE_EQ(kMeasurer.measure("a&amp;b", style).w, kMeasurer.measure("a+b", style).w);
  // One glyph per character, not per byte.
  EXPECT_DOUBLE_EQ(kMeasurer.measure("ř", style).w, kMeasurer.measure("r", style).w);
  EXPECT_LT(kMeasurer.measure("P<sub>N</sub>", style).w, kMeasurer.measure("PN", style).w);
  TextStyle bold = style;
  bold.bold = true;
  EXPECT_GT(kMeasurer.measure("abc", bold).w, kMeasurer.measure("abc", style).w);
  style.size = 20;
  EXPECT_DOUBLE_EQ(kMeasurer.measure("P_N", style).w, 2 * plain.w);
}

TEST(ApproximateTextMeasurer, WrapsAtSpaces) {
  TextStyle style;
  style.size = 10;
  const Box line = kMeasurer.measure("word", style);
  style.wrap_width = line.w * 2.5;
  const Box wrapped = kMeasurer.measure("word word word word", style);
  EXPECT_DOUBLE_EQ(wrapped.w, style.wrap_width);
  EXPECT_NEAR(wrapped.h, 2 * line.h, 1e-9);
  EXPECT_NEAR(kMeasurer.measure("a\nb\nc", TextStyle{}).h,
              3 * kMeasurer.measure("a", TextStyle{}).h, 1e-9);
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(CairoBackend, PaintsAReplayedListToTheSameFile) {
  const PangoTextMeasurer pango("DejaVu Sans");
  const Trace trace = lecture_trace();
  const std::string direct = ::testing::TempDir() + "direct.png";
  const std::string replayed = ::testing::TempDir() + "replayed.png";
  render_step(trace, 3, Theme{}, direct);
  const DisplayList frame = draw_step(trace, 3, Theme{}, pango);
  DisplayList copy(frame.width(), frame.height(), frame.font(), pango);
  replay(frame, 0, copy);
  write_page(copy, 0, Format::png, replayed);
  const std::string bytes = file_bytes(direct);
  EXPECT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes, file_bytes(replayed));
  std::remove(direct.c_str());
  std::remove(replayed.c_str());
}

TEST(CairoBackend, PangoMeasuresWiderTextWider) {
  const PangoTextMeasurer pango("DejaVu Sans");
  TextStyle style;
  const Box one = pango.measure("m", style);
  const Box three = pango.measure("mmm", style);
  EXPECT_GT(one.h, 0);
  EXPECT_NEAR(three.w, 3 * one.w, 0.5);
  // Broken markup is drawn as plain text, and invalid UTF-8 does not stop it.
  EXPECT_GT(pango.measure("<b>unclosed", style).w, 0);
  EXPECT_GT(pango.measure("bad \xff byte", style).w, 0);
}

}  // namespace
}  // namespace scenetree::render
