// Grading a traversal: the student's steps against the reference trace (and,
// after the first mistake, against the traversal continued from the
// student's own stack, or aligned with the reference's steps), the result,
// the feedback and the figures of the first wrong step.
#include <scenetree/grade/grade_internal.hpp>

#include <algorithm>
#include <cmath>

#include <scenetree/grade/structures.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/trace/captions.hpp>

namespace scenetree::grade::detail {

namespace {

const Plural kSteps{"step", "steps", "krok", "kroky", "kroků"};

/// At most this many later wrong steps get a line each; then "and N more".
constexpr std::size_t kMaxLaterMistakes = 5;

std::string field_en(const std::string& field) {
  if (field == "node") return "node popped";
  if (field == "pushed") return "children pushed";
  if (field == "tested") return "bodies tested";
  if (field == "pruned") return "drop (prune)";
  return field;
}

std::string field_cs(const std::string& field) {
  if (field == "node") return "vzatý uzel";
  if (field == "case") return "případ";
  if (field == "pushed") return "vložení potomci";
  if (field == "tested") return "testovaná tělesa";
  if (field == "stack") return "zásobník";
  if (field == "pruned") return "zahození (prune)";
  return field;
}

// A value of a step as the notation writes it: "2 A", "-" for none, quoted.
Caption notation_value(const json& v) {
  if (v.is_null()) return {"nothing", "nic"};
  if (v.is_boolean()) return v.get<bool>() ? Caption{"yes", "ano"} : Caption{"no", "ne"};
  std::string text;
  if (v.is_array()) {
    std::vector<std::string> items;
    for (const json& e : v) items.push_back(e.is_string() ? e.get<std::string>() : e.dump());
    text = items.empty() ? "-" : join(items);
  } else {
    text = v.is_string() ? v.get<std::string>() : v.dump();
  }
  return {"\"" + text + "\"", "\"" + text + "\""};
}

// ===========================================================================
// Wording: the captions of continued steps and the feedback on a traversal,
// in English and Czech side by side

Caption drop_beyond_hit(const std::string& label, double t_enter, double best_t) {
  return {"Drop node " + label + ": its box begins at t = " + io::format_number(t_enter) +
              ", beyond the nearest hit (t = " + io::format_number(best_t) + ").",
          "Uzel " + label +
              " zahodíme: jeho obálka začíná v t = " + captions::full_number(t_enter, true) +
              ", za nejbližším průsečíkem (t = " + captions::full_number(best_t, true) + ")."};
}

Caption pop_leaf(const std::string& label, bool ended, bool bvh_end) {
  return {"Pop " + captions::node_name(label, true, false) + " and test its bodies (step 2)" +
              (!ended    ? "."
               : bvh_end ? "; the stack is empty: the traversal ends."
                         : "; a hit ends the traversal."),
          "Ze zásobníku vezmeme " + captions::node_name(label, true, true) +
              " a otestujeme jeho tělesa (krok 2)" +
              (!ended    ? "."
               : bvh_end ? "; zásobník je prázdný: procházení končí."
                         : "; zásah procházení ukončí.")};
}

Caption step_test_missing(const std::string& want) {
  return {"missing (expected: " + want + ")", "chybí (správně: " + want + ")"};
}
Caption step_test_right(const std::string& given) {
  return {"right: " + given, "správně: " + given};
}
Caption step_test_wrong(const std::string& given) {
  return {"not right: " + given, "chybně: " + given};
}

Caption extra_and_wrong_steps(std::size_t extra, std::size_t wrong) {
  const Caption e = counted(extra, kSteps);
  const Caption w = counted(
      wrong, {"wrong step", "wrong steps", "chybný krok", "chybné kroky", "chybných kroků"});
  return {e.en + " after the end of the traversal, " + w.en,
          e.cs + " po konci procházení, " + w.cs};
}

Caption start_holds_root() {
  return {"The start: the stack holds the root.", "Začátek: na zásobníku je kořen."};
}

Caption start_wrong(const Caption& why) {
  return {"The start is not right. " + why.en, "Začátek není správně. " + why.cs};
}

// "the case is "far", you wrote "both". " and why: values quoted as the
// notation writes them ("2 A", "-" for none).
Caption field_differs(const Difference& d, const Caption& why) {
  const Caption want = notation_value(d.expected);
  const Caption got = notation_value(d.got);
  const bool many = d.field == "pushed" || d.field == "tested";
  return {"the " + field_en(d.field) + (many ? " are " : " is ") + want.en + ", you wrote " +
              got.en + ". " + why.en,
          field_cs(d.field) + (many ? " mají být " : " má být ") + want.cs + ", uvedeno " + got.cs +
              ". " + why.cs};
}

// Where and why without the answer: the field that is wrong, what the
// student wrote, and the rule of the lecture's algorithm it breaks.
Caption field_rule(const Difference& d) {
  const Caption got = notation_value(d.got);
  Caption rule;
  if (d.field == "node")
    rule = {"Step 1 of the algorithm takes the node on the top of the stack.",
            "Krok 1 algoritmu bere uzel z vrcholu zásobníku."};
  else if (d.field == "case")
    rule = {
        "Compare the point P where the ray crosses the cut with P_N and P_F: by 6.1 only "
        "the near child is pushed, by 6.2 only the far child, by 6.3 both, the far one first.",
        "Porovnejte bod P, kde paprsek protíná řez, s P_N a P_F: podle 6(1) se vkládá jen "
        "bližší potomek, podle 6(2) jen vzdálenější, podle 6(3) oba, vzdálenější první."};
  else if (d.field == "pushed")
    rule = {
        "The children are pushed as the node's case gives them, the far one first, so "
        "that the near one lies on top.",
        "Potomci se vkládají podle případu uzlu, vzdálenější první, aby bližší ležel "
        "navrchu."};
  else if (d.field == "tested")
    rule = {
        "Step 2 tests every body of the leaf (with mailboxing only those not tested "
        "before), and no other.",
        "Krok 2 testuje každé těleso listu (se zapamatováním testovaných těles jen dosud "
        "netestovaná) a žádné jiné."};
  else if (d.field == "stack")
    rule = {
        "The stack after a step is the stack before it without the node taken, with the "
        "children pushed on top; it is written bottom first.",
        "Zásobník po kroku je zásobník před ním bez vzatého uzlu, s vloženými potomky "
        "navrchu; píše se ode dna."};
  else
    rule = {
        "Only a BVH drops a node, and only when its box begins beyond the nearest hit "
        "found so far.",
        "Jen BVH zahazuje uzel, a to jen když jeho obálka začíná za dosud nejbližším "
        "průsečíkem."};
  return {"the " + field_en(d.field) + " is not right (you wrote " + got.en + "). " + rule.en,
          field_cs(d.field) + (d.field == "pushed" || d.field == "tested" ? " nejsou" : " není") +
              " správně (uvedeno " + got.cs + "). " + rule.cs};
}

Caption result_not_right(bool given, const std::string& got) {
  return {given ? "The result " + got + " is not right." : "The result is missing.",
          given ? "Výsledek " + got + " není správně." : "Chybí výsledek."};
}

Caption more_mistakes(std::size_t more) {
  const Caption c = counted(more, {"more wrong step", "more wrong steps", "další chybný krok",
                                   "další chybné kroky", "dalších chybných kroků"});
  return {"... and " + c.en + ".", "... a " + c.cs + "."};
}

Caption stacks_reversed(double cost) {
  return {
      "Your stacks are written top first; the notation writes a stack bottom first, top "
      "last (\"stack 2 A\": A on top). Your steps were graded read the other way round, for "
      "a fixed deduction of " +
          num(cost) + " " + (round2(cost) == 1 ? "point." : "points."),
      "Zásobníky máte zapsané od vrcholu; zápis je píše ode dna, vrchol poslední (\"stack 2 "
      "A\": navrchu je A). Kroky jsme hodnotili čtené obráceně, s pevnou srážkou " +
          num(cost, true) + " b."};
}

Caption stacks_reversed_output(double cost) {
  return {"stacks read the other way round: -" + num(cost),
          "zásobníky čtené obráceně: -" + num(cost, true)};
}

Caption not_finished() {
  return {"The traversal is not finished: the stack still holds nodes.",
          "Procházení není u konce: na zásobníku ještě jsou uzly."};
}

Caption your_step() {
  return {"Your step:", "Váš krok:"};
}

Caption continued_from_your_stack(const std::string& counts) {
  return {
      "After the first mistake your steps were checked against the traversal continued "
      "from your own stack: " +
          counts + " right.",
      "Po první chybě byly vaše kroky porovnány s procházením pokračujícím z vašeho "
      "zásobníku: " +
          counts + " správně."};
}

Caption resynced_count(const std::string& counts) {
  return {"After the first mistake your steps that match the reference's, in order, count: " +
              counts + ".",
          "Po první chybě se počítají vaše kroky, které odpovídají správným, v pořadí: " + counts +
              "."};
}

Caption not_graded_after_stop() {
  return {"The steps after the first mistake are not graded (rule \"stop\").",
          "Kroky po první chybě se nehodnotí (pravidlo \"stop\")."};
}

Caption extra_steps_cost(std::size_t extra, double penalty) {
  const Caption e = counted(extra, kSteps);
  return {e.en + " after the end of the traversal " + (extra == 1 ? "costs " : "cost ") +
              num(penalty) + (round2(penalty) == 1 ? " point." : " points."),
          e.cs + " po konci procházení " + "stojí " + num(penalty, true) + " b."};
}

Caption result_wrong(bool given, const std::string& want, const std::string& got) {
  return {
      given ? "The result is " + want + ", not " + got + "."
            : "The result is missing: it is " + want + ".",
      given ? "Výsledek je " + want + ", ne " + got + "." : "Chybí výsledek: je jím " + want + "."};
}

// ===========================================================================
// The lecture's traversal continued from the student's stack

/// Continues the lecture's traversal from any stack: what popping the top
/// should do. Works on the tree model, so any cell structure with a
/// from_model() slots in.
class Continuation {
 public:
  Continuation(const Trace& trace, const Part& part) : trace_(trace), part_(part) {}

