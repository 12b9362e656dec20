// JSON reading and writing: round trips of scene, tree and trace files, and
// the exact error (file, pointer or line and column, message) for bad input.
#include <scenetree/io/json_io.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/structures/kdtree.hpp>
#include <scenetree/structures/registry.hpp>
#include <scenetree/trace/trace.hpp>

namespace scenetree::io {
namespace {

// The error line the command prints (without "scenetree: error: "), or a
// note that nothing was thrown.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.message();
  }
  return "<no InputError>";
}

// The contract's example scene.
const char* const kLectureScene = R"({
  "format": "scenetree/scene@1",
  "name": "lecture-kd",
  "bounds": [0, 0, 16, 10],
  "objects": [
    {"id": "A", "rect": [1, 1, 3, 4]},
    {"id": "B", "circle": {"center": [8, 6], "radius": 1.5}},
    {"id": "C", "polygon": [[10, 1], [14, 2], [12, 5]]},
    {"id": "D", "segment": [[2, 8], [6, 9]]}
  ],
  "rays": [{"origin": [0.5, 9.5], "direction": [1, -0.6]}]
})";

json lecture_scene_json() {
  return parse_json(kLectureScene, "scene.json");
}
Scene lecture_scene() {
  return scene_from_json(lecture_scene_json(), "scene.json");
}

// root: x = 6 -> [leaf A,D | y = 5 -> [leaf C | leaf B]]
const char* const kHandTree = R"({
  "format": "scenetree/tree@1",
  "structure": "kdtree",
  "root": {"split": {"axis": "x", "at": 6},
           "children": [{"objects": ["A", "D"]},
                        {"id": 2, "label": "whatever", "split": {"axis": "y", "at": 5},
                         "children": [{"objects": ["C"]}, {"objects": ["B"]}]}]},
  "stats": {"nodes": 123}
})";

json hand_tree_json() {
  return parse_json(kHandTree, "tree.json");
}

std::string scene_error(const json& j) {
  return error_of([&] { scene_from_json(j, "scene.json"); });
}
std::string tree_error(const json& j, const Scene& scene) {
  return error_of([&] { tree_from_json(j, scene, "tree.json"); });
}
std::string parse_error(const std::string& text) {
  return error_of([&] { parse_json(text, "in.json"); });
}

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "scenetree-json-io-test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---------------------------------------------------------------------------
// Parsing

TEST(JsonIoParse, ValidTextGivesTheDocument) {
  const json j =
      parse_json("\xEF\xBB\xBF {\"a\": [1, 2.5, \"\xE2\x88\x85\", null, true]}\n", "in.json");
  EXPECT_EQ(j["a"][0], 1);
  EXPECT_EQ(j["a"][1], 2.5);
  EXPECT_EQ(j["a"][2], "\xE2\x88\x85");
  EXPECT_TRUE(j["a"][3].is_null());
  EXPECT_EQ(j["a"][4], true);
}

TEST(JsonIoParse, TrailingCommaGivesLineAndColumn) {
  EXPECT_EQ(parse_error("{\n  \"a\": 1,\n  \"b\": 2,\n}\n"),
            "in.json: line 4, column 1: invalid JSON: trailing comma before '}'");
  EXPECT_EQ(parse_error("[1, 2,]"),
            "in.json: line 1, column 7: invalid JSON: trailing comma before ']'");
}

TEST(JsonIoParse, UnexpectedTokenIsNamedWithoutLibraryNoise) {
  EXPECT_EQ(
      parse_error("{\"a\": 1}}"),
      "in.json: line 1, column 9: invalid JSON: unexpected '}', expected the end of the input");
  EXPECT_EQ(parse_error("{\"a\" 1}"),
            "in.json: line 1, column 6: invalid JSON: unexpected number, expected ':'");
  EXPECT_EQ(parse_error("{1: 2}"),
            "in.json: line 1, column 2: invalid JSON: unexpected number, expected a member name in "
            "double quotes");
}

TEST(JsonIoParse, UnexpectedEndOfInput) {
  EXPECT_EQ(parse_error("[1,\n 2"),
            "in.json: line 2, column 3: invalid JSON: unexpected end of input, expected ']'");
}

TEST(JsonIoParse, NanAndCommentsAreInvalidLiterals) {
  EXPECT_EQ(parse_error("[1, NaN]"), "in.json: line 1, column 5: invalid JSON: invalid literal");
  EXPECT_EQ(parse_error("// note\n{}"), "in.json: line 1, column 1: invalid JSON: invalid literal");
}

TEST(JsonIoParse, ColumnsCountCharactersNotBytes) {
  // "∅" is three bytes but one column.
  EXPECT_EQ(parse_error("[\"\xE2\x88\x85\", x]"),
            "in.json: line 1, column 7: invalid JSON: invalid literal");
}

TEST(JsonIoParse, EmptyFileIsAnError) {
  EXPECT_EQ(parse_error(""), "in.json: line 1, column 1: invalid JSON: the file is empty");
  EXPECT_EQ(parse_error(" \n\t\r\n"), "in.json: line 1, column 1: invalid JSON: the file is empty");
  EXPECT_EQ(error_of([] { parse_json("", ""); }),
            "line 1, column 1: invalid JSON: the input is empty");
}

TEST(JsonIoParse, HugeNumbersAreRejectedNotInfinite) {
  EXPECT_EQ(parse_error("{\"r\":\n  [1, 1e999]}"),
            "in.json: line 2, column 7: number 1e999 is out of range: every number must be finite");
  EXPECT_EQ(
      parse_error("[-1e400]"),
      "in.json: line 1, column 2: number -1e400 is out of range: every number must be finite");
}

TEST(JsonIoParse, InvalidUtf8IsRejected) {
  EXPECT_EQ(parse_error("[\"a\xFF\"]"),
            "in.json: line 1, column 4: invalid JSON: invalid string: ill-formed UTF-8 byte");
}

TEST(JsonIoParse, DuplicateMemberIsReportedByPointer) {
  EXPECT_EQ(parse_error("{\"objects\": [{\"id\": \"A\", \"rect\": [0, 0, 1, 1], \"id\": \"B\"}]}"),
            "in.json: /objects/0/id: duplicate member \"id\"");
}

