// Captions in English and Czech, in the lecture's words: the numbers and
// names they share (t with two decimals, Czech with a decimal comma). Every
// number a person reads (captions, figures, feedback, the command's stats)
// goes through number() or short_number(); files that programs read keep
// their full precision instead.
#pragma once

#include <string>

#include <scenetree/core/geometry.hpp>

namespace scenetree::captions {

/// "4.20" (en) or "4,20" (cs): always `decimals` decimals, no "-0.00".
std::string number(double value, bool czech, int decimals = 2);
/// At most `decimals` decimals, trailing zeros dropped, no "-0": "2", "7.5",
/// "358.55" (en) or "7,5" (cs); "∞" and "-∞" for infinities.
std::string short_number(double value, bool czech, int decimals = 2);
/// Every digit the number needs to read back the same ("3.3333333333333335",
/// "7.5"), for feedback that quotes a student's exact value; "7,5" in Czech.
std::string full_number(double value, bool czech);
/// "(10.20, 3.10)" or "[10,20; 3,10]".
std::string point(Vec2 p, bool czech);
/// "(9.3, 0)" or "[9,3; 0]": the coordinates as short_number writes them.
std::string short_point(Vec2 p, bool czech);
/// What separates two numbers of a list or a point: ", " (en), "; " (cs,
/// where the comma is the decimal mark).
inline const char* list_separator(bool czech) {
  return czech ? "; " : ", ";
}
/// "node 2" / "uzel 2" for inner nodes, "leaf A" / "list A" for leaves.
std::string node_name(const std::string& label, bool leaf, bool czech);
/// The same in the Czech instrumental case: "uzlem 2", "listem A"
/// ("pokračujeme uzlem 2").
std::string node_name_instrumental(const std::string& label, bool leaf);
/// P with the node's label as subscript, written "P_2".
inline std::string split_point(const std::string& label) {
  return "P_" + label;
}

}  // namespace scenetree::captions
