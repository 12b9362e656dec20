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

std::string field_cs(const std::string& field) {
  if (field == "node") return "uzel";
  if (field == "case") return "případ";
  if (field == "pushed") return "vloženo";
  if (field == "tested") return "testováno";
  if (field == "stack") return "zásobník";
  if (field == "pruned") return "zahozeno";
  return field;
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
  return {std::to_string(extra) + " step(s) after the end of the traversal, " +
              std::to_string(wrong) + " wrong step(s)",
          std::to_string(extra) + " krok(ů) po konci procházení, " + std::to_string(wrong) +
              " chybných kroků"};
}

Caption start_holds_root() {
  return {"The start: the stack holds the root.", "Začátek: na zásobníku je kořen."};
}

Caption start_wrong(const Caption& why) {
  return {"The start is not right. " + why.en, "Začátek není správně. " + why.cs};
}

// "the case is "far", you wrote "both". " and why.
Caption field_differs(const Difference& d, const Caption& why) {
  return {
      "the " + d.field + " is " + d.expected.dump() + ", you wrote " + d.got.dump() + ". " + why.en,
      field_cs(d.field) + " má být " + d.expected.dump() + ", uvedeno " + d.got.dump() + ". " +
          why.cs};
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
  return {
      std::to_string(extra) + " step(s) after the end of the traversal cost " + num(penalty) +
          " point(s).",
      std::to_string(extra) + " krok(ů) po konci procházení stojí " + num(penalty, true) + " b."};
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

}  // namespace

// ===========================================================================
// Grading a part

PartGrade grade_traversal(const GradingExercise& gx, const Part& part, const Submission& sub) {
  PartGrade g;
  const Trace trace =
      part.reference.trace ? *part.reference.trace : reference_trace(gx.exercise, part);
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

  // Judge every student step: correct or not, and against what.
  std::vector<bool> credited(steps.size(), false);
  std::vector<bool> judged(steps.size(), false);
  std::optional<std::size_t> first;  // index of the first wrong step
  std::optional<Difference> first_diff;
  std::size_t extra = 0;
  std::size_t correct_after = 0, judged_after = 0;
  const std::string rule = part.params.after_mistake;

  if (rule == "resync") {
    // The student's steps that fit the reference in order get credit.
    const std::size_t m = steps.size();
    credited = align_in_order(
        m, n, [&](std::size_t i, std::size_t j) { return !compare(ref[j], steps[i], trace); });
    for (std::size_t k = 0; k < m && k < n && !first; ++k)
      if (auto d = compare(ref[k], steps[k], trace)) {
        first = k;
        first_diff = d;
      }
    if (!first && m < n) first = m;
    extra = m > n ? m - n : 0;
    if (first)
      for (std::size_t k = *first; k < m; ++k) {
        ++judged_after;
        correct_after += credited[k] ? 1 : 0;
      }
  } else {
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
          extra = steps.size() - k;
          break;
        }
        e = ref[k];
      } else {
        if (lost || state.ended || state.stack.empty()) {
          extra = steps.size() - k;
          break;
        }
        saved = state;
        e = cont.next(state);
      }
      const auto d = compare(e, steps[k], trace);
      credited[k] = !d;
      judged[k] = true;
      if (continuing) {
        ++judged_after;
        correct_after += d ? 0 : 1;
      }
      if (!d) continue;
      if (!first) {
        first = k;
        first_diff = d;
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
    if (!first && steps.size() < n) first = steps.size();
  }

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
  steps_score = std::clamp(steps_score, 0.0, rubric.steps);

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

  // Feedback.
  const std::size_t right_before = first ? *first : steps.size();
  if (start_diff) {
    g.first_mistake = Mistake{part.id,         0,
                              start_where,     start_diff->expected,
                              start_diff->got, cat(start_holds_root(), start_diff->why)};
  }
  // The start (step 1) is right whenever the steps after it are.
  if (right_before > 0)
    g.feedback.push_back(steps_right(right_before + kFirstWrittenTraversalStep - 1));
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
      g.feedback.push_back(
          step_wrong(k + kFirstWrittenTraversalStep, m.where, field_differs(*first_diff, m.why)));
    } else {
      m.expected = step_json(ref[ref_index], trace);
      m.got = nullptr;
      m.why = not_finished();
      g.feedback.push_back(step_missing(k + kFirstWrittenTraversalStep, m.why));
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
      if (st.action == StepAction::leaf && s.tested) {
        std::vector<ObjectTest> tested;
        for (const std::string& id : *s.tested)
          if (const int o = trace.scene.find(id); o >= 0)
            for (const ObjectTest& t : st.tested)
              if (t.object == o) tested.push_back(t);
        st.tested = tested;
      }
      st.caption = cat(your_step(), m.why);
      Figure given;
      given.name = f.name + "-given";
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
    g.feedback.push_back(start_wrong(g.first_mistake->why));
  }
  if (first && judged_after > 0) {
    const std::string counts = std::to_string(correct_after) + "/" + std::to_string(judged_after);
    if (rule == "continue")
      g.feedback.push_back(continued_from_your_stack(counts));
    else if (rule == "resync")
      g.feedback.push_back(resynced_count(counts));
  }
  if (first && rule == "stop" && steps.size() > *first + 1)
    g.feedback.push_back(not_graded_after_stop());
  if (extra > 0) g.feedback.push_back(extra_steps_cost(extra, penalty));
  if (result_ok)
    g.feedback.push_back(result_right(want_result));
  else
    g.feedback.push_back(
        cat(result_wrong(sub.has_result, want_result, got_result), trace.steps.back().caption));
  return g;
}

}  // namespace scenetree::grade::detail
