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

Caption plural_noun(std::size_t n, const Plural& f) {
  return {n == 1 ? f.en_one : f.en_many, n == 1               ? f.cs_one
                                         : (n >= 2 && n <= 4) ? f.cs_few
                                                              : f.cs_many};
}

Caption counted(std::size_t n, const Plural& f) {
  const Caption noun = plural_noun(n, f);
  return {std::to_string(n) + " " + noun.en, std::to_string(n) + " " + noun.cs};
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
  // The lecture's word beside the usual one.
  if (czech && *structure == StructureKind::quadtree) return "kvadrantový (kvadratický) strom";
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

namespace {
// A sentence begins with a capital ("Kvadrantový strom ..."; "kD-strom" stays).
std::string sentence_start(std::string s) {
  if (!s.empty() && s.rfind("kD", 0) != 0 && s[0] >= 'a' && s[0] <= 'z')
    s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}
}  // namespace

Caption tree_mistake(const std::string& part_id, const std::string& where, const Caption& why) {
  return {"The " + part_name(part_id, false) + " (" + where + "): " + why.en,
          sentence_start(part_name(part_id, true)) + " (" + where_cs(where) + "): " + why.cs};
}

Caption tree_right(const std::string& part_id) {
  return {"The " + part_name(part_id, false) + " is right.",
          sentence_start(part_name(part_id, true)) + " je správně."};
}

Caption rules_broken() {
  return {"the rules are broken", "pravidla nejsou dodržena"};
}

Caption build_rule_cuts() {
  return {
      "this node breaks the cut rule: a cut lies strictly inside its cell, and the axes "
      "alternate, x at the root.",
      "tento uzel porušuje pravidlo řezů: řez leží uvnitř své buňky a osy se střídají, v "
      "kořeni x."};
}

Caption build_rule_stop() {
  return {
      "this node breaks the stop rule: a node at the greatest depth, or whose cell holds "
      "few bodies, is a leaf; any other cell is split.",
      "tento uzel porušuje pravidlo ukončení: uzel v největší hloubce nebo s buňkou s málo "
      "tělesy je list; jinak se buňka dělí."};
}

Caption build_rule_references() {
  return {
      "this leaf breaks the overlap rule: a leaf lists every body that at least partly "
      "reaches into its cell, and no other.",
      "tento list porušuje pravidlo překrytí: list uvádí každé těleso, které do jeho buňky "
      "aspoň částečně zasahuje, a žádné jiné."};
}

Caption build_rule_match() {
  return {"the tree differs from the one the rules of the exercise build, from this node on.",
          "strom se od tohoto uzlu liší od toho, který postaví pravidla úlohy."};
}

Caption build_rule_bvh() {
  return {
      "this node breaks a rule of the BVH: every body in exactly one leaf, groups of two "
      "or more, each box the tight box of its members.",
      "tento uzel porušuje pravidlo BVH: každé těleso právě v jednom listu, skupiny aspoň "
      "o dvou členech, každá obálka těsná kolem svých členů."};
}

Caption score_only() {
  return {"Only the score is shown for this exercise.", "U této úlohy se ukazuje jen počet bodů."};
}

Caption answer_withheld() {
  return {"Some of this is not right; the right answer is shown after the deadline.",
          "Něco z toho není správně; správná odpověď se ukáže po termínu."};
}

Caption test_right() {
  return {"right", "správně"};
}

Caption test_wrong() {
  return {"not right", "chybně"};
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

Caption not_read(const Caption& message) {
  return {"The submission could not be read: " + message.en,
          "Odevzdání nelze přečíst: " + message.cs};
}

Caption not_read_output(const Caption& message) {
  return {"could not be read: " + message.en, "nelze přečíst: " + message.cs};
}

}  // namespace

// What the notation's reader says, in Czech: the sentence's beginning
// translated, quoted names and numbers kept; a message it does not know
// stays English.
std::string parse_message_cs(const std::string& what) {
  // The longest beginnings first where one begins another.
  static const std::pair<const char*, const char*> kBeginnings[] = {
      {"expected one node label before \":\" (like \"1:\" or \"A:\")",
       "před \":\" má být jedno označení uzlu (jako \"1:\" nebo \"A:\")"},
      {"only the first step can be the start", "počáteční může být jen první krok"},
      {"expected \";\" after the case", "za případem má být \";\""},
      {"expected \";\" after \"prune\"", "za \"prune\" má být \";\""},
      {"expected a case (near, far, both, or 6.1, 6.2, 6.3), \"push\", \"stack\", \"test\" or "
       "\"prune\", got ",
       "má být případ (near, far, both nebo 6.1, 6.2, 6.3), \"push\", \"stack\", \"test\" nebo "
       "\"prune\", uvedeno "},
      {"the start step has only a \"stack\"", "počáteční krok má jen \"stack\""},
      {"expected a node after the position tag", "za označením polohy má být uzel"},
      {"a second root: indent this node under the node it belongs to",
       "druhý kořen: odsaďte tento uzel pod uzel, ke kterému patří"},
      {"the root has no position tag", "kořen nemá označení polohy"},
      {"a quadtree splits at the centre: write \"split\", not a cut",
       "kvadrantový strom dělí ve středu: pište \"split\", ne řez"},
      {"a kD-tree node cuts across an axis: write x=NUMBER or y=NUMBER",
       "uzel kD-stromu řeže podle osy: pište x=ČÍSLO nebo y=ČÍSLO"},
      {"expected a cut x=NUMBER or y=NUMBER, got ", "má být řez x=ČÍSLO nebo y=ČÍSLO, uvedeno "},
      {"expected a number after ", "má být číslo za "},
      {"expected the group's box as ", "má být obálka skupiny jako "},
      {"the tree has no nodes: write them on indented lines",
       "strom nemá uzly: pište je na odsazené řádky"},
      {"this group has no members: indent its children below it",
       "tato skupina nemá členy: odsaďte její potomky pod ni"},
      {"not UTF-8 text", "není to text v UTF-8"},
      {"a control character in a name", "řídicí znak ve jménu"},
      {"a control character", "řídicí znak"},
      {"expected only the structure after \"tree\"", "za \"tree\" má být jen struktura"},
      {"a second result", "druhý výsledek"},
      {"expected one word after ", "má být jedno slovo za "},
      {"expected a step \"LABEL: ...\", or exercise, student, result or tree; got ",
       "má být krok \"OZNAČENÍ: ...\" nebo exercise, student, result či tree; uvedeno "},
      {"no steps, result, tree or volumes: the notation is described in docs/notation.md",
       "žádné kroky, výsledek, strom ani obálky: zápis popisuje docs/cs/notation.md"},
      {"the submission is larger than 1 MiB", "odevzdání je větší než 1 MiB"},
      {"must not be empty", "nesmí být prázdné"},
      {"a fifth child", "pátý potomek"},
      {"a third child", "třetí potomek"},
      {"this node has ", "tento uzel má "},
      {"body ", "těleso "},
      {"duplicate body ", "těleso uvedené dvakrát: "},
      {"more than ", "víc než "},
      {"deeper than ", "hlubší než "},
      {"expected ", "má být "},
  };
  const char* best_en = nullptr;
  const char* best_cs = nullptr;
  std::size_t best = 0;
  for (const auto& [en, cs] : kBeginnings) {
    const std::size_t n = std::char_traits<char>::length(en);
    if (n > best && what.compare(0, n, en) == 0) {
      best = n;
      best_en = en;
      best_cs = cs;
    }
  }
  if (!best_en) return what;
  std::string rest = what.substr(best);
  // The words inside the rest that every message shares.
  static const std::pair<const char*, const char*> kWords[] = {
      {", got ", ", uvedeno "},
      {" listed twice in one leaf", " uvedeno v listu dvakrát"},
      {" given twice in one step", " uvedeno v kroku dvakrát"},
      {" steps", " kroků"},
      {" nodes", " uzlů"},
      {" levels", " úrovní"},
      {" trees", " stromů"},
      {" or ", " nebo "},
      {" here (children come in the order ", " na tomto místě (potomci jdou v pořadí "},
      {" child(ren); ", " potomků; "},
      {"a quadtree split has 4 (SW, SE, NW, NE)",
       "dělení kvadrantového stromu má 4 (SW, SE, NW, NE)"},
      {"a kD-tree cut has 2 (low, high)", "řez kD-stromu má 2 (low, high)"},
      {" (like x=5 or y=2.5, at most 1e15)", " (jako x=5 nebo y=2.5, nejvýše 1e15)"},
      {"four numbers ", "čtyři čísla "},
      {" with min <= max", " s min <= max"},
  };
  for (const auto& [en, cs] : kWords) {
    const std::string e = en;
    for (std::size_t at = rest.find(e); at != std::string::npos; at = rest.find(e, at)) {
      rest.replace(at, e.size(), cs);
      at += std::char_traits<char>::length(cs);
    }
  }
  return best_cs + rest;
}

Caption input_error_caption(const InputError& e) {
  const std::string file = e.file().empty() ? "" : e.file() + ": ";
  const std::string where = e.where().empty() ? "" : e.where() + ": ";
  const std::string where_cz = e.where().empty() ? "" : where_cs(e.where()) + ": ";
  return {file + where + e.what(), file + where_cz + parse_message_cs(e.what())};
}

namespace {}  // namespace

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
  g.feedback.back().hint = g.feedback.back().caption();
  g.first_mistake =
      Mistake{part.id, 0, "", tree_to_json_light(ref, scene), nullptr, no_tree_of_structure()};
  g.figures.push_back(std::move(expected));
}

