#include <scenetree/trace/captions.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include <scenetree/core/portability.hpp>

namespace scenetree::captions {

std::string number(double value, bool czech, int decimals) {
  if (value == 0) value = 0;  // no "-0.00"
  decimals = std::clamp(decimals, 0, 12);
  char buffer[400];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text = buffer;
  if (text.starts_with('-') && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  if (czech)
    for (char& c : text)
      if (c == '.') c = ',';
  return text;
}

std::string short_number(double value, bool czech, int decimals) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "\xE2\x88\x9E" : "-\xE2\x88\x9E";  // ∞
  decimals = std::clamp(decimals, 0, 12);
  // Halves away from zero (0.125 -> 0.13), as std::round does, before printf.
  const double scale = std::pow(10.0, decimals);
  if (std::fabs(value) * scale < 1e15) value = std::round(value * scale) / scale;
  char buffer[400];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text = buffer;
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  if (text == "-0") text = "0";
  if (czech)
    for (char& c : text)
      if (c == '.') c = ',';
  return text;
}

std::string full_number(double value, bool czech) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "\xE2\x88\x9E" : "-\xE2\x88\x9E";
  std::string text = shortest_number(value);
  if (czech)
    for (char& c : text)
      if (c == '.') c = ',';
  return text;
}

std::string short_point(Vec2 p, bool czech) {
  std::string out(1, czech ? '[' : '(');
  out += short_number(p.x, czech);
  out += list_separator(czech);
  out += short_number(p.y, czech);
  out += czech ? ']' : ')';
  return out;
}

std::string point(Vec2 p, bool czech) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "(" + string.
  std::string out(1, czech ? '[' : '(');
  out += number(p.x, czech);
  out += czech ? "; " : ", ";
  out += number(p.y, czech);
  out += czech ? ']' : ')';
  return out;
}

std::string node_name(const std::string& label, bool leaf, bool czech) {
  if (leaf) return (czech ? "list " : "leaf ") + label;
  return (czech ? "uzel " : "node ") + label;
}

std::string node_name_instrumental(const std::string& label, bool leaf) {
  return (leaf ? "listem " : "uzlem ") + label;
}

}  // namespace scenetree::captions