  struct State {
    std::vector<int> stack;
    RayHit best;
    std::vector<bool> tested;
    bool ended = false;
  };

  Expected next(State& state) const {
    Expected e;
    const int node = state.stack.back();
    state.stack.pop_back();
    const TreeNode& n = trace_.tree.nodes[static_cast<std::size_t>(node)];
    e.node = node;
    e.label = n.label;
    e.action = n.is_leaf() ? StepAction::leaf : StepAction::inner;
    const bool bvh = trace_.structure == StructureKind::bvh;
    const auto interval = node_interval(trace_.tree, node, trace_.ray);
    e.interval = interval;
    if (state.best.hit()) e.best_t = state.best.t;
    if (bvh && state.best.hit() && interval && interval->t_enter > state.best.t) {
      // A box that begins beyond the nearest hit holds nothing nearer.
      e.action = StepAction::prune;
      e.caption = drop_beyond_hit(n.label, interval->t_enter, state.best.t);
      if (part_.params.mode == TraversalMode::exact && state.stack.empty()) state.ended = true;
    } else if (n.is_leaf()) {
      leaf(n, state, e);
    } else {
      const InnerStep step = inner_step(trace_, node);
      if (step.kd_case) e.kd_case = to_string(*step.kd_case);
      e.pushed = step.pushed;
      e.caption = step.caption;
      for (int c : e.pushed) state.stack.push_back(c);
    }
    e.stack = state.stack;
    e.ends = state.ended;
    return e;
  }