TEST(JsonIoParse, DeepNestingIsRejectedWithoutCrashing) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_EQ(parse_error(deep),
            "in.json: line 1, column 513: arrays and objects nested deeper than 512 levels: not a "
            "scenetree document");
  // Brackets inside strings do not count.
  const std::string in_string = "[\"" + std::string(1000, '[') + "\"]";
  EXPECT_EQ(parse_json(in_string, "in.json")[0].get<std::string>().size(), 1000u);
  // 512 levels are fine.
  const std::string ok = std::string(512, '[') + std::string(512, ']');
  EXPECT_TRUE(parse_json(ok, "in.json").is_array());
}

TEST(JsonIoParse, LineColumnOfOffsets) {
  EXPECT_EQ(line_column("ab\ncd", 0), "line 1, column 1");
  EXPECT_EQ(line_column("ab\ncd", 4), "line 2, column 2");
  EXPECT_EQ(line_column("ab\ncd", 99), "line 2, column 3");
}

// ---------------------------------------------------------------------------
// Scene

TEST(JsonIoScene, ReadsEveryShape) {
  const Scene scene = lecture_scene();
  EXPECT_EQ(scene.name, "lecture-kd");
  EXPECT_TRUE(scene.bounds_given);
  EXPECT_EQ(scene.bounds, (Rect{{0, 0}, {16, 10}}));
  ASSERT_EQ(scene.objects.size(), 4u);
  EXPECT_EQ(scene.objects[0].id, "A");
  EXPECT_EQ(std::get<Rect>(scene.objects[0].shape), (Rect{{1, 1}, {3, 4}}));
  const auto& b = std::get<Circle>(scene.objects[1].shape);
  EXPECT_EQ(b.center, (Vec2{8, 6}));
  EXPECT_EQ(b.radius, 1.5);
  const auto& c = std::get<Polygon>(scene.objects[2].shape);
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_EQ(c.points[2], (Vec2{12, 5}));
  const auto& d = std::get<Segment>(scene.objects[3].shape);
  EXPECT_EQ(d.a, (Vec2{2, 8}));
  EXPECT_EQ(d.b, (Vec2{6, 9}));
  ASSERT_EQ(scene.rays.size(), 1u);
  EXPECT_EQ(scene.rays[0].origin, (Vec2{0.5, 9.5}));
  EXPECT_EQ(scene.rays[0].direction, (Vec2{1, -0.6}));
}

TEST(JsonIoScene, RoundTripIsExact) {
  const json first = scene_to_json(lecture_scene());
  EXPECT_EQ(first["format"], kSceneFormat);
  EXPECT_EQ(first["bounds"], json::parse("[0, 0, 16, 10]"));
  EXPECT_EQ(first["objects"][1],
            json::parse(R"({"id": "B", "circle": {"center": [8, 6], "radius": 1.5}})"));
  EXPECT_EQ(first["rays"][0], json::parse(R"({"origin": [0.5, 9.5], "direction": [1, -0.6]})"));
  const json second = scene_to_json(scene_from_json(first, "x.json"));
  EXPECT_EQ(first, second);
  // Through text, too: doubles survive their printed form.
  EXPECT_EQ(parse_json(first.dump(), "x.json"), first);
}

TEST(JsonIoScene, MissingBoundsComeFromTheObjects) {
  json j = lecture_scene_json();
  j.erase("bounds");
  j.erase("name");
  j.erase("rays");
  const Scene scene = scene_from_json(j, "scene.json");
  EXPECT_FALSE(scene.bounds_given);
  EXPECT_EQ(scene.bounds, (Rect{{1, 1}, {14, 9}}));
  EXPECT_EQ(scene.name, "");
  EXPECT_TRUE(scene.rays.empty());
  // The writer always writes them.
  EXPECT_EQ(scene_to_json(scene)["bounds"], json::parse("[1, 1, 14, 9]"));
}

TEST(JsonIoScene, RayMayGiveATargetPoint) {
  json j = lecture_scene_json();
  j["rays"] = json::parse(R"([{"origin": [1, 2], "to": [4, 6]}])");
  const Scene scene = scene_from_json(j, "scene.json");
  EXPECT_EQ(scene.rays[0].direction, (Vec2{3, 4}));
  EXPECT_EQ(scene_to_json(scene)["rays"][0],
            json::parse(R"({"origin": [1, 2], "direction": [3, 4]})"));
}

TEST(JsonIoScene, CommentAndExtensionMembersAreIgnored) {
  json j = lecture_scene_json();
  j["_comment"] = "from the lecture";
  j["x-colour"] = {1, 2, 3};
  j["objects"][0]["_note"] = "the first one";
  EXPECT_EQ(scene_from_json(j, "scene.json").objects.size(), 4u);
}

TEST(JsonIoScene, WrongFormatIdIsNamed) {
  json j = lecture_scene_json();
  j["format"] = "scenetree/tree@1";
  EXPECT_EQ(scene_error(j),
            "scene.json: /format: expected \"scenetree/scene@1\", got \"scenetree/tree@1\"");
  j["format"] = 1;
  EXPECT_EQ(scene_error(j), "scene.json: /format: expected \"scenetree/scene@1\", got number 1");
  j.erase("format");
  EXPECT_EQ(scene_error(j),
            "scene.json: missing member \"format\" (expected \"scenetree/scene@1\")");
  EXPECT_EQ(scene_error(json::array()),
            "scene.json: expected an object (a document with \"format\": \"scenetree/scene@1\"), "
            "got an array");
}

TEST(JsonIoScene, StringsWhereNumbersBelongAreRejected) {
  json j = lecture_scene_json();
  j["objects"][0]["rect"][2] = "3";
  EXPECT_EQ(scene_error(j), "scene.json: /objects/0/rect/2: expected a number, got string \"3\"");
  j = lecture_scene_json();
  j["objects"][1]["circle"]["radius"] = nullptr;
  EXPECT_EQ(scene_error(j), "scene.json: /objects/1/circle/radius: expected a number, got null");
  j = lecture_scene_json();
  j["objects"][1]["circle"]["radius"] = true;
  EXPECT_EQ(scene_error(j), "scene.json: /objects/1/circle/radius: expected a number, got true");
}

