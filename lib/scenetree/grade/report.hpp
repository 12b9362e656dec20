// What grading writes: per student the grade JSON, the feedback and the
// figures of the first mistake; for a batch a CSV, a Gradescope results.json
// and a PrairieLearn results.json. See docs/grading.md.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <scenetree/grade/grade.hpp>
#include <scenetree/render/render.hpp>

namespace scenetree::grade {

/// Gives every result a file name from its student id (safe_file_name), made
/// unique within the batch by "-2", "-3", ...
void assign_file_names(std::vector<GradeResult>& results);

/// Writes DIR/NAME/grade.json, DIR/NAME/feedback.txt and, for the first
/// mistake, DIR/NAME/NAME-OF-FIGURE.png and .pdf (the correct frame or tree).
/// Returns the PNG files written. Throws EnvironmentError when it cannot write.
std::vector<std::string> write_student_files(const GradeResult& result, const std::string& dir,
                                             const render::Theme& theme);

/// Gradescope's results.json of one student: score, max_score, output,
/// visibility, tests [{name, score, max_score, output, visibility}].
nlohmann::ordered_json gradescope_json(const GradeResult& result, const std::string& lang);
/// PrairieLearn's results.json of one student: gradable, score in [0, 1],
/// message, output, tests [{name, points, max_points, message, output}],
/// images [{label, url}] with the PNGs inline as data: URLs.
nlohmann::ordered_json prairielearn_json(const GradeResult& result, const std::string& lang,
                                         const std::vector<std::string>& png_files = {});
/// One line per student: student,file,submission,score,max_score,percent,read,
/// first_mistake,feedback. Fields that a spreadsheet would run as formulas
/// (starting with = + - @) are prefixed with "'".
std::string csv_report(const std::vector<GradeResult>& results, const std::string& lang);

/// Standard base64 (for data: URLs).
std::string base64(const std::string& bytes);

}  // namespace scenetree::grade
