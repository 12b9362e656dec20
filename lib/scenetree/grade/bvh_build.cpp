// Grading a BVH build. Many groupings are right, so the rules first (every
// body in one leaf, groups of two or more, boxes tight and covering) and
// then the quality against the reference: the expected cost of a query by
// the surface area heuristic.
#include <scenetree/grade/grade_internal.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include <scenetree/grade/structures.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/trace/captions.hpp>

namespace scenetree::grade::detail {

namespace {

using io::quote;

std::string method_name(const std::string& method, bool cs = false) {
  if (method == "bottom-up") return cs ? "slučování zdola nahoru" : "bottom-up merging";
  if (method == "median" && cs) return "medián";
  return method;
}

// "[1.5, 0.8, 16.5, 3.5]"; Czech "[1,5; 0,8; 16,5; 3,5]".
std::string rect_text(const Rect& r, bool cs = false) {
  // Appended piece by piece: GCC 12 warns falsely (-Wstringop-overflow) on "[" + string.
  std::string out(1, '[');
  for (const double v : {r.min.x, r.min.y, r.max.x, r.max.y}) {
    if (out.size() > 1) out += cs ? "; " : ", ";
    out += captions::full_number(round2(v), cs);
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
  const Caption bodies = counted(objects.size(), {"body", "bodies", "těleso", "tělesa", "těles"});
  return {"The " + name + " holds " + bodies.en + ", at most " + std::to_string(max_objects) +
              ": group them in a node of their own.",
          "List " + listing(objects) + " obsahuje " + bodies.cs + ", nejvýše " +
              std::to_string(max_objects) + ": seskupte je ve vlastním uzlu."};
}

Caption leaves_and_groups_kept(int max_objects) {
  const Caption bodies = counted(static_cast<std::size_t>(std::max(max_objects, 0)),
                                 {"body", "bodies", "tělese", "tělesech", "tělesech"});
  return {"leaves of at most " + bodies.en + ", groups of two or more",
          "listy nejvýše po " + bodies.cs + ", skupiny alespoň po dvou"};
}

Caption box_not_covering(const Rect& box, const std::string& name, const std::string& grouping,
                         const Rect& want) {
  return {"The box " + rect_text(box) + " of the " + name +
              " does not cover its members, which reach " + rect_text(want) +
              ": a bounding volume encloses everything below it.",
          "Obálka " + rect_text(box, true) + " uzlu " + grouping +
              " nepokrývá své členy, které sahají do " + rect_text(want, true) +
              ": obalové těleso obsahuje vše pod sebou."};
}

Caption box_not_tight(const Rect& box, const std::string& name, const std::string& grouping,
                      const Rect& want) {
  return {"The box " + rect_text(box) + " of the " + name +
              " is not tight: the min-max box of its members is " + rect_text(want) +
              "; a looser box covers more empty space (space redundancy).",
          "Obálka " + rect_text(box, true) + " uzlu " + grouping +
              " není těsná: min-max obálka jeho členů je " + rect_text(want, true) +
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
          "Jiné seskupení než ve vzorovém řešení (" + method_name(method, true) +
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
  int twice = -1, in_no_leaf = -1;  // the body of a references mistake, for the figure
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
          twice = scene.find(id);
          break;
        }
        leaf_of[id] = static_cast<int>(i);
      }
    for (std::size_t o = 0; o < scene.objects.size() && !refs; ++o)
      if (!leaf_of.count(scene.objects[o].id)) {
        refs = Violation{0, body_in_no_leaf(scene.objects[o].id), scene.objects[o].id, nullptr};
        in_no_leaf = static_cast<int>(o);
      }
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
    // The figure marks the node of the mistake: a box that does not cover or
    // is not tight beside the tight one; a body in no leaf or in two.
    render::MistakeMarks marks;
    if (&worst == &box) {
      marks.wrong_nodes = {worst->node};
      marks.wrong_boxes = {*t.nodes[static_cast<std::size_t>(worst->node)].box};
      marks.right_boxes = {tight[static_cast<std::size_t>(worst->node)]};
    } else if (&worst == &refs) {
      if (in_no_leaf < 0) marks.wrong_nodes = {worst->node};
      if (twice >= 0) marks.wrong_objects = {twice};
      if (in_no_leaf >= 0) marks.right_objects = {in_no_leaf};
    } else if (&worst == &stop) {
      marks.wrong_nodes = {worst->node};
    }
    add_build_mistake(g, part, where_of(worst->node), *worst, build_rule_bvh(),
                      std::move(expected_figure), bvh_model_of(t, scene, tight, ref.bounds), scene,
                      std::move(marks));
  } else {
    g.feedback.push_back(tree_right(part.id));
    g.feedback.back().hint = g.feedback.back().caption();
  }
  return g;
}

}  // namespace scenetree::grade::detail
