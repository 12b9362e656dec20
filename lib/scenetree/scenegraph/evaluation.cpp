#include <scenetree/scenegraph/evaluation.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace scenetree {

namespace {

bool finite(const Affine2& m) {
  return std::isfinite(m.a) && std::isfinite(m.b) && std::isfinite(m.c) && std::isfinite(m.d) &&
         std::isfinite(m.e) && std::isfinite(m.f);
}

// How captions name a node: its id, or its path when it has none.
std::string name_of(const SceneGraph& g, int node) {
  const GraphNode& n = g.node(node);
  return n.id.empty() ? g.display_path(node) : n.id;
}

std::string appearance_words(const Appearance& a, bool czech) {
  std::string out;
  auto add = [&](const char* en, const char* cs, const std::string& value) {
    if (!out.empty()) out += ", ";
    out += (czech ? cs : en);
    out += " " + value;
  };
  // Czech writes a decimal comma.
  auto number = [czech](double v) {
    std::string s = std::to_string(v);
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    if (czech) std::replace(s.begin(), s.end(), '.', ',');
    return s;
  };
  if (a.texture) add("texture", "textura", *a.texture);
  if (a.fill) add("fill", "barva", colour_words(*a.fill, czech));
  if (a.stroke) add("stroke", "obrys", colour_words(*a.stroke, czech));
  if (a.kd) add("kd", "kd", number(*a.kd));
  if (a.ks) add("ks", "ks", number(*a.ks));
  return out;
}

// Czech plural of "vykreslená geometrie" (a scene graph's shapes) for a count.
std::string drawn_words_cs(std::size_t n) {
  const std::string count = std::to_string(n);
  if (n == 1) return count + " vykreslená geometrie";
  if (n >= 2 && n <= 4) return count + " vykreslené geometrie";
  return count + " vykreslených geometrií";
}

// The evaluator. Run twice: the first run (no trace, no drawables) only
// finds every light's instance, so that the second knows the global lights
// from the start and a subtree light before the walk reaches it.
class Evaluator {
 public:
  Evaluator(const SceneGraph& graph, const EvaluationOptions& options, Evaluation& out,
            EvaluationTrace* trace, bool lights_only,
            const std::map<std::vector<int>, int>* light_index)
      : g_(graph),
        options_(options),
        semantics_(options.semantics.value_or(graph.semantics())),
        out_(out),
        trace_(trace),
        lights_only_(lights_only),
        light_index_(light_index) {
    out_.semantics = semantics_;
    if (!lights_only_) {
      for (std::size_t i = 0; i < out_.lights.size(); ++i)
        if (g_.node(out_.lights[i].node).light.scope == LightScope::global)
          global_.push_back(static_cast<int>(i));
    }
  }

  std::map<std::vector<int>, int>& found_lights() { return found_lights_; }

  void run() {
    record(EvaluationAction::start, -1, -1, -1, false);
    visit(0);
    record(EvaluationAction::done, -1, -1, -1, false);
  }

 private:
  [[noreturn]] void fail(GraphRule rule, int node, const std::string& message) const {
    throw SceneGraphError(GraphProblem{rule, node, -1, "", message});
  }

  bool saves_state(const GraphNode& n) const {
    if (n.type == GraphNodeType::separator) return true;
    return semantics_ == Semantics::scoped &&
           (n.type == GraphNodeType::group || n.type == GraphNodeType::transform);
  }

  int resolve(int node) const {
    while (g_.node(node).type == GraphNodeType::use) node = g_.node(node).target;
    return node;
  }

  int light_instance(const std::vector<int>& path) const {
    if (lights_only_) return -1;
    return light_index_->at(path);
  }

  [[gnu::noinline]] void visit(int node) {
    path_.push_back(node);
    evaluate_node(node, -1);
    path_.pop_back();
  }

  // The recursion: kept small, since a pointer chain nests it up to
  // max_depth levels; everything else lives in the functions it calls,
  // which are not inlined so that their locals stay off the recursion's
  // frames.
  void evaluate_node(int node, int through) {
    if (++out_.stats.nodes_visited > options_.max_visits) fail_visits(node);
    if (static_cast<int>(stack_.size()) >= options_.max_depth) fail_depth(node);
    stack_.push_back(node);
    out_.stats.max_depth = std::max(out_.stats.max_depth, static_cast<int>(stack_.size()));
    const GraphNode& n = g_.node(node);
    const bool saves = n.can_have_children() && saves_state(n);
    const std::size_t lit = enter(node, through, saves);

    // The children, left to right; a pointer's target at the pointer's place.
    if (n.can_have_children()) {
      for (int child : n.children) visit(child);
    } else if (n.type == GraphNodeType::use) {
      evaluate_node(n.target, node);
    }
    leave(node, through, saves, lit);
  }

