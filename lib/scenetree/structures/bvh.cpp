#include <scenetree/structures/bvh.hpp>

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <numeric>

#include <scenetree/core/error.hpp>

namespace scenetree {
namespace {

// The builders make a binary draft tree in any order; flatten() lays it out
// in preorder at the end. A draft leaf's objects are a range of `objects`.
struct Draft {
  Rect box;
  std::int32_t left = -1;   ///< inner: the first child (both or neither)
  std::int32_t right = -1;  ///< inner: the second child
  std::int32_t first = 0;   ///< leaf: first index into DraftTree::objects
  std::int32_t count = 0;   ///< leaf: number of objects

  bool is_leaf() const { return left < 0; }
};

struct DraftTree {
  std::vector<Draft> nodes;
  std::vector<std::int32_t> objects;
  std::int32_t root = 0;
};

std::vector<Rect> object_boxes(const Scene& scene) {
  std::vector<Rect> boxes;
  boxes.reserve(scene.objects.size());
  for (const SceneObject& o : scene.objects) boxes.push_back(bounds(o.shape));
  return boxes;
}

// ---------------------------------------------------------------------------
// Bottom-up: the lecture's "volumes of nearby objects are merged into bigger
// ones". Start with every object's box; repeatedly merge the two clusters
// whose union box has the smallest area. Ties (equal areas: zero-size
// objects, boxes on one line) go to the smaller perimeter of the union, then
// to the pair with the lower ids, a cluster's id being its smallest object
// index. The merged node's first child is the cluster with the lower id.
// (With merge_perimeter the roles of area and perimeter swap.)

/// What merging two clusters costs, as a strict total order: two different
/// pairs never cost the same, so "the best partner" is always unique.
struct MergeCost {
  double primary = 0;    ///< the union's area (merge_perimeter: its perimeter)
  double secondary = 0;  ///< the other of the two
  int low_id = 0;
  int high_id = 0;

  bool operator<(const MergeCost& o) const {
    if (primary != o.primary) return primary < o.primary;
    if (secondary != o.secondary) return secondary < o.secondary;
    if (low_id != o.low_id) return low_id < o.low_id;
    return high_id < o.high_id;
  }
};

MergeCost merge_cost(const Rect& a, int id_a, const Rect& b, int id_b, bool by_perimeter) {
  const Rect u = a.united(b);
  const double area = u.area();
  const double perimeter = u.perimeter();
  return {by_perimeter ? perimeter : area, by_perimeter ? area : perimeter, std::min(id_a, id_b),
          std::max(id_a, id_b)};
}

/// Spreads the 32 bits of v to the even bits of a 64-bit word.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0xFFFFFFFFull;
  v = (v | (v << 16)) & 0x0000FFFF0000FFFFull;
  v = (v | (v << 8)) & 0x00FF00FF00FF00FFull;
  v = (v | (v << 4)) & 0x0F0F0F0F0F0F0F0Full;
  v = (v | (v << 2)) & 0x3333333333333333ull;
  v = (v | (v << 1)) & 0x5555555555555555ull;
  return v;
}

class BottomUpBuilder {
 public:
  BottomUpBuilder(const std::vector<Rect>& boxes, const BvhBuildOptions& options, DraftTree& tree)
      : boxes_(boxes), options_(options), tree_(tree) {}

  void build() {
    const int n = static_cast<int>(boxes_.size());
    // Every object starts as a leaf with its own box.
    std::vector<int> clusters(n);
    for (int o = 0; o < n; ++o) {
      tree_.objects.push_back(o);
      tree_.nodes.push_back({boxes_[o], -1, -1, o, 1});
      id_.push_back(o);
      clusters[o] = o;
    }
    if (n <= std::max(options_.exact_merge_limit, 1)) {
      merge_greedily(clusters);
    } else {
      merge_locally_ordered(clusters);
    }
  }

 private:
  /// A new inner node over two clusters, the one with the lower id first.
  int join(int a, int b) {
    if (id_[b] < id_[a]) std::swap(a, b);
    const int index = static_cast<int>(tree_.nodes.size());
    Draft d;
    d.box = tree_.nodes[a].box.united(tree_.nodes[b].box);
    d.left = a;
    d.right = b;
    tree_.nodes.push_back(d);
    id_.push_back(id_[a]);
    return index;
  }

