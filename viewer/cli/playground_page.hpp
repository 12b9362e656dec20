// The playground page's sources, compiled into the command
// (viewer/playground/embed.cmake writes them): the HTML template, its style
// and script, and the library compiled to WebAssembly (empty when the build
// had no emscripten).
#pragma once

#include <string>

namespace scenetree::cli {

struct PlaygroundAssets {
  std::string html;
  std::string css;
  std::string js;
  std::string core;  ///< emscripten's single-file module: createScenetreeCore()
};

const PlaygroundAssets& playground_assets();

}  // namespace scenetree::cli
