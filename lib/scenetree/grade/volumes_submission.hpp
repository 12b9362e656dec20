// The bounding-volume part of a submission (docs/notation.md, "Bounding
// volumes"): the lines "circle C center X, Y radius R", "aabb C ...", "obb C
// ...", "kdop C ...", "hull C ...", "tightest C ...", "node PATH ...", "leaf
// PATH ..." and "children MIN-MAX", and the members "volumes", "hierarchy"
// and "children" of a JSON submission. submission.cpp hands them here.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include <scenetree/grade/submission.hpp>
#include <scenetree/io/json_reader.hpp>

namespace scenetree::grade {

/// True for the first words of the lines read by read_volume_line.
bool is_volume_keyword(const std::string& word);

/// Reads one line [begin, end) of `text` into `sub`; errors are InputError
/// with the line and column.
void read_volume_line(const std::string& text, std::size_t begin, std::size_t end,
                      const std::string& file, Submission& sub);

/// The JSON members: "volumes" (an array of objects with "object" and the
/// volumes), "hierarchy" (an array of nodes) and "children" ([MIN, MAX]).
void read_volumes_json(const io::Reader& at, Submission& sub);
void read_hierarchy_json(const io::Reader& at, Submission& sub);
void read_children_json(const io::Reader& at, Submission& sub);

/// Writing them back.
void volumes_to_json(const Submission& sub, nlohmann::ordered_json& out);
std::string volumes_to_text(const Submission& sub);

/// "root", "0", "0.2", ...
std::string path_text(const std::vector<int>& path);

}  // namespace scenetree::grade