  MergeCost cost(int a, int b) const {
    return merge_cost(tree_.nodes[a].box, id_[a], tree_.nodes[b].box, id_[b],
                      options_.merge_perimeter);
  }

  // The exact greedy method (small scenes): over all pairs, merge the best;
  // repeat until one root remains.
  void merge_greedily(std::vector<int>& clusters) {
    while (clusters.size() > 1) {
      std::size_t best_i = 0;
      std::size_t best_j = 1;
      MergeCost best = cost(clusters[0], clusters[1]);
      for (std::size_t i = 0; i < clusters.size(); ++i) {
        for (std::size_t j = i + 1; j < clusters.size(); ++j) {
          const MergeCost c = cost(clusters[i], clusters[j]);
          if (c < best) {
            best = c;
            best_i = i;
            best_j = j;
          }
        }
      }
      clusters[best_i] = join(clusters[best_i], clusters[best_j]);
      clusters.erase(clusters.begin() + static_cast<std::ptrdiff_t>(best_j));
    }
    tree_.root = clusters.front();
  }

  // Locally-ordered clustering (the idea of Walter et al. 2008, "Fast
  // agglomerative clustering for rendering": merging two clusters that are
  // each other's best partner gives nearly the greedy tree; the window along
  // a space-filling curve as in Meister and Bittner 2018, PLOC). Objects are
  // sorted along the Morton curve of their box centres; every cluster looks
  // for its best partner only among the R clusters on each side of it in
  // that order; two clusters that are each other's best partner are merged
  // (the new one takes the earlier place), and the clusters whose window
  // changed look again. Because the costs are a strict total order, the
  // best pair of all windows is always mutual: the loop ends with one root,
  // after O(N R^2) cost evaluations, never quadratic in N.
  void merge_locally_ordered(const std::vector<int>& leaves) {
    const int n = static_cast<int>(leaves.size());
    const int radius = std::max(1, options_.locs_radius);

    // Sort along the Morton curve of the box centres (ties by object id).
    Rect centres{boxes_[0].center(), boxes_[0].center()};
    for (const Rect& b : boxes_) centres = centres.united({b.center(), b.center()});
    auto quantise = [&](double v, int axis) -> std::uint64_t {
      const double extent = centres.hi(axis) - centres.lo(axis);
      const double unit =
          (v - centres.lo(axis)) / extent;  // NaN, too, when extent is 0 or infinite
      if (!(unit > 0)) return 0;
      if (unit >= 1) return 0xFFFFFFFFull;
      return static_cast<std::uint64_t>(unit * 4294967295.0);
    };
    std::vector<std::uint64_t> code(n);
    for (int i = 0; i < n; ++i) {
      const Vec2 c = boxes_[leaves[i]].center();
      code[i] = spread_bits(quantise(c.x, 0)) | (spread_bits(quantise(c.y, 1)) << 1);
    }
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return code[a] != code[b] ? code[a] < code[b] : leaves[a] < leaves[b];
    });

    // Places 0..n-1 along the curve, linked so that a merged pair leaves
    // one; each place keeps its cluster's box and id at hand.
    std::vector<int> cluster(n);
    std::vector<Rect> box(n);
    std::vector<int> id(n);
    for (int p = 0; p < n; ++p) {
      cluster[p] = leaves[order[p]];
      box[p] = tree_.nodes[cluster[p]].box;
      id[p] = id_[cluster[p]];
    }
    std::vector<int> prev(n);
    std::vector<int> next(n);
    for (int p = 0; p < n; ++p) {
      prev[p] = p - 1;
      next[p] = p + 1 < n ? p + 1 : -1;
    }
    std::vector<char> alive(n, 1);
    std::vector<int> partner(n, -1);  // the best partner in the window, by place
    std::vector<MergeCost> partner_cost(n);
    // q as a candidate partner of p: kept when it costs less than the best so far.
    auto offer = [&](int p, int q) {
      const MergeCost c = merge_cost(box[p], id[p], box[q], id[q], options_.merge_perimeter);
      if (partner[p] < 0 || c < partner_cost[p]) {
        partner[p] = q;
        partner_cost[p] = c;
      }
    };
    // The first windows: places p - R .. p + R.
    for (int p = 0; p < n; ++p)
      for (int q = std::max(0, p - radius); q <= std::min(n - 1, p + radius); ++q)
        if (q != p) offer(p, q);