TEST(JsonIoScene, NonFiniteAndHugeNumbersAreRejected) {
  json j = lecture_scene_json();
  j["objects"][1]["circle"]["center"][0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(scene_error(j),
            "scene.json: /objects/1/circle/center/0: must be a finite number, got inf");
  j = lecture_scene_json();
  j["objects"][1]["circle"]["center"][1] = std::nan("");
  EXPECT_EQ(scene_error(j),
            "scene.json: /objects/1/circle/center/1: must be a finite number, got NaN");
  j = lecture_scene_json();
  j["bounds"][2] = 1e300;
  EXPECT_EQ(scene_error(j),
            "scene.json: /bounds/2: must be a number between -1e15 and 1e15, got 1e+300");
}

TEST(JsonIoScene, ShapeValuesAreChecked) {
  json j = lecture_scene_json();
  j["objects"][2]["circle"] = j["objects"][1]["circle"];
  j["objects"][2].erase("polygon");
  j["objects"][2]["circle"]["radius"] = -1;
  EXPECT_EQ(scene_error(j),
            "scene.json: /objects/2/circle/radius: must be a finite number >= 0, got -1");

  j = lecture_scene_json();
  j["objects"][0]["rect"] = {5, 1, 3, 4};
  EXPECT_EQ(scene_error(j), "scene.json: /objects/0/rect: xmin (5) must not exceed xmax (3)");
  j["objects"][0]["rect"] = {1, 4.5, 3, 4};
  EXPECT_EQ(scene_error(j), "scene.json: /objects/0/rect: ymin (4.5) must not exceed ymax (4)");
  j["objects"][0]["rect"] = {1, 2, 3};
  EXPECT_EQ(scene_error(j),
            "scene.json: /objects/0/rect: expected a rectangle [xmin, ymin, xmax, ymax], got an "
            "array of 3 elements");

  j = lecture_scene_json();
  j["objects"][2]["polygon"] = json::parse("[[0, 0], [1, 1]]");
  EXPECT_EQ(scene_error(j),
            "scene.json: /objects/2/polygon: a polygon needs at least 3 points, got 2");
  j["objects"][2]["polygon"] = json::parse("[[0, 0], [1, 1], [2]]");
  EXPECT_EQ(scene_error(j),
            "scene.json: /objects/2/polygon/2: expected a point [x, y], got an array of 1 element");

  j = lecture_scene_json();
  j["objects"][3]["segment"] = json::parse("[[0, 0]]");
  EXPECT_EQ(scene_error(j),
            "scene.json: /objects/3/segment: expected a segment [[x, y], [x, y]], got an array of "
            "1 element");
}

TEST(JsonIoScene, ExactlyOneShapePerObject) {
  json j = lecture_scene_json();
  j["objects"][0].erase("rect");
  EXPECT_EQ(scene_error(j),
            "scene.json: /objects/0: an object needs one shape: \"rect\", \"circle\", \"polygon\" "
            "or \"segment\"");
  j = lecture_scene_json();
  j["objects"][0]["segment"] = json::parse("[[0, 0], [1, 1]]");
  EXPECT_EQ(scene_error(j),
            "scene.json: /objects/0/segment: an object has exactly one shape, and this one has "
            "\"rect\" already");
}

TEST(JsonIoScene, MissingMembersAreNamed) {
  json j = lecture_scene_json();
  j["objects"][1].erase("id");
  EXPECT_EQ(scene_error(j), "scene.json: /objects/1: missing member \"id\"");
  j = lecture_scene_json();
  j["objects"][1]["circle"].erase("radius");
  EXPECT_EQ(scene_error(j), "scene.json: /objects/1/circle: missing member \"radius\"");
  j = lecture_scene_json();
  j.erase("objects");
  EXPECT_EQ(scene_error(j), "scene.json: missing member \"objects\"");
}

TEST(JsonIoScene, DuplicateAndEmptyIds) {
  json j = lecture_scene_json();
  j["objects"][3]["id"] = "A";
  EXPECT_EQ(scene_error(j),
            "scene.json: /objects/3/id: duplicate id \"A\" (first at /objects/0/id)");
  j["objects"][3]["id"] = "";
  EXPECT_EQ(scene_error(j), "scene.json: /objects/3/id: an object id must not be empty");
  j["objects"][3]["id"] = "A,B";
  EXPECT_EQ(scene_error(j), "scene.json: /objects/3/id: an object id must not contain \",\"");
}

TEST(JsonIoScene, UnknownMembersCatchTypos) {
  json j = lecture_scene_json();
  j["objects"][1]["circle"]["radus"] = 2;
  EXPECT_EQ(scene_error(j),
            "scene.json: /objects/1/circle/radus: unknown member \"radus\" (allowed here: center, "
            "radius)");
  j = lecture_scene_json();
  j["bound"] = {0, 0, 1, 1};
  EXPECT_EQ(scene_error(j),
            "scene.json: /bound: unknown member \"bound\" (allowed here: format, name, bounds, "
            "objects, rays)");
}

TEST(JsonIoScene, PointerTokensAreEscaped) {
  json j = lecture_scene_json();
  j["a/b~c"] = 1;
  EXPECT_EQ(scene_error(j),
            "scene.json: /a~1b~0c: unknown member \"a/b~c\" (allowed here: format, name, bounds, "
            "objects, rays)");
  EXPECT_EQ(escape_pointer_token("~/x/~"), "~0~1x~1~0");
}

TEST(JsonIoScene, RayDirectionIsChecked) {
  json j = lecture_scene_json();
  j["rays"][0]["direction"] = {0, 0};
  EXPECT_EQ(scene_error(j), "scene.json: /rays/0/direction: must not be zero");
  j["rays"][0]["direction"] = {0, -0.0};
  EXPECT_EQ(scene_error(j), "scene.json: /rays/0/direction: must not be zero");
  j["rays"][0]["direction"] = {1e-300, 0};
  EXPECT_EQ(scene_error(j),
            "scene.json: /rays/0/direction: the direction is too short (length 1e-300; at least "
            "1e-9 is needed)");
  j["rays"][0]["to"] = {1, 1};
  EXPECT_EQ(scene_error(j), "scene.json: /rays/0: give either \"direction\" or \"to\", not both");
  j["rays"][0].erase("direction");
  j["rays"][0]["to"] = {0.5, 9.5};
  EXPECT_EQ(scene_error(j),
            "scene.json: /rays/0/to: must differ from \"origin\" (the direction would be zero)");
  j["rays"][0].erase("to");
  EXPECT_EQ(scene_error(j), "scene.json: /rays/0: missing member \"direction\" (or \"to\")");
  j["rays"] = json::parse(R"([{"origin": [1, 2], "direction": "east"}])");
  EXPECT_EQ(scene_error(j),
            "scene.json: /rays/0/direction: expected a point [x, y], got string \"east\"");
}

TEST(JsonIoScene, EmbeddedDocumentsReportFullPointers) {
  json j = lecture_scene_json();
  j["objects"][0]["rect"][0] = "1";
  EXPECT_EQ(error_of([&] { scene_from_json(j, "ex.json", "/scene"); }),
            "ex.json: /scene/objects/0/rect/0: expected a number, got string \"1\"");
}

TEST(JsonIoScene, TooLongArraysAreRejected) {
  std::string text = "{\"format\": \"scenetree/scene@1\", \"objects\": [";
  for (std::size_t i = 0; i <= kMaxArrayLength; ++i) text += i ? ",0" : "0";
  text += "]}";
  EXPECT_EQ(parse_error(text), "in.json: /objects: more than 1000000 elements: too large");
}

// ---------------------------------------------------------------------------
// Tree

TEST(JsonIoTree, ReadsNodesInPreorderWithCells) {
  const Scene scene = lecture_scene();
  std::vector<bool> given;
  std::vector<std::string> pointers;
  const TreeModel tree =
      tree_from_json(hand_tree_json(), scene, "tree.json", "", &given, &pointers);
  EXPECT_EQ(tree.structure, StructureKind::kdtree);
  EXPECT_EQ(tree.bounds, scene.bounds);
  ASSERT_EQ(tree.nodes.size(), 5u);
  for (std::size_t i = 0; i < tree.nodes.size(); ++i)
    EXPECT_EQ(tree.nodes[i].id, static_cast<int>(i));

  const TreeNode& root = tree.nodes[0];
  EXPECT_EQ(root.parent, -1);
  EXPECT_EQ(root.depth, 0);
  ASSERT_TRUE(root.split.has_value());
  EXPECT_EQ(root.split->axis, 0);
  EXPECT_EQ(root.split->at, 6);
  EXPECT_EQ(root.children, (std::vector<int>{1, 2}));
  EXPECT_EQ(root.label, "1");

  EXPECT_EQ(tree.nodes[1].cell, (Rect{{0, 0}, {6, 10}}));
  EXPECT_EQ(tree.nodes[1].objects, (std::vector<int>{0, 3}));
  EXPECT_EQ(tree.nodes[1].label, "A,D");
  EXPECT_EQ(tree.nodes[2].cell, (Rect{{6, 0}, {16, 10}}));
  EXPECT_EQ(tree.nodes[2].label, "2");  // "whatever" is recomputed
  EXPECT_EQ(tree.nodes[2].children, (std::vector<int>{3, 4}));
  EXPECT_EQ(tree.nodes[3].cell, (Rect{{6, 0}, {16, 5}}));
  EXPECT_EQ(tree.nodes[3].parent, 2);
  EXPECT_EQ(tree.nodes[3].depth, 2);
  EXPECT_EQ(tree.nodes[4].cell, (Rect{{6, 5}, {16, 10}}));
  EXPECT_EQ(tree.nodes[4].label, "B");

  EXPECT_EQ(given, (std::vector<bool>{false, true, false, true, true}));
  EXPECT_EQ(pointers, (std::vector<std::string>{"/root", "/root/children/0", "/root/children/1",
                                                "/root/children/1/children/0",
                                                "/root/children/1/children/1"}));
}

TEST(JsonIoTree, LeavesWithoutObjectsAreMarked) {
  json j = hand_tree_json();
  j["root"]["children"][0].erase("objects");
  j["bounds"] = {0, 0, 20, 10};
  std::vector<bool> given;
  const TreeModel tree = tree_from_json(j, lecture_scene(), "tree.json", "", &given);
  EXPECT_EQ(tree.bounds, (Rect{{0, 0}, {20, 10}}));
  EXPECT_EQ(tree.nodes[2].cell, (Rect{{6, 0}, {20, 10}}));
  EXPECT_TRUE(tree.nodes[1].objects.empty());
  EXPECT_EQ(tree.nodes[1].label, kEmptyLeafLabel);
  EXPECT_EQ(given, (std::vector<bool>{false, false, false, true, true}));
}

TEST(JsonIoTree, WriterGivesTheContractShape) {
  const Scene scene = lecture_scene();
  const json j = tree_to_json(tree_from_json(hand_tree_json(), scene, "tree.json"), scene);
  EXPECT_EQ(j["format"], kTreeFormat);
  EXPECT_EQ(j["structure"], "kdtree");
  EXPECT_EQ(j["bounds"], json::parse("[0, 0, 16, 10]"));
  EXPECT_EQ(j["root"]["id"], 0);
  EXPECT_EQ(j["root"]["label"], "1");
  EXPECT_EQ(j["root"]["cell"], json::parse("[0, 0, 16, 10]"));
  EXPECT_EQ(j["root"]["split"], json::parse(R"({"axis": "x", "at": 6})"));
  EXPECT_FALSE(j["root"].contains("objects"));
  EXPECT_EQ(j["root"]["children"][0]["objects"], json::parse(R"(["A", "D"])"));
  EXPECT_EQ(j["root"]["children"][1]["children"][1]["id"], 4);
  EXPECT_EQ(j["stats"], json::parse(R"({"nodes": 5, "inner": 2, "leaves": 3, "empty_leaves": 0,
                                        "references": 4, "cut_objects": 0, "depth": 2})"));
}

TEST(JsonIoTree, RoundTripOfABuiltTree) {
  const Scene scene = lecture_scene();
  const KdTree kd = KdTree::build(scene, {.max_depth = 3, .max_objects = 1});
  const TreeModel model = kd.to_model(scene);
  const json first = tree_to_json(model, scene);
  const TreeModel back = tree_from_json(first, scene, "tree.json");
  ASSERT_EQ(back.nodes.size(), model.nodes.size());
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    EXPECT_EQ(back.nodes[i].cell, model.nodes[i].cell) << "node " << i;
    EXPECT_EQ(back.nodes[i].objects, model.nodes[i].objects) << "node " << i;
    EXPECT_EQ(back.nodes[i].label, model.nodes[i].label) << "node " << i;
    EXPECT_EQ(back.nodes[i].children, model.nodes[i].children) << "node " << i;
  }
  EXPECT_EQ(tree_to_json(back, scene), first);
}

