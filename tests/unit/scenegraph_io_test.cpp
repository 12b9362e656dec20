// Scene-graph files: the contract's example read, evaluated and written as
// the contract shows; round trips; the exact error (file, pointer, message)
// for every kind of bad input; the evaluation and trace files.
#include <scenetree/io/scenegraph_io.hpp>

#include <gtest/gtest.h>

#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/io/json_io.hpp>

namespace scenetree::io {
namespace {

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.message();
  }
  return "<no InputError>";
}

const char* const kContractGraph = R"({
  "format": "scenetree/scenegraph@1",
  "semantics": "scoped",
  "root": {"type": "group", "id": "room", "children": [
    {"type": "camera", "id": "cam", "view": [0, 0, 20, 12]},
    {"type": "transform", "id": "T1", "translate": [2, 1], "children": [
      {"type": "property", "id": "wood", "texture": "wood", "fill": "#a0522d"},
      {"type": "transform", "id": "T2", "rotate": 90, "children": [
        {"type": "shape", "id": "chair", "rect": [0, 0, 2, 3]}]},
      {"type": "transform", "id": "T3", "translate": [5, 0], "children": [
        {"type": "use", "id": "table", "ref": "chair"}]}]},
    {"type": "light", "id": "lamp", "position": [3, 9], "scope": "subtree"}]}
})";

json contract_json() {
  return parse_json(kContractGraph, "g.json");
}

std::string graph_error(const json& j) {
  return error_of([&] { scenegraph_from_json(j, "g.json"); });
}

// The contract's graph with one value replaced: `pointer` -> `value`.
std::string error_with(const std::string& pointer, const json& value) {
  json j = contract_json();
  j[json::json_pointer(pointer)] = value;
  return graph_error(j);
}

