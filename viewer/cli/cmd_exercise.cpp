// scenetree exercise list
// scenetree exercise solve EX [-o SOLUTION] [--text]
// scenetree exercise sheet EX -o task.(pdf|svg|png) [--lang en|cs]
// scenetree exercise variants EX --count N --seed S -o DIR [--lang en|cs]
// EX is a built-in exercise (KD1, SD1, ...) or an exercise file.
#include <charconv>
#include <filesystem>
#include <iostream>
#include <memory>

#include <scenetree/core/error.hpp>
#include <scenetree/grade/grade.hpp>
#include <scenetree/grade/sheets.hpp>
#include <scenetree/grade/submission.hpp>
#include <scenetree/grade/variants.hpp>
#include <scenetree/grade/volumes_grade.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/render/scenegraph.hpp>
#include <scenetree/render/sheet.hpp>
#include <scenetree/render/volumes.hpp>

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
  ThemeArgs theme;
  std::string count;
  std::string seed;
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

// The reference of every part when the grader cannot prepare the exercise's
// kind yet (a sheet needs no grading): built by the exercise's parameters,
// as `build` and `trace` would.
Structure build_by_params(const Scene& scene, const std::string& structure,
                          const io::ExerciseParams& params) {
  StructureArgs args;
  args.structure = structure;
  args.max_depth = params.max_depth;
  args.max_objects = params.max_objects;
  args.split = params.split;
  args.method = params.method;
  if (params.nx > 0 && params.ny > 0)
    args.cells = std::to_string(params.nx) + "," + std::to_string(params.ny);
  return args.build(scene);
}

render::SheetSolution solution_by_params(const io::Exercise& ex, const std::string& kind,
                                         const io::ExerciseParams& params) {
  const std::string structure = kind.substr(0, kind.find('-'));
  render::SheetSolution out;
  const bool traversal = kind.size() > 10 && kind.ends_with("-traversal");
  if (!traversal && !kind.ends_with("-build"))
    throw InputError(ex.file, "/kind", "exercises of kind \"" + kind + "\" have no sheet yet");
  if (traversal) {
    if (ex.scene.rays.empty())
      throw InputError(ex.file, "/scene", "a traversal exercise needs a ray in its scene");
    const Structure s =
        ex.tree && ex.tree->structure == parse_structure(structure)
            ? structure_from_model(*ex.tree, ex.scene, ex.leaf_objects_given, ex.tree_file)
            : build_by_params(ex.scene, structure, params);
    out.trace = s.trace(ex.scene, ex.scene.rays.at(static_cast<std::size_t>(ex.ray)),
                        {params.mode, params.mailbox});
  } else {
    out.tree = ex.tree && ex.tree->structure == parse_structure(structure)
                   ? *ex.tree
                   : build_by_params(ex.scene, structure, params).to_model(ex.scene);
  }
  return out;
}

std::vector<render::SheetSolution> solutions_by_params(const io::Exercise& ex) {
  std::vector<render::SheetSolution> out{solution_by_params(ex, ex.kind, ex.params)};
  if (!ex.parts.is_array()) return out;
  for (const auto& part : ex.parts) {
    if (!part.is_object() || !part.contains("kind") || !part["kind"].is_string()) continue;
    io::ExerciseParams params = ex.params;
    if (part.contains("params") && part["params"].is_object()) {
      const auto& p = part["params"];
      if (p.contains("max_depth") && p["max_depth"].is_number_integer())
        params.max_depth = p["max_depth"].get<int>();
      if (p.contains("max_objects") && p["max_objects"].is_number_integer())
        params.max_objects = p["max_objects"].get<int>();
      if (p.contains("split") && p["split"].is_string()) params.split = p["split"];
      if (p.contains("method") && p["method"].is_string()) params.method = p["method"];
    }
    out.push_back(solution_by_params(ex, part["kind"].get<std::string>(), params));
  }
  return out;
}

render::Sheet sheet_for(const io::Exercise& ex) {
  std::vector<render::SheetSolution> solutions;
  try {
    solutions = grade::sheet_solutions(grade::prepare(ex));
  } catch (const InputError&) {
    // Kinds the grader cannot prepare yet still get a sheet; anything really
    // wrong with the exercise fails here again, with its own message.
    solutions = solutions_by_params(ex);
  }
  return grade::task_sheet(ex, std::move(solutions));
}