    std::deque<int> pending(n);
    std::iota(pending.begin(), pending.end(), 0);
    std::vector<char> queued(n, 1);
    std::vector<int> strip;  // the live places around a merge, in curve order
    std::vector<int> left;
    int first = 0;  // the first live place
    const int reach = 2 * radius + 1;
    while (!pending.empty()) {
      const int p = pending.front();
      pending.pop_front();
      queued[p] = 0;
      if (!alive[p]) continue;
      const int q = partner[p];
      if (q < 0 || partner[q] != p) continue;  // not mutual: wait until a neighbour changes

      // Merge the mutual pair; the new cluster takes the earlier place.
      const int low = std::min(p, q);
      const int high = std::max(p, q);
      cluster[low] = join(cluster[low], cluster[high]);
      box[low] = tree_.nodes[cluster[low]].box;
      id[low] = id_[cluster[low]];
      alive[high] = 0;
      if (prev[high] >= 0) next[prev[high]] = next[high];
      if (next[high] >= 0) prev[next[high]] = prev[high];
      if (high == first) first = next[high];

      // The windows that changed: every place that held low or high in its
      // window lies within 2R + 1 places of low now. Lay out the live places
      // within 3R + 1 of low, so that all those windows are in the strip.
      left.clear();
      for (int x = prev[low], k = 0; x >= 0 && k < reach + radius; x = prev[x], ++k)
        left.push_back(x);
      strip.assign(left.rbegin(), left.rend());
      const int centre = static_cast<int>(strip.size());
      strip.push_back(low);
      for (int x = next[low], k = 0; x >= 0 && k < reach + radius; x = next[x], ++k)
        strip.push_back(x);
      const int size = static_cast<int>(strip.size());
      for (int i = std::max(0, centre - reach); i <= std::min(size - 1, centre + reach); ++i) {
        const int x = strip[i];
        if (x == low || partner[x] == low || partner[x] == high) {
          // Its partner changed or is gone: search the whole window again.
          partner[x] = -1;
          for (int j = std::max(0, i - radius); j <= std::min(size - 1, i + radius); ++j)
            if (j != i) offer(x, strip[j]);
        } else {
          // Its partner stays; its window may have lost high and so reach one
          // place further (now at distance R), and low may be new in it.
          if (i - radius >= 0) offer(x, strip[i - radius]);
          if (i + radius < size) offer(x, strip[i + radius]);
          if (std::abs(i - centre) <= radius) offer(x, low);
        }
        if (!queued[x]) {
          queued[x] = 1;
          pending.push_back(x);
        }
      }
    }
    // Only costs that overflow to NaN (coordinates near the limits of double)
    // can leave more than one cluster: join what is left in curve order.
    int root = first;
    for (int x = next[first]; x >= 0; x = next[x]) cluster[root] = join(cluster[root], cluster[x]);
    tree_.root = cluster[root];
  }

  const std::vector<Rect>& boxes_;
  const BvhBuildOptions& options_;
  DraftTree& tree_;
  std::vector<int> id_;  ///< per draft node: its smallest object index
};

// ---------------------------------------------------------------------------
// Top-down: the node's objects are split in two and each part built alone,
// until a node holds at most max_objects objects (or reaches max_depth, or,
// for sah, no split is cheaper than a leaf).

class TopDownBuilder {
 public:
  TopDownBuilder(const std::vector<Rect>& boxes, const BvhBuildOptions& options, DraftTree& tree)
      : boxes_(boxes), options_(options), tree_(tree) {
    centres_.reserve(boxes.size());
    for (const Rect& b : boxes) centres_.push_back(b.center());
  }

