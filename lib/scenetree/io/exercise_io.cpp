#include <scenetree/io/exercise_io.hpp>

#include <algorithm>
#include <filesystem>

#include <scenetree/core/error.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/io/scenegraph_io.hpp>
#include <scenetree/structures/registry.hpp>

namespace scenetree::io {
namespace {

Caption read_caption(const Reader& r) {
  ObjectReader o(r, {"en", "cs"});
  Caption c;
  c.en = o.required("en").string();
  c.cs = o.required("cs").string();
  return c;
}

// A member that is either an embedded document or a path relative to base_dir.
struct Embedded {
  json document;
  std::string file;     ///< the file its errors name
  std::string pointer;  ///< where it sits in that file
};

Embedded resolve(const Reader& r, const std::string& base_dir) {
  if (r.value().is_string()) {
    const std::string& relative = r.string();
    if (relative.empty()) r.fail("must be a path or an embedded document");
    const std::filesystem::path path = std::filesystem::path(base_dir) / relative;
    try {
      return {read_json_file(path.string()), path.string(), ""};
    } catch (const InputError& e) {
      // A file that cannot be read is the exercise's mistake: name its member.
      // (What is wrong inside a file that was read names that file.)
      if (e.where().empty()) r.fail(e.message());
      throw;
    }
  }
  if (!r.value().is_object())
    r.fail("must be a path or an embedded document, got " + describe(r.value()));
  return {r.value(), r.file(), r.pointer()};
}

}  // namespace

const std::vector<std::string>& exercise_kinds() {
  static const std::vector<std::string> kinds = {
      "kdtree-build", "quadtree-build", "bvh-build", "kdtree-traversal", "quadtree-traversal",
      "bvh-traversal", "bvh-point-query", "grid-traversal", "bsp-build", "bsp-traversal",
      "quadtree-point-query", "kdtree-point-query", "bsp-point-query",
      // Scene graphs (the grade layer's scenegraph_grade.cpp).
      "scenegraph-build", "scenegraph-pointers", "scenegraph-order",
      // Bounding volumes (the grade layer's volumes_grade.cpp).
      "volumes", "circletree-build"};
  return kinds;
}

bool is_volume_kind(const std::string& kind) {
  return kind == "volumes" || kind == "circletree-build";
}

bool is_scenegraph_kind(const std::string& kind) {
  return kind.rfind("scenegraph-", 0) == 0;
}

Exercise exercise_from_json(const json& value, const std::string& file,
                            const std::string& base_dir) {
  Reader root(value, file, "");
  ObjectReader o(root, {"format", "id", "kind", "title", "task", "scene", "tree", "ray", "point",
                        "params", "points", "rubric", "parts", "graph", "reveal"});
  Exercise ex;
  ex.file = file;
  const Reader format = o.required("format");
  if (format.string() != kExerciseFormat)
    format.fail("expected \"" + std::string(kExerciseFormat) + "\", got " + quote(format.string()));
  ex.id = o.required("id").string();
  if (ex.id.empty()) o.required("id").fail("must not be empty");
  const Reader kind = o.required("kind");
  ex.kind = kind.string();
  const auto& kinds = exercise_kinds();
  if (std::find(kinds.begin(), kinds.end(), ex.kind) == kinds.end())
    kind.fail("unknown exercise kind " + quote(ex.kind));
  if (auto t = o.optional("title")) ex.title = read_caption(*t);
  if (auto t = o.optional("task")) ex.task = read_caption(*t);
  if (auto v = o.optional("reveal")) {
    ex.reveal = v->string();
    if (ex.reveal != "answer" && ex.reveal != "where" && ex.reveal != "score")
      v->fail("expected \"answer\", \"where\" or \"score\", got " + quote(ex.reveal));
  }

  if (is_scenegraph_kind(ex.kind)) {
    // A scene-graph exercise has its graph instead of a scene.
    const Embedded graph = resolve(o.required("graph"), base_dir);
    ex.graph = scenegraph_from_json(graph.document, graph.file, graph.pointer);
    ex.graph_file = graph.file;
    for (const char* member : {"scene", "tree", "ray"})
      if (auto m = o.optional(member))
        m->fail("a scene-graph exercise has a \"graph\", no " + std::string(member));
    if (auto v = o.optional("points")) ex.points = v->number_at_least(0);
    if (auto v = o.optional("rubric")) ex.rubric = v->value();
    if (auto v = o.optional("params")) v->fail("a scene-graph exercise has no params");
    if (auto v = o.optional("parts")) v->fail("a scene-graph exercise has no further parts");
    return ex;
  }
  if (auto g = o.optional("graph")) g->fail("only a scene-graph exercise has a graph");
  const Embedded scene = resolve(o.required("scene"), base_dir);
  ex.scene = scene_from_json(scene.document, scene.file, scene.pointer);
  ex.scene_file = scene.file;
  if (auto t = o.optional("tree")) {
    const Embedded tree = resolve(*t, base_dir);
    ex.tree =
        tree_from_json(tree.document, ex.scene, tree.file, tree.pointer, &ex.leaf_objects_given);
    ex.tree_file = tree.file;
  }
  if (auto r = o.optional("ray")) {
    const int count = static_cast<int>(ex.scene.rays.size());
    if (count == 0) r->fail("the scene has no rays");
    ex.ray = r->integer(0, count - 1);
  }
  if (auto p = o.optional("point")) ex.point = p->point();
  if (ex.kind.ends_with("-point-query") && !ex.point)
    root.fail("a point-query exercise needs its \"point\": [x, y]");
  if (auto p = o.optional("params")) {
    ObjectReader params(
        *p, {"max_depth", "max_objects", "split", "mode", "mailbox", "method", "cells",
             "after_mistake", "enclose_tolerance", "area_full", "area_zero", "leaf_edges"});
    const bool volumes = is_volume_kind(ex.kind);
    for (const char* member : {"enclose_tolerance", "area_full", "area_zero", "leaf_edges"})
      if (auto v = params.optional(member); v && !volumes)
        v->fail("only the bounding-volume exercises have \"" + std::string(member) + "\"");
    if (auto v = params.optional("enclose_tolerance")) {
      ex.params.enclose_tolerance = v->number_at_least(0);
      if (ex.params.enclose_tolerance > 0.5) v->fail("must be at most 0.5 (of the shape's size)");
    }
    if (auto v = params.optional("area_full")) ex.params.area_full = v->number_at_least(0);
    if (auto v = params.optional("area_zero")) ex.params.area_zero = v->number_at_least(0);
    if (ex.params.area_zero <= ex.params.area_full || ex.params.area_zero > 100)
      p->fail("area_zero must be greater than area_full and at most 100");
    if (auto v = params.optional("leaf_edges")) ex.params.leaf_edges = v->integer(1, 1000000);
    if (auto v = params.optional("method")) {
      ex.params.method = v->string();
      if (ex.params.method != "bottom-up" && ex.params.method != "median" &&
          ex.params.method != "sah")
        v->fail("method must be \"bottom-up\", \"median\" or \"sah\"");
    }
    if (auto v = params.optional("cells")) {
      v->array(2, 2);
      ex.params.nx = v->element(0).integer(1, 4096);
      ex.params.ny = v->element(1).integer(1, 4096);
    }
    if (auto v = params.optional("max_depth")) ex.params.max_depth = v->integer(0, 64);
    if (auto v = params.optional("max_objects")) ex.params.max_objects = v->integer(0, 1000000);
    if (auto v = params.optional("split")) {
      ex.params.split = v->string();
      if (ex.params.split != "midpoint" && ex.params.split != "median" && ex.params.split != "sah")
        v->fail("split must be \"midpoint\", \"median\" or \"sah\"");
    }
    if (auto v = params.optional("mode")) {
      const std::string& mode = v->string();
      if (mode == "lecture")
        ex.params.mode = TraversalMode::lecture;
      else if (mode == "exact")
        ex.params.mode = TraversalMode::exact;
      else
        v->fail("mode must be \"lecture\" or \"exact\"");
    }
    if (auto v = params.optional("mailbox")) ex.params.mailbox = v->boolean();
    if (auto v = params.optional("after_mistake")) {
      ex.params.after_mistake = v->string();
      if (ex.params.after_mistake != "stop" && ex.params.after_mistake != "continue" &&
          ex.params.after_mistake != "resync")
        v->fail("after_mistake must be \"stop\", \"continue\" or \"resync\"");
    }
  }
  if (auto v = o.optional("points")) ex.points = v->number_at_least(0);
  if (auto v = o.optional("rubric")) ex.rubric = v->value();
  if (auto v = o.optional("parts")) ex.parts = v->value();
  return ex;
}

std::string structure_of(const Exercise& ex) {
  return ex.kind.substr(0, ex.kind.find('-'));
}

std::optional<StructureKind> structure_kind_of(const std::string& kind) {
  return parse_structure(std::string_view(kind).substr(0, kind.find('-')));
}

json exercise_to_json(const Exercise& ex) {
  json out;
  out["format"] = kExerciseFormat;
  out["id"] = ex.id;
  out["kind"] = ex.kind;
  out["title"] = {{"en", ex.title.en}, {"cs", ex.title.cs}};
  out["task"] = {{"en", ex.task.en}, {"cs", ex.task.cs}};
  out["scene"] = scene_to_json(ex.scene);
  if (ex.tree) out["tree"] = tree_to_json(*ex.tree, ex.scene);
  if (!ex.scene.rays.empty()) out["ray"] = ex.ray;
  if (ex.point) out["point"] = point_to_json(*ex.point);
  json params;
  params["max_depth"] = ex.params.max_depth;
  params["max_objects"] = ex.params.max_objects;
  params["split"] = ex.params.split;
  params["mode"] = ex.params.mode == TraversalMode::lecture ? "lecture" : "exact";
  params["mailbox"] = ex.params.mailbox;
  params["method"] = ex.params.method;
  if (ex.params.nx > 0 && ex.params.ny > 0) params["cells"] = {ex.params.nx, ex.params.ny};
  params["after_mistake"] = ex.params.after_mistake;
  if (is_volume_kind(ex.kind)) {
    params["enclose_tolerance"] = number_to_json(ex.params.enclose_tolerance);
    params["area_full"] = number_to_json(ex.params.area_full);
    params["area_zero"] = number_to_json(ex.params.area_zero);
    params["leaf_edges"] = ex.params.leaf_edges;
  }
  out["params"] = params;
  out["points"] = number_to_json(ex.points);
  if (!ex.rubric.is_null()) out["rubric"] = ex.rubric;
  if (!ex.reveal.empty()) out["reveal"] = ex.reveal;
  if (!ex.parts.is_null()) out["parts"] = ex.parts;
  return out;
}

Exercise read_exercise(const std::string& path) {
  const json document = read_json_file(path);
  const std::string base = std::filesystem::path(path).parent_path().string();
  return exercise_from_json(document, path, base.empty() ? "." : base);
}

}  // namespace scenetree::io
