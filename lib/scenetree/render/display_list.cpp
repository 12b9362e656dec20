#include <scenetree/render/display_list.hpp>
#include <scenetree/render/render.hpp>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <utility>

namespace scenetree::render {

namespace {

// DejaVu Sans: the average advance of running text, in ems (its line
// height is render::kLineHeight).
constexpr double kAverageAdvance = 0.58;
constexpr double kBoldWidening = 1.08;

// The characters of a markup text with their relative sizes (1 or the
// subscript's 0.7), tags dropped and entities decoded to one character.
struct Glyph {
  bool space = false;
  bool newline = false;
  double scale = 1;
};

std::vector<Glyph> glyphs_of(const std::string& markup) {
  std::vector<Glyph> out;
  int small = 0;  // depth of <sub> and of spans that shrink
  std::vector<bool> span_shrinks;
  for (std::size_t i = 0; i < markup.size();) {
    const char c = markup[i];
    if (c == '<') {
      const std::size_t end = markup.find('>', i);
      if (end == std::string::npos) break;
      const std::string tag = markup.substr(i + 1, end - i - 1);
      if (tag == "sub" || tag == "sup" || tag == "small") {
        ++small;
      } else if (tag == "/sub" || tag == "/sup" || tag == "/small") {
        small = std::max(0, small - 1);
      } else if (tag.rfind("span", 0) == 0) {
        const bool shrinks = tag.find("size=\"") != std::string::npos;
        span_shrinks.push_back(shrinks);
        small += shrinks;
      } else if (tag == "/span" && !span_shrinks.empty()) {
        small -= span_shrinks.back();
        span_shrinks.pop_back();
      }
      i = end + 1;
      continue;
    }
    Glyph g;
    g.scale = small > 0 ? 0.7 : 1;
    if (c == '&') {
      const std::size_t end = markup.find(';', i);
      i = end == std::string::npos ? i + 1 : end + 1;
    } else {
      g.space = c == ' ';
      g.newline = c == '\n';
      // One glyph per UTF-8 sequence: skip the continuation bytes.
      ++i;
      while (i < markup.size() && (static_cast<unsigned char>(markup[i]) & 0xC0) == 0x80) ++i;
    }
    out.push_back(g);
  }
  return out;
}

const char* cap_name(LineCap cap) {
  return cap == LineCap::butt ? "butt" : cap == LineCap::round ? "round" : "square";
}
const char* join_name(LineJoin join) {
  return join == LineJoin::miter ? "miter" : join == LineJoin::round ? "round" : "bevel";
}

// The display list's JSON text, written as it goes: a frame of 1,000 bodies
// has some 12,000 operations, and building a JSON value of them first took
// more time than drawing them. The text is that of nlohmann's dump(): its
// own shortest round-trip numbers (non-finite ones as null), its escapes.
class JsonText {
 public:
  std::string text;
  int significant_digits = 0;  ///< 0: every number at full precision

