// scenetree demo [-o DIR]: the lecture's kD-tree walkthrough (KD1, built in).
#include <iostream>
#include <memory>

#include <scenetree/core/error.hpp>

#include "commands.hpp"
#include "common.hpp"

namespace scenetree::cli {
namespace {

struct DemoOptions {
  std::string output = "scenetree-demo";
  std::string mode = "lecture";
  ThemeArgs theme;
};

int run_demo(const DemoOptions& options) {
  const io::Exercise ex = builtin_exercise("KD1");
  const KdTree tree = KdTree::from_model(*ex.tree, ex.scene, ex.leaf_objects_given);
  TraversalOptions traversal{
      options.mode == "exact" ? TraversalMode::exact : TraversalMode::lecture, ex.params.mailbox};
  const Trace trace =
      record_trace(tree, StructureKind::kdtree, ex.scene, ex.scene.rays.at(ex.ray), traversal);
  const render::Theme theme = options.theme.theme();
  write_walkthrough(trace, theme, options.output,
                    ex.id + ": " + (theme.language == "cs" ? ex.title.cs : ex.title.en), true);
  std::cout << "scenetree demo: the kD-tree traversal of exercise KD1, " << trace.steps.size()
            << " steps, written to " << options.output << "/\n"
            << "  " << options.output << "/index.html       open it in a browser\n"
            << "  " << options.output
            << "/walkthrough.pdf  one page per step (Beamer: \\includegraphics[page=N])\n"
            << "  " << options.output << "/frames/          one SVG and PNG per step\n"
            << "  " << options.output << "/trace.json       the trace\n";
  return 0;
}

}  // namespace

Run register_demo(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  app.add_option("-o,--output", options->output, "The folder to write")
      ->check(non_empty_path())
      ->default_str("scenetree-demo");
  app.add_option("--mode", options->mode, "lecture (default) or exact")
      ->check(CLI::IsMember({"lecture", "exact"}));
  options->theme.add_with_figure_only_to(app);
  return [options] { return run_demo(*options); };
}

}  // namespace scenetree::cli
