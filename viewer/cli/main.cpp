// The scenetree command: registers the subcommands and turns errors into one
// line on stderr and the contract's exit codes (0 done, 2 bad input, 1 other).
#include <cstdio>
#include <exception>
#include <iostream>
#include <map>
#include <new>
#include <string>
#include <string_view>

#include <scenetree/core/error.hpp>

#include "commands.hpp"

namespace {

int error(std::string_view message, int code) {
  // The contract's error is one line: a message may quote a file name, a
  // command-line argument or a JSON string holding a newline or another
  // control character; those are written as escapes (\n, \t, \u001b).
  std::cerr << "scenetree: error: " << scenetree::escape_controls(message) << "\n";
  return code;
}

// Whatever went to standard output must have arrived there (a full disk, a
// closed pipe): otherwise the run failed.
int finish(int code) {
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0)
    return code == 0 ? error("cannot write standard output", 1) : code;
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace scenetree;
  CLI::App app{"scenetree: scene representation in 2D, step by step (kD-trees and more)",
               "scenetree"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("scenetree ") + SCENETREE_VERSION);
  std::map<CLI::App*, cli::Run> runs;
  auto add = [&](cli::Run (*registrar)(CLI::App&), const char* name, const char* help) {
    CLI::App* sub = app.add_subcommand(name, help);
    runs[sub] = registrar(*sub);
  };
  add(cli::register_demo, "demo", "The lecture's kD-tree walkthrough (KD1) written to a folder");
  add(cli::register_build, "build",
      "Build a structure over a scene's objects and write the tree file");
  add(cli::register_trace, "trace", "Cast a ray and record every step of the traversal");
  add(cli::register_locate, "locate",
      "Point location: the leaves whose cells hold a point and the bodies that contain it");
  add(cli::register_render, "render", "Draw a scene, tree or trace file as SVG, PDF or PNG");
  add(cli::register_walkthrough, "walkthrough", "Frames, PDF, trace and index.html of a traversal");
  add(cli::register_exercise, "exercise",
      "The shipped exercises: list them, solve one, task sheets, variants");
  add(cli::register_grade, "grade", "Grade students' submissions of an exercise");
  add(cli::register_scenegraph, "scenegraph", "Check or evaluate a scene graph (check, eval)");
  add(cli::register_volumes, "volumes",
      "The five bounding volumes of a scene's objects: a volumes file or a figure");
  add(cli::register_playground, "playground",
      "One offline page: drag the ray and the bodies, change the structure, step (WebAssembly)");
  CLI::App* completion =
      app.add_subcommand("completion", "Print the shell completion script (bash)");
  runs[completion] = cli::register_completion(*completion, app);
  CLI::App* manual = app.add_subcommand("manual", "Print the manual page (roff)");
  runs[manual] = cli::register_manual(*manual, app, SCENETREE_VERSION);

  // No command, or a first argument that is neither an option nor a command:
  // CLI11 would only say "A subcommand is required".
  std::string names;
  bool known = false;
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    known |= argc > 1 && sub->check_name(argv[1]);
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  if (argc < 2) return error("a command is required: " + names + " (see scenetree --help)", 2);
  if (argv[1][0] != '-' && !known) {
    return error(std::string(argv[1]) + ": unknown command (the commands are " + names +
                     "; see scenetree --help)",
                 2);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return error(e.what(), 2);
  }

  try {
    for (auto& [sub, run] : runs)
      if (sub->parsed()) return finish(run());
    return error("a command is required (see scenetree --help)", 2);
  } catch (const InputError& e) {
    return finish(error(e.message(), 2));
  } catch (const EnvironmentError& e) {
    return finish(error(e.what(), 1));
  } catch (const std::bad_alloc&) {
    return finish(error("out of memory", 1));
  } catch (const std::exception& e) {
    return finish(error(e.what(), 1));
  }
}
