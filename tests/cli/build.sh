# scenetree build: the tree file on stdout or in -o, the stats line, the
# split rules, --max-depth / --max-objects, and wrong options.
# bash build.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

SCENE=$SRC/exercises/scenes/sd1.json

# Checks that FILE is a consistent kD-tree file of sd1's objects: the format,
# the stats fields, and stats that agree with the nodes actually in the file
# (node ids in preorder, inner nodes with a split and two children).
tree_consistent() {
  "$PY" - "$1" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1], encoding="utf-8"))
assert d["format"] == "scenetree/tree@1", d["format"]
assert d["structure"] == "kdtree", d["structure"]
assert d["bounds"] == [0, 0, 16, 10], d["bounds"]
stats = d["stats"]
for k in ("nodes", "inner", "leaves", "empty_leaves", "references", "cut_objects", "depth"):
    assert isinstance(stats.get(k), int), k
nodes = []
def walk(n, depth):
    nodes.append((n, depth))
    if "children" in n:
        assert n["split"]["axis"] in ("x", "y"), n
        assert len(n["children"]) == 2, n
        for c in n["children"]:
            walk(c, depth + 1)
walk(d["root"], 0)
assert [n.get("id") for n, _ in nodes] == list(range(len(nodes))), "ids are not the preorder"
leaves = [n for n, _ in nodes if "children" not in n]
refs = [o for n in leaves for o in n["objects"]]
assert set(refs) <= {"A", "B", "C", "D"}, refs
assert stats["nodes"] == len(nodes), (stats, len(nodes))
assert stats["leaves"] == len(leaves), stats
assert stats["inner"] == len(nodes) - len(leaves), stats
assert stats["empty_leaves"] == sum(1 for n in leaves if not n["objects"]), stats
assert stats["references"] == len(refs), stats
assert stats["cut_objects"] == sum(1 for o in set(refs) if refs.count(o) > 1), stats
assert stats["depth"] == max(dep for _, dep in nodes), stats
assert set(refs) == {"A", "B", "C", "D"}, "every object is in some leaf"
EOF
}
expect_tree() {
  if tree_consistent "$1" 2>"$TMP/why"; then pass; else fail "$1 is not a consistent tree file: $(tail -1 "$TMP/why")"; fi
}

# --- stdout ---------------------------------------------------------------------
expect_exit 0 "$ST" build "$SCENE" --structure kdtree
expect_stderr_empty
cp "$OUT" "$TMP/stdout.json"
expect_json "$TMP/stdout.json"
expect_tree "$TMP/stdout.json"
expect_stdout_match '"format": "scenetree/tree@1"'
# the defaults: midpoint, max depth 8, max objects 1
expect_json_value "midpoint root cut" "$TMP/stdout.json" 'd["root"]["split"]' '{"at": 8, "axis": "x"}'
expect_json_value "children cut across y" "$TMP/stdout.json" \
  '[c["split"]["axis"] for c in d["root"]["children"] if "split" in c]' '["y", "y"]'
expect_json_value "root label" "$TMP/stdout.json" 'd["root"]["label"]' "1"
# --structure is optional (kdtree is the default) and gives the same tree
expect_exit 0 "$ST" build "$SCENE"
check "build without --structure = --structure kdtree" cmp -s "$OUT" "$TMP/stdout.json"

# --- -o: the file, and one stats line on stderr ----------------------------------
expect_exit 0 "$ST" build "$SCENE" --structure kdtree -o "$TMP/tree.json"
check "stdout is empty with -o" test ! -s "$OUT"
expect_stderr_line "^kdtree: [0-9]+ nodes \([0-9]+ inner, [0-9]+ leaves, [0-9]+ empty\), [0-9]+ references, [0-9]+ cut objects, depth [0-9]+ -> .*tree\.json$"
check "-o writes the same tree as stdout" cmp -s "$TMP/tree.json" "$TMP/stdout.json"
nodes=$(json_get "$TMP/tree.json" 'd["stats"]["nodes"]')
depth=$(json_get "$TMP/tree.json" 'd["stats"]["depth"]')
expect_stderr_match "^kdtree: $nodes nodes .* depth $depth -> "

# --- split rules -----------------------------------------------------------------
for split in midpoint median sah; do
  expect_exit 0 "$ST" build "$SCENE" --split "$split" -o "$TMP/$split.json"
  expect_stderr_line "^kdtree: [0-9]+ nodes .* -> .*$split\.json$"
  expect_tree "$TMP/$split.json"
done
check "midpoint is the default" cmp -s "$TMP/midpoint.json" "$TMP/stdout.json"
check "median differs from midpoint" bash -c '! cmp -s "$1" "$2"' _ "$TMP/median.json" "$TMP/midpoint.json"
check "sah differs from midpoint" bash -c '! cmp -s "$1" "$2"' _ "$TMP/sah.json" "$TMP/midpoint.json"
# median: the root cuts across x at the median of the objects' centres
# (2.5, 10.25, 13.75, 9 -> between 9 and 10.25)
expect_json_value "median root cut across x" "$TMP/median.json" 'd["root"]["split"]["axis"]' "x"
expect_json_value "median root cut between the centres" "$TMP/median.json" \
  '9 <= d["root"]["split"]["at"] <= 10.25' true