int run_sheet(const ExerciseOptions& options) {
  const io::Exercise ex = load_exercise(options.exercise);
  const render::Theme theme = options.theme.theme();
  if (io::is_volume_kind(ex.kind)) {
    // Bounding volumes: the shapes on a grid, then with their volumes.
    grade::prepare(ex);  // checks the exercise
    for (const std::string& path :
         render::render_volume_pages(grade::volume_sheet(ex), theme, options.output))
      std::cout << path << "\n";
    return 0;
  }
  if (io::is_scenegraph_kind(ex.kind)) {
    // The pictured object (or graph) on the task page, the graph as the solution.
    grade::prepare(ex);  // checks the exercise
    for (const std::string& path :
         render::render_scenegraph_sheet(grade::scenegraph_sheet(ex), theme, options.output))
      std::cout << path << "\n";
    return 0;
  }
  for (const std::string& path : render::render_sheet(sheet_for(ex), theme, options.output))
    std::cout << path << "\n";
  return 0;
}

// A whole number from `text` within [lo, hi]; errors name the option.
long long parse_whole(const std::string& text, const std::string& option, long long lo,
                      long long hi) {
  long long value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || ptr != end || value < lo || value > hi)
    throw InputError("", option,
                     "must be a whole number from " + std::to_string(lo) + " to " +
                         std::to_string(hi) + ", got \"" + text + "\"");
  return value;
}

int run_variants(const ExerciseOptions& options) {
  const int count = static_cast<int>(parse_whole(options.count, "--count", 1, 99));
  const auto seed =
      static_cast<std::uint32_t>(parse_whole(options.seed, "--seed", 0, 4294967295LL));
  const io::Exercise original = load_exercise(options.exercise);
  const render::Theme theme = options.theme.theme();
  const std::vector<grade::Variant> variants = grade::make_variants(original, count, seed);
  create_directories(options.output);
  const std::filesystem::path dir(options.output);
  for (const grade::Variant& v : variants) {
    const std::string stem = (dir / v.exercise.id).string();
    io::write_json_file(io::exercise_to_json(v.exercise), stem + ".json");
    const grade::Submission solution = grade::solve(v.graded);
    io::write_json_file(grade::submission_to_json(solution), stem + "-solution.json");
    write_text_file(stem + "-solution.txt", grade::submission_to_text(solution));
    if (io::is_volume_kind(v.exercise.kind))
      render::render_volume_pages(grade::volume_sheet(v.exercise), theme, stem + "-sheet.pdf");
    else
      render::render_sheet(grade::task_sheet(v.exercise, grade::sheet_solutions(v.graded)), theme,
                           stem + "-sheet.pdf");
    std::cout << stem << ".json\n";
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
  CLI::App* sheet =
      app.add_subcommand("sheet", "The task sheet: the task without the answer, then the solution");
  sheet->add_option("EXERCISE", options->exercise, "A built-in exercise (KD1) or a file")
      ->required();
  sheet
      ->add_option("-o,--output", options->output,
                   "task.pdf (task and solution pages), or .svg/.png (the solution beside it)")
      ->required()
      ->check(non_empty_path());
  options->theme.add_to(*sheet);
  CLI::App* variants = app.add_subcommand(
      "variants", "A different scene for each student, with its sheet and solution");
  variants->add_option("EXERCISE", options->exercise, "A built-in exercise (KD1) or a file")
      ->required();
  // Whole numbers, read by parse_whole (its error names the option and the range).
  variants->add_option("--count", options->count, "How many variants (1 to 99)")
      ->required()
      ->type_name("INT in [1 - 99]");
  variants->add_option("--seed", options->seed, "The same seed gives the same variants")
      ->required()
      ->type_name("INT in [0 - 4294967295]");
  variants->add_option("-o,--output", options->output, "The folder to write them to")
      ->required()
      ->check(non_empty_path());
  options->theme.add_to(*variants);
  return [options, list, solve, sheet, variants] {
    if (list->parsed()) return run_list();
    if (solve->parsed()) return run_solve(*options);
    if (sheet->parsed()) return run_sheet(*options);
    if (variants->parsed()) return run_variants(*options);
    throw InputError("exercise", "", "expected list, solve, sheet or variants");
  };
}

}  // namespace scenetree::cli
