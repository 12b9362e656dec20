#include <scenetree/grade/submission.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <utility>

#include <scenetree/core/error.hpp>
#include <scenetree/core/portability.hpp>
#include <scenetree/core/tree_model.hpp>
#include <scenetree/io/json_io.hpp>
#include <scenetree/io/json_reader.hpp>
#include <scenetree/io/scenegraph_io.hpp>
#include <scenetree/structures/registry.hpp>

#include <scenetree/grade/scenegraph_notation.hpp>
#include <scenetree/grade/volumes_submission.hpp>

namespace scenetree::grade {
namespace {

// A submitted tree is of a structure whose builds are graded.
std::optional<StructureKind> graded_structure(std::string_view name) {
  const std::optional<StructureKind> kind = parse_structure(name);
  if (kind && structure_facts(*kind).build_graded) return kind;
  return std::nullopt;
}

// "\"kdtree\", \"quadtree\" or \"bvh\"" for the messages.
std::string graded_structure_names() {
  std::vector<std::string> names;
  for (const StructureKind kind : structure_kinds())
    if (structure_facts(kind).build_graded) names.push_back("\"" + to_string(kind) + "\"");
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

using io::json;
using io::quote;
using io::Reader;

// ===========================================================================
// JSON

std::string read_name(const Reader& at) {
  const std::string& s = at.string();
  if (s.empty()) at.fail("must not be empty");
  if (s.size() > kMaxNameLength)
    at.fail("is longer than " + std::to_string(kMaxNameLength) + " bytes");
  return s;
}

std::vector<std::string> read_names(const Reader& at, std::size_t max) {
  const std::size_t n = at.array(0, max);
  std::vector<std::string> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(read_name(at.element(i)));
  return out;
}

std::string read_case(const Reader& at) {
  const std::string& s = at.string();
  if (s == "near" || s == "6.1") return "near";
  if (s == "far" || s == "6.2") return "far";
  if (s == "both" || s == "6.3") return "both";
  at.fail("expected \"near\" (6.1), \"far\" (6.2) or \"both\" (6.3), got " + quote(s));
}

SubmittedStep read_step(const Reader& at, std::size_t index) {
  const io::ObjectReader r(
      at, {"action", "node", "label", "case", "pushed", "stack", "tested", "pruned"});
  SubmittedStep step;
  step.where = at.pointer();
  if (auto action = r.optional("action")) {
    const std::string& a = action->string();
    if (a == "start") {
      if (index != 0) action->fail("only the first step can be the start");
      step.start = true;
    } else if (a == "prune") {
      step.pruned = true;
    } else if (a != "inner" && a != "leaf") {
      action->fail("expected \"start\", \"inner\", \"leaf\" or \"prune\", got " + quote(a));
    }
  }
  auto node = r.optional("node");
  if (!node) node = r.optional("label");
  if (!step.start) {
    if (!node) at.fail("missing member \"node\" (the label of the node taken from the stack)");
    step.node = read_name(*node);
  } else if (node) {
    node->fail("the start step pops no node: give only its \"stack\"");
  }
  if (auto c = r.optional("case")) step.kd_case = read_case(*c);
  if (auto p = r.optional("pushed")) step.pushed = read_names(*p, 64);
  if (auto s = r.optional("stack")) step.stack = read_names(*s, 10000);
  if (auto t = r.optional("tested")) step.tested = read_names(*t, 100000);
  if (auto p = r.optional("pruned")) step.pruned = step.pruned || p->boolean();
  if (step.start && step.pruned) at.fail("the start step prunes no node");
  return step;
}

struct TreeReading {
  SubmittedTree tree;
};

void read_node(const Reader& at, int depth, SubmittedTree& tree) {
  if (depth > kMaxSubmittedDepth)
    at.fail("the tree is deeper than " + std::to_string(kMaxSubmittedDepth) + " levels");
  if (tree.nodes.size() >= kMaxTreeNodes)
    at.fail("the tree has more than " + std::to_string(kMaxTreeNodes) + " nodes");
  const io::ObjectReader r(at, {"id", "label", "cell", "box", "split", "children", "objects"});
  const int id = static_cast<int>(tree.nodes.size());
  tree.nodes.emplace_back();
  tree.nodes.back().depth = depth;
  tree.nodes.back().where = at.pointer();
  if (auto v = r.optional("id")) v->integer(0, 1 << 30);
  if (auto v = r.optional("label")) v->string();
  if (auto v = r.optional("cell")) v->rect();
  if (auto v = r.optional("box")) {
    if (tree.structure != StructureKind::bvh) v->fail("only a BVH's nodes have a \"box\"");
    tree.nodes.back().box = v->rect();
  }
  const auto split = r.optional("split");
  const auto children = r.optional("children");
  if (children) {
    if (auto objects = r.optional("objects"))
      objects->fail("only leaves list objects; this node has children");
    const std::size_t n = children->array(1, tree.structure == StructureKind::bvh ? 64 : 4);
    if (tree.structure == StructureKind::bvh) {
      if (split) split->fail("a BVH node has no \"split\": its children are groups of bodies");
    } else if (tree.structure == StructureKind::kdtree) {
      if (!split) at.fail("a kD-tree node with \"children\" needs a \"split\"");
      const io::ObjectReader s(*split, {"axis", "at"});
      const Reader axis = s.required("axis");
      if (axis.string() != "x" && axis.string() != "y")
        axis.fail("expected \"x\" or \"y\", got " + quote(axis.string()));
      tree.nodes[id].axis = axis.string() == "x" ? 0 : 1;
      tree.nodes[id].at = s.required("at").coordinate();
      if (n != 2)
        children->fail("a kD-tree inner node has 2 children [low side, high side], got " +
                       std::to_string(n));
    } else {
      if (split) split->fail("a quadtree node splits at its cell's centre: no \"split\"");
      if (n != 4)
        children->fail("a quadtree inner node has 4 children [SW, SE, NW, NE], got " +
                       std::to_string(n));
    }
    tree.nodes[id].inner = true;
    for (std::size_t i = 0; i < n; ++i) {
      tree.nodes[id].children.push_back(static_cast<int>(tree.nodes.size()));
      read_node(children->element(i), depth + 1, tree);
    }
    return;
  }
  if (split) at.fail("a node with a \"split\" needs \"children\": [low side, high side]");
  if (auto objects = r.optional("objects")) {
    std::vector<std::string> ids = read_names(*objects, 100000);
    for (std::size_t i = 0; i < ids.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (ids[i] == ids[j]) objects->element(i).fail("duplicate body " + quote(ids[i]));
    tree.nodes[id].objects = std::move(ids);
  }
}

SubmittedTree read_tree(const Reader& at) {
  const io::ObjectReader r(at, {"format", "structure", "bounds", "root", "stats"});
  if (auto f = r.optional("format"))
    if (f->string() != io::kTreeFormat)
      f->fail("expected \"" + std::string(io::kTreeFormat) + "\", got " + quote(f->string()));
  SubmittedTree tree;
  tree.where = at.pointer();
  const Reader structure = r.required("structure");
  tree.structure = graded_structure(structure.string());
  if (!tree.structure)
    structure.fail("expected " + graded_structure_names() + ", got " + quote(structure.string()));
  if (auto b = r.optional("bounds")) b->rect();
  if (auto s = r.optional("stats"))
    if (!s->value().is_object()) s->fail("expected an object, got " + io::describe(s->value()));
  read_node(r.required("root"), 0, tree);
  return tree;
}

// ===========================================================================
// Text

// Byte offset to "line L, column C" with columns in UTF-8 characters.
std::string position(const std::string& text, std::size_t offset) {
  return io::line_column(text, offset);
}

bool valid_utf8(const std::string& s, std::size_t& bad) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    int n = 0;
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
    for (int k = 1; k <= n; ++k) {
      if (i + static_cast<std::size_t>(k) >= s.size() ||
          (static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) {
        bad = i;
        return false;
      }
    }
    i += static_cast<std::size_t>(n) + 1;
  }
  return true;
}

struct Token {
  std::string text;
  std::size_t offset = 0;  ///< in the whole text
};

class TextParser {
 public:
  TextParser(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  Submission parse();

 private:
  [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
    throw InputError(file_, position(text_, offset), message);
  }
  // Words of [begin, end), split at blanks (and at commas when `commas`).
  std::vector<Token> words(std::size_t begin, std::size_t end, bool commas) const;
  void step_line(std::size_t begin, std::size_t colon, std::size_t end);
  void tree_line(std::size_t begin, std::size_t end, int indent);
  void finish_tree();
  std::string name_token(const Token& t) const;

  const std::string& text_;
  const std::string& file_;
  Submission sub_;
  bool in_tree_ = false;
  bool steps_begun_ = false;
  struct Open {
    int indent;
    int node;
  };
  std::vector<Open> open_;
  std::vector<std::size_t> node_offsets_;
};

std::vector<Token> TextParser::words(std::size_t begin, std::size_t end, bool commas) const {
  std::vector<Token> out;
  std::size_t i = begin;
  while (i < end) {
    while (i < end && (text_[i] == ' ' || text_[i] == '\t' || (commas && text_[i] == ','))) ++i;
    if (i >= end) break;
    const std::size_t start = i;
    while (i < end && text_[i] != ' ' && text_[i] != '\t' && !(commas && text_[i] == ',')) ++i;
    out.push_back({text_.substr(start, i - start), start});
  }
  return out;
}

std::string TextParser::name_token(const Token& t) const {
  if (t.text.size() > kMaxNameLength)
    fail(t.offset, "a name longer than " + std::to_string(kMaxNameLength) + " bytes");
  for (const char c : t.text)
    if (static_cast<unsigned char>(c) < 0x20) fail(t.offset, "a control character in a name");
  if (t.text == "{}" || t.text == "empty") return kEmptyLeafLabel;
  return t.text;
}

std::string case_of(const std::string& word) {
  if (word == "near" || word == "6.1" || word == "6(1)") return "near";
  if (word == "far" || word == "6.2" || word == "6(2)") return "far";
  if (word == "both" || word == "6.3" || word == "6(3)") return "both";
  return "";
}

void TextParser::step_line(std::size_t begin, std::size_t colon, std::size_t end) {
  if (sub_.steps.size() >= kMaxSteps)
    fail(begin, "more than " + std::to_string(kMaxSteps) + " steps");
  SubmittedStep step;
  step.where = position(text_, begin);
  const std::vector<Token> head = words(begin, colon, false);
  if (head.size() != 1)
    fail(head.empty() ? begin : head[1].offset,
         "expected one node label before \":\" (like \"1:\" or \"A:\")");
  if (head[0].text == "start") {
    if (!sub_.steps.empty() || steps_begun_)
      fail(head[0].offset, "only the first step can be the start");
    step.start = true;
  } else {
    step.node = name_token(head[0]);
  }
  steps_begun_ = true;
  // Clauses separated by ";".
  std::size_t i = colon + 1;
  while (i <= end) {
    std::size_t semi = text_.find(';', i);
    if (semi == std::string::npos || semi > end) semi = end;
    const std::vector<Token> clause = words(i, semi, false);
    if (!clause.empty()) {
      const Token& key = clause.front();
      const std::string c = case_of(key.text);
      auto list = [&](bool commas) {
        std::vector<std::string> out;
        const std::size_t from = key.offset + key.text.size();
        for (const Token& t : words(from, semi, commas))
          if (t.text != "-") out.push_back(name_token(t));
        return out;
      };
      auto once = [&](bool already) {
        if (already) fail(key.offset, "\"" + key.text + "\" given twice in one step");
      };
      if (!c.empty()) {
        once(step.kd_case.has_value());
        if (clause.size() > 1) fail(clause[1].offset, "expected \";\" after the case");
        step.kd_case = c;
      } else if (key.text == "push" || key.text == "pushed") {
        once(step.pushed.has_value());
        step.pushed = list(false);
      } else if (key.text == "stack") {
        once(step.stack.has_value());
        step.stack = list(false);
      } else if (key.text == "test" || key.text == "tested") {
        once(step.tested.has_value());
        step.tested = list(true);
      } else if (key.text == "prune" || key.text == "pruned" || key.text == "drop") {
        once(step.pruned);
        if (clause.size() > 1) fail(clause[1].offset, "expected \";\" after \"prune\"");
        step.pruned = true;
      } else {
        fail(key.offset,
             "expected a case (near, far, both, or 6.1, 6.2, 6.3), \"push\", \"stack\", "
             "\"test\" or \"prune\", got " +
                 quote(key.text));
      }
    }
    i = semi + 1;
  }
  if (step.start && (step.kd_case || step.pushed || step.tested || step.pruned))
    fail(begin, "the start step has only a \"stack\"");
  sub_.steps.push_back(std::move(step));
  sub_.has_steps = true;
}

void TextParser::tree_line(std::size_t begin, std::size_t end, int indent) {
  SubmittedTree& tree = sub_.trees.back();
  std::vector<Token> tokens = words(begin, end, false);
  // An optional position tag: "low:", "high:", "SW:", "SE:", "NW:", "NE:".
  std::string tag;
  static const char* const kTags[] = {"low:", "high:", "SW:", "SE:", "NW:", "NE:"};
  for (const char* t : kTags) {
    if (!tokens.empty() && tokens.front().text == t) {
      tag = tokens.front().text.substr(0, tokens.front().text.size() - 1);
      tokens.erase(tokens.begin());
      break;
    }
  }
  if (tokens.empty()) fail(begin, "expected a node after the position tag");
  while (!open_.empty() && open_.back().indent >= indent) open_.pop_back();
  int parent = -1;
  if (open_.empty()) {
    if (!tree.nodes.empty())
      fail(tokens[0].offset, "a second root: indent this node under the node it belongs to");
  } else {
    parent = open_.back().node;
    const SubmittedNode& p = tree.nodes[parent];
    if (!p.inner)
      fail(tokens[0].offset, "the node above (" + position(text_, node_offsets_[parent]) +
                                 ") is a leaf: only a cut or a split has children");
    const std::size_t max = tree.structure == StructureKind::quadtree ? 4
                            : tree.structure == StructureKind::bvh    ? 64
                                                                      : 2;
    if (p.children.size() >= max)
      fail(tokens[0].offset,
           tree.structure == StructureKind::quadtree
               ? "a fifth child: a quadtree split has 4 children (SW, SE, NW, NE)"
           : tree.structure == StructureKind::bvh
               ? "a 65th member: a BVH group has at most 64"
               : "a third child: a kD-tree cut has 2 children (low side, high side)");
  }
  if (tree.nodes.size() >= kMaxTreeNodes)
    fail(tokens[0].offset, "more than " + std::to_string(kMaxTreeNodes) + " nodes");
  SubmittedNode node;
  node.depth = parent < 0 ? 0 : tree.nodes[parent].depth + 1;
  if (node.depth > kMaxSubmittedDepth)
    fail(tokens[0].offset, "deeper than " + std::to_string(kMaxSubmittedDepth) + " levels");
  node.where = position(text_, tokens[0].offset);
  if (!tag.empty()) {
    static const char* const kKd[] = {"low", "high"};
    static const char* const kQuad[] = {"SW", "SE", "NW", "NE"};
    const std::size_t place = parent < 0 ? 0 : tree.nodes[parent].children.size();
    const bool quad = tree.structure == StructureKind::quadtree;
    if (parent < 0) fail(begin, "the root has no position tag");
    const char* want = quad ? kQuad[place] : (place < 2 ? kKd[place] : "");
    if (tag != want)
      fail(begin, std::string("expected ") + want + " here (children come in the order " +
                      (quad ? "SW, SE, NW, NE" : "low, high") + "), got " + tag);
  }
  // Join the rest: "x = 5" and "x=5" alike.
  std::string body;
  for (const Token& t : tokens) body += (body.empty() ? "" : " ") + t.text;
  std::string compact;
  for (const char c : body)
    if (c != ' ') compact += c;
  const std::size_t at_offset = tokens[0].offset;
  if ((compact.starts_with("x=") || compact.starts_with("y=")) && compact.size() > 2) {
    if (!tree.structure) tree.structure = StructureKind::kdtree;
    if (tree.structure != StructureKind::kdtree)
      fail(at_offset, "a quadtree splits at the centre: write \"split\", not a cut");
    node.inner = true;
    node.axis = compact[0] == 'x' ? 0 : 1;
    const std::string number = compact.substr(2);
    const char* first = number.data();
    const char* last = number.data() + number.size();
    if (*first == '+') ++first;
    const auto [ptr, error] = scenetree::from_chars(first, last, node.at);
    if (error != std::errc{} || ptr != last || !std::isfinite(node.at) ||
        std::fabs(node.at) > io::kMaxCoordinate)
      fail(at_offset, "expected a number after \"" + compact.substr(0, 2) +
                          "\" (like x=5 or y=2.5, at most 1e15), got " + quote(number));
  } else if ((!tree.structure || tree.structure == StructureKind::bvh) &&
             ((tokens[0].text == "group" &&
               (tokens.size() == 1 || tokens[1].text.starts_with("["))) ||
              tokens[0].text.starts_with("group["))) {
    // A BVH group, optionally with its box: "group", "group [0, 0, 5, 4]".
    if (!tree.structure) tree.structure = StructureKind::bvh;
    node.inner = true;
    std::string numbers = body.substr(5);
    for (char& c : numbers)
      if (c == '[' || c == ']' || c == ',' || c == ';') c = ' ';
    std::vector<double> values;
    std::size_t k = 0;
    while (k < numbers.size()) {
      while (k < numbers.size() && numbers[k] == ' ') ++k;
      if (k >= numbers.size()) break;
      std::size_t e = k;
      while (e < numbers.size() && numbers[e] != ' ') ++e;
      double v = 0;
      const char* first = numbers.data() + k;
      if (*first == '+') ++first;
      const auto [ptr, error] = scenetree::from_chars(first, numbers.data() + e, v);
      if (error != std::errc{} || ptr != numbers.data() + e || !std::isfinite(v) ||
          std::fabs(v) > io::kMaxCoordinate)
        fail(at_offset, "expected the group's box as four numbers [xmin, ymin, xmax, ymax], got " +
                            quote(numbers.substr(k, e - k)));
      values.push_back(v);
      k = e;
    }
    if (!values.empty()) {
      if (values.size() != 4 || values[0] > values[2] || values[1] > values[3])
        fail(at_offset, "expected the group's box as [xmin, ymin, xmax, ymax] with min <= max");
      node.box = Rect{{values[0], values[1]}, {values[2], values[3]}};
    }
  } else if (compact == "split" || compact == "+") {
    if (!tree.structure) tree.structure = StructureKind::quadtree;
    if (tree.structure != StructureKind::quadtree)
      fail(at_offset, "a kD-tree node cuts across an axis: write x=NUMBER or y=NUMBER");
    node.inner = true;
  } else if (compact.find('=') != std::string::npos) {
    fail(at_offset, "expected a cut x=NUMBER or y=NUMBER, got " + quote(body));
  } else {
    // A leaf: its bodies, separated by blanks or commas; "-" or "∅" when empty.
    for (const Token& t : words(tokens[0].offset, end, true)) {
      if (t.text == "-" || t.text == kEmptyLeafLabel || t.text == "{}" || t.text == "empty")
        continue;
      const std::string id = name_token(t);
      for (const std::string& o : node.objects)
        if (o == id) fail(t.offset, "body " + quote(id) + " listed twice in one leaf");
      node.objects.push_back(id);
    }
  }
  const int id = static_cast<int>(tree.nodes.size());
  if (parent >= 0) tree.nodes[parent].children.push_back(id);
  tree.nodes.push_back(std::move(node));
  node_offsets_.push_back(at_offset);
  open_.push_back({indent, id});
}

void TextParser::finish_tree() {
  if (!in_tree_) return;
  in_tree_ = false;
  open_.clear();
  SubmittedTree& tree = sub_.trees.back();
  if (tree.nodes.empty())
    throw InputError(file_, tree.where, "the tree has no nodes: write them on indented lines");
  if (!tree.structure) tree.structure = StructureKind::kdtree;
  for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
    const SubmittedNode& n = tree.nodes[i];
    if (!n.inner) continue;
    if (tree.structure == StructureKind::bvh) {
      if (n.children.empty())
        fail(node_offsets_[i], "this group has no members: indent its children below it");
      continue;
    }
    const std::size_t want = tree.structure == StructureKind::quadtree ? 4 : 2;
    if (n.children.size() != want)
      fail(node_offsets_[i], "this node has " + std::to_string(n.children.size()) +
                                 " child(ren); " +
                                 (tree.structure == StructureKind::quadtree
                                      ? "a quadtree split has 4 (SW, SE, NW, NE)"
                                      : "a kD-tree cut has 2 (low side, high side)") +
                                 ", indented below it");
  }
  node_offsets_.clear();
}

Submission TextParser::parse() {
  sub_.file = file_;
  std::size_t bad = 0;
  if (!valid_utf8(text_, bad)) fail(bad, "not UTF-8 text");
  std::size_t begin = 0;
  while (begin <= text_.size()) {
    std::size_t end = text_.find('\n', begin);
    if (end == std::string::npos) end = text_.size();
    std::size_t line_end = end;
    if (line_end > begin && text_[line_end - 1] == '\r') --line_end;
    // A comment runs from "#" to the end of the line.
    const std::size_t hash = text_.find('#', begin);
    if (hash != std::string::npos && hash < line_end) line_end = hash;
    int indent = 0;
    std::size_t i = begin;
    while (i < line_end && (text_[i] == ' ' || text_[i] == '\t')) {
      indent = text_[i] == '\t' ? (indent / 8 + 1) * 8 : indent + 1;
      ++i;
    }
    for (std::size_t k = i; k < line_end; ++k)
      if (static_cast<unsigned char>(text_[k]) < 0x20 && text_[k] != '\t')
        fail(k, "a control character");
    if (i < line_end) {
      const std::vector<Token> tokens = words(i, line_end, false);
      std::string key = tokens[0].text;
      if (key.size() > 1 && key.back() == ':') key.pop_back();
      // A volume line ("circle A center ...", "node 0.2 ..."): volumes_submission.cpp.
      const bool volume_line = tokens[0].text.back() != ':' && is_volume_keyword(key);
      const bool keyword =
          key == "exercise" || key == "student" || key == "result" || key == "tree" || volume_line;
      if (in_tree_ && (indent > 0 || !keyword)) {
        tree_line(i, line_end, indent);
      } else if (volume_line) {
        finish_tree();
        read_volume_line(text_, i, line_end, file_, sub_);
      } else if (keyword) {
        finish_tree();
        std::vector<Token> rest(tokens.begin() + 1, tokens.end());
        if (tokens[0].text.back() != ':' && !rest.empty() && rest[0].text == ":")
          rest.erase(rest.begin());
        if (key == "tree") {
          if (rest.size() > 1) fail(rest[1].offset, "expected only the structure after \"tree\"");
          sub_.trees.emplace_back();
          sub_.trees.back().where = position(text_, i);
          if (!rest.empty()) {
            sub_.trees.back().structure = graded_structure(rest[0].text);
            if (!sub_.trees.back().structure)
              fail(rest[0].offset,
                   "expected " + graded_structure_names() + ", got " + quote(rest[0].text));
          }
          if (sub_.trees.size() > 16) fail(i, "more than 16 trees");
          in_tree_ = true;
        } else if (key == "student" && rest.size() > 1) {
          // A name as people write it: "student Jan Novák".
          std::string name;
          for (const Token& t : rest) name += (name.empty() ? "" : " ") + name_token(t);
          if (name.size() > kMaxNameLength)
            fail(rest[0].offset, "a name longer than " + std::to_string(kMaxNameLength) + " bytes");
          sub_.student = name;
        } else if (key == "result" &&
                   (rest.size() > 1 ||
                    (rest.size() == 1 && rest[0].text.find(',') != std::string::npos))) {
          // A point query's result: every body holding the point.
          if (sub_.has_result) fail(i, "a second result");
          sub_.has_result = true;
          for (const Token& t : words(rest[0].offset, line_end, true))
            sub_.result_set.push_back(name_token(t));
          sub_.result = sub_.result_set.front();
        } else {
          if (rest.size() != 1)
            fail(rest.empty() ? line_end : rest[1].offset,
                 "expected one word after \"" + key + "\"");
          const std::string value = name_token(rest[0]);
          if (key == "exercise") {
            sub_.exercise = value;
          } else if (key == "student") {
            sub_.student = value;
          } else {
            if (sub_.has_result) fail(i, "a second result");
            sub_.has_result = true;
            if (value != "none" && value != "-") {
              sub_.result = value;
              sub_.result_set = {value};
            }
          }
        }
      } else {
        const std::size_t colon = text_.find(':', i);
        if (colon == std::string::npos || colon >= line_end)
          fail(i, "expected a step \"LABEL: ...\", or exercise, student, result or tree; got " +
                      quote(tokens[0].text));
        step_line(i, colon, line_end);
      }
    }
    if (end >= text_.size()) break;
    begin = end + 1;
  }
  finish_tree();
  if (!sub_.has_steps && !sub_.has_result && sub_.trees.empty() && sub_.volumes.empty() &&
      sub_.circle_nodes.empty() && !sub_.children_range)
    throw InputError(file_, "line 1, column 1",
                     "no steps, result, tree or volumes: the notation is described in "
                     "docs/notation.md");
  return std::move(sub_);
}

// ===========================================================================
// Writing

std::string join(const std::vector<std::string>& names, const char* separator) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

json names_json(const std::vector<std::string>& names) {
  json a = json::array();
  for (const std::string& n : names) a.push_back(n);
  return a;
}

json node_json(const SubmittedTree& tree, int id) {
  const SubmittedNode& n = tree.nodes[id];
  json j = json::object();
  if (n.inner) {
    if (tree.structure == StructureKind::kdtree)
      j["split"] = {{"axis", n.axis == 0 ? "x" : "y"}, {"at", io::number_to_json(n.at)}};
    if (n.box) j["box"] = io::rect_to_json(*n.box);
    json children = json::array();
    for (int c : n.children) children.push_back(node_json(tree, c));
    j["children"] = std::move(children);
  } else {
    if (n.box) j["box"] = io::rect_to_json(*n.box);
    j["objects"] = names_json(n.objects);
  }
  return j;
}

void node_text(const SubmittedTree& tree, int id, int indent, std::string& out) {
  const SubmittedNode& n = tree.nodes[id];
  out += std::string(static_cast<std::size_t>(indent), ' ');
  if (n.inner && tree.structure == StructureKind::bvh) {
    out += "group";
    if (n.box)
      out += " [" + io::format_number(n.box->min.x) + ", " + io::format_number(n.box->min.y) +
             ", " + io::format_number(n.box->max.x) + ", " + io::format_number(n.box->max.y) + "]";
  } else if (n.inner) {
    out += tree.structure == StructureKind::kdtree
               ? std::string(n.axis == 0 ? "x=" : "y=") + io::format_number(n.at)
               : std::string("split");
  } else {
    out += n.objects.empty() ? std::string("-") : join(n.objects, " ");
  }
  out += "\n";
  for (int c : n.children) node_text(tree, c, indent + 2, out);
}

}  // namespace

Submission submission_from_json(const json& value, const std::string& file) {
  const Reader root(value, file, "");
  // A scene graph handed in as it is: the submission of a scene-graph exercise.
  if (value.is_object() && value.contains("format") && value["format"] == io::kSceneGraphFormat) {
    Submission sub;
    sub.file = file;
    sub.graph = value;
    sub.graph_pointer = "";
    return sub;
  }
  const io::ObjectReader r(
      root, {"format", "exercise", "student", "steps", "result", "tree", "trees", "graph", "order",
             "drawn", "volumes", "hierarchy", "children"});
  Submission sub;
  sub.file = file;
  // Scene graphs: read (and checked) by the scene-graph grader.
  if (auto v = r.optional("graph")) sub.graph = v->value();
  if (auto v = r.optional("order")) sub.order = v->value();
  if (auto v = r.optional("drawn")) sub.drawn = v->value();
  // Bounding volumes: volumes_submission.cpp.
  if (auto v = r.optional("volumes")) read_volumes_json(*v, sub);
  if (auto v = r.optional("hierarchy")) read_hierarchy_json(*v, sub);
  if (auto v = r.optional("children")) read_children_json(*v, sub);
  const Reader format = r.required("format");
  if (format.string() != kSubmissionFormat)
    format.fail("expected \"" + std::string(kSubmissionFormat) + "\", got " +
                quote(format.string()));
  if (auto v = r.optional("exercise")) sub.exercise = read_name(*v);
  if (auto v = r.optional("student")) sub.student = read_name(*v);
  if (auto v = r.optional("steps")) {
    const std::size_t n = v->array(0, kMaxSteps);
    sub.has_steps = true;
    for (std::size_t i = 0; i < n; ++i) sub.steps.push_back(read_step(v->element(i), i));
  }
  if (auto v = r.optional("result")) {
    sub.has_result = true;
    if (v->value().is_array()) {
      // A point query: every body that holds the point.
      sub.result_set = read_names(*v, 100000);
      if (!sub.result_set.empty()) sub.result = sub.result_set.front();
    } else if (!v->is_null()) {
      sub.result = read_name(*v);
      sub.result_set = {*sub.result};
    }
  }
  if (auto v = r.optional("tree")) sub.trees.push_back(read_tree(*v));
  if (auto v = r.optional("trees")) {
    const std::size_t n = v->array(1, 16);
    for (std::size_t i = 0; i < n; ++i) sub.trees.push_back(read_tree(v->element(i)));
  }
  if (!sub.has_steps && !sub.has_result && sub.trees.empty() && sub.graph.is_null() &&
      sub.order.is_null() && sub.volumes.empty() && sub.circle_nodes.empty() && !sub.children_range)
    root.fail(
        "a submission needs \"steps\" and \"result\" (a traversal), \"tree\" (a build), "
        "\"graph\" or \"order\" (a scene graph), \"volumes\" or \"hierarchy\" (bounding "
        "volumes)");
  return sub;
}

json submission_to_json(const Submission& sub) {
  json j = json::object();
  j["format"] = kSubmissionFormat;
  if (!sub.exercise.empty()) j["exercise"] = sub.exercise;
  if (!sub.student.empty()) j["student"] = sub.student;
  if (sub.has_steps) {
    json steps = json::array();
    for (const SubmittedStep& s : sub.steps) {
      json step = json::object();
      if (s.start)
        step["action"] = "start";
      else
        step["node"] = s.node;
      if (s.kd_case) step["case"] = *s.kd_case;
      if (s.pushed) step["pushed"] = names_json(*s.pushed);
      if (s.tested) step["tested"] = names_json(*s.tested);
      if (s.pruned) step["pruned"] = true;
      if (s.stack) step["stack"] = names_json(*s.stack);
      steps.push_back(std::move(step));
    }
    j["steps"] = std::move(steps);
  }
  if (sub.has_result && !sub.result_set.empty() &&
      (sub.result_set.size() > 1 || !sub.result || *sub.result != sub.result_set.front()))
    j["result"] = names_json(sub.result_set);
  else if (sub.has_result)
    j["result"] = sub.result ? json(*sub.result) : json(nullptr);
  if (!sub.graph.is_null()) j["graph"] = sub.graph;
  if (!sub.order.is_null()) j["order"] = sub.order;
  if (!sub.drawn.is_null()) j["drawn"] = sub.drawn;
  volumes_to_json(sub, j);
  auto tree_json = [](const SubmittedTree& t) {
    json tj = json::object();
    tj["format"] = io::kTreeFormat;
    tj["structure"] = to_string(t.structure.value_or(StructureKind::kdtree));
    tj["root"] = node_json(t, 0);
    return tj;
  };
  if (sub.trees.size() == 1) j["tree"] = tree_json(sub.trees[0]);
  if (sub.trees.size() > 1) {
    json trees = json::array();
    for (const SubmittedTree& t : sub.trees) trees.push_back(tree_json(t));
    j["trees"] = std::move(trees);
  }
  return j;
}

Submission submission_from_text(const std::string& text, const std::string& file) {
  if (is_scenegraph_text(text)) return scenegraph_submission_from_text(text, file);
  TextParser parser(text, file);
  return parser.parse();
}

std::string submission_to_text(const Submission& sub) {
  if (!sub.graph.is_null() || !sub.order.is_null() || !sub.drawn.is_null())
    return scenegraph_submission_to_text(sub);
  std::string out;
  if (!sub.exercise.empty()) out += "exercise " + sub.exercise + "\n";
  if (!sub.student.empty()) out += "student " + sub.student + "\n";
  for (const SubmittedStep& s : sub.steps) {
    std::vector<std::string> clauses;
    if (s.kd_case) clauses.push_back(*s.kd_case);
    if (s.pushed) clauses.push_back("push " + join(*s.pushed, " "));
    if (s.tested) clauses.push_back("test " + (s.tested->empty() ? "-" : join(*s.tested, " ")));
    if (s.pruned) clauses.push_back("prune");
    if (s.stack) clauses.push_back("stack " + (s.stack->empty() ? "-" : join(*s.stack, " ")));
    out += (s.start ? std::string("start") : s.node) + ":" +
           (clauses.empty() ? std::string() : " " + join(clauses, "; ")) + "\n";
  }
  if (sub.has_result)
    out += "result " +
           (sub.result_set.size() > 1 ? join(sub.result_set, " ")
            : sub.result              ? *sub.result
                                      : std::string("none")) +
           "\n";
  for (const SubmittedTree& t : sub.trees) {
    out += "tree " + to_string(t.structure.value_or(StructureKind::kdtree)) + "\n";
    if (!t.nodes.empty()) node_text(t, 0, 2, out);
  }
  out += volumes_to_text(sub);
  return out;
}

Submission parse_submission(const std::string& text, const std::string& file) {
  if (text.size() > kMaxSubmissionBytes)
    throw InputError(file, "", "the submission is larger than 1 MiB");
  std::size_t i = 0;
  while (i < text.size() &&
         (text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r'))
    ++i;
  // A UTF-8 byte order mark, as some editors write it.
  if (text.compare(i, 3, "\xEF\xBB\xBF") == 0) {
    const std::string rest = text.substr(i + 3);
    return parse_submission(rest, file);
  }
  if (i < text.size() && text[i] == '{')
    return submission_from_json(io::parse_json(text, file), file);
  return submission_from_text(text, file);
}

Submission read_submission(const std::string& path) {
  return parse_submission(io::read_text_file(path), path);
}

namespace {

// Letters with diacritics (Czech, Slovak, German, Polish, ...) as their base
// letter: "Novák" is the folder "Novak", not "Nov__k".
const char* ascii_of(std::uint32_t cp) {
  static const std::pair<const char*, const char*> table[] = {
      {"áàâäãåą", "a"}, {"ÁÀÂÄÃÅĄ", "A"}, {"čćç", "c"},    {"ČĆÇ", "C"},    {"ď", "d"},
      {"Ď", "D"},       {"éěèêëę", "e"},  {"ÉĚÈÊËĘ", "E"}, {"íìîï", "i"},   {"ÍÌÎÏ", "I"},
      {"ľĺł", "l"},     {"ĽĹŁ", "L"},     {"ňńñ", "n"},    {"ŇŃÑ", "N"},    {"óòôöõő", "o"},
      {"ÓÒÔÖÕŐ", "O"},  {"řŕ", "r"},      {"ŘŔ", "R"},     {"šś", "s"},     {"ŠŚ", "S"},
      {"ť", "t"},       {"Ť", "T"},       {"úůùûüű", "u"}, {"ÚŮÙÛÜŰ", "U"}, {"ýÿ", "y"},
      {"Ý", "Y"},       {"žźż", "z"},     {"ŽŹŻ", "Z"},    {"ß", "ss"}};
  for (const auto& [letters, ascii] : table) {
    const std::string s = letters;
    for (std::size_t i = 0; i < s.size();) {
      const unsigned char c = static_cast<unsigned char>(s[i]);
      const std::size_t len = c < 0xE0 ? 2 : 3;
      std::uint32_t v = c & (len == 2 ? 0x1F : 0x0F);
      for (std::size_t k = 1; k < len; ++k)
        v = v << 6 | (static_cast<unsigned char>(s[i + k]) & 0x3F);
      if (v == cp) return ascii;
      i += len;
    }
  }
  return nullptr;
}

}  // namespace

std::string safe_file_name(const std::string& id) {
  std::string out;
  for (std::size_t i = 0; i < id.size();) {
    const unsigned char c = static_cast<unsigned char>(id[i]);
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '-' || c == '_';
    if (c < 0x80) {
      out += ok ? static_cast<char>(c) : '_';
      ++i;
      continue;
    }
    // A UTF-8 sequence: one character, one letter or one '_'.
    std::size_t len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
    std::uint32_t cp = len == 1 ? 0 : c & (0x7F >> len);
    for (std::size_t k = 1; k < len; ++k) {
      if (i + k >= id.size() || (static_cast<unsigned char>(id[i + k]) & 0xC0) != 0x80) {
        len = k;
        cp = 0;
        break;
      }
      cp = cp << 6 | (static_cast<unsigned char>(id[i + k]) & 0x3F);
    }
    const char* ascii = ascii_of(cp);
    out += ascii ? ascii : "_";
    i += len;
  }
  while (!out.empty() && out.front() == '.') out.erase(out.begin());
  if (out.size() > 64) out.resize(64);
  if (out.empty()) out = "student";
  if (out != id) {
    // FNV-1a of the original id: different ids stay different files.
    std::uint32_t h = 2166136261u;
    for (const char c : id) {
      h ^= static_cast<unsigned char>(c);
      h *= 16777619u;
    }
    static const char hex[] = "0123456789abcdef";
    std::string tag;
    for (int k = 0; k < 8; ++k) tag += hex[(h >> (28 - 4 * k)) & 15];
    out += "-" + tag;
  }
  return out;
}

}  // namespace scenetree::grade