// A circle hierarchy or OBB tree holds one hierarchy per body under the
// scene's root: a scene of more than 64 bodies writes a root of as many
// children, which the reader must take back.
TEST(JsonIoTree, VolumeTreeRootHasOneChildPerBody) {
  Scene scene;
  scene.bounds = {{0, 0}, {100, 60}};
  for (int i = 0; i < 100; ++i) {
    SceneObject object;
    object.id = "C" + std::to_string(i);
    object.shape = Circle{{5.0 + (i % 10) * 9.5, 4.0 + (i / 10) * 5.5}, 1.5};
    scene.objects.push_back(object);
  }
  for (const StructureKind kind : {StructureKind::circletree, StructureKind::obbtree}) {
    const TreeModel model = build_structure(kind, scene, {}).to_model(scene);
    ASSERT_EQ(model.nodes.front().children.size(), 100u);
    const json written = tree_to_json(model, scene);
    const TreeModel back = tree_from_json(written, scene, "tree.json");
    EXPECT_EQ(back.nodes.size(), model.nodes.size());
    EXPECT_EQ(tree_to_json(back, scene), written);
  }
}

TEST(JsonIoTree, EmptyLeavesWriteAnEmptyList) {
  const Scene scene = lecture_scene();
  json j = hand_tree_json();
  j["root"]["children"][0]["objects"] = json::array();
  const json out = tree_to_json(tree_from_json(j, scene, "tree.json"), scene);
  EXPECT_EQ(out["root"]["children"][0]["objects"], json::array());
  EXPECT_EQ(out["root"]["children"][0]["label"], "\xE2\x88\x85");
  EXPECT_EQ(out["stats"]["empty_leaves"], 1);
}

