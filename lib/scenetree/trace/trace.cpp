#include <scenetree/trace/trace.hpp>

#include <algorithm>
#include <sstream>

#include <scenetree/trace/captions.hpp>

namespace scenetree {
namespace {

using captions::node_name;
using captions::node_name_instrumental;
using captions::number;

/// "cell (2, 3)"; Czech in the nominative or, after "do", the genitive.
std::string cell_name(GridCell c, bool czech, bool genitive = false) {
  std::string out = czech ? (genitive ? "buňky (" : "buňka (") : "cell (";
  out += std::to_string(c.ix);
  out += ", ";
  out += std::to_string(c.iy);
  out += ')';
  return out;
}

/// How the walk came to a cell, with the state of the walk (Amanatides-Woo).
Caption grid_intro(const GridStepEvent& e) {
  const std::string t_en = number(e.interval.t_enter, false);
  const std::string t_cs = number(e.interval.t_enter, true);
  Caption c;
  switch (e.entry) {
    case GridEntry::start:
      if (e.interval.t_enter == 0) {
        c.en = "The ray starts in " + cell_name(e.cell, false) + ".";
        c.cs = "Paprsek začíná v buňce (" + std::to_string(e.cell.ix) + ", " +
               std::to_string(e.cell.iy) + ").";
      } else {
        c.en = "The ray enters the grid at t = " + t_en + ", in " + cell_name(e.cell, false) + ".";
        c.cs = "Paprsek vstupuje do mřížky v t = " + t_cs + ", do " +
               cell_name(e.cell, true, true) + ".";
      }
      break;
    case GridEntry::start_touch:
      c.en = "The ray's first point lies on the edge of " + cell_name(e.cell, false) +
             ", which it touches only there (t = " + t_en +
             "): a body touching that point from this cell is hit there.";
      c.cs = "První bod paprsku leží na hraně " + cell_name(e.cell, true, true) +
             ", které se dotkne jen v něm (t = " + t_cs +
             "): těleso, které se ho z této buňky dotýká, je protnuto tam.";
      break;
    case GridEntry::crossed_x:
      c.en = "The ray crosses a vertical grid line at t = " + t_en +
             " (t_max_x came before t_max_y) into " + cell_name(e.cell, false) + ".";
      c.cs = "Paprsek protne svislou čáru mřížky v t = " + t_cs +
             " (t_max_x je menší než t_max_y) a vstoupí do " + cell_name(e.cell, true, true) + ".";
      break;
    case GridEntry::crossed_y:
      c.en = "The ray crosses a horizontal grid line at t = " + t_en +
             " (t_max_y came before t_max_x) into " + cell_name(e.cell, false) + ".";
      c.cs = "Paprsek protne vodorovnou čáru mřížky v t = " + t_cs +
             " (t_max_y je menší než t_max_x) a vstoupí do " + cell_name(e.cell, true, true) + ".";
      break;
    case GridEntry::crossed_corner:
      c.en = "The ray passes through a grid corner at t = " + t_en +
             " (t_max_x equals t_max_y) diagonally into " + cell_name(e.cell, false) + ".";
      c.cs = "Paprsek projde rohem mřížky v t = " + t_cs + " (t_max_x je rovno t_max_y) šikmo do " +
             cell_name(e.cell, true, true) + ".";
      break;
    case GridEntry::corner_touch:
      c.en = "At the grid corner (t = " + t_en + ") the ray touches " + cell_name(e.cell, false) +
             " in that one point: a body touching the corner from this cell is hit there.";
      c.cs = "V rohu mřížky (t = " + t_cs + ") se paprsek dotkne " + cell_name(e.cell, true, true) +
             " jen v tomto bodě: těleso, které se rohu z této buňky dotýká, je protnuto tam.";
      break;
  }
  if (e.along_line) {
    c.en +=
        " The ray runs along a grid line on this cell's edge: the cell across it holds the "
        "same part of the ray and is visited too.";
    c.cs +=
        " Paprsek běží po čáře mřížky na hraně této buňky: buňka za ní obsahuje tutéž část "
        "paprsku a navštívíme ji také.";
  }
  return c;
}

// The bounding volume of a hierarchy's node, in English ("obálka" in Czech
// fits them all).
std::string volume_word(StructureKind structure, bool plural = false) {
  const StructureFacts& facts = structure_facts(structure);
  return plural ? facts.volume_words : facts.volume_word;
}

bool is_hierarchy(StructureKind structure) {
  return structure_facts(structure).bounding_volumes;
}

}  // namespace

TraceRecorder::TraceRecorder(const Scene& scene, const TreeModel& tree, const Ray& ray,
                             TraversalOptions options)
    : scene_(scene), tree_(tree), ray_(ray), options_(options) {}

std::vector<int> TraceRecorder::stack_nodes(std::span<const StackEntry> stack) const {
  std::vector<int> nodes;
  nodes.reserve(stack.size());
  for (const StackEntry& e : stack) nodes.push_back(e.node);
  return nodes;
}

const std::string& TraceRecorder::label(int node) const {
  return tree_.nodes.at(node).label;
}

std::string TraceRecorder::object_id(int object) const {
  if (object < 0 || object >= static_cast<int>(scene_.objects.size())) return "?";
  return scene_.objects[object].id;
}

void TraceRecorder::start(std::span<const StackEntry> stack) {
  TraceStep step;
  step.index = static_cast<int>(steps_.size());
  step.action = StepAction::start;
  step.stack = stack_nodes(stack);
  const bool bvh = is_hierarchy(tree_.structure);
  const std::string box = volume_word(tree_.structure);
  const bool grid = structure_facts(tree_.structure).cell_walk;
  if (!stack.empty() && (bvh || grid)) {
    step.interval = stack.front().interval;
    const std::string t0_en = number(step.interval->t_enter, false);
    const std::string t1_en = number(step.interval->t_exit, false);
    const std::string t0_cs = number(step.interval->t_enter, true);
    const std::string t1_cs = number(step.interval->t_exit, true);
    if (bvh) {
      const std::string root_en = node_name(label(0), tree_.nodes[0].is_leaf(), false);
      const std::string root_cs = node_name(label(0), tree_.nodes[0].is_leaf(), true);
      step.caption.en = std::string("Start with the root's ") + box +
                        ", which holds every body: the ray meets it "
                        "between t = " +
                        t0_en + " and t = " + t1_en + ", so " + root_en + " goes on the stack.";
      step.caption.cs =
          "Začneme obálkou kořene, která obsahuje všechna tělesa: paprsek ji "
          "protíná mezi t = " +
          t0_cs + " a t = " + t1_cs + ", na zásobník vložíme " + root_cs + ".";
    } else {
      step.caption.en = "Start with the whole grid: the ray meets it between t = " + t0_en +
                        " and t = " + t1_en +
                        "; it is walked cell by cell in the order the ray passes through them.";
      step.caption.cs = "Začneme celou mřížkou: paprsek ji protíná mezi t = " + t0_cs +
                        " a t = " + t1_cs +
                        "; procházíme ji buňku po buňce v pořadí, v jakém jimi paprsek "
                        "prochází.";
    }
  } else if (!stack.empty()) {
    step.interval = stack.front().interval;
    const std::string root = label(0);
    const bool leaf = tree_.nodes[0].is_leaf();
    step.caption.en = "Start with the whole space: the ray meets the root cell between P_N (t = " +
                      number(step.interval->t_enter, false) +
                      ") and P_F (t = " + number(step.interval->t_exit, false) + "), so " +
                      node_name(root, leaf, false) + " goes on the stack.";
    step.caption.cs = "Začneme celým prostorem: paprsek protíná buňku kořene mezi P_N (t = " +
                      number(step.interval->t_enter, true) +
                      ") a P_F (t = " + number(step.interval->t_exit, true) +
                      "), na zásobník vložíme " + node_name(root, leaf, true) + ".";
  } else if (bvh) {
    step.caption.en = std::string("The ray misses the root's ") + box +
                      ": it can hit no body, the traversal ends.";
    step.caption.cs = "Paprsek míjí obálku kořene: nemůže protnout žádné těleso, procházení končí.";
  } else {
    step.caption.en =
        "The ray misses the scene's space: the stack stays empty and the traversal ends.";
    step.caption.cs = "Paprsek míjí prostor scény: zásobník zůstává prázdný a procházení končí.";
  }
  steps_.push_back(std::move(step));
}

void TraceRecorder::kd_inner(const KdInnerEvent& event, std::span<const StackEntry> stack) {
  TraceStep step;
  step.index = static_cast<int>(steps_.size());
  step.action = StepAction::inner;
  step.node = event.node;
  step.label = label(event.node);
  step.interval = event.interval;
  step.t_split = event.t_split;
  step.kd_case = event.kd_case;
  step.kd_reason = event.reason;
  step.near_child = event.near_child;
  step.far_child = event.far_child;
  step.pushed = event.pushed;
  step.stack = stack_nodes(stack);
  step.best = steps_.empty() ? RayHit{} : steps_.back().best;

  const std::string& L = step.label;
  const std::string P = captions::split_point(L);
  const bool near_leaf = tree_.nodes[event.near_child].is_leaf();
  const bool far_leaf = tree_.nodes[event.far_child].is_leaf();
  const std::string near_en = node_name(label(event.near_child), near_leaf, false);
  const std::string near_cs = node_name(label(event.near_child), near_leaf, true);
  const std::string far_en = node_name(label(event.far_child), far_leaf, false);
  const std::string far_cs = node_name(label(event.far_child), far_leaf, true);

  // Where this cell's P_N and P_F came from: the split points of ancestors
  // (the lecture: "P_1 has become P_N, P_F stays").
  std::string en = "Pop " + node_name(L, false, false) + ".";
  std::string cs = "Ze zásobníku vezmeme " + node_name(L, false, true) + ".";
  const auto enter_from = enter_from_.find(event.node);
  const auto exit_from = exit_from_.find(event.node);
  const bool fresh = fresh_.count(event.node) > 0;
  if (!fresh) {
    // Pushed alone by 6.1 or 6.2: P_N and P_F are its parent's.
  } else if (enter_from != enter_from_.end() && exit_from == exit_from_.end()) {
    en += " " + captions::split_point(enter_from->second) + " has become P_N, P_F stays.";
    cs += " Z " + captions::split_point(enter_from->second) + " se stal bod P_N, P_F zůstává.";
  } else if (exit_from != exit_from_.end() && enter_from == enter_from_.end()) {
    en += " " + captions::split_point(exit_from->second) + " has become P_F, P_N stays.";
    cs += " Z " + captions::split_point(exit_from->second) + " se stal bod P_F, P_N zůstává.";
  } else if (enter_from != enter_from_.end() && exit_from != exit_from_.end()) {
    en += " P_N is " + captions::split_point(enter_from->second) + ", P_F is " +
          captions::split_point(exit_from->second) + ".";
    cs += " P_N je " + captions::split_point(enter_from->second) + ", P_F je " +
          captions::split_point(exit_from->second) + ".";
  }
  const std::string origin_en =
      " The near child is the side of the cut that holds the ray's origin.";
  const std::string origin_cs = " Bližší je potomek na té straně řezu, kde leží počátek paprsku.";
  switch (event.reason) {
    case KdCaseReason::between:
      en += " " + P + " lies between P_N and P_F, so by 6.3 we push first the far child (" +
            far_en + "), then the near child (" + near_en + ")." + origin_en;
      cs += " " + P + " leží mezi P_N a P_F, podle 6(3) vložíme nejprve vzdálenější uzel (" +
            far_cs + ") a pak bližší uzel (" + near_cs + ")." + origin_cs;
      break;
    case KdCaseReason::beyond_far:
      en += " " + P +
            " lies beyond P_F: the ray leaves the cell before it reaches the cut, so by 6.1 "
            "we push only the near child (" +
            near_en + ").";
      cs += " " + P +
            " leží za P_F: paprsek opustí buňku dřív, než dojde k řezu, podle 6(1) vložíme "
            "jen bližší uzel (" +
            near_cs + ").";
      break;
    case KdCaseReason::before_near:
      en += " " + P +
            " lies before P_N: the ray crossed the cut before it entered this cell, so by 6.2 "
            "we push only the far child (" +
            far_en + "). The near child (" + near_en +
            ") holds the ray's origin, but the ray does not pass through it here.";
      cs += " " + P +
            " leží před P_N: paprsek protnul řez dřív, než vstoupil do buňky, proto podle 6(2) "
            "vložíme jen vzdálenější uzel (" +
            far_cs + "). Bližší uzel (" + near_cs +
            ") obsahuje počátek paprsku, paprsek jím ale v této buňce neprochází.";
      break;
    case KdCaseReason::behind_origin:
      en +=
          " The cut meets the ray's line behind its origin (t ≤ 0): the ray moves away from the "
          "cut "
          "and stays on the near side, so only the near child (" +
          near_en +
          ") is pushed. (Read literally, 6.2 would push the far child, which the ray never "
          "enters.)";
      cs +=
          " Řez protíná přímku paprsku za jeho počátkem (t ≤ 0): paprsek se od řezu vzdaluje a "
          "zůstává "
          "na bližší straně, vložíme jen bližší uzel (" +
          near_cs +
          "). (Doslovné čtení 6(2) by vložilo vzdálenější uzel, do kterého paprsek nevstoupí.)";
      break;
    case KdCaseReason::parallel:
      en += " The ray is parallel to the cut and never crosses it (there is no point " + P +
            "), so only the near child (" + near_en + ") is pushed.";
      cs += " Paprsek je s řezem rovnoběžný a neprotne ho (bod " + P +
            " neexistuje), vložíme jen bližší uzel (" + near_cs + ").";
      break;
    case KdCaseReason::along_cut:
      en +=
          " The ray runs along the cut itself, so it lies in both children: we push the far child "
          "(" +
          far_en + "), then the near child (" + near_en + ").";
      cs += " Paprsek běží přímo po řezu, leží tedy v obou potomcích: vložíme vzdálenější uzel (" +
            far_cs + ") a pak bližší uzel (" + near_cs + ").";
      break;
    case KdCaseReason::origin_on_cut:
      en += " The ray starts on the cut (" + P + " is its origin): it moves into the near child (" +
            near_en + ") and touches the far child (" + far_en +
            ") only at its origin, where a body may still be hit at t = 0; so both are pushed, the "
            "far "
            "child first.";
      cs +=
          " Paprsek začíná na řezu (" + P + " je jeho počátek): pokračuje do bližšího uzlu (" +
          near_cs + ") a vzdáleného uzlu (" + far_cs +
          ") se dotkne jen v počátku, kde může protnout těleso v t = 0; vložíme proto oba, nejprve "
          "vzdálenější.";
      break;
  }
  step.caption = {en, cs};

  // Remember where the children's P_N and P_F come from.
  auto inherit = [&](int child) {
    if (enter_from != enter_from_.end()) enter_from_[child] = enter_from->second;
    if (exit_from != exit_from_.end()) exit_from_[child] = exit_from->second;
  };
  if (event.kd_case == KdCase::both && event.reason == KdCaseReason::between) {
    if (exit_from != exit_from_.end()) exit_from_[event.far_child] = exit_from->second;
    enter_from_[event.far_child] = L;
    if (enter_from != enter_from_.end()) enter_from_[event.near_child] = enter_from->second;
    exit_from_[event.near_child] = L;
    fresh_.insert(event.far_child);
    fresh_.insert(event.near_child);
  } else {
    for (int child : event.pushed) inherit(child);
  }
  steps_.push_back(std::move(step));
}

void TraceRecorder::quad_inner(const QuadInnerEvent& event, std::span<const StackEntry> stack) {
  static constexpr const char* kQuadrantEn[] = {"SW", "SE", "NW", "NE"};
  static constexpr const char* kQuadrantCs[] = {"JZ", "JV", "SZ", "SV"};
  TraceStep step;
  step.index = static_cast<int>(steps_.size());
  step.action = StepAction::inner;
  step.node = event.node;
  step.label = label(event.node);
  step.interval = event.interval;
  step.crossed = event.crossed;
  step.pushed = event.pushed;
  step.stack = stack_nodes(stack);
  step.best = steps_.empty() ? RayHit{} : steps_.back().best;

  std::string en = "Pop " + node_name(step.label, false, false) +
                   ". Its cell is cut at the centre into "
                   "four quadrants; the ray";
  std::string cs = "Ze zásobníku vezmeme " + node_name(step.label, false, true) +
                   ". Jeho buňka je rozdělena uprostřed na čtyři kvadranty; paprsek";
  if (event.crossed.empty()) {
    en += " meets none of them inside this cell, so nothing is pushed.";
    cs += " uvnitř této buňky žádným z nich neprochází, nic nevkládáme.";
  } else {
    en += " passes through ";
    cs += " prochází ";
    for (std::size_t k = 0; k < event.crossed.size(); ++k) {
      const ChildCrossing& c = event.crossed[k];
      const bool leaf = tree_.nodes[c.child].is_leaf();
      if (k > 0) {
        en += k + 1 == event.crossed.size() ? " and " : ", ";
        cs += k + 1 == event.crossed.size() ? " a " : ", ";
      }
      en += std::string(kQuadrantEn[c.position & 3]) + " (" +
            node_name(label(c.child), leaf, false) + ", t " + number(c.interval.t_enter, false) +
            "–" + number(c.interval.t_exit, false) + ")";
      cs += std::string(kQuadrantCs[c.position & 3]) + " (" +
            node_name(label(c.child), leaf, true) + ", t " + number(c.interval.t_enter, true) +
            "–" + number(c.interval.t_exit, true) + ")";
    }
    if (event.crossed.size() == 1) {
      en += ": we push it.";
      cs += ": ten vložíme na zásobník.";
    } else {
      en +=
          ", in this order. We push them in reverse, so that the quadrant the ray enters first is "
          "on top of the stack.";
      cs +=
          " v tomto pořadí. Vložíme je v opačném pořadí, aby kvadrant, do kterého paprsek vstoupí "
          "nejdříve, byl na vrcholu zásobníku.";
    }
  }
  step.caption = {en, cs};
  steps_.push_back(std::move(step));
}

TraceStep TraceRecorder::leaf_step(const LeafEvent& event,
                                   std::span<const StackEntry> stack) const {
  TraceStep step;
  step.index = static_cast<int>(steps_.size());
  step.action = StepAction::leaf;
  step.node = event.node;
  step.label = label(event.node);
  step.interval = event.interval;
  step.tested = event.tested;
  step.has_accepted = true;
  step.accepted = event.accepted;
  step.best = event.best;
  step.best_outside_cell = event.best_outside_cell;
  step.stack_blocks = event.stack_blocks;
  step.stack = stack_nodes(stack);
  return step;
}

void TraceRecorder::append_tests(const std::vector<ObjectTest>& tested, std::string& en,
                                 std::string& cs) const {
  bool first = true;
  for (const ObjectTest& test : tested) {
    const std::string id = object_id(test.object);
    en += first ? " " : "; ";
    cs += first ? " " : "; ";
    first = false;
    if (test.hit) {
      en += id + " is hit at t = " + number(test.t, false);
      cs += "těleso " + id + " je protnuto v t = " + number(test.t, true);
    } else {
      en += id + " is missed";
      cs += "těleso " + id + " protnuto není";
    }
    if (test.cached) {
      en += " (tested before: the mailbox remembers it)";
      cs += " (testováno dříve: pamatujeme si výsledek)";
    }
  }
  en += ".";
  cs += ".";
}

void TraceRecorder::leaf(const LeafEvent& event, std::span<const StackEntry> stack) {
  TraceStep step = leaf_step(event, stack);

  const bool exact = options_.mode == TraversalMode::exact;
  std::string en = "Pop " + node_name(step.label, true, false) + ".";
  std::string cs = "Ze zásobníku vezmeme " + node_name(step.label, true, true) + ".";
  // A grid has no stack: the walk steps from cell to cell.
  const bool grid = pending_grid_ && pending_grid_->node == event.node;
  if (grid) {
    step.grid = pending_grid_;
    const Caption intro = grid_intro(*pending_grid_);
    en = intro.en;
    cs = intro.cs;
  }
  pending_grid_.reset();
  if (event.tested.empty()) {
    en += " It holds no bodies: there is nothing to test.";
    cs += " Neobsahuje žádná tělesa: není co testovat.";
  } else {
    en += " By 2.1 we test its bodies:";
    cs += grid ? " Podle 2(1) testujeme její tělesa:" : " Podle 2(1) testujeme jeho tělesa:";
    append_tests(event.tested, en, cs);
  }

  std::string next_en = stack.empty()
                            ? " The stack is empty."
                            : " Next comes the top of the stack, " +
                                  node_name(label(stack.back().node),
                                            tree_.nodes[stack.back().node].is_leaf(), false) +
                                  ".";
  std::string next_cs = stack.empty()
                            ? " Zásobník je prázdný."
                            : " Pokračujeme vrcholem zásobníku, " +
                                  node_name_instrumental(label(stack.back().node),
                                                         tree_.nodes[stack.back().node].is_leaf()) +
                                  ".";
  if (grid) {
    const GridCell next = step.grid->next;
    next_en = next.valid() ? " The walk goes on to " + cell_name(next, false) + "."
                           : " The ray leaves the grid here.";
    next_cs = next.valid() ? " Procházení pokračuje do " + cell_name(next, true, true) + "."
                           : " Zde paprsek opouští mřížku.";
  }
  const RayHit& best = event.best;
  const std::string t_en = best.hit() ? number(best.t, false) : "";
  const std::string t_cs = best.hit() ? number(best.t, true) : "";
  const std::string exit_en = number(event.interval.t_exit, false);
  const std::string exit_cs = number(event.interval.t_exit, true);
  if (!best.hit()) {
    if (!event.tested.empty()) {
      en += " No body is hit, so by 2.2 we go on.";
      cs += " Žádné těleso není protnuto, podle 2(2) pokračujeme.";
    }
    en += next_en;
    cs += next_cs;
  } else if (exact) {
    const std::string id = object_id(best.object);
    if (event.accepted >= 0) {
      en += " The nearest hit, " + id + " at t = " + t_en +
            ", lies inside this cell (before P_F at t = " + exit_en + ")" +
            ": no cell still to visit can hold a nearer one, so the traversal ends.";
      cs += " Nejbližší průsečík, " + id + " v t = " + t_cs +
            ", leží uvnitř této buňky (před P_F v t = " + exit_cs +
            "): žádná dosud nenavštívená buňka nemůže obsahovat bližší, procházení končí.";
    } else if (event.best_outside_cell) {
      en += " The nearest hit so far, " + id + " at t = " + t_en +
            ", lies outside this cell (beyond P_F at t = " + exit_en +
            "): a nearer body may lie in a cell not yet visited, so the traversal goes on." +
            next_en;
      cs += " Zatím nejbližší průsečík, " + id + " v t = " + t_cs +
            ", leží mimo tuto buňku (za P_F v t = " + exit_cs +
            "): bližší těleso může ležet v buňce, kterou jsme ještě nenavštívili, proto "
            "pokračujeme." +
            next_cs;
    } else if (grid) {
      en += " The nearest hit so far, " + id + " at t = " + t_en +
            ", lies in this cell, but the ray runs along a grid line and the cell across it "
            "holds the same part of the ray, so it is visited too." +
            next_en;
      cs += " Zatím nejbližší průsečík, " + id + " v t = " + t_cs +
            ", leží v této buňce, paprsek ale běží po čáře mřížky a buňka za ní obsahuje tutéž "
            "část paprsku, proto ji navštívíme také." +
            next_cs;
    } else {
      en += " The nearest hit so far, " + id + " at t = " + t_en +
            ", lies in this cell, but a node on the stack begins before it (the ray runs along a "
            "cut), "
            "so the traversal goes on." +
            next_en;
      cs += " Zatím nejbližší průsečík, " + id + " v t = " + t_cs +
            ", leží v této buňce, ale uzel na zásobníku začíná před ním (paprsek běží po řezu), "
            "proto pokračujeme." +
            next_cs;
    }
  } else {
    const std::string id = object_id(best.object);
    en += (grid ? " The nearest hit in this cell is " : " The nearest hit in this leaf is ") + id +
          " at t = " + t_en + "; by 2.2 a hit ends the traversal.";
    cs +=
        (grid ? " Nejbližší průsečík v této buňce je " : " Nejbližší průsečík v tomto listu je ") +
        id + " v t = " + t_cs + "; podle 2(2) nalezený průsečík procházení ukončí.";
    if (event.best_outside_cell) {
      en += " But the hit lies outside this cell (beyond P_F at t = " + exit_en + ")";
      cs += " Průsečík ale leží mimo tuto buňku (za P_F v t = " + exit_cs + ")";
      if (exact_result_ && (exact_result_->object != best.object || exact_result_->t != best.t)) {
        if (exact_result_->hit()) {
          en += ": a nearer body, " + object_id(exact_result_->object) +
                " at t = " + number(exact_result_->t, false) +
                ", lies in a cell not yet visited, so the lecture's answer is wrong here.";
          cs += ": bližší těleso, " + object_id(exact_result_->object) +
                " v t = " + number(exact_result_->t, true) +
                ", leží v buňce, kterou jsme ještě nenavštívili, takže odpověď podle přednášky je "
                "zde chybná.";
        } else {
          en += ", so the lecture's answer is wrong here.";
          cs += ", takže odpověď podle přednášky je zde chybná.";
        }
      } else {
        en +=
            ": a nearer body could lie in a cell not yet visited; here none does, so the answer "
            "happens to be right.";
        cs +=
            ": bližší těleso by mohlo ležet v dosud nenavštívené buňce; zde žádné není, takže "
            "odpověď je náhodou správná.";
      }
    }
  }
  step.caption = {en, cs};
  steps_.push_back(std::move(step));
}

void TraceRecorder::grid_step(const GridStepEvent& event, std::span<const StackEntry>) {
  pending_grid_ = event;
}

void TraceRecorder::bvh_node(const BvhNodeEvent& event, std::span<const StackEntry> stack) {
  TraceStep step;
  step.index = static_cast<int>(steps_.size());
  step.node = event.node;
  step.label = label(event.node);
  step.interval = event.interval;
  step.stack = stack_nodes(stack);
  step.best = event.best;
  const bool leaf = tree_.nodes.at(event.node).is_leaf();
  const std::string box = volume_word(tree_.structure);
  const std::string boxes = volume_word(tree_.structure, true);
  const std::string name_en = node_name(step.label, leaf, false);
  const std::string name_cs = node_name(step.label, leaf, true);
  std::string en = "Pop " + name_en + ".";
  std::string cs = "Ze zásobníku vezmeme " + name_cs + ".";
  if (event.pruned) {
    step.action = StepAction::prune;
    const std::string id = object_id(event.best.object);
    en += std::string(" Its ") + box + " begins at t = " + number(event.interval.t_enter, false) +
          ", beyond the nearest hit so far (" + id + " at t = " + number(event.best.t, false) +
          "): nothing inside it can be nearer, so it is dropped without a look (pruned).";
    cs += " Jeho obálka začíná v t = " + number(event.interval.t_enter, true) +
          ", až za zatím nejbližším průsečíkem (" + id + " v t = " + number(event.best.t, true) +
          "): nic uvnitř nemůže být blíž, proto ho zahodíme, aniž bychom do něj nahlédli.";
  } else if (!event.tested.empty()) {
    // A body root whose volume holds the ray's origin: the body itself.
    step.action = StepAction::inner;
    step.tested = event.tested;
    const std::string id = object_id(event.tested.front().object);
    en += std::string(" The ray starts inside its ") + box + ", so the " + box +
          " cannot rule the body out, and the ray may start inside the body, where it crosses "
          "no edge: we test the body " +
          id + " itself instead of the parts below.";
    cs +=
        " Paprsek začíná uvnitř jeho obálky, ta tedy těleso nevyloučí, a paprsek může začínat "
        "i uvnitř tělesa, kde neprotne žádnou hranu: místo částí pod ním testujeme přímo "
        "těleso " +
        id + ".";
    append_tests(event.tested, en, cs);
  } else {
    step.action = StepAction::inner;
    step.box_tests = event.children;
    step.pushed = event.pushed;
    en += std::string(" We test the ") + boxes + " of its children:";
    cs += " Testujeme obálky jeho potomků:";
    bool first = true;
    for (const BvhBoxTest& test : event.children) {
      const bool child_leaf = tree_.nodes.at(test.node).is_leaf();
      en += first ? " " : "; ";
      cs += first ? " " : "; ";
      first = false;
      en += std::string("the ") + box + " of " + node_name(label(test.node), child_leaf, false);
      cs += (child_leaf ? "obálka listu " : "obálka uzlu ") + label(test.node);
      if (test.hit) {
        en += " is hit (t " + number(test.interval.t_enter, false) + "–" +
              number(test.interval.t_exit, false) + ")";
        cs += " je protnuta (t " + number(test.interval.t_enter, true) + "–" +
              number(test.interval.t_exit, true) + ")";
      } else {
        en += " is missed, so nothing below it can be hit";
        cs += " protnuta není, nic pod ní tedy nemůže být zasaženo";
      }
    }
    en += ".";
    cs += ".";
    if (event.pushed.size() == 1) {
      en += " We push the one that is hit.";
      cs += " Protnutou obálku vložíme na zásobník.";
    } else if (event.pushed.size() > 1) {
      en += std::string(" We push those that are hit, the farther first, so that the ") + box +
            " the ray enters first is on top of the stack.";
      cs +=
          " Protnuté vložíme na zásobník, vzdálenější dříve, aby obálka, do které paprsek "
          "vstoupí nejdříve, byla na vrcholu zásobníku.";
    } else {
      en += std::string(" No child's ") + box + " is hit: nothing is pushed.";
      cs += " Žádná obálka potomka protnuta není: nic nevkládáme.";
    }
  }
  step.caption = {en, cs};
  steps_.push_back(std::move(step));
}

void TraceRecorder::bvh_leaf(const BvhLeafEvent& event, std::span<const StackEntry> stack) {
  TraceStep step = leaf_step(event, stack);
  const std::string box = volume_word(tree_.structure);
  const std::string boxes = volume_word(tree_.structure, true);
  std::string volumes_cap = boxes;
  volumes_cap[0] = static_cast<char>(volumes_cap[0] - 'a' + 'A');

  std::string en = "Pop " + node_name(step.label, true, false) + ".";
  std::string cs = "Ze zásobníku vezmeme " + node_name(step.label, true, true) + ".";
  if (event.tested.empty()) {
    en += " It holds no bodies.";
    cs += " Neobsahuje žádná tělesa.";
  } else {
    en += " We test its bodies:";
    cs += " Testujeme jeho tělesa:";
    append_tests(event.tested, en, cs);
  }
  const RayHit& best = event.best;
  const bool exact = options_.mode == TraversalMode::exact;
  const std::string top_en =
      stack.empty()
          ? std::string()
          : node_name(label(stack.back().node), tree_.nodes[stack.back().node].is_leaf(), false);
  const std::string top_cs =
      stack.empty()
          ? std::string()
          : node_name(label(stack.back().node), tree_.nodes[stack.back().node].is_leaf(), true);
  if (!best.hit()) {
    en += stack.empty() ? " Nothing is hit and the stack is empty."
                        : " Nothing is hit yet; next comes the top of the stack, " + top_en + ".";
    cs += stack.empty() ? " Nic není protnuto a zásobník je prázdný."
                        : " Zatím nic není protnuto; pokračujeme vrcholem zásobníku, " +
                              node_name_instrumental(label(stack.back().node),
                                                     tree_.nodes[stack.back().node].is_leaf()) +
                              ".";
  } else if (exact) {
    const std::string id = object_id(best.object);
    if (event.accepted >= 0) {
      en += " The stack is empty: the nearest hit, " + id + " at t = " + number(best.t, false) +
            ", is the answer.";
      cs += " Zásobník je prázdný: nejbližší průsečík, " + id + " v t = " + number(best.t, true) +
            ", je výsledkem.";
    } else if (event.stack_blocks) {
      en += " The nearest hit so far is " + id + " at t = " + number(best.t, false) + ". " +
            volumes_cap + " overlap: a " + box +
            " still on the stack begins before it and may hold a nearer "
            "body, so the traversal goes on (" +
            boxes + " beginning beyond t = " + number(best.t, false) +
            " will be pruned). Next: " + top_en + ".";
      cs += " Zatím nejbližší průsečík je " + id + " v t = " + number(best.t, true) +
            ". Obálky se překrývají: obálka na zásobníku začíná před ním a může obsahovat bližší "
            "těleso, proto pokračujeme (obálky začínající za t = " +
            number(best.t, true) + " zahodíme). Dále: " + top_cs + ".";
    } else {
      en += " The nearest hit so far is " + id + " at t = " + number(best.t, false) + "; every " +
            box + " left on the stack begins beyond it and will be pruned. Next: " + top_en + ".";
      cs += " Zatím nejbližší průsečík je " + id + " v t = " + number(best.t, true) +
            "; každá obálka na zásobníku začíná až za ním a bude zahozena. Dále: " + top_cs + ".";
    }
  } else {
    const std::string id = object_id(best.object);
    en += " The nearest hit in this leaf is " + id + " at t = " + number(best.t, false) +
          "; by the lecture's rule the first leaf with a hit ends the traversal.";
    cs += " Nejbližší průsečík v tomto listu je " + id + " v t = " + number(best.t, true) +
          "; podle pravidla z přednášky první list s průsečíkem procházení ukončí.";
    if (event.stack_blocks) {
      const bool wrong =
          exact_result_ && (exact_result_->object != best.object || exact_result_->t != best.t);
      en += std::string(" But ") + boxes + " overlap and a " + box +
            " still on the stack begins before t = " + number(best.t, false);
      cs +=
          " Obálky se ale překrývají a obálka na zásobníku začíná před t = " + number(best.t, true);
      if (wrong && exact_result_->hit()) {
        en += ": it holds a nearer body, " + object_id(exact_result_->object) +
              " at t = " + number(exact_result_->t, false) +
              ", so the lecture's answer is wrong here.";
        cs += ": obsahuje bližší těleso, " + object_id(exact_result_->object) +
              " v t = " + number(exact_result_->t, true) +
              ", takže odpověď podle přednášky je zde chybná.";
      } else {
        en += ": it could hold a nearer body; here none does, so the answer happens to be right.";
        cs +=
            ": mohla by obsahovat bližší těleso; zde žádné není, takže odpověď je náhodou "
            "správná.";
      }
    }
  }
  step.caption = {en, cs};
  steps_.push_back(std::move(step));
}

void TraceRecorder::done(const RayHit& result, const TraversalStats& stats) {
  result_ = result;
  stats_ = stats;
  TraceStep step;
  step.index = static_cast<int>(steps_.size());
  step.action = StepAction::done;
  step.best = result;
  if (!steps_.empty()) step.stack = steps_.back().stack;
  if (!result.hit()) {
    step.caption.en = "The stack is empty and no body was hit: the ray leaves the scene.";
    step.caption.cs = "Zásobník je prázdný a žádné těleso nebylo protnuto: paprsek opouští scénu.";
    if (options_.mode == TraversalMode::lecture && exact_result_ && exact_result_->hit()) {
      // Only a ray that touches a body on a cut it does not cross gets here.
      step.caption.en += " This is the lecture's answer; the true closest hit is " +
                         object_id(exact_result_->object) +
                         " at t = " + number(exact_result_->t, false) +
                         ", on a cut the lecture's rule does not enter (run with --mode exact).";
      step.caption.cs +=
          " To je odpověď podle přednášky; skutečně nejbližší průsečík je " +
          object_id(exact_result_->object) + " v t = " + number(exact_result_->t, true) +
          ", na řezu, za který pravidlo z přednášky nevstoupí (spusťte s --mode exact).";
    }
  } else {
    const std::string id = object_id(result.object);
    step.caption.en = "Result: the ray hits " + id + " at t = " + number(result.t, false) +
                      ", in the point " + captions::point(result.point, false) + ".";
    step.caption.cs = "Výsledek: paprsek protíná těleso " + id +
                      " v t = " + number(result.t, true) + ", v bodě " +
                      captions::point(result.point, true) + ".";
    if (options_.mode == TraversalMode::lecture && exact_result_ &&
        (exact_result_->object != result.object || exact_result_->t != result.t)) {
      const std::string truth_en =
          exact_result_->hit()
              ? object_id(exact_result_->object) + " at t = " + number(exact_result_->t, false)
              : "nothing";
      const std::string truth_cs =
          exact_result_->hit()
              ? object_id(exact_result_->object) + " v t = " + number(exact_result_->t, true)
              : "nic";
      step.caption.en += " This is the lecture's answer; the true closest hit is " + truth_en +
                         " (run with --mode exact).";
      step.caption.cs += " To je odpověď podle přednášky; skutečně nejbližší průsečík je " +
                         truth_cs + " (spusťte s --mode exact).";
    }
  }
  step.caption.en +=
      " Inner nodes visited: " + std::to_string(stats.inner_visited) +
      ", leaves: " + std::to_string(stats.leaves_visited) +
      ", object tests: " + std::to_string(stats.object_tests) +
      (options_.mailbox ? ", saved by the mailbox: " + std::to_string(stats.mailbox_skips) : "") +
      ".";
  step.caption.cs += " Navštíveno vnitřních uzlů: " + std::to_string(stats.inner_visited) +
                     ", listů: " + std::to_string(stats.leaves_visited) +
                     ", testů těles: " + std::to_string(stats.object_tests) +
                     (options_.mailbox ? ", ušetřeno díky zapamatování testovaných těles: " +
                                             std::to_string(stats.mailbox_skips)
                                       : "") +
                     ".";
  steps_.push_back(std::move(step));
}

std::string to_string(StepAction action) {
  switch (action) {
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

std::string to_string(KdCase kd_case) {
  switch (kd_case) {
    case KdCase::near:
      return "near";
    case KdCase::far:
      return "far";
    case KdCase::both:
      return "both";
  }
  return "near";
}

std::string to_string(TraversalMode mode) {
  return mode == TraversalMode::lecture ? "lecture" : "exact";
}

std::string format_trace_table(const Trace& trace, const std::string& lang) {
  const bool cs = lang == "cs";
  auto node_label = [&](int node) -> std::string {
    if (node < 0 || node >= static_cast<int>(trace.tree.nodes.size())) return "?";
    return trace.tree.nodes[node].label;
  };
  auto list = [&](const std::vector<int>& nodes) {
    std::string out = "[";
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (i) out += ' ';
      out += node_label(nodes[i]);
    }
    return out + "]";
  };
  auto action_word = [cs](StepAction a) -> std::string {
    if (!cs) return to_string(a);
    switch (a) {
      case StepAction::start:
        return "start";
      case StepAction::inner:
        return "uzel";
      case StepAction::leaf:
        return "list";
      case StepAction::prune:
        return "zahoď";
      case StepAction::done:
        return "konec";
    }
    return to_string(a);
  };
  auto case_word = [cs](KdCase c) -> std::string {
    if (!cs) return to_string(c);
    return c == KdCase::near ? "bližší" : c == KdCase::far ? "vzdál." : "oba";
  };
  // Pads to a width in characters (labels hold "∅", three bytes in UTF-8).
  auto pad = [](std::string text, std::size_t width) {
    std::size_t chars = 0;
    for (const unsigned char c : text) chars += (c & 0xC0) != 0x80;
    if (chars < width) text.append(width - chars, ' ');
    return text + ' ';
  };
  std::ostringstream out;
  out << (cs ? "krok  akce   uzel   t_N     t_F     t_P     případ  vloženo   zásobník    "
               "testováno\n"
             : "step  action node   t_N     t_F     t_P     case    pushed    stack       "
               "tested\n");
  for (const TraceStep& s : trace.steps) {
    out << pad(std::to_string(s.index + 1), 5) << pad(action_word(s.action), 6)
        << pad(s.node >= 0 ? s.label : "-", 6);
    auto num = [&](const std::optional<double>& v) {
      char b[32];
      if (v)
        std::snprintf(b, sizeof b, "%-7s ", number(*v, cs).c_str());
      else
        std::snprintf(b, sizeof b, "%-7s ", "-");
      return std::string(b);
    };
    out << num(s.interval ? std::optional<double>(s.interval->t_enter) : std::nullopt)
        << num(s.interval ? std::optional<double>(s.interval->t_exit) : std::nullopt)
        << num(s.t_split);
    out << pad(s.kd_case ? case_word(*s.kd_case) : "-", 7)
        << pad(s.pushed.empty() ? "-" : list(s.pushed), 9) << pad(list(s.stack), 11);
    std::string tested;
    if (s.grid) {
      tested += cs ? "buňka (" : "cell (";
      tested += std::to_string(s.grid->cell.ix) + "," + std::to_string(s.grid->cell.iy) + ")";
    }
    for (const BvhBoxTest& b : s.box_tests) {
      if (!tested.empty()) tested += " ";
      tested += cs ? "obálka " : "box ";
      tested += node_label(b.node);
      if (b.hit) {
        tested += '@';
        tested += number(b.interval.t_enter, cs);
      } else {
        tested += cs ? ":ne" : ":miss";
      }
    }
    if (s.action == StepAction::prune) tested += cs ? "zahozeno" : "pruned";
    for (const ObjectTest& t : s.tested) {
      if (!tested.empty()) tested += " ";
      tested += (t.object >= 0 && t.object < static_cast<int>(trace.scene.objects.size())
                     ? trace.scene.objects[t.object].id
                     : "?");
      if (t.hit) {
        tested += '@';
        tested += number(t.t, cs);
      } else {
        tested += cs ? ":ne" : ":miss";
      }
      if (t.cached) tested += "*";
    }
    if (s.has_accepted && s.accepted >= 0)
      tested +=
          std::string(cs ? "  => přijato " : "  => accepted ") + trace.scene.objects[s.accepted].id;
    out << (tested.empty() ? "-" : tested) << "\n";
  }
  if (trace.result.hit()) {
    out << (cs ? "výsledek: " : "result: ") << trace.scene.objects[trace.result.object].id
        << " t=" << number(trace.result.t, cs) << " " << captions::point(trace.result.point, cs)
        << "\n";
  } else {
    out << (cs ? "výsledek: nic\n" : "result: no hit\n");
  }
  return out.str();
}

}  // namespace scenetree
