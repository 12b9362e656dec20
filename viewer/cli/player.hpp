// The index.html of a walkthrough: one self-contained page with every frame
// (inline SVG, in English and in Czech), the trace, and the player's script
// and style (viewer/web/, compiled in).
#pragma once

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include <scenetree/render/render.hpp>
#include <scenetree/trace/trace.hpp>

namespace scenetree::cli {

/// The player's sources (viewer/web/player.html, player.css, player.js),
/// compiled in by viewer/CMakeLists.txt.
struct WebAssets {
  std::string_view html;
  std::string_view css;
  std::string_view js;
};
const WebAssets& web_assets();

std::string html_escape(const std::string& text);

/// One step's frame as SVG text, in both caption languages.
struct PlayerFrame {
  std::string en;
  std::string cs;
};

/// The frames of the player: `written[i]` is step i's SVG file as already
/// written in `theme.language`; the other language is drawn into a scratch
/// folder in `scratch_dir` (removed again).
std::vector<PlayerFrame> player_frames(const Trace& trace, const render::Theme& theme,
                                       const std::vector<std::string>& written,
                                       const std::string& scratch_dir);

/// The whole page. `frames` holds one entry per step (fewer: the remaining
/// steps have no picture); `language` ("en" or "cs") is the language the page
/// opens in until the reader picks one.
std::string player_html(const Trace& trace, const nlohmann::json& trace_json,
                        const std::vector<PlayerFrame>& frames, const std::string& title,
                        const std::string& language);
/// The same for any trace: one caption per step (a scene graph's evaluation).
std::string player_html(const std::vector<Caption>& captions, const nlohmann::json& trace_json,
                        const std::vector<PlayerFrame>& frames, const std::string& title,
                        const std::string& language);

/// Glyph outlines shared by every frame of a page: Cairo draws text as
/// <use> of glyph definitions, the same glyphs in every frame.
struct GlyphLibrary {
  std::string defs;  ///< the definitions, with shared ids
  std::unordered_map<std::string, std::string>
      ids;  ///< a definition (id left out) -> its shared id
};

/// Makes a Cairo SVG fit for inlining into one HTML page among others: drops
/// the XML prologue, prefixes every id (and every reference to one) with
/// `prefix`, moves glyph definitions into `glyphs` (deduplicated by content,
/// referenced by their shared ids), and puts `root_attributes` on the root
/// <svg> in place of its fixed width and height.
std::string inline_svg(const std::string& svg, const std::string& prefix,
                       const std::string& root_attributes, GlyphLibrary& glyphs);

/// Frames of one trace repeat most of their drawing (the scene, the tree, the
/// labels; and the English and Czech frames of a step differ only in their
/// words). Every drawing element (a <path>, or a <g> without nested groups)
/// that appears more than once among `svgs` (made by inline_svg) and refers
/// to nothing frame-local moves, once, into `defs` with a shared id, and each
/// occurrence becomes a <use> of it. Returns the number of elements shared.
std::size_t share_repeated_elements(std::vector<std::string>& svgs, std::string& defs);

}  // namespace scenetree::cli