TEST(JsonIoTree, UnknownAndDuplicateObjectsInALeaf) {
  const Scene scene = lecture_scene();
  json j = hand_tree_json();
  j["root"]["children"][0]["objects"] = {"A", "Q"};
  EXPECT_EQ(tree_error(j, scene), "tree.json: /root/children/0/objects/1: unknown object \"Q\"");
  j["root"]["children"][0]["objects"] = {"D", "A", "D"};
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/children/0/objects/2: duplicate object \"D\" (first at "
            "/root/children/0/objects/0)");
  j["root"]["children"][0]["objects"] = {1};
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/children/0/objects/0: expected a string, got number 1");
}

TEST(JsonIoTree, CutOutsideItsCell) {
  const Scene scene = lecture_scene();
  json j = hand_tree_json();
  j["root"]["split"] = {{"axis", "y"}, {"at", 6}};
  j["root"]["children"][1]["split"]["at"] = 12;
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/children/1/split/at: cut at 12 lies outside the node's cell [6, 10]");
  j["root"]["split"]["at"] = -0.5;
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/split/at: cut at -0.5 lies outside the node's cell [0, 10]");
  // On the cell's edge is allowed.
  j["root"]["split"]["at"] = 10;
  j["root"]["children"][1]["split"]["at"] = 10;
  EXPECT_EQ(tree_from_json(j, scene, "tree.json").nodes[3].cell, (Rect{{0, 10}, {16, 10}}));
}

TEST(JsonIoTree, SplitAndChildrenGoTogether) {
  const Scene scene = lecture_scene();
  json j = hand_tree_json();
  j["root"]["children"][1]["children"].push_back(json::parse(R"({"objects": []})"));
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/children/1/children: a kD-tree inner node has exactly 2 children "
            "[low side, high side], got 3");
  j = hand_tree_json();
  j["root"]["children"][1].erase("split");
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/children/1: a node with \"children\" needs a \"split\"");
  j = hand_tree_json();
  j["root"]["children"][0]["split"] = {{"axis", "x"}, {"at", 1}};
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/children/0: a node with a \"split\" needs \"children\": [low side, "
            "high side]");
  j = hand_tree_json();
  j["root"]["objects"] = {"A"};
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/objects: only leaves list objects; this node has children");
  j = hand_tree_json();
  j["root"]["split"]["axis"] = "z";
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/split/axis: expected \"x\" or \"y\", got \"z\"");
}

TEST(JsonIoTree, IdsMustBeThePreorderIndex) {
  const Scene scene = lecture_scene();
  json j = hand_tree_json();
  j["root"]["children"][1]["children"][0]["id"] = 4;
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/children/1/children/0/id: expected 3 (the node's index in preorder, "
            "root = 0), got 4");
}

TEST(JsonIoTree, NodesMustBeTheStructuresOwn) {
  const Scene scene = lecture_scene();
  json j = hand_tree_json();
  j["structure"] = "circletree";  // a circle-hierarchy node has a circle and no split
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/split: unknown member \"split\" (allowed here: id, label, circle, "
            "box, body, children, objects)");
  j["structure"] = "obbtree";
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/split: unknown member \"split\" (allowed here: id, label, obb, "
            "box, body, children, objects)");
  j["structure"] = "bvh";  // a BVH node has a box and no split
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/split: unknown member \"split\" (allowed here: id, label, box, "
            "circle, obb, kdop, children, objects)");
  j["structure"] = "quadtree";  // a kD-tree's nodes are not a quadtree's
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /root/split: a quadtree node splits at its cell's centre: no \"split\"");
  j["structure"] = "octree";
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /structure: unknown structure \"octree\" (known: kdtree, quadtree, bvh, "
            "grid, bsp, circletree, obbtree)");
  j = hand_tree_json();
  j["format"] = kSceneFormat;
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: /format: expected \"scenetree/tree@1\", got \"scenetree/scene@1\"");
}

TEST(JsonIoTree, HostileDeepTreeIsRejected) {
  const Scene scene = lecture_scene();
  // 70 levels built in code: the reader stops at depth 65.
  json root = json::parse(R"({"objects": []})");
  for (int i = 0; i < 70; ++i) {
    json inner = {{"split", {{"axis", "x"}, {"at", 8}}},
                  {"children", json::array({std::move(root), {{"objects", json::array()}}})}};
    root = std::move(inner);
  }
  json j = {{"format", kTreeFormat}, {"structure", "kdtree"}, {"root", std::move(root)}};
  std::string pointer = "/root";
  for (int i = 0; i < 65; ++i) pointer += "/children/0";
  EXPECT_EQ(tree_error(j, scene),
            "tree.json: " + pointer + ": the tree is deeper than 64 levels (the root has depth 0)");

  // 100000 levels as text: the parser stops it first.
  std::string text = R"({"format": "scenetree/tree@1", "structure": "kdtree", "root": )";
  const std::string open = R"({"split": {"axis": "x", "at": 8}, "children": [{"objects": []}, )";
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += open;
  deep += R"({"objects": []})";
  for (int i = 0; i < 100000; ++i) deep += "]}";
  text += deep + "}";
  // No string holds a bracket, so counting them finds the 513th level.
  std::size_t offset = 0;
  for (int depth = 0; offset < text.size(); ++offset) {
    if (text[offset] == '{' || text[offset] == '[') {
      if (++depth > 512) break;
    } else if (text[offset] == '}' || text[offset] == ']') {
      --depth;
    }
  }
  ASSERT_LT(offset, 600 * open.size());
  const std::string error =
      error_of([&] { tree_from_json(parse_json(text, "tree.json"), scene, "tree.json"); });
  EXPECT_EQ(error,
            "tree.json: line 1, column " + std::to_string(offset + 1) +
                ": arrays and objects nested deeper than 512 levels: not a scenetree document");
}