 private:
  void leaf(const TreeNode& n, State& state, Expected& e) const {
    const Scene& scene = trace_.scene;
    if (state.tested.size() != scene.objects.size())
      state.tested.assign(scene.objects.size(), false);
    const auto interval = node_interval(trace_.tree, n.id, trace_.ray);
    RayHit leaf_best;
    for (int o : n.objects) {
      const bool cached = part_.params.mailbox && state.tested[static_cast<std::size_t>(o)];
      if (!cached) e.tested.push_back(o);
      state.tested[static_cast<std::size_t>(o)] = true;
      if (auto t = intersect(trace_.ray, scene.objects[static_cast<std::size_t>(o)].shape)) {
        if (!leaf_best.hit() || *t < leaf_best.t) leaf_best = {o, *t, {}};
        if (!state.best.hit() || *t < state.best.t) state.best = {o, *t, {}};
      }
    }
    if (part_.params.mode == TraversalMode::lecture) {
      state.ended = leaf_best.hit();
    } else if (trace_.structure == StructureKind::bvh) {
      // Exact: the BVH goes on until its stack is empty (pruning on the way).
      state.ended = state.stack.empty();
    } else if (state.best.hit() && interval) {
      bool blocked = false;
      for (int s : state.stack)
        if (auto i = node_interval(trace_.tree, s, trace_.ray))
          blocked |= i->t_enter < state.best.t;
      state.ended = state.best.t <= interval->t_exit && !blocked;
    }
    const bool bvh_end =
        trace_.structure == StructureKind::bvh && part_.params.mode == TraversalMode::exact;
    e.caption = pop_leaf(e.label, state.ended, bvh_end);
  }

