#include <scenetree/grade/volumes_submission.hpp>

#include <cctype>
#include <charconv>
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>

#include <scenetree/core/error.hpp>
#include <scenetree/core/portability.hpp>
#include <scenetree/io/json_io.hpp>

namespace scenetree::grade {
namespace {

using io::json;
using io::quote;
using io::Reader;

// Generous limits: a polygon typed by hand has a few corners.
constexpr std::size_t kMaxCorners = 1000;
constexpr std::size_t kMaxCircleNodes = 4000;

// "circle", "aabb", "obb", "kdop" (also "8-dop", "8dop", "dop"), "hull".
std::optional<VolumeKind> kind_of(const std::string& word) {
  if (word == "circle") return VolumeKind::circle;
  if (word == "aabb" || word == "box") return VolumeKind::aabb;
  if (word == "obb") return VolumeKind::obb;
  if (word == "kdop" || word == "8-dop" || word == "8dop" || word == "dop") return VolumeKind::kdop;
  if (word == "hull") return VolumeKind::hull;
  return std::nullopt;
}

struct Word {
  std::string text;
  std::size_t offset = 0;
};

class LineReader {
 public:
  LineReader(const std::string& text, std::size_t begin, std::size_t end, const std::string& file)
      : text_(text), file_(file), end_(end) {
    // Words split at blanks, commas, semicolons and brackets: "(1, 2)" and "1 2" alike.
    std::size_t i = begin;
    auto separator = [](char c) {
      return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '(' || c == ')' || c == '[' ||
             c == ']';
    };
    while (i < end) {
      while (i < end && separator(text[i])) ++i;
      if (i >= end) break;
      const std::size_t start = i;
      while (i < end && !separator(text[i])) ++i;
      words_.push_back({text.substr(start, i - start), start});
    }
  }

  [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
    throw InputError(file_, io::line_column(text_, offset), message);
  }
  const std::vector<Word>& words() const { return words_; }
  std::size_t end() const { return end_; }

  double number(const Word& w, const std::string& what) const {
    double v = 0;
    const char* first = w.text.data();
    const char* last = w.text.data() + w.text.size();
    if (first != last && *first == '+') ++first;
    const auto [ptr, error] = scenetree::from_chars(first, last, v);
    if (error != std::errc{} || ptr != last || !std::isfinite(v) ||
        std::fabs(v) > io::kMaxCoordinate)
      fail(w.offset, "expected " + what + " (a number, at most 1e15), got " + quote(w.text));
    return v;
  }

