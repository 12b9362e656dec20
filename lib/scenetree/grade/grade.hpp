// Grading the lecture's exercises: the reference solution of an exercise, the
// comparison of a submission with it (traversals step by step, builds by the
// rules and then against the reference), scores by the exercise's rubric and
// feedback in English and Czech in the lecture's words. The rules are in
// docs/grading.md.
//
//   const grade::GradingExercise ex = grade::prepare(io::read_exercise("KD1.json"));
//   const grade::GradeResult r = grade::grade_file(ex, "xnovak01.txt");
//   // r.score, r.max_score, r.first_mistake, grade::feedback_text(r, "cs")
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include <scenetree/core/tree_model.hpp>
#include <scenetree/grade/submission.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/render/display_list.hpp>
#include <scenetree/render/volumes.hpp>
#include <scenetree/scenegraph/evaluation.hpp>
#include <scenetree/scenegraph/scenegraph.hpp>
#include <scenetree/trace/trace.hpp>

namespace scenetree::grade {

inline constexpr const char* kGradeFormat = "scenetree/grade@1";

/// How much the feedback shows a student (docs/grading.md, "What a student
/// may see"): a student who may resubmit must not read the answers off it.
enum class Reveal {
  answer,  ///< the right answer beside each mistake (a run after the deadline)
  where,   ///< where each mistake is and which rule the student's step breaks
  score,   ///< the score and the points of each test, nothing else
};
/// "answer", "where", "score"; nullopt for anything else.
std::optional<Reveal> parse_reveal(std::string_view text);
std::string to_string(Reveal reveal);

/// Points of one part. Negative values mean "the default" (docs/grading.md).
struct Rubric {
  // Traversals.
  double steps = -1;       ///< all steps together; default 80 % of the points
  double result = -1;      ///< the body hit first; default 20 %
  double extra_step = -1;  ///< taken off per step beyond the end; default one step's worth
  /// Taken off once when every stack is written top first (the steps are
  /// graded read the other way round); default one step's worth.
  double reversed_stack = -1;
  // Builds.
  double cuts = -1;        ///< cuts inside their cells, axes alternating; default 20 %
  double stop = -1;        ///< the stop rule (max_depth, max_objects); default 20 %
  double references = -1;  ///< every body in every leaf it reaches, no other; default 20 %
  double match = -1;       ///< the comparison with the reference; default 40 %
  /// A traversal on the student's own tree (a `tree` block in the
  /// submission): the tree's rules; default 20 % (the steps and the result
  /// share the rest in their proportion).
  double own_tree = -1;
};

/// The reference of one part: the trace of a traversal or the tree of a build.
struct Reference {
  std::optional<Trace> trace;
  std::optional<TreeModel> tree;
};

/// One graded part of an exercise: the exercise itself, or one of its
/// "parts" (SD1: the quadtree, then the kD-tree).
struct Part {
  std::string id;    ///< the structure for a build ("quadtree"), else the exercise id
  std::string kind;  ///< an exercise kind: "kdtree-traversal", "quadtree-build", ...
  io::ExerciseParams params;
  double points = 10;
  Rubric rubric;  ///< with the defaults filled in
  /// A build whose answer is not unique: the lecture's answer, measured
  /// against instead of compared node by node.
  std::optional<TreeModel> model_tree;
  /// Computed by prepare(), so that a wrong exercise fails before grading.
  Reference reference;
};

struct GradingExercise {
  io::Exercise exercise;
  std::vector<Part> parts;
  /// The exercise's "reveal" (default where): what a graded run shows.
  Reveal reveal = Reveal::where;
  double max_score() const;
};

/// Checks the exercise's rubric and parts (InputError with the JSON pointer),
/// fills in the defaults and computes every part's reference (InputError
/// when the exercise cannot be solved, e.g. a traversal without a ray).
GradingExercise prepare(const io::Exercise& exercise);

Reference solve_part(const GradingExercise& exercise, const Part& part);
/// The reference solution as a submission (student "reference").
Submission solve(const GradingExercise& exercise);

/// One line of the score, as the LMS reports show it.
struct TestResult {
  std::string name;
  double score = 0;
  double max_score = 0;
  Caption output;
};

struct Mistake {
  std::string part;
  int step =
      0;  ///< traversal: the step number (1 = the first pop); build: the node's preorder index
  std::string where;  ///< where the student wrote it ("line 4", "/steps/3", "/tree/root/...")
  nlohmann::ordered_json expected;
  nlohmann::ordered_json got;
  Caption why;
};

/// A picture of where the student went wrong: a step of the reference trace,
/// or the reference tree (and the student's, as far as it can be drawn).
struct Figure {
  std::string name;  ///< file name without extension: "step-03", "quadtree-expected"
  std::optional<Trace> trace;
  int step = 0;
  std::optional<TreeModel> tree;
  Scene scene;                ///< with `tree`: the scene it is drawn over
  std::optional<Vec2> point;  ///< with `tree`: a point query's point, drawn with its query
  /// A scene graph and its evaluation: drawn as the diagram beside the scene.
  std::optional<SceneGraph> graph;
  std::optional<Evaluation> evaluation;
  /// Bounding volumes: the shape with the reference's and the student's volume.
  std::optional<render::VolumeCheckFigure> volumes;
  /// What the figure marks as the student's mistake and the right answer,
  /// and the heading's exercise and student (set for every figure of a
  /// result by grade_submission).
  render::MistakeMarks mistake;
};

/// One line of the feedback and what Reveal::where shows of it: `hint` says
/// where and why without the answer (the line itself when it gives nothing
/// away); none: a general line stands in for it.
struct FeedbackLine : Caption {
  std::optional<Caption> hint;