TEST(SceneGraphIo, ContractExampleEvaluatesAsTheContractShows) {
  const SceneGraph g = scenegraph_from_json(contract_json(), "g.json");
  const json out = evaluation_to_json(g, evaluate(g));
  EXPECT_EQ(out["format"], "scenetree/evaluation@1");
  const json& chair = out["drawables"][0];
  EXPECT_EQ(chair["shape"], "chair");
  EXPECT_EQ(chair["path"], json::parse(R"(["room", "T1", "T2", "chair"])"));
  EXPECT_EQ(chair["matrix"], json::parse("[0, 1, -1, 0, 2, 1]"));
  EXPECT_EQ(chair["appearance"], json::parse(R"({"texture": "wood", "fill": "#a0522d"})"));
  EXPECT_EQ(chair["lights"], json::parse(R"(["lamp"])"));
  const json& table = out["drawables"][1];
  EXPECT_EQ(table["shape"], "chair");
  EXPECT_EQ(table["path"], json::parse(R"(["room", "T1", "T3", "table"])"));
  EXPECT_EQ(table["matrix"], json::parse("[1, 0, 0, 1, 7, 1]"));
  EXPECT_EQ(out["camera"]["id"], "cam");
  EXPECT_EQ(out["camera"]["matrix"], json::parse("[1, 0, 0, 1, 0, 0]"));
  EXPECT_EQ(out["stats"]["drawables"], 2);
}

TEST(SceneGraphIo, RoundTrip) {
  const SceneGraph g = scenegraph_from_json(contract_json(), "g.json");
  const json written = scenegraph_to_json(g);
  EXPECT_EQ(written, contract_json());
  const SceneGraph again = scenegraph_from_json(written, "again.json");
  EXPECT_EQ(scenegraph_to_json(again), written);
}

TEST(SceneGraphIo, EveryFieldRoundTrips) {
  const json j = json::parse(R"({
    "format": "scenetree/scenegraph@1", "name": "all", "semantics": "sequential",
    "root": {"type": "separator", "children": [
      {"type": "transform", "matrix": [2, 0, 0, 2, 1, 1], "children": []},
      {"type": "transform", "translate": [1, 2], "rotate": 45, "scale": [2, 3], "children": [
        {"type": "shape", "id": "p", "polygon": [[0, 0], [1, 0], [0, 1]], "text": "P"}]},
      {"type": "transform", "scale": 2, "children": [
        {"type": "shape", "circle": {"center": [1, 1], "radius": 0.5}},
        {"type": "shape", "segment": [[0, 0], [1, 1]]}]},
      {"type": "property", "texture": "wood", "fill": "#abc", "stroke": "black", "kd": 0.7, "ks": 0.2},
      {"type": "light", "direction": [1, -1], "scope": "following"},
      {"type": "camera", "view": [0, 0, 4, 3], "viewport": [640, 480]},
      {"type": "group", "id": "g", "children": [{"type": "use", "ref": "p"}]}]}
  })");
  const SceneGraph g = scenegraph_from_json(j, "all.json");
  EXPECT_EQ(g.semantics(), Semantics::sequential);
  EXPECT_EQ(g.name(), "all");
  EXPECT_EQ(scenegraph_to_json(g), j);
}

TEST(SceneGraphIo, CommentsAndExtensionsAreSkipped) {
  json j = contract_json();
  j["_note"] = "a comment";
  j["x-title"] = {{"en", "Room"}};
  j["root"]["children"][0]["_why"] = "the camera";
  EXPECT_NO_THROW(scenegraph_from_json(j, "g.json"));
}

TEST(SceneGraphIo, NodePointersAreInPreorder) {
  std::vector<std::string> pointers;
  const SceneGraph g = scenegraph_from_json(contract_json(), "g.json", "", &pointers);
  ASSERT_EQ(pointers.size(), static_cast<std::size_t>(g.size()));
  EXPECT_EQ(pointers[0], "/root");
  EXPECT_EQ(pointers[1], "/root/children/0");
  EXPECT_EQ(pointers[g.find("chair")], "/root/children/1/children/1/children/0");
  EXPECT_EQ(pointers[g.find("lamp")], "/root/children/2");
}

// --- errors: the pointer rule and the ids ---------------------------------------

TEST(SceneGraphIo, PointerToAnAncestorIsRejectedAtItsRef) {
  EXPECT_EQ(error_with("/root/children/1/children/2/children/0/ref", "T1"),
            "g.json: /root/children/1/children/2/children/0/ref: use \"table\" at "
            "room/T1/T3/table points to transform \"T1\" at room/T1, its own ancestor; the rule: "
            "a pointer never points to an ancestor (that would be a cycle), only to a node whose "
            "subtree is complete before it");
}

TEST(SceneGraphIo, PointerToTheRightIsRejected) {
  EXPECT_EQ(error_with("/root/children/1/children/2/children/0/ref", "lamp"),
            "g.json: /root/children/1/children/2/children/0/ref: use \"table\" at "
            "room/T1/T3/table points to light \"lamp\" at room/lamp, which lies to its right; the "
            "rule: a pointer points only to a node whose subtree is complete before it in "
            "left-to-right order");
}

TEST(SceneGraphIo, UnknownTargetAndEmptyRef) {
  EXPECT_EQ(error_with("/root/children/1/children/2/children/0/ref", "vase"),
            "g.json: /root/children/1/children/2/children/0/ref: use \"table\" at "
            "room/T1/T3/table points to \"vase\", and no node has that id; the rule: a pointer "
            "names the node it points to by its id");
  EXPECT_EQ(error_with("/root/children/1/children/2/children/0/ref", ""),
            "g.json: /root/children/1/children/2/children/0/ref: a pointer names its target's "
            "id, and this one is empty");
}

TEST(SceneGraphIo, DuplicateIdIsRejectedAtTheSecond) {
  EXPECT_EQ(error_with("/root/children/2/id", "T2"),
            "g.json: /root/children/2/id: duplicate id \"T2\": light \"T2\" at room/T2 and "
            "transform \"T2\" at room/T1/T2; the rule: every id names one node");
  EXPECT_EQ(error_with("/root/children/2/id", ""),
            "g.json: /root/children/2/id: an id must not be empty (leave it out instead)");
}

// --- errors: types and values -------------------------------------------------

TEST(SceneGraphIo, TypesAndMembers) {
  EXPECT_EQ(error_with("/root/children/0/type", "cmaera"),
            "g.json: /root/children/0/type: unknown node type \"cmaera\" (the types are group, "
            "separator, transform, property, shape, light, camera, use)");
  EXPECT_EQ(error_with("/root/children/0/fov", 60),
            "g.json: /root/children/0/fov: unknown member \"fov\" (allowed here: type, id, view, "
            "viewport)");
  EXPECT_EQ(error_with("/root/children/1/children/1/children/0/children", json::array()),
            "g.json: /root/children/1/children/1/children/0/children: a shape has no children "
            "(only a group, a separator and a transform do)");
  json no_type = contract_json();
  no_type["root"]["children"][0].erase("type");
  EXPECT_EQ(graph_error(no_type),
            "g.json: /root/children/0: missing member \"type\" (one of group, separator, "
            "transform, property, shape, light, camera, use)");
  EXPECT_EQ(error_with("/root/children/0", 7),
            "g.json: /root/children/0: expected a node (an object with a \"type\"), got number 7");
  EXPECT_EQ(error_with("/root/children", "none"),
            "g.json: /root/children: expected an array, got string \"none\"");
}

TEST(SceneGraphIo, DocumentLevel) {
  EXPECT_EQ(error_with("/format", "scenetree/scene@1"),
            "g.json: /format: expected \"scenetree/scenegraph@1\", got \"scenetree/scene@1\"");
  EXPECT_EQ(error_with("/semantics", "inventor"),
            "g.json: /semantics: unknown semantics \"inventor\" (scoped or sequential)");
  json no_root = contract_json();
  no_root.erase("root");
  EXPECT_EQ(graph_error(no_root), "g.json: missing member \"root\"");
  EXPECT_EQ(graph_error(json::array()),
            "g.json: expected an object (a document with \"format\": "
            "\"scenetree/scenegraph@1\"), got an array");
}

TEST(SceneGraphIo, TransformValues) {
  const std::string t1 = "/root/children/1";
  EXPECT_EQ(error_with(t1 + "/scale", 0),
            "g.json: /root/children/1/scale: a scale of 0 would flatten the subtree to nothing");
  EXPECT_EQ(error_with(t1 + "/scale", "big"),
            "g.json: /root/children/1/scale: expected a number or [sx, sy], got string \"big\"");
  EXPECT_EQ(error_with(t1 + "/matrix", json::parse("[1, 0, 0, 1, 0, 0]")),
            "g.json: /root/children/1/matrix: a matrix excludes \"translate\", \"rotate\" and "
            "\"scale\": give one or the others");
  EXPECT_EQ(error_with(t1 + "/translate", json::parse("[1, 2, 3]")),
            "g.json: /root/children/1/translate: expected a point [x, y], got an array of 3 "
            "elements");
  EXPECT_EQ(error_with(t1 + "/rotate", "90"),
            "g.json: /root/children/1/rotate: expected a number, got string \"90\"");
  EXPECT_EQ(error_with(t1 + "/rotate", 1e300),
            "g.json: /root/children/1/rotate: must be a number between -1e15 and 1e15, got 1e+300");
  json m = contract_json();
  m["root"]["children"][1].erase("translate");
  m["root"]["children"][1]["matrix"] = json::parse("[1, 2, 2, 4, 0, 0]");
  EXPECT_EQ(graph_error(m),
            "g.json: /root/children/1/matrix: the matrix is singular (a*d - b*c = 0)");
  m["root"]["children"][1]["matrix"] = json::parse("[1, 2, 2, 4, 0]");
  EXPECT_EQ(graph_error(m),
            "g.json: /root/children/1/matrix: expected an array of 6 elements, got 5");
}

TEST(SceneGraphIo, PropertyValues) {
  const std::string wood = "/root/children/1/children/0";
  EXPECT_EQ(error_with(wood + "/fill", "bluish"),
            "g.json: /root/children/1/children/0/fill: not a colour: \"bluish\" (write "
            "\"#rrggbb\", \"#rgb\" or a name such as black, white, red, brown)");
  EXPECT_EQ(error_with(wood + "/kd", 2),
            "g.json: /root/children/1/children/0/kd: must be a number from 0 to 1, got 2");
  EXPECT_EQ(error_with(wood + "/texture", ""),
            "g.json: /root/children/1/children/0/texture: a texture name must not be empty");
  json empty = contract_json();
  empty["root"]["children"][1]["children"][0] = {{"type", "property"}};
  EXPECT_EQ(graph_error(empty),
            "g.json: /root/children/1/children/0: a property sets at least one of \"texture\", "
            "\"fill\", \"stroke\", \"kd\", \"ks\"");
}

TEST(SceneGraphIo, ShapeLightAndCameraValues) {
  const std::string chair = "/root/children/1/children/1/children/0";
  EXPECT_EQ(error_with(chair + "/circle", {{"center", {0, 0}}, {"radius", 1}}),
            "g.json: /root/children/1/children/1/children/0/circle: a shape has exactly one "
            "geometry, and this one has \"rect\" already");
  EXPECT_EQ(error_with(chair + "/rect", json::parse("[2, 0, 0, 3]")),
            "g.json: /root/children/1/children/1/children/0/rect: xmin (2) must not exceed xmax "
            "(0)");
  EXPECT_EQ(error_with("/root/children/2/scope", "room"),
            "g.json: /root/children/2/scope: unknown scope \"room\" (subtree, following or "
            "global)");
  EXPECT_EQ(error_with("/root/children/2/direction", json::parse("[0, 0]")),
            "g.json: /root/children/2/direction: a light has a \"position\" or a \"direction\", "
            "not both");
  EXPECT_EQ(error_with("/root/children/0/view", json::parse("[0, 0, 0, 12]")),
            "g.json: /root/children/0/view: the view must have a width and a height (xmin < xmax, "
            "ymin < ymax)");
  EXPECT_EQ(error_with("/root/children/0/viewport", json::parse("[0, 10]")),
            "g.json: /root/children/0/viewport: expected [width, height], both > 0, got an array");
}

TEST(SceneGraphIo, DeepNestingIsRejected) {
  // A chain of groups deeper than the graph's limit (but within JSON's).
  json node = {{"type", "shape"}, {"rect", {0, 0, 1, 1}}};
  for (int i = 0; i < kMaxGraphDepth + 5; ++i)
    node = {{"type", "group"}, {"children", json::array({node})}};
  const json doc = {{"format", kSceneGraphFormat}, {"root", node}};
  const std::string e = graph_error(doc);
  EXPECT_NE(e.find("nodes nested deeper than 200 levels"), std::string::npos) << e;
}

std::string g_name(int k) {
  std::string name = "g";
  name += std::to_string(k);
  return name;
}

TEST(SceneGraphIo, EvaluationErrorsPointAtTheNode) {
  // A doubling chain of pointers: the limit's error names the node's pointer.
  json root = {{"type", "group"}, {"children", json::array()}};
  root["children"].push_back({{"type", "shape"}, {"id", "g0"}, {"rect", {0, 0, 1, 1}}});
  for (int k = 1; k <= 40; ++k) {
    root["children"].push_back(
        {{"type", "group"},
         {"id", g_name(k)},
         {"children", json::array({{{"type", "use"}, {"ref", g_name(k - 1)}},
                                   {{"type", "use"}, {"ref", g_name(k - 1)}}})}});
  }
  const json doc = {{"format", kSceneGraphFormat}, {"root", root}};
  std::vector<std::string> pointers;
  const SceneGraph g = scenegraph_from_json(doc, "chain.json", "", &pointers);
  try {
    evaluate(g);
    FAIL() << "no error";
  } catch (const SceneGraphError& e) {
    EXPECT_EQ(e.problem().rule, GraphRule::too_many_drawables);
    const InputError input = to_input_error(e, "chain.json", pointers);
    EXPECT_EQ(input.where(), "/root/children/0");
    EXPECT_NE(input.message().find("beyond 1000000"), std::string::npos) << input.message();
  }
}

// --- the trace file ---------------------------------------------------------------

TEST(SceneGraphIo, TraceFile) {
  const SceneGraph g = scenegraph_from_json(contract_json(), "g.json");
  EvaluationTrace trace;
  const Evaluation e = evaluate(g, trace);
  const json t = evaluation_trace_to_json(g, e, trace);
  EXPECT_EQ(t["format"], "scenetree/trace@1");
  EXPECT_EQ(t["structure"], "scenegraph");
  EXPECT_EQ(t["graph"], contract_json());
  EXPECT_EQ(t["result"], evaluation_to_json(g, e));
  ASSERT_EQ(t["steps"].size(), trace.steps.size());
  const json& enter_t2 = t["steps"][7];
  EXPECT_EQ(enter_t2["action"], "enter");
  EXPECT_EQ(enter_t2["id"], "T2");
  EXPECT_EQ(enter_t2["type"], "transform");
  EXPECT_EQ(enter_t2["path"], json::parse(R"(["room", "T1", "T2"])"));
  EXPECT_EQ(enter_t2["stack"], json::parse("[0, 2, 4]"));
  EXPECT_EQ(enter_t2["transforms"],
            json::parse(R"([{"node": 2, "id": "T1", "matrix": [1, 0, 0, 1, 2, 1]},
                            {"node": 4, "id": "T2", "matrix": [0, 1, -1, 0, 0, 0]}])"));
  EXPECT_EQ(enter_t2["matrix"], json::parse("[0, 1, -1, 0, 2, 1]"));
  EXPECT_EQ(enter_t2["product"], "T1·T2");
  EXPECT_EQ(enter_t2["state"],
            json::parse(R"({"appearance": {"texture": "wood", "fill": "#a0522d"}, "lights": []})"));
  EXPECT_EQ(enter_t2["saved"].size(), 3u);  // room, T1 and T2 saved the state
  EXPECT_EQ(enter_t2["lights"], json::parse(R"(["lamp"])"));
  EXPECT_EQ(enter_t2["drawn"], 0);
  const json& target = t["steps"][13];
  EXPECT_EQ(target["through"], 7);  // the use "table"
  EXPECT_EQ(target["drawable"], 1);
  EXPECT_EQ(target["path"], json::parse(R"(["room", "T1", "T3", "table"])"));
  EXPECT_EQ(t["steps"][16]["restored"], true);
  EXPECT_EQ(t["steps"].back()["action"], "done");
  EXPECT_EQ(t["steps"].back()["drawn"], 2);
}

TEST(SceneGraphIo, PathsUseIndicesForNodesWithoutId) {
  const json j = json::parse(R"({"format": "scenetree/scenegraph@1",
    "root": {"type": "group", "children": [
      {"type": "light", "position": [0, 0], "scope": "global"},
      {"type": "transform", "translate": [1, 0], "children": [{"type": "shape", "rect": [0, 0, 1, 1]}]}]}})");
  const SceneGraph g = scenegraph_from_json(j, "g.json");
  const json out = evaluation_to_json(g, evaluate(g));
  EXPECT_EQ(out["drawables"][0]["path"], json::parse("[0, 1, 0]"));
  EXPECT_EQ(out["drawables"][0]["shape"], nullptr);
  EXPECT_EQ(out["drawables"][0]["lights"], json::parse(R"(["0/0"])"));
  EXPECT_EQ(out["camera"], nullptr);
}

}  // namespace
}  // namespace scenetree::io
