// The playground's C++ side: one session holds a scene, a structure with its
// options and a ray; every change rebuilds and retraces, and a step is drawn
// as a display list for the page to paint. Requests and answers are JSON in
// the project's formats, so that the same code serves the WebAssembly page
// (wasm_api.cpp) and the native tests.
//
//   Session session;
//   session.handle(R"({"op": "load", "document": {...an exercise or a scene...}})");
//   session.handle(R"({"op": "update", "ray": {"origin": [1, 2], "direction": [1, 0]}})");
//   session.handle(R"({"op": "frame", "step": 3})");
//   session.handle(R"({"op": "grade", "submission": "1: 6.3, stack 3 A\n..."})");
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/structures/registry.hpp>
#include <scenetree/trace/trace.hpp>

namespace scenetree::playground {

using json = nlohmann::ordered_json;

/// The build and traversal options the page's controls set, by the
/// command line's names: {"max_depth": 3 | null, "max_objects": 1, "split":
/// "midpoint", "method": "bottom-up", "volume": "aabb", "cells": [nx, ny] |
/// null, "candidates": 64, "leaf_edges": 3, "density": 2, "mode": "lecture",
/// "mailbox": false, "tree": "exercise" | "build", "language": "en"}.
struct Options {
  std::optional<int> max_depth;
  int max_objects = 1;
  std::string split = "midpoint";
  std::string method = "bottom-up";
  std::string volume = "aabb";
  std::optional<std::pair<int, int>> cells;
  int candidates = 64;
  int leaf_edges = 3;
  double density = 2;
  TraversalMode mode = TraversalMode::exact;
  bool mailbox = false;
  bool exercise_tree = false;  ///< the exercise's own tree instead of a built one
  std::string language = "en";
};
json options_to_json(const Options& options);
/// Members left out keep `base`'s values; InputError with the pointer when one is wrong.
Options options_from_json(const json& value, const Options& base);

class Session {
 public:
  /// One request, one answer, as JSON text; never throws: a wrong request
  /// answers {"error": "POINTER: what is wrong"} and leaves the state as it
  /// was.
  std::string handle(const std::string& request);
  /// The same, read back as JSON (for the native tests).
  json handle(const json& request);

 private:
  json load(const json& request);
  json update(const json& request);
  // The answers that carry a display list give their text: written
  // directly, without a JSON value of thousands of operations in between.
  std::string frame(const json& request) const;
  std::string locate(const json& request) const;
  std::string grade(const json& request) const;
  json state() const;
  void retrace();

  std::optional<io::Exercise> exercise_;
  /// The exercise prepared for grading (its reference solution), once.
  std::shared_ptr<const grade::GradingExercise> grading_;
  json exercise_scene_;  ///< the exercise's scene as read: its tree's leaf lists hold while it is
                         ///< unchanged
  Scene scene_;
  std::string structure_ = "kdtree";
  Options options_;
  Ray ray_;
  std::optional<Structure> built_;
  Trace trace_;
};

}  // namespace scenetree::playground
