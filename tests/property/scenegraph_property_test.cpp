// Scene graphs on many random graphs with pointers: evaluation equals that of
// the same graph with every pointer expanded into a copy; each semantics
// gives the appearance its rule defines, computed here independently; the
// two agree where no group or transform holds a property; every broken
// rule is rejected with its message, in the library and in files.
#include <gtest/gtest.h>

#include <ostream>
#include <random>
#include <string>
#include <vector>

#include <scenetree/core/error.hpp>
#include <scenetree/io/scenegraph_io.hpp>
#include <scenetree/scenegraph/evaluation.hpp>
#include <scenetree/scenegraph/scenegraph.hpp>

namespace scenetree {

// Readable failures: gtest finds these by argument-dependent lookup.
void PrintTo(const Appearance& a, std::ostream* out) {
  *out << "{texture " << a.texture.value_or("-") << ", fill " << a.fill.value_or("-") << ", stroke "
       << a.stroke.value_or("-") << ", kd " << (a.kd ? std::to_string(*a.kd) : "-") << ", ks "
       << (a.ks ? std::to_string(*a.ks) : "-") << "}";
}

namespace {

// A graph as the builder receives it, in preorder: node i's parent is < i.
struct Spec {
  std::vector<int> parents;
  std::vector<GraphNode> nodes;
  Semantics semantics = Semantics::scoped;

  SceneGraphBuilder builder() const {
    SceneGraphBuilder b(semantics);
    for (std::size_t i = 0; i < nodes.size(); ++i) b.add(parents[i], nodes[i]);
    return b;
  }
  SceneGraph build() const { return builder().build(); }
};

struct GeneratorOptions {
  // Groups become separators and no property or following light sits
  // directly in a transform, nor a pointer to one: then nothing can leak,
  // whatever the semantics.
  bool nothing_leaks = false;
};

class GraphGenerator {
 public:
  explicit GraphGenerator(unsigned seed) : rng_(seed) {}

  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }

  Spec graph(const GeneratorOptions& options = {}) {
    options_ = options;
    spec_ = Spec{};
    spec_.semantics = chance(0.5) ? Semantics::scoped : Semantics::sequential;
    ancestors_.clear();
    uses_ = 0;
    add(-1, grouping(0));
    fill(0, 1);
    return spec_;
  }

 private:
  std::string id_for(int index) {
    std::string id = "n";
    id += std::to_string(index);
    return id;
  }

  GraphNode grouping(int depth) {
    const int kind = integer(0, 2);
    if (kind == 0 && depth > 0) {
      Transform t;
      if (chance(0.6))
        t.translate = Vec2{static_cast<double>(integer(-4, 4)), 0.5 * integer(-4, 4)};
      if (chance(0.4)) t.rotate = 15.0 * integer(-12, 12);
      if (chance(0.3)) t.scale = Vec2{0.5 * integer(1, 4), 0.5 * integer(1, 4)};
      return GraphNode::make_transform(t);
    }
    if (kind == 1 || options_.nothing_leaks) return GraphNode::make_separator();
    return GraphNode::make_group();
  }

  GraphNode leaf(bool parent_is_transform) {
    static const char* kColours[] = {"red", "green", "blue", "#abc", "#102030"};
    const bool no_leak = options_.nothing_leaks && parent_is_transform;
    for (;;) {
      const int kind = integer(0, 9);
      if (kind <= 2) {
        if (no_leak) continue;
        Appearance a;
        if (chance(0.6)) a.fill = kColours[integer(0, 4)];
        if (chance(0.3)) a.texture = chance(0.5) ? "wood" : "stone";
        if (chance(0.3)) a.kd = 0.25 * integer(0, 4);
        if (a.empty()) a.stroke = "black";
        return GraphNode::make_property(a);
      }
      if (kind <= 6) {
        const double x = integer(-3, 3);
        switch (integer(0, 3)) {
          case 0:
            return GraphNode::make_shape(Rect{{x, 0}, {x + 1, 2}});
          case 1:
            return GraphNode::make_shape(Circle{{x, 1}, 0.5});
          case 2:
            return GraphNode::make_shape(Segment{{x, 0}, {x + 2, 1}});
          default:
            return GraphNode::make_shape(Polygon{{{x, 0}, {x + 1, 0}, {x, 1}}});
        }
      }
      if (kind <= 8) {
        const LightScope scope = static_cast<LightScope>(integer(0, 2));
        if (no_leak && scope == LightScope::following) continue;
        return GraphNode::make_light({Vec2{0, 3}, std::nullopt, scope});
      }
      return GraphNode::make_camera({Rect{{0, 0}, {4, 3}}, std::nullopt});
    }
  }