  void build() {
    const int n = static_cast<int>(boxes_.size());
    tree_.objects.resize(n);
    std::iota(tree_.objects.begin(), tree_.objects.end(), 0);
    // An explicit stack of nodes still to build (no recursion: a skewed tree
    // over many objects cannot overflow the call stack).
    struct Task {
      int draft;
      int begin;
      int end;
      int depth;
    };
    tree_.nodes.push_back({});
    tree_.root = 0;
    std::vector<Task> tasks{{0, 0, n, 0}};
    while (!tasks.empty()) {
      const Task task = tasks.back();
      tasks.pop_back();
      Rect box = boxes_[tree_.objects[task.begin]];
      for (int i = task.begin + 1; i < task.end; ++i) box = box.united(boxes_[tree_.objects[i]]);
      tree_.nodes[task.draft].box = box;

      int mid = -1;
      const int count = task.end - task.begin;
      if (count > std::max(1, options_.max_objects) && task.depth < options_.max_depth)
        mid = options_.method == BvhBuildMethod::sah ? split_sah(box, task.begin, task.end)
                                                     : split_median(box, task.begin, task.end);
      if (mid < 0) {
        // A leaf: its objects in ascending order.
        std::sort(tree_.objects.begin() + task.begin, tree_.objects.begin() + task.end);
        tree_.nodes[task.draft].first = task.begin;
        tree_.nodes[task.draft].count = count;
        continue;
      }
      const int left = static_cast<int>(tree_.nodes.size());
      tree_.nodes.push_back({});
      tree_.nodes.push_back({});
      tree_.nodes[task.draft].left = left;
      tree_.nodes[task.draft].right = left + 1;
      tasks.push_back({left + 1, mid, task.end, task.depth + 1});
      tasks.push_back({left, task.begin, mid, task.depth + 1});
    }
  }

 private:
  // Median: the longer side of the node's box (x when equal); the lower half
  // of the centres (floor(N/2) objects, ties by id) goes to the first child.
  int split_median(const Rect& box, int begin, int end) {
    const int axis = box.width() >= box.height() ? 0 : 1;
    const int mid = begin + (end - begin) / 2;
    auto first = tree_.objects.begin();
    std::nth_element(first + begin, first + mid, first + end, [&](int a, int b) {
      const double ca = centres_[a][axis];
      const double cb = centres_[b][axis];
      return ca != cb ? ca < cb : a < b;
    });
    return mid;
  }

  // Binned SAH, area in 2D: a cut between bins of the centres costs
  //   C_trav + C_obj * (A_L * N_L + A_R * N_R) / A,
  // a leaf C_obj * N; the cheapest wins, on either axis. Returns -1 for a leaf.
  int split_sah(const Rect& box, int begin, int end) {
    const bool perimeter = options_.sah_perimeter || !(box.area() > 0);
    auto measure = [perimeter](const Rect& r) { return perimeter ? r.perimeter() : r.area(); };
    const double node_measure = measure(box);
    if (!(node_measure > 0)) return -1;  // all objects in one point: no cut helps
    const int count = end - begin;
    const double leaf_cost = options_.sah_object_cost * count;
    auto split_cost = [&](const Rect& l, int nl, const Rect& r, int nr) {
      return options_.sah_traversal_cost +
             options_.sah_object_cost * (measure(l) * nl + measure(r) * nr) / node_measure;
    };

    Rect spread{centres_[tree_.objects[begin]], centres_[tree_.objects[begin]]};
    for (int i = begin; i < end; ++i) {
      const Vec2 c = centres_[tree_.objects[i]];
      spread = spread.united({c, c});
    }
    const int bins = std::max(2, options_.sah_bins);
    auto bin_of = [&](int object, int axis) {
      const double lo = spread.lo(axis);
      const double extent = spread.hi(axis) - lo;
      const double f = (centres_[object][axis] - lo) / extent * bins;
      return f >= bins ? bins - 1 : f > 0 ? static_cast<int>(f) : 0;  // NaN goes to bin 0
    };

    double best_cost = leaf_cost;
    int best_axis = -1;
    int best_cut = 0;  // bins [0, best_cut) go to the first child
    std::vector<int> bin_count(bins);
    std::vector<Rect> bin_box(bins);
    std::vector<int> left_count(bins);
    std::vector<Rect> left_box(bins);
    bool any_axis = false;
    for (int axis = 0; axis < 2; ++axis) {
      if (!(spread.hi(axis) - spread.lo(axis) > 0)) continue;
      any_axis = true;
      std::fill(bin_count.begin(), bin_count.end(), 0);
      for (int i = begin; i < end; ++i) {
        const int o = tree_.objects[i];
        const int b = bin_of(o, axis);
        bin_box[b] = bin_count[b] == 0 ? boxes_[o] : bin_box[b].united(boxes_[o]);
        ++bin_count[b];
      }
      // Sweep from the left: left_*[k] = bins [0, k); then from the right.
      int nl = 0;
      Rect l;
      for (int k = 1; k < bins; ++k) {
        if (bin_count[k - 1] > 0) {
          l = nl == 0 ? bin_box[k - 1] : l.united(bin_box[k - 1]);
          nl += bin_count[k - 1];
        }
        left_count[k] = nl;
        left_box[k] = l;
      }
      int nr = 0;
      Rect r;
      for (int k = bins - 1; k >= 1; --k) {
        if (bin_count[k] > 0) {
          r = nr == 0 ? bin_box[k] : r.united(bin_box[k]);
          nr += bin_count[k];
        }
        if (left_count[k] == 0 || nr == 0) continue;
        const double c = split_cost(left_box[k], left_count[k], r, nr);
        if (c < best_cost) {
          best_cost = c;
          best_axis = axis;
          best_cut = k;
        }
      }
    }

    auto first = tree_.objects.begin();
    if (best_axis >= 0) {
      const auto middle = std::partition(first + begin, first + end,
                                         [&](int o) { return bin_of(o, best_axis) < best_cut; });
      return static_cast<int>(middle - first);
    }
    if (any_axis) return -1;
    // Every centre in one point (the boxes differ only in size): the halves
    // by id, if that is cheaper than a leaf.
    std::sort(first + begin, first + end);
    const int mid = begin + count / 2;
    Rect l = boxes_[tree_.objects[begin]];
    for (int i = begin; i < mid; ++i) l = l.united(boxes_[tree_.objects[i]]);
    Rect r = boxes_[tree_.objects[mid]];
    for (int i = mid; i < end; ++i) r = r.united(boxes_[tree_.objects[i]]);
    return split_cost(l, mid - begin, r, end - mid) < leaf_cost ? mid : -1;
  }

