#include <scenetree/io/json_io.hpp>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <unordered_map>

#include <scenetree/core/error.hpp>
#include <scenetree/structures/bsp.hpp>
#include <scenetree/structures/grid.hpp>
#include <scenetree/structures/quadtree.hpp>
#include <scenetree/structures/registry.hpp>

namespace scenetree::io {

// ===========================================================================
// Parsing

namespace {

// Builds the document from the parser's events, as nlohmann's own DOM parser
// does, and adds the checks of a hostile-input reader: nesting depth, array
// length and duplicate member names (which nlohmann would silently merge).
class DomBuilder {
 public:
  enum class Stop { none, syntax, too_deep, too_long, duplicate };

  explicit DomBuilder(json& root) : root_(root) {}

  bool null() { return put(json(nullptr)); }
  bool boolean(bool v) { return put(json(v)); }
  bool number_integer(json::number_integer_t v) { return put(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return put(json(v)); }
  bool number_float(json::number_float_t v, const json::string_t&) { return put(json(v)); }
  bool string(json::string_t& v) { return put(json(std::move(v))); }
  bool binary(json::binary_t& v) { return put(json::binary(std::move(v))); }
  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& k) {
    Frame& f = frames_.back();
    if (f.container->contains(k)) {
      stop_ = Stop::duplicate;
      pointer_ = pointer_append(pointer_of(frames_.size()), k);
      detail_ = k;
      return false;
    }
    if (f.container->size() >= kMaxArrayLength) {
      stop_ = Stop::too_long;
      pointer_ = pointer_of(frames_.size());
      return false;
    }
    f.key = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string& token, const json::exception& e) {
    stop_ = Stop::syntax;
    position_ = position;
    detail_ = token;
    error_id_ = e.id;
    what_ = e.what();
    return false;
  }

  Stop stop() const { return stop_; }
  std::size_t position() const { return position_; }  ///< 1-based: the last character read
  const std::string& detail() const { return detail_; }
  const std::string& pointer() const { return pointer_; }
  int error_id() const { return error_id_; }
  const std::string& what() const { return what_; }

 private:
  struct Frame {
    json* container;
    std::string key;  // objects: the member being read
  };

