// The playground's session (viewer/playground/session.cpp), natively: the
// same code the WebAssembly page runs. Its traces are the registry's, its
// frames are draw_step's display lists, its view maps the scene onto them.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <scenetree/core/portability.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/render/display_list.hpp>
#include <scenetree/render/render.hpp>
#include <scenetree/structures/registry.hpp>

#include "session.hpp"

namespace scenetree {
namespace {

using playground::json;

io::Exercise kd1() {
  std::string path = SCENETREE_SOURCE_DIR;
  path += "/exercises/KD1.json";
  return io::read_exercise(path);
}

json kd1_document() {
  return io::exercise_to_json(kd1());
}

TEST(PlaygroundSession, LoadsAnExerciseOnItsOwnTreeInItsMode) {
  playground::Session session;
  const json answer = session.handle(json{{"op", "load"}, {"document", kd1_document()}});
  ASSERT_FALSE(answer.contains("error")) << answer.dump();
  EXPECT_EQ(answer.at("structure"), "kdtree");
  EXPECT_EQ(answer.at("options").at("tree"), "exercise");
  EXPECT_EQ(answer.at("options").at("mode"), "lecture");
  EXPECT_EQ(answer.at("exercise").at("id"), "KD1");

  const io::Exercise ex = kd1();
  const Structure own = structure_from_model(*ex.tree, ex.scene, ex.leaf_objects_given);
  const Trace expected =
      own.trace(ex.scene, ex.scene.rays.at(0), {ex.params.mode, ex.params.mailbox});
  EXPECT_EQ(answer.at("trace"), io::trace_to_json(expected));
}

TEST(PlaygroundSession, EveryChangeRetracesAsTheRegistryDoes) {
  playground::Session session;
  ASSERT_FALSE(
      session.handle(json{{"op", "load"}, {"document", kd1_document()}}).contains("error"));
  const json ray = {{"origin", {1.5, 9}}, {"direction", {1, -0.8}}};
  for (const StructureKind kind : structure_kinds()) {
    const json answer = session.handle(
        json{{"op", "update"},
             {"structure", to_string(kind)},
             {"options", {{"tree", "build"}, {"mode", "exact"}, {"max_depth", nullptr}}},
             {"ray", ray}});
    ASSERT_FALSE(answer.contains("error")) << to_string(kind) << ": " << answer.dump();
    const Scene scene = io::scene_from_json(answer.at("scene"), "scene");
    const Ray r = io::ray_from_json(ray, "ray", "");
    const Trace expected =
        build_structure(kind, scene, {}).trace(scene, r, {TraversalMode::exact, false});
    EXPECT_EQ(answer.at("trace"), io::trace_to_json(expected)) << to_string(kind);
  }
}

// On the exercise's own tree, the leaf lists of the exercise hold for its
// scene only: a body added (or moved) lies in the leaves its cells overlap.
TEST(PlaygroundSession, ABodyAddedOnTheExercisesTreeIsInItsLeaves) {
  playground::Session session;
  const json loaded = session.handle(json{{"op", "load"}, {"document", kd1_document()}});
  ASSERT_FALSE(loaded.contains("error")) << loaded.dump();
  json scene = loaded.at("scene");
  // Left of the root's cut at x = 5, below A: in leaf A's cell only.
  scene["objects"].push_back({{"id", "F"}, {"circle", {{"center", {2.4, 1.5}}, {"radius", 0.6}}}});
  const json answer = session.handle(json{{"op", "update"}, {"scene", scene}, {"step", 1}});
  ASSERT_FALSE(answer.contains("error")) << answer.dump();
  EXPECT_EQ(answer.at("options").at("tree"), "exercise");
  const json& leaf = answer.at("trace").at("tree").at("root").at("children").at(0);
  EXPECT_EQ(leaf.at("objects"), json::parse(R"(["A", "F"])"));
  // The same as a tree of that shape whose leaves take their bodies by the overlap rule.
  const io::Exercise ex = kd1();
  const Scene changed = io::scene_from_json(scene, "scene");
  const Structure own =
      structure_from_model(*ex.tree, changed, std::vector<bool>(ex.tree->nodes.size(), false));
  EXPECT_EQ(answer.at("trace"),
            io::trace_to_json(own.trace(changed, ex.scene.rays.at(0), {ex.params.mode, false})));
  // With "step", the answer carries that step's frame (a display list, not its text).
  EXPECT_EQ(answer.at("frame").at("step"), 1);
  EXPECT_EQ(answer.at("frame").at("display_list").at("format"), render::kDisplayListFormat);
}

TEST(PlaygroundSession, AWrongRequestNamesItsPointerAndChangesNothing) {
  playground::Session session;
  ASSERT_FALSE(
      session.handle(json{{"op", "load"}, {"document", kd1_document()}}).contains("error"));
  const json before = session.handle(json{{"op", "state"}});
  const json answer = session.handle(
      json{{"op", "update"}, {"options", {{"max_depth", 99}}}, {"structure", "grid"}});
  EXPECT_EQ(answer.at("error"),
            "/options/max_depth: expected a whole number from 0 to 64, got number 99");
  EXPECT_EQ(session.handle(json{{"op", "state"}}), before);
  EXPECT_EQ(json::parse(session.handle(std::string("{broken")))
                .at("error")
                .get<std::string>()
                .rfind("request: line 1", 0),
            0u);
}

void expect_near_json(const json& got, const json& expected, const std::string& at) {
  if (expected.is_number() && got.is_number()) {
    const double e = expected.get<double>();
    EXPECT_NEAR(got.get<double>(), e, 5e-7 * std::abs(e)) << at;
    return;
  }
  ASSERT_EQ(got.type(), expected.type()) << at;
  if (expected.is_object()) {
    ASSERT_EQ(got.size(), expected.size()) << at;
    for (auto it = expected.begin(); it != expected.end(); ++it) {
      ASSERT_TRUE(got.contains(it.key())) << at << "/" << it.key();
      expect_near_json(got.at(it.key()), it.value(), at + "/" + it.key());
    }
  } else if (expected.is_array()) {
    ASSERT_EQ(got.size(), expected.size()) << at;
    for (std::size_t i = 0; i < expected.size(); ++i)
      expect_near_json(got.at(i), expected.at(i), at + "/" + std::to_string(i));
  } else {
    EXPECT_EQ(got, expected) << at;
  }
}

TEST(PlaygroundSession, TheFrameIsDrawStepAndItsViewMapsTheScene) {
  playground::Session session;
  ASSERT_FALSE(
      session.handle(json{{"op", "load"}, {"document", kd1_document()}}).contains("error"));
  const json frame = session.handle(json{{"op", "frame"}, {"step", 2}});
  ASSERT_FALSE(frame.contains("error")) << frame.dump();

  const Trace trace =
      io::trace_from_json(session.handle(json{{"op", "state"}}).at("trace"), "trace");
  const render::ApproximateTextMeasurer measurer;
  // Every member and string the same, every number to seven significant
  // digits (what the page is sent: it paints to a thousandth of a pixel).
  expect_near_json(frame.at("display_list"),
                   render::to_json(render::draw_step(trace, 2, render::Theme{}, measurer)), "");

  // The scene's bounds, mapped by the view, are the panel's world box: the
  // tick line at x = 0 is drawn at the view's left edge.
  const json& view = frame.at("view");
  const double scale = view.at("scale");
  EXPECT_GT(scale, 10);
  EXPECT_EQ(view.at("world"), json::array({0, 0, 16, 10}));
  const double left = view.at("left");
  const double top = view.at("top");
  const json& panel = view.at("panel");
  EXPECT_GE(left, panel[0].get<double>());
  EXPECT_LE(left + 16 * scale, panel[0].get<double>() + panel[2].get<double>() + 1e-9);
  EXPECT_GE(top, panel[1].get<double>());
  EXPECT_LE(top + 10 * scale, panel[1].get<double>() + panel[3].get<double>() + 1e-9);
}

TEST(PlaygroundSession, ThePointQueryNamesTheBodiesThatHoldThePoint) {
  playground::Session session;
  ASSERT_FALSE(
      session.handle(json{{"op", "load"}, {"document", kd1_document()}}).contains("error"));
  const json state = session.handle(json{{"op", "state"}});
  const json& circle = state.at("scene").at("objects").at(3).at("circle");
  const json answer = session.handle(json{{"op", "locate"}, {"point", circle.at("center")}});
  ASSERT_FALSE(answer.contains("error")) << answer.dump();
  EXPECT_EQ(answer.at("objects"), json::array({state.at("scene").at("objects").at(3).at("id")}));
  EXPECT_FALSE(answer.at("nodes_entered").empty());
}

TEST(PlaygroundSession, GradesASubmissionAsTheGraderDoes) {
  playground::Session session;
  ASSERT_FALSE(
      session.handle(json{{"op", "load"}, {"document", kd1_document()}}).contains("error"));
  const std::string wrong =
      "exercise KD1\nstudent xnovak01\n1: both; push 2 A; stack 2 A\nA: test A; stack 2\n"
      "2: both; push 3 D; stack 3 D\n3: both; push 4 C; stack 4 C\nC: test C; stack 4\nresult C\n";
  const json answer = session.handle(json{{"op", "grade"}, {"submission", wrong}});
  ASSERT_FALSE(answer.contains("error")) << answer.dump();
  EXPECT_EQ(answer.at("grade").at("student"), "xnovak01");
  EXPECT_EQ(answer.at("grade").at("score"), 6.8);
  EXPECT_EQ(answer.at("grade").at("max_score"), 10);
  EXPECT_EQ(answer.at("grade").at("first_mistake").at("step"), 4);
  EXPECT_EQ(answer.at("figure").at("name"), "KD1-step-04-given");

  const json broken = session.handle(json{{"op", "grade"}, {"submission", "1: both\n2: ???"}});
  EXPECT_EQ(broken.at("grade").at("score"), 0);
  EXPECT_EQ(broken.at("grade").at("read"), false);
}

// The shim's text is std::to_chars' where the library has it; here it is
// checked against the shortest round trip either way.
TEST(Portability, ShortestNumberReadsBackAndIsShortest) {
  for (const double v : {0.0, 1.0, 100.0, 1e20, 1e21, 123456789012345678.0, 0.1, 1.0 / 3, -2.5e-7,
                         1e-5, 6.02214076e23, 14.183905819642598, -0.0}) {
    const std::string text = shortest_number(v);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
  }
  EXPECT_EQ(shortest_number(100), "100");
  EXPECT_EQ(shortest_number(0.1), "0.1");
  EXPECT_EQ(shortest_number(1e21), "1e+21");
  EXPECT_EQ(shortest_number(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(bit_cast<std::uint32_t>(1.0f), 0x3F800000u);
}

// The stand-ins that the WebAssembly build uses write and read as the
// standard library does here (where it has the floating-point functions).
TEST(Portability, TheStandInsAgreeWithTheStandardLibrary) {
#if defined(__cpp_lib_to_chars)
  std::mt19937_64 random(7);
  std::vector<double> values = {
      0.0, -0.0, 1.0,     100.0,   1e15, 1e16,   1e21,      1e22, 5e-324, 1.7976931348623157e308,
      0.1, 0.3,  1.0 / 3, 123.456, 1e-7, 2.5e-5, 9.99999e20};
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t bits = random();
    const double v = bit_cast<double>(bits);
    if (std::isfinite(v)) values.push_back(v);
    values.push_back(static_cast<double>(static_cast<std::int64_t>(bits >> 20)) / 1024);
    values.push_back(
        std::ldexp(static_cast<double>(bits % 100000), static_cast<int>(bits % 61) - 30));
  }
  for (const double v : values) {
    char buffer[64];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
    const std::string expected(buffer, end);
    ASSERT_EQ(detail::shortest_number_portable(v), expected) << v;
    double a = 0;
    double b = 0;
    const auto ra = std::from_chars(expected.data(), expected.data() + expected.size(), a);
    const auto rb =
        detail::from_chars_portable(expected.data(), expected.data() + expected.size(), b);
    ASSERT_EQ(a, b) << expected;
    ASSERT_EQ(ra.ptr, rb.ptr) << expected;
  }
  for (const std::string text : {"", "-", ".", "+1", " 1", "1e", "1e+", "1.5e3x", "-.5", "5.",
                                 "inf", "-infinity", "nan", "0x10", "1e400", "abc"}) {
    double a = 42;
    double b = 42;
    const auto ra = std::from_chars(text.data(), text.data() + text.size(), a);
    const auto rb = detail::from_chars_portable(text.data(), text.data() + text.size(), b);
    EXPECT_EQ(ra.ptr - text.data(), rb.ptr - text.data()) << '"' << text << '"';
    EXPECT_EQ(ra.ec, rb.ec) << '"' << text << '"';
    if (ra.ec == std::errc{} && !std::isnan(a)) {
      EXPECT_EQ(a, b) << text;
    }
  }
#else
  GTEST_SKIP() << "no floating-point std::to_chars to compare with";
#endif
}

}  // namespace
}  // namespace scenetree