  int add(int parent, GraphNode node) {
    const int index = static_cast<int>(spec_.nodes.size());
    if (node.id.empty() && chance(0.85)) node.id = id_for(index);
    spec_.parents.push_back(parent);
    spec_.nodes.push_back(std::move(node));
    return index;
  }

  // A target for a use about to be added at the end: a node with an id,
  // earlier in preorder, and no ancestor of the use.
  int pick_target(bool in_transform) {
    std::vector<int> candidates;
    for (int i = 0; i < static_cast<int>(spec_.nodes.size()); ++i) {
      if (spec_.nodes[static_cast<std::size_t>(i)].id.empty()) continue;
      if (options_.nothing_leaks && in_transform && leaks(i)) continue;
      bool ancestor = false;
      for (int a : ancestors_) ancestor |= a == i;
      if (!ancestor) candidates.push_back(i);
    }
    if (candidates.empty()) return -1;
    return candidates[static_cast<std::size_t>(
        integer(0, static_cast<int>(candidates.size()) - 1))];
  }

  // Whether a node would set the state where a pointer to it stands.
  bool leaks(int node) const {
    for (;;) {
      const GraphNode& n = spec_.nodes[static_cast<std::size_t>(node)];
      if (n.type == GraphNodeType::property) return true;
      if (n.type == GraphNodeType::light) return n.light.scope == LightScope::following;
      if (n.type != GraphNodeType::use) return false;
      int next = -1;
      for (std::size_t i = 0; i < spec_.nodes.size() && next < 0; ++i)
        if (spec_.nodes[i].id == n.ref) next = static_cast<int>(i);
      node = next;
    }
  }

  void fill(int parent, int depth) {
    ancestors_.push_back(parent);
    const bool in_transform =
        spec_.nodes[static_cast<std::size_t>(parent)].type == GraphNodeType::transform;
    const int children = depth >= 5 ? integer(0, 2) : integer(1, 4);
    for (int k = 0; k < children && spec_.nodes.size() < 45; ++k) {
      const int kind = integer(0, 9);
      if (kind <= 3 && depth < 5) {
        const int g = add(parent, grouping(depth));
        fill(g, depth + 1);
      } else if (kind <= 5 && uses_ < 6) {
        const int target = pick_target(in_transform);
        if (target < 0) continue;
        ++uses_;
        add(parent, GraphNode::make_use(spec_.nodes[static_cast<std::size_t>(target)].id));
      } else {
        add(parent, leaf(in_transform));
      }
    }
    ancestors_.pop_back();
  }

