// Grades an exercise's own reference solution, then a submission file: the
// grader the `scenetree grade` command runs, as a library.
//   grade_reference EXERCISE.json [SUBMISSION.txt|json]
#include <cstdio>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/io/exercise_io.hpp>

int main(int argc, char** argv) {
  using namespace scenetree;
  if (argc < 2) return 2;
  try {
    const grade::GradingExercise exercise = grade::prepare(io::read_exercise(argv[1]));
    const grade::GradeResult own = grade::grade_submission(exercise, grade::solve(exercise));
    std::printf("%s reference: %g/%g\n", own.exercise.c_str(), own.score, own.max_score);
    if (argc > 2) {
      const grade::GradeResult result = grade::grade_file(exercise, argv[2]);
      std::printf("%s: %g/%g\n%s", result.student.c_str(), result.score, result.max_score,
                  grade::feedback_text(result, "en").c_str());
    }
    return own.score == own.max_score ? 0 : 1;
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.message().c_str());
    return 2;
  }
}
