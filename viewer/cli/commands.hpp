// Every subcommand registers itself here: its options on a CLI11 subcommand,
// and the function that runs it once the command line is parsed.
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace scenetree::cli {

/// Returns the exit code; throws InputError (exit 2) or EnvironmentError (1).
using Run = std::function<int()>;

Run register_build(CLI::App& app);
Run register_trace(CLI::App& app);
Run register_render(CLI::App& app);
Run register_walkthrough(CLI::App& app);
Run register_demo(CLI::App& app);
Run register_locate(CLI::App& app);
Run register_grade(CLI::App& app);
Run register_exercise(CLI::App& app);
Run register_scenegraph(CLI::App& app);
Run register_volumes(CLI::App& app);
Run register_playground(CLI::App& app);
/// `scenetree manual` (hidden): the man page of `root`; `scenetree completion
/// bash`: its bash completion. Both walk the registered subcommands.
Run register_manual(CLI::App& app, const CLI::App& root, const std::string& version);
Run register_completion(CLI::App& app, const CLI::App& root);
std::string manual_page(const CLI::App& root, const std::string& version);
std::string bash_completion(const CLI::App& root);

}  // namespace scenetree::cli
