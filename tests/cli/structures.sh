# The quadtree, the BVH and the grid through the command: build (stats,
# structure-specific options), trace from a built tree and from a tree file,
# lecture and exact mode, walkthroughs of the exercises BV1, BT1 and QT1,
# rendering of their trees and traces, and wrong options and tree files.
# bash structures.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

SD1=$SRC/exercises/scenes/sd1.json
BV1=$SRC/exercises/scenes/bv1.json

# build: each structure's tree file and its stats line.
CASE="quadtree build"
expect_exit 0 "$ST" build "$SD1" --structure quadtree --max-depth 3 -o "$TMP/quad.json"
expect_stderr_line '^quadtree: 25 nodes \(6 inner, 19 leaves, 6 empty\), 13 references, 4 cut objects, depth 3 -> '
expect_json_value "quadtree" "$TMP/quad.json" 'd["structure"]' quadtree
expect_json_value "quadtree leaves" "$TMP/quad.json" 'd["stats"]["leaves"]' 19
expect_json_value "quadtree children" "$TMP/quad.json" 'len(d["root"]["children"])' 4

CASE="bvh build"
expect_exit 0 "$ST" build "$BV1" --structure bvh -o "$TMP/bvh.json"
expect_stderr_line '^bvh: 13 nodes \(6 inner, 7 leaves, 0 empty\), 7 references, depth 4, box area 258.75, sibling overlap 0 -> '
expect_json_value "bvh space redundancy" "$TMP/bvh.json" '[d["stats"]["total_area"], d["stats"]["sibling_overlap"]]' '[258.75, 0]'
expect_json_value "bvh root box" "$TMP/bvh.json" 'd["root"]["box"]' '[1, 0.8, 15, 9]'
expect_json_value "bvh root has no cell" "$TMP/bvh.json" '"cell" in d["root"]' false
for method in median sah; do
  expect_exit 0 "$ST" build "$BV1" --structure bvh --method $method --max-objects 2 -o "$TMP/bvh-$method.json"
  expect_json_value "bvh $method leaves hold at most 2" "$TMP/bvh-$method.json" \
    'all(len(n.get("objects", [])) <= 2 for n in [d["root"]] + d["root"].get("children", []))' true
done

CASE="grid build"
expect_exit 0 "$ST" build "$SD1" --structure grid --cells 4,2 -o "$TMP/grid.json"
expect_json_value "grid cells" "$TMP/grid.json" 'd["cells"]' '[4, 2]'
expect_json_value "grid children" "$TMP/grid.json" 'len(d["root"]["children"])' 8
expect_json_value "grid cell (1,0)" "$TMP/grid.json" 'd["root"]["children"][1]["objects"]' '["C"]'
expect_exit 0 "$ST" build "$SD1" --structure grid --density 8 -o "$TMP/grid-dense.json"
expect_json_value "grid by density" "$TMP/grid-dense.json" 'd["stats"]["leaves"] >= 24' true

# trace: a built structure and a tree file give the same trace.
for s in quadtree bvh grid; do
  CASE="$s trace"
  tree=$TMP/${s%tree}.json
  [ "$s" = quadtree ] && tree=$TMP/quad.json
  [ "$s" = bvh ] && scene=$BV1 || scene=$SD1
  expect_exit 0 "$ST" trace "$scene" --tree "$tree" -o "$TMP/$s-trace.json"
  expect_json_value "$s trace structure" "$TMP/$s-trace.json" 'd["structure"]' "$s"
  expect_json_value "$s trace ends" "$TMP/$s-trace.json" 'd["steps"][-1]["action"]' done
  expect_exit 0 "$ST" trace "$scene" --tree "$tree" --mode lecture --text
  expect_stdout_match '^result: '
  expect_exit 0 "$ST" render "$TMP/$s-trace.json" -o "$TMP/$s.pdf"
  expect_pdf_pages "$TMP/$s.pdf" "$(json_get "$TMP/$s-trace.json" 'len(d["steps"])')"
  expect_exit 0 "$ST" render "$tree" --scene "$scene" -o "$TMP/$s-tree.png"
  expect_png "$TMP/$s-tree.png"
done
CASE="bvh trace fields"
expect_json_value "box tests" "$TMP/bvh-trace.json" 'd["steps"][1]["boxes"][1]["hit"]' false
expect_json_value "prune" "$TMP/bvh-trace.json" '[s["action"] for s in d["steps"]].count("prune")' 1
CASE="grid trace fields"
expect_json_value "grid walk" "$TMP/grid-trace.json" 'd["steps"][2]["grid"]["entry"]' x
expect_json_value "grid next" "$TMP/grid-trace.json" 'd["steps"][1]["grid"]["next"]' '[1, 1]'

# walkthroughs of the exercises.
for ex in BV1 BT1 QT1; do
  CASE="walkthrough $ex"
  expect_exit 0 "$ST" walkthrough "$SRC/exercises/$ex.json" -o "$TMP/wt-$ex"
  expect_player "$TMP/wt-$ex" en
done

