// Grading the build of a space subdivision (kD-tree, quadtree): the rules
// first (cuts inside their cells with the axes alternating, the stop rule,
// every body in every leaf it reaches), then the comparison with the
// reference, node by node in preorder, or measured against the lecture's
// answer where many answers are right.
#include <scenetree/grade/grade_internal.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>

#include <scenetree/grade/structures.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/structures/quadtree.hpp>
#include <scenetree/structures/registry.hpp>
#include <scenetree/trace/captions.hpp>

namespace scenetree::grade::detail {

namespace {

const Plural kBodies{"body", "bodies", "těleso", "tělesa", "těles"};

std::string cell_text(const Rect& r, bool czech) {
  auto n = [&](double v) { return captions::full_number(v, czech); };
  return czech
             ? "[" + n(r.min.x) + "; " + n(r.max.x) + "] × [" + n(r.min.y) + "; " + n(r.max.y) + "]"
             : "[" + n(r.min.x) + ", " + n(r.max.x) + "] × [" + n(r.min.y) + ", " + n(r.max.y) +
                   "]";
}

// The node as the notation writes it ("x=7.5"); `cs` for a Czech sentence ("x=7,5").
std::string node_text(const SubmittedTree& t, int i, bool cs = false) {
  const SubmittedNode& n = t.nodes[static_cast<std::size_t>(i)];
  if (!n.inner) return n.objects.empty() ? std::string(kEmptyLeafLabel) : join(n.objects, ",");
  if (t.structure == StructureKind::kdtree)
    return std::string(n.axis == 0 ? "x=" : "y=") + captions::full_number(n.at, cs);
  return "split";
}

// ===========================================================================
// Wording: the rules a subdivision breaks and how it differs from the
// reference, in English and Czech side by side

Caption own_tree_keeps_rules(const std::string& part_id, const std::string& where) {
  return {"Your own " + part_name(part_id, false) + " (" + where +
              ") keeps the lecture's rules; the steps are graded against its traversal.",
          "Váš vlastní " + part_name(part_id, true) + " (" + where_cs(where) +
              ") dodržuje pravidla přednášky; kroky se hodnotí podle jeho procházení."};
}

Caption own_tree_graded_against(const std::string& part_id, const std::string& where) {
  return {"The steps are graded against the traversal of your own " + part_name(part_id, false) +
              " (" + where + ").",
          std::string("Kroky se hodnotí podle procházení vašeho vlastního ") +
              (part_id == "quadtree" ? "kvadrantového (kvadratického) stromu" : "kD-stromu") +
              " (" + where_cs(where) + ")."};
}

Caption own_tree_not_traced(const std::string& part_id) {
  return {"Your own " + part_name(part_id, false) +
              " cannot be traversed; the steps are graded against the lecture's tree.",
          "Váš vlastní " + part_name(part_id, true) +
              " nelze procházet; kroky se hodnotí podle stromu z přednášky."};
}

Caption missing_tree_output(const std::string& part_id) {
  return {"no " + part_name(part_id, false) + " in the submission",
          "odevzdání neobsahuje " + part_name(part_id, true)};
}

Caption cut_outside_cell(const std::string& label, const std::string& cut_en,
                         const std::string& cut_cs, const Rect& cell) {
  return {"The cut " + cut_en + " of node " + label + " does not lie inside its cell " +
              cell_text(cell, false) + ": a cut divides the cell B into two parts B_i.",
          "Řez " + cut_cs + " uzlu " + label + " neleží uvnitř jeho buňky " +
              cell_text(cell, true) + ": řez dělí buňku B na dvě části B_i."};
}

Caption axes_alternate(const std::string& label, int depth, const char* axis, const char* want) {
  return {"Node " + label + " at depth " + std::to_string(depth) + " cuts across " + axis +
              ": in a kD-tree the orientation of the cuts "
              "alternates, x at the root, so this one cuts across " +
              want + ".",
          "Uzel " + label + " v hloubce " + std::to_string(depth) + " řeže podle " + axis +
              ": v kD-stromu se orientace řezů střídá, "
              "v kořeni x, tento tedy řeže podle " +
              want + "."};
}

Caption cuts_right() {
  return {"every cut inside its cell, axes alternating",
          "každý řez uvnitř své buňky, osy se střídají"};
}

Caption deep_node_is_leaf(const std::string& label, bool leaf, int depth, int max_depth) {
  return {"The " + captions::node_name(label, leaf, false) + " has depth " + std::to_string(depth) +
              " = H_max (" + std::to_string(max_depth) + "): by the stop rule it is a leaf.",
          "Uzel " + label + " má hloubku " + std::to_string(depth) + " = H_max (" +
              std::to_string(max_depth) + "): podle pravidla ukončení je to list."};
}

Caption few_bodies_is_leaf(const std::string& label, bool leaf, int count, int max_objects) {
  const Caption bodies = counted(static_cast<std::size_t>(std::max(count, 0)), kBodies);
  return {"The cell of " + captions::node_name(label, leaf, false) + " holds " + bodies.en +
              ", at most " + std::to_string(max_objects) +
              ": B holds few bodies, so by the stop rule it is a leaf.",
          "Buňka uzlu " + label + " obsahuje " + bodies.cs + ", nejvýše " +
              std::to_string(max_objects) +
              ": B obsahuje málo těles, podle pravidla ukončení je to list."};
}

Caption leaf_must_split(const std::string& label, bool leaf, const std::vector<std::string>& in,
                        int depth, int max_depth, int max_objects) {
  const Caption bodies = counted(in.size(), kBodies);
  return {"The cell of " + captions::node_name(label, leaf, false) + " holds " + bodies.en + " (" +
              join(in, ", ") + "), more than " + std::to_string(max_objects) + ", at depth " +
              std::to_string(depth) + " < " + std::to_string(max_depth) +
              ": it must be split further.",
          "Buňka listu " + label + " obsahuje " + bodies.cs + " (" + join(in, ", ") +
              "), víc než " + std::to_string(max_objects) + ", v hloubce " + std::to_string(depth) +
              " < " + std::to_string(max_depth) + ": je třeba ji dál rozdělit."};
}

Caption stop_rule_kept(int max_depth, int max_objects) {
  return {"max_depth " + std::to_string(max_depth) + ", max_objects " +
              std::to_string(max_objects) + " respected",
          "hloubka nejvýše " + std::to_string(max_depth) + ", v listu nejvýše " +
              counted(static_cast<std::size_t>(std::max(max_objects, 0)), kBodies).cs +
              ": dodrženo"};
}

Caption leaf_misses_bodies(const Rect& cell, const std::vector<std::string>& missing) {
  return {"The leaf with cell " + cell_text(cell, false) + " misses " + join(missing, ", ") +
              ": every body that at least partly reaches into a cell B_i is referenced there.",
          "List s buňkou " + cell_text(cell, true) + " neobsahuje " + join(missing, ", ") +
              ": do každé buňky B_i patří odkazy na tělesa, která do ní aspoň částečně "
              "zasahují."};
}

Caption leaf_lists_no_body(const Rect& cell, const std::vector<std::string>& extra) {
  return {"The leaf with cell " + cell_text(cell, false) + " lists " + join(extra, ", ") +
              ", which is not a body of the scene.",
          "List s buňkou " + cell_text(cell, true) + " uvádí " + join(extra, ", ") +
              ", což není těleso scény."};
}

Caption leaf_lists_body_outside(const Rect& cell, const std::vector<std::string>& extra) {
  return {"The leaf with cell " + cell_text(cell, false) + " lists " + join(extra, ", ") +
              ", which does not reach into the cell.",
          "List s buňkou " + cell_text(cell, true) + " uvádí " + join(extra, ", ") +
              ", které do buňky nezasahuje."};
}

Caption references_right() {
  return {"every body in every leaf it reaches",
          "každé těleso v každém listu, "
          "do kterého zasahuje"};
}

Caption stats_differ(const TreeStats& want, const TreeStats& got) {
  const auto counts = [](const TreeStats& t) {
    const Caption leaves =
        counted(static_cast<std::size_t>(t.leaves), {"leaf", "leaves", "list", "listy", "listů"});
    const Caption empty = counted(static_cast<std::size_t>(t.empty_leaves),
                                  {"empty", "empty", "prázdný", "prázdné", "prázdných"});
    const Caption cut = counted(
        static_cast<std::size_t>(t.cut_objects),
        {"body cut", "bodies cut", "protnuté těleso", "protnutá tělesa", "protnutých těles"});
    return Caption{leaves.en + ", " + empty.en + ", " + cut.en,
                   leaves.cs + ", " + empty.cs + ", " + cut.cs};
  };
  const Caption a = counts(want);
  const Caption b = counts(got);
  return {"The lecture's answer has " + a.en + "; your tree has " + b.en + ".",
          "Řešení z přednášky má " + a.cs + "; váš strom má " + b.cs + "."};
}

// The texts of a node: the reference's and the student's, each in English
// and Czech (a cut with a decimal comma).
struct NodeTexts {
  std::string want_en, got_en, want_cs, got_cs;
};

Caption other_cut(const std::string& split_rule, const Rect& cell, const NodeTexts& texts) {
  return {"The " + split_rule + " rule cuts the cell " + cell_text(cell, false) + " at " +
              texts.want_en + ", not " + texts.got_en + ".",
          "Pravidlo " + split_rule + " řeže buňku " + cell_text(cell, true) + " v " +
              texts.want_cs + ", ne " + texts.got_cs + "."};
}

Caption other_leaf(const Rect& cell, const NodeTexts& texts) {
  return {"The leaf with cell " + cell_text(cell, false) + " holds " + texts.want_en + ", not " +
              texts.got_en + ".",
          "List s buňkou " + cell_text(cell, true) + " obsahuje " + texts.want_cs + ", ne " +
              texts.got_cs + "."};
}

Caption leaf_or_split(const Rect& cell, bool leaf, const NodeTexts& texts) {
  return {"The node with cell " + cell_text(cell, false) + " is " +
              (leaf ? "a leaf (" + texts.want_en + ")" : "split (" + texts.want_en + ")") +
              ", not " + texts.got_en + ".",
          "Uzel s buňkou " + cell_text(cell, true) + " je " +
              (leaf ? "list (" + texts.want_cs + ")" : "dělen (" + texts.want_cs + ")") + ", ne " +
              texts.got_cs + "."};
}

Caption same_tree() {
  return {"the same tree as the reference", "stejný strom jako řešení"};
}

// ===========================================================================
// The student's tree

/// The student's tree in the common model: cells follow the cuts (a cut
/// outside its cell is clamped to it, so that the tree can be drawn).
TreeModel model_of(const SubmittedTree& t, const Scene& scene, const Rect& bounds) {
  TreeModel m;
  m.structure = t.structure.value_or(StructureKind::kdtree);
  m.bounds = bounds;
  m.nodes.resize(t.nodes.size());
  for (std::size_t i = 0; i < t.nodes.size(); ++i) {
    m.nodes[i].id = static_cast<int>(i);
    m.nodes[i].children = t.nodes[i].children;
    m.nodes[i].depth = t.nodes[i].depth;
    for (const std::string& id : t.nodes[i].objects)
      if (const int o = scene.find(id); o >= 0) m.nodes[i].objects.push_back(o);
  }
  m.nodes[0].cell = bounds;
  for (std::size_t i = 0; i < t.nodes.size(); ++i) {
    const SubmittedNode& n = t.nodes[i];
    const Rect cell = m.nodes[i].cell;
    for (std::size_t c = 0; c < n.children.size(); ++c) {
      const auto child = static_cast<std::size_t>(n.children[c]);
      m.nodes[child].parent = static_cast<int>(i);
      if (t.structure == StructureKind::kdtree) {
        const double at = std::clamp(n.at, cell.lo(n.axis), cell.hi(n.axis));
        m.nodes[i].split = AxisSplit{n.axis, at};
        m.nodes[child].cell = cell.half(n.axis, at, c == 1);
      } else {
        m.nodes[child].cell = quadrant(cell, static_cast<int>(c));
      }
    }
  }
  assign_labels(m, scene);
  return m;
}

/// The scene's bodies that reach into a cell (the overlap rule).
std::vector<int> bodies_reaching(const Scene& scene, const Rect& cell) {
  std::vector<int> out;
  for (std::size_t o = 0; o < scene.objects.size(); ++o)
    if (overlaps_cell(scene.objects[o].shape, cell)) out.push_back(static_cast<int>(o));
  return out;
}

}  // namespace

// ===========================================================================
// Grading a part

PartGrade grade_subdivision_build(const GradingExercise& gx, const Part& part,
                                  const SubmittedTree* given, bool rules_only) {
  PartGrade g;
  const io::Exercise& ex = gx.exercise;
  const Scene& scene = ex.scene;
  const bool quad = structure_of_kind(part.kind) == StructureKind::quadtree;
  const TreeModel ref = part.reference.tree ? *part.reference.tree
                        : part.model_tree   ? *part.model_tree
                                            : built_tree(ex, part);
  const Rubric& rubric = part.rubric;
  auto test = [&](const std::string& name, double max, bool ok, const Caption& out) {
    g.tests.push_back({part.id + ": " + name, ok ? round2(max) : 0, round2(max), out});
    if (ok) g.score += max;
  };
  Figure expected_figure;
  expected_figure.name = part.id + "-expected";
  expected_figure.tree = ref;
  expected_figure.scene = scene;
  if (!given) {
    const Caption missing = missing_tree_output(part.id);
    if (!quad) test("cuts", rubric.cuts, false, missing);
    test("stop rule", rubric.stop, false, missing);
    test("references", rubric.references, false, missing);
    test("match", rubric.match, false, missing);
    tree_missing(g, part, ref, scene, std::move(expected_figure));
    return g;
  }
  const SubmittedTree& t = *given;
  const TreeModel m = model_of(t, scene, ref.bounds);
  const auto bodies_of = [&](const Rect& cell) { return bodies_reaching(scene, cell); };
  // The student's tree with the references its cells imply.
  const auto by_cells = [&](TreeModel tree) {
    for (TreeNode& node : tree.nodes)
      if (node.is_leaf()) node.objects = bodies_of(node.cell);
    return tree;
  };

  // Rule 1: cuts inside their cells, the axes alternating (x at the root).
  std::optional<Violation> cut;
  if (!quad) {
    for (std::size_t i = 0; i < t.nodes.size() && !cut; ++i) {
      const SubmittedNode& n = t.nodes[i];
      if (!n.inner) continue;
      const Rect& cell = m.nodes[i].cell;
      const char* axis = n.axis == 0 ? "x" : "y";
      const int me = static_cast<int>(i);
      if (!(n.at > cell.lo(n.axis) && n.at < cell.hi(n.axis))) {
        cut = Violation{
            me, cut_outside_cell(m.nodes[i].label, node_text(t, me), node_text(t, me, true), cell),
            json::array({io::number_to_json(cell.lo(n.axis)), io::number_to_json(cell.hi(n.axis))}),
            io::number_to_json(n.at)};
      } else if (n.axis != n.depth % 2) {
        const char* want = n.depth % 2 == 0 ? "x" : "y";
        cut = Violation{me, axes_alternate(m.nodes[i].label, n.depth, axis, want), want, axis};
      }
    }
    test("cuts", rubric.cuts, !cut, cut ? cut->why : cuts_right());
  }

  // Rule 2: the stop rule.
  std::optional<Violation> stop;
  const int max_depth = part.params.max_depth;
  const int max_objects = part.params.max_objects;
  auto bodies_in = [&](const Rect& cell) {
    std::vector<std::string> ids;
    for (const SceneObject& o : scene.objects)
      if (overlaps_cell(o.shape, cell)) ids.push_back(o.id);
    return ids;
  };
  for (std::size_t i = 0; i < t.nodes.size() && !stop; ++i) {
    const SubmittedNode& n = t.nodes[i];
    const std::vector<std::string> in = bodies_in(m.nodes[i].cell);
    const int count = static_cast<int>(in.size());
    const std::string& label = m.nodes[i].label;
    const int me = static_cast<int>(i);
    if (n.inner && n.depth >= max_depth)
      stop = Violation{me, deep_node_is_leaf(label, !n.inner, n.depth, max_depth), "leaf",
                       node_text(t, me)};
    else if (n.inner && count <= max_objects)
      stop = Violation{me, few_bodies_is_leaf(label, !n.inner, count, max_objects), "leaf",
                       node_text(t, me)};
    else if (!n.inner && n.depth < max_depth && count > max_objects)
      stop = Violation{me, leaf_must_split(label, !n.inner, in, n.depth, max_depth, max_objects),
                       quad ? "split" : "a cut", node_text(t, me)};
  }
  test("stop rule", rubric.stop, !stop, stop ? stop->why : stop_rule_kept(max_depth, max_objects));

  // Rule 3: every body referenced by every leaf it reaches into, no other.
  std::optional<Violation> refs;
  std::vector<std::string> refs_missing, refs_extra;  // for the figure
  for (std::size_t i = 0; i < t.nodes.size() && !refs; ++i) {
    const SubmittedNode& n = t.nodes[i];
    if (n.inner) continue;
    const std::vector<std::string> in = bodies_in(m.nodes[i].cell);
    std::vector<std::string> a = in, b = n.objects;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a == b) continue;
    std::vector<std::string> missing, extra;
    std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(missing));
    std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(extra));
    const Rect& cell = m.nodes[i].cell;
    const Caption why = !missing.empty() ? leaf_misses_bodies(cell, missing)
                        : std::any_of(extra.begin(), extra.end(),
                                      [&](const std::string& id) { return scene.find(id) < 0; })
                            ? leaf_lists_no_body(cell, extra)
                            : leaf_lists_body_outside(cell, extra);
    refs = Violation{static_cast<int>(i), why, names_json(in), names_json(n.objects)};
    refs_missing = missing;
    refs_extra = extra;
  }
  test("references", rubric.references, !refs, refs ? refs->why : references_right());

  // Then the comparison with the reference.
  std::optional<Violation> differ;
  double match_fraction = 0;
  if (rules_only) {
    // Any tree that keeps the rules is right: nothing to compare.
  } else if (part.model_tree) {
    // Many answers are right: measure against the lecture's answer.
    // The student's tree is measured by its cuts: every leaf with the bodies
    // that reach into its cell, so that a wrong reference (the references
    // rule's business) costs once and "cut" says what the cuts do.
    const TreeStats want = compute_stats(ref, static_cast<int>(scene.objects.size()));
    const TreeStats got = compute_stats(by_cells(m), static_cast<int>(scene.objects.size()));
    int met = 0;
    met += got.leaves <= want.leaves ? 1 : 0;
    met += got.empty_leaves <= want.empty_leaves ? 1 : 0;
    met += got.cut_objects <= want.cut_objects ? 1 : 0;
    // A tree that breaks the cut or the stop rule is no answer to measure.
    match_fraction = (cut || stop) ? 0 : met / 3.0;
    if (met < 3)
      differ = Violation{0,
                         stats_differ(want, got),
                         {{"leaves", want.leaves},
                          {"empty_leaves", want.empty_leaves},
                          {"cut_objects", want.cut_objects}},
                         {{"leaves", got.leaves},
                          {"empty_leaves", got.empty_leaves},
                          {"cut_objects", got.cut_objects}}};
  } else {
    // The answer is unique: walk both trees in preorder.
    int matched = 0;
    std::vector<std::pair<int, int>> todo{{0, 0}};
    while (!todo.empty()) {
      const auto [r, s] = todo.back();
      todo.pop_back();
      const TreeNode& rn = ref.nodes[static_cast<std::size_t>(r)];
      const SubmittedNode& sn = t.nodes[static_cast<std::size_t>(s)];
      bool same = rn.is_leaf() != sn.inner;
      if (same && !rn.is_leaf() && rn.split)
        same = rn.split->axis == sn.axis &&
               std::fabs(rn.split->at - sn.at) <= 1e-9 * std::max(1.0, std::fabs(rn.split->at));
      if (same && rn.is_leaf()) {
        // The leaf by its cell (the references rule judges what is written).
        std::vector<std::string> a = object_ids(scene, rn.objects),
                                 b = object_ids(
                                     scene, bodies_of(m.nodes[static_cast<std::size_t>(s)].cell));
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        same = a == b;
      }
      if (same) {
        ++matched;
        if (!rn.is_leaf())
          for (std::size_t c = rn.children.size(); c-- > 0;)
            todo.push_back({rn.children[c], sn.children[c]});
      } else if (!differ || s < differ->node) {
        // The English texts go into the report as they are; the Czech
        // sentence writes the cut with a decimal comma.
        const auto want_in = [&](bool cs) {
          return rn.is_leaf() ? rn.label
                 : rn.split   ? std::string(rn.split->axis == 0 ? "x=" : "y=") +
                                  captions::full_number(rn.split->at, cs)
                            : std::string("split");
        };
        const NodeTexts texts{want_in(false), node_text(t, s), want_in(true),
                              node_text(t, s, true)};
        Caption why;
        if (!rn.is_leaf() && rn.split && sn.inner)
          why = other_cut(part.params.split, rn.cell, texts);
        else if (rn.is_leaf() && !sn.inner)
          why = other_leaf(rn.cell, texts);
        else
          why = leaf_or_split(rn.cell, rn.is_leaf(), texts);
        differ = Violation{s, why, texts.want_en, texts.got_en};
      }
    }
    const std::size_t total = std::max(ref.nodes.size(), t.nodes.size());
    match_fraction = total > 0 ? static_cast<double>(matched) / static_cast<double>(total) : 1;
  }
  if (!rules_only) {
    const bool full = match_fraction >= 1 - 1e-12;
    g.tests.push_back({part.id + ": match", round2(rubric.match * match_fraction),
                       round2(rubric.match),
                       full     ? same_tree()
                       : differ ? differ->why
                                : rules_broken()});
    g.score += rubric.match * match_fraction;
  }

  const std::optional<Violation>& worst = cut ? cut : stop ? stop : refs ? refs : differ;
  if (worst) {
    const SubmittedNode& n = t.nodes[static_cast<std::size_t>(worst->node)];
    const std::string& where = n.where.empty() ? t.where : n.where;
    // Where and which rule, without the answer.
    const Caption rule = cut    ? build_rule_cuts()
                         : stop ? build_rule_stop()
                         : refs ? build_rule_references()
                                : build_rule_match();
    // The figure marks the student's node of the mistake; beside it the
    // right bodies of a leaf, or the reference's cells within the node's
    // cell (where the cut goes, or that it stays a leaf).
    render::MistakeMarks marks;
    const bool measured = part.model_tree && &worst == &differ;  // the tree's counts, no node
    if (!measured) {
      marks.wrong_nodes = {worst->node};
      const Rect& cell = m.nodes[static_cast<std::size_t>(worst->node)].cell;
      if (&worst == &refs) {
        for (const std::string& id : refs_extra)
          if (const int o = scene.find(id); o >= 0) marks.wrong_objects.push_back(o);
        for (const std::string& id : refs_missing)
          if (const int o = scene.find(id); o >= 0) marks.right_objects.push_back(o);
      } else {
        const auto same = [](const Rect& a, const Rect& b) {
          const double tol = 1e-9 * std::max({1.0, std::fabs(a.min.x), std::fabs(a.max.x),
                                              std::fabs(a.min.y), std::fabs(a.max.y)});
          return std::fabs(a.min.x - b.min.x) <= tol && std::fabs(a.min.y - b.min.y) <= tol &&
                 std::fabs(a.max.x - b.max.x) <= tol && std::fabs(a.max.y - b.max.y) <= tol;
        };
        for (const TreeNode& rn : ref.nodes) {
          if (!same(rn.cell, cell)) continue;
          if (rn.is_leaf())
            marks.right_boxes.push_back(rn.cell);
          else
            for (int c : rn.children) marks.right_boxes.push_back(ref.nodes[c].cell);
          break;
        }
      }
    }
    add_build_mistake(g, part, where, *worst, rule, std::move(expected_figure), m, scene,
                      std::move(marks));
  } else {
    g.feedback.push_back(rules_only ? own_tree_keeps_rules(part.id, t.where) : tree_right(part.id));
    g.feedback.back().hint = g.feedback.back().caption();
  }
  return g;
}