TEST(JsonIoTree, DepthSixtyFourIsAllowed) {
  const Scene scene = lecture_scene();
  json root = json::parse(R"({"objects": ["A"]})");
  for (int i = 0; i < 64; ++i) {
    json inner = {{"split", {{"axis", "x"}, {"at", 0}}},
                  {"children", json::array({{{"objects", json::array()}}, std::move(root)})}};
    root = std::move(inner);
  }
  json j = {{"format", kTreeFormat}, {"structure", "kdtree"}, {"root", std::move(root)}};
  const TreeModel tree = tree_from_json(j, scene, "tree.json");
  EXPECT_EQ(tree.nodes.size(), 129u);
  EXPECT_EQ(tree.nodes.back().depth, 64);
  EXPECT_EQ(tree.nodes.back().label, "A");
  EXPECT_EQ(compute_stats(tree, 4).depth, 64);
}

// ---------------------------------------------------------------------------
// Trace

Trace lecture_trace(TraversalMode mode, bool mailbox = false) {
  const Scene scene = lecture_scene();
  const KdTree kd = KdTree::build(scene, {.max_depth = 3, .max_objects = 1});
  return record_trace(kd, StructureKind::kdtree, scene, scene.rays[0],
                      {.mode = mode, .mailbox = mailbox});
}

TEST(JsonIoTrace, WriterGivesTheContractShape) {
  const Trace trace = lecture_trace(TraversalMode::lecture);
  const json j = trace_to_json(trace);
  EXPECT_EQ(j["format"], kTraceFormat);
  EXPECT_EQ(j["structure"], "kdtree");
  EXPECT_EQ(j["mode"], "lecture");
  EXPECT_EQ(j["mailbox"], false);
  EXPECT_EQ(j["scene"], scene_to_json(trace.scene));
  EXPECT_EQ(j["tree"], tree_to_json(trace.tree, trace.scene));
  EXPECT_EQ(j["ray"], json::parse(R"({"origin": [0.5, 9.5], "direction": [1, -0.6]})"));
  ASSERT_EQ(j["steps"].size(), trace.steps.size());
  ASSERT_GE(trace.steps.size(), 3u);
  for (std::size_t i = 0; i < trace.steps.size(); ++i) {
    const json& s = j["steps"][i];
    EXPECT_EQ(s["index"], i);
    EXPECT_TRUE(s.contains("stack")) << i;
    EXPECT_EQ(s["caption"]["en"], trace.steps[i].caption.en);
    EXPECT_EQ(s["caption"]["cs"], trace.steps[i].caption.cs);
    EXPECT_FALSE(s["caption"]["en"].get<std::string>().empty()) << i;
    if (s["action"] == "inner") {
      const TraceStep& step = trace.steps[i];
      EXPECT_EQ(s["node"], step.node);
      EXPECT_EQ(s["case"], to_string(*step.kd_case));
      EXPECT_EQ(s["pushed"], json(step.pushed));
      EXPECT_EQ(s["points"]["P_N"], point_to_json(trace.ray.at(step.interval->t_enter)));
      EXPECT_EQ(s.contains("t_split"), step.t_split.has_value());
    }
    if (s["action"] == "leaf") {
      EXPECT_TRUE(s["tested"].is_array());
      EXPECT_TRUE(s.contains("accepted"));
      EXPECT_TRUE(s.contains("best"));
      EXPECT_TRUE(s["hit_outside_cell"].is_boolean());
    }
  }
  EXPECT_EQ(j["steps"][0]["action"], "start");
  EXPECT_EQ(j["steps"][0]["stack"], json::parse("[0]"));
  EXPECT_EQ(j["steps"].back()["action"], "done");
  EXPECT_EQ(j["result"]["hit"], trace.result.hit());
  if (trace.result.hit()) {
    EXPECT_EQ(j["result"]["object"], trace.scene.objects[trace.result.object].id);
    EXPECT_EQ(j["result"]["point"], point_to_json(trace.result.point));
  }
  EXPECT_EQ(j["stats"]["inner_visited"], trace.stats.inner_visited);
  EXPECT_EQ(j["stats"]["leaves_visited"], trace.stats.leaves_visited);
  EXPECT_EQ(j["stats"]["object_tests"], trace.stats.object_tests);
  EXPECT_EQ(j["stats"]["mailbox_skips"], trace.stats.mailbox_skips);
  EXPECT_TRUE(j.contains("exact_result"));
}

TEST(JsonIoTrace, RoundTripIsExactInEveryMode) {
  for (TraversalMode mode : {TraversalMode::lecture, TraversalMode::exact}) {
    for (bool mailbox : {false, true}) {
      const Trace trace = lecture_trace(mode, mailbox);
      const json first = trace_to_json(trace);
      const Trace back = trace_from_json(parse_json(first.dump(2), "trace.json"), "trace.json");
      EXPECT_EQ(trace_to_json(back), first);
      EXPECT_EQ(back.options.mode, mode);
      EXPECT_EQ(back.options.mailbox, mailbox);
      ASSERT_EQ(back.steps.size(), trace.steps.size());
      for (std::size_t i = 0; i < trace.steps.size(); ++i) {
        EXPECT_EQ(back.steps[i].stack, trace.steps[i].stack);
        EXPECT_EQ(back.steps[i].label, trace.steps[i].label);
        EXPECT_EQ(back.steps[i].best.object, trace.steps[i].best.object);
        EXPECT_EQ(back.steps[i].accepted, trace.steps[i].accepted);
        EXPECT_EQ(back.steps[i].tested.size(), trace.steps[i].tested.size());
      }
      EXPECT_EQ(back.result.object, trace.result.object);
      EXPECT_EQ(back.result.t, trace.result.t);
    }
  }
}

