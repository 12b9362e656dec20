// Golden display lists: figures compared as data (every path, colour, text
// run and its box), with text measured by the font-free measurer so that the
// goldens hold on any machine. The KD1 walkthrough and one sheet per kind of
// exercise (a traversal, a build, a scene graph, bounding volumes). After a
// deliberate change, regenerate with SCENETREE_UPDATE_GOLDEN=1 and review
// the diff.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/sheets.hpp>
#include <scenetree/grade/volumes_grade.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/render/display_list.hpp>
#include <scenetree/render/scenegraph.hpp>
#include <scenetree/render/sheet.hpp>
#include <scenetree/render/volumes.hpp>

#include "../support/grading.hpp"

namespace scenetree {
namespace {

using testing::kExercises;
using json = nlohmann::ordered_json;

// The first place where `actual` differs from `expected` ("" when none):
// numbers may differ by rounding (1e-9 relative), anything else not at all.
std::string first_difference(const json& expected, const json& actual, const std::string& at) {
  if (expected.is_number() && actual.is_number()) {
    const double e = expected.get<double>();
    const double a = actual.get<double>();
    if (std::fabs(e - a) <= 1e-9 * std::max(1.0, std::fabs(e))) return "";
    return at + ": " + expected.dump() + " -> " + actual.dump();
  }
  if (expected.type() != actual.type()) return at + ": " + expected.dump() + " -> " + actual.dump();
  if (expected.is_array()) {
    if (expected.size() != actual.size())
      return at + ": " + std::to_string(expected.size()) + " items -> " +
             std::to_string(actual.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      std::string d = first_difference(expected[i], actual[i], at + "/" + std::to_string(i));
      if (!d.empty()) return d;
    }
    return "";
  }
  if (expected.is_object()) {
    for (const auto& [key, value] : expected.items()) {
      if (!actual.contains(key)) return at + "/" + key + ": missing";
      std::string d = first_difference(value, actual[key], at + "/" + key);
      if (!d.empty()) return d;
    }
    for (const auto& [key, value] : actual.items())
      if (!expected.contains(key)) return at + "/" + key + ": new";
    return "";
  }
  return expected == actual ? "" : at + ": " + expected.dump() + " -> " + actual.dump();
}

void check_golden(const render::DisplayList& list, const std::string& name) {
  const std::string path =
      std::string(SCENETREE_SOURCE_DIR) + "/tests/golden/data/display-lists/" + name;
  const json actual = render::to_json(list);
  if (std::getenv("SCENETREE_UPDATE_GOLDEN")) {
    io::write_json_file(actual, path);
    GTEST_SKIP() << "rewrote " << path;
  }
  const std::string difference = first_difference(io::read_json_file(path), actual, "");
  EXPECT_EQ(difference, "") << "the display list differs from " << path;
}

render::Theme theme_in(const std::string& language) {
  render::Theme theme;
  theme.language = language;
  return theme;
}

const render::ApproximateTextMeasurer kMeasurer;

TEST(DisplayListGolden, Kd1Walkthrough) {
  const grade::GradingExercise kd1 = testing::load("KD1");
  const render::DisplayList frames =
      render::draw_trace(*kd1.parts.at(0).reference.trace, theme_in("en"), kMeasurer);
  EXPECT_EQ(frames.pages().size(), kd1.parts.at(0).reference.trace->steps.size());
  check_golden(frames, "kd1-walkthrough.json");
}

TEST(DisplayListGolden, Kd1SheetInCzech) {
  const io::Exercise ex = io::read_exercise(kExercises + "KD1.json");
  const render::Sheet sheet = grade::task_sheet(ex, grade::sheet_solutions(grade::prepare(ex)));
  check_golden(render::draw_sheet(sheet, theme_in("cs"), kMeasurer), "kd1-sheet-cs.json");
}

TEST(DisplayListGolden, Sd1BuildSheet) {
  const io::Exercise ex = io::read_exercise(kExercises + "SD1.json");
  const render::Sheet sheet = grade::task_sheet(ex, grade::sheet_solutions(grade::prepare(ex)));
  check_golden(render::draw_sheet(sheet, theme_in("en"), kMeasurer), "sd1-sheet.json");
}

TEST(DisplayListGolden, Sg4SceneGraphSheet) {
  const io::Exercise ex = io::read_exercise(kExercises + "SG4.json");
  check_golden(
      render::draw_scenegraph_sheet(grade::scenegraph_sheet(ex), theme_in("en"), kMeasurer),
      "sg4-sheet.json");
}

TEST(DisplayListGolden, Bvc1VolumesSheet) {
  const io::Exercise ex = io::read_exercise(kExercises + "BVC1.json");
  check_golden(render::draw_volume_pages(grade::volume_sheet(ex), theme_in("en"), kMeasurer),
               "bvc1-sheet.json");
}

}  // namespace
}  // namespace scenetree