PartGrade grade_traversal_on_own_tree(const GradingExercise& gx, const Part& part,
                                      const Submission& sub, const SubmittedTree& own) {
  const io::Exercise& ex = gx.exercise;
  const StructureKind structure = own.structure.value_or(StructureKind::kdtree);
  const bool quad = structure == StructureKind::quadtree;
  const Trace& lecture = part.reference.trace ? *part.reference.trace : *solve_part(gx, part).trace;
  const double share = std::clamp(part.rubric.own_tree, 0.0, part.points);
  const double keep = part.points > 0 ? (part.points - share) / part.points : 0;

  // The tree, by the rules SD1's build keeps (cuts inside their cells, the
  // axes alternating, the stop rule, the references), for its share.
  Part build;
  build.id = to_string(structure);
  build.kind = build.id + "-build";
  build.params = part.params;
  build.points = share;
  build.rubric.cuts = quad ? 0 : share / 3;
  build.rubric.stop = quad ? share / 2 : share / 3;
  build.rubric.references = quad ? share / 2 : share / 3;
  build.rubric.match = 0;
  build.model_tree = lecture.tree;
  PartGrade g = grade_subdivision_build(gx, build, &own, true);
  if (g.first_mistake) {
    g.feedback.push_back(own_tree_graded_against(build.id, own.where));
    g.feedback.back().hint = g.feedback.back().caption();
  }

  // The steps and the result against the traversal of the student's tree
  // (its leaves with the bodies the student listed), for the rest.
  Part traversal = part;
  for (double* v : {&traversal.rubric.steps, &traversal.rubric.result, &traversal.rubric.extra_step,
                    &traversal.rubric.reversed_stack})
    if (*v > 0) *v *= keep;
  traversal.points = part.points - share;
  const TreeModel tree = model_of(own, ex.scene, lecture.tree.bounds);
  std::optional<Trace> trace;
  try {
    const TraversalOptions options{part.params.mode, part.params.mailbox};
    // Every leaf as written: the bodies the student listed.
    const std::vector<bool> listed(tree.nodes.size(), true);
    trace = structure_from_model(tree, ex.scene, listed).trace(ex.scene, lecture.ray, options);
  } catch (const InputError&) {
    // A tree the structures cannot take: the lecture's tree, said so.
    g.feedback.push_back(own_tree_not_traced(build.id));
    g.feedback.back().hint = g.feedback.back().caption();
  }
  PartGrade t = grade_traversal(gx, traversal, sub, trace ? &*trace : nullptr);
  g.score += t.score;
  for (TestResult& x : t.tests) g.tests.push_back(std::move(x));
  for (FeedbackLine& line : t.feedback) g.feedback.push_back(std::move(line));
  for (Figure& f : t.figures) g.figures.push_back(std::move(f));
  if (!g.first_mistake && t.first_mistake) {
    g.first_mistake = std::move(t.first_mistake);
    g.first_mistake_hint = std::move(t.first_mistake_hint);
  }
  return g;
}

}  // namespace scenetree::grade::detail