  const std::vector<Rect>& boxes_;
  const BvhBuildOptions& options_;
  DraftTree& tree_;
  std::vector<Vec2> centres_;
};

// Lays the draft tree out in preorder (root = 0, the first child's subtree
// before the second's), each leaf's objects ascending.
void flatten(const DraftTree& draft, std::vector<Bvh::Node>& nodes,
             std::vector<std::int32_t>& child_refs, std::vector<std::int32_t>& object_refs) {
  struct Task {
    int draft;
    int slot;  ///< the place in child_refs that gets this node's id; -1 for the root
  };
  nodes.reserve(draft.nodes.size());
  std::vector<Task> tasks{{draft.root, -1}};
  while (!tasks.empty()) {
    const Task task = tasks.back();
    tasks.pop_back();
    const Draft& d = draft.nodes[task.draft];
    const auto index = static_cast<std::int32_t>(nodes.size());
    if (task.slot >= 0) child_refs[task.slot] = index;
    Bvh::Node node;
    node.box = d.box;
    if (d.is_leaf()) {
      node.first = static_cast<std::int32_t>(object_refs.size());
      node.count = d.count;
      object_refs.insert(object_refs.end(), draft.objects.begin() + d.first,
                         draft.objects.begin() + d.first + d.count);
      std::sort(object_refs.begin() + node.first, object_refs.end());
    } else {
      node.first_child = static_cast<std::int32_t>(child_refs.size());
      node.child_count = 2;
      child_refs.push_back(-1);
      child_refs.push_back(-1);
      tasks.push_back({d.right, node.first_child + 1});
      tasks.push_back({d.left, node.first_child});
    }
    nodes.push_back(node);
  }
}

bool finite(const Rect& r) {
  return std::isfinite(r.min.x) && std::isfinite(r.min.y) && std::isfinite(r.max.x) &&
         std::isfinite(r.max.y);
}

bool covers(const Rect& outer, const Rect& inner) {
  return outer.min.x <= inner.min.x && outer.min.y <= inner.min.y && outer.max.x >= inner.max.x &&
         outer.max.y >= inner.max.y;
}

std::string format_box(const Rect& r) {
  auto num = [](double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  return "[" + num(r.min.x) + ", " + num(r.min.y) + ", " + num(r.max.x) + ", " + num(r.max.y) + "]";
}

}  // namespace

Bvh Bvh::build(const Scene& scene, const BvhBuildOptions& options) {
  Bvh bvh;
  const std::vector<Rect> boxes = object_boxes(scene);
  if (boxes.empty()) {
    Node root;
    root.box = scene.bounds;
    bvh.nodes_.push_back(root);
    bvh.lay_out();
    return bvh;
  }
  DraftTree draft;
  draft.nodes.reserve(2 * boxes.size());
  draft.objects.reserve(boxes.size());
  if (options.method == BvhBuildMethod::bottom_up) {
    BottomUpBuilder(boxes, options, draft).build();
  } else {
    TopDownBuilder(boxes, options, draft).build();
  }
  flatten(draft, bvh.nodes_, bvh.child_refs_, bvh.object_refs_);
  bvh.lay_out();
  return bvh;
}

