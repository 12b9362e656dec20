// scenetree playground [EXERCISE.json | SCENE.json] [-o FILE.html] [--lang en|cs]:
// one offline page with the library compiled to WebAssembly: drag the ray
// and the bodies, change the structure, step through the traversal.
#include <iostream>
#include <memory>

#include <scenetree/core/error.hpp>
#include <scenetree/io/exercise_io.hpp>
#include <scenetree/io/json_io.hpp>

#include "commands.hpp"
#include "common.hpp"
#include "playground_page.hpp"

namespace scenetree::cli {
namespace {

struct PlaygroundOptions {
  std::string input;
  std::string output = "playground.html";
  std::string lang = "en";
};

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string escape_html(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

// JSON inside a <script> element: a '<' can stand only in a string, where
// \u003c means the same and no "</script>" or "<!--" can end the element.
std::string json_for_script(const io::json& value) {
  std::string out;
  for (const char c : value.dump()) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

int run_playground(const PlaygroundOptions& options) {
  const PlaygroundAssets& assets = playground_assets();
  if (assets.core.empty())
    throw EnvironmentError(
        "this scenetree was built without the playground's WebAssembly core: install emscripten "
        "(apt-get install --no-install-recommends emscripten, or bash scripts/bootstrap test), "
        "then configure and build again (docs/playground.md)");

  io::json document;
  std::string title;
  const bool cs = options.lang == "cs";
  if (options.input.empty()) {
    const io::Exercise ex = builtin_exercise("KD1");
    document = io::exercise_to_json(ex);
    title = ex.id + ": " + (cs ? ex.title.cs : ex.title.en);
  } else {
    const io::json read = io::read_json_file(options.input);
    if (io::format_of(read) == io::kExerciseFormat) {
      const io::Exercise ex = io::read_exercise(options.input);
      if (!io::structure_kind_of(ex.kind))
        throw InputError(
            options.input, "/kind",
            "the playground shows the structures; exercise kind \"" + ex.kind + "\" has none");
      document = io::exercise_to_json(ex);
      title = ex.id + ": " + (cs ? ex.title.cs : ex.title.en);
    } else {
      const Scene scene = io::scene_from_json(read, options.input);
      document = io::scene_to_json(scene);
      title = scene.name.empty() ? options.input : scene.name;
    }
  }
  title = (cs ? "Hřiště – " : "Playground – ") + title;
  // The page starts in the language asked for.
  io::json start = {{"document", document}, {"options", {{"language", options.lang}}}};

  std::string page = assets.html;
  page = replaced(page, "{{lang}}", options.lang);
  page = replaced(page, "{{title}}", escape_html(title));
  page = replaced(page, "{{title}}", escape_html(title));
  page = replaced(page, "{{style}}", assets.css);
  page = replaced(page, "{{document}}", json_for_script(start));
  page = replaced(page, "{{core}}", assets.core);
  page = replaced(page, "{{script}}", assets.js);
  write_text_file(options.output, page);
  std::cout << "scenetree playground: " << title << ", written to " << options.output
            << " (open it in a browser; it needs no network)\n";
  return 0;
}

}  // namespace

Run register_playground(CLI::App& app) {
  auto options = std::make_shared<PlaygroundOptions>();
  app.add_option("INPUT", options->input,
                 "An exercise or a scene file (default: the lecture's exercise KD1)");
  app.add_option("-o,--output", options->output, "The page to write")
      ->check(non_empty_path())
      ->default_str("playground.html");
  app.add_option("--lang", options->lang, "The page's language at start: en or cs")
      ->check(CLI::IsMember({"en", "cs"}));
  return [options] { return run_playground(*options); };
}

}  // namespace scenetree::cli
