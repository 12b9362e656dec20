// The steps of traversals and point queries: the expected step, a student's
// step compared with it, the student's steps aligned with the reference's,
// and the feedback on steps that every traversal and point query gives.
#include <scenetree/grade/grade_internal.hpp>

#include <algorithm>
#include <iterator>

#include <scenetree/io/json_io.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/trace/captions.hpp>

namespace scenetree::grade::detail {

namespace {

using io::quote;

std::string case_number(const std::string& c) {
  return c == "near" ? "6.1" : c == "far" ? "6.2" : "6.3";
}
std::string case_number_cs(const std::string& c) {
  return c == "near" ? "6(1)" : c == "far" ? "6(2)" : "6(3)";
}

// ===========================================================================
// Wording: why a step is wrong, in English and Czech side by side

Caption start_comes_first() {
  return {"The start step comes only first: here a node is taken from the stack.",
          "Počáteční krok je jen první: tady se ze zásobníku bere uzel."};
}

Caption top_of_stack(const std::string& label, bool leaf, const std::string& given) {
  return {"The lecture's step 1 takes the node on the top of the stack: " +
              captions::node_name(label, leaf, false) + ", not " + quote(given) + ".",
          "Krok 1 algoritmu bere uzel z vrcholu zásobníku: " +
              captions::node_name(label, leaf, true) + ", ne " + quote(given) + "."};
}

Caption only_bvh_drops() {
  return {
      "Only a BVH drops a node unopened (its box beginning beyond the "
      "nearest hit); here the node taken from the stack is processed.",
      "Jen BVH zahazuje uzel bez otevření (jeho obálka začíná za nejbližším "
      "průsečíkem); tady se uzel vzatý ze zásobníku zpracuje."};
}

Caption missed_box_not_dropped(const std::string& label) {
  return {"Node " + label +
              " is not dropped: the ray misses its box, so "
              "nothing is pushed or tested, but the node is "
              "processed, not pruned.",
          "Uzel " + label +
              " se nezahazuje: paprsek jeho obálku mine, nic "
              "se nevkládá ani netestuje, ale uzel se "
              "zpracuje, nezahodí."};
}

Caption box_before_hit_not_dropped(const std::string& label,
                                   const std::optional<RayInterval>& interval,
                                   const std::optional<double>& best_t) {
  return {
      "Node " + label + " is not dropped: its box begins at t = " +
          (interval ? io::format_number(interval->t_enter) : std::string("?")) +
          (best_t ? ", before the nearest hit (t = " + io::format_number(*best_t) + ")"
                  : ", and no hit is known yet") +
          ", so it may hold a nearer hit.",
      "Uzel " + label + " se nezahazuje: jeho obálka začíná v t = " +
          (interval ? captions::full_number(interval->t_enter, true) : std::string("?")) +
          (best_t
               ? ", před nejbližším průsečíkem (t = " + captions::full_number(*best_t, true) + ")"
               : " a žádný průsečík zatím neznáme") +
          ", takže může obsahovat bližší průsečík."};
}

Caption dropped_not_opened() {
  return {"A dropped node is not opened: nothing is pushed or tested.",
          "Zahozený uzel se neotevírá: nic se nevkládá ani netestuje."};
}

Caption bvh_has_no_case() {
  return {
      "A BVH node has no case 6.1-6.3: it pushes the children whose boxes the "
      "ray meets, the one it enters first on top.",
      "Uzel BVH nemá případy 6(1)-6(3): vkládá potomky, jejichž obálky "
      "paprsek protíná, tu, do které vstoupí nejdřív, navrch."};
}

Caption case_not_given() {
  return {"The step does not say which case of step 6 applies.",
          "Krok neuvádí, který případ kroku 6 nastává."};
}

Caption other_case(const std::string& want, const std::string& given) {
  return {"This is case " + case_number(want) + ", not " + case_number(given) + ":",
          "Nastává případ " + case_number_cs(want) + ", ne " + case_number_cs(given) + ":"};
}

Caption quadtree_has_no_case() {
  return {
      "A quadtree node has no case 6.1-6.3: it pushes the children the ray "
      "crosses, the first one entered last (on top).",
      "Uzel kvadrantového (kvadratického) stromu nemá případy 6(1)-6(3): vkládá potomky, "
      "kterými paprsek prochází, ten první naposledy (navrch)."};
}

Caption pushed_in_wrong_order() {
  return {
      "The right children, in the wrong order: the far child is pushed "
      "first, so that the near child lies on top and is visited first.",
      "Potomci jsou správně, ale ve špatném pořadí: vzdálenější se vkládá první, "
      "aby bližší ležel navrchu a přišel na řadu dřív."};
}

Caption leaf_has_no_case() {
  return {"A leaf has no case: its bodies are tested (step 2).",
          "List nemá případ: testují se jeho tělesa (krok 2)."};
}

Caption leaf_pushes_nothing() {
  return {"Nothing is pushed at a leaf: its bodies are tested (step 2).",
          "V listu se nic nevkládá: testují se jeho tělesa (krok 2)."};
}

Caption leaf_body_untested(const std::string& label, const std::vector<std::string>& missing,
                           bool mailbox) {
  return {"Leaf " + label + " holds " + join(missing, ", ") +
              ", which must be tested: step 2 tests every body of the leaf" +
              (mailbox ? " not tested before." : "."),
          "List " + label + " obsahuje " + join(missing, ", ") +
              ", které je třeba otestovat: krok 2 testuje každé těleso listu" +
              (mailbox ? ", které ještě testováno nebylo." : ".")};
}

Caption leaf_body_extra(const std::string& label, const std::vector<std::string>& extra,
                        bool mailbox) {
  return {join(extra, ", ") +
              (mailbox && !extra.empty() ? " was tested before or is not in leaf "
                                         : " is not in leaf ") +
              label + ": only the leaf's bodies are tested" +
              (mailbox ? ", each once (mailboxing)." : "."),
          join(extra, ", ") + " v listu " + label +
              (mailbox ? " není nebo už bylo testováno" : " není") +
              ": testují se jen tělesa listu" +
              (mailbox ? ", každé jednou (díky zapamatování testovaných těles)." : ".")};
}

Caption stack_not_given() {
  return {"The step does not give the stack after it.", "Krok neuvádí stav zásobníku po něm."};
}

Caption stack_after(const std::vector<std::string>& stack) {
  return {"After this step the stack is " + listing(stack) + " (bottom first).",
          "Po tomto kroku je na zásobníku " + listing(stack) + " (dno první)."};
}

}  // namespace

// ===========================================================================
// Wording shared by traversals and point queries

Caption steps_right(std::size_t last) {
  return {last == 1 ? "Step 1 is right." : "Steps 1-" + std::to_string(last) + " are right.",
          last == 1 ? "Krok 1 je správně." : "Kroky 1-" + std::to_string(last) + " jsou správně."};
}

Caption step_wrong(std::size_t number, const std::string& where, const Caption& what) {
  return {"Step " + std::to_string(number) + " (" + where + "): " + what.en,
          "Krok " + std::to_string(number) + " (" + where_cs(where) + "): " + what.cs};
}

Caption step_missing(std::size_t number, const Caption& why) {
  return {"Step " + std::to_string(number) + " is missing. " + why.en,
          "Krok " + std::to_string(number) + " chybí. " + why.cs};
}

Caption inner_node_tests_nothing(const std::string& label) {
  return {"Node " + label + " is an inner node: no bodies are tested there.",
          "Uzel " + label + " je vnitřní: tělesa se v něm netestují."};
}

Caption result_output(bool right, bool given, const std::string& want, const std::string& got) {
  if (right) return {"right: " + want, "správně: " + want};
  if (given) return {"expected " + want + ", got " + got, "správně " + want + ", uvedeno " + got};
  return {"missing (expected " + want + ")", "chybí (správně " + want + ")"};
}

Caption result_right(const std::string& want) {
  return {"The result is right: " + want + ".", "Výsledek je správně: " + want + "."};
}

// ===========================================================================
// The expected step

Expected expected_from(const TraceStep& s) {
  Expected e;
  e.action = s.action;
  e.node = s.node;
  e.label = s.label;
  if (s.kd_case) e.kd_case = to_string(*s.kd_case);
  e.pushed = s.pushed;
  e.stack = s.stack;
  for (const ObjectTest& t : s.tested)
    if (!t.cached) e.tested.push_back(t.object);
  e.ends = s.has_accepted && s.accepted >= 0;
  e.interval = s.interval;
  e.caption = s.caption;
  e.trace_index = s.index;
  return e;
}

std::vector<std::string> labels(const TreeModel& tree, const std::vector<int>& ids) {
  std::vector<std::string> out;
  for (int id : ids) out.push_back(tree.nodes[static_cast<std::size_t>(id)].label);
  return out;
}

json step_json(const Expected& e, const Trace& trace) {
  json j = json::object();
  j["node"] = e.label;
  if (e.kd_case) j["case"] = *e.kd_case;
  if (e.action == StepAction::inner) j["pushed"] = names_json(labels(trace.tree, e.pushed));
  if (e.action == StepAction::leaf) j["tested"] = names_json(object_ids(trace.scene, e.tested));
  if (e.action == StepAction::prune) j["pruned"] = true;
  j["stack"] = names_json(labels(trace.tree, e.stack));
  return j;
}

json submitted_json(const SubmittedStep& s) {
  json j = json::object();
  if (s.start)
    j["action"] = "start";
  else
    j["node"] = s.node;
  if (s.kd_case) j["case"] = *s.kd_case;
  if (s.pushed) j["pushed"] = names_json(*s.pushed);
  if (s.tested) j["tested"] = names_json(*s.tested);
  if (s.pruned) j["pruned"] = true;
  if (s.stack) j["stack"] = names_json(*s.stack);
  return j;
}

// ===========================================================================
// Comparing one step

std::optional<Difference> compare(const Expected& e, const SubmittedStep& s, const Trace& trace) {
  const bool quad = trace.structure == StructureKind::quadtree;
  const bool bvh = trace.structure == StructureKind::bvh;
  const std::vector<std::string> stack = labels(trace.tree, e.stack);
  if (s.start) return Difference{"node", e.label, "start", start_comes_first()};
  if (s.node != e.label) {
    return Difference{"node", e.label, s.node,
                      cat(top_of_stack(e.label, e.action == StepAction::leaf, s.node), e.caption)};
  }
  if (e.action == StepAction::prune || s.pruned) {
    if (e.action != StepAction::prune && trace.structure != StructureKind::bvh)
      return Difference{"pruned", false, true, cat(only_bvh_drops(), e.caption)};
    if (e.action != StepAction::prune && !e.interval)
      return Difference{"pruned", false, true, cat(missed_box_not_dropped(e.label), e.caption)};
    if (e.action != StepAction::prune)
      return Difference{"pruned", false, true,
                        cat(box_before_hit_not_dropped(e.label, e.interval, e.best_t), e.caption)};
    if (!s.pruned) return Difference{"pruned", true, false, e.caption};
    if ((s.pushed && !s.pushed->empty()) || (s.tested && !s.tested->empty()))
      return Difference{s.pushed && !s.pushed->empty() ? "pushed" : "tested", json::array(),
                        names_json(s.pushed && !s.pushed->empty() ? *s.pushed : *s.tested),
                        dropped_not_opened()};
  } else if (e.action == StepAction::inner) {
    if (s.tested && !s.tested->empty())
      return Difference{"tested", json::array(), names_json(*s.tested),
                        inner_node_tests_nothing(e.label)};
    if (bvh) {
      if (s.kd_case) return Difference{"case", nullptr, *s.kd_case, bvh_has_no_case()};
    } else if (!quad) {
      if (!s.kd_case)
        return Difference{"case", e.kd_case ? json(*e.kd_case) : json(nullptr), nullptr,
                          cat(case_not_given(), e.caption)};
      if (e.kd_case && *s.kd_case != *e.kd_case)
        return Difference{"case", *e.kd_case, *s.kd_case,
                          cat(other_case(*e.kd_case, *s.kd_case), e.caption)};
    } else if (s.kd_case) {
      return Difference{"case", nullptr, *s.kd_case, quadtree_has_no_case()};
    }
    const std::vector<std::string> pushed = labels(trace.tree, e.pushed);
    if (s.pushed && *s.pushed != pushed) {
      std::vector<std::string> a = pushed;
      std::vector<std::string> b = *s.pushed;
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      const Caption order = a == b ? pushed_in_wrong_order() : Caption{};
      return Difference{"pushed", names_json(pushed), names_json(*s.pushed), cat(order, e.caption)};
    }
  } else {
    if (s.kd_case) return Difference{"case", nullptr, *s.kd_case, leaf_has_no_case()};
    if (s.pushed && !s.pushed->empty())
      return Difference{"pushed", json::array(), names_json(*s.pushed), leaf_pushes_nothing()};
    std::vector<std::string> want = object_ids(trace.scene, e.tested);
    std::vector<std::string> got = s.tested.value_or(std::vector<std::string>{});
    std::vector<std::string> a = want, b = got;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a != b) {
      std::vector<std::string> missing, extra;
      std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(missing));
      std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(extra));
      const Caption why = !missing.empty()
                              ? leaf_body_untested(e.label, missing, trace.options.mailbox)
                              : leaf_body_extra(e.label, extra, trace.options.mailbox);
      return Difference{"tested", names_json(want), names_json(got), why};
    }
  }
  if (!s.stack) return Difference{"stack", names_json(stack), nullptr, stack_not_given()};
  if (*s.stack != stack)
    return Difference{"stack", names_json(stack), names_json(*s.stack),
                      cat(stack_after(stack), e.caption)};
  return std::nullopt;
}