  const Trace& trace_;
  const Part& part_;
};

// Resolves the labels of a student's stack to node ids, preferring the
// nodes the right stack holds (labels of leaves repeat: "C" twice in KD1).
std::optional<std::vector<int>> resolve_stack(const TreeModel& tree,
                                              const std::vector<std::string>& stack,
                                              const std::vector<int>& hint) {
  std::vector<int> out;
  std::vector<bool> used(hint.size(), false);
  for (std::size_t i = 0; i < stack.size(); ++i) {
    int found = -1;
    if (i < hint.size() && !used[i] &&
        tree.nodes[static_cast<std::size_t>(hint[i])].label == stack[i]) {
      found = hint[i];
      used[i] = true;
    }
    for (std::size_t k = 0; found < 0 && k < hint.size(); ++k) {
      if (!used[k] && tree.nodes[static_cast<std::size_t>(hint[k])].label == stack[i]) {
        found = hint[k];
        used[k] = true;
      }
    }
    for (const TreeNode& n : tree.nodes) {
      if (found >= 0) break;
      if (n.label == stack[i]) found = n.id;
    }
    if (found < 0) return std::nullopt;
    out.push_back(found);
  }
  return out;
}

std::string result_label(const Scene& scene, const RayHit& hit) {
  return hit.hit() ? scene.objects[static_cast<std::size_t>(hit.object)].id : "none";
}

// ===========================================================================
// Judging the student's steps

/// Every student step judged: right or not, against which expected step, and
/// the difference of each wrong one.
struct Judgement {
  std::vector<bool> credited;
  std::vector<bool> judged;
  std::vector<std::optional<Difference>> differences;
  std::optional<std::size_t> first;  ///< index of the first wrong step
  std::optional<Difference> first_diff;
  std::size_t extra = 0;
  std::size_t correct_after = 0, judged_after = 0;
  /// Wrong steps (judged, not credited).
  std::size_t wrong() const {
    std::size_t w = 0;
    for (std::size_t k = 0; k < judged.size(); ++k) w += judged[k] && !credited[k] ? 1 : 0;
    return w;
  }
  std::size_t credited_count() const {
    return static_cast<std::size_t>(std::count(credited.begin(), credited.end(), true));
  }
};

Judgement judge(const Trace& trace, const Part& part, const std::vector<Expected>& ref,
                const std::vector<SubmittedStep>& steps) {
  Judgement j;
  const std::size_t n = ref.size();
  j.credited.assign(steps.size(), false);
  j.judged.assign(steps.size(), false);
  j.differences.assign(steps.size(), std::nullopt);
  const std::string rule = part.params.after_mistake;

  if (rule == "resync") {
    // The student's steps that fit the reference in order get credit.
    const std::size_t m = steps.size();
    j.credited = align_in_order(
        m, n, [&](std::size_t i, std::size_t k) { return !compare(ref[k], steps[i], trace); });
    for (std::size_t k = 0; k < m && k < n && !j.first; ++k)
      if (auto d = compare(ref[k], steps[k], trace)) {
        j.first = k;
        j.first_diff = d;
      }
    if (!j.first && m < n) j.first = m;
    j.extra = m > n ? m - n : 0;
    for (std::size_t k = 0; k < m && k < n; ++k) {
      j.judged[k] = true;
      if (!j.credited[k]) j.differences[k] = compare(ref[k], steps[k], trace);
    }
    if (j.first)
      for (std::size_t k = *j.first; k < m; ++k) {
        ++j.judged_after;
        j.correct_after += j.credited[k] ? 1 : 0;
      }
    return j;
  }
  Continuation cont(trace, part);
  Continuation::State state;
  bool continuing = false;
  bool lost = false;  // the student's stack could not be followed
  // The state before reference step k: what the right traversal had.
  auto state_before = [&](std::size_t k) {
    Continuation::State st;
    st.stack = k == 0 ? trace.steps.front().stack : ref[k - 1].stack;
    st.tested.assign(trace.scene.objects.size(), false);
    for (std::size_t r = 0; r < k && r < n; ++r)
      for (int o : ref[r].tested) st.tested[static_cast<std::size_t>(o)] = true;
    const int index = ref[k].trace_index;
    if (index > 0) st.best = trace.steps[static_cast<std::size_t>(index - 1)].best;
    return st;
  };
  for (std::size_t k = 0; k < steps.size(); ++k) {
    Expected e;
    Continuation::State saved;
    if (!continuing) {
      if (k >= n) {
        j.extra = steps.size() - k;
        break;
      }
      e = ref[k];
    } else {
      if (lost || state.ended || state.stack.empty()) {
        j.extra = steps.size() - k;
        break;
      }
      saved = state;
      e = cont.next(state);
    }
    const auto d = compare(e, steps[k], trace);
    j.credited[k] = !d;
    j.judged[k] = true;
    j.differences[k] = d;
    if (continuing) {
      ++j.judged_after;
      j.correct_after += d ? 0 : 1;
    }
    if (!d) continue;
    if (!j.first) {
      j.first = k;
      j.first_diff = d;
      if (rule == "stop") break;
      // From here on: the traversal continued from the student's state.
      state = state_before(k);
      saved = state;
      cont.next(state);
      continuing = true;
    }
    // A wrong node popped: its cell was not processed.
    if (steps[k].node != e.label) state = saved;
    if (!steps[k].stack) {
      lost = true;
      continue;
    }
    const auto ids = resolve_stack(trace.tree, *steps[k].stack, e.stack);
    if (!ids) {
      lost = true;
      continue;
    }
    state.stack = *ids;
  }
  if (!j.first && steps.size() < n) j.first = steps.size();
  return j;
}

/// The steps with every stack read the other way round (top first).
std::vector<SubmittedStep> reversed_stacks(std::vector<SubmittedStep> steps) {
  for (SubmittedStep& s : steps)
    if (s.stack) std::reverse(s.stack->begin(), s.stack->end());
  return steps;
}

/// A submission whose stacks are consistently written top first: read the
/// other way round, it goes further right, and no stack of it is right only
/// as written (which would mean both readings are mixed).
bool consistently_reversed(const Trace& trace, const std::vector<SubmittedStep>& steps,
                           const Judgement& as_written, const Judgement& reversed) {
  // Stacks of two or more show their order; one such stack written the other
  // way round is an ordinary mistake, two or more a way of reading.
  std::size_t long_stacks = 0;
  for (const SubmittedStep& s : steps) long_stacks += s.stack && s.stack->size() >= 2 ? 1 : 0;
  if (long_stacks < 2 || !as_written.first_diff || as_written.first_diff->field != "stack")
    return false;
  if (reversed.credited_count() <= as_written.credited_count()) return false;
  if (reversed.wrong() >= as_written.wrong()) return false;
  // A step that the reversed reading gets wrong only in its stack, where the
  // stack as written was the right one: the student mixed both readings.
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const auto& d = reversed.differences[k];
    if (!d || d->field != "stack" || !steps[k].stack || steps[k].stack->size() < 2) continue;
    if (names_json(*steps[k].stack) == d->expected) return false;
  }
  (void)trace;
  return true;
}

// What a figure of the student's step marks: what their step has that the
// right one has not (the node popped, stack entries, bodies tested) in the
// mistake's colour, and what the right one has that theirs lacks beside it.
// A step whose difference shows nowhere else (the case alone) marks its node.
// `extra`: bodies the student tested that the step cannot test (not in the
// leaf), which the drawn step leaves out.
render::MistakeMarks step_marks(const TraceStep& theirs, const TraceStep& right,
                                const std::vector<int>& extra = {}) {
  render::MistakeMarks marks;
  const auto has = [](const std::vector<int>& list, int id) {
    return std::find(list.begin(), list.end(), id) != list.end();
  };
  const auto add = [&](std::vector<int>& list, int id) {
    if (id >= 0 && !has(list, id)) list.push_back(id);
  };
  if (theirs.node != right.node) {
    add(marks.wrong_nodes, theirs.node);
    add(marks.right_nodes, right.node);
  }
  for (std::size_t i = 0; i < theirs.stack.size(); ++i) {
    if (i < right.stack.size() && theirs.stack[i] == right.stack[i]) continue;
    marks.wrong_stack.push_back(static_cast<int>(i));
    if (!has(right.stack, theirs.stack[i])) add(marks.wrong_nodes, theirs.stack[i]);
  }
  for (int id : right.stack)
    if (!has(theirs.stack, id)) add(marks.right_nodes, id);
  std::vector<int> theirs_tested, right_tested;
  for (const ObjectTest& t : theirs.tested) theirs_tested.push_back(t.object);
  for (const ObjectTest& t : right.tested) right_tested.push_back(t.object);
  for (int o : theirs_tested)
    if (!has(right_tested, o)) add(marks.wrong_objects, o);
  for (int o : right_tested)
    if (!has(theirs_tested, o)) add(marks.right_objects, o);
  for (int o : extra) add(marks.wrong_objects, o);
  if (!marks.marks_anything()) add(marks.wrong_nodes, theirs.node);
  return marks;
}

}  // namespace

