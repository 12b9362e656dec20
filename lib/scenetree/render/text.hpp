// Internal to the renderer, free of Cairo and Pango (so that tests can use
// it): colours and the text helpers shared by the panels.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>

#include <scenetree/render/drawing.hpp>
#include <scenetree/render/render.hpp>
#include <scenetree/trace/captions.hpp>

namespace scenetree::render::detail {

/// "#rrggbb" to RGB in [0, 1]; anything else gives black (themes are
/// validated when loaded, so this only guards hand-made Theme values).
Rgb parse_color(const std::string& hex);
/// Mixes `a` towards `b` by `f` in [0, 1].
Rgb mix(Rgb a, Rgb b, double f);

/// Escapes text for Pango markup, and writes the lecture's points P_N, P_F,
/// P_1, ... with real subscripts.
std::string caption_markup(const std::string& text);
/// Escapes text for Pango markup only.
std::string escape_markup(const std::string& text);
/// Replaces invalid UTF-8 so that Pango never complains.
std::string valid_utf8(const std::string& text);

/// A label's type size: `factor` times the theme's base size, but never below
/// the size legible at projector width (render::minimum_text_size).
inline double legible_size(const Theme& theme, double factor) {
  return std::max(theme.font_size * factor, minimum_text_size(theme.width));
}

/// The English or the Czech string, by the theme's language.
inline const char* tr(const Theme& theme, const char* en, const char* cs) {
  return theme.language == "cs" ? cs : en;
}

/// A ray parameter for labels, always 2 decimals: "4.20", in Czech "4,20"
/// (captions::number; "∞" for an infinity). Every number on a figure goes
/// through this or captions::number / captions::short_number with the
/// theme's language, so that a Czech figure has decimal commas throughout.
std::string format_number(double value, bool czech = false);

/// How many shapes a scene-graph evaluation drew, singular and plural:
/// "1 shape drawn", "3 shapes drawn"; "1 vykreslená geometrie", "2 vykreslené
/// geometrie", "5 vykreslených geometrií" (the scene graph's "geometrie").
std::string shapes_drawn_text(std::size_t count, bool czech);

}  // namespace scenetree::render::detail