TEST(JsonIoTrace, MissWritesNullObject) {
  Scene scene = lecture_scene();
  scene.rays = {Ray{{-5, -5}, {-1, 0}}};  // points away from the scene
  const KdTree kd = KdTree::build(scene, {.max_depth = 3, .max_objects = 1});
  const Trace trace = record_trace(kd, StructureKind::kdtree, scene, scene.rays[0], {});
  const json j = trace_to_json(trace);
  EXPECT_EQ(j["result"], json::parse(R"({"hit": false, "object": null})"));
  EXPECT_EQ(j["steps"][0]["stack"], json::array());
  EXPECT_EQ(j["steps"].back()["action"], "done");
  EXPECT_EQ(j["mode"], "exact");
  EXPECT_FALSE(j.contains("exact_result"));
  EXPECT_EQ(trace_to_json(trace_from_json(j, "t.json")), j);
}

TEST(JsonIoTrace, HandBuiltTraceWritesEveryField) {
  Trace trace;
  trace.scene = lecture_scene();
  trace.tree = tree_from_json(hand_tree_json(), trace.scene, "tree.json");
  trace.ray = trace.scene.rays[0];
  trace.options = {.mode = TraversalMode::exact, .mailbox = true};
  TraceStep inner;
  inner.index = 0;
  inner.action = StepAction::inner;
  inner.node = 0;
  inner.label = "1";
  inner.interval = RayInterval{0, 10};
  inner.kd_case = KdCase::near;
  inner.kd_reason = KdCaseReason::parallel;
  inner.near_child = 1;
  inner.far_child = 2;
  inner.pushed = {1};
  inner.stack = {1};
  inner.caption = {"Pop node 1.", "Ze z\xC3\xA1sobn\xC3\xADku vezmeme uzel 1."};
  TraceStep leaf;
  leaf.index = 1;
  leaf.action = StepAction::leaf;
  leaf.node = 1;
  leaf.label = "A,D";
  leaf.interval = RayInterval{0, 5.5};
  leaf.tested = {{3, true, 2.25, false}, {0, false, 0, true}};
  leaf.has_accepted = true;
  leaf.accepted = 3;
  leaf.best = {3, 2.25, trace.ray.at(2.25)};
  trace.steps = {inner, leaf};
  trace.result = leaf.best;
  trace.stats = {1, 1, 1, 1};
  const json j = trace_to_json(trace);
  const json& s0 = j["steps"][0];
  EXPECT_FALSE(s0.contains("t_split"));
  EXPECT_FALSE(s0["points"].contains("P"));
  EXPECT_EQ(s0["points"]["P_F"], point_to_json(trace.ray.at(10)));
  EXPECT_EQ(s0["reason"], "parallel");
  EXPECT_EQ(s0["near"], 1);
  EXPECT_EQ(s0["far"], 2);
  const json& s1 = j["steps"][1];
  EXPECT_EQ(s1["tested"], json::parse(R"([{"object": "D", "hit": true, "t": 2.25},
                                          {"object": "A", "hit": false, "cached": true}])"));
  EXPECT_EQ(s1["accepted"], "D");
  EXPECT_EQ(s1["best"]["object"], "D");
  EXPECT_EQ(s1["best"]["t"], 2.25);
  EXPECT_EQ(j["mailbox"], true);
  EXPECT_EQ(trace_to_json(trace_from_json(j, "t.json")), j);
}

TEST(JsonIoTrace, ReaderChecksEmbeddedDocumentsAndSteps) {
  const json good = trace_to_json(lecture_trace(TraversalMode::lecture));
  auto trace_error = [](const json& j) {
    return error_of([&] { trace_from_json(j, "trace.json"); });
  };
  const int nodes = static_cast<int>(good["tree"]["stats"]["nodes"].get<int>());

  json j = good;
  j["scene"]["objects"][0]["rect"] = "x";
  EXPECT_EQ(trace_error(j),
            "trace.json: /scene/objects/0/rect: expected a rectangle [xmin, ymin, xmax, ymax], got "
            "string \"x\"");
  j = good;
  j["tree"]["root"]["split"]["at"] = 99;
  EXPECT_EQ(trace_error(j),
            "trace.json: /tree/root/split/at: cut at 99 lies outside the node's cell [0, 16]");
  j = good;
  j["steps"][1]["stack"][0] = 99;
  EXPECT_EQ(trace_error(j),
            "trace.json: /steps/1/stack/0: no node 99 in the tree (its nodes are 0 to " +
                std::to_string(nodes - 1) + ")");
  j = good;
  j["steps"][1]["index"] = 7;
  EXPECT_EQ(trace_error(j),
            "trace.json: /steps/1/index: expected 1 (the step's position in \"steps\"), got 7");
  j = good;
  j["steps"][1]["action"] = "jump";
  EXPECT_EQ(trace_error(j),
            "trace.json: /steps/1/action: expected \"start\", \"inner\", \"leaf\", \"prune\" or "
            "\"done\", got "
            "\"jump\"");
  j = good;
  j["mode"] = "fast";
  EXPECT_EQ(trace_error(j), "trace.json: /mode: expected \"lecture\" or \"exact\", got \"fast\"");
  j = good;
  j["result"]["object"] = "Q";
  ASSERT_EQ(good["result"]["hit"], true);
  EXPECT_EQ(trace_error(j), "trace.json: /result/object: unknown object \"Q\"");
  j = good;
  j["stats"]["object_tests"] = -1;
  EXPECT_EQ(trace_error(j),
            "trace.json: /stats/object_tests: must be an integer from 0 to 2147483647, got -1");
  j = good;
  j["tree"]["root"]["children"][0].erase("objects");
  if (!good["tree"]["root"]["children"][0].contains("split")) {
    EXPECT_EQ(trace_error(j),
              "trace.json: /tree/root/children/0: missing member \"objects\" (a trace's tree lists "
              "every leaf's objects)");
  }

  // The first leaf step and the first inner step.
  std::size_t leaf = 0;
  std::size_t inner = 0;
  for (std::size_t i = 0; i < good["steps"].size(); ++i) {
    if (!leaf && good["steps"][i]["action"] == "leaf") leaf = i;
    if (!inner && good["steps"][i]["action"] == "inner") inner = i;
  }
  ASSERT_GT(leaf, 0u);
  ASSERT_GT(inner, 0u);
  const std::string at = "trace.json: /steps/" + std::to_string(leaf);
  j = good;
  j["steps"][leaf]["tested"][0]["object"] = "Q";
  EXPECT_EQ(trace_error(j), at + "/tested/0/object: unknown object \"Q\"");
  j = good;
  j["steps"][leaf]["action"] = "inner";
  EXPECT_EQ(trace_error(j), at + "/node: node " +
                                std::to_string(good["steps"][leaf]["node"].get<int>()) +
                                " is a leaf, not an inner node");
  j = good;
  j["steps"][leaf].erase("tested");
  EXPECT_EQ(trace_error(j), at + ": missing member \"tested\"");
  j = good;
  j["steps"][leaf]["t_exit"] = -1;
  EXPECT_EQ(trace_error(j), at + "/t_exit: must be a finite number >= 0, got -1");
  j = good;
  j["steps"][inner]["near"] = j["steps"][inner]["node"];
  EXPECT_EQ(trace_error(j), "trace.json: /steps/" + std::to_string(inner) + "/near: node " +
                                std::to_string(good["steps"][inner]["node"].get<int>()) +
                                " is not a child of node " +
                                std::to_string(good["steps"][inner]["node"].get<int>()));
  j = good;
  j["steps"][inner]["case"] = "middle";
  EXPECT_EQ(trace_error(j), "trace.json: /steps/" + std::to_string(inner) +
                                "/case: expected \"near\", \"far\" or \"both\", got \"middle\"");
  j = good;
  j["steps"][inner]["pushd"] = json::array();
  EXPECT_EQ(trace_error(j),
            "trace.json: /steps/" + std::to_string(inner) +
                "/pushd: unknown member \"pushd\" (allowed here: index, action, stack, caption, "
                "node, label, t_enter, t_exit, t_split, case, reason, near, far, pushed, points, "
                "tested, accepted, best, hit_outside_cell, stack_blocks, crossed, boxes, grid)");
}

