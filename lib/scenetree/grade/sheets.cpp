#include <scenetree/grade/sheets.hpp>

#include <scenetree/core/error.hpp>

namespace scenetree::grade {

std::vector<render::SheetSolution> sheet_solutions(const GradingExercise& exercise) {
  std::vector<render::SheetSolution> out;
  for (const Part& part : exercise.parts) {
    render::SheetSolution solution;
    solution.trace = part.reference.trace;
    solution.tree = part.reference.tree;
    if (part.kind.ends_with("-point-query")) solution.point = exercise.exercise.point;
    out.push_back(std::move(solution));
  }
  return out;
}

namespace {

// The rules of the tree a traversal may be graded on: the student may write
// their own under `tree kdtree` (or `tree quadtree`) beside the steps.
std::optional<Caption> tree_rules(const io::Exercise& exercise) {
  const std::optional<StructureKind> kind = io::structure_kind_of(exercise.kind);
  if (!exercise.kind.ends_with("-traversal") ||
      (kind != StructureKind::kdtree && kind != StructureKind::quadtree))
    return std::nullopt;
  const std::string depth = std::to_string(exercise.params.max_depth);
  const std::string objects = std::to_string(exercise.params.max_objects);
  if (kind == StructureKind::kdtree)
    return Caption{
        "The kD-tree follows the lecture's rules: the cuts alternate x, y, x, ... from the root, "
        "each inside its cell; a node is a leaf at depth " +
            depth + " or with at most " + objects +
            (exercise.params.max_objects == 1 ? " body" : " bodies") +
            "; a leaf lists every body that reaches into its cell. Inner nodes are numbered 1, "
            "2, ... in preorder, a leaf is named by its bodies (\xE2\x88\x85 when empty). You "
            "may build your own kD-tree by these rules and write it under \"tree kdtree\" with "
            "your steps: they are then graded against its traversal; without it, against the "
            "exercise's tree.",
        "kD-strom se staví podle pravidel přednášky: řezy se od kořene střídají x, y, x, ..., "
        "každý uvnitř své buňky; uzel je listem v hloubce " +
            depth + " nebo s nejvýše " + objects +
            (exercise.params.max_objects == 1 ? " tělesem" : " tělesy") +
            "; list uvádí každé těleso, které zasahuje do jeho buňky. Vnitřní "
            "uzly se číslují 1, 2, ... v pořadí preorder, list se jmenuje podle svých těles "
            "(\xE2\x88\x85, je-li prázdný). Můžete postavit vlastní kD-strom podle těchto "
            "pravidel a zapsat ho pod \"tree kdtree\" ke svým krokům: ty se pak hodnotí podle "
            "jeho procházení, jinak podle stromu úlohy."};
  return Caption{
      "The quadtree follows the lecture's rules: an inner node splits its cell into four equal "
      "quadrants (lower left, lower right, upper left, upper right); a node is a leaf at depth " +
          depth + " or with at most " + objects +
          (exercise.params.max_objects == 1 ? " body" : " bodies") +
          "; a leaf lists every body that reaches into its cell. Inner nodes are numbered 1, 2, "
          "... in preorder, a leaf is named by its bodies. You may write your own quadtree under "
          "\"tree quadtree\" with your steps: they are then graded against its traversal; "
          "without it, against the exercise's tree.",
      "Kvadrantový (kvadratický) strom se staví podle pravidel přednášky: vnitřní uzel dělí "
      "buňku na čtyři stejné kvadranty (vlevo dole, vpravo dole, vlevo nahoře, vpravo nahoře); "
      "uzel je listem v hloubce " +
          depth + " nebo s nejvýše " + objects +
          (exercise.params.max_objects == 1 ? " tělesem" : " tělesy") +
          "; list uvádí každé těleso, které zasahuje do jeho buňky. Vnitřní uzly se "
          "číslují 1, 2, ... v pořadí preorder, list se jmenuje podle svých těles. Vlastní strom "
          "můžete zapsat pod \"tree quadtree\" ke svým krokům: ty se pak hodnotí podle jeho "
          "procházení, jinak podle stromu úlohy."};
}

}  // namespace

render::Sheet task_sheet(const io::Exercise& exercise,
                         std::vector<render::SheetSolution> solutions) {
  render::Sheet sheet;
  sheet.id = exercise.id;
  sheet.title = exercise.title;
  sheet.task = exercise.task;
  if (const std::optional<Caption> rules = tree_rules(exercise)) {
    sheet.task.en += "\n\n" + rules->en;
    sheet.task.cs += "\n\n" + rules->cs;
  }
  sheet.scene = exercise.scene;
  sheet.scene.rays.clear();
  const bool traversal = exercise.kind.ends_with("-traversal");
  if (traversal && !exercise.scene.rays.empty())
    sheet.ray = exercise.scene.rays.at(static_cast<std::size_t>(exercise.ray));
  sheet.point = exercise.point;
  if (traversal && io::structure_kind_of(exercise.kind) == StructureKind::bsp &&
      !solutions.empty() && solutions[0].trace)
    sheet.tree = solutions[0].trace->tree;
  sheet.solutions = std::move(solutions);
  return sheet;
}

render::SceneGraphSheet scenegraph_sheet(const io::Exercise& exercise) {
  if (!exercise.graph)
    throw InputError(exercise.file, "/graph", "a scene-graph exercise needs its \"graph\"");
  render::SceneGraphSheet sheet;
  sheet.id = exercise.id;
  sheet.title = exercise.title;
  sheet.task = exercise.task;
  sheet.task_kind = render::scenegraph_task_of(exercise.kind);
  sheet.graph = *exercise.graph;
  return sheet;
}

}  // namespace scenetree::grade
