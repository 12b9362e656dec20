// Internal to the renderer: the panels a frame is made of (the scene with
// cells and the ray, the tree diagram, the stack) and what each one marks.
// frame.cpp lays them out and fills them from a trace step.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <scenetree/render/text.hpp>

namespace scenetree::render::detail {

class Canvas;

/// World (y up) to page (y down): the world rectangle fitted into a box with
/// its aspect ratio kept, centred.
struct WorldView {
  Rect world;
  double scale = 1;
  double left = 0;  ///< page x of world.min.x
  double top = 0;   ///< page y of world.max.y

  double px(double x) const { return left + (x - world.min.x) * scale; }
  double py(double y) const { return top + (world.max.y - y) * scale; }
  Box page_box() const { return {left, top, world.width() * scale, world.height() * scale}; }
};
WorldView fit_world(const Rect& world, const Box& box);

/// What the scene panel marks beside the objects.
struct SceneMarks {
  const TreeModel* tree = nullptr;  ///< cells and cuts, when set
  std::vector<Ray> rays;
  bool label_rays = false;              ///< "ray 0", ... at the origins (the scene alone)
  int current_node = -1;                ///< highlighted cell
  std::vector<char> done_nodes;         ///< per tree node: a leaf processed earlier (faded)
  std::optional<RayInterval> interval;  ///< marks P_N and P_F, and the band between them
  bool show_split = false;              ///< inner step: mark P too
  std::optional<double> t_split;
  std::string split_label;            ///< the inner node's label: P with it as subscript
  std::vector<ObjectTest> tested;     ///< leaf step: outlined hit or miss, with tags
  RayHit best;                        ///< a hit to mark, when hit()
  bool final_result = false;          ///< done step: emphasise the result
  std::vector<BvhBoxTest> box_tests;  ///< bvh inner step: children's boxes, hit or missed
  bool pruned = false;                ///< bvh prune step: the current box is dropped
  std::vector<int> entered_nodes;     ///< point query: cells (boxes) that hold the point
  std::optional<Vec2> query_point;    ///< point query: the point, marked and labelled
  /// A grader's figure: the student's wrong cells, boxes and bodies and the
  /// right ones, drawn over everything else (nullptr: none).
  const MistakeMarks* mistake = nullptr;
};

/// How a hierarchy draws the volumes of one depth: the root in the theme's
/// cell line, then purple, brown and dark teal, dashed from depth 4 on, a
/// little thinner with every depth (nested boxes and circles tell apart).
struct LevelStyle {
  Rgb color;
  double width = 1.3;
  bool dashed = false;
};
LevelStyle level_style(const Theme& theme, int depth);
/// Per node, the height of its subtree (a leaf 0), for a walk that reaches
/// every node once.
std::vector<int> subtree_heights(const TreeModel& tree);
/// `b` grown by `d` on every side.
inline Box grow(const Box& b, double d) {
  return {b.x - d, b.y - d, b.w + 2 * d, b.h + 2 * d};
}

/// The part of `box` the scene panel uses (the fitted world and its tick
/// labels), so that the neighbours can take the rest.
Box scene_panel_extent(const Canvas& canvas, const Theme& theme, const Scene& scene,
                       const SceneMarks& marks, const Box& box);
void draw_scene_panel(const Canvas& canvas, const Theme& theme, const Scene& scene,
                      const SceneMarks& marks, const Box& box);
/// Where draw_scene_panel puts the world in `box`: for a page that lays
/// handles over a drawn frame (the playground).
WorldView scene_panel_view(const Canvas& canvas, const Theme& theme, const Scene& scene,
                           const SceneMarks& marks, const Box& box);

/// What the tree diagram marks.
struct TreeMarks {
  int current = -1;              ///< the node processed in this step
  std::vector<int> stack;        ///< node ids, bottom first
  std::vector<char> done_nodes;  ///< per node: leaves processed earlier (faded)
  int near_child = -1;           ///< inner step: tagged "near" / "far"
  int far_child = -1;
  int result_leaf = -1;          ///< done step: the leaf whose hit ended the traversal
  std::vector<int> highlighted;  ///< point query: the nodes entered, drawn as current
  const MistakeMarks* mistake = nullptr;  ///< wrong nodes ringed, right ones dashed
};

/// Where the tree diagram puts its nodes (unit: the page, given the nodes'
/// widths): a tidy layout, subtrees side by side as close as their outlines
/// allow with `gap` between nodes of one row, every parent centred over its
/// first and last child, the leftmost node's left edge at 0.
struct TreeLayout {
  std::vector<double> x;  ///< the centre of every node (0 when not reached)
  /// With leaf rows, neighbouring leaves of a parent alternate between two
  /// rows, the second half a row lower (1 = the lower row): a wide flat tree
  /// (a quadtree's four leaves) takes about half the width.
  std::vector<char> lower_row;
};
TreeLayout layout_tree(const TreeModel& tree, const std::vector<double>& widths, double gap,
                       bool leaf_rows);
/// The x centres of layout_tree without leaf rows.
std::vector<double> layout_tree_x(const TreeModel& tree, const std::vector<double>& widths,
                                  double gap);
/// The tree diagram at full scale in the layout rule's three forms (plain,
/// nodes closer, leaves in two rows), each measured and laid out when first
/// asked for and kept: the frames of one trace draw the same tree with the
/// same canvas and theme, so they lay it out once. Holds a reference to the
/// tree; valid for one canvas (its text measurer) and one theme.
class TreeDiagramCache {
 public:
  explicit TreeDiagramCache(const TreeModel& tree);
  ~TreeDiagramCache();
  TreeDiagramCache(const TreeDiagramCache&) = delete;
  TreeDiagramCache& operator=(const TreeDiagramCache&) = delete;
  const TreeModel& tree() const { return tree_; }
  struct Forms;  ///< tree_view.cpp
  Forms& forms() const { return *forms_; }

