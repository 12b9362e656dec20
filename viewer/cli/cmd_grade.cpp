// scenetree grade EXERCISE SUBMISSION... [-o DIR] [--gradescope FILE]
//                 [--prairielearn FILE] [--csv FILE] [--lang en|cs] [--theme FILE]
// Exit 0 when it graded (an unreadable submission scores 0 and says why);
// 2 only when the exercise or the command line is wrong.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/report.hpp>
#include <scenetree/io/json_io.hpp>

#include "commands.hpp"
#include "common.hpp"

namespace scenetree::cli {
namespace {

struct GradeOptions {
  std::string exercise;
  std::vector<std::string> submissions;
  std::string output;
  std::string gradescope;
  std::string prairielearn;
  std::string csv;
  ThemeArgs theme;
};

// A progress bar on a terminal, for batches.
void progress(std::size_t done, std::size_t total) {
  if (total < 2 || !isatty(fileno(stderr))) return;
  const std::size_t width = 30;
  const std::size_t filled = width * done / total;
  std::cerr << "\rgrading [" << std::string(filled, '#') << std::string(width - filled, ' ') << "] "
            << done << "/" << total << (done == total ? "\n" : "") << std::flush;
}

int run_grade(const GradeOptions& options) {
  const grade::GradingExercise ex = grade::prepare(load_exercise(options.exercise));
  render::Theme theme = options.theme.theme();
  // A student reads a feedback figure on its own, not under a slide's title.
  theme.figure_only = false;
  const std::string lang = theme.language == "cs" ? "cs" : "en";
  std::vector<grade::GradeResult> results;
  for (std::size_t i = 0; i < options.submissions.size(); ++i) {
    results.push_back(grade::grade_file(ex, options.submissions[i]));
    progress(i + 1, options.submissions.size());
  }
  grade::assign_file_names(results);
  std::vector<std::vector<std::string>> pngs(results.size());
  if (!options.output.empty()) {
    create_directories(options.output);
    for (std::size_t i = 0; i < results.size(); ++i)
      pngs[i] = grade::write_student_files(results[i], options.output, theme);
  }
  auto batch = [&](auto one) {
    if (results.size() == 1) return one(0);
    io::json all = io::json::array();
    for (std::size_t i = 0; i < results.size(); ++i) {
      io::json j = one(i);
      j["student"] = results[i].student;
      all.push_back(std::move(j));
    }
    return all;
  };
  if (!options.gradescope.empty())
    io::write_json_file(
        batch([&](std::size_t i) { return grade::gradescope_json(results[i], lang); }),
        options.gradescope);
  if (!options.prairielearn.empty())
    io::write_json_file(
        batch([&](std::size_t i) { return grade::prairielearn_json(results[i], lang, pngs[i]); }),
        options.prairielearn);
  if (!options.csv.empty()) write_text_file(options.csv, grade::csv_report(results, lang));
  for (const grade::GradeResult& r : results)
    std::cout << r.file_name << "\t" << io::format_number(r.score) << "/"
              << io::format_number(r.max_score) << (r.read ? "" : "\t(not read)") << "\n";
  return 0;
}

}  // namespace

Run register_grade(CLI::App& app) {
  auto options = std::make_shared<GradeOptions>();
  app.add_option("EXERCISE", options->exercise, "A built-in exercise (KD1) or a file")->required();
  app.add_option("SUBMISSION", options->submissions, "Submission files (JSON or text notation)")
      ->required();
  app.add_option("-o,--output", options->output,
                 "Folder for each student's grade.json, feedback.txt and figures")
      ->check(non_empty_path());
  app.add_option("--gradescope", options->gradescope, "Write Gradescope's results.json")
      ->check(non_empty_path());
  app.add_option("--prairielearn", options->prairielearn, "Write PrairieLearn's results.json")
      ->check(non_empty_path());
  app.add_option("--csv", options->csv, "Write one CSV line per student")->check(non_empty_path());
  options->theme.add_to(app);
  return [options] { return run_grade(*options); };
}

}  // namespace scenetree::cli
