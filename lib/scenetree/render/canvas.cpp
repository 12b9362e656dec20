#include <scenetree/render/canvas.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace scenetree::render::detail {

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_alnum(char c) {
  return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

void append_escaped(std::string& out, char c) {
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
      out += "&apos;";
      break;
    default:
      out += c;
  }
}

}  // namespace

Rgb parse_color(const std::string& hex) {
  if (hex.size() != 7 || hex[0] != '#') return {};
  double channel[3];
  for (int i = 0; i < 3; ++i) {
    const int hi = hex_digit(hex[1 + 2 * i]);
    const int lo = hex_digit(hex[2 + 2 * i]);
    if (hi < 0 || lo < 0) return {};
    channel[i] = (hi * 16 + lo) / 255.0;
  }
  return {channel[0], channel[1], channel[2]};
}

Rgb mix(Rgb a, Rgb b, double f) {
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f};
}

std::string valid_utf8(const std::string& text) {
  // As GLib's g_utf8_make_valid: each byte that does not start a valid,
  // shortest-form sequence (U+0000 included) becomes U+FFFD.
  std::string out;
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  std::size_t i = 0;
  bool changed = false;
  while (i < text.size()) {
    const unsigned char c = byte(i);
    std::size_t length = 0;
    std::uint32_t code = 0;
    std::uint32_t least = 0;
    if (c >= 0x01 && c < 0x80) {
      length = 1;
      code = c;
    } else if (c >= 0xC2 && c < 0xE0) {
      length = 2;
      code = c & 0x1F;
      least = 0x80;
    } else if (c >= 0xE0 && c < 0xF0) {
      length = 3;
      code = c & 0x0F;
      least = 0x800;
    } else if (c >= 0xF0 && c < 0xF5) {
      length = 4;
      code = c & 0x07;
      least = 0x10000;
    }
    bool valid = length > 0 && i + length <= text.size();
    for (std::size_t k = 1; valid && k < length; ++k) {
      if ((byte(i + k) & 0xC0) != 0x80) valid = false;
      code = (code << 6) | (byte(i + k) & 0x3F);
    }
    if (valid && length > 1)
      valid = code >= least && code <= 0x10FFFF && !(code >= 0xD800 && code <= 0xDFFF);
    if (valid) {
      if (changed) out.append(text, i, length);
      i += length;
      continue;
    }
    if (!changed) {
      out.assign(text, 0, i);
      changed = true;
    }
    out += "\xEF\xBF\xBD";
    ++i;
  }
  return changed ? out : text;
}

std::string escape_markup(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : valid_utf8(text)) append_escaped(out, c);
  return out;
}

std::string caption_markup(const std::string& text) {
  // The captions write the lecture's points as P_N, P_F, P_2: a capital P
  // standing alone, an underscore, then letters or digits.
  const std::string plain = valid_utf8(text);
  std::string out;
  std::size_t i = 0;
  while (i < plain.size()) {
    const bool starts_word = i == 0 || !(is_alnum(plain[i - 1]) || plain[i - 1] == '_');
    if (starts_word && plain[i] == 'P' && i + 2 < plain.size() && plain[i + 1] == '_' &&
        is_alnum(plain[i + 2])) {
      std::size_t end = i + 2;
      while (end < plain.size() && is_alnum(plain[end])) ++end;
      out += "P<sub>" + escape_markup(plain.substr(i + 2, end - i - 2)) + "</sub>";
      i = end;
      continue;
    }
    // "t = 4.20" never breaks across lines.
    if (plain.compare(i, 4, "t = ") == 0 && (i == 0 || !is_alnum(plain[i - 1]))) {
      out += "t\u00A0=\u00A0";
      i += 4;
      continue;
    }
    append_escaped(out, plain[i]);
    ++i;
  }
  return out;
}

std::string format_number(double value, bool czech) {
  if (!std::isfinite(value)) return value > 0 ? "\xE2\x88\x9E" : "-\xE2\x88\x9E";
  return captions::number(value, czech);
}

// ---------------------------------------------------------------------------
// Canvas

void Canvas::fill_box(const Box& box, Rgb c, double alpha) const {
  pen_->rectangle(box.x, box.y, box.w, box.h);
  set_color(c, alpha);
  pen_->fill();
}

void Canvas::rule(double x0, double y0, double x1, double y1, double grey) const {
  pen_->move_to(x0, y0);
  pen_->line_to(x1, y1);
  pen_->set_color({grey, grey, grey});
  pen_->set_line_width(0.8);
  pen_->stroke();
}

void Canvas::stroke_box(const Box& box, Rgb c, double line_width) const {
  pen_->rectangle(box.x, box.y, box.w, box.h);
  set_color(c);
  pen_->set_line_width(line_width);
  pen_->stroke();
}

void Canvas::rounded_box_path(const Box& box, double radius) const {
  const double r = std::max(0.0, std::min({radius, box.w / 2, box.h / 2}));
  const double pi = std::numbers::pi;
  pen_->new_sub_path();
  pen_->arc(box.right() - r, box.y + r, r, -pi / 2, 0);
  pen_->arc(box.right() - r, box.bottom() - r, r, 0, pi / 2);
  pen_->arc(box.x + r, box.bottom() - r, r, pi / 2, pi);
  pen_->arc(box.x + r, box.y + r, r, pi, 3 * pi / 2);
  pen_->close_path();
}

Box Canvas::measure(const std::string& markup, const TextStyle& style) const {
  return pen_->measurer().measure(valid_utf8(markup), style);
}

Box Canvas::draw_text(const std::string& markup, const TextStyle& style, double x, double y,
                      double ax, double ay) const {
  const std::string text = valid_utf8(markup);
  const Box size = pen_->measurer().measure(text, style);
  const Box box{x - ax * size.w, y - ay * size.h, size.w, size.h};
  pen_->text(text, style, box);
  return box;
}

double frame_margin(const Theme& theme) {
  return std::clamp(std::min(theme.width, theme.height) * 0.025, 6.0, 24.0);
}

TextStyle frame_header_style(const Theme& theme) {
  TextStyle style;
  style.size = theme.font_size * 1.1;
  style.color = parse_color(theme.text);
  return style;
}

CaptionFit fit_captions(const Canvas& canvas, const std::vector<std::string>& markups,
                        double start_size, double width, double frame_height, double share,
                        double max_share) {
  TextStyle style;
  style.wrap_width = width;
  double size = start_size;
  double height = 0;
  for (; size >= 9; size -= 1) {
    style.size = size;
    height = canvas.measure("X", style).h;
    for (const std::string& markup : markups)
      height = std::max(height, canvas.measure(markup, style).h);
    if (height <= frame_height * share) break;
  }
  return {std::max(9.0, size), std::min(height, frame_height * max_share)};
}

}  // namespace scenetree::render::detail
