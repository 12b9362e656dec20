// What a student hands in (scenetree/submission@1): the steps of a traversal
// or the trees of a build, read from JSON or from the hand-writable text
// notation of docs/notation.md, and written back in both forms. Everything
// is checked: errors are InputError with the JSON pointer, or the line and
// column and what was expected.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <scenetree/core/geometry.hpp>
#include <scenetree/core/structure_kind.hpp>
#include <scenetree/core/volumes.hpp>

namespace scenetree::grade {

inline constexpr const char* kSubmissionFormat = "scenetree/submission@1";

/// Sanity limits: a submission is typed by hand, so these are generous.
inline constexpr std::size_t kMaxSubmissionBytes = 1u << 20;  ///< 1 MiB
inline constexpr std::size_t kMaxSteps = 2000;
inline constexpr std::size_t kMaxTreeNodes = 20000;
inline constexpr int kMaxSubmittedDepth = 64;  ///< the root has depth 0
inline constexpr std::size_t kMaxNameLength = 200;

/// One step as the student wrote it; nodes named by their lecture labels.
/// Members the student left out are empty optionals.
struct SubmittedStep {
  bool start = false;                  ///< the optional first step: only the stack (the root)
  std::string node;                    ///< the node popped
  std::optional<std::string> kd_case;  ///< "near", "far" or "both"
  std::optional<std::vector<std::string>> pushed;
  std::optional<std::vector<std::string>> stack;   ///< after the step, bottom first
  std::optional<std::vector<std::string>> tested;  ///< the bodies tested in a leaf
  bool pruned = false;  ///< bvh: the node is dropped, its box begins beyond the nearest hit
  std::string where;    ///< "/steps/3" or "line 5" (for messages)
};

/// One node of a submitted tree. Cells are not written: they follow from the
/// splits. A cut may lie anywhere (checking it is the grader's job).
struct SubmittedNode {
  bool inner = false;
  int axis = -1;                     ///< kdtree inner: 0 = x, 1 = y
  std::optional<Rect> box;           ///< bvh: the node's box, when written
  double at = 0;                     ///< kdtree inner: the cut coordinate
  std::vector<int> children;         ///< indices into SubmittedTree::nodes
  std::vector<std::string> objects;  ///< leaf: body ids as written
  int depth = 0;
  std::string where;
};

struct SubmittedTree {
  /// kdtree, quadtree or bvh (the structures whose builds are graded); the
  /// text notation knows it at its first inner node.
  std::optional<StructureKind> structure;
  std::vector<SubmittedNode> nodes;  ///< preorder, root = 0
  std::string where;
};

/// One bounding volume as the student wrote it (docs/notation.md, "Bounding
/// volumes"): a circle, or the corners of a box or a convex polygon.
struct SubmittedVolume {
  VolumeKind kind = VolumeKind::circle;
  Circle circle;             ///< circle
  std::vector<Vec2> points;  ///< aabb: min, max; obb, kdop, hull: the corners in order
  std::string where;
};

/// The volumes of one object of the scene, and the order from the tightest.
struct SubmittedObjectVolumes {
  std::string object;
  std::vector<SubmittedVolume> volumes;  ///< each kind at most once
  std::vector<VolumeKind> tightest;      ///< from the tightest; empty when not given
  std::string tightest_where;
  std::string where;
};

/// One node of a submitted circle hierarchy: its quadrant path from the root
/// (0 = SW, 1 = SE, 2 = NW, 3 = NE; empty for the root) and its circle.
struct SubmittedCircleNode {
  std::vector<int> path;
  bool leaf = false;
  Circle circle;
  std::string where;
};

struct Submission {
  std::string file;  ///< where it came from (for messages)
  std::string exercise;
  std::string student;  ///< as written: make it a file name with safe_file_name()
  std::vector<SubmittedStep> steps;
  bool has_steps = false;
  bool has_result = false;
  std::optional<std::string> result;  ///< the body hit first; nullopt = no hit
  /// A point query's result: the bodies holding the point (several may).
  std::vector<std::string> result_set;
  std::vector<SubmittedTree> trees;
  /// Scene-graph exercises, read by scenegraph_grade.cpp: the submitted graph
  /// (a scenegraph@1 document), the evaluation order and the drawn shapes as
  /// written. Null when absent.
  nlohmann::ordered_json graph = nullptr;
  nlohmann::ordered_json order = nullptr;
  nlohmann::ordered_json drawn = nullptr;
  std::string graph_pointer = "/graph";  ///< where `graph` sits in the file ("" for a bare graph)
  /// Read from the text notation: where each step of `order` and each entry
  /// of `drawn` was written ("line 5, column 1"); empty for JSON.
  std::vector<std::string> order_where, drawn_where;
  /// Bounding-volume exercises (volumes_grade.cpp): the volumes per object;
  /// the circle hierarchy's nodes and the answer "a node has MIN to MAX children".
  std::vector<SubmittedObjectVolumes> volumes;
  std::vector<SubmittedCircleNode> circle_nodes;
  std::optional<std::array<int, 2>> children_range;
  std::string children_where;
};

/// Reads a submission: JSON when the text starts with "{" (after blanks),
/// the text notation otherwise. `file` names it in errors.
Submission parse_submission(const std::string& text, const std::string& file);
/// Reads a submission file (at most kMaxSubmissionBytes).
Submission read_submission(const std::string& path);

Submission submission_from_json(const nlohmann::ordered_json& value, const std::string& file);
nlohmann::ordered_json submission_to_json(const Submission& submission);

/// The text notation (docs/notation.md).
Submission submission_from_text(const std::string& text, const std::string& file);
std::string submission_to_text(const Submission& submission);

/// A student id as a file name: letters, digits, ".", "-" and "_" kept,
/// everything else "_", no leading dot, at most 64 characters; "student"
/// when nothing is left. A changed id gets a short hash of the original, so
/// that two different ids never share a file.
std::string safe_file_name(const std::string& id);

}  // namespace scenetree::grade
