// Internal to the grade layer: what the graders of the kinds of answer share.
// grade.cpp prepares the exercise and hands each part to its grader
// (traversal.cpp, subdivision_build.cpp, bvh_build.cpp, point_query.cpp);
// steps.cpp compares and aligns the steps of traversals and point queries.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <scenetree/core/error.hpp>
#include <scenetree/core/point_query.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/submission.hpp>
#include <scenetree/trace/trace.hpp>

namespace scenetree::grade::detail {

using json = nlohmann::ordered_json;

// ===========================================================================
// Shared by every kind (grade.cpp)

/// Scores and points: two decimals.
double round2(double v);
/// A number of the feedback, rounded to two decimals; a decimal comma in Czech.
std::string num(double v, bool cs = false);
/// Two captions one after the other, a space between them in each language.
Caption cat(const Caption& a, const Caption& b);
std::string join(const std::vector<std::string>& v, const char* sep = " ");
/// The forms of a noun by count: English one / many, Czech 1 / 2-4 / 0 and 5+
/// ("1 těleso", "2 tělesa", "5 těles").
struct Plural {
  std::string en_one, en_many;
  std::string cs_one, cs_few, cs_many;
};
/// The count and its noun in both languages: "1 step", "3 steps"; "1 krok", "3 kroky", "5 kroků".
Caption counted(std::size_t n, const Plural& forms);
/// Only the noun of `counted` (without the number).
Caption plural_noun(std::size_t n, const Plural& forms);
/// "[A B C]".
std::string listing(const std::vector<std::string>& v);
/// "line 4, column 1" in Czech; JSON pointers stay as they are.
std::string where_cs(std::string where);
/// A message of the submission's reader in Czech (unknown ones stay English).
std::string parse_message_cs(const std::string& what);
/// An InputError as a line in both languages ("řádek 3, sloupec 1: ...").
Caption input_error_caption(const InputError& e);
/// A build part's structure in words ("kD-tree", "BVH").
std::string part_name(const std::string& id, bool czech);
json names_json(const std::vector<std::string>& v);
/// The ids of the scene's objects with these indices.
std::vector<std::string> object_ids(const Scene& scene, const std::vector<int>& objects);

/// What a grader gives for one part; grade_submission() sums the parts.
struct PartGrade {
  double score = 0;
  std::vector<TestResult> tests;
  std::optional<Mistake> first_mistake;
  std::optional<Caption> first_mistake_hint;  ///< its `why` without the answer
  std::vector<FeedbackLine> feedback;         ///< each with its hint (FeedbackLine)
  std::vector<Figure> figures;
};

// ===========================================================================
// Builds (grade.cpp): what the subdivisions and the BVH share

/// A tree of the model as a student would write it.
SubmittedTree submitted_from_model(const TreeModel& tree, const Scene& scene);
/// A tree in the submission's JSON form (for "expected" in a mistake).
json tree_to_json_light(const TreeModel& tree, const Scene& scene);

/// A rule a submitted tree breaks, at a node (its preorder index).
struct Violation {
  int node = 0;
  Caption why;
  json expected;
  json got;
};

/// A build part the submission has no tree for: the feedback, the first
/// mistake (the reference's tree expected) and the reference's figure.
void tree_missing(PartGrade& g, const Part& part, const TreeModel& ref, const Scene& scene,
                  Figure expected);

/// The first mistake of a build: the mistake and its line (`rule`: what
/// Reveal::where says instead of the answer), the reference's figure and the
/// student's tree as a figure with `marks` (the wrong node, box or bodies in
/// the mistake's colour, the right ones beside them).
void add_build_mistake(PartGrade& g, const Part& part, const std::string& where,
                       const Violation& worst, const Caption& rule, Figure expected,
                       TreeModel given_tree, const Scene& scene, render::MistakeMarks marks);

/// The feedback on a build: its first broken rule or difference, or that it is right.
Caption tree_mistake(const std::string& part_id, const std::string& where, const Caption& why);
Caption tree_right(const std::string& part_id);
/// A match test's output when a rule is broken, so nothing was compared.
Caption rules_broken();
/// The rules of a build, for Reveal::where.
Caption build_rule_cuts();
Caption build_rule_stop();
Caption build_rule_references();
Caption build_rule_match();
Caption build_rule_bvh();
/// What revealed() says instead of the answers.
Caption score_only();
Caption answer_withheld();
Caption test_right();
Caption test_wrong();

// ===========================================================================
// Steps of traversals and point queries (steps.cpp)

/// One step as the grader compares it: labels only, as the student writes it.
struct Expected {
  StepAction action = StepAction::inner;
  int node = -1;
  std::string label;
  std::optional<std::string> kd_case;
  std::vector<int> pushed;
  std::vector<int> stack;
  std::vector<int> tested;              ///< object indices actually tested (not cached)
  bool ends = false;                    ///< the traversal ends with this step
  std::optional<RayInterval> interval;  ///< the part of the ray in the node's cell or box
  std::optional<double> best_t;         ///< the nearest hit known when the node was popped
  Caption caption;
  int trace_index = -1;  ///< the step in the reference trace (-1: continued)
};

Expected expected_from(const TraceStep& s);

/// The labels of these nodes.
std::vector<std::string> labels(const TreeModel& tree, const std::vector<int>& ids);

/// The first thing a student's step gets wrong.
struct Difference {
  std::string field;  ///< "node", "case", "pushed", "tested", "stack", "extra"
  json expected;
  json got;
  Caption why;
};

/// The student's step against the expected one; nullopt when it is right.
std::optional<Difference> compare(const Expected& e, const SubmittedStep& s, const Trace& trace);

/// The expected step and the student's, as a mistake in the report shows them.
json step_json(const Expected& e, const Trace& trace);
json submitted_json(const SubmittedStep& s);

/// The student's steps that fit the reference's in order (a longest common
/// subsequence of equal steps): true for each of the `given` steps that
/// earns credit. `equal(i, j)`: the student's step i is the reference's step j.
std::vector<bool> align_in_order(std::size_t given, std::size_t reference,
                                 const std::function<bool(std::size_t, std::size_t)>& equal);

// The feedback that traversals and point queries share.
/// Steps are numbered as the frames number them ("Step N / total"): in a
/// traversal step 1 is the start, which a submission does not write, so its
/// first written step is step 2 (kFirstWrittenTraversalStep); a point query
/// has no start step.
inline constexpr std::size_t kFirstWrittenTraversalStep = 2;
/// "Steps 1-`last` are right."
Caption steps_right(std::size_t last);
Caption step_wrong(std::size_t number, const std::string& where, const Caption& what);
Caption step_missing(std::size_t number, const Caption& why);
Caption inner_node_tests_nothing(const std::string& label);
/// The result test's output.
Caption result_output(bool right, bool given, const std::string& want, const std::string& got);
Caption result_right(const std::string& want);

// ===========================================================================
// The graders of the kinds of answer

/// traversal.cpp: step by step against the reference trace, then the result.
/// `trace`: the trace to grade against (the student's own tree's), else the
/// part's reference.
PartGrade grade_traversal(const GradingExercise& gx, const Part& part, const Submission& sub,
                          const Trace* trace = nullptr);

/// subdivision_build.cpp: a kD-tree or quadtree by its rules, then against
/// the reference (node by node, or measured against the lecture's answer).
/// `rules_only`: every tree that keeps the rules is right (a traversal's own
/// tree): no comparison with the reference.
PartGrade grade_subdivision_build(const GradingExercise& gx, const Part& part,
                                  const SubmittedTree* given, bool rules_only = false);

/// subdivision_build.cpp: a traversal on the student's own kD-tree or
/// quadtree (a `tree` block in the traversal's submission): the tree by the
/// lecture's rules for the rubric's `own_tree` share, then the steps and the
/// result against the traversal of that tree for the rest.
PartGrade grade_traversal_on_own_tree(const GradingExercise& gx, const Part& part,
                                      const Submission& sub, const SubmittedTree& own);

/// bvh_build.cpp: by its rules, then the grouping's quality against the reference.
PartGrade grade_bvh_build(const GradingExercise& gx, const Part& part, const SubmittedTree* given);

/// One node of a point query's descent.
struct PointStep {
  int node = -1;
  std::vector<int> tested;  ///< leaves: the bodies tested here for the first time
};

/// point_query.cpp: the reference's descent to the point.
std::vector<PointStep> point_steps(const TreeModel& tree, const Scene& scene,
                                   const TreePointQuery& q);
/// point_query.cpp: the nodes visited, then the bodies holding the point.
PartGrade grade_point_query(const GradingExercise& gx, const Part& part, const Submission& sub);

}  // namespace scenetree::grade::detail