// ===========================================================================
// Grading a part

PartGrade grade_traversal(const GradingExercise& gx, const Part& part, const Submission& sub,
                          const Trace* own_trace) {
  PartGrade g;
  const Trace trace = own_trace              ? *own_trace
                      : part.reference.trace ? *part.reference.trace
                                             : reference_trace(gx.exercise, part);
  std::vector<Expected> ref;
  for (const TraceStep& s : trace.steps)
    if (s.action == StepAction::inner || s.action == StepAction::leaf ||
        s.action == StepAction::prune) {
      ref.push_back(expected_from(s));
      if (s.index > 0 && trace.steps[static_cast<std::size_t>(s.index - 1)].best.hit())
        ref.back().best_t = trace.steps[static_cast<std::size_t>(s.index - 1)].best.t;
    }
  const Rubric& rubric = part.rubric;
  const std::size_t n = ref.size();
  const double per = n > 0 ? rubric.steps / static_cast<double>(n) : 0;
  const double extra_cost = rubric.extra_step >= 0 ? rubric.extra_step : per;

  std::vector<SubmittedStep> steps = sub.steps;
  std::optional<Difference> start_diff;
  std::string start_where;
  if (!steps.empty() && steps.front().start) {
    const std::vector<std::string> want = labels(trace.tree, trace.steps.front().stack);
    if (!steps.front().stack || *steps.front().stack != want)
      start_diff =
          Difference{"stack", names_json(want),
                     steps.front().stack ? names_json(*steps.front().stack) : json(nullptr),
                     trace.steps.front().caption};
    start_where = steps.front().where;
    steps.erase(steps.begin());
  }

  // Judge every student step: correct or not, and against what. A
  // submission whose stacks are all written top first is judged read the
  // other way round, for a fixed deduction.
  Judgement j = judge(trace, part, ref, steps);
  bool reversed = false;
  if (j.first_diff && j.first_diff->field == "stack") {
    std::vector<SubmittedStep> other = reversed_stacks(steps);
    Judgement r = judge(trace, part, ref, other);
    if (consistently_reversed(trace, steps, j, r)) {
      reversed = true;
      // A wrong stack is quoted as the student writes stacks: top first.
      const auto top_first = [](Difference& d) {
        if (d.field != "stack") return;
        for (json* v : {&d.expected, &d.got})
          if (v->is_array()) std::reverse(v->begin(), v->end());
      };
      for (auto& d : r.differences)
        if (d) top_first(*d);
      if (r.first_diff) top_first(*r.first_diff);
      steps = std::move(other);
      j = std::move(r);
    }
  }
  const std::vector<bool>& credited = j.credited;
  const std::vector<bool>& judged = j.judged;
  const std::optional<std::size_t>& first = j.first;
  const std::optional<Difference>& first_diff = j.first_diff;
  const std::size_t extra = j.extra;
  const std::size_t correct_after = j.correct_after, judged_after = j.judged_after;
  const std::string rule = part.params.after_mistake;

  // Every wrong step forfeits one step's credit, so that a mistake never
  // pays (continued steps can outnumber the reference's).
  std::size_t credited_count = 0, wrong = 0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (credited[k])
      ++credited_count;
    else if (judged[k])
      ++wrong;
  }
  credited_count = std::min(credited_count, wrong < n ? n - wrong : 0);
  const double penalty = extra_cost * static_cast<double>(extra);
  double steps_score = per * static_cast<double>(credited_count) - penalty;
  if (start_diff) steps_score -= extra_cost;
  // Stacks written top first: one fixed deduction, not a cascade of mistakes.
  const double reversed_cost =
      reversed ? std::min(rubric.reversed_stack >= 0 ? rubric.reversed_stack : per,
                          std::max(0.0, steps_score))
               : 0;
  steps_score = std::clamp(steps_score - reversed_cost, 0.0, rubric.steps);

  // Tests: one per reference step, then extra steps, then the result; exact
  // shares (balance_tests rounds them so that they add up).
  for (std::size_t k = 0; k < n; ++k) {
    TestResult t;
    t.name = part.id + ": step " + std::to_string(k + 2);  // step 1 is the start
    t.max_score = per;
    const bool ok = k < steps.size() && credited[k];
    t.score = ok ? per : 0;
    if (k >= steps.size())
      t.output = step_test_missing(ref[k].label);
    else if (ok)
      t.output = step_test_right(steps[k].node);
    else
      t.output = step_test_wrong(steps[k].node);
    g.tests.push_back(std::move(t));
  }
  if (reversed) {
    TestResult t;
    t.name = part.id + ": stacks written top first";
    t.score = -round2(reversed_cost);
    t.max_score = 0;
    t.output = stacks_reversed_output(reversed_cost);
    g.tests.push_back(std::move(t));
  }
  double listed = 0;
  for (const TestResult& t : g.tests) listed += t.score;
  if (std::fabs(listed - steps_score) > 1e-9) {
    // What the per-step lines do not show: extra steps, a wrong start, and
    // steps beyond the reference's count after a mistake.
    TestResult t;
    t.name = part.id + ": extra and wrong steps";
    t.score = steps_score - listed;
    t.max_score = 0;
    t.output = extra_and_wrong_steps(extra, wrong);
    g.tests.push_back(std::move(t));
  }
  const std::string want_result = result_label(trace.scene, trace.result);
  const std::string got_result =
      sub.has_result ? (sub.result ? *sub.result : std::string("none")) : std::string("");
  const bool result_ok = sub.has_result && sub.result_set.size() <= 1 && got_result == want_result;
  {
    TestResult t;
    t.name = part.id + ": result";
    t.max_score = round2(rubric.result);
    t.score = result_ok ? round2(rubric.result) : 0;
    t.output = result_output(result_ok, sub.has_result, want_result, got_result);
    g.tests.push_back(std::move(t));
  }
  g.score = steps_score + (result_ok ? rubric.result : 0);

  // Feedback, each line with what Reveal::where shows of it (the line
  // itself when it holds no answer).
  const auto say = [&](const Caption& line, std::optional<Caption> hint = std::nullopt) {
    g.feedback.push_back(FeedbackLine(line, hint ? *hint : line));
  };
  if (reversed) say(stacks_reversed(reversed_cost));
  // Steps beyond the end of the traversal are not right ones.
  const std::size_t right_before = first ? *first : std::min(steps.size(), n);
  if (start_diff) {
    g.first_mistake = Mistake{part.id,         0,
                              start_where,     start_diff->expected,
                              start_diff->got, cat(start_holds_root(), start_diff->why)};
  }
  // The start (step 1) is right whenever the steps after it are.
  if (right_before > 0) say(steps_right(right_before + kFirstWrittenTraversalStep - 1));
  if (first && !g.first_mistake) {
    const std::size_t k = *first;
    const std::size_t ref_index = std::min(k, n - 1);
    Mistake m;
    m.part = part.id;
    m.step = static_cast<int>(k + kFirstWrittenTraversalStep);
    if (k < steps.size() && first_diff) {
      m.where = steps[k].where;
      m.expected = step_json(ref[ref_index], trace);
      m.got = submitted_json(steps[k]);
      m.why = first_diff->why;
      g.first_mistake_hint =
          step_wrong(k + kFirstWrittenTraversalStep, m.where, field_rule(*first_diff));
      say(step_wrong(k + kFirstWrittenTraversalStep, m.where, field_differs(*first_diff, m.why)),
          g.first_mistake_hint);
    } else {
      m.expected = step_json(ref[ref_index], trace);
      m.got = nullptr;
      m.why = not_finished();
      g.first_mistake_hint = step_missing(k + kFirstWrittenTraversalStep, m.why);
      say(*g.first_mistake_hint);
    }
    g.first_mistake = m;
    Figure f;
    // Named as the frame's header numbers it: "Step N / total" is -step-NN.
    f.name = part.id + "-" +
             render::step_file_stem(ref[ref_index].trace_index + 1,
                                    static_cast<int>(trace.steps.size()));
    f.trace = trace;
    f.step = ref[ref_index].trace_index;
    // The student's step beside it, as far as it can be drawn: the same node
    // with the case, the children pushed, the bodies tested and the stack
    // they wrote (names the tree does not have are left out).
    if (k < steps.size() && steps[k].node == ref[ref_index].label) {
      Trace theirs = trace;
      TraceStep& st = theirs.steps[static_cast<std::size_t>(f.step)];
      const SubmittedStep& s = steps[k];
      if (s.stack)
        if (auto ids = resolve_stack(trace.tree, *s.stack, st.stack)) st.stack = *ids;
      if (s.kd_case && st.kd_case) {
        st.kd_case = *s.kd_case == "near"  ? KdCase::near
                     : *s.kd_case == "far" ? KdCase::far
                                           : KdCase::both;
      }
      if (st.action == StepAction::inner) {
        const std::vector<int>& children =
            trace.tree.nodes[static_cast<std::size_t>(st.node)].children;
        std::vector<int> pushed;
        for (int id : st.stack)
          if (std::find(children.begin(), children.end(), id) != children.end())
            pushed.push_back(id);
        st.pushed = pushed;
      }
      std::vector<int> untestable;  // bodies they tested that this leaf does not hold
      if (st.action == StepAction::leaf && s.tested) {
        std::vector<ObjectTest> tested;
        for (const std::string& id : *s.tested)
          if (const int o = trace.scene.find(id); o >= 0) {
            bool found = false;
            for (const ObjectTest& t : st.tested)
              if (t.object == o) {
                tested.push_back(t);
                found = true;
              }
            if (!found) untestable.push_back(o);
          }
        st.tested = tested;
      }
      st.caption = cat(your_step(), m.why);
      Figure given;
      given.name = f.name + "-given";
      given.mistake = step_marks(st, trace.steps[static_cast<std::size_t>(f.step)], untestable);
      given.trace = std::move(theirs);
      given.step = f.step;
      g.figures.push_back(std::move(f));
      g.figures.push_back(std::move(given));
    } else if (k < steps.size() && !steps[k].start) {
      // The student popped another node: draw that node as the current one,
      // with their stack, beside the right step.
      int popped = -1;
      for (const TreeNode& node : trace.tree.nodes)
        if (node.label == steps[k].node) popped = node.id;
      if (popped >= 0) {
        Trace theirs = trace;
        TraceStep& st = theirs.steps[static_cast<std::size_t>(f.step)];
        const TreeNode& node = trace.tree.nodes[static_cast<std::size_t>(popped)];
        st.node = popped;
        st.label = node.label;
        st.action = node.is_leaf() ? StepAction::leaf : StepAction::inner;
        st.kd_case.reset();
        st.kd_reason.reset();
        st.t_split.reset();
        st.near_child = st.far_child = -1;
        st.pushed.clear();
        st.crossed.clear();
        st.box_tests.clear();
        st.tested.clear();
        st.grid.reset();
        // Not the reference's outcome: what was known before this step.
        st.has_accepted = false;
        st.accepted = -1;
        st.best_outside_cell = false;
        st.stack_blocks = false;
        st.best = f.step > 0 ? trace.steps[static_cast<std::size_t>(f.step - 1)].best : RayHit{};
        st.interval = node_interval(trace.tree, popped, trace.ray);
        if (steps[k].stack) {
          if (auto ids = resolve_stack(trace.tree, *steps[k].stack, st.stack)) st.stack = *ids;
        }
        st.caption = cat(your_step(), m.why);
        Figure given;
        given.name = f.name + "-given";
        given.mistake = step_marks(st, trace.steps[static_cast<std::size_t>(f.step)]);
        given.trace = std::move(theirs);
        given.step = f.step;
        g.figures.push_back(std::move(f));
        g.figures.push_back(std::move(given));
      } else {
        g.figures.push_back(std::move(f));
      }
    } else {
      g.figures.push_back(std::move(f));
    }
  } else if (g.first_mistake) {
    Figure f;
    f.name = part.id + "-" + render::step_file_stem(1, static_cast<int>(trace.steps.size()));
    f.trace = trace;
    f.step = 0;
    g.figures.push_back(std::move(f));
    g.first_mistake_hint = start_wrong(start_holds_root());
    say(start_wrong(g.first_mistake->why), g.first_mistake_hint);
  }
  // Every later wrong step its own line (up to kMaxLaterMistakes).
  if (first && rule != "stop") {
    std::size_t listed_later = 0, more = 0;
    for (std::size_t k = *first + 1; k < steps.size(); ++k) {
      if (!judged[k] || credited[k] || !j.differences[k]) continue;
      if (listed_later == kMaxLaterMistakes) {
        ++more;
        continue;
      }
      ++listed_later;
      const Difference& d = *j.differences[k];
      say(step_wrong(k + kFirstWrittenTraversalStep, steps[k].where, field_differs(d, d.why)),
          step_wrong(k + kFirstWrittenTraversalStep, steps[k].where, field_rule(d)));
    }
    if (more > 0) say(more_mistakes(more));
  }
  if (first && judged_after > 0) {
    const std::string counts = std::to_string(correct_after) + "/" + std::to_string(judged_after);
    if (rule == "continue")
      say(continued_from_your_stack(counts));
    else if (rule == "resync")
      say(resynced_count(counts));
  }
  if (first && rule == "stop" && steps.size() > *first + 1) say(not_graded_after_stop());
  if (extra > 0) say(extra_steps_cost(extra, penalty));
  if (result_ok)
    say(result_right(want_result));
  else
    say(cat(result_wrong(sub.has_result, want_result, got_result), trace.steps.back().caption),
        result_not_right(sub.has_result, got_result));
  return g;
}

}  // namespace scenetree::grade::detail
