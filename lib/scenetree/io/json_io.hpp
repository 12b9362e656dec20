// JSON for every file of the contract (scene, tree, trace), with every value
// checked: errors are InputError with the file and the JSON Pointer of the
// offending value, or the line and column where the JSON itself is broken.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <scenetree/core/error.hpp>
#include <scenetree/core/scene.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/trace/trace.hpp>

namespace scenetree::io {

// Members keep the order they are written in, so files start with "format".
using json = nlohmann::ordered_json;

inline constexpr const char* kSceneFormat = "scenetree/scene@1";
inline constexpr const char* kTreeFormat = "scenetree/tree@1";
inline constexpr const char* kTraceFormat = "scenetree/trace@1";

/// Sanity limits of the readers (hostile input must never crash or hang).
inline constexpr int kMaxJsonDepth = 512;                ///< nested arrays/objects in a document
inline constexpr int kMaxTreeDepth = 64;                 ///< a tree node's depth (root = 0)
inline constexpr int kMaxGridFileCells = 1 << 20;        ///< nx * ny of a grid in a tree file
inline constexpr int kMaxBvhChildren = 64;               ///< children of one BVH node in a file
inline constexpr std::size_t kMaxFileBytes = 64u << 20;  ///< 64 MiB

/// Parses JSON text; broken syntax throws InputError(file, "line L, column C", ...).
/// Also rejected: an empty text, numbers beyond the double range, nesting
/// deeper than kMaxJsonDepth (with line and column), duplicate member names
/// and arrays longer than kMaxArrayLength (with the JSON pointer).
json parse_json(const std::string& text, const std::string& file);
/// "line L, column C" (1-based; columns count UTF-8 characters) of a byte offset.
std::string line_column(const std::string& text, std::size_t offset);
/// Reads a whole file ("-" = stdin) of at most kMaxFileBytes; throws
/// InputError(path, "", "cannot read file: REASON") when it cannot.
std::string read_text_file(const std::string& path);
/// Reads and parses a file; a file that cannot be opened throws InputError
/// too (it is the user's input that is wrong), with an empty pointer.
json read_json_file(const std::string& path);
/// JSON text indented by two spaces, small values (points, rects, stacks,
/// short objects) on one line.
std::string to_pretty_json(const json& value);
/// Writes JSON (to_pretty_json, UTF-8) to a file, "-" for stdout; throws
/// EnvironmentError when it cannot be written.
void write_json_file(const json& value, const std::string& path);

/// The "format" member of a document ("" when missing or not a string).
std::string format_of(const json& document);

/// A number as JSON: integral values as integers (16, not 16.0).
json number_to_json(double value);
json point_to_json(Vec2 p);
/// [xmin, ymin, xmax, ymax]
json rect_to_json(const Rect& r);
/// The shape member of a scene object: {"rect": [..]}, {"circle": {..}}, ...
json shape_to_json(const Shape& shape);

// Each reader checks every value; `pointer` is where `value` sits in its file
// ("" for the document itself), so embedded documents report full pointers.
// Unknown members are rejected, except names starting with "_" or "x-".
// Coordinates must be finite and within +-kMaxCoordinate; object ids are
// unique, non-empty and free of "," (leaf labels join ids with ",").
/// The one geometry member of an object ("rect", "circle", "polygon" or
/// "segment"); `holder` and `part` name them in the errors ("an object",
/// "shape").
Shape shape_from_json(const ObjectReader& object, const std::string& holder = "an object",
                      const std::string& part = "shape");

Scene scene_from_json(const json& value, const std::string& file, const std::string& pointer = "");
json scene_to_json(const Scene& scene);

/// A ray: {"origin", "direction"} or {"origin", "to"}; the direction must not be
/// zero (nor shorter than 1e-9, which would make t overflow).
Ray ray_from_json(const json& value, const std::string& file, const std::string& pointer);
json ray_to_json(const Ray& ray);

/// Reads a tree file against its scene (objects are named by id). Ids may be
/// missing (they are the preorder index); labels are recomputed. When
/// `leaf_objects_given` is not null it receives, per node, whether the file
/// listed the node's objects. `node_pointers` (optional) receives each node's
/// JSON pointer, for errors found later (by KdTree::from_model). Structures
/// "kdtree", "quadtree", "bvh" (every node its "box", leaves their
/// "objects") and "grid" ("cells": [nx, ny]; the root's children are the
/// cells row by row from the bottom-left); trees deeper than kMaxTreeDepth
/// are rejected.
TreeModel tree_from_json(const json& value, const Scene& scene, const std::string& file,
                         const std::string& pointer = "",
                         std::vector<bool>* leaf_objects_given = nullptr,
                         std::vector<std::string>* node_pointers = nullptr);
/// The tree file: nodes nested from the root, with "stats"; every node also
/// carries its "cell" (an extension for readers, recomputed on input).
json tree_to_json(const TreeModel& tree, const Scene& scene);

/// The trace file, with the scene and the tree embedded; reading it back and
/// writing it again gives the same JSON.
json trace_to_json(const Trace& trace);
Trace trace_from_json(const json& value, const std::string& file, const std::string& pointer = "");

}  // namespace scenetree::io
