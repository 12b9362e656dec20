// The grader's entry points: the exercise prepared (its rubric and parts
// checked, every part's reference computed), the reference solution as a
// submission, a submission graded part by part by the grader of its kind of
// answer, and the grade@1 document and the feedback text.
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/grade_internal.hpp>
#include <scenetree/grade/scenegraph_grade.hpp>
#include <scenetree/grade/structures.hpp>
#include <scenetree/grade/volumes_grade.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <scenetree/core/error.hpp>
#include <scenetree/core/point_query.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/structures/registry.hpp>
#include <scenetree/trace/captions.hpp>

namespace scenetree::grade::detail {

// ===========================================================================
// Shared by every kind

double round2(double v) {
  return std::round(v * 100) / 100;
}

std::string num(double v, bool cs) {
  return captions::full_number(round2(v), cs);
}

Caption cat(const Caption& a, const Caption& b) {
  return {a.en + (a.en.empty() || b.en.empty() ? "" : " ") + b.en,
          a.cs + (a.cs.empty() || b.cs.empty() ? "" : " ") + b.cs};
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string listing(const std::vector<std::string>& v) {
  return "[" + join(v) + "]";
}

std::string where_cs(std::string where) {
  if (where.rfind("line ", 0) == 0) {
    where.replace(0, 5, "řádek ");
    const std::size_t column = where.find(", column ");
    if (column != std::string::npos) where.replace(column, 9, ", sloupec ");
  }
  return where;
}

std::string part_name(const std::string& id, bool czech) {
  const std::optional<StructureKind> structure = parse_structure(id);
  if (!structure) return id;
  if (*structure == StructureKind::bvh) return "BVH";  // short, in either language
  const Words& noun = structure_facts(*structure).noun;
  return czech ? noun.cs : noun.en;
}

json names_json(const std::vector<std::string>& v) {
  json a = json::array();
  for (const std::string& s : v) a.push_back(s);
  return a;
}

std::vector<std::string> object_ids(const Scene& scene, const std::vector<int>& objects) {
  std::vector<std::string> out;
  for (int o : objects) out.push_back(scene.objects[static_cast<std::size_t>(o)].id);
  return out;
}

// ===========================================================================
// Wording: the messages of this file and those every build gives, in
// English and Czech side by side

Caption tree_mistake(const std::string& part_id, const std::string& where, const Caption& why) {
  return {"The " + part_name(part_id, false) + " (" + where + "): " + why.en,
          part_name(part_id, true) + " (" + where_cs(where) + "): " + why.cs};
}

Caption tree_right(const std::string& part_id) {
  return {"The " + part_name(part_id, false) + " is right.",
          part_name(part_id, true) + " je správně."};
}

Caption rules_broken() {
  return {"the rules are broken", "pravidla nejsou dodržena"};
}

namespace {

Caption tree_not_given(const std::string& part_id) {
  return {"The " + part_name(part_id, false) + " is missing.",
          "Chybí " + part_name(part_id, true) + "."};
}

Caption no_tree_of_structure() {
  return {"The submission has no tree of this structure.",
          "Odevzdání neobsahuje strom této struktury."};
}

Caption names_other_exercise(const std::string& named, const std::string& graded_as) {
  return {
      "Note: the submission names exercise " + io::quote(named) + ", graded as " + graded_as + ".",
      "Pozor: odevzdání uvádí úlohu " + io::quote(named) + ", hodnoceno jako " + graded_as + "."};
}

Caption tree_not_asked_for(StructureKind structure) {
  return {"A " + to_string(structure) +
              " tree that the exercise does "
              "not ask for was not graded.",
          "Strom " + to_string(structure) + ", který úloha nežádá, nebyl hodnocen."};
}

Caption not_read(const std::string& message) {
  return {"The submission could not be read: " + message, "Odevzdání nelze přečíst: " + message};
}

Caption not_read_output(const std::string& message) {
  return {"could not be read: " + message, "nelze přečíst: " + message};
}

}  // namespace

// ===========================================================================
// Shared by the builds

SubmittedTree submitted_from_model(const TreeModel& tree, const Scene& scene) {
  SubmittedTree out;
  out.structure = tree.structure;
  for (const TreeNode& n : tree.nodes) {
    SubmittedNode s;
    s.inner = !n.is_leaf();
    if (n.split) {
      s.axis = n.split->axis;
      s.at = n.split->at;
    }
    s.children = n.children;
    if (structure_facts(tree.structure).layout == NodeLayout::boxes) s.box = n.cell;
    for (int o : n.objects) s.objects.push_back(scene.objects[static_cast<std::size_t>(o)].id);
    s.depth = n.depth;
    out.nodes.push_back(std::move(s));
  }
  return out;
}

json tree_to_json_light(const TreeModel& tree, const Scene& scene) {
  Submission sub;
  sub.trees.push_back(submitted_from_model(tree, scene));
  return submission_to_json(sub)["tree"];
}

void tree_missing(PartGrade& g, const Part& part, const TreeModel& ref, const Scene& scene,
                  Figure expected) {
  g.feedback.push_back(tree_not_given(part.id));
  g.first_mistake =
      Mistake{part.id, 0, "", tree_to_json_light(ref, scene), nullptr, no_tree_of_structure()};
  g.figures.push_back(std::move(expected));
}

}  // namespace scenetree::grade::detail

namespace scenetree::grade::detail {

// ===========================================================================
// Grading a BVH build. Many groupings are right, so the rules first (every
// body in one leaf, groups of two or more, boxes tight and covering) and
// then the quality against the reference: the expected cost of a query by
// the surface area heuristic.

namespace {

using io::quote;

std::string method_name(const std::string& method) {
  return method == "bottom-up" ? "bottom-up merging" : method;
}

std::string rect_text(const Rect& r) {
  // Appended piece by piece: GCC 12 warns falsely (-Wstringop-overflow) on "[" + string.
  std::string out(1, '[');
  for (const double v : {r.min.x, r.min.y, r.max.x, r.max.y}) {
    if (out.size() > 1) out += ", ";
    out += io::format_number(round2(v));
  }
  out += ']';
  return out;
}

// ===========================================================================
// Wording: the rules a BVH breaks and how it compares with the reference,
// in English and Czech side by side

Caption missing_bvh_output() {
  return {"no bvh in the submission", "odevzdání neobsahuje BVH"};
}

Caption not_a_body(const std::string& id) {
  return {quote(id) + " is not a body of the scene.", quote(id) + " není těleso scény."};
}

Caption body_in_two_leaves(const std::string& id) {
  return {"Body " + id +
              " lies in two leaves: a BVH puts every body in one "
              "leaf (it groups bodies, it does not cut space).",
          "Těleso " + id +
              " je ve dvou listech: BVH dává každé těleso do "
              "jednoho listu (seskupuje tělesa, nedělí prostor)."};
}

Caption body_in_no_leaf(const std::string& id) {
  return {"Body " + id + " is in no leaf: the hierarchy bounds every body of the scene.",
          "Těleso " + id + " není v žádném listu: hierarchie obaluje všechna tělesa scény."};
}

Caption one_leaf_each() {
  return {"every body in exactly one leaf", "každé těleso právě v jednom listu"};
}

// `name`: "group (A,B)" or "leaf [A B]"; `grouping`: "(A,B)".
Caption group_of_one(const std::string& name, const std::string& grouping) {
  return {"The " + name +
              " has one member: a group merges two or more "
              "volumes into a bigger one.",
          "Skupina " + grouping +
              " má jediného člena: skupina slučuje "
              "dvě nebo více obálek do větší."};
}

Caption empty_leaf() {
  return {"An empty leaf: every leaf of a BVH bounds bodies.",
          "Prázdný list: každý list BVH obaluje tělesa."};
}

Caption leaf_too_full(const std::string& name, const std::vector<std::string>& objects,
                      int max_objects) {
  return {"The " + name + " holds " + std::to_string(objects.size()) + " bodies, at most " +
              std::to_string(max_objects) + ": group them in a node of their own.",
          "List " + listing(objects) + " obsahuje " + std::to_string(objects.size()) +
              " těles, nejvýše " + std::to_string(max_objects) + ": seskupte je ve vlastním uzlu."};
}

Caption leaves_and_groups_kept(int max_objects) {
  return {"leaves of at most " + std::to_string(max_objects) + " bod(ies), groups of two or more",
          "listy nejvýše po " + std::to_string(max_objects) + " tělesech, skupiny alespoň po dvou"};
}

Caption box_not_covering(const Rect& box, const std::string& name, const std::string& grouping,
                         const Rect& want) {
  return {"The box " + rect_text(box) + " of the " + name +
              " does not cover its members, which reach " + rect_text(want) +
              ": a bounding volume encloses everything below it.",
          "Obálka " + rect_text(box) + " uzlu " + grouping +
              " nepokrývá své členy, které sahají do " + rect_text(want) +
              ": obalové těleso obsahuje vše pod sebou."};
}

Caption box_not_tight(const Rect& box, const std::string& name, const std::string& grouping,
                      const Rect& want) {
  return {"The box " + rect_text(box) + " of the " + name +
              " is not tight: the min-max box of its members is " + rect_text(want) +
              "; a looser box covers more empty space (space redundancy).",
          "Obálka " + rect_text(box) + " uzlu " + grouping +
              " není těsná: min-max obálka jeho členů je " + rect_text(want) +
              "; volnější obálka pokrývá víc prázdného prostoru."};
}

Caption boxes_right(bool written) {
  if (written)
    return {"every box written covers its members and is tight",
            "každá uvedená obálka pokrývá své členy a je těsná"};
  return {"no boxes written: they follow from the groups", "obálky neuvedeny: plynou ze skupin"};
}

Caption other_grouping(const std::string& method, double got_cost, double ref_cost, double ratio) {
  return {"Another grouping than the reference's (" + method_name(method) +
              "): a query through your hierarchy costs " + num(got_cost) +
              " tests on average (the surface area heuristic), the reference's " + num(ref_cost) +
              " (" + num(100 * ratio) + " %)." +
              (ratio > 1.05 ? " Merging the nearest volumes first keeps the boxes small and "
                              "the groups few."
                            : ""),
          "Jiné seskupení než ve vzorovém řešení (" + method_name(method) +
              "): dotaz vaší hierarchií stojí v průměru " + num(got_cost, true) +
              " testů (heuristika SAH), ve vzorové " + num(ref_cost, true) + " (" +
              num(100 * ratio, true) + " %)." +
              (ratio > 1.05 ? " Slučování nejbližších obálek napřed drží obálky malé a "
                              "skupin málo."
                            : "")};
}

Caption same_grouping() {
  return {"the same grouping as the reference", "stejné seskupení jako vzorové řešení"};
}

// ===========================================================================
// The student's hierarchy

/// The tight box of every node of a submitted BVH: a leaf's bodies, a
/// group's members (whatever boxes the student wrote).
std::vector<Rect> tight_boxes(const SubmittedTree& t, const Scene& scene) {
  std::vector<Rect> box(t.nodes.size());
  std::vector<char> set(t.nodes.size(), 0);
  for (std::size_t i = t.nodes.size(); i-- > 0;) {  // children follow their parent
    const SubmittedNode& n = t.nodes[i];
    for (const std::string& id : n.objects)
      if (const int o = scene.find(id); o >= 0) {
        const Rect b = bounds(scene.objects[static_cast<std::size_t>(o)].shape);
        box[i] = set[i] ? box[i].united(b) : b;
        set[i] = 1;
      }
    for (int c : n.children)
      if (set[static_cast<std::size_t>(c)]) {
        box[i] = set[i] ? box[i].united(box[static_cast<std::size_t>(c)])
                        : box[static_cast<std::size_t>(c)];
        set[i] = 1;
      }
  }
  return box;
}

/// A grouping written the same way whatever the order of the members.
std::string canonical(const SubmittedTree& t, int i) {
  const SubmittedNode& n = t.nodes[static_cast<std::size_t>(i)];
  std::vector<std::string> parts = n.objects;
  for (int c : n.children) parts.push_back(canonical(t, c));
  std::sort(parts.begin(), parts.end());
  std::string out(1, n.inner ? '(' : '[');  // piece by piece, as in rect_text()
  out += join(parts, ",");
  out += n.inner ? ')' : ']';
  return out;
}

/// The expected cost of a query that reaches the root (the BVH's surface
/// area heuristic with areas, as its builder weighs them): opening a group
/// costs one box test per member, a member is reached with the chance
/// area(member) / area(group), a leaf costs 1.5 per body.
double sah_cost(const SubmittedTree& t, const std::vector<Rect>& boxes, int i = 0) {
  const SubmittedNode& n = t.nodes[static_cast<std::size_t>(i)];
  if (!n.inner) return 1.5 * static_cast<double>(n.objects.size());
  const Rect& b = boxes[static_cast<std::size_t>(i)];
  const double area = b.width() * b.height();
  double cost = 0;
  for (int c : n.children) {
    const Rect& cb = boxes[static_cast<std::size_t>(c)];
    const double chance = area > 0 ? std::min(1.0, cb.width() * cb.height() / area) : 1.0;
    cost += 1.0 + chance * sah_cost(t, boxes, c);
  }
  return cost;
}

/// The student's BVH in the node model (boxes: the tight ones), to draw.
TreeModel bvh_model_of(const SubmittedTree& t, const Scene& scene, const std::vector<Rect>& boxes,
                       const Rect& bounds) {
  TreeModel m;
  m.structure = StructureKind::bvh;
  m.bounds = bounds;
  m.nodes.resize(t.nodes.size());
  for (std::size_t i = 0; i < t.nodes.size(); ++i) {
    m.nodes[i].id = static_cast<int>(i);
    m.nodes[i].children = t.nodes[i].children;
    m.nodes[i].depth = t.nodes[i].depth;
    m.nodes[i].cell = boxes[i];
    for (const std::string& id : t.nodes[i].objects)
      if (const int o = scene.find(id); o >= 0) m.nodes[i].objects.push_back(o);
    for (int c : t.nodes[i].children)
      m.nodes[static_cast<std::size_t>(c)].parent = static_cast<int>(i);
  }
  assign_labels(m, scene);
  return m;
}

}  // namespace

// ===========================================================================
// Grading a part

PartGrade grade_bvh_build(const GradingExercise& gx, const Part& part, const SubmittedTree* given) {
  PartGrade g;
  const Scene& scene = gx.exercise.scene;
  const TreeModel ref = part.reference.tree ? *part.reference.tree : built_tree(gx.exercise, part);
  const SubmittedTree ref_sub = submitted_from_model(ref, scene);
  const Rubric& rubric = part.rubric;
  auto test = [&](const std::string& name, double max, double fraction, const Caption& out) {
    g.tests.push_back({part.id + ": " + name, round2(max * fraction), round2(max), out});
    g.score += max * fraction;
  };
  Figure expected_figure;
  expected_figure.name = part.id + "-expected";
  expected_figure.tree = ref;
  expected_figure.scene = scene;
  if (!given) {
    const Caption missing = missing_bvh_output();
    test("boxes", rubric.cuts, 0, missing);
    test("stop rule", rubric.stop, 0, missing);
    test("references", rubric.references, 0, missing);
    test("match", rubric.match, 0, missing);
    tree_missing(g, part, ref, scene, std::move(expected_figure));
    return g;
  }
  const SubmittedTree& t = *given;
  const std::vector<Rect> tight = tight_boxes(t, scene);
  auto where_of = [&](int i) {
    const std::string& w = t.nodes[static_cast<std::size_t>(i)].where;
    return w.empty() ? t.where : w;
  };
  auto name_of = [&](int i) {
    const SubmittedNode& n = t.nodes[static_cast<std::size_t>(i)];
    return n.inner ? "group " + canonical(t, i) : "leaf " + listing(n.objects);
  };

  // References: every body in exactly one leaf (a BVH partitions the bodies).
  std::optional<Violation> refs;
  {
    std::map<std::string, int> leaf_of;
    for (std::size_t i = 0; i < t.nodes.size() && !refs; ++i)
      for (const std::string& id : t.nodes[i].objects) {
        if (scene.find(id) < 0) {
          refs = Violation{static_cast<int>(i), not_a_body(id), nullptr, id};
          break;
        }
        if (leaf_of.count(id)) {
          refs = Violation{static_cast<int>(i), body_in_two_leaves(id), 1, 2};
          break;
        }
        leaf_of[id] = static_cast<int>(i);
      }
    for (std::size_t o = 0; o < scene.objects.size() && !refs; ++o)
      if (!leaf_of.count(scene.objects[o].id))
        refs = Violation{0, body_in_no_leaf(scene.objects[o].id), scene.objects[o].id, nullptr};
  }
  test("references", rubric.references, refs ? 0 : 1, refs ? refs->why : one_leaf_each());

  // The stop rule: leaves of at most max_objects bodies, groups of two or more.
  std::optional<Violation> stop;
  const int max_objects = std::max(1, part.params.max_objects);
  for (std::size_t i = 0; i < t.nodes.size() && !stop; ++i) {
    const SubmittedNode& n = t.nodes[i];
    const int me = static_cast<int>(i);
    if (n.inner && n.children.size() < 2)
      stop = Violation{me, group_of_one(name_of(me), canonical(t, me)), ">= 2",
                       static_cast<int>(n.children.size())};
    else if (!n.inner && n.objects.empty())
      stop = Violation{me, empty_leaf(), ">= 1", 0};
    else if (!n.inner && static_cast<int>(n.objects.size()) > max_objects)
      stop = Violation{me, leaf_too_full(name_of(me), n.objects, max_objects), max_objects,
                       static_cast<int>(n.objects.size())};
  }
  test("stop rule", rubric.stop, stop ? 0 : 1,
       stop ? stop->why : leaves_and_groups_kept(max_objects));

  // Boxes, where written: covering the members and tight.
  std::optional<Violation> box;
  int written = 0;
  for (std::size_t i = 0; i < t.nodes.size() && !box; ++i) {
    const SubmittedNode& n = t.nodes[i];
    if (!n.box) continue;
    ++written;
    const Rect& b = *n.box;
    const Rect& want = tight[i];
    const double tol = 1e-6 * std::max({1.0, std::fabs(want.min.x), std::fabs(want.max.x),
                                        std::fabs(want.min.y), std::fabs(want.max.y)});
    const bool covers = b.min.x <= want.min.x + tol && b.min.y <= want.min.y + tol &&
                        b.max.x >= want.max.x - tol && b.max.y >= want.max.y - tol;
    const bool is_tight =
        std::fabs(b.min.x - want.min.x) <= tol && std::fabs(b.min.y - want.min.y) <= tol &&
        std::fabs(b.max.x - want.max.x) <= tol && std::fabs(b.max.y - want.max.y) <= tol;
    const int me = static_cast<int>(i);
    if (!covers)
      box = Violation{me, box_not_covering(b, name_of(me), canonical(t, me), want),
                      io::rect_to_json(want), io::rect_to_json(b)};
    else if (!is_tight)
      box = Violation{me, box_not_tight(b, name_of(me), canonical(t, me), want),
                      io::rect_to_json(want), io::rect_to_json(b)};
  }
  test("boxes", rubric.cuts, box ? 0 : 1, box ? box->why : boxes_right(written != 0));

  // The quality against the reference: the same grouping, or the expected
  // cost of a query (the surface area heuristic) compared with the reference's.
  std::optional<Violation> differ;
  double fraction = 0;
  const double ref_cost = sah_cost(ref_sub, tight_boxes(ref_sub, scene));
  const double got_cost = sah_cost(t, tight);
  if (!refs && !stop) {
    if (canonical(t, 0) == canonical(ref_sub, 0)) {
      fraction = 1;
    } else {
      // Within 5 % of the reference (or better) is full marks, 50 % worse none.
      const double ratio = ref_cost > 0 ? got_cost / ref_cost : 1.0;
      fraction = std::clamp((1.5 - ratio) / 0.45, 0.0, 1.0);
      differ = Violation{
          0,
          other_grouping(part.params.method, got_cost, ref_cost, ratio),
          {{"grouping", canonical(ref_sub, 0)}, {"cost", io::number_to_json(round2(ref_cost))}},
          {{"grouping", canonical(t, 0)}, {"cost", io::number_to_json(round2(got_cost))}}};
    }
  }
  test("match", rubric.match, fraction,
       fraction >= 1 - 1e-12 && !differ ? same_grouping()
       : differ                         ? differ->why
                                        : rules_broken());

  const std::optional<Violation>& worst = refs ? refs : stop ? stop : box ? box : differ;
  if (worst) {
    const std::string w = where_of(worst->node);
    g.first_mistake = Mistake{part.id, worst->node, w, worst->expected, worst->got, worst->why};
    g.feedback.push_back(tree_mistake(part.id, w, worst->why));
    Figure given_figure;
    given_figure.name = part.id + "-given";
    given_figure.tree = bvh_model_of(t, scene, tight, ref.bounds);
    given_figure.scene = scene;
    g.figures.push_back(std::move(expected_figure));
    g.figures.push_back(std::move(given_figure));
  } else {
    g.feedback.push_back(tree_right(part.id));
  }
  return g;
}

}  // namespace scenetree::grade::detail

namespace scenetree::grade::detail {

// ===========================================================================
// Grading a point query: the lecture's descent, only into cells (boxes) that
// hold the point, depth first with the children in order; the bodies of the
// leaves reached are tested, each once. Then the result: the bodies that
// hold the point.

namespace {

using io::quote;

// "(2, 4.5)", in Czech "[2; 4,5]".
std::string point_text(Vec2 p, bool cs = false) {
  std::string out(1, cs ? '[' : '(');
  out += captions::full_number(p.x, cs);
  out += captions::list_separator(cs);
  out += captions::full_number(p.y, cs);
  out += cs ? ']' : ')';
  return out;
}

// ===========================================================================
// Wording: the feedback on a point query, in English and Czech side by side.
// A BVH's node holds the point in its box, the other structures' in its cell.

struct VolumeWords {
  const char* en;
  const char* cs;
};

VolumeWords volume_words(bool bvh) {
  return bvh ? VolumeWords{"box", "obálka"} : VolumeWords{"cell", "buňka"};
}

Caption nodes_visited(std::size_t matched, std::size_t n, std::size_t extra) {
  return {std::to_string(matched) + " of " + std::to_string(n) + " right" +
              (extra ? ", " + std::to_string(extra) + " too many" : ""),
          std::to_string(matched) + " z " + std::to_string(n) + " správně" +
              (extra ? ", " + std::to_string(extra) + " navíc" : "")};
}

Caption query_over(VolumeWords volume, Vec2 p) {
  return {"The query is over: every " + std::string(volume.en) + " holding the point " +
              point_text(p) + " has been visited.",
          "Dotaz je u konce: všechny uzly, jejichž " + std::string(volume.cs) + " obsahuje bod " +
              point_text(p, true) + ", jsou navštíveny."};
}

Caption no_such_node(const std::string& node) {
  return {"The tree has no node " + quote(node) + ".", "Strom nemá uzel " + quote(node) + "."};
}

Caption point_not_held(VolumeWords volume, const std::string& node, Vec2 p) {
  return {"The " + std::string(volume.en) + " of node " + node + " does not hold the point " +
              point_text(p) +
              ": the query descends only into volumes that hold it (and skips "
              "everything below the others).",
          "Uzel " + node + " bod " + point_text(p, true) + " neobsahuje (" + volume.cs +
              "): dotaz sestupuje jen do obálek, které bod obsahují (a vše pod "
              "ostatními přeskočí)."};
}

Caption depth_first(const std::string& want) {
  return {"Next comes node " + want +
              ": the query goes depth first, the children of a node in their order.",
          "Další je uzel " + want + ": dotaz jde do hloubky, potomky uzlu v jejich pořadí."};
}

Caption leaf_tests(const std::string& node, const std::vector<std::string>& tested) {
  return {"In leaf " + node + " the bodies " + listing(tested) +
              " are tested: each body of a leaf reached, once (a body tested in an "
              "earlier leaf is not tested again).",
          "V listu " + node + " se testují tělesa " + listing(tested) +
              ": každé těleso dosaženého listu, jednou (těleso testované "
              "v dřívějším listu se znovu netestuje)."};
}

Caption node_missing(VolumeWords volume, const std::string& want, Vec2 p) {
  return {
      "Node " + want + " is missing: its " + volume.en + " holds the point " + point_text(p) + ".",
      "Chybí uzel " + want + ": jeho " + volume.cs + " obsahuje bod " + point_text(p, true) + "."};
}

Caption point_lies_in(Vec2 p, const std::string& want, bool given, const std::string& got) {
  return {"The point " + point_text(p) + " lies in " + want + ", not " +
              (given ? got : std::string("(missing)")) + ".",
          "Bod " + point_text(p, true) + " leží v " + want + ", ne " +
              (given ? got : std::string("(chybí)")) + "."};
}

}  // namespace

std::vector<PointStep> point_steps(const TreeModel& tree, const Scene& scene,
                                   const TreePointQuery& q) {
  std::vector<PointStep> out;
  std::vector<char> tested(scene.objects.size(), 0);
  for (int n : q.nodes_entered) {
    PointStep step;
    step.node = n;
    for (int o : tree.nodes[static_cast<std::size_t>(n)].objects)
      if (!tested[static_cast<std::size_t>(o)]) {
        tested[static_cast<std::size_t>(o)] = 1;
        step.tested.push_back(o);
      }
    out.push_back(std::move(step));
  }
  return out;
}

// ===========================================================================
// Grading a part

PartGrade grade_point_query(const GradingExercise& gx, const Part& part, const Submission& sub) {
  PartGrade g;
  const io::Exercise& ex = gx.exercise;
  const Scene& scene = ex.scene;
  const Vec2 p = *ex.point;
  const TreeModel tree = part.reference.tree ? *part.reference.tree : query_tree(ex, part);
  const TreePointQuery q = locate_point(tree, scene, p);
  const std::vector<PointStep> ref = point_steps(tree, scene, q);
  const Rubric& rubric = part.rubric;
  const std::size_t n = ref.size();
  const std::size_t m = sub.steps.size();
  const double per = n > 0 ? rubric.steps / static_cast<double>(n) : 0;
  const double extra_cost = rubric.extra_step >= 0 ? rubric.extra_step : per;
  const VolumeWords volume = volume_words(tree.structure == StructureKind::bvh);

  auto same = [&](const PointStep& e, const SubmittedStep& s) {
    if (s.start || s.node != tree.nodes[static_cast<std::size_t>(e.node)].label) return false;
    std::vector<std::string> a = object_ids(scene, e.tested);
    std::vector<std::string> b = s.tested.value_or(std::vector<std::string>{});
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    return a == b;
  };
  // The student's steps that fit the reference in order earn credit, so one
  // wrong descent costs only its steps.
  const std::vector<bool> fits = align_in_order(
      m, n, [&](std::size_t i, std::size_t j) { return same(ref[j], sub.steps[i]); });
  const auto matched = static_cast<std::size_t>(std::count(fits.begin(), fits.end(), true));
  const std::size_t extra = m > n ? m - n : 0;
  // Steps beyond the reference's count cost, as in a traversal.
  double steps_score = per * static_cast<double>(matched) - extra_cost * static_cast<double>(extra);
  steps_score = std::clamp(steps_score, 0.0, rubric.steps);
  g.tests.push_back({part.id + ": nodes visited", round2(steps_score), round2(rubric.steps),
                     nodes_visited(matched, n, extra)});
  g.score += steps_score;

  // The first difference, in order.
  std::size_t k = 0;
  while (k < m && k < n && same(ref[k], sub.steps[k])) ++k;
  if (k > 0) g.feedback.push_back(steps_right(k));
  auto step_json_of = [&](const PointStep& e) {
    json j = json::object();
    j["node"] = tree.nodes[static_cast<std::size_t>(e.node)].label;
    if (tree.nodes[static_cast<std::size_t>(e.node)].is_leaf())
      j["tested"] = names_json(object_ids(scene, e.tested));
    return j;
  };
  if (k < std::max(m, n)) {
    Mistake mistake;
    mistake.part = part.id;
    mistake.step = static_cast<int>(k + 1);
    if (k < n) mistake.expected = step_json_of(ref[k]);
    if (k < m) {
      const SubmittedStep& s = sub.steps[k];
      mistake.where = s.where;
      mistake.got = submitted_json(s);
      const int given = [&] {
        for (const TreeNode& node : tree.nodes)
          if (node.label == s.node) return node.id;
        return -1;
      }();
      if (k >= n)
        mistake.why = query_over(volume, p);
      else if (given < 0)
        mistake.why = no_such_node(s.node);
      else if (!node_holds(tree.nodes[static_cast<std::size_t>(given)], p))
        mistake.why = point_not_held(volume, s.node, p);
      else if (s.node != tree.nodes[static_cast<std::size_t>(ref[k].node)].label)
        mistake.why = depth_first(tree.nodes[static_cast<std::size_t>(ref[k].node)].label);
      else if (!tree.nodes[static_cast<std::size_t>(ref[k].node)].is_leaf())
        mistake.why = inner_node_tests_nothing(s.node);
      else
        mistake.why = leaf_tests(s.node, object_ids(scene, ref[k].tested));
      g.feedback.push_back(step_wrong(k + 1, s.where, mistake.why));
    } else {
      mistake.got = nullptr;
      mistake.why =
          node_missing(volume, tree.nodes[static_cast<std::size_t>(ref[k].node)].label, p);
      g.feedback.push_back(step_missing(k + 1, mistake.why));
    }
    g.first_mistake = mistake;
    Figure f;
    f.name = part.id + "-expected";
    f.tree = tree;
    f.scene = scene;
    f.point = p;
    g.figures.push_back(std::move(f));
  }

  // The result: the bodies holding the point.
  std::vector<std::string> want = object_ids(scene, q.objects);
  std::vector<std::string> got = sub.result_set;
  std::sort(want.begin(), want.end());
  std::sort(got.begin(), got.end());
  got.erase(std::unique(got.begin(), got.end()), got.end());
  const bool result_ok = sub.has_result && want == got;
  const std::string want_text = want.empty() ? std::string("none") : join(want, " ");
  const std::string got_text = got.empty() ? std::string("none") : join(got, " ");
  g.tests.push_back({part.id + ": result", result_ok ? round2(rubric.result) : 0,
                     round2(rubric.result),
                     result_output(result_ok, sub.has_result, want_text, got_text)});
  if (result_ok) g.score += rubric.result;
  g.feedback.push_back(result_ok ? result_right(want_text)
                                 : point_lies_in(p, want_text, sub.has_result, got_text));
  return g;
}

}  // namespace scenetree::grade::detail

namespace scenetree::grade {

namespace {

using io::json;
using io::quote;
using io::Reader;

std::string structure_of(const std::string& kind) {
  return kind.substr(0, kind.find('-'));
}
bool is_traversal(const std::string& kind) {
  return kind.ends_with("-traversal");
}
bool is_build(const std::string& kind) {
  return kind.ends_with("-build");
}
bool is_point_query(const std::string& kind) {
  return kind.ends_with("-point-query");
}

// ===========================================================================
// The exercise: rubric and parts

void read_rubric(const json& value, const std::string& file, const std::string& pointer,
                 Rubric& rubric) {
  if (value.is_null()) return;
  const Reader at(value, file, pointer);
  const io::ObjectReader r(
      at, {"steps", "result", "extra_step", "cuts", "stop", "references", "match"});
  auto take = [&](const char* key, double& out) {
    if (auto v = r.optional(key)) {
      out = v->number_at_least(0);
      if (out > 1e6) v->fail("at most 1e6 points");
    }
  };
  take("steps", rubric.steps);
  take("result", rubric.result);
  take("extra_step", rubric.extra_step);
  take("cuts", rubric.cuts);
  take("stop", rubric.stop);
  take("references", rubric.references);
  take("match", rubric.match);
}

void fill_defaults(Part& part) {
  Rubric& r = part.rubric;
  const double p = part.points;
  if (is_traversal(part.kind) || is_point_query(part.kind)) {
    if (r.steps < 0 && r.result < 0) {
      r.steps = 0.8 * p;
      r.result = 0.2 * p;
    } else if (r.steps < 0) {
      r.steps = std::max(0.0, p - r.result);
    } else if (r.result < 0) {
      r.result = std::max(0.0, p - r.steps);
    }
    part.points = r.steps + r.result;
  } else {
    const bool quad = detail::structure_of_kind(part.kind) == StructureKind::quadtree;
    double* all[] = {&r.cuts, &r.stop, &r.references, &r.match};
    const double defaults[] = {quad ? 0.0 : 0.2, 0.2, 0.2, quad ? 0.6 : 0.4};
    double given = 0;
    int missing = 0;
    for (double* v : all) {
      if (*v >= 0)
        given += *v;
      else
        ++missing;
    }
    if (missing == 4) {
      for (int i = 0; i < 4; ++i) *all[i] = defaults[i] * p;
    } else {
      double share = 0;
      for (int i = 0; i < 4; ++i)
        if (*all[i] < 0) share += defaults[i];
      const double left = std::max(0.0, p - given);
      for (int i = 0; i < 4; ++i)
        if (*all[i] < 0) *all[i] = share > 0 ? left * defaults[i] / share : 0;
    }
    part.points = r.cuts + r.stop + r.references + r.match;
  }
}

io::ExerciseParams read_params(const Reader& at, io::ExerciseParams params) {
  const io::ObjectReader o(
      at, {"max_depth", "max_objects", "split", "mode", "mailbox", "after_mistake"});
  if (auto v = o.optional("max_depth")) params.max_depth = v->integer(0, 64);
  if (auto v = o.optional("max_objects")) params.max_objects = v->integer(0, 1000000);
  if (auto v = o.optional("split")) {
    params.split = v->string();
    if (params.split != "midpoint" && params.split != "median" && params.split != "sah")
      v->fail("split must be \"midpoint\", \"median\" or \"sah\"");
  }
  if (auto v = o.optional("mode")) {
    if (v->string() == "lecture")
      params.mode = TraversalMode::lecture;
    else if (v->string() == "exact")
      params.mode = TraversalMode::exact;
    else
      v->fail("mode must be \"lecture\" or \"exact\"");
  }
  if (auto v = o.optional("mailbox")) params.mailbox = v->boolean();
  if (auto v = o.optional("after_mistake")) {
    params.after_mistake = v->string();
    if (params.after_mistake != "stop" && params.after_mistake != "continue" &&
        params.after_mistake != "resync")
      v->fail("after_mistake must be \"stop\", \"continue\" or \"resync\"");
  }
  return params;
}

void check_kind(const Part& part, const std::string& file, const std::string& pointer) {
  const bool known = (is_traversal(part.kind) && detail::traversal_gradable(part.kind)) ||
                     (is_build(part.kind) && detail::build_gradable(part.kind)) ||
                     (is_point_query(part.kind) && detail::point_query_gradable(part.kind));
  if (!known)
    throw InputError(file, pointer,
                     "exercises of kind " + quote(part.kind) +
                         " cannot be graded yet (traversals of kdtree, quadtree, bvh and bsp; "
                         "builds of kdtree, quadtree and bvh; point queries can)");
}

}  // namespace

double GradingExercise::max_score() const {
  double total = 0;
  for (const Part& p : parts) total += p.points;
  return total;
}

GradingExercise prepare(const io::Exercise& exercise) {
  // Scene graphs: scenegraph_grade.cpp.
  if (io::is_scenegraph_kind(exercise.kind)) return prepare_scenegraph(exercise);
  // Bounding volumes: volumes_grade.cpp.
  if (io::is_volume_kind(exercise.kind)) return prepare_volumes(exercise);
  GradingExercise gx;
  gx.exercise = exercise;
  Part main;
  main.kind = exercise.kind;
  main.id = is_build(exercise.kind) ? structure_of(exercise.kind) : exercise.id;
  main.params = exercise.params;
  main.points = exercise.points;
  check_kind(main, exercise.file, "/kind");
  read_rubric(exercise.rubric, exercise.file, "/rubric", main.rubric);
  gx.parts.push_back(main);
  if (!exercise.parts.is_null()) {
    const Reader parts(exercise.parts, exercise.file, "/parts");
    const std::size_t n = parts.array(1, 8);
    for (std::size_t i = 0; i < n; ++i) {
      const Reader at = parts.element(i);
      const io::ObjectReader r(at, {"kind", "params", "points", "rubric"});
      Part part;
      const Reader kind = r.required("kind");
      part.kind = kind.string();
      if (!is_build(part.kind))
        kind.fail(
            "a further part is a build: \"kdtree-build\", \"quadtree-build\" or "
            "\"bvh-build\"");
      part.id = structure_of(part.kind);
      check_kind(part, exercise.file, kind.pointer());
      for (const Part& p : gx.parts)
        if (p.id == part.id) kind.fail("a second part of kind " + quote(part.kind));
      part.params = exercise.params;
      if (auto p = r.optional("params")) part.params = read_params(*p, exercise.params);
      part.points = exercise.points;
      if (auto p = r.optional("points")) part.points = p->number_at_least(0);
      if (auto p = r.optional("rubric"))
        read_rubric(p->value(), exercise.file, p->pointer(), part.rubric);
      gx.parts.push_back(part);
    }
  }
  if (gx.parts.size() > 1 && !is_build(main.kind))
    throw InputError(exercise.file, "/parts", "only build exercises have further parts");
  for (Part& p : gx.parts) {
    if (is_build(p.kind) && exercise.tree &&
        exercise.tree->structure == detail::structure_of_kind(p.kind))
      p.model_tree = exercise.tree;
    fill_defaults(p);
    p.reference = solve_part(gx, p);
  }
  return gx;
}

Reference solve_part(const GradingExercise& gx, const Part& part) {
  if (part.reference.trace || part.reference.tree) return part.reference;
  Reference r;
  if (is_traversal(part.kind))
    r.trace = detail::reference_trace(gx.exercise, part);
  else if (is_point_query(part.kind))
    r.tree = detail::query_tree(gx.exercise, part);
  else
    r.tree = part.model_tree ? *part.model_tree : detail::built_tree(gx.exercise, part);
  return r;
}

Submission solve(const GradingExercise& gx) {
  if (io::is_scenegraph_kind(gx.exercise.kind)) return solve_scenegraph(gx);
  if (io::is_volume_kind(gx.exercise.kind)) return solve_volumes(gx);
  Submission sub;
  sub.exercise = gx.exercise.id;
  sub.student = "reference";
  for (const Part& part : gx.parts) {
    const Reference r = solve_part(gx, part);
    if (r.trace) {
      const Trace& t = *r.trace;
      sub.has_steps = true;
      for (const TraceStep& s : t.steps) {
        if (s.action != StepAction::inner && s.action != StepAction::leaf &&
            s.action != StepAction::prune)
          continue;
        const detail::Expected e = detail::expected_from(s);
        SubmittedStep step;
        step.node = e.label;
        step.pruned = e.action == StepAction::prune;
        step.kd_case = e.kd_case;
        if (e.action == StepAction::inner) step.pushed = detail::labels(t.tree, e.pushed);
        if (e.action == StepAction::leaf) step.tested = detail::object_ids(t.scene, e.tested);
        step.stack = detail::labels(t.tree, e.stack);
        sub.steps.push_back(std::move(step));
      }
      sub.has_result = true;
      if (t.result.hit())
        sub.result = t.scene.objects[static_cast<std::size_t>(t.result.object)].id;
    }
    if (r.tree && is_point_query(part.kind)) {
      const Scene& scene = gx.exercise.scene;
      const TreePointQuery q = locate_point(*r.tree, scene, *gx.exercise.point);
      sub.has_steps = true;
      for (const detail::PointStep& p : detail::point_steps(*r.tree, scene, q)) {
        SubmittedStep step;
        step.node = r.tree->nodes[static_cast<std::size_t>(p.node)].label;
        if (r.tree->nodes[static_cast<std::size_t>(p.node)].is_leaf())
          step.tested = detail::object_ids(scene, p.tested);
        sub.steps.push_back(std::move(step));
      }
      sub.has_result = true;
      sub.result_set = detail::object_ids(scene, q.objects);
      if (!sub.result_set.empty()) sub.result = sub.result_set.front();
    } else if (r.tree) {
      sub.trees.push_back(detail::submitted_from_model(*r.tree, gx.exercise.scene));
    }
  }
  return sub;
}

GradeResult grade_submission(const GradingExercise& gx, const Submission& sub) {
  if (io::is_scenegraph_kind(gx.exercise.kind)) return grade_scenegraph(gx, sub);
  if (io::is_volume_kind(gx.exercise.kind)) return grade_volumes(gx, sub);
  GradeResult result;
  result.exercise = gx.exercise.id;
  result.student = sub.student;
  result.submission_file = sub.file;
  result.max_score = detail::round2(gx.max_score());
  if (!sub.exercise.empty() && sub.exercise != gx.exercise.id)
    result.feedback.push_back(detail::names_other_exercise(sub.exercise, gx.exercise.id));
  double score = 0;
  std::vector<bool> tree_used(sub.trees.size(), false);
  for (const Part& part : gx.parts) {
    detail::PartGrade g;
    if (is_traversal(part.kind)) {
      g = detail::grade_traversal(gx, part, sub);
    } else if (is_point_query(part.kind)) {
      g = detail::grade_point_query(gx, part, sub);
    } else {
      const SubmittedTree* given = nullptr;
      const std::optional<StructureKind> want = detail::structure_of_kind(part.kind);
      for (std::size_t i = 0; i < sub.trees.size() && !given; ++i)
        if (!tree_used[i] && sub.trees[i].structure == want) {
          given = &sub.trees[i];
          tree_used[i] = true;
        }
      g = want == StructureKind::bvh ? detail::grade_bvh_build(gx, part, given)
                                     : detail::grade_subdivision_build(gx, part, given);
    }
    score += std::clamp(g.score, 0.0, part.points);
    for (TestResult& t : g.tests) result.tests.push_back(std::move(t));
    for (Caption& c : g.feedback) result.feedback.push_back(std::move(c));
    for (Figure& f : g.figures) result.figures.push_back(std::move(f));
    if (!result.first_mistake && g.first_mistake) result.first_mistake = std::move(g.first_mistake);
  }
  for (std::size_t i = 0; i < sub.trees.size(); ++i)
    if (!tree_used[i])
      result.feedback.push_back(
          detail::tree_not_asked_for(sub.trees[i].structure.value_or(StructureKind::kdtree)));
  result.score = detail::round2(std::clamp(score, 0.0, gx.max_score()));
  return result;
}

GradeResult grade_file(const GradingExercise& gx, const std::string& path) {
  // Only reading can fail on the student's side: an error while grading is
  // the exercise's (and reaches the caller).
  std::optional<Submission> submission;
  try {
    submission = read_submission(path);
  } catch (const InputError& e) {
    GradeResult r;
    r.exercise = gx.exercise.id;
    r.student = std::filesystem::path(path).stem().string();
    r.submission_file = path;
    r.read = false;
    r.score = 0;
    r.max_score = detail::round2(gx.max_score());
    const std::string message = e.message();
    r.feedback.push_back(detail::not_read(message));
    r.tests.push_back({"submission", 0, r.max_score, detail::not_read_output(message)});
    return r;
  }
  GradeResult r = grade_submission(gx, *submission);
  if (r.student.empty()) r.student = std::filesystem::path(path).stem().string();
  return r;
}

json grade_to_json(const GradeResult& r, const std::string& lang) {
  const bool cs = lang == "cs";
  json j = json::object();
  j["format"] = kGradeFormat;
  j["exercise"] = r.exercise;
  j["student"] = r.student;
  j["submission"] = r.submission_file;
  j["score"] = io::number_to_json(r.score);
  j["max_score"] = io::number_to_json(r.max_score);
  j["read"] = r.read;
  json tests = json::array();
  for (const TestResult& t : r.tests)
    tests.push_back({{"name", t.name},
                     {"score", io::number_to_json(t.score)},
                     {"max_score", io::number_to_json(t.max_score)},
                     {"output", cs ? t.output.cs : t.output.en}});
  j["tests"] = std::move(tests);
  if (r.first_mistake) {
    const Mistake& m = *r.first_mistake;
    j["first_mistake"] = {{"part", m.part},   {"step", m.step},
                          {"where", m.where}, {"expected", m.expected},
                          {"got", m.got},     {"why", {{"en", m.why.en}, {"cs", m.why.cs}}}};
  } else {
    j["first_mistake"] = nullptr;
  }
  json feedback = json::array();
  for (const Caption& c : r.feedback) feedback.push_back(cs ? c.cs : c.en);
  j["feedback"] = std::move(feedback);
  return j;
}

std::string feedback_text(const GradeResult& r, const std::string& lang) {
  const bool cs = lang == "cs";
  std::string out = r.exercise + " " + r.student + ": " + io::format_number(r.score) + " / " +
                    io::format_number(r.max_score) + (cs ? " b.\n" : " points\n");
  for (const Caption& c : r.feedback) out += "- " + (cs ? c.cs : c.en) + "\n";
  return out;
}

}  // namespace scenetree::grade