# BSP: slanted cuts through the bodies' edges.
BSP=$SRC/exercises/scenes/bsp1.json
CASE="bsp"
expect_exit 0 "$ST" build "$BSP" --structure bsp --candidates 16 -o "$TMP/bsp.json"
expect_stderr_line '^bsp: [0-9]+ nodes '
expect_json_value "bsp line" "$TMP/bsp.json" 'len(d["root"]["split"]["line"])' 3
expect_json_value "bsp region" "$TMP/bsp.json" 'len(d["root"]["region"])' 4
expect_exit 0 "$ST" trace "$BSP" --tree "$TMP/bsp.json" -o "$TMP/bsp-trace.json"
expect_json_value "bsp trace case" "$TMP/bsp-trace.json" 'd["steps"][1]["case"] in ("near", "far", "both")' true
expect_exit 0 "$ST" render "$TMP/bsp-trace.json" -o "$TMP/bsp.pdf"
expect_pdf_pages "$TMP/bsp.pdf" "$(json_get "$TMP/bsp-trace.json" 'len(d["steps"])')"
expect_exit 0 "$ST" walkthrough "$SRC/exercises/BSP1.json" -o "$TMP/wt-BSP1"
expect_player "$TMP/wt-BSP1" en
expect_exit 0 "$ST" locate "$BSP" --tree "$TMP/bsp.json" --point 7.5,5.5 -o "$TMP/bsp-point.json"
expect_json_value "bsp locate" "$TMP/bsp-point.json" 'd["objects"]' '["E"]'
"$PY" - "$TMP/bsp.json" "$TMP/bad-bsp.json" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["root"]["split"]["line"] = [1, 0, 99]
json.dump(d, open(sys.argv[2], "w"))
PYEOF
expect_error 2 "bad-bsp.json: /root/split/line: the line does not cross the node's cell" "$ST" trace "$BSP" --tree "$TMP/bad-bsp.json"

# locate: the lecture's BVH point query ("near A: test A and BCD, not B, C and D").
CASE="locate"
expect_exit 0 "$ST" locate "$BV1" --structure bvh --point 2,7 -o "$TMP/near-a.json"
expect_json_value "objects" "$TMP/near-a.json" 'd["objects"]' '["A"]'
expect_json_value "BCD tested, not entered" "$TMP/near-a.json" 'd["nodes_tested"]' '[0, 1, 2, 3, 8]'
expect_json_value "entered" "$TMP/near-a.json" 'd["nodes_entered"]' '[0, 1, 2]'
expect_exit 0 "$ST" locate "$BV1" --structure bvh --point 9.5,7.5 --figure "$TMP/near-c.png"
expect_png "$TMP/near-c.png"
expect_exit 0 "$ST" locate "$BV1" --structure bvh --point 9.5,7.5 --figure "$TMP/near-c.pdf" --lang cs
expect_pdf_pages "$TMP/near-c.pdf" 1
expect_error 2 "unknown output format" "$ST" locate "$BV1" --structure bvh --point 1,1 --figure "$TMP/x.gif"
expect_exit 0 "$ST" locate "$SD1" --tree "$TMP/quad.json" --point 9,8 --text --lang cs
expect_stdout_match '^bod leží v: D$'
expect_exit 0 "$ST" locate "$SD1" --tree "$TMP/grid.json" --point 0.5,0.5 --text
expect_stdout_match '^the point lies in: -$'
expect_error 2 '^scenetree: error: --point: expected x,y' "$ST" locate "$SD1" --point 1,2,3
expect_error 2 '^scenetree: error: --point: ' "$ST" locate "$SD1" --point nan,2
expect_error 2 'point' "$ST" locate "$SD1"

# An exercise whose scene has no rays: a ray on the command line, or a clear error.
CASE="exercise without rays"
"$PY" - "$SRC" "$TMP/norays.json" <<'PYEOF'
import json, sys
src, out = sys.argv[1], sys.argv[2]
ex = json.load(open(src + "/exercises/BV1.json"))
scene = json.load(open(src + "/exercises/scenes/bv1.json"))
del scene["rays"]
ex["scene"] = scene
del ex["ray"]
json.dump(ex, open(out, "w"))
PYEOF
expect_error 2 'norays.json: /scene/rays: the exercise.s scene has no rays' "$ST" walkthrough "$TMP/norays.json" -o "$TMP/wt-norays"
expect_exit 0 "$ST" walkthrough "$TMP/norays.json" -o "$TMP/wt-norays" --ray 0.5,4,1,0.2
expect_player "$TMP/wt-norays" en

# wrong options and tree files: one line, exit 2.
CASE="bad options"
expect_error 2 'structure' "$ST" build "$SD1" --structure octree
expect_error 2 '--method' "$ST" build "$SD1" --structure bvh --method greedy
expect_error 2 '^scenetree: error: --cells: expected NX,NY' "$ST" build "$SD1" --structure grid --cells 4
expect_error 2 '^scenetree: error: --cells: ' "$ST" build "$SD1" --structure grid --cells 0,2
expect_error 2 '^scenetree: error: --cells: ' "$ST" build "$SD1" --structure grid --cells 5000,1
CASE="bad tree files"
"$PY" - "$TMP/bvh.json" "$TMP/bad-bvh.json" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["root"]["children"][0]["box"] = [1, 5, 2, 6]  # no longer holds its children
json.dump(d, open(sys.argv[2], "w"))
PYEOF
expect_error 2 "bad-bvh.json: /root/children/0: " "$ST" trace "$BV1" --tree "$TMP/bad-bvh.json"
"$PY" - "$TMP/grid.json" "$TMP/bad-grid.json" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["cells"] = [3, 2]
json.dump(d, open(sys.argv[2], "w"))
PYEOF
expect_error 2 "bad-grid.json: /root/children: a 3 x 2 grid has 6 cells, got 8" "$ST" trace "$SD1" --tree "$TMP/bad-grid.json"

finish
