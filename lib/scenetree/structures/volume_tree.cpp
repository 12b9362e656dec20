#include <scenetree/structures/volume_tree.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <scenetree/core/error.hpp>

namespace scenetree {
namespace {

constexpr double kRelative = 1e-9;

double magnitude(Vec2 p) {
  return std::abs(p.x) + std::abs(p.y);
}

// The part of a segment inside a closed box (Liang-Barsky), or nullopt.
// Endpoints inside the box are kept bit for bit.
std::optional<Segment> clip_segment(const Segment& s, const Rect& box) {
  double t0 = 0;
  double t1 = 1;
  const Vec2 d = s.b - s.a;
  for (int axis = 0; axis < 2; ++axis) {
    const double a = s.a[axis];
    if (d[axis] == 0) {
      if (a < box.lo(axis) || a > box.hi(axis)) return std::nullopt;
      continue;
    }
    double ta = (box.lo(axis) - a) / d[axis];
    double tb = (box.hi(axis) - a) / d[axis];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  return Segment{t0 == 0 ? s.a : s.a + d * t0, t1 == 1 ? s.b : s.a + d * t1};
}

std::vector<Vec2> endpoints(const std::vector<Segment>& pieces) {
  std::vector<Vec2> points;
  points.reserve(2 * pieces.size());
  for (const Segment& s : pieces) {
    points.push_back(s.a);
    points.push_back(s.b);
  }
  return points;
}

Rect points_box(const std::vector<Vec2>& points) {
  Rect box{points.front(), points.front()};
  for (const Vec2 p : points) {
    box.min = {std::min(box.min.x, p.x), std::min(box.min.y, p.y)};
    box.max = {std::max(box.max.x, p.x), std::max(box.max.y, p.y)};
  }
  return box;
}

Rect box_of(const OrientedBox& obb) {
  const auto corners = obb.corners();
  return points_box(std::vector<Vec2>(corners.begin(), corners.end()));
}

Rect box_of(const Circle& c) {
  return {{c.center.x - c.radius, c.center.y - c.radius},
          {c.center.x + c.radius, c.center.y + c.radius}};
}

class Builder {
 public:
  Builder(VolumeTreeKind kind, const VolumeTreeBuildOptions& options,
          std::vector<VolumeTree::Node>& nodes)
      : kind_(kind), options_(options), nodes_(nodes) {}

  // One node over `pieces` of body `object` (or of every body: object -1,
  // the scene root, whose children the caller adds).
  int add_node(const std::vector<Segment>& pieces, int depth, int parent) {
    const int id = static_cast<int>(nodes_.size());
    VolumeTree::Node node;
    node.depth = depth;
    node.parent = parent;
    node.edges = static_cast<int>(pieces.size());
    const std::vector<Vec2> points = endpoints(pieces);
    if (kind_ == VolumeTreeKind::circle) {
      node.box = points_box(points);
      node.circle = enclosing_circle(points);
    } else {
      node.obb = min_area_box(convex_hull(points));
      node.box = box_of(node.obb);
    }
    nodes_.push_back(node);
    if (parent >= 0) nodes_[static_cast<std::size_t>(parent)].children.push_back(id);
    return id;
  }

  void build_body(const std::vector<Segment>& pieces, int object, int depth, int parent,
                  bool body_root) {
    const int id = add_node(pieces, depth, parent);
    if (body_root) nodes_[static_cast<std::size_t>(id)].body = object;
    const int count = static_cast<int>(pieces.size());
    const Rect box = nodes_[static_cast<std::size_t>(id)].box;
    const bool leaf = count < options_.leaf_edges || depth >= options_.max_depth ||
                      (kind_ == VolumeTreeKind::obb && count <= 1) ||
                      (box.width() == 0 && box.height() == 0);
    if (leaf) {
      nodes_[static_cast<std::size_t>(id)].objects = {object};
      return;
    }
    if (kind_ == VolumeTreeKind::circle)
      split_quadrants(pieces, box, object, depth, id);
    else
      split_long_axis(pieces, object, depth, id);
  }

 private:
  // The lecture: split the box into quadrants, recurse into every one that
  // holds a part of the edges. A box of no width (or height) is only halved
  // the other way, so that no two children hold the same part.
  void split_quadrants(const std::vector<Segment>& pieces, const Rect& box, int object, int depth,
                       int id) {
    for (int q = 0; q < 4; ++q) {  // SW, SE, NW, NE
      const std::vector<Segment> inside = quadrant_pieces(pieces, box, q);
      if (inside.empty()) continue;  // an empty quadrant: no node
      build_body(inside, object, depth + 1, id, false);
    }
  }

  // The OBB tree: halve the edges at the median of their midpoints along the
  // box's long axis.
  void split_long_axis(const std::vector<Segment>& pieces, int object, int depth, int id) {
    const Vec2 axis = nodes_[static_cast<std::size_t>(id)].obb.axes[0];
    std::vector<double> key(pieces.size());
    for (std::size_t i = 0; i < pieces.size(); ++i)
      key[i] = dot((pieces[i].a + pieces[i].b) * 0.5, axis);
    std::vector<std::size_t> order(pieces.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
    const std::size_t half = pieces.size() / 2;
    std::vector<Segment> low;
    std::vector<Segment> high;
    for (std::size_t i = 0; i < order.size(); ++i)
      (i < half ? low : high).push_back(pieces[order[i]]);
    build_body(low, object, depth + 1, id, false);
    build_body(high, object, depth + 1, id, false);
  }

  VolumeTreeKind kind_;
  const VolumeTreeBuildOptions& options_;
  std::vector<VolumeTree::Node>& nodes_;
};

bool finite(Vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// Points a volume around the shape must hold: its corners, or for a circle
// 64 points on it (a volume tight around a circle need not hold the 64-gon).
std::vector<Vec2> enclosed_points(const Shape& shape) {
  if (const auto* c = std::get_if<Circle>(&shape)) {
    std::vector<Vec2> points;
    for (int k = 0; k < kCircleSamples; ++k) {
      const double a = 2 * 3.14159265358979323846 * k / kCircleSamples;
      points.push_back(c->center + Vec2{std::cos(a), std::sin(a)} * c->radius);
    }
    return points;
  }
  return outline_points(shape);
}

}  // namespace

std::optional<RayInterval> ray_interval(const Ray& ray, const Circle& circle) {
  const double a = dot(ray.direction, ray.direction);
  if (!(a > 0)) return std::nullopt;
  const double r = circle.radius + kRelative * (circle.radius + magnitude(circle.center) +
                                                magnitude(ray.origin) + 1);
  // The closest approach, then half the chord: stable also for far origins.
  const Vec2 f = ray.origin - circle.center;
  const double t_closest = -dot(f, ray.direction) / a;
  const Vec2 q = f + ray.direction * t_closest;
  const double h = r * r - dot(q, q);
  if (h < 0) return std::nullopt;
  const double half = std::sqrt(h / a);
  const double t1 = t_closest + half;
  if (t1 < 0) return std::nullopt;
  const double t0 = std::max(0.0, t_closest - half);
  return RayInterval{t0, std::max(t0, t1)};
}

std::optional<RayInterval> ray_interval(const Ray& ray, const OrientedBox& box) {
  // In the box's frame the box is an AABB; t is the same in both frames.
  const Vec2 f = ray.origin - box.center;
  const Ray local{{dot(f, box.axes[0]), dot(f, box.axes[1])},
                  {dot(ray.direction, box.axes[0]), dot(ray.direction, box.axes[1])}};
  const double m =
      kRelative * (box.half[0] + box.half[1] + magnitude(box.center) + magnitude(ray.origin) + 1);
  const Rect rect{{-box.half[0] - m, -box.half[1] - m}, {box.half[0] + m, box.half[1] + m}};
  return RayBoxTest(local)(rect);
}

bool volume_holds(const Circle& circle, Vec2 p) {
  const double r =
      circle.radius + kRelative * (circle.radius + magnitude(circle.center) + magnitude(p) + 1);
  const Vec2 f = p - circle.center;
  return dot(f, f) <= r * r;
}

bool volume_holds(const OrientedBox& box, Vec2 p) {
  const Vec2 f = p - box.center;
  const double m =
      kRelative * (box.half[0] + box.half[1] + magnitude(box.center) + magnitude(p) + 1);
  return std::abs(dot(f, box.axes[0])) <= box.half[0] + m &&
         std::abs(dot(f, box.axes[1])) <= box.half[1] + m;
}

std::vector<Segment> quadrant_pieces(const std::vector<Segment>& pieces, const Rect& box, int q) {
  const bool split_x = box.width() > 0;
  const bool split_y = box.height() > 0;
  const int ix = q & 1;
  const int iy = (q >> 1) & 1;
  if ((ix == 1 && !split_x) || (iy == 1 && !split_y)) return {};
  const Vec2 c = box.center();
  Rect quadrant = box;
  if (split_x) (ix == 0 ? quadrant.max.x : quadrant.min.x) = c.x;
  if (split_y) (iy == 0 ? quadrant.max.y : quadrant.min.y) = c.y;
  std::vector<Segment> inside;
  for (const Segment& s : pieces) {
    const std::optional<Segment> part = clip_segment(s, quadrant);
    // A piece that only touches the quadrant is held by its neighbour.
    if (part && (part->a != part->b || s.a == s.b)) inside.push_back(*part);
  }
  return inside;
}

std::vector<Segment> outline_edges(const Shape& shape) {
  if (const auto* s = std::get_if<Segment>(&shape)) return {*s};
  const std::vector<Vec2> points = outline_points(shape);
  std::vector<Segment> edges;
  if (points.size() == 1) return {Segment{points[0], points[0]}};
  if (points.size() == 2) return {Segment{points[0], points[1]}};
  for (std::size_t i = 0; i < points.size(); ++i)
    edges.push_back({points[i], points[(i + 1) % points.size()]});
  return edges;
}

VolumeTree VolumeTree::build(const Scene& scene, VolumeTreeKind kind,
                             const VolumeTreeBuildOptions& options) {
  VolumeTree tree;
  tree.kind_ = kind == VolumeTreeKind::obb ? kind : VolumeTreeKind::circle;
  tree.structure_ =
      tree.kind_ == VolumeTreeKind::obb ? StructureKind::obbtree : StructureKind::circletree;
  kind = tree.kind_;
  Builder builder(kind, options, tree.nodes_);
  const std::size_t n = scene.objects.size();
  if (n == 0) {
    // One empty leaf around the scene's bounds.
    const Rect b = scene.bounds;
    builder.add_node({Segment{b.min, b.max}, Segment{{b.min.x, b.max.y}, {b.max.x, b.min.y}}}, 0,
                     -1);
    return tree;
  }
  if (n == 1) {
    builder.build_body(outline_edges(scene.objects[0].shape), 0, 0, -1, true);
    return tree;
  }
  std::vector<Segment> all;
  for (const SceneObject& o : scene.objects) {
    const std::vector<Segment> edges = outline_edges(o.shape);
    all.insert(all.end(), edges.begin(), edges.end());
  }
  const int root = builder.add_node(all, 0, -1);
  for (std::size_t o = 0; o < n; ++o)
    builder.build_body(outline_edges(scene.objects[o].shape), static_cast<int>(o), 1, root, true);
  return tree;
}

const char* to_string(VolumeTreeKind kind) {
  switch (kind) {
    case VolumeTreeKind::circle:
      return "circle";
    case VolumeTreeKind::obb:
      return "obb";
    case VolumeTreeKind::aabb:
      return "aabb";
    case VolumeTreeKind::kdop8:
      return "kdop8";
  }
  return "?";
}

bool parse_volume_kind(const std::string& text, VolumeTreeKind& kind) {
  for (const VolumeTreeKind k :
       {VolumeTreeKind::circle, VolumeTreeKind::obb, VolumeTreeKind::aabb, VolumeTreeKind::kdop8}) {
    if (text == to_string(k)) {
      kind = k;
      return true;
    }
  }
  return false;
}

std::optional<RayInterval> ray_interval(const Ray& ray, const Kdop& kdop) {
  // The slabs one by one, as the AABB's two: the part of the ray between
  // min[i] <= p . n_i <= max[i], each widened by rounding.
  double t0 = 0;
  double t1 = 1e300;
  const int slabs = static_cast<int>(std::min(kdop.min.size(), kdop.max.size()));
  for (int i = 0; i < slabs; ++i) {
    const Vec2 n = Kdop::normal(kdop.k, i);
    const double o = dot(ray.origin, n);
    const double d = dot(ray.direction, n);
    const double m =
        kRelative * (std::abs(kdop.min[static_cast<std::size_t>(i)]) +
                     std::abs(kdop.max[static_cast<std::size_t>(i)]) + magnitude(ray.origin) + 1);
    const double lo = kdop.min[static_cast<std::size_t>(i)] - m;
    const double hi = kdop.max[static_cast<std::size_t>(i)] + m;
    if (d == 0) {
      if (o < lo || o > hi) return std::nullopt;
      continue;
    }
    double ta = (lo - o) / d;
    double tb = (hi - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  return RayInterval{t0, t1};
}

bool volume_holds(const Kdop& kdop, Vec2 p) {
  const int slabs = static_cast<int>(std::min(kdop.min.size(), kdop.max.size()));
  for (int i = 0; i < slabs; ++i) {
    const double s = dot(p, Kdop::normal(kdop.k, i));
    const double m =
        kRelative * (std::abs(kdop.min[static_cast<std::size_t>(i)]) +
                     std::abs(kdop.max[static_cast<std::size_t>(i)]) + magnitude(p) + 1);
    if (s < kdop.min[static_cast<std::size_t>(i)] - m ||
        s > kdop.max[static_cast<std::size_t>(i)] + m)
      return false;
  }
  return true;
}

std::optional<RayInterval> VolumeTree::pretest(const Ray& ray, int node) const {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  switch (kind_) {
    case VolumeTreeKind::circle:
      return ray_interval(ray, n.circle);
    case VolumeTreeKind::obb:
      return ray_interval(ray, n.obb);
    case VolumeTreeKind::kdop8:
      return ray_interval(ray, n.kdop);
    case VolumeTreeKind::aabb:
      break;
  }
  return RayBoxTest(ray)(n.box);
}

bool VolumeTree::holds(int node, Vec2 p) const {
  return holds_volume(nodes_[static_cast<std::size_t>(node)], p);
}

bool VolumeTree::holds_volume(const Node& n, Vec2 p) const {
  switch (kind_) {
    case VolumeTreeKind::circle:
      return volume_holds(n.circle, p);
    case VolumeTreeKind::obb:
      return volume_holds(n.obb, p);
    case VolumeTreeKind::kdop8:
      return volume_holds(n.kdop, p);
    case VolumeTreeKind::aabb:
      break;
  }
  return RayBoxTest::holds(n.box, p);
}

VolumeTree VolumeTree::from_bvh(const Bvh& bvh, const Scene& scene, VolumeTreeKind kind) {
  VolumeTree tree;
  tree.kind_ = kind;
  tree.structure_ = StructureKind::bvh;
  const auto& source = bvh.nodes();
  tree.nodes_.resize(source.size());
  // Children come after their parents (preorder): the bodies below a node
  // are gathered from the leaves upwards.
  std::vector<std::vector<int>> below(source.size());
  for (std::size_t i = source.size(); i-- > 0;) {
    Node& node = tree.nodes_[i];
    node.box = source[i].box;
    if (source[i].is_leaf()) {
      const auto objects = bvh.objects(static_cast<int>(i));
      node.objects.assign(objects.begin(), objects.end());
      below[i] = node.objects;
    } else {
      for (const std::int32_t c : bvh.children(static_cast<int>(i))) {
        node.children.push_back(c);
        tree.nodes_[static_cast<std::size_t>(c)].parent = static_cast<int>(i);
        below[i].insert(below[i].end(), below[static_cast<std::size_t>(c)].begin(),
                        below[static_cast<std::size_t>(c)].end());
      }
    }
    std::vector<Shape> shapes;
    for (const int o : below[i]) shapes.push_back(scene.objects[static_cast<std::size_t>(o)].shape);
    if (shapes.empty()) {  // the empty leaf of an empty scene: its box
      const Rect b = node.box;
      shapes.push_back(Polygon{{b.min, {b.max.x, b.min.y}, b.max, {b.min.x, b.max.y}}});
    }
    switch (kind) {
      case VolumeTreeKind::circle:
        node.circle = enclosing_circle(shapes);
        break;
      case VolumeTreeKind::obb:
        node.obb = min_area_box(shapes);
        break;
      case VolumeTreeKind::kdop8:
        node.kdop = scenetree::kdop(shapes, 8);
        break;
      case VolumeTreeKind::aabb:
        break;
    }
  }
  for (std::size_t i = 0; i < tree.nodes_.size(); ++i)
    for (const int c : tree.nodes_[i].children)
      tree.nodes_[static_cast<std::size_t>(c)].depth = tree.nodes_[i].depth + 1;
  return tree;
}

TreeModel VolumeTree::to_model(const Scene& scene) const {
  TreeModel model;
  model.structure = structure_;
  model.bounds = scene.bounds;
  model.nodes.resize(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    TreeNode& m = model.nodes[i];
    m.id = static_cast<int>(i);
    m.cell = n.box;
    m.depth = n.depth;
    m.parent = n.parent;
    m.children = n.children;
    m.body = n.body;
    if (kind_ == VolumeTreeKind::circle) m.circle = n.circle;
    if (kind_ == VolumeTreeKind::obb) m.obb = n.obb;
    if (kind_ == VolumeTreeKind::kdop8) m.kdop = n.kdop;
    if (n.is_leaf()) m.objects = n.objects;
  }
  if (!nodes_.empty()) {
    const Node& root = nodes_.front();
    model.bounds = model.bounds.united(root.box);
    if (kind_ == VolumeTreeKind::circle) model.bounds = model.bounds.united(box_of(root.circle));
    if (kind_ == VolumeTreeKind::obb) model.bounds = model.bounds.united(box_of(root.obb));
    if (kind_ == VolumeTreeKind::kdop8) {
      const std::vector<Vec2> corners = root.kdop.polygon();
      if (!corners.empty()) model.bounds = model.bounds.united(points_box(corners));
    }
  }
  assign_labels(model, scene);
  return model;
}

VolumeTree VolumeTree::from_model(const TreeModel& model, const Scene& scene) {
  if (model.nodes.empty()) throw InputError("", "/root", "the tree has no nodes");
  VolumeTree tree;
  tree.structure_ = model.structure;
  // A BVH file bounded by other volumes: the root's volume names the kind.
  const bool bvh = model.structure == StructureKind::bvh;
  const TreeNode& root = model.nodes.front();
  tree.kind_ = model.structure == StructureKind::obbtree || (bvh && root.obb) ? VolumeTreeKind::obb
               : bvh && root.kdop ? VolumeTreeKind::kdop8
                                  : VolumeTreeKind::circle;
  const bool circle = tree.kind_ == VolumeTreeKind::circle;
  const std::string kind_name = bvh      ? std::string("BVH of ") + to_string(tree.kind_) + "s"
                                : circle ? std::string("circle hierarchy")
                                         : std::string("OBB tree");
  const int n = static_cast<int>(model.nodes.size());
  const int object_count = static_cast<int>(scene.objects.size());
  std::vector<char> in_leaf(static_cast<std::size_t>(object_count), 0);
  tree.nodes_.resize(model.nodes.size());
  for (int i = 0; i < n; ++i) {
    const TreeNode& m = model.nodes[static_cast<std::size_t>(i)];
    Node& node = tree.nodes_[static_cast<std::size_t>(i)];
    const std::string where = std::string("node ") + std::to_string(i);
    node.depth = m.depth;
    node.parent = m.parent;
    node.children = m.children;
    for (const int c : m.children)
      if (c <= i || c >= n) throw InputError("", where, "the nodes are not a tree in preorder");
    if (tree.kind_ == VolumeTreeKind::kdop8) {
      if (!m.kdop)
        throw InputError("", where, std::string("every node of a ") + kind_name + " needs a kdop");
      node.kdop = *m.kdop;
      const Kdop& d = node.kdop;
      bool ok = d.k == 8 && d.min.size() == 4 && d.max.size() == 4;
      for (std::size_t s = 0; ok && s < d.min.size(); ++s)
        ok = std::isfinite(d.min[s]) && std::isfinite(d.max[s]) && d.min[s] <= d.max[s];
      if (!ok)
        throw InputError("", where,
                         "the k-DOP needs k = 8 and 4 finite slabs with min <= max each");
      node.box = m.cell;
    } else if (circle) {
      if (!m.circle)
        throw InputError("", where,
                         std::string("every node of a ") + kind_name + " needs a circle");
      node.circle = *m.circle;
      if (!finite(node.circle.center) || !std::isfinite(node.circle.radius) ||
          node.circle.radius < 0)
        throw InputError("", where, "the circle needs a finite centre and a radius >= 0");
      // The box the node splits, when the file gave it; else the circle's.
      node.box = finite(m.cell.min) && finite(m.cell.max) ? m.cell : box_of(node.circle);
    } else {
      if (!m.obb)
        throw InputError("", where,
                         std::string("every node of a ") + kind_name + " needs an oriented box");
      node.obb = *m.obb;
      const OrientedBox& b = node.obb;
      if (!finite(b.center) || !finite(b.axes[0]) || !finite(b.axes[1]) ||
          !std::isfinite(b.half[0]) || !std::isfinite(b.half[1]) || b.half[0] < 0 || b.half[1] < 0)
        throw InputError("", where,
                         "the oriented box needs a finite centre and axes and half sizes >= 0");
      if (std::abs(length(b.axes[0]) - 1) > 1e-6 || std::abs(length(b.axes[1]) - 1) > 1e-6 ||
          std::abs(dot(b.axes[0], b.axes[1])) > 1e-6)
        throw InputError("", where, "the oriented box's axes must be unit and perpendicular");
      node.box = bvh ? m.cell : box_of(node.obb);  // a BVH keeps its boxes
    }
    if (m.body >= object_count) throw InputError("", where, "the body is not in the scene");
    node.body = m.body;
    if (m.is_leaf() && bvh) {
      // A BVH's leaf holds whole bodies: its volume must hold each of them.
      for (const int o : m.objects) {
        if (o < 0 || o >= object_count)
          throw InputError("", where, "leaf refers to an object that is not in the scene");
        for (const Vec2 p : enclosed_points(scene.objects[static_cast<std::size_t>(o)].shape))
          if (!tree.holds_volume(node, p))
            throw InputError("", where,
                             std::string("the volume does not hold object ") +
                                 scene.objects[static_cast<std::size_t>(o)].id);
        in_leaf[static_cast<std::size_t>(o)] = 1;
      }
      node.objects = m.objects;
      continue;
    }
    if (m.is_leaf()) {
      if (m.objects.size() > 1)
        throw InputError("", where, "a leaf holds a part of one body, not several");
      if (m.objects.empty()) {
        if (object_count > 0) throw InputError("", where, "a leaf names the body it is a part of");
        continue;
      }
      const int o = m.objects[0];
      if (o < 0 || o >= object_count)
        throw InputError("", where, "leaf refers to an object that is not in the scene");
      node.objects = {o};
      in_leaf[static_cast<std::size_t>(o)] = 1;
      int up = i;
      while (up >= 0 && model.nodes[static_cast<std::size_t>(up)].body != o)
        up = model.nodes[static_cast<std::size_t>(up)].parent;
      if (up < 0)
        throw InputError("", where,
                         std::string("the leaf's body ") +
                             scene.objects[static_cast<std::size_t>(o)].id +
                             std::string(" has no body root above it (a node with \"body\": \"") +
                             scene.objects[static_cast<std::size_t>(o)].id + "\")");
    }
  }
  // A body root holds its body: the rule for rays starting inside rests on it.
  for (int i = 0; i < n; ++i) {
    const int body = tree.nodes_[static_cast<std::size_t>(i)].body;
    if (body < 0) continue;
    for (const Segment& e : outline_edges(scene.objects[static_cast<std::size_t>(body)].shape)) {
      if (!tree.holds(i, e.a) || !tree.holds(i, e.b))
        throw InputError("", std::string("node ") + std::to_string(i),
                         std::string("the volume of the body root does not hold its body ") +
                             scene.objects[static_cast<std::size_t>(body)].id);
    }
  }
  for (int o = 0; o < object_count; ++o)
    if (!in_leaf[static_cast<std::size_t>(o)])
      throw InputError("", "/root",
                       std::string("object ") + scene.objects[static_cast<std::size_t>(o)].id +
                           " is in no leaf");
  return tree;
}

VolumeTreeStats volume_tree_stats(const VolumeTree& tree) {
  VolumeTreeStats stats;
  const auto& nodes = tree.nodes();
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const VolumeTree::Node& n = nodes[i];
    ++stats.nodes;
    stats.depth = std::max(stats.depth, n.depth);
    stats.total_area +=
        tree.kind() == VolumeTreeKind::circle ? volume_area(n.circle) : n.obb.area();
    if (n.is_leaf()) {
      ++stats.leaves;
      stats.leaf_edges += n.edges;
      continue;
    }
    ++stats.inner;
    if (i == 0 && n.body < 0) continue;  // the scene root over the bodies
    const std::size_t k = n.children.size();
    ++stats.children[k >= 1 && k <= 4 ? k : 0];
  }
  return stats;
}

std::string describe_children(const VolumeTreeStats& stats) {
  std::string out = "children per inner node:";
  for (int k = 1; k <= 4; ++k)
    out += std::string(" ") + std::to_string(k) + std::string(" x") +
           std::to_string(stats.children[static_cast<std::size_t>(k)]);
  if (stats.children[0] > 0) out += std::string(", more x") + std::to_string(stats.children[0]);
  return out;
}

}  // namespace scenetree
