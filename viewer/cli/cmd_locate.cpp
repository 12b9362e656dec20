// scenetree locate SCENE (--tree TREE.json | --structure S [options]) --point x,y
//                  [-o RESULT.json] [--text] [--lang en|cs] [--figure FIG.(svg|png|pdf)]
#include <iostream>
#include <memory>
#include <sstream>

#include <scenetree/core/point_query.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/render/render.hpp>
#include <scenetree/trace/captions.hpp>

#include "commands.hpp"
#include "common.hpp"

namespace scenetree::cli {
namespace {

struct LocateOptions {
  std::string scene;
  std::string tree_path;
  std::string point;
  std::string output;
  std::string figure;
  std::string theme_path;
  bool text = false;
  std::string lang = "en";
  StructureArgs structure;
};

io::json labels_json(const TreeModel& tree, const std::vector<int>& nodes) {
  io::json out = io::json::array();
  for (const int n : nodes) out.push_back(tree.nodes.at(static_cast<std::size_t>(n)).label);
  return out;
}

std::string joined(const TreeModel& tree, const std::vector<int>& nodes) {
  std::string out;
  for (const int n : nodes) {
    if (!out.empty()) out += ", ";
    out += tree.nodes.at(static_cast<std::size_t>(n)).label;
  }
  return out.empty() ? "-" : out;
}

std::string describe(const TreeModel& tree, const Scene& scene, Vec2 p, const TreePointQuery& q,
                     bool cs) {
  std::string ids;
  for (const int o : q.objects) ids += (ids.empty() ? "" : ", ") + scene.objects[o].id;
  const bool bvh = structure_facts(tree.structure).bounding_volumes;
  std::ostringstream out;
  out << (cs ? "bod " : "point ") << captions::point(p, cs) << "\n"
      << (cs ? (bvh ? "testované obálky: " : "testované buňky: ")
             : (bvh ? "boxes tested: " : "cells tested: "))
      << joined(tree, q.nodes_tested) << "\n"
      << (cs ? "obsahují bod: " : "holding the point: ") << joined(tree, q.nodes_entered) << "\n"
      << (cs ? "listy: " : "leaves: ") << joined(tree, q.leaves) << "\n"
      << (cs ? "testů těles: " : "object tests: ") << q.object_tests << "\n"
      << (cs ? "bod leží v: " : "the point lies in: ") << (ids.empty() ? "-" : ids) << "\n";
  return out.str();
}

int run_locate(const LocateOptions& options) {
  const Scene scene = load_scene(options.scene);
  const Vec2 p = parse_point(options.point, "--point");
  const Structure structure = make_structure(scene, options.tree_path, options.structure);
  const TreeModel tree = structure.to_model(scene);
  const TreePointQuery q = structure.locate(scene, p);
  if (!options.figure.empty()) {
    render::Theme theme =
        options.theme_path.empty() ? render::Theme{} : render::load_theme(options.theme_path);
    theme.language = options.lang;
    render::render_point_query(scene, tree, p, q, theme, options.figure);
  }
  if (!options.output.empty() || (!options.text && options.figure.empty())) {
    io::json j = io::json::object();
    j["format"] = "scenetree/point-query@1";
    j["structure"] = to_string(tree.structure);
    j["point"] = io::point_to_json(p);
    j["nodes_tested"] = q.nodes_tested;
    j["nodes_entered"] = q.nodes_entered;
    j["leaves"] = labels_json(tree, q.leaves);
    io::json objects = io::json::array();
    for (const int o : q.objects) objects.push_back(scene.objects[o].id);
    j["objects"] = std::move(objects);
    j["stats"] = {{"cell_tests", q.nodes_tested.size()}, {"object_tests", q.object_tests}};
    io::write_json_file(j, options.output.empty() ? "-" : options.output);
  }
  if (options.text) std::cout << describe(tree, scene, p, q, options.lang == "cs");
  return 0;
}

}  // namespace

Run register_locate(CLI::App& app) {
  auto options = std::make_shared<LocateOptions>();
  app.add_option("SCENE", options->scene, "The scene file")->required();
  app.add_option("--point", options->point, "The point x,y")->required();
  app.add_option("--tree", options->tree_path, "A tree file to use instead of building one");
  app.add_option("-o,--output", options->output, "The result file to write (stdout if none)")
      ->check(non_empty_path());
  app.add_flag("--text", options->text, "Print the result as readable lines");
  app.add_option("--figure", options->figure,
                 "Draw the query: the cells or boxes holding the point, the nodes entered "
                 "(.svg, .png or .pdf)")
      ->check(non_empty_path());
  app.add_option("--theme", options->theme_path, "A theme file for --figure");
  app.add_option("--lang", options->lang, "Language of --text and --figure: en or cs")
      ->check(CLI::IsMember({"en", "cs"}));
  options->structure.add_to(app);
  return [options] { return run_locate(*options); };
}

}  // namespace scenetree::cli
