# The circle hierarchy and the OBB tree through the command: build (stats and
# the children per node), trace and walkthrough from a built tree and from
# its tree file, locate, render, and wrong tree files (one line, exit 2).
# bash volume_trees.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

BODY=$SRC/docs/examples/circle-body.json
SHAPES=$SRC/exercises/scenes/bv-shapes.json

CASE="circletree build"
expect_exit 0 "$ST" build "$BODY" --structure circletree -o "$TMP/ct.json"
expect_stderr_match '^circletree: [0-9]+ nodes .* circle area [0-9.]+ -> '
expect_stderr_match '^circletree: children per inner node: 1 x[0-9]+ 2 x[0-9]+ 3 x[0-9]+ 4 x[0-9]+$'
expect_json_value "circletree structure" "$TMP/ct.json" 'd["structure"]' circletree
expect_json_value "one body: its root is the tree's root" "$TMP/ct.json" 'd["root"]["body"]' A
expect_json_value "root box is the body's AABB" "$TMP/ct.json" 'd["root"]["box"]' '[1, 1, 10, 9]'
expect_json_value "2 to 4 children" "$TMP/ct.json" \
  '(lambda f: f(f, d["root"]))(lambda f, n: (2 <= len(n["children"]) <= 4 and all(f(f, c) for c in n["children"])) if "children" in n else n["objects"] == ["A"])' true
expect_exit 0 "$ST" build "$BODY" --structure circletree --leaf-edges 100 -o "$TMP/ct-one.json"
expect_json_value "a threshold above the edge count: one leaf" "$TMP/ct-one.json" 'd["stats"]["nodes"]' 1

CASE="obbtree build"
expect_exit 0 "$ST" build "$SHAPES" --structure obbtree -o "$TMP/ot.json"
expect_stderr_match '^obbtree: children per inner node: 1 x0 2 x[0-9]+ 3 x0 4 x0$'
expect_json_value "scene root: one child per body" "$TMP/ot.json" \
  '[c["body"] for c in d["root"]["children"]]' '["bar", "wheel", "crate", "ell", "wedge", "rod"]'
expect_json_value "obb axes" "$TMP/ot.json" 'len(d["root"]["obb"]["axes"])' 2

# trace: a built tree and its file give the same answer and steps.
for s in circletree obbtree; do
  CASE="$s trace"
  expect_exit 0 "$ST" build "$BODY" --structure $s -o "$TMP/$s.json"
  expect_exit 0 "$ST" trace "$BODY" --structure $s -o "$TMP/$s-trace.json"
  expect_exit 0 "$ST" trace "$BODY" --tree "$TMP/$s.json" -o "$TMP/$s-trace-file.json"
  expect_json_value "$s hit" "$TMP/$s-trace.json" 'd["result"]["object"]' A
  check "$s: tree file gives the same trace" cmp -s "$TMP/$s-trace.json" "$TMP/$s-trace-file.json"
  expect_json_value "$s volumes tested" "$TMP/$s-trace.json" 'any("boxes" in s for s in d["steps"])' true
  expect_exit 0 "$ST" trace "$BODY" --structure $s --mode lecture --text
  expect_stdout_match '^result: A t='
  CASE="$s walkthrough"
  expect_exit 0 "$ST" walkthrough "$BODY" --structure $s -o "$TMP/wt-$s"
  expect_file "$TMP/wt-$s/index.html"
  expect_file "$TMP/wt-$s/frames/step-01.svg"
  CASE="$s render"
  expect_exit 0 "$ST" render "$TMP/$s.json" --scene "$BODY" -o "$TMP/$s.png"
  expect_file "$TMP/$s.png" 1000
  CASE="$s locate"
  expect_exit 0 "$ST" locate "$BODY" --structure $s --point 5,5 -o "$TMP/$s-locate.json"
  expect_json_value "$s: inside the body" "$TMP/$s-locate.json" 'd["objects"]' '["A"]'
  expect_exit 0 "$ST" locate "$BODY" --structure $s --point 11,9 -o "$TMP/$s-locate-out.json"
  expect_json_value "$s: outside the body" "$TMP/$s-locate-out.json" 'd["objects"]' '[]'
done

