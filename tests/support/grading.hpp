// What the grading tests share: the shipped exercises, prepared for
// grading, and submissions graded or read from text.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/submission.hpp>
#include <scenetree/io/exercise_io.hpp>

namespace scenetree::testing {

/// The folder of the shipped exercises, with a trailing slash.
inline const std::string kExercises = std::string(SCENETREE_SOURCE_DIR) + "/exercises/";

/// A shipped exercise ("KD1"), prepared for grading.
inline grade::GradingExercise load(const std::string& id) {
  return grade::prepare(io::read_exercise(kExercises + id + ".json"));
}

/// The text of an example submission of docs/grading.md
/// (docs/examples/grading/NAME).
inline std::string example_submission(const std::string& name) {
  std::ifstream in(std::string(SCENETREE_SOURCE_DIR) + "/docs/examples/grading/" + name);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A submission in the text notation, graded.
inline grade::GradeResult grade_text(const grade::GradingExercise& ex, const std::string& text) {
  return grade::grade_submission(ex, grade::parse_submission(text, "test.txt"));
}

/// The error message of a submission that cannot be read ("" when it can).
inline std::string read_error(const std::string& text) {
  try {
    grade::parse_submission(text, "s.txt");
  } catch (const InputError& e) {
    return e.message();
  }
  return "";
}

}  // namespace scenetree::testing