  // On the way down: the node's effect, then its step. Returns how many
  // subtree lights it brought into force.
  [[gnu::noinline]] std::size_t enter(int node, int through, bool saves) {
    const GraphNode& n = g_.node(node);
    int drawable = -1;
    std::vector<int> lit_here;  // subtree lights this node brings into force
    switch (n.type) {
      case GraphNodeType::transform: {
        const Affine2 m = n.transform.to_matrix();
        const Affine2 world = world_.back() * m;
        if (!finite(world)) {
          fail(GraphRule::not_finite, node,
               "the world matrix at " + g_.describe(node) +
                   " overflows; the rule: every matrix is finite");
        }
        transforms_.push_back({node, m});
        world_.push_back(world);
        out_.stats.max_transforms =
            std::max(out_.stats.max_transforms, static_cast<int>(transforms_.size()));
        break;
      }
      case GraphNodeType::property:
        state_.appearance.override_with(n.appearance);
        break;
      case GraphNodeType::shape:
        drawable = draw(node);
        break;
      case GraphNodeType::light: {
        if (lights_only_) {
          found_lights_.emplace(path_, static_cast<int>(out_.lights.size()));
          out_.lights.push_back({node, path_, world_.back()});
        } else if (n.light.scope == LightScope::following) {
          state_.following_lights.push_back(light_instance(path_));
        }
        break;
      }
      case GraphNodeType::camera:
        if (lights_only_) break;
        out_.cameras.push_back({node, path_, world_.back()});
        break;
      case GraphNodeType::use:
        ++out_.stats.pointers_followed;
        break;
      default:
        break;
    }
    if (saves) saved_.push_back({node, state_});
    if (n.can_have_children()) {
      // A subtree light lights every shape under its parent, before it or
      // after it: it comes into force when the parent is entered.
      for (int child : n.children) {
        const GraphNode& c = g_.node(resolve(child));
        if (c.type == GraphNodeType::light && c.light.scope == LightScope::subtree &&
            !lights_only_) {
          path_.push_back(child);
          lit_here.push_back(light_instance(path_));
          path_.pop_back();
        }
      }
      subtree_lights_.insert(subtree_lights_.end(), lit_here.begin(), lit_here.end());
    }
    record(EvaluationAction::enter, node, through, drawable, false, &lit_here);
    return lit_here.size();
  }

  // On the way up: what the node saved is restored, its transform popped.
  [[gnu::noinline]] void leave(int node, int through, bool saves, std::size_t lit) {
    const GraphNode& n = g_.node(node);
    if (n.can_have_children()) {
      subtree_lights_.resize(subtree_lights_.size() - lit);
      if (saves) {
        state_ = std::move(saved_.back().state);
        saved_.pop_back();
      }
    }
    if (n.type == GraphNodeType::transform) {
      transforms_.pop_back();
      world_.pop_back();
    }
    stack_.pop_back();
    record(EvaluationAction::leave, node, through, -1, saves);
  }

  [[noreturn, gnu::noinline]] void fail_visits(int node) const {
    fail(GraphRule::too_many_visits, node,
         "the pointers multiply the nodes to evaluate beyond " +
             std::to_string(options_.max_visits) + " (at " + g_.describe(node) +
             "); the rule: an evaluation enters at most " + std::to_string(options_.max_visits) +
             " nodes");
  }

  [[noreturn, gnu::noinline]] void fail_depth(int node) const {
    fail(GraphRule::evaluation_too_deep, node,
         "pointers nest the evaluation deeper than " + std::to_string(options_.max_depth) +
             " levels (at " + g_.describe(node) + "); the rule: an evaluation is at most " +
             std::to_string(options_.max_depth) + " levels deep");
  }

