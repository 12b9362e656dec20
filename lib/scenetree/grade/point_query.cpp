// Grading a point query: the lecture's descent, only into cells (boxes) that
// hold the point, depth first with the children in order; the bodies of the
// leaves reached are tested, each once. Then the result: the bodies that
// hold the point.
#include <scenetree/grade/grade_internal.hpp>

#include <algorithm>

#include <scenetree/grade/structures.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/trace/captions.hpp>

namespace scenetree::grade::detail {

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

// What Reveal::where says in place of the answer: where and which rule.
Caption depth_first_rule() {
  return {
      "This is not the next node: the query goes depth first, the children of a node in "
      "their order, into the volumes that hold the point only.",
      "Tohle není další uzel: dotaz jde do hloubky, potomky uzlu v jejich pořadí, a jen do "
      "obálek, které bod obsahují."};
}

Caption leaf_tests_rule(const std::string& node) {
  return {"In leaf " + node +
              " the bodies tested are not right: each body of a leaf reached is tested, once.",
          "V listu " + node +
              " se netestují správná tělesa: testuje se každé těleso dosaženého listu, jednou."};
}

Caption nodes_missing_rule() {
  return {
      "Steps are missing: the query has not yet visited every node whose volume holds the "
      "point.",
      "Kroky chybí: dotaz ještě nenavštívil všechny uzly, jejichž obálka bod obsahuje."};
}

Caption result_rule() {
  return {"The result is not right: it is the bodies whose shapes hold the point.",
          "Výsledek není správný: tvoří ho tělesa, jejichž tvar bod obsahuje."};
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
  // Every line with what Reveal::where shows of it (the line itself when it
  // gives no answer away).
  const auto say = [&](const Caption& line, std::optional<Caption> hint = std::nullopt) {
    g.feedback.push_back(FeedbackLine(line, hint ? *hint : line));
  };
  if (k > 0) say(steps_right(k));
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
      std::optional<Caption> rule;  // the why without the answer, where it has one
      if (k >= n) {
        mistake.why = query_over(volume, p);
      } else if (given < 0) {
        mistake.why = no_such_node(s.node);
      } else if (!node_holds(tree.nodes[static_cast<std::size_t>(given)], p)) {
        mistake.why = point_not_held(volume, s.node, p);
      } else if (s.node != tree.nodes[static_cast<std::size_t>(ref[k].node)].label) {
        mistake.why = depth_first(tree.nodes[static_cast<std::size_t>(ref[k].node)].label);
        rule = depth_first_rule();
      } else if (!tree.nodes[static_cast<std::size_t>(ref[k].node)].is_leaf()) {
        mistake.why = inner_node_tests_nothing(s.node);
      } else {
        mistake.why = leaf_tests(s.node, object_ids(scene, ref[k].tested));
        rule = leaf_tests_rule(s.node);
      }
      g.first_mistake_hint = step_wrong(k + 1, s.where, rule ? *rule : mistake.why);
      say(step_wrong(k + 1, s.where, mistake.why), g.first_mistake_hint);
    } else {
      mistake.got = nullptr;
      mistake.why =
          node_missing(volume, tree.nodes[static_cast<std::size_t>(ref[k].node)].label, p);
      g.first_mistake_hint = nodes_missing_rule();
      say(step_missing(k + 1, mistake.why), g.first_mistake_hint);
    }
    g.first_mistake = mistake;
    // The reference's query, the node the student wrote at that step marked
    // beside the right one, and the bodies they tested wrongly or left out.
    Figure f;
    f.name = part.id + "-expected";
    f.tree = tree;
    f.scene = scene;
    f.point = p;
    if (k < n) {
      const int right_node = ref[k].node;
      int written = -1;
      if (k < m)
        for (const TreeNode& node : tree.nodes)
          if (node.label == sub.steps[k].node) written = node.id;
      if (written != right_node) {
        if (written >= 0) f.mistake.wrong_nodes = {written};
        f.mistake.right_nodes = {right_node};
      } else if (k < m) {
        const std::vector<std::string> tested =
            sub.steps[k].tested.value_or(std::vector<std::string>{});
        for (const std::string& id : tested) {
          const int o = scene.find(id);
          if (o >= 0 &&
              std::find(ref[k].tested.begin(), ref[k].tested.end(), o) == ref[k].tested.end())
            f.mistake.wrong_objects.push_back(o);
        }
        for (int o : ref[k].tested)
          if (std::find(tested.begin(), tested.end(),
                        scene.objects[static_cast<std::size_t>(o)].id) == tested.end())
            f.mistake.right_objects.push_back(o);
        if (!f.mistake.marks_anything()) f.mistake.wrong_nodes = {written};
      }
    }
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
  if (result_ok)
    say(result_right(want_text));
  else
    say(point_lies_in(p, want_text, sub.has_result, got_text), result_rule());
  return g;
}

}  // namespace scenetree::grade::detail