Bvh Bvh::from_model(const TreeModel& model, const Scene& scene,
                    const std::vector<bool>& box_given) {
  if (model.nodes.empty()) throw InputError("", "/root", "the tree has no nodes");
  const int n = static_cast<int>(model.nodes.size());
  const int object_count = static_cast<int>(scene.objects.size());
  Bvh bvh;
  bvh.nodes_.resize(model.nodes.size());
  std::vector<int> parents(n, 0);
  std::vector<char> in_leaf(object_count, 0);
  for (int i = 0; i < n; ++i) {
    const TreeNode& m = model.nodes[i];
    Node& node = bvh.nodes_[i];
    const std::string where = "node " + std::to_string(i);
    // Every node of a BVH has its bounding volume.
    if (i < static_cast<int>(box_given.size()) && !box_given[i])
      throw InputError("", where, "every node of a BVH needs its bounding box");
    node.box = m.cell;
    if (!finite(node.box)) throw InputError("", where, "the box must have finite coordinates");
    if (node.box.min.x > node.box.max.x || node.box.min.y > node.box.max.y)
      throw InputError("", where, "the box " + format_box(node.box) + " has min above max");
    if (m.is_leaf()) {
      node.first = static_cast<std::int32_t>(bvh.object_refs_.size());
      for (int o : m.objects) {
        if (o < 0 || o >= object_count)
          throw InputError("", where, "leaf refers to an object that is not in the scene");
        const Rect b = scenetree::bounds(scene.objects[o].shape);
        if (!covers(node.box, b))
          throw InputError("", where,
                           "the box " + format_box(node.box) + " does not hold object " +
                               scene.objects[o].id + " (its bounds are " + format_box(b) + ")");
        in_leaf[o] = 1;
        bvh.object_refs_.push_back(o);
      }
      node.count = static_cast<std::int32_t>(bvh.object_refs_.size()) - node.first;
      continue;
    }
    if (!m.objects.empty())
      throw InputError("", where, "only leaves list objects; this node has children");
    node.first_child = static_cast<std::int32_t>(bvh.child_refs_.size());
    node.child_count = static_cast<std::int32_t>(m.children.size());
    for (int c : m.children) {
      if (c <= i || c >= n)
        throw InputError("", where, "children must follow their parent in preorder");
      ++parents[c];
      // The box of a node holds its children's boxes.
      if (!covers(node.box, model.nodes[c].cell))
        throw InputError("", where,
                         "the box " + format_box(node.box) + " does not hold the box " +
                             format_box(model.nodes[c].cell) + " of its child, node " +
                             std::to_string(c));
      bvh.child_refs_.push_back(c);
    }
  }
  for (int i = 1; i < n; ++i)
    if (parents[i] != 1)
      throw InputError("", "node " + std::to_string(i),
                       parents[i] == 0 ? "the node is no node's child"
                                       : "the node is the child of several nodes");
  for (int o = 0; o < object_count; ++o)
    if (!in_leaf[o])
      throw InputError("", "/root",
                       "object " + scene.objects[o].id + " is in no leaf of the hierarchy");
  bvh.lay_out();
  return bvh;
}

void Bvh::lay_out() {
  // Every node but the root is one node's child, so it has exactly one slot.
  std::vector<std::int32_t> slot_of(nodes_.size(), 0);
  std::vector<std::int32_t> run_of(nodes_.size(), 0);  // inner: its children's first slot
  std::int32_t next = 1;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].is_leaf()) continue;
    run_of[i] = next;
    for (const std::int32_t c : children(static_cast<int>(i))) slot_of[c] = next++;
  }
  slots_.assign(static_cast<std::size_t>(next), Slot{});
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    Slot& slot = slots_[slot_of[i]];
    slot.box = n.box;
    slot.node = static_cast<std::int32_t>(i);
    slot.link = n.is_leaf() ? Link{n.first, -1 - n.count} : Link{run_of[i], n.child_count};
  }
  stack_bound_ = stack_bound(
      nodes_.size(), [&](std::size_t i) { return nodes_[i].child_count; },
      [&](std::size_t i, std::size_t k) { return child_refs_[nodes_[i].first_child + k]; });
}

