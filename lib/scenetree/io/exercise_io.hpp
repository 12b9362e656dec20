// Exercise files (scenetree/exercise@1): one of the lecture's exercises or a
// variant, with its scene and tree (embedded, or paths relative to the file).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <scenetree/core/query.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/scenegraph/scenegraph.hpp>
#include <scenetree/trace/trace.hpp>

namespace scenetree::io {

inline constexpr const char* kExerciseFormat = "scenetree/exercise@1";

struct ExerciseParams {
  int max_depth = 8;
  int max_objects = 1;
  std::string split = "midpoint";
  TraversalMode mode = TraversalMode::lecture;
  bool mailbox = false;
  std::string method = "bottom-up";  ///< bvh: bottom-up, median or sah
  int nx = 0;                        ///< grid: cells per axis; 0: chosen from the object count
  int ny = 0;
  /// Grading of traversals: what follows the first mistake ("stop",
  /// "continue" or "resync"; see docs/grading.md).
  std::string after_mistake = "continue";
  // Bounding volumes (kinds "volumes" and "circletree-build"; docs/grading.md).
  double enclose_tolerance = 0.02;  ///< how far the shape may stick out, as a part of its size
  double area_full = 0.05;          ///< an area up to this much above the least: full points
  double area_zero = 0.30;          ///< falling linearly to none at this much above
  int leaf_edges = 3;               ///< circle hierarchy: a cell with fewer edges is a leaf
};

struct Exercise {
  std::string file;  ///< where it was read from ("" when built in code)
  std::string id;
  std::string kind;
  Caption title;
  Caption task;
  Scene scene;
  std::string scene_file;  ///< the file the scene came from (the exercise's own when embedded)
  std::optional<TreeModel> tree;
  std::vector<bool> leaf_objects_given;
  std::string tree_file;
  int ray = 0;                ///< which of the scene's rays the exercise is about
  std::optional<Vec2> point;  ///< a point query's point ("point": [x, y])
  ExerciseParams params;
  double points = 10;
  /// Read by the grade layer, which checks them ("rubric": weights of the
  /// score; "parts": further parts of a build exercise). Null when absent.
  nlohmann::ordered_json rubric;
  /// What a graded run shows a student: "answer", "where" or "score" (the
  /// grade layer checks it; "" = its default, "where").
  std::string reveal;
  nlohmann::ordered_json parts;
  /// Scene-graph exercises (kinds "scenegraph-..."): the reference graph,
  /// given by "graph" instead of a scene (a path or embedded).
  std::optional<SceneGraph> graph;
  std::string graph_file;
};

/// True for the kinds graded on a scene graph ("scenegraph-build", ...).
bool is_scenegraph_kind(const std::string& kind);

/// True for the bounding-volume kinds ("volumes", "circletree-build").
bool is_volume_kind(const std::string& kind);

/// The kinds this version knows.
const std::vector<std::string>& exercise_kinds();

/// Reads an exercise; `scene` and `tree` given as strings are read relative to
/// the exercise file's folder. `text` is the file's content when it does not
/// come from disk (built-in exercises); `base_dir` then resolves paths.
Exercise exercise_from_json(const nlohmann::ordered_json& value, const std::string& file,
                            const std::string& base_dir);
Exercise read_exercise(const std::string& path);
/// The exercise as a self-contained document: the scene and the tree
/// embedded, every parameter written out (exercise_from_json reads it back
/// to an equal exercise; variants are written this way).
nlohmann::ordered_json exercise_to_json(const Exercise& ex);
/// The structure an exercise is about: its kind up to the first "-" ("kdtree", "bvh", ...).
std::string structure_of(const Exercise& ex);
/// The structure an exercise kind names ("kdtree-build": kdtree), or nullopt
/// ("volumes", "scenegraph-eval").
std::optional<StructureKind> structure_kind_of(const std::string& kind);

}  // namespace scenetree::io