  FeedbackLine() = default;
  FeedbackLine(std::string en, std::string cs) : Caption{std::move(en), std::move(cs)} {}
  FeedbackLine(Caption line) : Caption(std::move(line)) {}  // NOLINT: a line without a hint
  FeedbackLine(Caption line, Caption where) : Caption(std::move(line)), hint(std::move(where)) {}
  /// A line that gives no answer away, shown as it is at every level.
  static FeedbackLine open(Caption line) {
    FeedbackLine out(line);
    out.hint = std::move(line);
    return out;
  }
  const Caption& caption() const { return *this; }
};

struct GradeResult {
  std::string exercise;
  std::string student;    ///< as written (or the file's name when none)
  std::string file_name;  ///< safe_file_name(student), unique within a batch
  std::string submission_file;
  double score = 0;
  double max_score = 0;
  bool read = true;  ///< false: the submission could not be read (score 0)
  std::vector<TestResult> tests;
  std::optional<Mistake> first_mistake;
  /// The first mistake's `why` without the answer (Reveal::where).
  std::optional<Caption> first_mistake_hint;
  std::vector<FeedbackLine> feedback;  ///< lines, in order, each with its hint
  std::vector<Figure> figures;
  Reveal reveal = Reveal::answer;  ///< what this result still shows
};

/// Grades a submission; its tests are balanced (balance_tests).
GradeResult grade_submission(const GradingExercise& exercise, const Submission& submission);
/// Rounds the tests' scores and maxima to hundredths so that the scores add up
/// to `score` and the maxima to `max_score` exactly, no score above its own
/// maximum (largest remainder: a test keeps its exact value to within 0.01; a
/// test with full points keeps full points, one with none keeps 0).
void balance_tests(GradeResult& result);
/// Reads and grades a file; a file that cannot be read scores 0 and its
/// feedback says why (with the line and column or the JSON pointer).
GradeResult grade_file(const GradingExercise& exercise, const std::string& path);

/// The result as a student may see it: Reveal::where keeps the score, where
/// each mistake is and why, and the student's own figures ("-given"), but
/// no right answer, no expected value and no reference figure;
/// Reveal::score keeps the score and the tests' points only.
GradeResult revealed(const GradeResult& result, Reveal reveal);

/// A result's figure as the student sees it: headed by the exercise and the
/// student; a build's figure without the scene's rays (figures.cpp).
Figure figure_for_student(const Figure& figure, const GradeResult& result);
/// One figure as a display list (one page), without Cairo: report.cpp
/// paints it into files, a page may paint it into SVG.
render::DisplayList draw_figure(const Figure& figure, const render::Theme& theme,
                                const render::TextMeasurer& measurer);

/// The grade@1 document; texts in `lang` ("en" or "cs"), "why" in both.
nlohmann::ordered_json grade_to_json(const GradeResult& result, const std::string& lang);
/// The feedback as plain text, one point per line.
std::string feedback_text(const GradeResult& result, const std::string& lang);

}  // namespace scenetree::grade