TreeModel Bvh::to_model(const Scene& scene) const {
  TreeModel model;
  model.structure = StructureKind::bvh;
  model.bounds = scene.bounds.united(bounds());
  model.nodes.resize(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    TreeNode& m = model.nodes[i];
    m.id = static_cast<int>(i);
    m.cell = n.box;  // a BVH node's box is its cell
    if (n.is_leaf()) {
      const std::span<const std::int32_t> objs = objects(static_cast<int>(i));
      m.objects.assign(objs.begin(), objs.end());
      continue;
    }
    const std::span<const std::int32_t> kids = children(static_cast<int>(i));
    m.children.assign(kids.begin(), kids.end());
    for (int c : m.children) {
      model.nodes[c].parent = static_cast<int>(i);
      model.nodes[c].depth = m.depth + 1;  // parents precede children in preorder
    }
  }
  assign_labels(model, scene);
  return model;
}

BvhPointQuery Bvh::locate(const Scene& scene, Vec2 p) const {
  BvhPointQuery result;
  std::vector<char> listed(scene.objects.size(), 0);
  std::vector<int> pending{0};
  while (!pending.empty()) {
    const int index = pending.back();
    pending.pop_back();
    // The pre-test: only a box that holds the point is entered.
    ++result.box_tests;
    result.nodes_tested.push_back(index);
    const Node& n = nodes_[index];
    if (!RayBoxTest::holds(n.box, p)) continue;
    result.nodes_entered.push_back(index);
    if (!n.is_leaf()) {
      const std::span<const std::int32_t> kids = children(index);
      for (std::size_t k = kids.size(); k-- > 0;) pending.push_back(kids[k]);  // first child on top
      continue;
    }
    result.leaves.push_back(index);
    for (const std::int32_t o : objects(index)) {
      if (listed[o]) continue;
      ++result.object_tests;
      if (contains(scene.objects[o].shape, p)) {
        listed[o] = 1;
        result.objects.push_back(o);
      }
    }
  }
  std::sort(result.objects.begin(), result.objects.end());
  return result;
}

BvhStats bvh_stats(const Bvh& bvh) {
  BvhStats stats;
  const std::vector<Bvh::Node>& nodes = bvh.nodes();
  std::vector<int> depth(nodes.size(), 0);
  const double root_area = nodes.front().box.area();
  const BvhBuildOptions costs;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Bvh::Node& n = nodes[i];
    ++stats.nodes;
    stats.depth = std::max(stats.depth, depth[i]);
    const double a = n.box.area();
    stats.total_area += a;
    const double weight = root_area > 0 ? a / root_area : 0.0;
    if (n.is_leaf()) {
      ++stats.leaves;
      stats.max_leaf_objects = std::max(stats.max_leaf_objects, static_cast<int>(n.count));
      stats.sah_cost += weight * costs.sah_object_cost * n.count;
      continue;
    }
    ++stats.inner;
    stats.sah_cost += weight * costs.sah_traversal_cost;
    const std::span<const std::int32_t> kids = bvh.children(static_cast<int>(i));
    for (std::size_t a_index = 0; a_index < kids.size(); ++a_index) {
      depth[kids[a_index]] = depth[i] + 1;
      for (std::size_t b_index = a_index + 1; b_index < kids.size(); ++b_index)
        stats.sibling_overlap +=
            intersection_area(nodes[kids[a_index]].box, nodes[kids[b_index]].box);
    }
  }
  return stats;
}

std::string to_string(BvhBuildMethod method) {
  switch (method) {
    case BvhBuildMethod::bottom_up:
      return "bottom_up";
    case BvhBuildMethod::median:
      return "median";
    case BvhBuildMethod::sah:
      return "sah";
  }
  return "bottom_up";
}

bool parse_bvh_build_method(const std::string& text, BvhBuildMethod& method) {
  if (text == "bottom_up" || text == "bottom-up")
    method = BvhBuildMethod::bottom_up;
  else if (text == "median")
    method = BvhBuildMethod::median;
  else if (text == "sah")
    method = BvhBuildMethod::sah;
  else
    return false;
  return true;
}

}  // namespace scenetree
