// Grading where courses grade: the one submission of a student in a folder
// (Gradescope's /autograder/submission, PrairieLearn's /grade/student),
// whatever its files are named. See docs/grading.md, "Grading in an LMS".
//
//   const grade::GradeResult r = grade::grade_directory(ex, "/autograder/submission");
#pragma once

#include <string>
#include <vector>

#include <scenetree/grade/grade.hpp>

namespace scenetree::grade {

/// A file of a submission folder that may be the submission.
struct Candidate {
  std::string path;           ///< as found (DIR/...)
  std::string relative;       ///< inside the folder, for the feedback
  bool parses = false;        ///< reads as a submission (text notation or JSON)
  bool same_exercise = true;  ///< names no other exercise
  long long mtime = 0;        ///< nanoseconds, for "the newest"
};

/// The files in `dir` (and its subfolders; hidden files and __MACOSX left
/// out) that hold text: the submissions that read first (those naming no
/// other exercise before those that do), then text that does not read. In
/// each group the newest first, equal times by name. Throws EnvironmentError
/// when `dir` is not a folder.
std::vector<Candidate> find_submissions(const std::string& dir, const std::string& exercise_id);

/// Grades the newest candidate of `dir` (find_submissions). Several: the
/// feedback begins by naming the one graded and the others. None: score 0,
/// not read, and the feedback lists what the folder holds.
GradeResult grade_directory(const GradingExercise& exercise, const std::string& dir);

}  // namespace scenetree::grade