// ---------------------------------------------------------------------------
// Files

TEST(JsonIoFile, WriteThenReadKeepsUtf8Readable) {
  const std::string path = temp_path("utf8.json");
  const json value = {{"label", "\xE2\x88\x85"}, {"n", 1.5}};
  write_json_file(value, path);
  const std::string text = slurp(path);
  EXPECT_EQ(text, "{\n  \"label\": \"\xE2\x88\x85\",\n  \"n\": 1.5\n}\n");
  EXPECT_EQ(read_json_file(path), value);
}

TEST(JsonIoFile, InvalidUtf8IsReplacedNotThrown) {
  const std::string path = temp_path("bad-utf8.json");
  write_json_file(json{{"label", std::string("a\xFF")}}, path);
  EXPECT_EQ(slurp(path), "{\n  \"label\": \"a\xEF\xBF\xBD\"\n}\n");
}

TEST(JsonIoFile, MissingFileIsAnInputError) {
  const std::string path = temp_path("does-not-exist.json");
  EXPECT_EQ(error_of([&] { read_json_file(path); }),
            path + ": cannot read file: No such file or directory");
  const std::string dir = temp_path("");
  EXPECT_EQ(error_of([&] { read_json_file(dir); }), dir + ": cannot read file: Is a directory");
}

TEST(JsonIoFile, ADeviceIsRefusedBeforeItIsRead) {
  EXPECT_EQ(error_of([] { read_json_file("/dev/zero"); }),
            "/dev/zero: cannot read file: not a regular file");
  EXPECT_EQ(error_of([] { read_json_file("/dev/null"); }),
            "/dev/null: cannot read file: not a regular file");
}

TEST(JsonIoFile, BrokenFileNamesItsPath) {
  const std::string path = temp_path("broken.json");
  std::ofstream(path) << "{\n  \"format\": \"scenetree/scene@1\",\n  \"objects\": [}\n";
  EXPECT_EQ(error_of([&] { read_json_file(path); }),
            path + ": line 3, column 15: invalid JSON: unexpected '}', expected a value");
}

TEST(JsonIoFile, TooLargeFileIsRejected) {
  const std::string path = temp_path("large.json");
  { std::ofstream(path) << "[]"; }
  std::filesystem::resize_file(path, kMaxFileBytes + 1);  // sparse: cheap
  EXPECT_EQ(error_of([&] { read_text_file(path); }), path + ": file too large: more than 64 MiB");
  std::filesystem::remove(path);
}

TEST(JsonIoFile, UnwritablePathIsAnEnvironmentError) {
  const std::string path = temp_path("no-such-dir/out.json");
  try {
    write_json_file(json::object(), path);
    ADD_FAILURE() << "no EnvironmentError";
  } catch (const EnvironmentError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + path + ": No such file or directory");
  }
}

TEST(JsonIoFile, FormatOfDocuments) {
  EXPECT_EQ(format_of(lecture_scene_json()), kSceneFormat);
  EXPECT_EQ(format_of(json::array()), "");
  EXPECT_EQ(format_of(json{{"format", 3}}), "");
}

TEST(JsonIoFile, NumbersPrintIntegralValuesAsIntegers) {
  EXPECT_EQ(number_to_json(16.0).dump(), "16");
  EXPECT_EQ(number_to_json(-0.0).dump(), "0");
  EXPECT_EQ(number_to_json(4.2).dump(), "4.2");
  EXPECT_EQ(number_to_json(1e300).dump(), "1e+300");
  EXPECT_EQ(format_number(12.0), "12");
  EXPECT_EQ(format_number(0.1), "0.1");
}

// A member's name with a line break in it (found by the fuzz harnesses):
// the pointer and the quoted name keep the error on one line.
TEST(JsonErrors, ControlCharactersInANameKeepTheErrorOnOneLine) {
  const std::string message = error_of([] {
    scene_from_json(
        parse_json("{\"format\": \"scenetree/scene@1\", \"ob\\rje\\u0007cts\": []}", "s.json"),
        "s.json");
  });
  EXPECT_EQ(message,
            "s.json: /ob\\rje\\u0007cts: unknown member \"ob\\rje\\u0007cts\" (allowed here: "
            "format, name, bounds, objects, rays)");
  EXPECT_EQ(quote("a\nb\tc"), "\"a\\nb\\tc\"");
}

}  // namespace
}  // namespace scenetree::io
