// The structures by kind, and the facts about each that reading, drawing and
// grading ask instead of comparing names. The facts are declared here, below
// the node model that carries the kind; each structure states them in its one
// entry of the registry (structures/registry.hpp), which answers these calls.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace scenetree {

/// The built-in structures. The set is open: a registered structure (a test's,
/// a user's own) gets the next value after these (structures/registry.hpp).
enum class StructureKind : std::uint8_t { kdtree, quadtree, bvh, grid, bsp, circletree, obbtree };

/// How a structure's nodes look in the node model, and so in a tree file.
enum class NodeLayout {
  axis_cuts,     ///< inner: split {axis, at}, children [low, high] (kdtree)
  quadrants,     ///< inner: cut at the cell's centre, children [SW, SE, NW, NE] (quadtree)
  lines,         ///< inner: split line a*x + b*y = c, children [back, front]; regions (bsp)
  boxes,         ///< every node its box, which may overlap its siblings' (bvh)
  body_volumes,  ///< a circle or an oriented box per node, a hierarchy per body (circletree, ...)
  cells,         ///< a root over nx * ny cells (grid)
};

/// A word or a phrase in both languages of the captions.
struct Words {
  std::string en{};
  std::string cs{};
};

/// What the readers, the renderer and the grader need to know of a structure.
struct StructureFacts {
  std::string name{};  ///< "kdtree": in files and on the command line
  NodeLayout layout = NodeLayout::axis_cuts;
  Words title{};  ///< a tree diagram's heading: "Quadtree"
  Words noun{};   ///< in a sentence: "quadtree"
  /// A node's bounding volume in English ("obálka" in Czech fits them all).
  std::string volume_word = "box";
  std::string volume_words = "boxes";
  /// The children of an inner node in order ({"SW", "SE", "NW", "NE"}); empty
  /// when an inner node has any number of them.
  std::vector<std::string> child_names{};
  /// Inner steps take the lecture's step 6: the near child, the far child or both.
  bool near_far = false;
  /// Nodes are bounding volumes that may overlap: a node opened pre-tests its
  /// children's volumes, and a volume beyond the nearest hit is pruned.
  bool bounding_volumes = false;
  /// The traversal walks from cell to cell without a stack (no tree diagram).
  bool cell_walk = false;
  /// Which exercises of this structure the grader grades.
  bool traversal_graded = false;
  bool build_graded = false;
  bool point_query_graded = false;
};

/// The facts of a kind (std::out_of_range for a kind never registered).
const StructureFacts& structure_facts(StructureKind kind);
/// Its name, as files and the command line spell it.
const std::string& to_string(StructureKind kind);

}  // namespace scenetree