 private:
  const std::string& text_;
  const std::string& file_;
  std::size_t end_;
  std::vector<Word> words_;
};

SubmittedObjectVolumes& object_entry(Submission& sub, const std::string& object,
                                     const std::string& where) {
  for (SubmittedObjectVolumes& o : sub.volumes)
    if (o.object == object) return o;
  if (sub.volumes.size() >= 64) throw InputError(sub.file, where, "more than 64 objects");
  sub.volumes.push_back({});
  sub.volumes.back().object = object;
  sub.volumes.back().where = where;
  return sub.volumes.back();
}

// The checks the text and JSON forms share; `fail` names the place.
template <class Fail>
void check_volume(const SubmittedVolume& v, const Fail& fail) {
  switch (v.kind) {
    case VolumeKind::circle:
      if (v.circle.radius < 0) fail("a circle's radius must not be negative");
      return;
    case VolumeKind::aabb:
      if (v.points[0].x > v.points[1].x || v.points[0].y > v.points[1].y)
        fail("an AABB is xmin ymin xmax ymax with min <= max");
      return;
    case VolumeKind::obb:
      if (v.points.size() != 4) fail("an OBB has 4 corners, in order around the box");
      return;
    case VolumeKind::kdop:
      if (v.points.size() < 3 || v.points.size() > 8)
        fail("an 8-DOP has 3 to 8 corners, in order around it");
      return;
    case VolumeKind::hull:
      if (v.points.empty()) fail("a hull needs its corners, in order around it");
      if (v.points.size() > kMaxCorners)
        fail("a hull of more than " + std::to_string(kMaxCorners) + " corners");
      return;
  }
}

std::vector<int> parse_path(const std::string& text, const std::function<void(std::string)>& fail) {
  std::vector<int> path;
  std::string rest = text;
  if (rest == "root" || rest == "r") return path;
  if (rest.starts_with("root.")) rest = rest.substr(5);
  std::size_t i = 0;
  while (true) {
    if (i >= rest.size() || rest[i] < '0' || rest[i] > '3' ||
        (i + 1 < rest.size() && rest[i + 1] != '.'))
      fail(
          "expected a node's quadrant path: \"root\", or digits 0 to 3 (SW, SE, NW, NE) joined "
          "by \".\" like 0.2, got " +
          quote(text));
    path.push_back(rest[i] - '0');
    if (path.size() > static_cast<std::size_t>(kMaxSubmittedDepth))
      fail("a path deeper than " + std::to_string(kMaxSubmittedDepth) + " levels");
    if (i + 1 >= rest.size()) break;
    i += 2;
  }
  return path;
}

void add_circle_node(Submission& sub, SubmittedCircleNode node,
                     const std::function<void(std::string)>& fail) {
  if (sub.circle_nodes.size() >= kMaxCircleNodes)
    fail("more than " + std::to_string(kMaxCircleNodes) + " nodes");
  for (const SubmittedCircleNode& n : sub.circle_nodes)
    if (n.path == node.path)
      fail("node " + path_text(node.path) + " is given twice (first at " + n.where + ")");
  sub.circle_nodes.push_back(std::move(node));
}

void check_range(int lo, int hi, const std::function<void(std::string)>& fail) {
  if (lo < 0 || hi > 64 || lo > hi)
    fail("expected the children a node can have as MIN-MAX with 0 <= MIN <= MAX <= 64");
}

}  // namespace

std::string path_text(const std::vector<int>& path) {
  if (path.empty()) return "root";
  std::string out;
  for (const int q : path) {
    if (!out.empty()) out += '.';
    out += static_cast<char>('0' + q);
  }
  return out;
}

bool is_volume_keyword(const std::string& word) {
  return kind_of(word).has_value() || word == "tightest" || word == "node" || word == "leaf" ||
         word == "children";
}

void read_volume_line(const std::string& text, std::size_t begin, std::size_t end,
                      const std::string& file, Submission& sub) {
  const LineReader line(text, begin, end, file);
  const std::vector<Word>& w = line.words();
  const std::string& key = w.front().text;
  const std::string where = io::line_column(text, w.front().offset);
  auto fail_here = [&](const std::string& message) { line.fail(w.front().offset, message); };

  if (key == "children") {
    // "children 2-4", "children 2 4", "children 2 to 4".
    std::vector<Word> numbers;
    for (std::size_t i = 1; i < w.size(); ++i) {
      if (w[i].text == "to" || w[i].text == "-") continue;
      const std::size_t dash = w[i].text.find('-', 1);
      if (dash != std::string::npos) {
        numbers.push_back({w[i].text.substr(0, dash), w[i].offset});
        numbers.push_back({w[i].text.substr(dash + 1), w[i].offset + dash + 1});
      } else {
        numbers.push_back(w[i]);
      }
    }
    if (numbers.size() != 2)
      fail_here("expected \"children MIN-MAX\": how many children a node can have");
    std::array<int, 2> range{};
    for (int k = 0; k < 2; ++k) {
      const Word& n = numbers[static_cast<std::size_t>(k)];
      const auto [ptr, error] = std::from_chars(n.text.data(), n.text.data() + n.text.size(),
                                                range[static_cast<std::size_t>(k)]);
      if (error != std::errc{} || ptr != n.text.data() + n.text.size())
        line.fail(n.offset, "expected a whole number of children, got " + quote(n.text));
    }
    check_range(range[0], range[1], fail_here);
    if (sub.children_range) fail_here("a second \"children\" line");
    sub.children_range = range;
    sub.children_where = where;
    return;
  }

  if (key == "node" || key == "leaf") {
    // "node 0.2 circle 3, 4 radius 1.5" (the words "circle", "center", "radius" optional).
    if (w.size() < 2) fail_here("expected the node's path after \"" + key + "\"");
    SubmittedCircleNode node;
    node.leaf = key == "leaf";
    node.where = where;
    node.path = parse_path(w[1].text, [&](const std::string& m) { line.fail(w[1].offset, m); });
    std::vector<double> values;
    for (std::size_t i = 2; i < w.size(); ++i) {
      if (w[i].text == "circle" || w[i].text == "center" || w[i].text == "radius" ||
          w[i].text == "r")
        continue;
      if (values.size() == 3) line.fail(w[i].offset, "more than the circle's X, Y and RADIUS");
      values.push_back(line.number(w[i], "the circle's X, Y and RADIUS"));
    }
    if (values.size() != 3)
      line.fail(line.end(), "expected the node's circle: center X, Y radius R");
    node.circle = {{values[0], values[1]}, values[2]};
    if (node.circle.radius < 0) fail_here("a circle's radius must not be negative");
    add_circle_node(sub, std::move(node), fail_here);
    return;
  }

  // The volumes of an object: "KIND OBJECT numbers..." and "tightest OBJECT kinds...".
  if (w.size() < 2) fail_here("expected the object's id after \"" + key + "\"");
  if (w[1].text.size() > kMaxNameLength) line.fail(w[1].offset, "a name longer than 200 bytes");
  const std::string& id = w[1].text;
  if (kind_of(id) || std::isdigit(static_cast<unsigned char>(id[0])) || id[0] == '-' ||
      id[0] == '.' || id[0] == '+' || id == "center" || id == "radius" || id == "corners" ||
      id == "min" || id == "max" || id == "polygon")
    line.fail(w[1].offset, "expected the object's id after \"" + key + "\" (like \"" + key +
                               " A ...\"), got " + quote(w[1].text));
  SubmittedObjectVolumes& entry = object_entry(sub, w[1].text, where);

  if (key == "tightest") {
    if (!entry.tightest_where.empty())
      fail_here("a second \"tightest\" line for " + entry.object + " (first at " +
                entry.tightest_where + ")");
    for (std::size_t i = 2; i < w.size(); ++i) {
      if (w[i].text == "<" || w[i].text == ">") continue;
      const std::optional<VolumeKind> k = kind_of(w[i].text);
      if (!k)
        line.fail(w[i].offset,
                  "expected a volume: circle, aabb, obb, kdop or hull, got " + quote(w[i].text));
      for (const VolumeKind seen : entry.tightest)
        if (seen == *k) line.fail(w[i].offset, quote(w[i].text) + " listed twice");
      entry.tightest.push_back(*k);
    }
    if (entry.tightest.empty())
      line.fail(line.end(),
                "expected the volumes from the tightest, like: hull obb kdop aabb circle");
    entry.tightest_where = where;
    return;
  }

  SubmittedVolume v;
  v.kind = *kind_of(key);
  v.where = where;
  for (const SubmittedVolume& seen : entry.volumes)
    if (seen.kind == v.kind)
      fail_here(std::string("a second ") + volume_name(v.kind) + " for " + entry.object +
                " (first at " + seen.where + ")");
  std::vector<double> values;
  for (std::size_t i = 2; i < w.size(); ++i) {
    const std::string& t = w[i].text;
    if (t == "center" || t == "radius" || t == "r" || t == "corners" || t == "min" || t == "max" ||
        t == "polygon")
      continue;
    if (values.size() >= 2 * kMaxCorners) line.fail(w[i].offset, "too many numbers");
    values.push_back(line.number(w[i], "a coordinate"));
  }
  switch (v.kind) {
    case VolumeKind::circle:
      if (values.size() != 3) line.fail(line.end(), "expected: circle OBJECT center X, Y radius R");
      v.circle = {{values[0], values[1]}, values[2]};
      break;
    case VolumeKind::aabb:
      if (values.size() != 4) line.fail(line.end(), "expected: aabb OBJECT XMIN YMIN XMAX YMAX");
      v.points = {{values[0], values[1]}, {values[2], values[3]}};
      break;
    default:
      if (values.size() % 2 != 0)
        line.fail(line.end(), "expected corners as pairs (X, Y): an odd count of numbers");
      for (std::size_t i = 0; i + 1 < values.size(); i += 2)
        v.points.push_back({values[i], values[i + 1]});
      if (v.points.empty())
        line.fail(line.end(), std::string("expected the ") + volume_name(v.kind) +
                                  "'s corners (X, Y) in order around it");
  }
  check_volume(v, fail_here);
  entry.volumes.push_back(std::move(v));
}

void read_volumes_json(const Reader& at, Submission& sub) {
  const std::size_t n = at.array(1, 64);
  for (std::size_t i = 0; i < n; ++i) {
    const Reader e = at.element(i);
    const io::ObjectReader r(e, {"object", "circle", "aabb", "obb", "kdop", "hull", "tightest"});
    const Reader id = r.required("object");
    const std::string& object = id.string();
    if (object.empty() || object.size() > kMaxNameLength)
      id.fail("must be an object's id (1 to 200 bytes)");
    for (const SubmittedObjectVolumes& o : sub.volumes)
      if (o.object == object) id.fail("object " + quote(object) + " is given twice");
    SubmittedObjectVolumes entry;
    entry.object = object;
    entry.where = e.pointer();
    for (const VolumeKind kind : kVolumeKinds) {
      const auto m = r.optional(volume_name(kind));
      if (!m) continue;
      SubmittedVolume v;
      v.kind = kind;
      v.where = m->pointer();
      if (kind == VolumeKind::circle) {
        const io::ObjectReader c(*m, {"center", "radius"});
        v.circle = {c.required("center").point(), c.required("radius").number_at_least(0)};
      } else if (kind == VolumeKind::aabb) {
        const Rect box = m->rect();
        v.points = {box.min, box.max};
      } else {
        const std::size_t count = m->array(1, kMaxCorners);
        for (std::size_t k = 0; k < count; ++k) v.points.push_back(m->element(k).point());
      }
      check_volume(v, [&](const std::string& message) { m->fail(message); });
      entry.volumes.push_back(std::move(v));
    }
    if (auto t = r.optional("tightest")) {
      const std::size_t count = t->array(1, 5);
      entry.tightest_where = t->pointer();
      for (std::size_t k = 0; k < count; ++k) {
        const Reader name = t->element(k);
        const std::optional<VolumeKind> kind = kind_of(name.string());
        if (!kind) name.fail("expected \"circle\", \"aabb\", \"obb\", \"kdop\" or \"hull\"");
        for (const VolumeKind seen : entry.tightest)
          if (seen == *kind) name.fail(quote(name.string()) + " listed twice");
        entry.tightest.push_back(*kind);
      }
    }
    sub.volumes.push_back(std::move(entry));
  }
}

void read_hierarchy_json(const Reader& at, Submission& sub) {
  const std::size_t n = at.array(1, kMaxCircleNodes);
  for (std::size_t i = 0; i < n; ++i) {
    const Reader e = at.element(i);
    const io::ObjectReader r(e, {"node", "leaf", "circle"});
    SubmittedCircleNode node;
    node.where = e.pointer();
    const Reader path = r.required("node");
    node.path = parse_path(path.string(), [&](const std::string& m) { path.fail(m); });
    if (auto l = r.optional("leaf")) node.leaf = l->boolean();
    const Reader circle = r.required("circle");
    const io::ObjectReader c(circle, {"center", "radius"});
    node.circle = {c.required("center").point(), c.required("radius").number_at_least(0)};
    add_circle_node(sub, std::move(node), [&](const std::string& m) { e.fail(m); });
  }
}

void read_children_json(const Reader& at, Submission& sub) {
  at.array(2, 2);
  const std::array<int, 2> range = {at.element(0).integer(0, 64), at.element(1).integer(0, 64)};
  check_range(range[0], range[1], [&](const std::string& m) { at.fail(m); });
  sub.children_range = range;
  sub.children_where = at.pointer();
}

void volumes_to_json(const Submission& sub, json& out) {
  if (!sub.volumes.empty()) {
    json all = json::array();
    for (const SubmittedObjectVolumes& o : sub.volumes) {
      json e = json::object();
      e["object"] = o.object;
      for (const SubmittedVolume& v : o.volumes) {
        if (v.kind == VolumeKind::circle) {
          e["circle"] = {{"center", io::point_to_json(v.circle.center)},
                         {"radius", io::number_to_json(v.circle.radius)}};
        } else if (v.kind == VolumeKind::aabb) {
          e["aabb"] = io::rect_to_json(Rect{v.points[0], v.points[1]});
        } else {
          json corners = json::array();
          for (const Vec2 p : v.points) corners.push_back(io::point_to_json(p));
          e[volume_name(v.kind)] = std::move(corners);
        }
      }
      if (!o.tightest.empty()) {
        json order = json::array();
        for (const VolumeKind k : o.tightest) order.push_back(volume_name(k));
        e["tightest"] = std::move(order);
      }
      all.push_back(std::move(e));
    }
    out["volumes"] = std::move(all);
  }
  if (!sub.circle_nodes.empty()) {
    json nodes = json::array();
    for (const SubmittedCircleNode& n : sub.circle_nodes)
      nodes.push_back({{"node", path_text(n.path)},
                       {"leaf", n.leaf},
                       {"circle",
                        {{"center", io::point_to_json(n.circle.center)},
                         {"radius", io::number_to_json(n.circle.radius)}}}});
    out["hierarchy"] = std::move(nodes);
  }
  if (sub.children_range) out["children"] = {(*sub.children_range)[0], (*sub.children_range)[1]};
}

std::string volumes_to_text(const Submission& sub) {
  // A stream, not "literal" + string: GCC 12 warns about the latter (-Wrestrict).
  std::ostringstream out;
  auto num = [](double v) { return io::format_number(v); };
  for (const SubmittedObjectVolumes& o : sub.volumes) {
    for (const SubmittedVolume& v : o.volumes) {
      out << volume_name(v.kind) << ' ' << o.object;
      if (v.kind == VolumeKind::circle) {
        out << " center " << num(v.circle.center.x) << ", " << num(v.circle.center.y) << " radius "
            << num(v.circle.radius);
      } else if (v.kind == VolumeKind::aabb) {
        out << ' ' << num(v.points[0].x) << ' ' << num(v.points[0].y) << ' ' << num(v.points[1].x)
            << ' ' << num(v.points[1].y);
      } else {
        for (const Vec2 p : v.points) out << " (" << num(p.x) << ", " << num(p.y) << ')';
      }
      out << '\n';
    }
    if (!o.tightest.empty()) {
      out << "tightest " << o.object;
      for (const VolumeKind k : o.tightest) out << ' ' << volume_name(k);
      out << '\n';
    }
  }
  for (const SubmittedCircleNode& n : sub.circle_nodes)
    out << (n.leaf ? "leaf " : "node ") << path_text(n.path) << " center " << num(n.circle.center.x)
        << ", " << num(n.circle.center.y) << " radius " << num(n.circle.radius) << '\n';
  if (sub.children_range)
    out << "children " << (*sub.children_range)[0] << '-' << (*sub.children_range)[1] << '\n';
  return out.str();
}

}  // namespace scenetree::grade