  std::mt19937 rng_;
  GeneratorOptions options_;
  Spec spec_;
  std::vector<int> ancestors_;
  int uses_ = 0;
};

constexpr int kGraphs = 400;

std::vector<std::string> labels(const SceneGraph& g, const std::vector<int>& path) {
  std::vector<std::string> out;
  for (int n : path) out.push_back(g.label(n));
  return out;
}

std::vector<std::vector<std::string>> light_paths(const SceneGraph& g, const Evaluation& e,
                                                  const std::vector<int>& lights) {
  std::vector<std::vector<std::string>> out;
  for (int l : lights) out.push_back(labels(g, e.lights[static_cast<std::size_t>(l)].path));
  return out;
}

bool same_matrix(const Affine2& x, const Affine2& y) {
  return x.a == y.a && x.b == y.b && x.c == y.c && x.d == y.d && x.e == y.e && x.f == y.f;
}

TEST(SceneGraphProperty, EvaluationEqualsThatOfTheExpandedTree) {
  GraphGenerator gen(7);
  int with_pointers = 0;
  for (int round = 0; round < kGraphs; ++round) {
    const Spec spec = gen.graph();
    const SceneGraph g = spec.build();
    const SceneGraph full = expand_pointers(g);
    for (const Semantics s : {Semantics::scoped, Semantics::sequential}) {
      SCOPED_TRACE("graph " + std::to_string(round) + ", " + to_string(s));
      EvaluationTrace trace_g, trace_full;
      const Evaluation a = evaluate(g, trace_g, {.semantics = s});
      const Evaluation b = evaluate(full, trace_full, {.semantics = s});
      with_pointers += a.stats.pointers_followed > 0;
      EXPECT_EQ(b.stats.pointers_followed, 0);
      ASSERT_EQ(a.drawables.size(), b.drawables.size());
      for (std::size_t i = 0; i < a.drawables.size(); ++i) {
        const Drawable& x = a.drawables[i];
        const Drawable& y = b.drawables[i];
        EXPECT_EQ(labels(g, x.path), labels(full, y.path)) << i;
        EXPECT_TRUE(same_matrix(x.matrix, y.matrix)) << i;
        EXPECT_EQ(x.appearance, y.appearance) << i;
        EXPECT_EQ(light_paths(g, a, x.lights), light_paths(full, b, y.lights)) << i;
        EXPECT_EQ(full.node(y.node).copy_of, x.node) << i;
      }
      ASSERT_EQ(a.lights.size(), b.lights.size());
      ASSERT_EQ(a.cameras.size(), b.cameras.size());
      for (std::size_t i = 0; i < a.cameras.size(); ++i)
        EXPECT_TRUE(same_matrix(a.cameras[i].matrix, b.cameras[i].matrix));
      // A pointer adds its own enter and leave steps, nothing else.
      EXPECT_EQ(trace_g.steps.size(), trace_full.steps.size() + 2 * a.stats.pointers_followed);
    }
  }
  EXPECT_GT(with_pointers, kGraphs / 2);  // the property is about pointers
}

// The appearance and lights each semantics defines, read off the expanded
// tree without evaluating it: a property (or a following light) reaches a
// shape when
//  - scoped: it is an earlier sibling of the shape or of one of its ancestors;
//  - sequential: it comes earlier in preorder and no separator that holds it
//    has closed before the shape.
// A subtree light reaches every shape under its parent; a global one all.
struct Expected {
  Appearance appearance;
  std::vector<int> lights;  // light nodes of the expanded tree, in preorder
};

Expected expected_for(const SceneGraph& t, int shape, Semantics s) {
  Expected out;
  const std::vector<int> chain = t.ancestors_and_self(shape);
  auto reaches = [&](int p) {
    if (s == Semantics::scoped) {
      const int parent = t.node(p).parent;
      for (std::size_t i = 1; i < chain.size(); ++i)
        if (chain[i - 1] == parent && p < chain[i]) return true;
      return false;
    }
    if (p >= shape) return false;
    for (int a = t.node(p).parent; a >= 0; a = t.node(a).parent)
      if (t.node(a).type == GraphNodeType::separator && !t.is_ancestor_or_self(a, shape))
        return false;
    return true;
  };
  for (int p = 0; p < t.size(); ++p) {
    const GraphNode& n = t.node(p);
    if (n.type == GraphNodeType::property && reaches(p)) out.appearance.override_with(n.appearance);
    if (n.type != GraphNodeType::light) continue;
    bool lit = false;
    switch (n.light.scope) {
      case LightScope::global:
        lit = true;
        break;
      case LightScope::subtree:
        lit = n.parent >= 0 && t.is_ancestor_or_self(n.parent, shape);
        break;
      case LightScope::following:
        lit = reaches(p);
        break;
    }
    if (lit) out.lights.push_back(p);
  }
  return out;
}

TEST(SceneGraphProperty, EachSemanticsGivesTheAppearanceItsRuleDefines) {
  GraphGenerator gen(11);
  int differing = 0;
  for (int round = 0; round < kGraphs; ++round) {
    const SceneGraph full = expand_pointers(gen.graph().build());
    Evaluation by[2];
    for (const Semantics s : {Semantics::scoped, Semantics::sequential}) {
      SCOPED_TRACE("graph " + std::to_string(round) + ", " + to_string(s));
      const Evaluation e = evaluate(full, {.semantics = s});
      for (const Drawable& d : e.drawables) {
        const Expected want = expected_for(full, d.node, s);
        EXPECT_EQ(d.appearance, want.appearance) << full.display_path(d.node);
        std::vector<int> got;
        for (int l : d.lights) got.push_back(e.lights[static_cast<std::size_t>(l)].node);
        EXPECT_EQ(got, want.lights) << full.display_path(d.node);
      }
      by[s == Semantics::scoped ? 0 : 1] = e;
    }
    // Transforms and the drawn paths never depend on the semantics.
    ASSERT_EQ(by[0].drawables.size(), by[1].drawables.size());
    bool differ = false;
    for (std::size_t i = 0; i < by[0].drawables.size(); ++i) {
      EXPECT_EQ(by[0].drawables[i].path, by[1].drawables[i].path);
      EXPECT_TRUE(same_matrix(by[0].drawables[i].matrix, by[1].drawables[i].matrix));
      differ |= !(by[0].drawables[i].appearance == by[1].drawables[i].appearance);
    }
    differing += differ;
  }
  EXPECT_GT(differing, 10);  // the graphs do show the difference
}

TEST(SceneGraphProperty, TheSemanticsAgreeWhenNothingCanLeak) {
  GraphGenerator gen(13);
  for (int round = 0; round < kGraphs; ++round) {
    SCOPED_TRACE("graph " + std::to_string(round));
    const SceneGraph g = gen.graph({.nothing_leaks = true}).build();
    const Evaluation scoped = evaluate(g, {.semantics = Semantics::scoped});
    const Evaluation sequential = evaluate(g, {.semantics = Semantics::sequential});
    ASSERT_EQ(scoped.drawables.size(), sequential.drawables.size());
    for (std::size_t i = 0; i < scoped.drawables.size(); ++i) {
      EXPECT_EQ(scoped.drawables[i].appearance, sequential.drawables[i].appearance);
      EXPECT_EQ(scoped.drawables[i].lights, sequential.drawables[i].lights);
    }
  }
}

// ---------------------------------------------------------------------------
// Broken rules

// Every problem of the builder, as "rule: message" lines, for a failure message.
std::string listed(const std::vector<GraphProblem>& problems) {
  std::string out;
  for (const GraphProblem& p : problems) out += to_string(p.rule) + ": " + p.message + "\n";
  return out;
}

const GraphProblem* find_rule(const std::vector<GraphProblem>& problems, GraphRule rule) {
  for (const GraphProblem& p : problems)
    if (p.rule == rule) return &p;
  return nullptr;
}

TEST(SceneGraphProperty, EveryBrokenRuleIsRejectedWithItsMessage) {
  GraphGenerator gen(17);
  int checked[4] = {0, 0, 0, 0};
  for (int round = 0; round < kGraphs; ++round) {
    SCOPED_TRACE("graph " + std::to_string(round));
    const Spec spec = gen.graph();
    const SceneGraph g = spec.build();  // valid, and in the spec's order
    const int n = g.size();
    // A new pointer as the last child of a grouping node P: its path is P's plus "bad".
    std::vector<int> groupings;
    for (int i = 0; i < n; ++i)
      if (g.node(i).can_have_children()) groupings.push_back(i);
    const int p =
        groupings[static_cast<std::size_t>(gen.integer(0, static_cast<int>(groupings.size()) - 1))];
    const std::string use_at = "use \"bad\" at " + g.display_path(p) + "/bad";
    auto with_use = [&](const std::string& ref) {
      Spec bad = spec;
      bad.parents.push_back(p);
      bad.nodes.push_back(GraphNode::make_use(ref, "bad"));
      return bad.builder().problems();
    };

    // 1. To an ancestor (a cycle).
    std::vector<int> ancestors;
    for (int a : g.ancestors_and_self(p))
      if (!g.node(a).id.empty()) ancestors.push_back(a);
    if (!ancestors.empty()) {
      const int a = ancestors[static_cast<std::size_t>(
          gen.integer(0, static_cast<int>(ancestors.size()) - 1))];
      const auto problems = with_use(g.node(a).id);
      const GraphProblem* found = find_rule(problems, GraphRule::target_is_ancestor);
      ASSERT_NE(found, nullptr) << listed(problems);
      EXPECT_EQ(found->member, "ref");
      EXPECT_EQ(found->message, use_at + " points to " + g.describe(a) +
                                    ", its own ancestor; the rule: a pointer never points to an "
                                    "ancestor (that would be a cycle), only to a node whose "
                                    "subtree is complete before it");
      ++checked[0];
    }

    // 2. To the right: any node after P's subtree.
    std::vector<int> right;
    for (int r = g.subtree_end(p); r < n; ++r)
      if (!g.node(r).id.empty()) right.push_back(r);
    if (!right.empty()) {
      const int r =
          right[static_cast<std::size_t>(gen.integer(0, static_cast<int>(right.size()) - 1))];
      const auto problems = with_use(g.node(r).id);
      const GraphProblem* found = find_rule(problems, GraphRule::target_to_the_right);
      ASSERT_NE(found, nullptr) << listed(problems);
      EXPECT_EQ(found->message, use_at + " points to " + g.describe(r) +
                                    ", which lies to its right; the rule: a pointer points only "
                                    "to a node whose subtree is complete before it in "
                                    "left-to-right order");
      ++checked[1];
    }

    // 3. To nothing.
    {
      const auto problems = with_use("nowhere");
      const GraphProblem* found = find_rule(problems, GraphRule::unknown_target);
      ASSERT_NE(found, nullptr) << listed(problems);
      EXPECT_EQ(found->message, use_at +
                                    " points to \"nowhere\", and no node has that id; the "
                                    "rule: a pointer names the node it points to by its id");
      ++checked[2];
    }

    // 4. Two nodes with one id: the later one is named first.
    std::vector<int> with_id;
    for (int i = 1; i < n; ++i)
      if (!g.node(i).id.empty()) with_id.push_back(i);
    if (with_id.size() >= 2) {
      const int i =
          with_id[static_cast<std::size_t>(gen.integer(0, static_cast<int>(with_id.size()) - 2))];
      const int j = with_id.back();
      Spec bad = spec;
      const std::string id = g.node(i).id;
      bad.nodes[static_cast<std::size_t>(j)].id = id;
      const auto problems = bad.builder().problems();
      const GraphProblem* found = find_rule(problems, GraphRule::duplicate_id);
      ASSERT_NE(found, nullptr) << listed(problems);
      EXPECT_EQ(found->node, j);
      EXPECT_EQ(found->other, i);
      const std::string j_at = to_string(g.node(j).type) + " \"" + id + "\" at " +
                               g.display_path(g.node(j).parent) + "/" + id;
      EXPECT_EQ(found->message, "duplicate id \"" + id + "\": " + j_at + " and " + g.describe(i) +
                                    "; the rule: every id names one node");
      ++checked[3];
    }
  }
  for (int c : checked) EXPECT_GT(c, kGraphs / 4);
}

TEST(SceneGraphProperty, FilesRoundTripAndBrokenPointersAreRejectedAtTheirRef) {
  GraphGenerator gen(19);
  for (int round = 0; round < kGraphs; ++round) {
    SCOPED_TRACE("graph " + std::to_string(round));
    const SceneGraph g = gen.graph().build();
    const io::json file = io::scenegraph_to_json(g);
    std::vector<std::string> pointers;
    const SceneGraph again = io::scenegraph_from_json(file, "g.json", "", &pointers);
    EXPECT_EQ(io::scenegraph_to_json(again), file);
    const Evaluation a = evaluate(g);
    const Evaluation b = evaluate(again);
    EXPECT_EQ(io::evaluation_to_json(g, a), io::evaluation_to_json(again, b));
    // Point every use at its own first ancestor with an id, or at itself.
    for (int u = 0; u < g.size(); ++u) {
      if (g.node(u).type != GraphNodeType::use) continue;
      io::json bad = file;
      std::string target = g.node(u).id;
      for (int a = g.node(u).parent; a >= 0 && target.empty(); a = g.node(a).parent)
        target = g.node(a).id;
      if (target.empty()) continue;
      const std::string ref = pointers[static_cast<std::size_t>(u)] + "/ref";
      bad[io::json::json_pointer(ref)] = target;
      try {
        io::scenegraph_from_json(bad, "g.json");
        ADD_FAILURE() << "accepted a pointer to an ancestor at " << ref;
      } catch (const InputError& e) {
        EXPECT_EQ(e.where(), ref);
        EXPECT_NE(std::string(e.what()).find("the rule: a pointer never points to"),
                  std::string::npos)
            << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace scenetree
