#include <scenetree/grade/scenegraph_notation.hpp>

#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include <scenetree/core/error.hpp>
#include <scenetree/core/portability.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/io/scenegraph_io.hpp>

namespace scenetree::grade {
namespace {

using json = nlohmann::ordered_json;

const char* const kNodeTypes[] = {"group", "separator", "transform", "property",
                                  "shape", "light",     "camera",    "use"};

bool is_node_type(const std::string& word) {
  for (const char* t : kNodeTypes)
    if (word == t) return true;
  return false;
}

// The attributes of each node type, in the order the JSON writer puts them
// (so that the text gives the very document the writer gives).
std::vector<std::string> attributes_of(const std::string& type) {
  if (type == "transform") return {"matrix", "translate", "rotate", "scale"};
  if (type == "property") return {"texture", "fill", "stroke", "kd", "ks"};
  if (type == "shape") return {"rect", "circle", "polygon", "segment", "text"};
  if (type == "light") return {"position", "direction", "scope"};
  if (type == "camera") return {"view", "viewport"};
  if (type == "use") return {"ref", "->"};
  return {};
}

bool is_attribute(const std::string& type, const std::string& word) {
  for (const std::string& a : attributes_of(type))
    if (a == word) return true;
  return false;
}

const char* const kStepFields[] = {"transforms", "fill", "stroke", "texture", "lights"};
const char* const kDrawnFields[] = {"product", "fill", "lights"};

struct Token {
  std::string text;
  std::size_t offset = 0;
  bool quoted = false;
  bool is(const char* word) const { return !quoted && text == word; }
};

bool valid_utf8_text(const std::string& s, std::size_t& bad) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    if (c < 0x80)
      n = 0;
    else if ((c & 0xE0) == 0xC0 && c >= 0xC2)
      n = 1;
    else if ((c & 0xF0) == 0xE0)
      n = 2;
    else if ((c & 0xF8) == 0xF0 && c <= 0xF4)
      n = 3;
    else {
      bad = i;
      return false;
    }
    for (std::size_t k = 1; k <= n; ++k) {
      if (i + k >= s.size() || (static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) {
        bad = i;
        return false;
      }
    }
    i += n + 1;
  }
  return true;
}

// One parsed node line, before it becomes JSON.
struct TextNode {
  std::string type;
  std::optional<std::string> id;
  json attributes = json::object();  ///< keyed by the JSON member
  std::map<std::string, std::size_t> attribute_offsets;
  std::vector<int> children;
  std::size_t offset = 0;  ///< the type word
  int indent = 0;
  int depth = 0;
};

class NotationParser {
 public:
  NotationParser(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  Submission parse();

 private:
  [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
    throw InputError(file_, io::line_column(text_, offset), message);
  }
  std::vector<Token> tokens(std::size_t begin, std::size_t end) const;
  double number(const Token& t) const;
  std::string name(const Token& t, const char* what) const;
  void header_line(const std::vector<Token>& words, std::size_t line_end);
  void node_line(const std::vector<Token>& words, int indent);
  void step_line(const std::vector<Token>& words, bool drawn);
  json node_json(int index, const std::string& pointer);

  const std::string& text_;
  const std::string& file_;
  Submission sub_;
  std::string name_, semantics_;
  std::size_t semantics_offset_ = 0;
  bool has_name_ = false, has_semantics_ = false;
  std::vector<TextNode> nodes_;
  std::vector<int> open_;  ///< the nodes whose children may follow, outermost first
  json order_ = nullptr, drawn_ = nullptr;
  std::map<std::string, std::size_t> pointer_offsets_;
};

// Words split at blanks, commas, brackets and parentheses; "|" is a word of
// its own; "..." is one word (\" and \\ inside); a comment starts at a word
// "#" or "//" (a "#" followed by a blank, or at the end of the line).
std::vector<Token> NotationParser::tokens(std::size_t begin, std::size_t end) const {
  std::vector<Token> out;
  auto separator = [](char c) {
    return c == ' ' || c == '\t' || c == ',' || c == '(' || c == ')' || c == '[' || c == ']';
  };
  std::size_t i = begin;
  while (i < end) {
    while (i < end && separator(text_[i])) ++i;
    if (i >= end) break;
    const std::size_t start = i;
    if (text_[i] == '"') {
      std::string value;
      ++i;
      while (i < end && text_[i] != '"') {
        if (text_[i] == '\\' && i + 1 < end && (text_[i + 1] == '"' || text_[i + 1] == '\\')) ++i;
        value += text_[i++];
      }
      if (i >= end) fail(start, "a quoted name without its closing \"");
      ++i;
      out.push_back({std::move(value), start, true});
      continue;
    }
    if (text_[i] == '|') {
      out.push_back({"|", start, false});
      ++i;
      continue;
    }
    if ((text_[i] == '#' && (i + 1 >= end || text_[i + 1] == ' ' || text_[i + 1] == '\t')) ||
        text_.compare(i, 2, "//") == 0)
      break;
    while (i < end && !separator(text_[i]) && text_[i] != '|' && text_[i] != '"') ++i;
    out.push_back({text_.substr(start, i - start), start, false});
  }
  return out;
}

double NotationParser::number(const Token& t) const {
  double v = 0;
  const char* first = t.text.data();
  const char* last = first + t.text.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, error] = scenetree::from_chars(first, last, v);
  if (t.quoted || t.text.empty() || error != std::errc{} || ptr != last || !std::isfinite(v) ||
      std::fabs(v) > io::kMaxCoordinate)
    fail(t.offset,
         "expected a number (like 2, -0.5 or 1e3, at most 1e15), got " + io::quote(t.text));
  return v;
}

std::string NotationParser::name(const Token& t, const char* what) const {
  if (t.text.empty()) fail(t.offset, std::string(what) + " must not be empty");
  if (t.text.size() > kMaxNameLength)
    fail(t.offset, std::string(what) + " longer than " + std::to_string(kMaxNameLength) + " bytes");
  if (!t.quoted && t.text == "|") fail(t.offset, std::string("expected ") + what + ", got \"|\"");
  return t.text;
}

void NotationParser::header_line(const std::vector<Token>& words, std::size_t line_end) {
  const Token& key = words[0];
  if (words.size() != 2)
    fail(words.size() < 2 ? line_end : words[2].offset,
         "expected one word after \"" + key.text + "\"");
  const std::string value = name(words[1], "the value");
  if (key.text == "exercise") {
    sub_.exercise = value;
  } else if (key.text == "student") {
    sub_.student = value;
  } else if (key.text == "name") {
    if (has_name_) fail(key.offset, "a second \"name\"");
    has_name_ = true;
    name_ = value;
  } else {
    if (has_semantics_) fail(key.offset, "a second \"semantics\"");
    if (value != "scoped" && value != "sequential")
      fail(words[1].offset, "expected \"scoped\" or \"sequential\", got " + io::quote(value));
    has_semantics_ = true;
    semantics_ = value;
    semantics_offset_ = key.offset;
  }
}

void NotationParser::node_line(const std::vector<Token>& words, int indent) {
  const Token& type_word = words[0];
  // The parent: the innermost open node indented less than this line.
  while (!open_.empty() && nodes_[static_cast<std::size_t>(open_.back())].indent >= indent) {
    const int closed = open_.back();
    open_.pop_back();
    const int outer = open_.empty() ? -1 : nodes_[static_cast<std::size_t>(open_.back())].indent;
    const int closed_indent = nodes_[static_cast<std::size_t>(closed)].indent;
    if (indent < closed_indent && indent > outer)
      fail(type_word.offset,
           "this line is indented " + std::to_string(indent) + " spaces, between the levels " +
               std::to_string(outer < 0 ? 0 : outer) + " and " + std::to_string(closed_indent) +
               " above it: indent it like its siblings");
  }
  int parent = -1;
  if (open_.empty()) {
    if (!nodes_.empty())
      fail(type_word.offset,
           "a second root: a scene graph has one root, indent this node under its parent");
  } else {
    parent = open_.back();
    const TextNode& p = nodes_[static_cast<std::size_t>(parent)];
    if (p.type != "group" && p.type != "separator" && p.type != "transform")
      fail(type_word.offset, "the node above (" + io::line_column(text_, p.offset) + ") is a " +
                                 p.type +
                                 ", which has no children (only a group, a separator and a "
                                 "transform do): indent this line like it");
  }
  if (nodes_.size() >= static_cast<std::size_t>(kMaxGraphNodes))
    fail(type_word.offset, "more than " + std::to_string(kMaxGraphNodes) +
                               " nodes: a scene graph has at most that many");
  TextNode node;
  node.type = type_word.text;
  node.offset = type_word.offset;
  node.indent = indent;
  node.depth = parent < 0 ? 0 : nodes_[static_cast<std::size_t>(parent)].depth + 1;
  if (node.depth > kMaxGraphDepth)
    fail(type_word.offset, "nodes nested deeper than " + std::to_string(kMaxGraphDepth) +
                               " levels: a scene graph is at most that deep");
  std::size_t k = 1;
  if (k < words.size() && (words[k].quoted || !is_attribute(node.type, words[k].text))) {
    node.id = name(words[k], "an id");
    ++k;
  }
  // The numbers that follow an attribute word, up to the next word.
  auto numbers = [&](std::size_t& at) {
    std::vector<double> out;
    while (at < words.size() && (words[at].quoted || !is_attribute(node.type, words[at].text)))
      out.push_back(number(words[at++]));
    return out;
  };
  auto points = [](const std::vector<double>& v) {
    json out = json::array();
    for (std::size_t i = 0; i + 1 < v.size(); i += 2)
      out.push_back(json::array({io::number_to_json(v[i]), io::number_to_json(v[i + 1])}));
    return out;
  };
  while (k < words.size()) {
    const Token& key = words[k++];
    if (key.quoted || !is_attribute(node.type, key.text)) {
      const std::vector<std::string> allowed = attributes_of(node.type);
      std::string list;
      for (const std::string& a : allowed) {
        if (!list.empty()) list += ", ";
        list += a;
      }
      fail(key.offset, "unexpected " + io::quote(key.text) + ": a " + node.type +
                           (allowed.empty() ? std::string(" has only an id and its children")
                                            : " has an id, then " + list));
    }
    const std::string member = key.text == "->" ? "ref" : key.text;
    if (node.attributes.contains(member))
      fail(key.offset, io::quote(key.text) + " given twice on one node");
    node.attribute_offsets[member] = key.offset;
    auto count = [&](std::size_t got, const std::string& want) {
      fail(key.offset, "\"" + key.text + "\" takes " + want + ", got " + std::to_string(got) +
                           (got == 1 ? " number" : " numbers"));
    };
    auto value_word = [&](const char* what) {
      if (k >= words.size() || (!words[k].quoted && is_attribute(node.type, words[k].text)))
        fail(k < words.size() ? words[k].offset : key.offset + key.text.size(),
             "\"" + key.text + "\" needs " + what);
      return name(words[k++], what);
    };
    if (member == "translate" || member == "position" || member == "direction" ||
        member == "viewport") {
      const std::vector<double> v = numbers(k);
      if (v.size() != 2) count(v.size(), "2 numbers (x, y)");
      node.attributes[member] = points(v)[0];
    } else if (member == "rotate" || member == "kd" || member == "ks") {
      const std::vector<double> v = numbers(k);
      if (v.size() != 1) count(v.size(), "1 number");
      node.attributes[member] = io::number_to_json(v[0]);
    } else if (member == "scale") {
      const std::vector<double> v = numbers(k);
      if (v.size() != 1 && v.size() != 2) count(v.size(), "1 number (uniform) or 2 (sx, sy)");
      node.attributes[member] = v.size() == 1 ? io::number_to_json(v[0]) : points(v)[0];
    } else if (member == "matrix" || member == "rect" || member == "segment" || member == "view") {
      const std::size_t want = member == "matrix" ? 6 : 4;
      const std::vector<double> v = numbers(k);
      if (v.size() != want)
        count(v.size(),
              std::to_string(want) + (member == "matrix"    ? " numbers (a b c d e f)"
                                      : member == "segment" ? " numbers (x1 y1 x2 y2)"
                                                            : " numbers (xmin ymin xmax ymax)"));
      if (member == "segment") {
        node.attributes[member] = points(v);
      } else {
        json a = json::array();
        for (double x : v) a.push_back(io::number_to_json(x));
        node.attributes[member] = std::move(a);
      }
    } else if (member == "circle") {
      const std::vector<double> v = numbers(k);
      if (v.size() != 3) count(v.size(), "3 numbers (cx cy radius)");
      json c = json::object();
      c["center"] = json::array({io::number_to_json(v[0]), io::number_to_json(v[1])});
      c["radius"] = io::number_to_json(v[2]);
      node.attributes[member] = std::move(c);
    } else if (member == "polygon") {
      const std::vector<double> v = numbers(k);
      if (v.size() < 6 || v.size() % 2 != 0)
        count(v.size(), "its corners, x y each, at least 3 (6 numbers)");
      node.attributes[member] = points(v);
    } else if (member == "fill" || member == "stroke") {
      node.attributes[member] = value_word("a colour (#rrggbb, #rgb or a name)");
    } else if (member == "texture") {
      node.attributes[member] = value_word("a texture name");
    } else if (member == "text") {
      node.attributes[member] = value_word("a label (in quotes when it has blanks)");
    } else if (member == "scope") {
      node.attributes[member] = value_word("subtree, following or global");
    } else {
      node.attributes[member] = value_word("the id of the node it points to");
    }
  }
  if (node.type == "use" && !node.attributes.contains("ref"))
    fail(type_word.offset, "a use needs the node it points to: use ID -> TARGET");
  const int index = static_cast<int>(nodes_.size());
  if (parent >= 0) nodes_[static_cast<std::size_t>(parent)].children.push_back(index);
  nodes_.push_back(std::move(node));
  open_.push_back(index);
}

void NotationParser::step_line(const std::vector<Token>& words, bool drawn) {
  json& list = drawn ? drawn_ : order_;
  if (list.is_null()) list = json::array();
  (drawn ? sub_.drawn_where : sub_.order_where).push_back(io::line_column(text_, words[0].offset));
  if (list.size() >= kMaxSteps)
    fail(words[0].offset,
         "more than " + std::to_string(kMaxSteps) + (drawn ? " shapes" : " steps"));
  if (words.size() < 2 || words[1].is("|"))
    fail(words.size() < 2 ? words[0].offset + words[0].text.size() : words[1].offset,
         drawn ? "expected the shape's name after \"drawn\""
               : "expected the node's name after \"" + words[0].text + "\"");
  // The fields after the name: KEYWORD VALUES..., separated by "|" or not;
  // the first may leave its keyword out (the transforms, or the product).
  const char* implicit = drawn ? "product" : "transforms";
  auto is_field = [&](const Token& t) {
    if (t.quoted) return false;
    if (drawn) {
      for (const char* f : kDrawnFields)
        if (t.text == f) return true;
    } else {
      for (const char* f : kStepFields)
        if (t.text == f) return true;
    }
    return false;
  };
  std::map<std::string, std::vector<Token>> fields;
  std::map<std::string, std::size_t> field_offsets;
  std::string current;
  for (std::size_t k = 2; k < words.size(); ++k) {
    const Token& t = words[k];
    if (t.is("|")) {
      current.clear();
      continue;
    }
    if (is_field(t)) {
      if (fields.count(t.text)) fail(t.offset, "\"" + t.text + "\" given twice on one line");
      current = t.text;
      fields[current];
      field_offsets[current] = t.offset;
      continue;
    }
    if (current.empty()) {
      if (!fields.empty())
        fail(t.offset, std::string("expected ") +
                           (drawn ? "\"fill\" or \"lights\""
                                  : "\"fill\", \"stroke\", \"texture\" or \"lights\"") +
                           ", got " + io::quote(t.text));
      current = implicit;
      fields[current];
      field_offsets[current] = t.offset;
    }
    fields[current].push_back(t);
  }
  auto names = [&](const std::string& field) {
    json out = json::array();
    for (const Token& t : fields[field]) {
      if (t.is("-")) continue;
      if (t.quoted) {
        out.push_back(name(t, "a name"));
        continue;
      }
      // "T1·T2" and "T1*T2" list the transforms as their product does.
      std::string part;
      auto flush = [&] {
        if (!part.empty()) out.push_back(part);
        part.clear();
      };
      for (std::size_t i = 0; i < t.text.size(); ++i) {
        if (t.text[i] == '*') {
          flush();
        } else if (t.text.compare(i, 2, "\xC2\xB7") == 0) {
          flush();
          ++i;
        } else {
          part += t.text[i];
        }
      }
      flush();
      if (out.size() > 1000) fail(t.offset, "more than 1000 names");
    }
    return out;
  };
  auto single = [&](const std::string& field, bool nullable) -> json {
    const std::vector<Token>& v = fields[field];
    if (v.size() != 1)
      fail(v.size() > 1 ? v[1].offset : field_offsets[field],
           "\"" + field + "\" takes one value" + (nullable ? " (\"-\" when none is set)" : ""));
    if (nullable && v[0].is("-")) return nullptr;
    return name(v[0], "a value");
  };
  json entry = json::object();
  if (drawn) {
    entry["shape"] = name(words[1], "the shape's name");
    if (fields.count("product")) {
      // One product in any spelling: "T1·T2", "T1*T2", "T1.T2", "T1 T2".
      std::vector<std::string> factors;
      for (const Token& t : fields["product"]) {
        if (t.quoted) {
          factors.push_back(t.text);
          continue;
        }
        std::string part;
        for (std::size_t i = 0; i <= t.text.size(); ++i) {
          const bool end = i == t.text.size();
          const bool dot = !end && t.text.compare(i, 2, "\xC2\xB7") == 0;
          if (end || dot || t.text[i] == '*' || t.text[i] == '.') {
            if (!part.empty()) factors.push_back(part);
            part.clear();
            if (dot) ++i;
          } else {
            part += t.text[i];
          }
        }
      }
      if (factors.empty())
        fail(field_offsets["product"], "expected the product of the transforms (\"I\" for none)");
      std::string product;
      for (const std::string& f : factors) {
        if (!product.empty()) product += "\xC2\xB7";
        product += f;
      }
      entry["product"] = product;
    }
    if (fields.count("fill")) entry["fill"] = single("fill", true);
    if (fields.count("lights")) entry["lights"] = names("lights");
  } else {
    entry[words[0].text] = name(words[1], "the node's name");
    if (fields.count("transforms")) entry["transforms"] = names("transforms");
    for (const char* f : {"fill", "stroke", "texture"})
      if (fields.count(f)) entry[f] = single(f, true);
    if (fields.count("lights")) entry["lights"] = names("lights");
  }
  list.push_back(std::move(entry));
}

json NotationParser::node_json(int index, const std::string& pointer) {
  const TextNode& n = nodes_[static_cast<std::size_t>(index)];
  pointer_offsets_[pointer] = n.offset;
  json j = json::object();
  j["type"] = n.type;
  if (n.id) j["id"] = *n.id;
  for (const std::string& member : attributes_of(n.type)) {
    if (!n.attributes.contains(member)) continue;
    j[member] = n.attributes[member];
    pointer_offsets_[pointer + "/" + member] = n.attribute_offsets.at(member);
  }
  if (n.type == "group" || n.type == "separator" || n.type == "transform") {
    json children = json::array();
    for (std::size_t i = 0; i < n.children.size(); ++i)
      children.push_back(node_json(n.children[i], pointer + "/children/" + std::to_string(i)));
    j["children"] = std::move(children);
  }
  return j;
}

Submission NotationParser::parse() {
  sub_.file = file_;
  std::size_t bad = 0;
  if (!valid_utf8_text(text_, bad)) fail(bad, "not UTF-8 text");
  std::size_t begin = 0;
  std::size_t first_line_with_graph = std::string::npos;
  while (begin <= text_.size()) {
    std::size_t end = text_.find('\n', begin);
    if (end == std::string::npos) end = text_.size();
    std::size_t line_end = end;
    if (line_end > begin && text_[line_end - 1] == '\r') --line_end;
    int indent = 0;
    std::size_t i = begin;
    while (i < line_end && (text_[i] == ' ' || text_[i] == '\t')) {
      if (text_[i] == '\t') fail(i, "a tab in the indentation: indent with spaces (two a level)");
      ++indent;
      ++i;
    }
    for (std::size_t k = i; k < line_end; ++k)
      if (static_cast<unsigned char>(text_[k]) < 0x20 && text_[k] != '\t')
        fail(k, "a control character");
    const bool comment = i < line_end && text_[i] == '#';
    const std::vector<Token> words = comment ? std::vector<Token>{} : tokens(i, line_end);
    if (!words.empty()) {
      const Token& key = words[0];
      if (key.quoted)
        fail(key.offset, "a line starts with a node type or a keyword, not a quoted name");
      if (key.text == "exercise" || key.text == "student" || key.text == "name" ||
          key.text == "semantics") {
        if ((key.text == "name" || key.text == "semantics") && !nodes_.empty())
          fail(key.offset, "\"" + key.text + "\" comes before the graph's nodes");
        header_line(words, line_end);
      } else if (is_node_type(key.text)) {
        if (first_line_with_graph == std::string::npos) first_line_with_graph = key.offset;
        node_line(words, indent);
      } else if (key.text == "enter" || key.text == "leave") {
        step_line(words, false);
      } else if (key.text == "drawn") {
        step_line(words, true);
      } else {
        fail(key.offset,
             "expected a node (group, separator, transform, property, shape, light, camera, use), "
             "a step (enter, leave), drawn, or exercise, student, name, semantics; got " +
                 io::quote(key.text));
      }
    }
    if (end >= text_.size()) break;
    begin = end + 1;
  }
  if (nodes_.empty() && (has_name_ || has_semantics_))
    fail(semantics_offset_, "a \"name\" or \"semantics\" without a graph: write its nodes below");
  if (nodes_.empty() && order_.is_null() && drawn_.is_null())
    throw InputError(file_, "line 1, column 1",
                     "no graph and no order: the notation is described in docs/notation.md");
  if (!nodes_.empty()) {
    json graph = json::object();
    graph["format"] = io::kSceneGraphFormat;
    if (has_name_) graph["name"] = name_;
    if (has_semantics_) graph["semantics"] = semantics_;
    graph["root"] = node_json(0, "/root");
    pointer_offsets_["/semantics"] = semantics_offset_;
    // Checked as the JSON reader checks it; its pointer becomes the line.
    try {
      io::scenegraph_from_json(graph, file_, "");
    } catch (const InputError& error) {
      std::string where = error.where();
      while (!where.empty() && !pointer_offsets_.count(where)) {
        const std::size_t slash = where.rfind('/');
        where.erase(slash == std::string::npos ? 0 : slash);
      }
      fail(where.empty() ? first_line_with_graph : pointer_offsets_[where], error.what());
    }
    sub_.graph = std::move(graph);
    sub_.graph_pointer = "/graph";
  }
  sub_.order = std::move(order_);
  sub_.drawn = std::move(drawn_);
  return std::move(sub_);
}

// ===========================================================================
// Writing

bool needs_quotes(const std::string& word, const std::string& type) {
  if (word.empty() || word == "-" || word == "|" || word == "->" || is_attribute(type, word))
    return true;
  for (const char* f : kStepFields)
    if (word == f) return true;
  if (word == "product" || word.starts_with("#") || word.starts_with("//")) return true;
  for (const char c : word)
    if (c == ' ' || c == '\t' || c == ',' || c == '(' || c == ')' || c == '[' || c == ']' ||
        c == '|' || c == '"' || c == '*' || c == '.')
      return true;
  return word.find("\xC2\xB7") != std::string::npos;
}

std::string word(const std::string& text, const std::string& type = "") {
  if (!needs_quotes(text, type)) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// A string member as written; anything else (never in a reference) as JSON.
std::string text_of(const json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

std::string number_text(const json& v) {
  if (!v.is_number()) throw InputError("--text", "", "expected a number in the scene graph");
  return io::format_number(v.get<double>());
}

// "2, 0" for a point, "0 0 8 0.5" for a box or a matrix, "(0, 0) (2, 0)" for points.
std::string numbers_text(const json& v) {
  if (v.is_number()) return number_text(v);
  std::string out;
  if (!v.is_array()) return out;
  const char* gap = v.size() == 2 && !v[0].is_array() ? ", " : " ";
  for (const json& x : v) {
    if (!out.empty()) out += gap;
    if (x.is_array()) {
      std::string pair;
      for (const json& y : x) {
        if (!pair.empty()) pair += ", ";
        pair += number_text(y);
      }
      out += "(" + pair + ")";
    } else {
      out += number_text(x);
    }
  }
  return out;
}

void node_text(const json& n, int indent, std::string& out) {
  const std::string type = n.value("type", std::string("group"));
  out += std::string(static_cast<std::size_t>(indent), ' ') + type;
  if (n.contains("id")) out += " " + word(text_of(n["id"]), type);
  for (const std::string& member : attributes_of(type)) {
    if (!n.contains(member)) continue;
    const json& v = n[member];
    if (member == "ref") {
      out += " -> " + word(text_of(v), type);
    } else if (member == "circle") {
      out += " circle (" + number_text(v.at("center").at(0)) + ", " +
             number_text(v.at("center").at(1)) + ") " + number_text(v.at("radius"));
    } else if (v.is_string()) {
      const std::string s = v.get<std::string>();
      // A colour "#..." is one word: the reader takes "# " only as a comment.
      out += " " + member + " " +
             ((member == "fill" || member == "stroke") && !s.empty() &&
                      s.find_first_of(" \t,()[]|\"") == std::string::npos
                  ? s
                  : word(s, type));
    } else {
      out += " " + member + " " + numbers_text(v);
    }
  }
  out += "\n";
  if (n.contains("children") && n["children"].is_array())
    for (const json& c : n["children"]) node_text(c, indent + 2, out);
}

std::string names_text(const json& list) {
  if (!list.is_array() || list.empty()) return "-";
  std::string out;
  for (const json& n : list) {
    if (!out.empty()) out += " ";
    out += word(text_of(n));
  }
  return out;
}

std::string nullable_text(const json& v) {
  return v.is_null() ? std::string("-") : word(text_of(v));
}

}  // namespace

bool is_scenegraph_text(const std::string& text) {
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::size_t i = begin;
    while (i < end && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < end && text[j] != ' ' && text[j] != '\t' && text[j] != '\r') ++j;
    const std::string first = text.substr(i, j - i);
    if (!first.empty() && first[0] != '#' && !first.starts_with("//") && first != "exercise" &&
        first != "student" && !first.starts_with("\xEF\xBB\xBF"))
      return is_node_type(first) || first == "name" || first == "semantics" || first == "enter" ||
             first == "leave" || first == "drawn";
    begin = end + 1;
  }
  return false;
}

Submission scenegraph_submission_from_text(const std::string& text, const std::string& file) {
  NotationParser parser(text, file);
  return parser.parse();
}

std::string scenegraph_submission_to_text(const Submission& sub) {
  std::string out;
  if (!sub.exercise.empty()) out += "exercise " + word(sub.exercise) + "\n";
  if (!sub.student.empty()) out += "student " + word(sub.student) + "\n";
  if (sub.graph.is_object()) {
    const json& g = sub.graph;
    if (g.contains("name")) out += "name " + word(text_of(g["name"])) + "\n";
    if (g.contains("semantics")) out += "semantics " + text_of(g["semantics"]) + "\n";
    if (g.contains("root")) node_text(g["root"], 0, out);
  }
  if (sub.order.is_array()) {
    for (const json& s : sub.order) {
      // A step is checked when it is graded: one without its node is not written.
      if (!s.is_object() || (!s.contains("enter") && !s.contains("leave"))) continue;
      const bool enter = s.contains("enter");
      out +=
          std::string(enter ? "enter " : "leave ") + word(text_of(s.at(enter ? "enter" : "leave")));
      if (s.contains("transforms")) out += " | " + names_text(s["transforms"]);
      for (const char* f : {"fill", "stroke", "texture"})
        if (s.contains(f)) out += std::string(" | ") + f + " " + nullable_text(s[f]);
      if (s.contains("lights")) out += " | lights " + names_text(s["lights"]);
      out += "\n";
    }
  }
  if (sub.drawn.is_array()) {
    for (const json& d : sub.drawn) {
      out += "drawn " + word(text_of(d.at("shape")));
      if (d.contains("product")) {
        const std::string product = text_of(d["product"]);
        // The factors as written; one with a dot of its own goes in quotes.
        std::string factors;
        std::size_t i = 0;
        while (i <= product.size()) {
          std::size_t next = product.find("\xC2\xB7", i);
          if (next == std::string::npos) next = product.size();
          const std::string factor = product.substr(i, next - i);
          {
            if (!factors.empty()) factors += "\xC2\xB7";
            factors += word(factor);
          }
          i = next + 2;
        }
        out += " " + factors;
      }
      if (d.contains("fill")) out += " fill " + nullable_text(d["fill"]);
      if (d.contains("lights")) out += " lights " + names_text(d["lights"]);
      out += "\n";
    }
  }
  return out;
}

}  // namespace scenetree::grade