# --- --max-depth and --max-objects -----------------------------------------------
expect_exit 0 "$ST" build "$SCENE" --max-depth 0 -o "$TMP/d0.json"
expect_json_value "--max-depth 0: one node" "$TMP/d0.json" 'd["stats"]["nodes"]' 1
expect_json_value "--max-depth 0: the root is a leaf of all objects" "$TMP/d0.json" \
  'sorted(d["root"]["objects"])' '["A", "B", "C", "D"]'
expect_json_value "--max-depth 0: leaf label" "$TMP/d0.json" 'd["root"]["label"]' "A,B,C,D"
expect_stderr_match "^kdtree: 1 nodes .* depth 0 -> "
expect_exit 0 "$ST" build "$SCENE" --max-depth 1 -o "$TMP/d1.json"
expect_json_value "--max-depth 1: 3 nodes, depth 1" "$TMP/d1.json" '[d["stats"]["nodes"], d["stats"]["depth"]]' '[3, 1]'
expect_exit 0 "$ST" build "$SCENE" --max-depth 3 -o "$TMP/d3.json"
expect_tree "$TMP/d3.json"
expect_json_value "--max-depth 3: depth at most 3" "$TMP/d3.json" 'd["stats"]["depth"] <= 3' true
expect_exit 0 "$ST" build "$SCENE" --max-objects 4 -o "$TMP/m4.json"
expect_json_value "--max-objects 4: the root holds all 4" "$TMP/m4.json" 'd["stats"]["nodes"]' 1
expect_exit 0 "$ST" build "$SCENE" --max-objects 2 -o "$TMP/m2.json"
expect_tree "$TMP/m2.json"
expect_json_value "--max-objects 2: no leaf over 2 unless at max depth" "$TMP/m2.json" \
  'd["stats"]["nodes"] < 21' true

# --- the tree file is an input of trace --------------------------------------------
expect_exit 0 "$ST" trace "$SCENE" --tree "$TMP/sah.json" -o "$TMP/t1.json"
expect_exit 0 "$ST" trace "$SCENE" --split sah -o "$TMP/t2.json"
check "trace --tree (built) = trace --split sah" cmp -s "$TMP/t1.json" "$TMP/t2.json"

# --- the scene from stdin ("-") ----------------------------------------------------
LAST_CMD="scenetree build - < sd1.json"
RC=0
"$ST" build - <"$SCENE" >"$OUT" 2>"$ERR" || RC=$?
expect_eq "build - (stdin): exit code" "$RC" 0
check "build - (stdin) = build FILE" cmp -s "$OUT" "$TMP/stdout.json"

# --- wrong command lines: exit 2, one line ----------------------------------------
expect_error 2 '--split' "$ST" build "$SCENE" --split best
expect_error 2 '--split' "$ST" build "$SCENE" --split
expect_error 2 '--structure' "$ST" build "$SCENE" --structure octree
expect_error 2 '--max-depth' "$ST" build "$SCENE" --max-depth -1
expect_error 2 '--max-depth' "$ST" build "$SCENE" --max-depth two
expect_error 2 '--max-depth' "$ST" build "$SCENE" --max-depth 2.5
expect_error 2 '--max-objects' "$ST" build "$SCENE" --max-objects -3
expect_error 2 'SCENE' "$ST" build
expect_error 2 'not expected' "$ST" build "$SCENE" "$SCENE"
expect_error 2 'nope\.json' "$ST" build "$TMP/nope.json" -o "$TMP/never.json"
expect_no_file "$TMP/never.json"
# a tree file given as the scene
expect_error 2 'tree\.json: /format: .*scene@1' "$ST" build "$TMP/tree.json"
# an output that cannot be written: exit 1
expect_error 1 '/proc/no/tree\.json' "$ST" build "$SCENE" -o /proc/no/tree.json
expect_error 1 "$TMP" "$ST" build "$SCENE" -o "$TMP"

# The stats line rounds as the captions do (two decimals at most); the tree
# file keeps the full numbers.
BV1=$SRC/exercises/scenes/bv1.json
expect_exit 0 "$ST" build "$BV1" --structure bvh --method median -o "$TMP/bv1-median.json"
expect_stderr_line '^bvh: 13 nodes \(6 inner, 7 leaves, 0 empty\), 7 references, depth 3, box area 350\.3, sibling overlap 7\.45 -> '
check "no number of more than two decimals in the stats" bash -c '! grep -qE "[0-9]\.[0-9]{3}" "$1"' _ "$ERR"
expect_json_value "the file keeps the full number" "$TMP/bv1-median.json" 'd["stats"]["total_area"] != round(d["stats"]["total_area"], 2)' true
for s in circletree obbtree; do
  CASE="the stats of $s"
  expect_exit 0 "$ST" build "$SRC/docs/examples/circle-body.json" --structure $s -o "$TMP/$s.json"
  expect_stderr_match ' area [0-9]+(\.[0-9]{1,2})? -> '
  check "no number of more than two decimals in the stats" bash -c '! grep -qE "[0-9]\.[0-9]{3}" "$1"' _ "$ERR"
done
CASE=""

finish
