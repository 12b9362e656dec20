// What grading writes: per student the grade JSON, the feedback and the
// figures of the first mistake; for a batch a CSV, a Moodle grade import, a
// Gradescope results.json and a PrairieLearn results.json. See
// docs/grading.md.
#pragma once

#include <optional>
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

/// Draws one figure into `path` (.png, .pdf or .svg).
void render_figure(const Figure& figure, const render::Theme& theme, const std::string& path);

/// A figure as PNG bytes, for the reports that carry their images inline.
struct FigurePng {
  std::string label;  ///< the figure's name: "KD1-step-04"
  std::string png;    ///< the PNG file's bytes
};
/// Widest PNG in a report (pixels).
inline constexpr int kReportImageWidth = 1024;
/// The theme scaled so that its PNGs are at most `max_width` pixels wide: the
/// same drawing at a smaller size (the frame and the type shrink together).
render::Theme report_theme(const render::Theme& theme, int max_width = kReportImageWidth);
/// The figures of the result drawn with report_theme(theme, max_width).
/// Throws EnvironmentError when no temporary file can be written.
std::vector<FigurePng> figure_pngs(const GradeResult& result, const render::Theme& theme,
                                   int max_width = kReportImageWidth);

/// The test that holds the first mistake: the first test of the mistake's
/// part that lost points (else the first test that did). None: full marks.
std::optional<std::size_t> mistake_test(const GradeResult& result);
/// The feedback line of the first mistake (where, what was expected, what was
/// written, why), or none.
std::optional<Caption> mistake_line(const GradeResult& result);
/// "passed" (full points) or "failed".
std::string test_status(const TestResult& test);

/// Gradescope's visibilities: "visible", "after_due_date", "after_published",
/// "hidden".
bool is_gradescope_visibility(const std::string& visibility);

/// Gradescope's results.json of one student: score, max_score, output
/// (the feedback), output_format, visibility, stdout_visibility, tests [{name,
/// score, max_score, status, output, output_format, visibility}]; the test of
/// the first mistake says it and shows the figures (`images`, HTML with the
/// PNGs inline).
nlohmann::ordered_json gradescope_json(const GradeResult& result, const std::string& lang,
                                       const std::string& visibility = "visible",
                                       const std::vector<FigurePng>& images = {});
/// PrairieLearn's results.json of one student: gradable, score in [0, 1],
/// message (the score and the first mistake), output (the feedback), tests
/// [{name, points, max_points, message, output}], images [{label, url}] with
/// the PNGs inline as data: URLs.
nlohmann::ordered_json prairielearn_json(const GradeResult& result, const std::string& lang,
                                         const std::vector<FigurePng>& images = {});
/// One line per student: student,file,submission,score,max_score,percent,read,
/// first_mistake,feedback. Fields that a spreadsheet would run as formulas
/// (starting with = + - @) are prefixed with "'".
std::string csv_report(const std::vector<GradeResult>& results, const std::string& lang);
/// Moodle's "Import grades" (CSV file): ID_COLUMN,EXERCISE,EXERCISE feedback, a
/// line per student: the student as written (the username, the email or the ID
/// number, which `id_column` names), the score, the feedback on one line.
std::string moodle_csv(const std::vector<GradeResult>& results, const std::string& lang,
                       const std::string& id_column = "username");
/// The UTF-8 byte order mark, by which a spreadsheet knows a CSV's encoding.
inline constexpr const char* kUtf8Bom = "\xEF\xBB\xBF";

/// Standard base64 (for data: URLs).
std::string base64(const std::string& bytes);

}  // namespace scenetree::grade