  void raw(std::string_view s) { text += s; }
  void number(double v) {
    if (!std::isfinite(v)) {
      text += "null";
      return;
    }
    if (significant_digits > 0 && v != 0) v = rounded(v);
    char buffer[64];
    const char* end = nlohmann::detail::to_chars(buffer, buffer + sizeof buffer, v);
    text.append(buffer, static_cast<std::size_t>(end - buffer));
  }
  // `v` to `significant_digits` digits: the nearest double to the decimal
  // (the powers of ten up to 1e22 are exact doubles); beyond them as it is.
  double rounded(double v) const {
    static constexpr double kPowers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                         1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                         1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const int exponent = static_cast<int>(std::floor(std::log10(std::abs(v))));
    const int places = significant_digits - 1 - exponent;
    if (places >= 0 && places <= 22) return std::round(v * kPowers[places]) / kPowers[places];
    if (places < 0 && -places <= 22) return std::round(v / kPowers[-places]) * kPowers[-places];
    return v;
  }
  void numbers(const double* v, int count) {
    text += '[';
    for (int i = 0; i < count; ++i) {
      if (i) text += ',';
      number(v[i]);
    }
    text += ']';
  }
  void string(std::string_view s) {
    text += '"';
    for (std::size_t i = 0; i < s.size();) {
      const auto c = static_cast<unsigned char>(s[i]);
      if (c >= 0x80) {
        const std::size_t n = utf8_length(s, i);
        if (n == 0) {
          text += "\xEF\xBF\xBD";  // a byte that is not UTF-8: U+FFFD, as dump() would throw
          ++i;
        } else {
          text.append(s.substr(i, n));
          i += n;
        }
        continue;
      }
      switch (c) {
        case '"':
          text += "\\\"";
          break;
        case '\\':
          text += "\\\\";
          break;
        case '\b':
          text += "\\b";
          break;
        case '\f':
          text += "\\f";
          break;
        case '\n':
          text += "\\n";
          break;
        case '\r':
          text += "\\r";
          break;
        case '\t':
          text += "\\t";
          break;
        default:
          if (c < 0x20) {
            static constexpr char kHex[] = "0123456789abcdef";
            text += "\\u00";
            text += kHex[c >> 4];
            text += kHex[c & 15];
          } else {
            text += static_cast<char>(c);
          }
      }
      ++i;
    }
    text += '"';
  }
  // Every op is an object whose first member is "op"; the others follow it.
  void begin_op(const char* name) {
    text += "{\"op\":\"";
    text += name;
    text += '"';
  }
  void key(const char* name) {
    text += ",\"";
    text += name;
    text += "\":";
  }