// ===========================================================================
// Aligning the student's steps with the reference's

std::vector<bool> align_in_order(std::size_t given, std::size_t reference,
                                 const std::function<bool(std::size_t, std::size_t)>& equal) {
  const std::size_t m = given;
  const std::size_t n = reference;
  std::vector<std::vector<bool>> eq(m, std::vector<bool>(n, false));
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < n; ++j) eq[i][j] = equal(i, j);
  // lcs[i][j]: the longest common subsequence of the steps from i and from j.
  std::vector<std::vector<int>> lcs(m + 1, std::vector<int>(n + 1, 0));
  for (std::size_t i = m; i-- > 0;)
    for (std::size_t j = n; j-- > 0;)
      lcs[i][j] = eq[i][j] ? lcs[i + 1][j + 1] + 1 : std::max(lcs[i + 1][j], lcs[i][j + 1]);
  std::vector<bool> credited(m, false);
  std::size_t i = 0, j = 0;
  while (i < m && j < n) {
    if (eq[i][j] && lcs[i][j] == lcs[i + 1][j + 1] + 1) {
      credited[i] = true;
      ++i;
      ++j;
    } else if (lcs[i + 1][j] >= lcs[i][j + 1]) {
      ++i;
    } else {
      ++j;
    }
  }
  return credited;
}

}  // namespace scenetree::grade::detail