  int draw(int node) {
    if (static_cast<long long>(drawn_) >= options_.max_drawables) {
      fail(GraphRule::too_many_drawables, node,
           "the pointers multiply the drawn shapes beyond " +
               std::to_string(options_.max_drawables) + " (at " + g_.describe(node) +
               "); the rule: an evaluation draws at most " +
               std::to_string(options_.max_drawables) + " shapes");
    }
    ++drawn_;
    if (lights_only_) return -1;
    Drawable d;
    d.node = node;
    d.path = path_;
    d.matrix = world_.back();
    d.appearance = state_.appearance;
    d.lights = lights_in_force();
    out_.drawables.push_back(std::move(d));
    return static_cast<int>(out_.drawables.size()) - 1;
  }

  std::vector<int> lights_in_force() const {
    std::vector<int> all = global_;
    all.insert(all.end(), subtree_lights_.begin(), subtree_lights_.end());
    all.insert(all.end(), state_.following_lights.begin(), state_.following_lights.end());
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    return all;
  }

  [[gnu::noinline]] void record(EvaluationAction action, int node, int through, int drawable,
                                bool restored, const std::vector<int>* lit_here = nullptr) {
    if (trace_ == nullptr) return;
    if (static_cast<int>(trace_->steps.size()) >= options_.max_trace_steps) {
      fail(GraphRule::too_many_steps, node,
           "the trace would have more than " + std::to_string(options_.max_trace_steps) +
               " steps; the rule: a trace has at most " + std::to_string(options_.max_trace_steps) +
               " steps (evaluate without a trace)");
    }
    trace_entries_ +=
        static_cast<long long>(path_.size() + stack_.size() + transforms_.size() + saved_.size());
    if (trace_entries_ > options_.max_trace_entries) {
      fail(GraphRule::too_many_steps, node,
           "the trace would hold more than " + std::to_string(options_.max_trace_entries) +
               " stack entries; the rule: a trace holds at most " +
               std::to_string(options_.max_trace_entries) + " (evaluate without a trace)");
    }
    EvaluationStep s;
    s.index = static_cast<int>(trace_->steps.size());
    s.action = action;
    s.node = node;
    s.through = through;
    if (node >= 0) s.path = path_;
    s.stack = stack_;
    s.transforms = transforms_;
    s.matrix = world_.back();
    s.state = state_;
    s.saved = saved_;
    s.lights = lights_in_force();
    s.drawable = drawable;
    s.drawn = static_cast<int>(out_.drawables.size());
    s.restored = restored;
    s.caption = caption(s, lit_here);
    trace_->steps.push_back(std::move(s));
  }

  std::string light_names(const std::vector<int>& lights) const {
    std::string out;
    for (int l : lights) {
      if (!out.empty()) out += ", ";
      out += name_of(g_, out_.lights[static_cast<std::size_t>(l)].node);
    }
    return out;
  }