 private:
  const TreeModel& tree_;
  std::unique_ptr<Forms> forms_;
};

/// `cache`, when given, holds `tree`'s layouts (the same tree, canvas and
/// theme); without it every call lays the tree out again.
void draw_tree_panel(const Canvas& canvas, const Theme& theme, const TreeModel& tree,
                     const TreeMarks& marks, const Box& box,
                     const TreeDiagramCache* cache = nullptr);
/// The width the tree diagram takes at full scale: a wider panel draws it no
/// larger, a narrower one shrinks it.
double tree_panel_width(const Canvas& canvas, const Theme& theme, const TreeModel& tree,
                        const TreeDiagramCache* cache = nullptr);
/// The narrowest width at which the diagram's labels stay legible (with the
/// layout rule's closer nodes and leaf rows), for a frame to give it room.
double tree_legible_width(const Canvas& canvas, const Theme& theme, const TreeModel& tree,
                          const TreeDiagramCache* cache = nullptr);

/// What the stack panel shows.
struct StackMarks {
  std::vector<int> stack;   ///< node ids, bottom first
  std::vector<int> pushed;  ///< pushed in this step (marked "new")
  int max_size = 0;         ///< the largest stack of the trace: fixes the box size
  const MistakeMarks* mistake = nullptr;  ///< wrong entries outlined
};
void draw_stack_panel(const Canvas& canvas, const Theme& theme, const TreeModel& tree,
                      const StackMarks& marks, const Box& box);

/// The grid's side panel instead of the tree diagram: the walk's state at step `index`.
void draw_walk_panel(const Canvas& canvas, const Theme& theme, const Trace& trace, int index,
                     const Box& box);

/// The distance of tick marks along an axis: 1, 2 or 5 times a power of ten,
/// giving about `target` ticks over `range`.
double nice_step(double range, int target);

/// A leaf step's header: the real tests only, the ones the mailbox answered
/// apart: "objects tested: 2", "objects tested: 0, 1 cached" ("testovaná
/// tělesa: 0, z paměti: 1").
std::string objects_tested_text(const Theme& theme, const std::vector<ObjectTest>& tested);

/// The label of a node as the diagrams draw it ("?" for a bad id).
std::string node_label(const TreeModel& tree, int node);
/// A figure's header line: `bold` (markup) on the left, `rest` (markup)
/// after it, `right` (plain) at the right end, `reserved` points left free
/// there (a legend); the left part shrinks when the line is too long.
void draw_header(const Canvas& canvas, const Theme& theme, const Box& box, const std::string& bold,
                 const std::string& rest, const std::string& right, double reserved = 0);
/// A grader's figure names the exercise and the student before its own
/// title (markup): "KD1 · Jan Novák · Step 4 / 12".
std::string mistake_title(const MistakeMarks& mistake, const std::string& title);

/// A grader's figure: the legend of the colours it uses ("your answer" in
/// the mistake's colour, "right" dashed) ending at `right`, centred on `cy`;
/// returns the box it took.
Box draw_mistake_legend(const Canvas& canvas, const Theme& theme, const MistakeMarks& mistake,
                        double right, double cy);

/// A small title at the top-left of a panel; returns the height it took.
double draw_panel_title(const Canvas& canvas, const Theme& theme, const std::string& title,
                        const Box& box);

}  // namespace scenetree::render::detail