  json* place(json&& v) {
    if (frames_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Frame& f = frames_.back();
    if (f.container->is_array()) {
      if (f.container->size() >= kMaxArrayLength) {
        stop_ = Stop::too_long;
        pointer_ = pointer_of(frames_.size());
        return nullptr;
      }
      f.container->push_back(std::move(v));
      return &f.container->back();
    }
    json& slot = (*f.container)[f.key];
    slot = std::move(v);
    return &slot;
  }
  bool put(json&& v) { return place(std::move(v)) != nullptr; }
  bool open(json&& v) {
    if (frames_.size() >= static_cast<std::size_t>(kMaxJsonDepth)) {
      stop_ = Stop::too_deep;
      return false;
    }
    json* slot = place(std::move(v));
    if (slot == nullptr) return false;
    frames_.push_back({slot, {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }

  // The pointer of the container at frames_[depth - 1]. Only the frames'
  // current children are on the path: an array's last element, an object's
  // current member.
  std::string pointer_of(std::size_t depth) const {
    std::string p;
    for (std::size_t i = 0; i + 1 < depth; ++i) {
      const Frame& f = frames_[i];
      p = f.container->is_array() ? pointer_append(p, f.container->size() - 1)
                                  : pointer_append(p, f.key);
    }
    return p;
  }

  json& root_;
  std::vector<Frame> frames_;
  Stop stop_ = Stop::none;
  std::size_t position_ = 0;
  std::string detail_;
  std::string pointer_;
  int error_id_ = 0;
  std::string what_;
};

bool is_json_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

bool starts_with_bom(const std::string& text) {
  return text.starts_with("\xEF\xBB\xBF");
}

// Where the first array or object deeper than kMaxJsonDepth opens. Only
// called when the parser got that far, so the text before it is valid JSON
// and strings can be skipped by their quotes.
std::size_t too_deep_offset(const std::string& text) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // skip the escaped character
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return text.size();
}

// nlohmann's name of a token, in words for a message.
std::string token_words(std::string_view name, bool object_key, bool article) {
  if (name == "string literal") {
    if (object_key) return article ? "a member name in double quotes" : "string";
    return article ? "a string" : "string";
  }
  if (name == "number literal") return article ? "a number" : "number";
  if (name == "true literal") return "true";
  if (name == "false literal") return "false";
  if (name == "null literal") return "null";
  if (name == "'[', '{', or a literal") return "a value";
  if (name == "end of input") return article ? "the end of the input" : "end of input";
  return std::string(name);
}

// Turns "[json.exception.parse_error.101] parse error at line 1, column 8:
// syntax error while parsing object key - unexpected '}'; expected string
// literal" into "invalid JSON: unexpected '}', expected a member name in
// double quotes". The position goes into the error's `where` instead.
std::string syntax_message(const std::string& what, const std::string& text, std::size_t offset) {
  std::string_view s = what;
  if (auto p = s.find("parse error"); p != std::string_view::npos) {
    s.remove_prefix(p);
    if (auto colon = s.find(": "); colon != std::string_view::npos) s.remove_prefix(colon + 2);
  }
  std::string_view context;
  if (s.starts_with("syntax error")) {
    if (auto dash = s.find(" - "); dash != std::string_view::npos) {
      std::string_view head = s.substr(0, dash);
      if (auto w = head.find("while parsing "); w != std::string_view::npos)
        context = head.substr(w + 14);
      s.remove_prefix(dash + 3);
    }
  }
  const bool object_key = context == "object key";

  std::vector<std::string> parts;
  while (!s.empty()) {
    const auto semi = s.find("; ");
    std::string_view part = s.substr(0, semi);
    s = semi == std::string_view::npos ? std::string_view{} : s.substr(semi + 2);
    if (part.starts_with("last read:")) continue;  // the position says where
    if (part.starts_with("unexpected ")) {
      parts.push_back("unexpected " + token_words(part.substr(11), object_key, false));
    } else if (part.starts_with("expected ")) {
      parts.push_back("expected " + token_words(part.substr(9), object_key, true));
    } else {
      parts.emplace_back(part);
    }
  }
  if (parts.empty()) parts.emplace_back("syntax error");

  // A trailing comma is the commonest slip: say so.
  if (parts.front() == "unexpected '}'" || parts.front() == "unexpected ']'") {
    std::size_t i = std::min(offset, text.size());
    while (i > 0 && is_json_space(text[i - 1])) --i;
    if (i > 0 && text[i - 1] == ',') {
      return "invalid JSON: trailing comma before '" + std::string(1, parts.front()[12]) + "'";
    }
  }
  std::string out = "invalid JSON: ";
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? ", " : "") + parts[i];
  return out;
}

}  // namespace

std::string line_column(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  std::size_t column = 1;
  for (std::size_t i = line_start; i < offset; ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++column;  // count UTF-8 lead bytes
  }
  if (line == 1 && offset >= 3 && starts_with_bom(text)) --column;  // the BOM is not a character
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

json parse_json(const std::string& text, const std::string& file) {
  std::size_t first = starts_with_bom(text) ? 3 : 0;
  while (first < text.size() && is_json_space(text[first])) ++first;
  if (first == text.size()) {
    throw InputError(
        file, "line 1, column 1",
        file.empty() ? "invalid JSON: the input is empty" : "invalid JSON: the file is empty");
  }

  json document;
  DomBuilder builder(document);
  if (json::sax_parse(text, &builder, json::input_format_t::json, /*strict=*/true)) return document;

  switch (builder.stop()) {
    case DomBuilder::Stop::too_deep: {
      const std::size_t offset = too_deep_offset(text);
      throw InputError(file, line_column(text, offset),
                       "arrays and objects nested deeper than " + std::to_string(kMaxJsonDepth) +
                           " levels: not a scenetree document");
    }
    case DomBuilder::Stop::too_long:
      throw InputError(file, builder.pointer(),
                       "more than " + std::to_string(kMaxArrayLength) + " elements: too large");
    case DomBuilder::Stop::duplicate:
      throw InputError(file, builder.pointer(), "duplicate member " + quote(builder.detail()));
    case DomBuilder::Stop::syntax:
    case DomBuilder::Stop::none:
      break;
  }
  // The parser's position is 1-based and names the last character it read;
  // point at the start of the offending token ("rect", 12.5, true), which
  // the parser reports as read (control characters spelled <U+000A>).
  std::size_t offset = builder.position() > 0 ? builder.position() - 1 : 0;
  const std::string& what = builder.what();
  const bool whole_token_read = what.find("unexpected string literal") != std::string::npos ||
                                what.find("unexpected number literal") != std::string::npos ||
                                what.find("unexpected true literal") != std::string::npos ||
                                what.find("unexpected false literal") != std::string::npos ||
                                what.find("unexpected null literal") != std::string::npos;
  if (whole_token_read && offset < text.size()) {
    // Walk back from the token's last character to its first.
    std::size_t start = offset;
    if (text[offset] == '"') {
      while (start > 0) {
        --start;
        if (text[start] != '"') continue;
        std::size_t backslashes = 0;
        while (start > backslashes && text[start - 1 - backslashes] == '\\') ++backslashes;
        if (backslashes % 2 == 0) break;
      }
    } else {
      auto in_token = [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-';
      };
      while (start > 0 && in_token(text[start - 1])) --start;
    }
    offset = start;
  }
  if (builder.error_id() == 406) {
    // "number overflow": 1e999 and the like would be inf. Point at the number.
    const std::string& number = builder.detail();
    offset = builder.position() >= number.size() ? builder.position() - number.size() : 0;
    std::string shown = number.size() > 24 ? number.substr(0, 24) + "..." : number;
    throw InputError(file, line_column(text, offset),
                     "number " + shown + " is out of range: every number must be finite");
  }
  throw InputError(file, line_column(text, offset), syntax_message(builder.what(), text, offset));
}

// ===========================================================================
// Files

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

std::string reason(int error) {
  return std::generic_category().message(error);
}

}  // namespace

std::string read_text_file(const std::string& path) {
  const bool use_stdin = path == "-";
  const std::string name = use_stdin ? "<stdin>" : path;
  std::unique_ptr<std::FILE, FileCloser> owned;
  std::FILE* f = stdin;
  if (!use_stdin) {
    // A device (/dev/zero) or a socket would be read until the size limit,
    // or forever: refuse it before opening. Pipes are read, within the limit.
    std::error_code status_error;
    const auto status = std::filesystem::status(path, status_error);
    if (!status_error && std::filesystem::exists(status) &&
        !std::filesystem::is_regular_file(status) && !std::filesystem::is_directory(status) &&
        !std::filesystem::is_fifo(status))
      throw InputError(name, "", "cannot read file: not a regular file");
    owned.reset(std::fopen(path.c_str(), "rb"));
    if (!owned) throw InputError(name, "", "cannot read file: " + reason(errno));
    f = owned.get();
  }
  const auto too_large = [&] {
    return InputError(name, "",
                      "file too large: more than " + std::to_string(kMaxFileBytes >> 20) + " MiB");
  };
  // A regular file says its size: refuse a huge one before reading it.
  std::error_code ec;
  if (!use_stdin && std::filesystem::is_regular_file(path, ec) &&
      std::filesystem::file_size(path, ec) > kMaxFileBytes && !ec) {
    throw too_large();
  }
  std::string text;
  std::vector<char> buffer(1 << 16);
  for (;;) {
    const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), f);
    text.append(buffer.data(), n);
    if (text.size() > kMaxFileBytes) throw too_large();
    if (n < buffer.size()) {
      if (std::ferror(f)) throw InputError(name, "", "cannot read file: " + reason(errno));
      break;
    }
  }
  return text;
}

json read_json_file(const std::string& path) {
  return parse_json(read_text_file(path), path == "-" ? "<stdin>" : path);
}

namespace {

// ensure_ascii off keeps "∅" readable; replace guards against a bad label.
std::string dump_compact(const json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

// A value that reads well on one line: no nested objects, and short.
std::string one_line(const json& value) {
  if (!value.is_structured()) return dump_compact(value);
  const bool array = value.is_array();
  std::string out(1, array ? '[' : '{');
  bool first = true;
  for (auto it = value.begin(); it != value.end(); ++it) {
    if (!first) out += ", ";
    first = false;
    if (!array) out += dump_compact(json(it.key())) + ": ";
    out += one_line(*it);
  }
  out += array ? ']' : '}';
  return out;
}

bool fits_one_line(const json& value, std::size_t room) {
  if (!value.is_structured()) return true;
  for (const json& element : value)
    if (element.is_object() && !element.empty() && value.is_array() && element.size() > 4)
      return false;
  return one_line(value).size() <= room;
}

// Indented by two spaces, but coordinates, points, rects, stacks and other
// small values stay on one line: [0, 0, 16, 10] rather than six lines.
void pretty(const json& value, int indent, std::string& out) {
  constexpr std::size_t kWidth = 100;
  const std::size_t room = kWidth > static_cast<std::size_t>(indent) ? kWidth - indent : 20;
  // The document itself always opens up; inner values stay on one line when small.
  if (value.empty() || (indent > 0 && fits_one_line(value, room))) {
    out += one_line(value);
    return;
  }
  const bool array = value.is_array();
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  out += array ? "[\n" : "{\n";
  bool first = true;
  for (auto it = value.begin(); it != value.end(); ++it) {
    if (!first) out += ",\n";
    first = false;
    out += pad;
    if (!array) out += dump_compact(json(it.key())) + ": ";
    pretty(*it, indent + 2, out);
  }
  out += '\n';
  out.append(static_cast<std::size_t>(indent), ' ');
  out += array ? ']' : '}';
}

}  // namespace

std::string to_pretty_json(const json& value) {
  std::string text;
  pretty(value, 0, text);
  return text;
}

void write_json_file(const json& value, const std::string& path) {
  std::string text = to_pretty_json(value);
  text += '\n';
  if (path == "-") {
    const bool ok = std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
    if (!ok || std::fflush(stdout) != 0)
      throw EnvironmentError("cannot write standard output: " + reason(errno));
    return;
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw EnvironmentError("cannot write " + path + ": " + reason(errno));
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  int error = ok ? 0 : errno;
  if (std::fclose(f) != 0 && ok) {
    ok = false;
    error = errno;
  }
  if (!ok) throw EnvironmentError("cannot write " + path + ": " + reason(error));
}

std::string format_of(const json& document) {
  if (!document.is_object()) return "";
  auto it = document.find("format");
  if (it == document.end() || !it->is_string()) return "";
  return it->get<std::string>();
}

// ===========================================================================
// Small values

json number_to_json(double value) {
  // Integral values print as 16, not 16.0: easier to read, same double back.
  if (std::isfinite(value) && value == std::trunc(value) && std::fabs(value) < 9007199254740992.0) {
    return json(static_cast<std::int64_t>(value));
  }
  return json(value);
}

json point_to_json(Vec2 p) {
  return json::array({number_to_json(p.x), number_to_json(p.y)});
}

json rect_to_json(const Rect& r) {
  return json::array({number_to_json(r.min.x), number_to_json(r.min.y), number_to_json(r.max.x),
                      number_to_json(r.max.y)});
}

json shape_to_json(const Shape& shape) {
  json j = json::object();
  if (const auto* r = std::get_if<Rect>(&shape)) {
    j["rect"] = rect_to_json(*r);
  } else if (const auto* c = std::get_if<Circle>(&shape)) {
    j["circle"] = {{"center", point_to_json(c->center)}, {"radius", number_to_json(c->radius)}};
  } else if (const auto* p = std::get_if<Polygon>(&shape)) {
    json points = json::array();
    for (Vec2 q : p->points) points.push_back(point_to_json(q));
    j["polygon"] = std::move(points);
  } else if (const auto* s = std::get_if<Segment>(&shape)) {
    j["segment"] = json::array({point_to_json(s->a), point_to_json(s->b)});
  }
  return j;
}

namespace {

// Checked first of all: a tree file handed in as a scene should say so,
// not complain about its members.
void check_format(const Reader& document, const char* expected) {
  const json& v = document.value();
  if (!v.is_object()) {
    document.fail("expected an object (a document with \"format\": " + quote(expected) + "), got " +
                  describe(v));
  }
  auto it = v.find("format");
  if (it == v.end()) document.fail("missing member \"format\" (expected " + quote(expected) + ")");
  const Reader format(*it, document.file(), pointer_append(document.pointer(), "format"));
  if (!it->is_string()) format.fail("expected " + quote(expected) + ", got " + describe(*it));
  if (it->get_ref<const std::string&>() != expected) {
    format.fail("expected " + quote(expected) + ", got " +
                quote(it->get_ref<const std::string&>()));
  }
}

using IdIndex = std::unordered_map<std::string, int>;

IdIndex index_ids(const Scene& scene) {
  IdIndex ids;
  ids.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    ids.emplace(scene.objects[i].id, static_cast<int>(i));
  return ids;
}

// An object named by its id; the index into Scene::objects.
int object_index(const Reader& at, const IdIndex& ids) {
  const std::string& id = at.string();
  auto it = ids.find(id);
  if (it == ids.end()) at.fail("unknown object " + quote(id));
  return it->second;
}

const std::string& object_id(const Scene& scene, int object) {
  if (object < 0 || object >= static_cast<int>(scene.objects.size())) {
    throw std::out_of_range("scenetree: object index " + std::to_string(object) +
                            " is not in the scene");
  }
  return scene.objects[static_cast<std::size_t>(object)].id;
}

// A point computed by a traversal (a hit point, P): finite, not range-limited.
Vec2 computed_point(const Reader& at) {
  if (!at.value().is_array() || at.value().size() != 2) {
    at.fail("expected a point [x, y], got " + describe(at.value()));
  }
  return {at.element(0).number(), at.element(1).number()};
}

}  // namespace

Shape shape_from_json(const ObjectReader& object, const std::string& holder,
                      const std::string& part) {
  static constexpr const char* kKinds[] = {"rect", "circle", "polygon", "segment"};
  std::optional<Reader> found;
  std::string kind;
  for (const char* k : kKinds) {
    if (auto member = object.optional(k)) {
      if (found)
        member->fail(holder + " has exactly one " + part + ", and this one has " + quote(kind) +
                     " already");
      found = member;
      kind = k;
    }
  }
  if (!found)
    object.self().fail(holder + " needs one " + part +
                       ": \"rect\", \"circle\", \"polygon\" or \"segment\"");
  const Reader& at = *found;

  if (kind == "rect") return at.rect();
  if (kind == "circle") {
    const ObjectReader c(at, {"center", "radius"});
    Circle circle;
    circle.center = c.required("center").point();
    const Reader radius = c.required("radius");
    circle.radius = radius.coordinate();
    if (circle.radius < 0)
      radius.fail("must be a finite number >= 0, got " + format_number(circle.radius));
    return circle;
  }
  if (kind == "polygon") {
    if (!at.value().is_array())
      at.fail("expected an array of points [[x, y], ...], got " + describe(at.value()));
    const std::size_t n = at.array();
    if (n < 3) at.fail("a polygon needs at least 3 points, got " + std::to_string(n));
    Polygon polygon;
    polygon.points.reserve(n);
    for (std::size_t i = 0; i < n; ++i) polygon.points.push_back(at.element(i).point());
    return polygon;
  }
  if (!at.value().is_array() || at.value().size() != 2) {
    at.fail("expected a segment [[x, y], [x, y]], got " +
            (at.value().is_array() ? "an array of " + std::to_string(at.value().size()) +
                                         (at.value().size() == 1 ? " element" : " elements")
                                   : describe(at.value())));
  }
  return Segment{at.element(0).point(), at.element(1).point()};
}

namespace {}  // namespace

// ===========================================================================
// Scene

Scene scene_from_json(const json& value, const std::string& file, const std::string& pointer) {
  const Reader document(value, file, pointer);
  check_format(document, kSceneFormat);
  const ObjectReader r(document, {"format", "name", "bounds", "objects", "rays"});
  Scene scene;
  if (auto name = r.optional("name")) scene.name = name->string();

  const Reader objects = r.required("objects");
  const std::size_t n = objects.array();
  scene.objects.reserve(n);
  std::unordered_map<std::string, std::size_t> first_at;  // id -> index of its first use
  first_at.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ObjectReader object(objects.element(i), {"id", "rect", "circle", "polygon", "segment"});
    const Reader id_at = object.required("id");
    const std::string& id = id_at.string();
    if (id.empty()) id_at.fail("an object id must not be empty");
    // Leaf labels join ids with ",": an id with a comma would be ambiguous.
    if (id.find(',') != std::string::npos) id_at.fail("an object id must not contain \",\"");
    if (auto [it, inserted] = first_at.emplace(id, i); !inserted) {
      id_at.fail("duplicate id " + quote(id) + " (first at " +
                 pointer_append(pointer_append(objects.pointer(), it->second), "id") + ")");
    }
    scene.objects.push_back({id, shape_from_json(object)});
  }

  if (auto bounds = r.optional("bounds")) {
    scene.bounds = bounds->rect();
    scene.bounds_given = true;
  } else {
    scene.bounds = objects_bounds(scene.objects);
    scene.bounds_given = false;
  }

  if (auto rays = r.optional("rays")) {
    const std::size_t m = rays->array();
    scene.rays.reserve(m);
    for (std::size_t i = 0; i < m; ++i) {
      const Reader ray = rays->element(i);
      scene.rays.push_back(ray_from_json(ray.value(), file, ray.pointer()));
    }
  }
  return scene;
}

json scene_to_json(const Scene& scene) {
  json objects = json::array();
  for (const SceneObject& o : scene.objects) {
    json j = {{"id", o.id}};  // the id first, as people write it
    j.update(shape_to_json(o.shape));
    objects.push_back(std::move(j));
  }
  json rays = json::array();
  for (const Ray& ray : scene.rays) rays.push_back(ray_to_json(ray));

  json j = json::object();
  j["format"] = kSceneFormat;
  j["name"] = scene.name;
  j["bounds"] = rect_to_json(scene.bounds);
  j["objects"] = std::move(objects);
  j["rays"] = std::move(rays);
  return j;
}

// ===========================================================================
// Ray

Ray ray_from_json(const json& value, const std::string& file, const std::string& pointer) {
  // Shorter directions make t overflow for far-away cells: treat them as zero.
  constexpr double kMinDirection = 1e-9;
  const ObjectReader r(Reader(value, file, pointer), {"origin", "direction", "to"});
  Ray ray;
  ray.origin = r.required("origin").point();
  const auto direction = r.optional("direction");
  const auto to = r.optional("to");
  if (direction && to) r.self().fail("give either \"direction\" or \"to\", not both");
  if (!direction && !to) r.self().fail("missing member \"direction\" (or \"to\")");
  const Reader& at = direction ? *direction : *to;
  ray.direction = direction ? direction->point() : to->point() - ray.origin;
  if (ray.direction.x == 0 && ray.direction.y == 0) {
    at.fail(direction ? "must not be zero"
                      : "must differ from \"origin\" (the direction would be zero)");
  }
  if (length(ray.direction) < kMinDirection) {
    at.fail("the direction is too short (length " + format_number(length(ray.direction)) +
            "; at least 1e-9 is needed)");
  }
  return ray;
}

json ray_to_json(const Ray& ray) {
  return {{"origin", point_to_json(ray.origin)}, {"direction", point_to_json(ray.direction)}};
}

// ===========================================================================
// Tree

namespace {

StructureKind read_structure(const Reader& at) {
  const std::string& s = at.string();
  if (const std::optional<StructureKind> kind = parse_structure(s)) return *kind;
  at.fail("unknown structure " + quote(s) + " (known: " + structure_names() + ")");
}

NodeLayout layout_of(StructureKind structure) {
  return structure_facts(structure).layout;
}

struct TreeReading {
  const Scene& scene;
  IdIndex ids;
  TreeModel tree;
  std::vector<bool> given;
  std::vector<std::string> pointers;
};

// A leaf's "objects": each an id of the scene, none twice.
std::vector<int> read_leaf_objects(const Reader& objects, const TreeReading& reading) {
  const std::size_t n = objects.array();
  std::unordered_map<int, std::size_t> seen;  // object -> its first position in this list
  std::vector<int> list;
  list.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Reader element = objects.element(i);
    const int object = object_index(element, reading.ids);
    if (auto [it, inserted] = seen.emplace(object, i); !inserted) {
      element.fail("duplicate object " + quote(element.string()) + " (first at " +
                   pointer_append(objects.pointer(), it->second) + ")");
    }
    list.push_back(object);
  }
  return list;
}

// The id a file may give a node: it must be the preorder index.
void check_node_id(const ObjectReader& r, int id) {
  if (auto given_id = r.optional("id")) {
    const int got = given_id->integer(INT_MIN, INT_MAX);
    if (got != id) {
      given_id->fail("expected " + std::to_string(id) +
                     " (the node's index in preorder, root = 0), got " + std::to_string(got));
    }
  }
}

void check_tree_depth(const Reader& at, int depth) {
  if (depth > kMaxTreeDepth) {
    at.fail("the tree is deeper than " + std::to_string(kMaxTreeDepth) +
            " levels (the root has depth 0)");
  }
}

// An oriented box: {"center": [x, y], "axes": [[ux, uy], [vx, vy]], "half": [a, b]}.
OrientedBox read_obb(const Reader& at) {
  const ObjectReader b(at, {"center", "axes", "half"});
  OrientedBox value;
  value.center = b.required("center").point();
  const Reader axes = b.required("axes");
  axes.array(2, 2);
  const Reader half = b.required("half");
  half.array(2, 2);
  for (std::size_t k = 0; k < 2; ++k) {
    value.axes[k] = axes.element(k).point();
    value.half[k] = half.element(k).number_at_least(0);
  }
  return value;
}

// Adds a read node of a tree whose nodes have any number of children (BVH,
// circle hierarchy, OBB tree), then its "children" (read by read_child, one
// level deeper) or, for a leaf, its "objects". `leaf` names the node in the
// message of a node with neither.
void add_node_with_children(const Reader& at, const ObjectReader& r, TreeNode node,
                            const char* leaf, TreeReading& reading,
                            void (*read_child)(const Reader&, int, int, TreeReading&),
                            std::size_t max_children = kMaxBvhChildren) {
  const int id = node.id;
  const int depth = node.depth;
  reading.tree.nodes.push_back(std::move(node));
  reading.given.push_back(false);
  reading.pointers.push_back(at.pointer());
  if (auto children = r.optional("children")) {
    if (auto objects = r.optional("objects"))
      objects->fail("only leaves list objects; this node has children");
    const std::size_t n = children->array(1, max_children);
    for (std::size_t k = 0; k < n; ++k) {
      const int child = static_cast<int>(reading.tree.nodes.size());
      reading.tree.nodes[static_cast<std::size_t>(id)].children.push_back(child);
      read_child(children->element(k), depth + 1, id, reading);
    }
    return;
  }
  const auto objects = r.optional("objects");
  if (!objects)
    at.fail(std::string(leaf) + " lists its \"objects\" (or the node has \"children\")");
  reading.tree.nodes[static_cast<std::size_t>(id)].objects = read_leaf_objects(*objects, reading);
  reading.given[static_cast<std::size_t>(id)] = true;
}

// A circle-hierarchy node: its "circle" (required), the "box" it splits
// into quadrants (optional: recomputed), "body" on a body's root, and
// "children" (1 to 4 in a body; the scene root one per body) or "objects".
// An OBB-tree node: its "obb" instead of the circle.
void read_volume_node(const Reader& at, int depth, int parent, TreeReading& reading) {
  check_tree_depth(at, depth);
  const bool circle = reading.tree.structure == StructureKind::circletree;
  const ObjectReader r(
      at, {"id", "label", circle ? "circle" : "obb", "box", "body", "children", "objects"});
  const int id = static_cast<int>(reading.tree.nodes.size());
  check_node_id(r, id);
  if (auto label = r.optional("label")) label->string();
  TreeNode node;
  node.id = id;
  node.depth = depth;
  node.parent = parent;
  if (circle) {
    const ObjectReader c(r.required("circle"), {"center", "radius"});
    Circle value;
    value.center = c.required("center").point();
    value.radius = c.required("radius").number_at_least(0);
    node.circle = value;
    node.cell = {{value.center.x - value.radius, value.center.y - value.radius},
                 {value.center.x + value.radius, value.center.y + value.radius}};
  } else {
    const OrientedBox value = read_obb(r.required("obb"));
    node.obb = value;
    Rect box{value.center, value.center};
    for (const Vec2 p : value.corners()) box = box.united({p, p});
    node.cell = box;
  }
  if (auto box = r.optional("box")) {
    const Rect given = box->rect();
    if (circle) node.cell = given;
  }
  if (auto body = r.optional("body")) node.body = object_index(*body, reading.ids);
  // The scene's root holds one hierarchy per body: as many children as
  // the scene has bodies.
  add_node_with_children(at, r, std::move(node), "a leaf", reading, read_volume_node,
                         depth == 0 ? kMaxArrayLength : kMaxBvhChildren);
}

// The volume of a node besides its box: a BVH bounded by circles, oriented
// boxes or 8-DOPs (`--volume`) has one on every node.
void read_node_volumes(const ObjectReader& r, TreeNode& node) {
  if (auto c = r.optional("circle")) {
    const ObjectReader cr(*c, {"center", "radius"});
    node.circle = Circle{cr.required("center").point(), cr.required("radius").number_at_least(0)};
  }
  if (auto o = r.optional("obb")) node.obb = read_obb(*o);
  if (auto d = r.optional("kdop")) {
    const ObjectReader k(*d, {"k", "min", "max"});
    Kdop value;
    value.k = k.required("k").integer(8, 8);
    for (const char* side : {"min", "max"}) {
      const Reader list = k.required(side);
      const std::size_t n = list.array(4, 4);
      for (std::size_t i = 0; i < n; ++i)
        (std::string_view(side) == "min" ? value.min : value.max)
            .push_back(list.element(i).number());
    }
    node.kdop = value;
  }
}

// A BVH node: its "box" (required: it is the node's bounding volume) and
// either "children" (any number, at least one) or the leaf's "objects".
void read_bvh_node(const Reader& at, int depth, int parent, TreeReading& reading) {
  check_tree_depth(at, depth);
  const ObjectReader r(at, {"id", "label", "box", "circle", "obb", "kdop", "children", "objects"});
  const int id = static_cast<int>(reading.tree.nodes.size());
  check_node_id(r, id);
  if (auto label = r.optional("label")) label->string();  // recomputed below
  TreeNode node;
  node.id = id;
  node.cell = r.required("box").rect();
  read_node_volumes(r, node);
  node.depth = depth;
  node.parent = parent;
  add_node_with_children(at, r, std::move(node), "a BVH leaf", reading, read_bvh_node);
}

// A BSP node: its cell is a convex region cut from its parent's by the
// parent's line; an inner node has "split": {"line": [a, b, c]} and the
// children [back (a*x + b*y < c), front].
void read_bsp_node(const Reader& at, int depth, int parent, std::vector<Vec2> region,
                   TreeReading& reading) {
  check_tree_depth(at, depth);
  const ObjectReader r(at, {"id", "label", "cell", "region", "split", "children", "objects"});
  const int id = static_cast<int>(reading.tree.nodes.size());
  check_node_id(r, id);
  if (auto label = r.optional("label")) label->string();         // recomputed below
  if (auto given_cell = r.optional("cell")) given_cell->rect();  // recomputed
  if (auto given_region = r.optional("region")) {  // an extension for readers: recomputed
    const std::size_t n = given_region->array();
    for (std::size_t i = 0; i < n; ++i) given_region->element(i).point();
  }
  TreeNode node;
  node.id = id;
  node.cell = region_bounds(region);
  node.region = region;
  node.depth = depth;
  node.parent = parent;
  reading.tree.nodes.push_back(std::move(node));
  reading.given.push_back(false);
  reading.pointers.push_back(at.pointer());

  const auto split_at = r.optional("split");
  const auto children = r.optional("children");
  if (split_at && !children) at.fail("a node with a \"split\" needs \"children\": [back, front]");
  if (children && !split_at) at.fail("a node with \"children\" needs a \"split\"");
  if (!split_at) {  // a leaf
    const auto objects = r.optional("objects");
    if (!objects) return;  // the BSP tree assigns them by the overlap rule
    reading.tree.nodes[static_cast<std::size_t>(id)].objects = read_leaf_objects(*objects, reading);
    reading.given[static_cast<std::size_t>(id)] = true;
    return;
  }
  if (auto objects = r.optional("objects"))
    objects->fail("only leaves list objects; this node has children");
  const ObjectReader sr(*split_at, {"line"});
  const Reader line_at = sr.required("line");
  line_at.array(3, 3);
  LineSplit line{line_at.element(0).number(), line_at.element(1).number(),
                 line_at.element(2).number()};
  if (line.a == 0 && line.b == 0) line_at.fail("a line a*x + b*y = c needs a or b other than 0");
  if (!line_crosses_region(region, line))
    line_at.fail(
        "the line does not cross the node's cell (it must leave part of the cell on each "
        "side)");
  const std::size_t n = children->array();
  if (n != 2) {
    children->fail("a BSP inner node has exactly 2 children [back, front], got " +
                   std::to_string(n));
  }
  reading.tree.nodes[static_cast<std::size_t>(id)].line = line;
  for (int side = 0; side < 2; ++side) {
    const int child = static_cast<int>(reading.tree.nodes.size());
    reading.tree.nodes[static_cast<std::size_t>(id)].children.push_back(child);
    read_bsp_node(children->element(static_cast<std::size_t>(side)), depth + 1, id,
                  clip_region(region, line, side == 1), reading);
  }
}

// A grid: the root is the whole grid, its children the nx*ny cells, row by
// row from the bottom-left; a root without "children" leaves every cell to
// the overlap rule.
void read_grid_root(const Reader& at, GridSize size, TreeReading& reading) {
  const ObjectReader r(at, {"id", "label", "cell", "children"});
  check_node_id(r, 0);
  if (auto label = r.optional("label")) label->string();
  if (auto given_cell = r.optional("cell")) given_cell->rect();
  TreeNode root;
  root.cell = reading.tree.bounds;
  reading.tree.nodes.push_back(std::move(root));
  reading.given.push_back(false);
  reading.pointers.push_back(at.pointer());
  const auto children = r.optional("children");
  const std::size_t cells = static_cast<std::size_t>(size.nx) * static_cast<std::size_t>(size.ny);
  if (children) {
    const std::size_t n = children->array();
    if (n != cells) {
      children->fail("a " + std::to_string(size.nx) + " x " + std::to_string(size.ny) +
                     " grid has " + std::to_string(cells) + " cells, got " + std::to_string(n));
    }
  }
  for (std::size_t c = 0; c < cells; ++c) {
    const int ix = static_cast<int>(c % static_cast<std::size_t>(size.nx));
    const int iy = static_cast<int>(c / static_cast<std::size_t>(size.nx));
    TreeNode cell;
    cell.id = static_cast<int>(c) + 1;
    cell.cell = grid_cell_rect(reading.tree.bounds, size, ix, iy);
    cell.depth = 1;
    cell.parent = 0;
    reading.tree.nodes[0].children.push_back(cell.id);
    bool given = false;
    std::string where = pointer_append(at.pointer(), "children");
    if (children) {
      const Reader element = children->element(c);
      where = element.pointer();
      const ObjectReader e(element, {"id", "label", "cell", "at", "objects"});
      check_node_id(e, cell.id);
      if (auto label = e.optional("label")) label->string();
      if (auto given_cell = e.optional("cell")) given_cell->rect();
      if (auto position = e.optional("at")) {  // [ix, iy], an extension for readers: checked
        const std::size_t k = position->array(2, 2);
        const int got_x = position->element(0).integer(INT_MIN, INT_MAX);
        const int got_y = position->element(1).integer(INT_MIN, INT_MAX);
        (void)k;
        if (got_x != ix || got_y != iy) {
          position->fail("cell " + std::to_string(c) + " (row by row from the bottom-left) is [" +
                         std::to_string(ix) + ", " + std::to_string(iy) + "], got [" +
                         std::to_string(got_x) + ", " + std::to_string(got_y) + "]");
        }
      }
      if (auto objects = e.optional("objects")) {
        cell.objects = read_leaf_objects(*objects, reading);
        given = true;
      }
    }
    reading.tree.nodes.push_back(std::move(cell));
    reading.given.push_back(given);
    reading.pointers.push_back(where);
  }
}

// Reads one node and, depth first, its children: nodes come out in preorder,
// each cell cut from its parent's (kD-tree: by the split; quadtree: at the centre).
void read_kd_node(const Reader& at, int depth, int parent, const Rect& cell, TreeReading& reading) {
  // Checked before anything else, so that hostile nesting stops here.
  if (depth > kMaxTreeDepth) {
    at.fail("the tree is deeper than " + std::to_string(kMaxTreeDepth) +
            " levels (the root has depth 0)");
  }
  const ObjectReader r(at, {"id", "label", "cell", "split", "children", "objects"});
  const int id = static_cast<int>(reading.tree.nodes.size());
  if (auto given_id = r.optional("id")) {
    const int got = given_id->integer(INT_MIN, INT_MAX);
    if (got != id) {
      given_id->fail("expected " + std::to_string(id) +
                     " (the node's index in preorder, root = 0), got " + std::to_string(got));
    }
  }
  if (auto label = r.optional("label")) label->string();  // recomputed below
  if (auto given_cell = r.optional("cell"))
    given_cell->rect();  // an extension for readers: recomputed

  TreeNode node;
  node.id = id;
  node.cell = cell;
  node.depth = depth;
  node.parent = parent;
  reading.tree.nodes.push_back(std::move(node));
  reading.given.push_back(false);
  reading.pointers.push_back(at.pointer());

  const auto split_at = r.optional("split");
  const auto children = r.optional("children");
  if (layout_of(reading.tree.structure) == NodeLayout::quadrants) {
    if (split_at) split_at->fail("a quadtree node splits at its cell's centre: no \"split\"");
    if (children) {
      if (auto objects = r.optional("objects"))
        objects->fail("only leaves list objects; this node has children");
      const std::size_t n = children->array();
      if (n != 4) {
        children->fail("a quadtree inner node has exactly 4 children [SW, SE, NW, NE], got " +
                       std::to_string(n));
      }
      for (int position = 0; position < 4; ++position) {
        const int child = static_cast<int>(reading.tree.nodes.size());
        reading.tree.nodes[static_cast<std::size_t>(id)].children.push_back(child);
        read_kd_node(children->element(static_cast<std::size_t>(position)), depth + 1, id,
                     quadrant(cell, position), reading);
      }
      return;
    }
  }
  if (split_at && !children) {
    at.fail("a node with a \"split\" needs \"children\": [low side, high side]");
  }
  if (children && !split_at) at.fail("a node with \"children\" needs a \"split\"");

  if (!split_at) {  // a leaf
    const auto objects = r.optional("objects");
    if (!objects) return;  // the kD-tree assigns them by the overlap rule
    reading.tree.nodes[static_cast<std::size_t>(id)].objects = read_leaf_objects(*objects, reading);
    reading.given[static_cast<std::size_t>(id)] = true;
    return;
  }

  if (auto objects = r.optional("objects")) {
    objects->fail("only leaves list objects; this node has children");
  }
  const ObjectReader s(*split_at, {"axis", "at"});
  const Reader axis_at = s.required("axis");
  const std::string& axis_name = axis_at.string();
  if (axis_name != "x" && axis_name != "y")
    axis_at.fail("expected \"x\" or \"y\", got " + quote(axis_name));
  AxisSplit split;
  split.axis = axis_name == "x" ? 0 : 1;
  const Reader cut_at = s.required("at");
  split.at = cut_at.coordinate();
  if (split.at < cell.lo(split.axis) || split.at > cell.hi(split.axis)) {
    cut_at.fail("cut at " + format_number(split.at) + " lies outside the node's cell [" +
                format_number(cell.lo(split.axis)) + ", " + format_number(cell.hi(split.axis)) +
                "]");
  }
  const std::size_t n = children->array();
  if (n != 2) {
    children->fail("a kD-tree inner node has exactly 2 children [low side, high side], got " +
                   std::to_string(n));
  }
  reading.tree.nodes[static_cast<std::size_t>(id)].split = split;
  for (int side = 0; side < 2; ++side) {
    const int child = static_cast<int>(reading.tree.nodes.size());
    reading.tree.nodes[static_cast<std::size_t>(id)].children.push_back(child);
    read_kd_node(children->element(static_cast<std::size_t>(side)), depth + 1, id,
                 cell.half(split.axis, split.at, side == 1), reading);
  }
}

const char* axis_name(int axis) {
  return axis == 0 ? "x" : "y";
}

json node_to_json(const TreeModel& tree, const Scene& scene, int id) {
  const TreeNode& node = tree.nodes.at(static_cast<std::size_t>(id));
  json j = json::object();
  j["id"] = node.id;
  j["label"] = node.label;
  // A BVH node's cell is its bounding volume, the contract's "box"; a circle
  // hierarchy's is the box it splits into quadrants.
  const NodeLayout layout = layout_of(tree.structure);
  const bool volume_tree = layout == NodeLayout::body_volumes;
  if (node.circle)
    j["circle"] = {{"center", point_to_json(node.circle->center)},
                   {"radius", number_to_json(node.circle->radius)}};
  if (node.obb)
    j["obb"] = {
        {"center", point_to_json(node.obb->center)},
        {"axes", json::array({point_to_json(node.obb->axes[0]), point_to_json(node.obb->axes[1])})},
        {"half",
         json::array({number_to_json(node.obb->half[0]), number_to_json(node.obb->half[1])})}};
  if (node.kdop) {
    json min = json::array();
    json max = json::array();
    for (const double v : node.kdop->min) min.push_back(number_to_json(v));
    for (const double v : node.kdop->max) max.push_back(number_to_json(v));
    j["kdop"] = {{"k", node.kdop->k}, {"min", std::move(min)}, {"max", std::move(max)}};
  }
  const bool boxes = layout == NodeLayout::boxes;
  if (!node.obb || boxes) j[boxes || volume_tree ? "box" : "cell"] = rect_to_json(node.cell);
  if (node.body >= 0) j["body"] = object_id(scene, node.body);
  if (node.split)
    j["split"] = {{"axis", axis_name(node.split->axis)}, {"at", number_to_json(node.split->at)}};
  if (!node.region.empty()) {
    json region = json::array();
    for (const Vec2 p : node.region) region.push_back(point_to_json(p));
    j["region"] = std::move(region);
  }
  if (node.line) {
    j["split"] = {{"line",
                   {number_to_json(node.line->a), number_to_json(node.line->b),
                    number_to_json(node.line->c)}}};
  }
  if (!node.is_leaf()) {
    json children = json::array();
    for (int child : node.children) {
      // Preorder: children come after their parent, which also rules out cycles.
      if (child <= id) throw std::logic_error("scenetree: tree nodes are not in preorder");
      children.push_back(node_to_json(tree, scene, child));
    }
    j["children"] = std::move(children);
  } else {
    json objects = json::array();
    for (int object : node.objects) objects.push_back(object_id(scene, object));
    j["objects"] = std::move(objects);
  }
  return j;
}

json stats_to_json(const TreeStats& s, StructureKind structure) {
  json j = {{"nodes", s.nodes},
            {"inner", s.inner},
            {"leaves", s.leaves},
            {"empty_leaves", s.empty_leaves},
            {"references", s.references},
            {"cut_objects", s.cut_objects},
            {"depth", s.depth}};
  // The space redundancy of volumes that may overlap (a subdivision has none).
  const NodeLayout layout = layout_of(structure);
  if (layout == NodeLayout::body_volumes) j["total_area"] = number_to_json(s.total_area);
  if (layout == NodeLayout::boxes) {
    j["total_area"] = number_to_json(s.total_area);
    j["sibling_overlap"] = number_to_json(s.sibling_overlap);
  }
  return j;
}

}  // namespace

TreeModel tree_from_json(const json& value, const Scene& scene, const std::string& file,
                         const std::string& pointer, std::vector<bool>* leaf_objects_given,
                         std::vector<std::string>* node_pointers) {
  const Reader document(value, file, pointer);
  check_format(document, kTreeFormat);
  const ObjectReader r(document, {"format", "structure", "bounds", "cells", "root", "stats"});
  TreeReading reading{scene, index_ids(scene), {}, {}, {}};
  reading.tree.structure = read_structure(r.required("structure"));
  const NodeLayout layout = layout_of(reading.tree.structure);
  const bool grid = layout == NodeLayout::cells;
  const auto bounds = r.optional("bounds");
  reading.tree.bounds = bounds ? bounds->rect() : scene.bounds;
  if (auto stats = r.optional("stats")) {  // ignored: recomputed from the nodes
    if (!stats->value().is_object())
      stats->fail("expected an object, got " + describe(stats->value()));
  }
  if (auto cells = r.optional("cells")) {
    if (!grid) cells->fail("only a grid has \"cells\"");
  }
  if (grid) {
    const Reader cells = r.required("cells");
    cells.array(2, 2);
    GridSize size;
    size.nx = cells.element(0).integer(1, kMaxGridCellsPerAxis);
    size.ny = cells.element(1).integer(1, kMaxGridCellsPerAxis);
    if (static_cast<long long>(size.nx) * size.ny > kMaxGridFileCells) {
      cells.fail("a grid in a file has at most " + std::to_string(kMaxGridFileCells) +
                 " cells, got " + std::to_string(static_cast<long long>(size.nx) * size.ny));
    }
    read_grid_root(r.required("root"), size, reading);
  } else if (layout == NodeLayout::boxes) {
    read_bvh_node(r.required("root"), 0, -1, reading);
  } else if (layout == NodeLayout::body_volumes) {
    read_volume_node(r.required("root"), 0, -1, reading);
  } else if (layout == NodeLayout::lines) {
    read_bsp_node(r.required("root"), 0, -1, rect_region(reading.tree.bounds), reading);
  } else {
    read_kd_node(r.required("root"), 0, -1, reading.tree.bounds, reading);
  }
  assign_labels(reading.tree, scene);
  if (leaf_objects_given != nullptr) *leaf_objects_given = std::move(reading.given);
  if (node_pointers != nullptr) *node_pointers = std::move(reading.pointers);
  return std::move(reading.tree);
}

json tree_to_json(const TreeModel& tree, const Scene& scene) {
  json j = json::object();
  j["format"] = kTreeFormat;
  j["structure"] = to_string(tree.structure);
  j["bounds"] = rect_to_json(tree.bounds);
  if (layout_of(tree.structure) == NodeLayout::cells && !tree.nodes.empty()) {
    const GridSize size = infer_grid_size(tree);
    j["cells"] = {size.nx, size.ny};
  }
  j["root"] = tree.nodes.empty() ? json(nullptr) : node_to_json(tree, scene, 0);
  j["stats"] =
      stats_to_json(compute_stats(tree, static_cast<int>(scene.objects.size())), tree.structure);
  return j;
}

// ===========================================================================
// Trace

namespace {

// The contract's names. Spelled out here, as they are part of the file format.
const char* action_name(StepAction a) {
  switch (a) {
    case StepAction::start:
      return "start";
    case StepAction::inner:
      return "inner";
    case StepAction::leaf:
      return "leaf";
    case StepAction::prune:
      return "prune";
    case StepAction::done:
      return "done";
  }
  return "start";
}

const char* case_name(KdCase c) {
  switch (c) {
    case KdCase::near:
      return "near";
    case KdCase::far:
      return "far";
    case KdCase::both:
      return "both";
  }
  return "near";
}

const char* reason_name(KdCaseReason r) {
  switch (r) {
    case KdCaseReason::beyond_far:
      return "beyond_far";
    case KdCaseReason::before_near:
      return "before_near";
    case KdCaseReason::between:
      return "between";
    case KdCaseReason::behind_origin:
      return "behind_origin";
    case KdCaseReason::parallel:
      return "parallel";
    case KdCaseReason::along_cut:
      return "along_cut";
    case KdCaseReason::origin_on_cut:
      return "origin_on_cut";
  }
  return "beyond_far";
}

const char* mode_name(TraversalMode m) {
  return m == TraversalMode::lecture ? "lecture" : "exact";
}

// Reads one of a fixed set of names; the message lists them.
template <class Enum, std::size_t N>
Enum read_name(const Reader& at, const std::pair<const char*, Enum> (&names)[N]) {
  const std::string& s = at.string();
  for (const auto& [name, value] : names) {
    if (s == name) return value;
  }
  std::string list;
  for (std::size_t i = 0; i < N; ++i) {
    list += i == 0 ? "" : (i + 1 == N ? " or " : ", ");
    list += quote(names[i].first);
  }
  at.fail("expected " + list + ", got " + quote(s));
}

constexpr std::pair<const char*, StepAction> kActions[] = {{"start", StepAction::start},
                                                           {"inner", StepAction::inner},
                                                           {"leaf", StepAction::leaf},
                                                           {"prune", StepAction::prune},
                                                           {"done", StepAction::done}};
constexpr std::pair<const char*, KdCase> kCases[] = {
    {"near", KdCase::near}, {"far", KdCase::far}, {"both", KdCase::both}};
constexpr std::pair<const char*, KdCaseReason> kReasons[] = {
    {"beyond_far", KdCaseReason::beyond_far},
    {"before_near", KdCaseReason::before_near},
    {"between", KdCaseReason::between},
    {"behind_origin", KdCaseReason::behind_origin},
    {"parallel", KdCaseReason::parallel},
    {"along_cut", KdCaseReason::along_cut},
    {"origin_on_cut", KdCaseReason::origin_on_cut}};
constexpr std::pair<const char*, TraversalMode> kModes[] = {{"lecture", TraversalMode::lecture},
                                                            {"exact", TraversalMode::exact}};

json hit_to_json(const RayHit& hit, const Scene& scene) {
  json j = json::object();
  j["hit"] = hit.hit();
  if (!hit.hit()) {
    j["object"] = nullptr;
    return j;
  }
  j["object"] = object_id(scene, hit.object);
  j["t"] = number_to_json(hit.t);
  j["point"] = point_to_json(hit.point);
  return j;
}

// t of the grid walk's state: infinite (the ray parallel to those lines) as null.
json walk_t_to_json(double t) {
  return std::isfinite(t) ? number_to_json(t) : json(nullptr);
}

json grid_step_to_json(const GridStepEvent& g) {
  json j = json::object();
  j["cell"] = {g.cell.ix, g.cell.iy};
  j["entry"] = to_string(g.entry);
  j["along_line"] = g.along_line;
  j["t_max"] = {walk_t_to_json(g.t_max_x), walk_t_to_json(g.t_max_y)};
  j["t_delta"] = {walk_t_to_json(g.t_delta_x), walk_t_to_json(g.t_delta_y)};
  j["next"] = g.next.valid() ? json{g.next.ix, g.next.iy} : json(nullptr);
  return j;
}

json step_to_json(const TraceStep& step, const Trace& trace) {
  const bool inner = step.action == StepAction::inner;
  const bool leaf = step.action == StepAction::leaf;
  json j = json::object();
  j["index"] = step.index;
  j["action"] = action_name(step.action);
  if (step.node >= 0) j["node"] = step.node;
  if (inner || leaf || !step.label.empty()) j["label"] = step.label;
  if (step.interval) {
    j["t_enter"] = number_to_json(step.interval->t_enter);
    j["t_exit"] = number_to_json(step.interval->t_exit);
  }
  if (step.t_split) j["t_split"] = number_to_json(*step.t_split);
  if (step.kd_case) j["case"] = case_name(*step.kd_case);
  if (step.kd_reason) j["reason"] = reason_name(*step.kd_reason);
  if (step.near_child >= 0) j["near"] = step.near_child;
  if (step.far_child >= 0) j["far"] = step.far_child;
  if (inner || !step.pushed.empty()) j["pushed"] = step.pushed;
  if (!step.crossed.empty()) {
    json crossed = json::array();
    for (const ChildCrossing& c : step.crossed) {
      crossed.push_back({{"node", c.child},
                         {"position", c.position},
                         {"t_enter", number_to_json(c.interval.t_enter)},
                         {"t_exit", number_to_json(c.interval.t_exit)}});
    }
    j["crossed"] = std::move(crossed);
  }
  if (!step.box_tests.empty()) {
    json boxes = json::array();
    for (const BvhBoxTest& b : step.box_tests) {
      json box = {{"node", b.node}, {"position", b.position}, {"hit", b.hit}};
      if (b.hit) {
        box["t_enter"] = number_to_json(b.interval.t_enter);
        box["t_exit"] = number_to_json(b.interval.t_exit);
      }
      boxes.push_back(std::move(box));
    }
    j["boxes"] = std::move(boxes);
  }
  if (step.grid) j["grid"] = grid_step_to_json(*step.grid);
  if (inner && step.interval && !structure_facts(trace.structure).bounding_volumes) {
    // The lecture's points, so that readers need not compute them.
    json points = json::object();
    if (step.t_split) points["P"] = point_to_json(trace.ray.at(*step.t_split));
    points["P_N"] = point_to_json(trace.ray.at(step.interval->t_enter));
    points["P_F"] = point_to_json(trace.ray.at(step.interval->t_exit));
    j["points"] = std::move(points);
  }
  if (leaf || !step.tested.empty()) {
    json tested = json::array();
    for (const ObjectTest& test : step.tested) {
      json t = json::object();
      t["object"] = object_id(trace.scene, test.object);
      t["hit"] = test.hit;
      if (test.hit) t["t"] = number_to_json(test.t);
      if (test.cached) t["cached"] = true;
      tested.push_back(std::move(t));
    }
    j["tested"] = std::move(tested);
  }
  if (leaf || step.has_accepted) {
    j["accepted"] = step.has_accepted && step.accepted >= 0
                        ? json(object_id(trace.scene, step.accepted))
                        : json(nullptr);
  }
  if (leaf || step.action == StepAction::prune || step.best.hit()) {
    if (step.best.hit()) {
      j["best"] = {{"object", object_id(trace.scene, step.best.object)},
                   {"t", number_to_json(step.best.t)},
                   {"point", point_to_json(step.best.point)}};
    } else {
      j["best"] = nullptr;
    }
  }
  if (leaf || step.best_outside_cell) j["hit_outside_cell"] = step.best_outside_cell;
  if (leaf || step.stack_blocks) j["stack_blocks"] = step.stack_blocks;
  // The stack after the step and the caption close every step, as in the contract.
  j["stack"] = step.stack;
  j["caption"] = {{"en", step.caption.en}, {"cs", step.caption.cs}};
  return j;
}

json traversal_stats_to_json(const TraversalStats& s) {
  return {{"inner_visited", s.inner_visited},
          {"leaves_visited", s.leaves_visited},
          {"object_tests", s.object_tests},
          {"mailbox_skips", s.mailbox_skips}};
}

// A node of the trace's tree, by id.
int node_id(const Reader& at, const TreeModel& tree) {
  const int n = static_cast<int>(tree.nodes.size());
  const int id = at.integer(INT_MIN, INT_MAX);
  if (id < 0 || id >= n) {
    at.fail("no node " + std::to_string(id) + " in the tree (its nodes are 0 to " +
            std::to_string(n - 1) + ")");
  }
  return id;
}

std::vector<int> node_list(const Reader& at, const TreeModel& tree) {
  const std::size_t n = at.array();
  std::vector<int> ids;
  ids.reserve(n);
  for (std::size_t i = 0; i < n; ++i) ids.push_back(node_id(at.element(i), tree));
  return ids;
}

RayHit hit_from_json(const Reader& at, const Trace& trace, const IdIndex& ids) {
  const ObjectReader r(at, {"hit", "object", "t", "point"});
  RayHit hit;
  const bool is_hit = r.required("hit").boolean();
  const auto object = r.optional("object");
  if (!is_hit) {
    if (object && !object->is_null()) object->fail("a miss names no object: expected null");
    if (auto t = r.optional("t")) t->fail("a miss has no \"t\"");
    if (auto p = r.optional("point")) p->fail("a miss has no \"point\"");
    return hit;
  }
  if (!object) at.fail("missing member \"object\"");
  hit.object = object_index(*object, ids);
  hit.t = r.required("t").number_at_least(0);
  const auto point = r.optional("point");
  hit.point = point ? computed_point(*point) : trace.ray.at(hit.t);
  return hit;
}

TraceStep step_from_json(const Reader& at, std::size_t position, const Trace& trace,
                         const IdIndex& ids) {
  const ObjectReader r(at, {"index",   "action",   "stack",  "caption",          "node",
                            "label",   "t_enter",  "t_exit", "t_split",          "case",
                            "reason",  "near",     "far",    "pushed",           "points",
                            "tested",  "accepted", "best",   "hit_outside_cell", "stack_blocks",
                            "crossed", "boxes",    "grid"});
  const TreeModel& tree = trace.tree;
  TraceStep step;
  const Reader index = r.required("index");
  step.index = index.integer(INT_MIN, INT_MAX);
  if (step.index != static_cast<int>(position)) {
    index.fail("expected " + std::to_string(position) +
               " (the step's position in \"steps\"), got " + std::to_string(step.index));
  }
  step.action = read_name(r.required("action"), kActions);
  const bool inner = step.action == StepAction::inner;
  const bool leaf = step.action == StepAction::leaf;
  const bool prune = step.action == StepAction::prune;

  if (auto stack = step.action == StepAction::done ? r.optional("stack") : r.required("stack")) {
    step.stack = node_list(*stack, tree);
  }
  if (auto caption = r.optional("caption")) {
    const ObjectReader c(*caption, {"en", "cs"});
    if (auto en = c.optional("en")) step.caption.en = en->string();
    if (auto cs = c.optional("cs")) step.caption.cs = cs->string();
  }

  // The node popped: inner steps need an inner node, leaf steps a leaf.
  if (auto node = inner || leaf || prune ? r.required("node") : r.optional("node")) {
    step.node = node_id(*node, tree);
    const bool is_leaf = tree.nodes[static_cast<std::size_t>(step.node)].is_leaf();
    if (inner && is_leaf)
      node->fail("node " + std::to_string(step.node) + " is a leaf, not an inner node");
    if (leaf && !is_leaf)
      node->fail("node " + std::to_string(step.node) + " is an inner node, not a leaf");
  }
  // The label is the node's, recomputed like the tree's: a file cannot rename it.
  if (auto label = r.optional("label")) label->string();
  if (step.node >= 0) step.label = tree.nodes[static_cast<std::size_t>(step.node)].label;

  // [t_enter, t_exit]: the part of the ray in the node's cell.
  const auto t_enter = inner || leaf || prune ? r.required("t_enter") : r.optional("t_enter");
  const auto t_exit = inner || leaf || prune ? r.required("t_exit") : r.optional("t_exit");
  if (t_enter && !t_exit) at.fail("missing member \"t_exit\" (it goes with \"t_enter\")");
  if (t_exit && !t_enter) at.fail("missing member \"t_enter\" (it goes with \"t_exit\")");
  if (t_enter) {
    RayInterval interval{t_enter->number_at_least(0), t_exit->number_at_least(0)};
    if (interval.t_exit < interval.t_enter) {
      t_exit->fail("t_exit (" + format_number(interval.t_exit) +
                   ") must not be less than t_enter (" + format_number(interval.t_enter) + ")");
    }
    step.interval = interval;
  }
  if (auto t_split = r.optional("t_split"))
    step.t_split = t_split->number();  // <= 0: behind the origin
  const bool near_far = structure_facts(trace.structure).near_far;
  if (auto kd_case = inner && near_far ? r.required("case") : r.optional("case"))
    step.kd_case = read_name(*kd_case, kCases);
  if (auto reason = r.optional("reason")) step.kd_reason = read_name(*reason, kReasons);

  // The near and far child are the popped node's two children.
  for (const char* key : {"near", "far"}) {
    const auto child = r.optional(key);
    if (!child) continue;
    const int id = node_id(*child, tree);
    if (step.node >= 0) {
      const auto& children = tree.nodes[static_cast<std::size_t>(step.node)].children;
      if (std::find(children.begin(), children.end(), id) == children.end()) {
        child->fail("node " + std::to_string(id) + " is not a child of node " +
                    std::to_string(step.node));
      }
    }
    (std::string_view(key) == "near" ? step.near_child : step.far_child) = id;
  }
  if (auto pushed = inner ? r.required("pushed") : r.optional("pushed"))
    step.pushed = node_list(*pushed, tree);
  if (auto crossed = r.optional("crossed")) {
    const std::size_t n = crossed->array(0, 4);
    for (std::size_t i = 0; i < n; ++i) {
      const ObjectReader c(crossed->element(i), {"node", "position", "t_enter", "t_exit"});
      ChildCrossing crossing;
      const Reader node = c.required("node");
      crossing.child = node_id(node, tree);
      if (tree.nodes[static_cast<std::size_t>(crossing.child)].parent != step.node)
        node.fail("node " + std::to_string(crossing.child) + " is not a child of node " +
                  std::to_string(step.node));
      crossing.position = c.required("position").integer(0, 3);
      crossing.interval.t_enter = c.required("t_enter").number_at_least(0);
      crossing.interval.t_exit = c.required("t_exit").number_at_least(0);
      step.crossed.push_back(crossing);
    }
  }
  if (auto boxes = r.optional("boxes")) {
    if (step.node < 0 || !inner) boxes->fail("only an inner step tests its children's boxes");
    const auto& children = tree.nodes[static_cast<std::size_t>(step.node)].children;
    const std::size_t n = boxes->array(0, children.size());
    for (std::size_t i = 0; i < n; ++i) {
      const ObjectReader b(boxes->element(i), {"node", "position", "hit", "t_enter", "t_exit"});
      BvhBoxTest test;
      const Reader node = b.required("node");
      test.node = node_id(node, tree);
      if (tree.nodes[static_cast<std::size_t>(test.node)].parent != step.node)
        node.fail("node " + std::to_string(test.node) + " is not a child of node " +
                  std::to_string(step.node));
      test.position = b.required("position").integer(0, static_cast<int>(children.size()) - 1);
      test.hit = b.required("hit").boolean();
      if (test.hit) {
        test.interval.t_enter = b.required("t_enter").number_at_least(0);
        test.interval.t_exit = b.required("t_exit").number_at_least(0);
      } else {
        for (const char* key : {"t_enter", "t_exit"})
          if (auto extra = b.optional(key)) extra->fail("a box that is missed has no t");
      }
      step.box_tests.push_back(test);
    }
  }
  if (auto grid = r.optional("grid")) {
    if (!leaf) grid->fail("only a leaf step of a grid has \"grid\"");
    const ObjectReader g(*grid, {"cell", "entry", "along_line", "t_max", "t_delta", "next"});
    GridStepEvent event;
    event.node = step.node;
    auto read_cell = [](const Reader& at) {
      at.array(2, 2);
      return GridCell{at.element(0).integer(0, kMaxGridCellsPerAxis - 1),
                      at.element(1).integer(0, kMaxGridCellsPerAxis - 1)};
    };
    event.cell = read_cell(g.required("cell"));
    const Reader entry = g.required("entry");
    if (!parse_grid_entry(entry.string(), event.entry))
      entry.fail(
          "expected \"start\", \"start-touch\", \"x\", \"y\", \"corner\" or "
          "\"corner-touch\", got " +
          quote(entry.string()));
    if (auto along = g.optional("along_line")) event.along_line = along->boolean();
    auto read_pair = [](const Reader& at, double& x, double& y) {
      at.array(2, 2);
      const Reader a = at.element(0);
      const Reader b = at.element(1);
      x = a.is_null() ? std::numeric_limits<double>::infinity() : a.number_at_least(0);
      y = b.is_null() ? std::numeric_limits<double>::infinity() : b.number_at_least(0);
    };
    if (auto t_max = g.optional("t_max")) read_pair(*t_max, event.t_max_x, event.t_max_y);
    if (auto t_delta = g.optional("t_delta")) read_pair(*t_delta, event.t_delta_x, event.t_delta_y);
    if (auto next = g.optional("next"); next && !next->is_null()) event.next = read_cell(*next);
    if (step.interval) event.interval = *step.interval;
    step.grid = event;
  }
  if (auto points = r.optional("points")) {  // derived from the ray: checked, not stored
    const ObjectReader p(*points, {"P", "P_N", "P_F"});
    for (const char* key : {"P", "P_N", "P_F"}) {
      if (auto q = p.optional(key)) computed_point(*q);
    }
  }

  if (auto tested = leaf ? r.required("tested") : r.optional("tested")) {
    const std::size_t n = tested->array();
    for (std::size_t i = 0; i < n; ++i) {
      const ObjectReader t(tested->element(i), {"object", "hit", "t", "cached"});
      ObjectTest test;
      test.object = object_index(t.required("object"), ids);
      test.hit = t.required("hit").boolean();
      if (test.hit) {
        test.t = t.required("t").number_at_least(0);
      } else if (auto extra = t.optional("t")) {
        extra->fail("a test that missed has no \"t\"");
      }
      if (auto cached = t.optional("cached")) test.cached = cached->boolean();
      step.tested.push_back(test);
    }
  }
  if (auto accepted = leaf ? r.required("accepted") : r.optional("accepted")) {
    step.has_accepted = true;
    step.accepted = accepted->is_null() ? -1 : object_index(*accepted, ids);
  }
  if (auto best = r.optional("best"); best && !best->is_null()) {
    const ObjectReader b(*best, {"object", "t", "point"});
    step.best.object = object_index(b.required("object"), ids);
    step.best.t = b.required("t").number_at_least(0);
    const auto point = b.optional("point");
    step.best.point = point ? computed_point(*point) : trace.ray.at(step.best.t);
  }
  if (auto outside = r.optional("hit_outside_cell")) step.best_outside_cell = outside->boolean();
  if (auto blocks = r.optional("stack_blocks")) step.stack_blocks = blocks->boolean();
  return step;
}

TraversalStats traversal_stats_from_json(const Reader& at) {
  const ObjectReader r(at, {"inner_visited", "leaves_visited", "object_tests", "mailbox_skips"});
  TraversalStats s;
  s.inner_visited = r.required("inner_visited").integer(0, INT_MAX);
  s.leaves_visited = r.required("leaves_visited").integer(0, INT_MAX);
  s.object_tests = r.required("object_tests").integer(0, INT_MAX);
  s.mailbox_skips = r.required("mailbox_skips").integer(0, INT_MAX);
  return s;
}

}  // namespace

json trace_to_json(const Trace& trace) {
  json steps = json::array();
  for (const TraceStep& step : trace.steps) steps.push_back(step_to_json(step, trace));
  json j = json::object();
  j["format"] = kTraceFormat;
  j["structure"] = to_string(trace.structure);
  j["mode"] = mode_name(trace.options.mode);
  j["mailbox"] = trace.options.mailbox;
  j["scene"] = scene_to_json(trace.scene);
  j["tree"] = tree_to_json(trace.tree, trace.scene);
  j["ray"] = ray_to_json(trace.ray);
  j["steps"] = std::move(steps);
  j["result"] = hit_to_json(trace.result, trace.scene);
  j["stats"] = traversal_stats_to_json(trace.stats);
  if (trace.exact_result) j["exact_result"] = hit_to_json(*trace.exact_result, trace.scene);
  return j;
}

Trace trace_from_json(const json& value, const std::string& file, const std::string& pointer) {
  const Reader document(value, file, pointer);
  check_format(document, kTraceFormat);
  const ObjectReader r(document, {"format", "structure", "mode", "mailbox", "scene", "tree", "ray",
                                  "steps", "result", "stats", "exact_result"});
  Trace trace;
  const Reader structure = r.required("structure");
  trace.structure = read_structure(structure);
  trace.options.mode = read_name(r.required("mode"), kModes);
  trace.options.mailbox = r.required("mailbox").boolean();

  const Reader scene = r.required("scene");
  trace.scene = scene_from_json(scene.value(), file, scene.pointer());
  const IdIndex ids = index_ids(trace.scene);

  const Reader tree = r.required("tree");
  std::vector<bool> given;
  std::vector<std::string> node_pointers;
  trace.tree =
      tree_from_json(tree.value(), trace.scene, file, tree.pointer(), &given, &node_pointers);
  if (trace.tree.structure != trace.structure) {
    Reader(tree.value()["structure"], file, pointer_append(tree.pointer(), "structure"))
        .fail("the tree is a " + quote(to_string(trace.tree.structure)) +
              " but the trace is for a " + quote(to_string(trace.structure)));
  }
  // A trace shows what was tested: its tree must say what each leaf holds.
  for (std::size_t i = 0; i < trace.tree.nodes.size(); ++i) {
    if (trace.tree.nodes[i].is_leaf() && !given[i]) {
      throw InputError(file, node_pointers[i],
                       "missing member \"objects\" (a trace's tree lists every leaf's objects)");
    }
  }

  const Reader ray = r.required("ray");
  trace.ray = ray_from_json(ray.value(), file, ray.pointer());

  const Reader steps = r.required("steps");
  const std::size_t n = steps.array(2);  // at least the start and the done step
  trace.steps.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    trace.steps.push_back(step_from_json(steps.element(i), i, trace, ids));

  trace.result = hit_from_json(r.required("result"), trace, ids);
  trace.stats = traversal_stats_from_json(r.required("stats"));
  if (auto exact = r.optional("exact_result"))
    trace.exact_result = hit_from_json(*exact, trace, ids);
  return trace;
}

}  // namespace scenetree::io