  EvaluationCaption caption(const EvaluationStep& s, const std::vector<int>* lit_here) const {
    EvaluationCaption c;
    const std::string product = product_name(g_, s.transforms);
    if (s.action == EvaluationAction::start) {
      c.en =
          "Start at the root: the transform stack is empty (the identity), the state is the "
          "default one.";
      c.cs = "Začínáme v kořeni: zásobník transformací je prázdný (identita), stav je výchozí.";
      if (!global_.empty()) {
        c.en += " Global lights act everywhere: " + light_names(global_) + ".";
        c.cs += " Globální světla působí všude: " + light_names(global_) + ".";
      }
      return c;
    }
    if (s.action == EvaluationAction::done) {
      const std::size_t n = out_.drawables.size();
      c.en = "Done: " + std::to_string(n) + (n == 1 ? " drawable" : " drawables") +
             ", each with the product of the transformations above it.";
      c.cs = "Hotovo: " + drawn_words_cs(n) + ", každá se složením transformací nad ní.";
      return c;
    }
    const GraphNode& n = g_.node(s.node);
    const std::string name = name_of(g_, s.node);
    const bool enter = s.action == EvaluationAction::enter;
    std::string pointer_en, pointer_cs;
    if (s.through >= 0) {
      pointer_en = " (the target of pointer " + name_of(g_, s.through) + ")";
      pointer_cs = " (cíl ukazatele " + name_of(g_, s.through) + ")";
    }
    auto lit = [&] {
      if (!lit_here || lit_here->empty()) return;
      c.en += " Light " + light_names(*lit_here) + " lights this whole subtree.";
      c.cs += " Světlo " + light_names(*lit_here) + " osvětluje celý tento podstrom.";
    };
    switch (n.type) {
      case GraphNodeType::group:
      case GraphNodeType::separator: {
        const bool group = n.type == GraphNodeType::group;
        if (enter) {
          c.en = (group ? "Enter group " : "Enter separator ") + name + pointer_en + ".";
          c.cs = (group ? "Vstup do skupiny " : "Vstup do separátoru ") + name + pointer_cs + ".";
          if (!group) {
            c.en += " A separator saves the state.";
            c.cs += " Separátor uloží stav.";
          } else if (semantics_ == Semantics::scoped) {
            c.en += " It saves the state.";
            c.cs += " Uloží stav.";
          } else {
            c.en += " In the sequential semantics a group does not save the state.";
            c.cs += " V sekvenční sémantice skupina stav neukládá.";
          }
          lit();
        } else {
          c.en = (group ? "Leave group " : "Leave separator ") + name + ": ";
          c.cs = (group ? "Odchod ze skupiny " : "Odchod ze separátoru ") + name + ": ";
          if (s.restored) {
            c.en += "the saved state is restored.";
            c.cs += "obnoví se uložený stav.";
          } else {
            c.en += "the state stays (sequential semantics), its properties reach what follows.";
            c.cs +=
                "stav zůstává (sekvenční sémantika), jeho vlastnosti platí i pro to, co "
                "následuje.";
          }
        }
        break;
      }
      case GraphNodeType::transform:
        if (enter) {
          c.en = "Enter transformation " + name + pointer_en + ": push " + name +
                 " onto the stack; the product is " + product + ".";
          c.cs = "Vstup do transformace " + name + pointer_cs + ": " + name +
                 " uložíme na zásobník; složená transformace je " + product + ".";
          if (semantics_ == Semantics::scoped) {
            c.en += " It saves the state.";
            c.cs += " Uloží stav.";
          }
          lit();
        } else {
          c.en = "Leave transformation " + name + ": pop " + name +
                 " from the stack; the product is " + product + ".";
          c.cs = "Odchod z transformace " + name + ": " + name +
                 " odebereme ze zásobníku; složená transformace je " + product + ".";
          if (s.restored) {
            c.en += " The saved state is restored.";
            c.cs += " Obnoví se uložený stav.";
          }
        }
        break;
      case GraphNodeType::property:
        if (enter) {
          c.en = "Property " + name + pointer_en + ": " + appearance_words(n.appearance, false) +
                 ". The last value found applies: to its siblings on the right and their "
                 "subtrees; unset keys are inherited.";
          c.cs = "Vlastnost " + name + pointer_cs + ": " + appearance_words(n.appearance, true) +
                 ". Platí poslední nalezená hodnota: pro sourozence vpravo a jejich podstromy; "
                 "nezadané vlastnosti se dědí.";
        } else {
          c.en = "Back from property " + name + ".";
          c.cs = "Návrat z vlastnosti " + name + ".";
        }
        break;
      case GraphNodeType::shape:
        if (enter) {
          const std::string look_en = appearance_words(s.state.appearance, false);
          const std::string look_cs = appearance_words(s.state.appearance, true);
          c.en = "Shape " + name + pointer_en + ": drawn with " + product;
          c.cs = "Geometrie " + name + pointer_cs + ": vykreslíme s " + product;
          if (s.transforms.empty()) {
            c.en += " (no transformation above it)";
            c.cs += " (nad ní není žádná transformace)";
          } else {
            c.en += " (the product of the transformations on the stack)";
            c.cs += " (složení transformací na zásobníku)";
          }
          c.en += look_en.empty() ? ", default appearance" : ", " + look_en;
          c.cs += look_cs.empty() ? ", výchozí vzhled" : ", " + look_cs;
          if (s.lights.empty()) {
            c.en += "; no light reaches it.";
            c.cs += "; žádné světlo na ni nedopadá.";
          } else {
            c.en += "; lit by " + light_names(s.lights) + ".";
            c.cs += "; osvětluje ji " + light_names(s.lights) + ".";
          }
        } else {
          c.en = "Back from shape " + name + ".";
          c.cs = "Návrat z geometrie " + name + ".";
        }
        break;
      case GraphNodeType::light:
        if (enter) {
          c.en = "Light " + name + pointer_en + ": ";
          c.cs = "Světlo " + name + pointer_cs + ": ";
          switch (n.light.scope) {
            case LightScope::subtree:
              c.en += "it lights every shape under its parent, before it or after it.";
              c.cs += "osvětluje všechny geometrie pod svým rodičem, před ním i za ním.";
              break;
            case LightScope::following:
              c.en += "like a property, it lights the shapes that follow it.";
              c.cs += "jako vlastnost osvětluje geometrie, které za ním následují.";
              break;
            case LightScope::global:
              c.en += "it lights the whole scene.";
              c.cs += "osvětluje celou scénu.";
              break;
          }
        } else {
          c.en = "Back from light " + name + ".";
          c.cs = "Návrat ze světla " + name + ".";
        }
        break;
      case GraphNodeType::camera:
        if (enter) {
          c.en = "Camera " + name + pointer_en + ": placed by " + product + ".";
          c.cs = "Kamera " + name + pointer_cs + ": umístěná transformací " + product + ".";
          if (out_.cameras.size() > 1) {
            c.en += " The first camera met stays the active one.";
            c.cs += " Aktivní zůstává první nalezená kamera.";
          }
        } else {
          c.en = "Back from camera " + name + ".";
          c.cs = "Návrat z kamery " + name + ".";
        }
        break;
      case GraphNodeType::use: {
        const std::string target = name_of(g_, n.target);
        if (enter) {
          c.en = "Pointer " + name + pointer_en + " to " + target + ": the subtree of " + target +
                 ", " + target + " included, is evaluated here, with this place's " + product +
                 " and state.";
          c.cs = "Ukazatel " + name + pointer_cs + " na " + target + ": podstrom " + target +
                 " včetně " + target + " se vyhodnotí zde, s transformací " + product +
                 " a stavem tohoto místa.";
        } else {
          c.en = "Leave pointer " + name + ": the copy of " + target + " is done.";
          c.cs = "Odchod z ukazatele " + name + ": kopie " + target + " je hotová.";
        }
        break;
      }
    }
    return c;
  }