# A ray starting inside the body: the body is tested at its root.
CASE="origin inside"
expect_exit 0 "$ST" trace "$BODY" --structure circletree --ray 5,5,1,0 -o "$TMP/inside.json"
expect_json_value "hit at 0" "$TMP/inside.json" '[d["result"]["object"], d["result"]["t"]]' '["A", 0]'
expect_json_value "tested at the root" "$TMP/inside.json" 'd["steps"][1]["tested"][0]["object"]' A

# The rectangle BVH bounded by each volume: the same hierarchy, each
# node's volume in the tree file, the per-ray costs on stderr, a tree file
# that traces the same as the built tree.
VOLS=$SRC/docs/examples/bvh-volumes.json
for v in aabb circle obb kdop8; do
  CASE="bvh --volume $v"
  expect_exit 0 "$ST" build "$VOLS" --structure bvh --method median --volume $v -o "$TMP/bvh-$v.json"
  expect_stderr_match "^bvh: volume $v, per ray \(400 rays\): [0-9.]+ volume tests, [0-9.]+ nodes visited, [0-9.]+ body tests$"
  expect_exit 0 "$ST" trace "$VOLS" --structure bvh --method median --volume $v --ray 3 -o "$TMP/bvh-$v-trace.json"
  expect_exit 0 "$ST" trace "$VOLS" --tree "$TMP/bvh-$v.json" --ray 3 -o "$TMP/bvh-$v-trace-file.json"
  check "bvh $v: tree file gives the same trace" cmp -s "$TMP/bvh-$v-trace.json" "$TMP/bvh-$v-trace-file.json"
  expect_exit 0 "$ST" render "$TMP/bvh-$v-trace.json" --step 1 -o "$TMP/bvh-$v-trace.png"
  expect_file "$TMP/bvh-$v-trace.png" 1000
done
expect_json_value "bvh circle nodes" "$TMP/bvh-circle.json" '"circle" in d["root"] and "box" in d["root"]' true
expect_json_value "bvh kdop8 nodes" "$TMP/bvh-kdop8.json" 'len(d["root"]["kdop"]["min"])' 4
expect_json_value "bvh obb nodes" "$TMP/bvh-obb.json" '"obb" in d["root"]' true
expect_json_value "bvh aabb nodes" "$TMP/bvh-aabb.json" '"circle" in d["root"] or "obb" in d["root"]' false
expect_json_value "same hierarchy" "$TMP/bvh-circle.json" 'd["stats"]["nodes"]' \
  "$(json_get "$TMP/bvh-aabb.json" 'd["stats"]["nodes"]')"

CASE="bad options"
expect_error 2 '--volume' "$ST" build "$BODY" --structure bvh --volume sphere
expect_error 2 '--leaf-edges' "$ST" build "$BODY" --structure circletree --leaf-edges 1

CASE="bad tree files"
"$PY" - "$TMP/circletree.json" "$TMP/bad-radius.json" "$TMP/no-circle.json" "$TMP/small-root.json" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["root"]["children"][0]["circle"]["radius"] = -1
json.dump(d, open(sys.argv[2], "w"))
d = json.load(open(sys.argv[1]))
del d["root"]["children"][1]["circle"]
json.dump(d, open(sys.argv[3], "w"))
d = json.load(open(sys.argv[1]))
d["root"]["circle"]["radius"] = 1
json.dump(d, open(sys.argv[4], "w"))
PYEOF
expect_error 2 "bad-radius.json: /root/children/0/circle/radius: " "$ST" trace "$BODY" --tree "$TMP/bad-radius.json"
expect_error 2 "no-circle.json: /root/children/1: missing member \"circle\"" "$ST" trace "$BODY" --tree "$TMP/no-circle.json"
expect_error 2 "small-root.json: /root: the volume of the body root does not hold its body A" "$ST" trace "$BODY" --tree "$TMP/small-root.json"
"$PY" - "$TMP/obbtree.json" "$TMP/bad-axes.json" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["root"]["children"][0]["obb"]["axes"] = [[1, 0], [1, 0]]
json.dump(d, open(sys.argv[2], "w"))
PYEOF
expect_error 2 "bad-axes.json: /root/children/0: the oriented box's axes must be unit and perpendicular" "$ST" trace "$BODY" --tree "$TMP/bad-axes.json"

finish
