#include <scenetree/core/error.hpp>
#include <scenetree/io/json_io.hpp>

#include "builtin_files.hpp"
#include "common.hpp"

namespace scenetree::cli {
namespace {

const BuiltinFile* find_file(std::string_view path) {
  for (const BuiltinFile& f : builtin_files())
    if (f.path == path) return &f;
  return nullptr;
}

}  // namespace

io::Exercise builtin_exercise(const std::string& id) {
  const std::string path = id + ".json";
  const BuiltinFile* file = find_file(path);
  if (!file) throw InputError(id, "", "no built-in exercise of that name");
  const std::string name = "exercises/" + path;
  io::json document = io::parse_json(std::string(file->text), name);
  // Embed the scene and the tree that the exercise names by path.
  for (const char* member : {"scene", "tree", "graph"}) {
    if (!document.contains(member) || !document[member].is_string()) continue;
    const std::string relative = document[member].get<std::string>();
    const BuiltinFile* part = find_file(relative);
    if (!part) throw InputError(name, std::string("/") + member, "no built-in file " + relative);
    document[member] = io::parse_json(std::string(part->text), "exercises/" + relative);
  }
  return io::exercise_from_json(document, name, ".");
}

}  // namespace scenetree::cli
