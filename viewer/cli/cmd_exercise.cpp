// scenetree exercise list
// scenetree exercise solve EX [-o SOLUTION] [--text]
// EX is a built-in exercise (KD1, SD1, ...) or an exercise file.
#include <filesystem>
#include <iostream>
#include <memory>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/submission.hpp>
#include <scenetree/io/json_io.hpp>

#include "builtin_files.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace scenetree::cli {

io::Exercise load_exercise(const std::string& arg) {
  // A name without a folder or an extension is a built-in exercise.
  const bool plain = arg.find('/') == std::string::npos && arg.find('.') == std::string::npos;
  if (plain && !std::filesystem::exists(arg)) return builtin_exercise(arg);
  return io::read_exercise(arg);
}

namespace {

struct ExerciseOptions {
  std::string exercise;
  std::string output;
  bool text = false;
};

int run_list() {
  const io::json catalogue = [] {
    for (const BuiltinFile& f : builtin_files())
      if (f.path == "catalogue.json")
        return io::parse_json(std::string(f.text), "exercises/catalogue.json");
    throw EnvironmentError("no built-in catalogue");
  }();
  for (const auto& entry : catalogue.at("exercises")) {
    const std::string id = entry.at("id").get<std::string>();
    const io::Exercise ex = builtin_exercise(id);
    std::string kinds = ex.kind;
    for (const auto& part : ex.parts) {
      kinds += '+';
      kinds += part.at("kind").get<std::string>();
    }
    std::cout << id << "\t" << kinds << "\t" << ex.title.en << "\n";
  }
  return 0;
}

int run_solve(const ExerciseOptions& options) {
  const grade::GradingExercise ex = grade::prepare(load_exercise(options.exercise));
  const grade::Submission solution = grade::solve(ex);
  if (options.text) {
    const std::string text = grade::submission_to_text(solution);
    if (options.output.empty())
      std::cout << text;
    else
      write_text_file(options.output, text);
  } else {
    io::write_json_file(grade::submission_to_json(solution),
                        options.output.empty() ? "-" : options.output);
  }
  return 0;
}

}  // namespace

Run register_exercise(CLI::App& app) {
  auto options = std::make_shared<ExerciseOptions>();
  app.require_subcommand(1);
  CLI::App* list = app.add_subcommand("list", "The built-in exercises: id, kind, title");
  CLI::App* solve = app.add_subcommand("solve", "The reference solution as a submission file");
  solve->add_option("EXERCISE", options->exercise, "A built-in exercise (KD1) or a file")
      ->required();
  solve->add_option("-o,--output", options->output, "The file to write (stdout if none)")
      ->check(non_empty_path());
  solve->add_flag("--text", options->text, "Write the text notation instead of JSON");
  return [options, list, solve] {
    if (list->parsed()) return run_list();
    if (solve->parsed()) return run_solve(*options);
    throw InputError("exercise", "", "expected list or solve");
  };
}

}  // namespace scenetree::cli