  const SceneGraph& g_;
  const EvaluationOptions& options_;
  Semantics semantics_;
  Evaluation& out_;
  EvaluationTrace* trace_;
  bool lights_only_;
  const std::map<std::vector<int>, int>* light_index_;
  std::map<std::vector<int>, int> found_lights_;

  std::vector<int> path_;
  std::vector<int> stack_;
  std::vector<TransformEntry> transforms_;
  std::vector<Affine2> world_ = {Affine2{}};  ///< the products, identity at the bottom
  GraphState state_;
  std::vector<SavedState> saved_;
  std::vector<int> subtree_lights_;
  std::vector<int> global_;
  long long drawn_ = 0;
  long long trace_entries_ = 0;
};

Evaluation run_evaluation(const SceneGraph& graph, EvaluationTrace* trace,
                          const EvaluationOptions& options) {
  Evaluation lights;
  Evaluator first(graph, options, lights, nullptr, true, nullptr);
  first.run();

  Evaluation out;
  out.lights = std::move(lights.lights);
  Evaluator second(graph, options, out, trace, false, &first.found_lights());
  if (trace) trace->steps.clear();
  second.run();
  return out;
}

}  // namespace

Evaluation evaluate(const SceneGraph& graph, const EvaluationOptions& options) {
  return run_evaluation(graph, nullptr, options);
}

Evaluation evaluate(const SceneGraph& graph, EvaluationTrace& trace,
                    const EvaluationOptions& options) {
  return run_evaluation(graph, &trace, options);
}

std::string product_name(const SceneGraph& graph, const std::vector<TransformEntry>& stack) {
  if (stack.empty()) return "I";
  std::string out;
  for (const TransformEntry& t : stack) {
    if (!out.empty()) out += "·";
    out += name_of(graph, t.node);
  }
  return out;
}

std::string to_string(EvaluationAction action) {
  switch (action) {
    case EvaluationAction::start:
      return "start";
    case EvaluationAction::enter:
      return "enter";
    case EvaluationAction::leave:
      return "leave";
    case EvaluationAction::done:
      return "done";
  }
  return "?";
}

}  // namespace scenetree