 private:
  // The length of the UTF-8 sequence at `i`, or 0 when it is not one.
  static std::size_t utf8_length(std::string_view s, std::size_t i) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c >= 0xF0 && c <= 0xF4   ? 4
                          : c >= 0xE0              ? 3
                          : c >= 0xC2 && c <= 0xDF ? 2
                                                   : 0;
    if (n == 0 || i + n > s.size()) return 0;
    for (std::size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
    const auto c1 = static_cast<unsigned char>(s[i + 1]);
    if ((c == 0xE0 && c1 < 0xA0) || (c == 0xED && c1 > 0x9F) || (c == 0xF0 && c1 < 0x90) ||
        (c == 0xF4 && c1 > 0x8F))
      return 0;  // overlong, a surrogate, or beyond U+10FFFF
    return n;
  }
};

int segment_numbers(char verb) {
  return verb == 'M' || verb == 'L' ? 2 : verb == 'C' ? 6 : verb == 'A' ? 5 : verb == 'R' ? 4 : 0;
}

void write_op(JsonText& w, const DrawOp& op) {
  const double* v = op.v.data();
  switch (op.kind) {
    case DrawOp::Kind::path:
      w.begin_op("path");
      w.key("d");
      w.raw("[");
      for (std::size_t i = 0; i < op.path.size(); ++i) {
        const PathSegment& s = op.path[i];
        w.raw(i ? ",[\"" : "[\"");
        w.raw(std::string_view(&s.verb, 1));
        w.raw("\"");
        for (int k = 0; k < segment_numbers(s.verb); ++k) {
          w.raw(",");
          w.number(s.v[static_cast<std::size_t>(k)]);
        }
        w.raw("]");
      }
      w.raw("]");
      break;
    case DrawOp::Kind::color:
      w.begin_op("color");
      w.key("rgba");
      w.numbers(v, 4);
      break;
    case DrawOp::Kind::line_width:
      w.begin_op("line_width");
      w.key("width");
      w.number(v[0]);
      break;
    case DrawOp::Kind::dash:
      w.begin_op("dash");
      w.key("dashes");
      w.numbers(op.dashes.data(), static_cast<int>(op.dashes.size()));
      w.key("offset");
      w.number(v[0]);
      break;
    case DrawOp::Kind::line_cap:
      w.begin_op("line_cap");
      w.key("cap");
      w.string(cap_name(static_cast<LineCap>(v[0])));
      break;
    case DrawOp::Kind::line_join:
      w.begin_op("line_join");
      w.key("join");
      w.string(join_name(static_cast<LineJoin>(v[0])));
      break;
    case DrawOp::Kind::translate:
      w.begin_op("translate");
      w.key("by");
      w.numbers(v, 2);
      break;
    case DrawOp::Kind::scale:
      w.begin_op("scale");
      w.key("by");
      w.numbers(v, 2);
      break;
    case DrawOp::Kind::rotate:
      w.begin_op("rotate");
      w.key("radians");
      w.number(v[0]);
      break;
    case DrawOp::Kind::transform:
      w.begin_op("transform");
      w.key("matrix");
      w.numbers(v, 6);
      break;
    case DrawOp::Kind::save:
      w.begin_op("save");
      break;
    case DrawOp::Kind::restore:
      w.begin_op("restore");
      break;
    case DrawOp::Kind::fill:
    case DrawOp::Kind::fill_preserve:
      w.begin_op("fill");
      if (op.kind == DrawOp::Kind::fill_preserve) w.raw(",\"preserve\":true");
      break;
    case DrawOp::Kind::stroke:
    case DrawOp::Kind::stroke_preserve:
      w.begin_op("stroke");
      if (op.kind == DrawOp::Kind::stroke_preserve) w.raw(",\"preserve\":true");
      break;
    case DrawOp::Kind::clip:
      w.begin_op("clip");
      break;
    case DrawOp::Kind::text: {
      w.begin_op("text");
      w.key("markup");
      w.string(op.text);
      const double box[] = {op.box.x, op.box.y, op.box.w, op.box.h};
      w.key("box");
      w.numbers(box, 4);
      w.key("size");
      w.number(op.style.size);
      if (op.style.bold) w.raw(",\"bold\":true");
      if (op.style.italic) w.raw(",\"italic\":true");
      const double rgba[] = {op.style.color.r, op.style.color.g, op.style.color.b, op.style.alpha};
      w.key("rgba");
      w.numbers(rgba, 4);
      if (op.style.wrap_width > 0) {
        w.key("wrap");
        w.number(op.style.wrap_width);
      }
      if (op.style.align != 0)
        w.raw(op.style.align == 1 ? ",\"align\":\"center\"" : ",\"align\":\"right\"");
      if (op.style.halo) w.raw(",\"halo\":true");
      break;
    }
    case DrawOp::Kind::begin_group:
      w.begin_op("group");
      w.key("id");
      w.string(op.text);
      break;
    case DrawOp::Kind::end_group:
      w.begin_op("end_group");
      break;
  }
  w.raw("}");
}

}  // namespace

Box ApproximateTextMeasurer::measure(const std::string& markup, const TextStyle& style) const {
  const double size = std::max(1.0, style.size);
  const double advance = size * kAverageAdvance * (style.bold ? kBoldWidening : 1);
  const std::vector<Glyph> glyphs = glyphs_of(markup);
  double widest = 0;
  double line = 0;
  int lines = 1;
  // Greedy wrapping at spaces: a word that does not fit starts a new line.
  double word = 0;
  auto end_word = [&] {
    if (style.wrap_width > 0 && line > 0 && line + word > style.wrap_width) {
      widest = std::max(widest, line);
      ++lines;
      line = 0;
    }
    line += word;
    word = 0;
  };
  for (const Glyph& g : glyphs) {
    if (g.newline) {
      end_word();
      widest = std::max(widest, line);
      ++lines;
      line = 0;
      continue;
    }
    word += advance * g.scale;
    if (g.space) end_word();
  }
  end_word();
  widest = std::max(widest, line);
  const double w = style.wrap_width > 0 ? style.wrap_width : widest;
  return {0, 0, w, lines * size * kLineHeight};
}

DisplayList::DisplayList(double width, double height, std::string font,
                         const TextMeasurer& measurer)
    : width_(width), height_(height), font_(std::move(font)), measurer_(&measurer) {
  pages_.emplace_back();
}

DrawOp& DisplayList::op(DrawOp::Kind kind) {
  DrawOp& added = pages_.back().ops.emplace_back();
  added.kind = kind;
  return added;
}

void DisplayList::segment(char verb, std::array<double, 6> v) {
  std::vector<DrawOp>& ops = pages_.back().ops;
  if (ops.empty() || ops.back().kind != DrawOp::Kind::path) op(DrawOp::Kind::path);
  ops.back().path.push_back({verb, v});
}

void DisplayList::next_page() {
  pages_.emplace_back();
}

void DisplayList::move_to(double x, double y) {
  segment('M', {x, y});
}
void DisplayList::line_to(double x, double y) {
  segment('L', {x, y});
}
void DisplayList::curve_to(double x1, double y1, double x2, double y2, double x3, double y3) {
  segment('C', {x1, y1, x2, y2, x3, y3});
}
void DisplayList::arc(double cx, double cy, double radius, double a0, double a1) {
  segment('A', {cx, cy, radius, a0, a1});
}
void DisplayList::rectangle(double x, double y, double w, double h) {
  segment('R', {x, y, w, h});
}
void DisplayList::close_path() {
  segment('Z', {});
}
void DisplayList::new_sub_path() {
  segment('N', {});
}

void DisplayList::save() {
  op(DrawOp::Kind::save);
}
void DisplayList::restore() {
  op(DrawOp::Kind::restore);
}
void DisplayList::set_color(Rgb color, double alpha) {
  op(DrawOp::Kind::color).v = {color.r, color.g, color.b, alpha};
}
void DisplayList::set_line_width(double width) {
  op(DrawOp::Kind::line_width).v[0] = width;
}
void DisplayList::set_dash(std::span<const double> dashes, double offset) {
  DrawOp& added = op(DrawOp::Kind::dash);
  added.dashes.assign(dashes.begin(), dashes.end());
  added.v[0] = offset;
}
void DisplayList::set_line_cap(LineCap cap) {
  op(DrawOp::Kind::line_cap).v[0] = static_cast<double>(cap);
}
void DisplayList::set_line_join(LineJoin join) {
  op(DrawOp::Kind::line_join).v[0] = static_cast<double>(join);
}
void DisplayList::translate(double dx, double dy) {
  op(DrawOp::Kind::translate).v = {dx, dy};
}
void DisplayList::scale(double sx, double sy) {
  op(DrawOp::Kind::scale).v = {sx, sy};
}
void DisplayList::rotate(double radians) {
  op(DrawOp::Kind::rotate).v[0] = radians;
}
void DisplayList::transform(const Matrix& m) {
  op(DrawOp::Kind::transform).v = {m.xx, m.yx, m.xy, m.yy, m.x0, m.y0};
}

void DisplayList::fill() {
  op(DrawOp::Kind::fill);
}
void DisplayList::fill_preserve() {
  op(DrawOp::Kind::fill_preserve);
}
void DisplayList::stroke() {
  op(DrawOp::Kind::stroke);
}
void DisplayList::stroke_preserve() {
  op(DrawOp::Kind::stroke_preserve);
}
void DisplayList::clip() {
  op(DrawOp::Kind::clip);
}

void DisplayList::text(const std::string& markup, const TextStyle& style, const Box& box) {
  DrawOp& added = op(DrawOp::Kind::text);
  added.text = markup;
  added.style = style;
  added.box = box;
}
void DisplayList::begin_group(const std::string& id) {
  op(DrawOp::Kind::begin_group).text = id;
}
void DisplayList::end_group() {
  op(DrawOp::Kind::end_group);
}

void replay(const DisplayList& list, std::size_t page, Drawing& target) {
  for (const DrawOp& op : list.pages().at(page).ops) {
    const auto& v = op.v;
    switch (op.kind) {
      case DrawOp::Kind::path:
        for (const PathSegment& s : op.path) {
          const auto& p = s.v;
          switch (s.verb) {
            case 'M':
              target.move_to(p[0], p[1]);
              break;
            case 'L':
              target.line_to(p[0], p[1]);
              break;
            case 'C':
              target.curve_to(p[0], p[1], p[2], p[3], p[4], p[5]);
              break;
            case 'A':
              target.arc(p[0], p[1], p[2], p[3], p[4]);
              break;
            case 'R':
              target.rectangle(p[0], p[1], p[2], p[3]);
              break;
            case 'Z':
              target.close_path();
              break;
            default:
              target.new_sub_path();
          }
        }
        break;
      case DrawOp::Kind::color:
        target.set_color({v[0], v[1], v[2]}, v[3]);
        break;
      case DrawOp::Kind::line_width:
        target.set_line_width(v[0]);
        break;
      case DrawOp::Kind::dash:
        target.set_dash(op.dashes, v[0]);
        break;
      case DrawOp::Kind::line_cap:
        target.set_line_cap(static_cast<LineCap>(v[0]));
        break;
      case DrawOp::Kind::line_join:
        target.set_line_join(static_cast<LineJoin>(v[0]));
        break;
      case DrawOp::Kind::translate:
        target.translate(v[0], v[1]);
        break;
      case DrawOp::Kind::scale:
        target.scale(v[0], v[1]);
        break;
      case DrawOp::Kind::rotate:
        target.rotate(v[0]);
        break;
      case DrawOp::Kind::transform:
        target.transform({v[0], v[1], v[2], v[3], v[4], v[5]});
        break;
      case DrawOp::Kind::save:
        target.save();
        break;
      case DrawOp::Kind::restore:
        target.restore();
        break;
      case DrawOp::Kind::fill:
        target.fill();
        break;
      case DrawOp::Kind::fill_preserve:
        target.fill_preserve();
        break;
      case DrawOp::Kind::stroke:
        target.stroke();
        break;
      case DrawOp::Kind::stroke_preserve:
        target.stroke_preserve();
        break;
      case DrawOp::Kind::clip:
        target.clip();
        break;
      case DrawOp::Kind::text:
        target.text(op.text, op.style, op.box);
        break;
      case DrawOp::Kind::begin_group:
        target.begin_group(op.text);
        break;
      case DrawOp::Kind::end_group:
        target.end_group();
        break;
    }
  }
}

std::string to_json_text(const DisplayList& list, int significant_digits) {
  JsonText w;
  w.significant_digits = significant_digits;
  w.raw("{\"format\":");
  w.string(kDisplayListFormat);
  w.raw(",\"width\":");
  w.number(list.width());
  w.raw(",\"height\":");
  w.number(list.height());
  w.raw(",\"font\":");
  w.string(list.font());
  w.raw(",\"pages\":[");
  for (std::size_t p = 0; p < list.pages().size(); ++p) {
    w.raw(p ? ",[" : "[");
    const std::vector<DrawOp>& ops = list.pages()[p].ops;
    for (std::size_t i = 0; i < ops.size(); ++i) {
      if (i) w.raw(",");
      write_op(w, ops[i]);
    }
    w.raw("]");
  }
  w.raw("]}");
  return std::move(w.text);
}

nlohmann::ordered_json to_json(const DisplayList& list) {
  return nlohmann::ordered_json::parse(to_json_text(list));
}

std::vector<TextRun> text_runs(const DisplayList& list, std::size_t page) {
  std::vector<TextRun> runs;
  std::vector<std::string> groups;
  std::vector<bool> transformed_at_save;
  bool transformed = false;
  for (const DrawOp& op : list.pages().at(page).ops) {
    switch (op.kind) {
      case DrawOp::Kind::begin_group:
        groups.push_back(op.text);
        break;
      case DrawOp::Kind::end_group:
        if (!groups.empty()) groups.pop_back();
        break;
      case DrawOp::Kind::save:
        transformed_at_save.push_back(transformed);
        break;
      case DrawOp::Kind::restore:
        if (!transformed_at_save.empty()) {
          transformed = transformed_at_save.back();
          transformed_at_save.pop_back();
        }
        break;
      case DrawOp::Kind::translate:
      case DrawOp::Kind::scale:
      case DrawOp::Kind::rotate:
      case DrawOp::Kind::transform:
        transformed = true;
        break;
      case DrawOp::Kind::text: {
        TextRun run{op.text, op.style, op.box, {}, transformed};
        for (const std::string& g : groups) run.group += (run.group.empty() ? "" : "/") + g;
        runs.push_back(std::move(run));
        break;
      }
      default:
        break;
    }
  }
  return runs;
}

}  // namespace scenetree::render
