#include "player.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <scenetree/io/json_io.hpp>

namespace scenetree::cli {

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::vector<PlayerFrame> player_frames(const Trace& trace, const render::Theme& theme,
                                       const std::vector<std::string>& written,
                                       const std::string& scratch_dir) {
  render::Theme other = theme;
  other.language = theme.language == "cs" ? "en" : "cs";
  const std::string scratch =
      (std::filesystem::path(scratch_dir) / ".scenetree-player-frames").string();
  struct Remove {  // the scratch folder goes, also when drawing fails
    const std::string& path;
    ~Remove() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  } remove_scratch{scratch};
  const std::vector<std::string> others = render::render_frames(trace, other, scratch);
  std::vector<PlayerFrame> frames;
  frames.reserve(written.size());
  for (std::size_t i = 0; i < written.size() && i < others.size(); ++i) {
    std::string mine = io::read_text_file(written[i]);
    std::string theirs = io::read_text_file(others[i]);
    if (theme.language == "cs")
      frames.push_back({std::move(theirs), std::move(mine)});
    else
      frames.push_back({std::move(mine), std::move(theirs)});
  }
  return frames;
}

namespace {

bool is_space(char c) {
  return c == ' ' || c == '\n' || c == '\t' || c == '\r';
}

// The value of attribute `name` in the start tag `tag` ("" when absent).
std::string attribute(std::string_view tag, std::string_view name) {
  for (std::size_t at = tag.find(name); at != std::string_view::npos; at = tag.find(name, at + 1)) {
    const std::size_t quote = at + name.size();
    if (at == 0 || !is_space(tag[at - 1]) || tag.substr(quote, 2) != "=\"") continue;
    const std::size_t end = tag.find('"', quote + 2);
    if (end == std::string_view::npos) return "";
    return std::string(tag.substr(quote + 2, end - quote - 2));
  }
  return "";
}

// `tag` without attribute `name` (and the space before it).
std::string without_attribute(std::string tag, std::string_view name) {
  for (std::size_t at = tag.find(name); at != std::string::npos; at = tag.find(name, at + 1)) {
    const std::size_t quote = at + name.size();
    if (at == 0 || !is_space(tag[at - 1]) || tag.compare(quote, 2, "=\"") != 0) continue;
    const std::size_t end = tag.find('"', quote + 2);
    if (end == std::string::npos) break;
    tag.erase(at - 1, end + 1 - (at - 1));
    break;
  }
  return tag;
}

// Glyph definitions (Cairo 1.16: <symbol id="glyph0-1">, later versions:
// <g id="glyph-0-1">) leave the frame for the shared library. A definition
// that refers to anything else stays where it is (it is only renamed).
std::string extract_glyphs(const std::string& svg, GlyphLibrary& glyphs,
                           std::map<std::string, std::string>& renamed) {
  std::string out;
  out.reserve(svg.size());
  std::size_t copied = 0;
  for (std::size_t at = svg.find(" id=\"glyph"); at != std::string::npos;
       at = svg.find(" id=\"glyph", at + 1)) {
    const std::size_t open = svg.rfind('<', at);
    if (open == std::string::npos || open < copied) continue;
    const std::size_t tag_end = svg.find('>', at);
    if (tag_end == std::string::npos) break;
    std::size_t name_end = open + 1;
    while (name_end < tag_end && !is_space(svg[name_end]) && svg[name_end] != '/') ++name_end;
    const std::string name = svg.substr(open + 1, name_end - open - 1);
    std::size_t end = tag_end + 1;  // one past the element
    if (svg[tag_end - 1] != '/') {
      const std::size_t close = svg.find("</" + name + ">", tag_end);
      if (close == std::string::npos) continue;
      end = close + name.size() + 3;
    }
    const std::string element = svg.substr(open, end - open);
    const std::string start_tag = svg.substr(open, tag_end + 1 - open);
    const std::string inner = svg.substr(tag_end + 1, end - (tag_end + 1));
    if (inner.find("<" + name) != std::string::npos || inner.find("url(") != std::string::npos ||
        inner.find("href=") != std::string::npos)
      continue;
    const std::string id = attribute(start_tag, "id");
    const std::string key = without_attribute(start_tag, "id") + inner;
    auto [slot, fresh] = glyphs.ids.try_emplace(key, "");
    if (fresh) {
      slot->second = "sg" + std::to_string(glyphs.ids.size());
      glyphs.defs += element.substr(0, at - open) + " id=\"" + slot->second + "\"" +
                     element.substr(at - open + 5 + id.size() + 1) + "\n";
    }
    renamed[id] = slot->second;
    out.append(svg, copied, open - copied);
    copied = end;
    while (copied < svg.size() && svg[copied] == '\n') ++copied;
    at = end - 1;
  }
  out.append(svg, copied, std::string::npos);
  return out;
}

// Every id="X" becomes id="PREFIX-X"; every reference (href="#X",
// xlink:href="#X", url(#X)) follows it, or points to the shared glyph.
std::string rename_ids(const std::string& svg, const std::string& prefix,
                       const std::map<std::string, std::string>& renamed) {
  std::string out;
  out.reserve(svg.size() + svg.size() / 16);
  auto target = [&](const std::string& id) {
    const auto found = renamed.find(id);
    return found != renamed.end() ? found->second : prefix + id;
  };
  std::size_t i = 0;
  while (i < svg.size()) {
    if (svg.compare(i, 4, "id=\"") == 0 && i > 0 && is_space(svg[i - 1])) {
      const std::size_t end = svg.find('"', i + 4);
      if (end == std::string::npos) break;
      out += "id=\"" + prefix + svg.substr(i + 4, end - i - 4) + "\"";
      i = end + 1;
    } else if (svg.compare(i, 7, "href=\"#") == 0) {
      const std::size_t end = svg.find('"', i + 7);
      if (end == std::string::npos) break;
      out += "href=\"#" + target(svg.substr(i + 7, end - i - 7)) + "\"";
      i = end + 1;
    } else if (svg.compare(i, 5, "url(#") == 0) {
      const std::size_t end = svg.find(')', i + 5);
      if (end == std::string::npos) break;
      out += "url(#" + target(svg.substr(i + 5, end - i - 5)) + ")";
      i = end + 1;
    } else {
      out += svg[i++];
    }
  }
  out.append(svg, i, std::string::npos);
  return out;
}

std::string fill_template(std::string_view text, const std::map<std::string, std::string>& values) {
  std::string out;
  std::size_t i = 0;
  for (;;) {
    const std::size_t open = text.find("{{", i);
    const std::size_t close = open == std::string_view::npos ? open : text.find("}}", open + 2);
    if (close == std::string_view::npos) break;
    const auto value = values.find(std::string(text.substr(open + 2, close - open - 2)));
    if (value == values.end()) {
      out.append(text.substr(i, open + 2 - i));
      i = open + 2;
      continue;
    }
    out.append(text.substr(i, open - i));
    out += value->second;
    i = close + 2;
  }
  out.append(text.substr(i));
  return out;
}

// Text that goes inside <script> or <style> must not close the element.
std::string checked_raw_text(std::string_view text, std::string_view element) {
  if (text.find("</" + std::string(element)) != std::string_view::npos)
    throw std::logic_error("viewer/web: </" + std::string(element) + " inside the " +
                           std::string(element));
  return std::string(text);
}

std::string step_heading(const std::string& lang, std::size_t n, std::size_t total) {
  return std::string(lang == "cs" ? "Krok " : "Step ") + std::to_string(n) + " / " +
         std::to_string(total);
}

}  // namespace

std::string inline_svg(const std::string& svg, const std::string& prefix,
                       const std::string& root_attributes, GlyphLibrary& glyphs) {
  const std::size_t root = svg.find("<svg");
  if (root == std::string::npos) return "";
  std::map<std::string, std::string> renamed;
  const std::string body = extract_glyphs(svg.substr(root), glyphs, renamed);
  std::string out = rename_ids(body, prefix, renamed);
  const std::size_t tag_end = out.find('>');
  std::string tag = out.substr(0, tag_end);
  tag = without_attribute(without_attribute(tag, "width"), "height");
  if (!root_attributes.empty()) tag += " " + root_attributes;
  out.replace(0, tag_end, tag);
  while (!out.empty() && is_space(out.back())) out.pop_back();
  return out;
}

namespace {

// Where element candidates may be looked for: the drawing after the frame's
// definitions (clip paths, masks and patterns stay as they are).
std::size_t drawing_start(const std::string& svg) {
  const std::size_t defs = svg.rfind("</defs>");
  return defs == std::string::npos ? 0 : defs + 7;
}

// The element starting at `at` when it is a candidate for sharing: a <path/>,
// or a <g>...</g> without nested groups; its end, or npos.
std::size_t candidate_end(const std::string& svg, std::size_t at) {
  if (svg.compare(at, 6, "<path ") == 0) {
    const std::size_t close = svg.find('>', at);
    if (close == std::string::npos || svg[close - 1] != '/') return std::string::npos;
    return close + 1;
  }
  if (svg.compare(at, 3, "<g ") == 0 || svg.compare(at, 3, "<g>") == 0) {
    const std::size_t open_end = svg.find('>', at);
    if (open_end == std::string::npos || svg[open_end - 1] == '/') return std::string::npos;
    const std::size_t close = svg.find("</g>", open_end);
    if (close == std::string::npos) return std::string::npos;
    const std::size_t nested = svg.find("<g", open_end);
    if (nested < close) return std::string::npos;
    return close + 4;
  }
  return std::string::npos;
}

constexpr std::size_t kMinShared = 64;  // a <use> costs about 25 bytes

bool shareable(std::string_view element) {
  return element.size() >= kMinShared && element.find(" id=\"") == std::string_view::npos &&
         element.find("url(#") == std::string_view::npos;
}

template <class Visit>
void for_each_candidate(const std::string& svg, Visit&& visit) {
  for (std::size_t at = svg.find('<', drawing_start(svg)); at != std::string::npos;
       at = svg.find('<', at + 1)) {
    const std::size_t end = candidate_end(svg, at);
    if (end == std::string::npos) continue;
    if (shareable(std::string_view(svg).substr(at, end - at)) && visit(at, end)) at = end - 1;
  }
}

}  // namespace

std::size_t share_repeated_elements(std::vector<std::string>& svgs, std::string& defs) {
  std::unordered_map<std::string_view, std::size_t> count;
  for (const std::string& svg : svgs) {
    for_each_candidate(svg, [&](std::size_t at, std::size_t end) {
      ++count[std::string_view(svg).substr(at, end - at)];
      return false;  // also count the paths inside a group
    });
  }
  std::unordered_map<std::string, std::string> shared;
  std::vector<std::string> out(svgs.size());
  for (std::size_t k = 0; k < svgs.size(); ++k) {
    const std::string& svg = svgs[k];
    std::string& result = out[k];
    result.reserve(svg.size() / 2);
    std::size_t copied = 0;
    for_each_candidate(svg, [&](std::size_t at, std::size_t end) {
      const std::string_view element = std::string_view(svg).substr(at, end - at);
      if (count[element] < 2) return false;
      auto [slot, fresh] = shared.try_emplace(std::string(element), "");
      if (fresh) {
        slot->second = "se" + std::to_string(shared.size());
        const std::size_t name_end = element.find_first_of(" >");
        defs += std::string(element.substr(0, name_end)) + " id=\"" + slot->second + "\"" +
                std::string(element.substr(name_end)) + "\n";
      }
      result.append(svg, copied, at - copied);
      result += "<use xlink:href=\"#" + slot->second + "\"/>";
      copied = end;
      return true;
    });
    result.append(svg, copied, std::string::npos);
  }
  svgs = std::move(out);
  return shared.size();
}

std::string player_html(const Trace& trace, const nlohmann::json& trace_json,
                        const std::vector<PlayerFrame>& frames, const std::string& title,
                        const std::string& language) {
  std::vector<Caption> captions;
  captions.reserve(trace.steps.size());
  for (const TraceStep& step : trace.steps) captions.push_back(step.caption);
  return player_html(captions, trace_json, frames, title, language);
}

std::string player_html(const std::vector<Caption>& captions, const nlohmann::json& trace_json,
                        const std::vector<PlayerFrame>& frames, const std::string& title,
                        const std::string& language) {
  const std::string lang = language == "cs" ? "cs" : "en";
  const std::size_t total = captions.size();
  // Every frame in both languages, inline; glyphs and repeated drawing shared.
  GlyphLibrary glyphs;
  std::vector<std::string> svgs;
  const std::size_t pictured = std::min(frames.size(), total);
  for (std::size_t i = 0; i < pictured; ++i) {
    const std::string number = std::to_string(i + 1);
    for (const char* lang_code : {"en", "cs"}) {
      const std::string code = lang_code;
      const std::string attributes = "class=\"frame-svg\" data-lang=\"" + code + "\" lang=\"" +
                                     code + "\" role=\"img\" focusable=\"false\" aria-label=\"" +
                                     html_escape(step_heading(code, i + 1, total)) + "\"";
      svgs.push_back(inline_svg(code == "en" ? frames[i].en : frames[i].cs,
                                "f" + number + code + "-", attributes, glyphs));
    }
  }
  std::string defs = glyphs.defs;
  share_repeated_elements(svgs, defs);

  std::string figures;
  for (std::size_t i = 0; i < total; ++i) {
    const std::size_t n = i + 1;
    const Caption& caption = captions[i];
    const std::string number = std::to_string(n);
    figures +=
        "<figure class=\"frame\" id=\"frame-" + number + "\" data-step=\"" + number + "\">\n";
    if (i < pictured)
      figures += "<div class=\"pictures\">\n" + svgs[2 * i] + "\n" + svgs[2 * i + 1] + "\n</div>\n";
    figures += "<figcaption>\n<p class=\"frame-heading\"><span data-lang=\"en\" lang=\"en\">" +
               step_heading("en", n, total) + "</span><span data-lang=\"cs\" lang=\"cs\">" +
               step_heading("cs", n, total) +
               "</span></p>\n<p class=\"frame-caption\" data-lang=\"en\" lang=\"en\">" +
               html_escape(caption.en) +
               "</p>\n<p class=\"frame-caption\" data-lang=\"cs\" lang=\"cs\">" +
               html_escape(caption.cs.empty() ? caption.en : caption.cs) +
               "</p>\n<div class=\"facts\"></div>\n</figcaption>\n</figure>\n";
  }
  const std::string library =
      "<svg class=\"glyph-library\" xmlns=\"http://www.w3.org/2000/svg\" "
      "xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"0\" height=\"0\" aria-hidden=\"true\" "
      "focusable=\"false\"><defs>\n" +
      defs + "</defs></svg>";

  // JSON can hold "<" only inside strings, where \u003c means the same: so
  // neither "</script" nor "<!--" can appear in the element.
  std::string data = trace_json.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string escaped;
  escaped.reserve(data.size());
  for (const char c : data) {
    if (c == '<')
      escaped += "\\u003c";
    else
      escaped += c;
  }

  const WebAssets& web = web_assets();
  return fill_template(web.html, {{"lang", lang},
                                  {"title", html_escape(title)},
                                  {"style", checked_raw_text(web.css, "style")},
                                  {"script", checked_raw_text(web.js, "script")},
                                  {"glyphs", library},
                                  {"frames", figures},
                                  {"trace", escaped}});
}

}  // namespace scenetree::cli
