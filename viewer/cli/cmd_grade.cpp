// scenetree grade EXERCISE (SUBMISSION... | --submission-dir DIR) [-o DIR]
//                 [--gradescope FILE|-] [--prairielearn FILE|-] [--csv FILE|-]
//                 [--moodle FILE|-] [--moodle-id username|email|idnumber]
//                 [--visibility V] [--no-images] [--no-csv-bom]
//                 [--lang en|cs] [--theme FILE] [-j N]
// Exit 0 when it graded (an unreadable submission scores 0 and says why);
// 2 only when the exercise or the command line is wrong.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/lms.hpp>
#include <scenetree/grade/report.hpp>
#include <scenetree/io/json_io.hpp>

#include "commands.hpp"
#include "common.hpp"

namespace scenetree::cli {
namespace {

struct GradeOptions {
  std::string exercise;
  std::vector<std::string> submissions;
  std::string submission_dir;
  std::string output;
  std::string gradescope;
  std::string prairielearn;
  std::string csv;
  std::string moodle;
  std::string moodle_id = "username";
  std::string visibility = "visible";
  bool images = true;
  bool csv_bom = true;
  std::string reveal;  ///< answer, where or score; empty: the exercise's (default where)
  int jobs = 0;        ///< submissions graded at a time; 0: one per core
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

// Runs work(0) .. work(count - 1) on up to `jobs` threads, each index
// once, and returns when all are done. Every result goes to its own slot,
// so the order of the output is the submissions' whatever the threads do.
// An exception is rethrown for the lowest index that threw, as a single
// thread would have stopped there; the indices after it may have run.
void for_each_index(std::size_t count, int jobs, const std::function<void(std::size_t)>& work) {
  const std::size_t threads =
      std::min<std::size_t>(count, static_cast<std::size_t>(std::max(1, jobs)));
  if (threads <= 1) {
    for (std::size_t i = 0; i < count; ++i) work(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::mutex failure_mutex;
  std::size_t failed_index = count;
  std::exception_ptr failure;
  const auto worker = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        work(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (i < failed_index) {
          failed_index = i;
          failure = std::current_exception();
        }
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

int default_jobs() {
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? static_cast<int>(std::min(cores, 256u)) : 1;
}

void write_text(const std::string& path, const std::string& text) {
  if (path != "-") return write_text_file(path, text);
  std::cout << text << std::flush;
  if (!std::cout) throw EnvironmentError("cannot write standard output");
}

// The name on a summary line: the student as written, on one line; the
// folder's name when the name was already one (equal names: "-2", "-3").
std::string summary_name(const grade::GradeResult& r) {
  if (grade::safe_file_name(r.student) == r.student) return r.file_name;
  std::string name = r.student;
  for (char& c : name)
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  return name;
}

int run_grade(const GradeOptions& options) {
  const grade::GradingExercise ex = grade::prepare(load_exercise(options.exercise));
  render::Theme theme = options.theme.theme();
  // A student reads a feedback figure on its own, not under a slide's title.
  theme.figure_only = false;
  const std::string lang = theme.language == "cs" ? "cs" : "en";
  const int jobs = options.jobs > 0 ? options.jobs : default_jobs();
  std::vector<grade::GradeResult> results;
  const bool one_folder = !options.submission_dir.empty();
  if (one_folder) {
    results.push_back(grade::grade_directory(ex, options.submission_dir));
  } else {
    results.resize(options.submissions.size());
    std::mutex progress_mutex;
    std::size_t graded = 0;
    for_each_index(results.size(), jobs, [&](std::size_t i) {
      results[i] = grade::grade_file(ex, options.submissions[i]);
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress(++graded, results.size());
    });
  }
  // What the student may see: the right answer, where and why, or the score.
  // The command line's --reveal, else the exercise's "reveal", else: for a
  // submission graded in its LMS folder (--submission-dir, which the LMS
  // scripts use) where and why, so that a student who may resubmit does not
  // get the answers; for a lecturer's batch the answer (docs/grading.md).
  const std::string& chosen = !options.reveal.empty() ? options.reveal : ex.exercise.reveal;
  const grade::Reveal reveal = !chosen.empty() ? *grade::parse_reveal(chosen)
                               : one_folder    ? grade::Reveal::where
                                               : grade::Reveal::answer;
  for (grade::GradeResult& r : results) r = grade::revealed(r, reveal);
  grade::assign_file_names(results);
  // Each student's files and report figures: the figures are most of the
  // time, and every submission's go to a folder and a slot of their own.
  if (!options.output.empty()) create_directories(options.output);
  // The figures in the reports that carry them: at most kReportImageWidth wide.
  const bool want_images =
      options.images && (!options.gradescope.empty() || !options.prairielearn.empty());
  std::vector<std::vector<grade::FigurePng>> images(results.size());
  for_each_index(results.size(), jobs, [&](std::size_t i) {
    if (!options.output.empty()) grade::write_student_files(results[i], options.output, theme);
    if (want_images) images[i] = grade::figure_pngs(results[i], theme);
  });
  auto batch = [&](auto one) {
    if (results.size() == 1 && (one_folder || options.submissions.size() == 1)) return one(0);
    io::json all = io::json::array();
    for (std::size_t i = 0; i < results.size(); ++i) {
      io::json j = one(i);
      j["student"] = results[i].student;
      all.push_back(std::move(j));
    }
    return all;
  };
  if (!options.gradescope.empty())
    io::write_json_file(batch([&](std::size_t i) {
                          return grade::gradescope_json(results[i], lang, options.visibility,
                                                        images[i]);
                        }),
                        options.gradescope);
  if (!options.prairielearn.empty())
    io::write_json_file(
        batch([&](std::size_t i) { return grade::prairielearn_json(results[i], lang, images[i]); }),
        options.prairielearn);
  const std::string bom = options.csv_bom ? grade::kUtf8Bom : "";
  if (!options.csv.empty()) write_text(options.csv, bom + grade::csv_report(results, lang));
  if (!options.moodle.empty())
    write_text(options.moodle, bom + grade::moodle_csv(results, lang, options.moodle_id));
  // A report on stdout is alone there: the summary goes to stderr.
  const bool stdout_taken = options.gradescope == "-" || options.prairielearn == "-" ||
                            options.csv == "-" || options.moodle == "-";
  std::ostream& summary = stdout_taken ? std::cerr : std::cout;
  for (const grade::GradeResult& r : results)
    summary << summary_name(r) << "\t" << io::format_number(r.score) << "/"
            << io::format_number(r.max_score) << (r.read ? "" : "\t(not read)") << "\n";
  if (one_folder) {
    const std::string& file = results.front().submission_file;
    summary << "graded: " << (file.empty() ? "(no submission found)" : file) << "\n";
  }
  return 0;
}

}  // namespace

Run register_grade(CLI::App& app) {
  auto options = std::make_shared<GradeOptions>();
  app.add_option("EXERCISE", options->exercise, "A built-in exercise (KD1) or a file")->required();
  auto* files = app.add_option("SUBMISSION", options->submissions,
                               "Submission files (JSON or text notation)");
  app.add_option("--submission-dir", options->submission_dir,
                 "Grade the one submission in this folder (an LMS's submission folder), "
                 "whatever its files are named")
      ->check(CLI::ExistingDirectory)
      ->excludes(files);
  app.add_option("-o,--output", options->output,
                 "Folder for each student's grade.json, feedback.txt and figures")
      ->check(non_empty_path());
  app.add_option("--gradescope", options->gradescope,
                 "Write Gradescope's results.json (- : stdout)")
      ->check(non_empty_path());
  app.add_option("--prairielearn", options->prairielearn,
                 "Write PrairieLearn's results.json (- : stdout)")
      ->check(non_empty_path());
  app.add_option("--csv", options->csv, "Write one CSV line per student (- : stdout)")
      ->check(non_empty_path());
  app.add_option("--moodle", options->moodle,
                 "Write a CSV for Moodle's Import grades: identifier, grade, feedback")
      ->check(non_empty_path());
  app.add_option("--moodle-id", options->moodle_id,
                 "The identifier column's name for Moodle (what the students' names are)")
      ->check(CLI::IsMember({"username", "email", "idnumber"}));
  app.add_option("--reveal", options->reveal,
                 "What the feedback shows: answer (the right answer: a released run), where "
                 "(where each mistake is and why, not the answer) or score; default: the "
                 "exercise's \"reveal\", else where with --submission-dir (the LMS scripts), "
                 "answer for submissions listed")
      ->check(CLI::IsMember({"answer", "where", "score"}));
  app.add_option("--visibility", options->visibility, "Gradescope: when students see the results")
      ->check(CLI::IsMember({"visible", "after_due_date", "after_published", "hidden"}));
  app.add_flag("!--no-images", options->images,
               "Leave the figures out of the Gradescope and PrairieLearn reports");
  app.add_flag("--csv-bom,!--no-csv-bom", options->csv_bom,
               "Begin the CSV files with a UTF-8 byte order mark (default: yes)");
  app.add_option("-j,--jobs", options->jobs,
                 "Grade this many submissions at a time (default: one per core); the "
                 "output is the same for any number")
      ->check(CLI::Range(1, 256));
  options->theme.add_to(app);
  app.parse_complete_callback([options] {
    if (options->submissions.empty() && options->submission_dir.empty())
      throw CLI::ValidationError("SUBMISSION", "give submission files or --submission-dir DIR");
    int to_stdout = 0;
    for (const std::string* report :
         {&options->gradescope, &options->prairielearn, &options->csv, &options->moodle})
      to_stdout += *report == "-";
    if (to_stdout > 1) throw CLI::ValidationError("-", "only one report can go to standard output");
  });
  return [options] { return run_grade(*options); };
}

}  // namespace scenetree::cli