void add_build_mistake(PartGrade& g, const Part& part, const std::string& where,
                       const Violation& worst, const Caption& rule, Figure expected,
                       TreeModel given_tree, const Scene& scene, render::MistakeMarks marks) {
  g.first_mistake = Mistake{part.id, worst.node, where, worst.expected, worst.got, worst.why};
  g.first_mistake_hint = tree_mistake(part.id, where, rule);
  g.feedback.push_back(
      FeedbackLine(tree_mistake(part.id, where, worst.why), *g.first_mistake_hint));
  Figure given;
  given.name = part.id + "-given";
  given.tree = std::move(given_tree);
  given.scene = scene;
  given.mistake = std::move(marks);
  g.figures.push_back(std::move(expected));
  g.figures.push_back(std::move(given));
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
  const io::ObjectReader r(at, {"steps", "result", "extra_step", "reversed_stack", "cuts", "stop",
                                "references", "match", "own_tree"});
  auto take = [&](const char* key, double& out) {
    if (auto v = r.optional(key)) {
      out = v->number_at_least(0);
      if (out > 1e6) v->fail("at most 1e6 points");
    }
  };
  take("steps", rubric.steps);
  take("result", rubric.result);
  take("extra_step", rubric.extra_step);
  take("reversed_stack", rubric.reversed_stack);
  take("cuts", rubric.cuts);
  take("stop", rubric.stop);
  take("references", rubric.references);
  take("match", rubric.match);
  take("own_tree", rubric.own_tree);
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
    if (r.own_tree < 0) r.own_tree = 0.2 * part.points;
    r.own_tree = std::min(r.own_tree, part.points);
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

namespace {
Reveal reveal_of(const io::Exercise& exercise) {
  if (exercise.reveal.empty()) return Reveal::where;
  if (auto r = parse_reveal(exercise.reveal)) return *r;
  throw InputError(
      exercise.file, "/reveal",
      "expected \"answer\", \"where\" or \"score\", got " + io::quote(exercise.reveal));
}
GradingExercise prepare_kind(const io::Exercise& exercise);
}  // namespace

GradingExercise prepare(const io::Exercise& exercise) {
  GradingExercise gx = prepare_kind(exercise);
  gx.reveal = reveal_of(exercise);
  return gx;
}

namespace {
GradingExercise prepare_kind(const io::Exercise& exercise) {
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
}  // namespace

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

namespace {

GradeResult grade_unbalanced(const GradingExercise& gx, const Submission& sub) {
  if (io::is_scenegraph_kind(gx.exercise.kind)) return grade_scenegraph(gx, sub);
  if (io::is_volume_kind(gx.exercise.kind)) return grade_volumes(gx, sub);
  GradeResult result;
  result.exercise = gx.exercise.id;
  result.student = sub.student;
  result.submission_file = sub.file;
  result.max_score = detail::round2(gx.max_score());
  if (!sub.exercise.empty() && sub.exercise != gx.exercise.id) {
    result.feedback.push_back(detail::names_other_exercise(sub.exercise, gx.exercise.id));
    result.feedback.back().hint = result.feedback.back().caption();
  }
  double score = 0;
  std::vector<bool> tree_used(sub.trees.size(), false);
  for (const Part& part : gx.parts) {
    detail::PartGrade g;
    if (is_traversal(part.kind)) {
      // A kD-tree or quadtree of the student's own, written with the steps.
      const std::optional<StructureKind> structure = detail::structure_of_kind(part.kind);
      const SubmittedTree* own = nullptr;
      if (structure == StructureKind::kdtree || structure == StructureKind::quadtree)
        for (std::size_t i = 0; i < sub.trees.size() && !own; ++i)
          if (!tree_used[i] && sub.trees[i].structure == structure) {
            own = &sub.trees[i];
            tree_used[i] = true;
          }
      g = own ? detail::grade_traversal_on_own_tree(gx, part, sub, *own)
              : detail::grade_traversal(gx, part, sub);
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
    for (FeedbackLine& line : g.feedback) result.feedback.push_back(std::move(line));
    for (Figure& f : g.figures) result.figures.push_back(std::move(f));
    if (!result.first_mistake && g.first_mistake) {
      result.first_mistake = std::move(g.first_mistake);
      result.first_mistake_hint = std::move(g.first_mistake_hint);
    }
  }
  for (std::size_t i = 0; i < sub.trees.size(); ++i)
    if (!tree_used[i])
      result.feedback.push_back(
          detail::tree_not_asked_for(sub.trees[i].structure.value_or(StructureKind::kdtree)));
  result.score = detail::round2(std::clamp(score, 0.0, gx.max_score()));
  return result;
}

using Cents = long long;

Cents to_cents(double v) {
  return std::llround(v * 100);
}

// Adds `units` cents (negative: takes them) to v, one per index, in the order
// of `order`, where allowed(i, next value) says so; returns what is left.
template <class Allowed>
Cents distribute(std::vector<Cents>& v, const std::vector<std::size_t>& order, Cents units,
                 Allowed allowed) {
  const Cents step = units > 0 ? 1 : -1;
  bool moved = true;
  while (units != 0 && moved) {
    moved = false;
    for (const std::size_t i : order) {
      if (units == 0) break;
      if (!allowed(i, v[i] + step)) continue;
      v[i] += step;
      units -= step;
      moved = true;
    }
  }
  return units;
}

// The indices by the fraction cut off, largest first (ties: in order).
std::vector<std::size_t> by_remainder(const std::vector<double>& rem, bool largest_first) {
  std::vector<std::size_t> order(rem.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return largest_first ? rem[a] > rem[b] + 1e-9 : rem[a] + 1e-9 < rem[b];
  });
  return order;
}

}  // namespace

void balance_tests(GradeResult& r) {
  std::vector<TestResult>& tests = r.tests;
  const std::size_t n = tests.size();
  if (n == 0) return;
  enum class State { passed, zero, partial };
  std::vector<State> state(n);
  std::vector<Cents> max(n), lost(n, 0);
  std::vector<double> exact_max(n), max_rem(n);
  for (std::size_t i = 0; i < n; ++i) {
    const TestResult& t = tests[i];
    exact_max[i] = std::max(0.0, t.max_score) * 100;
    max[i] = static_cast<Cents>(std::floor(exact_max[i] + 1e-6));
    max_rem[i] = exact_max[i] - static_cast<double>(max[i]);
    if (std::fabs(t.score) < 1e-9)
      state[i] = State::zero;
    else if (t.max_score > 0 && t.score >= t.max_score - 1e-9)
      state[i] = State::passed;
    else
      state[i] = State::partial;
  }
  // The maxima: largest remainder to the maximum.
  const Cents max_total = to_cents(r.max_score);
  Cents sum = 0;
  for (const Cents m : max) sum += m;
  const Cents max_left = distribute(max, by_remainder(max_rem, max_total > sum), max_total - sum,
                                    [](std::size_t, Cents next) { return next >= 0; });
  if (max_left != 0) r.max_score = static_cast<double>(max_total - max_left) / 100;

  // The scores: what a test lost (max - score), a passed test none, a test
  // with no points all of its maximum; the partial ones by largest remainder.
  const auto score_sum = [&] {
    Cents s = 0;
    for (std::size_t i = 0; i < n; ++i)
      s += state[i] == State::passed ? max[i] : state[i] == State::zero ? 0 : max[i] - lost[i];
    return s;
  };
  std::vector<double> lost_rem(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (state[i] == State::partial) {
      const double x = (tests[i].max_score - tests[i].score) * 100;
      lost[i] = static_cast<Cents>(std::floor(x + 1e-6));
      lost_rem[i] = x - static_cast<double>(lost[i]);
    }
  const Cents target = to_cents(r.score);
  Cents left = score_sum() - target;  // > 0: the partial tests must lose more
  std::vector<std::size_t> partial_order = by_remainder(lost_rem, left > 0);
  std::erase_if(partial_order, [&](std::size_t i) { return state[i] != State::partial; });
  left = distribute(lost, partial_order, left, [&](std::size_t i, Cents next) {
    return next >= 0 && (tests[i].score < 0 || next <= max[i]);
  });
  // Still off (no partial test to take it): move a rounded cent of a maximum
  // between a passed test and a test with no points, which shifts the sum by
  // one and keeps every maximum within a cent of its exact value.
  for (std::size_t i = 0; i < n && left != 0; ++i) {
    const State from = left > 0 ? State::passed : State::zero;
    const State to = left > 0 ? State::zero : State::passed;
    if (state[i] != from || static_cast<double>(max[i]) <= exact_max[i]) continue;
    for (std::size_t j = 0; j < n; ++j)
      if (state[j] == to && static_cast<double>(max[j]) < exact_max[j]) {
        --max[i];
        ++max[j];
        left += left > 0 ? -1 : 1;
        break;
      }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Cents c = state[i] == State::passed ? max[i]
                    : state[i] == State::zero ? 0
                                              : max[i] - lost[i];
    tests[i].max_score = static_cast<double>(max[i]) / 100;
    tests[i].score = static_cast<double>(c) / 100;
  }
  // Nothing left to move: the total follows its tests (at most a cent per
  // test away from the exact score).
  if (left != 0) r.score = static_cast<double>(score_sum()) / 100;
}

GradeResult grade_submission(const GradingExercise& gx, const Submission& sub) {
  GradeResult result = grade_unbalanced(gx, sub);
  balance_tests(result);
  return result;
}

std::optional<Reveal> parse_reveal(std::string_view text) {
  if (text == "answer") return Reveal::answer;
  if (text == "where") return Reveal::where;
  if (text == "score") return Reveal::score;
  return std::nullopt;
}

std::string to_string(Reveal reveal) {
  return reveal == Reveal::answer ? "answer" : reveal == Reveal::where ? "where" : "score";
}

GradeResult revealed(const GradeResult& full, Reveal reveal) {
  GradeResult r = full;
  r.reveal = reveal;
  if (reveal == Reveal::answer) return r;
  if (reveal == Reveal::score) {
    r.feedback = {FeedbackLine::open(detail::score_only())};
    for (TestResult& t : r.tests) t.output = {};
    r.first_mistake.reset();
    r.figures.clear();
    return r;
  }
  // Where and why: each line's hint, a general line for a line without one
  // (said once), no expected values, only the student's own figures.
  // The lines kept are open ones: revealing them again keeps them.
  std::vector<FeedbackLine> lines;
  bool general = false;
  for (const FeedbackLine& line : full.feedback) {
    if (line.hint) {
      if (!line.hint->en.empty()) lines.push_back(FeedbackLine::open(*line.hint));
    } else if (!general) {
      general = true;
      lines.push_back(FeedbackLine::open(detail::answer_withheld()));
    }
  }
  r.feedback = std::move(lines);
  // A test's output may name the answer ("expected C, got D").
  for (TestResult& t : r.tests)
    t.output = t.score >= t.max_score ? detail::test_right() : detail::test_wrong();
  if (r.first_mistake) {
    Mistake& m = *r.first_mistake;
    m.expected = nullptr;
    m.why = r.first_mistake_hint ? *r.first_mistake_hint : detail::answer_withheld();
  }
  // The student's own figures, with their mistakes marked but not the right
  // answers beside them.
  std::vector<Figure> figures;
  for (Figure& f : r.figures)
    if (f.name.ends_with("-given")) {
      f.mistake.right_nodes.clear();
      f.mistake.right_objects.clear();
      f.mistake.right_boxes.clear();
      figures.push_back(std::move(f));
    }
  r.figures = std::move(figures);
  return r;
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
    const Caption message = detail::input_error_caption(e);
    r.feedback.push_back(detail::not_read(message));
    r.feedback.back().hint = r.feedback.back().caption();  // where it broke: shown at every level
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
  // Czech writes decimal commas ("33,66 / 40 b.").
  std::string out = r.exercise + " " + r.student + ": " + captions::full_number(r.score, cs) +
                    " / " + captions::full_number(r.max_score, cs) + (cs ? " b.\n" : " points\n");
  for (const Caption& c : r.feedback) out += "- " + (cs ? c.cs : c.en) + "\n";
  return out;
}

}  // namespace scenetree::grade
