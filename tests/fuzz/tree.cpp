// Tree files (scenetree/tree@1) over their scene, as one document
// {"scene": SCENE, "tree": TREE}: refused with one error line, or read and
// made a structure; a tree written reads back to the same document, and the
// scene's rays traverse it in both modes.
#include <scenetree/io/json_io.hpp>
#include <scenetree/structures/registry.hpp>

#include "fuzz_support.hpp"

using namespace scenetree;

namespace {

struct Read {
  Scene scene;
  TreeModel tree;
  Structure structure;
};

const io::json& member(const io::json& doc, const char* key) {
  if (!doc.is_object() || !doc.contains(key))
    throw InputError("t.json", "", std::string("expected an object with \"") + key + "\"");
  return doc.at(key);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::run(
      [&] {
        const io::json doc = io::parse_json(fuzz::as_text(data, size), "t.json");
        Scene scene = io::scene_from_json(member(doc, "scene"), "t.json", "/scene");
        std::vector<bool> given;
        TreeModel tree = io::tree_from_json(member(doc, "tree"), scene, "t.json", "/tree", &given);
        Structure structure = structure_from_model(tree, scene, given);
        return Read{std::move(scene), std::move(tree), std::move(structure)};
      },
      [](const Read& r) {
        const io::json written = io::tree_to_json(r.tree, r.scene);
        const TreeModel back = io::tree_from_json(
            io::parse_json(io::to_pretty_json(written), "w.json"), r.scene, "w.json");
        fuzz::expect(io::tree_to_json(back, r.scene) == written,
                     "a tree written and read back differs");
        for (const Ray& ray : r.scene.rays) {
          for (const TraversalMode mode : {TraversalMode::lecture, TraversalMode::exact}) {
            r.structure.traverse(r.scene, ray, {.mode = mode, .mailbox = false});
            r.structure.traverse(r.scene, ray, {.mode = mode, .mailbox = true});
          }
        }
      });
}
