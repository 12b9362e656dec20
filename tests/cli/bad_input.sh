# Hostile and broken inputs: every one must give exit code 2 (1 for an
# output that cannot be written), exactly one line on stderr,
# "scenetree: error: FILE: /json/pointer: what" (or "line L, column C" where
# the JSON itself is broken), and never a crash, a hang or sanitizer output.
# bash bad_input.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

RUN_TIMEOUT=20
SCENE=$SRC/exercises/scenes/sd1.json
TREE=$SRC/exercises/trees/kd1.json
D=$TMP/data
mkdir -p "$D"

# bad NAME REGEX cmd...: exit 2 and one error line matching REGEX.
bad() {
  CASE=$1
  local regex=$2
  shift 2
  expect_error 2 "$regex" "$@"
  CASE=""
}
# write NAME: stdin into $D/NAME
write() { cat >"$D/$1"; }

# A scene with one object whose members are "$1" (a JSON fragment).
scene_with_object() {
  printf '{"format": "scenetree/scene@1", "bounds": [0, 0, 10, 10],\n "objects": [%s]}\n' "$1"
}

# ==== files that are not there, or not JSON =====================================
bad "missing file" 'missing\.json: .*No such file' "$ST" build "$D/missing.json"
: >"$D/empty.json"
bad "empty file" 'empty\.json: line 1, column 1: .*empty' "$ST" build "$D/empty.json"
printf ' \n\t\n' >"$D/blank.json"
bad "blank file" 'blank\.json: line [0-9]+, column [0-9]+: .*empty' "$ST" build "$D/blank.json"
bad "a directory" "$D: " "$ST" build "$D"
head -c 3000 /dev/urandom | tr -d '{["' >"$D/binary.json"
bad "binary garbage" 'binary\.json: line [0-9]+, column [0-9]+: ' "$ST" build "$D/binary.json"
truncate -s 65M "$D/huge-file.json"
bad "a file over 64 MiB" 'huge-file\.json: .*too large' "$ST" build "$D/huge-file.json"
rm -f "$D/huge-file.json"
bad "a file name with a newline (still one line)" 'a\\nb\.json: ' "$ST" build "$D/a"$'\n'"b.json"

# ==== broken JSON: the line and column of the offending character ================
# Where a token is unexpected, the column is where that token starts.
write missing-comma.json <<'EOF'
{
  "format": "scenetree/scene@1",
  "objects": [{"id": "A" "rect": [0, 0, 1, 1]}]
}
EOF
bad "broken JSON: missing comma (column of the token)" \
  'missing-comma\.json: line 3, column 26: invalid JSON' "$ST" build "$D/missing-comma.json"
write wrong-bracket.json <<'EOF'
{"format": "scenetree/scene@1",
 "objects": [
   {"id": "A", "rect": [0, 0, 1, 1]}
 }
EOF
bad "broken JSON: '}' where ']' belongs" \
  "wrong-bracket\.json: line 4, column 2: invalid JSON: .*'\}'" "$ST" build "$D/wrong-bracket.json"
write trailing-comma.json <<'EOF'
{"format": "scenetree/scene@1",
 "objects": [
   {"id": "A", "rect": [0, 0, 1, 1]},
 ]
}
EOF
bad "broken JSON: trailing comma" \
  'trailing-comma\.json: line 4, column 2: invalid JSON: .*trailing comma' "$ST" build "$D/trailing-comma.json"
printf '{"format": "scenetree/scene@1",\n "objects": [\n   {"id": "A", "rect": [0, 0, 1, 1]}' >"$D/truncated.json"
bad "broken JSON: truncated" \
  'truncated\.json: line 3, column 37: invalid JSON: .*end of input' "$ST" build "$D/truncated.json"
printf '{"format": "scenetree/scene@1", "name": "žluťoučký kůň",\n "objects": [] x}\n' >"$D/utf8.json"
bad "broken JSON after UTF-8 text (columns count characters)" \
  'utf8\.json: line 2, column 16: invalid JSON' "$ST" build "$D/utf8.json"
printf '{"format": "scenetree/scene@1", "name": "kůň" x}\n' >"$D/utf8-line1.json"
bad "broken JSON after UTF-8 on line 1" \
  'utf8-line1\.json: line 1, column 47: invalid JSON' "$ST" build "$D/utf8-line1.json"
printf '{"format": "scenetree/scene@1",\r\n "objects": [{"id": "A", "rect": [0, 0, 1, 1}]}\r\n' >"$D/crlf.json"
bad "broken JSON with CRLF line ends" \
  'crlf\.json: line 2, column 45: invalid JSON' "$ST" build "$D/crlf.json"
printf '{"format": "scenetree/scene@1",\n "objects": [{"id": \x27A\x27, "rect": [0, 0, 1, 1]}]}\n' >"$D/single-quotes.json"
bad "broken JSON: single quotes" \
  'single-quotes\.json: line 2, column 21: invalid JSON' "$ST" build "$D/single-quotes.json"
printf '{"format": "scenetree/scene@1", "objects": []}\n{}\n' >"$D/two-documents.json"
bad "broken JSON: two documents" \
  'two-documents\.json: line 2, column 1: invalid JSON' "$ST" build "$D/two-documents.json"
printf '{"format": "scenetree/scene@1", "name": "a\001b", "objects": []}\n' >"$D/control.json"
bad "broken JSON: a raw control character in a string" \
  'control\.json: line 1, column 4[0-9]: invalid JSON' "$ST" build "$D/control.json"
printf '\xef\xbb\xbf{"format": "scenetree/scene@1", "objects": [],}' >"$D/bom.json"
bad "broken JSON after a BOM (the BOM is no column)" \
  'bom\.json: line 1, column 47: invalid JSON' "$ST" build "$D/bom.json"

# ==== numbers ======================================================================
write nan.json <<'EOF'
{"format": "scenetree/scene@1",
 "objects": [{"id": "A", "rect": [0, NaN, 1, 1]}]}
EOF
bad "NaN" 'nan\.json: line 2, column 38: ' "$ST" build "$D/nan.json"
write inf.json <<'EOF'
{"format": "scenetree/scene@1",
 "objects": [{"id": "A", "rect": [0, 1e999, 1, 1]}]}
EOF
bad "1e999" 'inf\.json: line 2, column 38: .*1e999' "$ST" build "$D/inf.json"
write ninf.json <<'EOF'
{"format": "scenetree/scene@1",
 "objects": [{"id": "A", "circle": {"center": [0, 0], "radius": -1e999}}]}
EOF
bad "-1e999" 'ninf\.json: line 2, column 65: .*-1e999' "$ST" build "$D/ninf.json"
write infinity.json <<'EOF'
{"format": "scenetree/scene@1", "objects": [{"id": "A", "rect": [0, 0, Infinity, 1]}]}
EOF
bad "Infinity" 'infinity\.json: line 1, column 72: ' "$ST" build "$D/infinity.json"
scene_with_object '{"id": "A", "rect": [0, 0, "1", 1]}' >"$D/string-number.json"
bad "a string for a number" 'string-number\.json: /objects/0/rect/2: .*number' "$ST" build "$D/string-number.json"
scene_with_object '{"id": "A", "circle": {"center": [0, 0], "radius": true}}' >"$D/bool-number.json"
bad "true for a number" 'bool-number\.json: /objects/0/circle/radius: ' "$ST" build "$D/bool-number.json"
scene_with_object '{"id": "A", "rect": [0, 0, 1e16, 1]}' >"$D/too-big.json"
bad "a coordinate beyond 1e15" 'too-big\.json: /objects/0/rect/2: ' "$ST" build "$D/too-big.json"
scene_with_object '{"id": 7, "rect": [0, 0, 1, 1]}' >"$D/number-id.json"
bad "a number for an id" 'number-id\.json: /objects/0/id: ' "$ST" build "$D/number-id.json"

# ==== the document's kind ======================================================
bad "wrong format id (a tree as a scene)" 'kd1\.json: /format: .*scenetree/scene@1' "$ST" build "$TREE"
echo '{"format": "scenetree/scene@9", "objects": []}' >"$D/future.json"
bad "unknown format version" 'future\.json: /format: .*scene@9' "$ST" build "$D/future.json"
echo '{"objects": []}' >"$D/no-format.json"
bad "no format" 'no-format\.json: .*"format"' "$ST" build "$D/no-format.json"
echo '[1, 2, 3]' >"$D/array.json"
bad "an array, not an object" 'array\.json: .*array' "$ST" build "$D/array.json"
echo '{"format": "scenetree/scene@1", "objects": [], "objects": []}' >"$D/duplicate-member.json"
bad "a member twice" 'duplicate-member\.json: /objects: .*duplicate' "$ST" build "$D/duplicate-member.json"

# ==== scenes =====================================================================
echo '{"format": "scenetree/scene@1", "name": "no objects"}' >"$D/no-objects.json"
bad "missing objects" 'no-objects\.json: .*missing .*"objects"' "$ST" build "$D/no-objects.json"
echo '{"format": "scenetree/scene@1", "objects": {"A": [0, 0, 1, 1]}}' >"$D/objects-object.json"
bad "objects not an array" 'objects-object\.json: /objects: ' "$ST" build "$D/objects-object.json"
scene_with_object '{"id": "A", "rect": [0, 0, 1, 1]}, {"id": "B", "rect": [2, 2, 3, 3]}, {"id": "A", "rect": [4, 4, 5, 5]}' >"$D/duplicate-id.json"
bad "duplicate ids" 'duplicate-id\.json: /objects/2/id: .*"A"' "$ST" build "$D/duplicate-id.json"
scene_with_object '{"id": "", "rect": [0, 0, 1, 1]}' >"$D/empty-id.json"
bad "an empty id" 'empty-id\.json: /objects/0/id: ' "$ST" build "$D/empty-id.json"
scene_with_object '{"id": "A", "polygon": [[0, 0], [1, 1]]}' >"$D/polygon-2.json"
bad "a polygon with 2 points" 'polygon-2\.json: /objects/0/polygon: .*3' "$ST" build "$D/polygon-2.json"
scene_with_object '{"id": "A", "polygon": [[0, 0], [1, 1], [2]]}' >"$D/polygon-point.json"
bad "a polygon point with one coordinate" 'polygon-point\.json: /objects/0/polygon/2: ' "$ST" build "$D/polygon-point.json"
scene_with_object '{"id": "A", "circle": {"center": [5, 5], "radius": -1}}' >"$D/negative-radius.json"
bad "negative radius" 'negative-radius\.json: /objects/0/circle/radius: ' "$ST" build "$D/negative-radius.json"
scene_with_object '{"id": "A", "rect": [3, 0, 1, 1]}' >"$D/inverted-rect.json"
bad "xmin > xmax" 'inverted-rect\.json: /objects/0/rect: ' "$ST" build "$D/inverted-rect.json"
scene_with_object '{"id": "A", "segment": [[0, 0]]}' >"$D/segment-1.json"
bad "a segment with one point" 'segment-1\.json: /objects/0/segment: ' "$ST" build "$D/segment-1.json"
scene_with_object '{"id": "A"}' >"$D/no-shape.json"
bad "an object without a shape" 'no-shape\.json: /objects/0: ' "$ST" build "$D/no-shape.json"
scene_with_object '{"id": "A", "rect": [0, 0, 1, 1], "circle": {"center": [0, 0], "radius": 1}}' >"$D/two-shapes.json"
bad "an object with two shapes" 'two-shapes\.json: /objects/0/(rect|circle): ' "$ST" build "$D/two-shapes.json"
scene_with_object '{"id": "A", "circle": {"center": [0, 0], "radus": 1}}' >"$D/typo.json"
bad "a misspelt member" 'typo\.json: /objects/0/circle/radus: ' "$ST" build "$D/typo.json"
scene_with_object '{"id": "a/b~c", "rect": [0, 0, 1, 1]}, {"id": "a/b~c", "rect": [0, 0, 1, 1]}' >"$D/pointer-escape.json"
bad "duplicate id with / and ~" 'pointer-escape\.json: /objects/1/id: ' "$ST" build "$D/pointer-escape.json"
scene_with_object '{"id": "line\nbreak", "rect": [0, 0, 1, 1]}, {"id": "line\nbreak", "rect": [0, 0, 1, 1]}' >"$D/newline-id.json"
bad "an id with a newline (still one line)" 'newline-id\.json: /objects/1/id: ' "$ST" build "$D/newline-id.json"
echo '{"format": "scenetree/scene@1", "bounds": [0, 0, 10], "objects": []}' >"$D/bounds-3.json"
bad "bounds of 3 numbers" 'bounds-3\.json: /bounds: ' "$ST" build "$D/bounds-3.json"

# rays
echo '{"format": "scenetree/scene@1", "objects": [], "rays": [{"origin": [0, 0], "direction": [0, 0]}]}' >"$D/zero-ray.json"
bad "zero ray direction" 'zero-ray\.json: /rays/0/direction: ' "$ST" trace "$D/zero-ray.json"
echo '{"format": "scenetree/scene@1", "objects": [], "rays": [{"origin": [1, 1], "to": [1, 1]}]}' >"$D/to-origin.json"
bad "ray 'to' at its origin" 'to-origin\.json: /rays/0/to: ' "$ST" trace "$D/to-origin.json"
echo '{"format": "scenetree/scene@1", "objects": [], "rays": [{"origin": [0, 0], "direction": [1e-12, 0]}]}' >"$D/tiny-ray.json"
bad "a ray direction too short" 'tiny-ray\.json: /rays/0/direction: ' "$ST" trace "$D/tiny-ray.json"
echo '{"format": "scenetree/scene@1", "objects": [], "rays": [{"origin": [0, 0]}]}' >"$D/no-direction.json"
bad "a ray without direction" 'no-direction\.json: /rays/0: ' "$ST" trace "$D/no-direction.json"
bad "--ray 5 on a one-ray scene" 'sd1\.json: /rays: ' "$ST" trace "$SCENE" --ray 5
echo '{"format": "scenetree/scene@1", "objects": []}' >"$D/no-rays.json"
bad "no rays and no --ray" 'no-rays\.json: /rays: ' "$ST" trace "$D/no-rays.json"

# ==== trees =======================================================================
tree() {
  printf '{"format": "scenetree/tree@1", "structure": "kdtree", "bounds": [0, 0, 16, 10],\n "root": %s}\n' "$1"
}
tree '{"split": {"axis": "x", "at": 20}, "children": [{"objects": ["A"]}, {"objects": ["B"]}]}' >"$D/cut-outside.json"
bad "a cut outside its cell" 'cut-outside\.json: /root/split/at: ' "$ST" trace "$SCENE" --tree "$D/cut-outside.json"
tree '{"split": {"axis": "x", "at": 5}, "children": [{"objects": ["A"]},
  {"split": {"axis": "x", "at": 3}, "children": [{"objects": []}, {"objects": ["B"]}]}]}' >"$D/cut-outside-child.json"
bad "a child's cut outside the child's cell" 'cut-outside-child\.json: /root/children/1/split/at: ' \
  "$ST" trace "$SCENE" --tree "$D/cut-outside-child.json"
tree '{"split": {"axis": "x", "at": 5}, "children": [{"objects": ["A"]}, {"objects": ["Z"]}]}' >"$D/unknown-object.json"
bad "a tree naming an unknown object" 'unknown-object\.json: /root/children/1/objects/0: .*"Z"' \
  "$ST" trace "$SCENE" --tree "$D/unknown-object.json"
tree '{"split": {"axis": "x", "at": 5}, "children": [{"objects": ["A"]}]}' >"$D/one-child.json"
bad "a tree with one child" 'one-child\.json: /root/children: ' "$ST" trace "$SCENE" --tree "$D/one-child.json"
tree '{"split": {"axis": "z", "at": 5}, "children": [{"objects": ["A"]}, {"objects": ["B"]}]}' >"$D/axis-z.json"
bad "a cut across z" 'axis-z\.json: /root/split/axis: ' "$ST" trace "$SCENE" --tree "$D/axis-z.json"
tree '{"children": [{"objects": ["A"]}, {"objects": ["B"]}]}' >"$D/no-split.json"
bad "children without a split" 'no-split\.json: /root: ' "$ST" trace "$SCENE" --tree "$D/no-split.json"
tree '{"split": {"axis": "x", "at": 5}, "children": [{"objects": ["A"]}, {"objects": ["B"]}], "objects": ["C"]}' >"$D/inner-objects.json"
bad "an inner node with objects" 'inner-objects\.json: /root(/objects)?: ' "$ST" trace "$SCENE" --tree "$D/inner-objects.json"
tree '{"id": 3, "objects": ["A"]}' >"$D/wrong-node-id.json"
bad "a node id that is not its preorder index" 'wrong-node-id\.json: /root/id: ' "$ST" trace "$SCENE" --tree "$D/wrong-node-id.json"
sed 's/"kdtree"/"octree"/' "$TREE" >"$D/octree.json"
bad "an unknown structure" 'octree\.json: /structure: ' "$ST" trace "$SCENE" --tree "$D/octree.json"
bad "a tree drawn without --scene" 'kd1\.json: .*--scene' "$ST" render "$TREE" -o "$TMP/never.svg"
bad "a tree over the wrong scene" 'unknown-object\.json: /root/children/1/objects/0: ' \
  "$ST" render "$D/unknown-object.json" --scene "$SCENE" -o "$TMP/never.svg"
expect_no_file "$TMP/never.svg"

# ==== sizes: nesting and length ======================================================
"$PY" -c 'import sys; sys.stdout.write("[" * 100000 + "]" * 100000)' >"$D/deep-arrays.json"
bad "100000-deep nested arrays" 'deep-arrays\.json: line 1, column 513: .*nested' "$ST" build "$D/deep-arrays.json"
"$PY" -c 'import sys; sys.stdout.write("{\"format\": \"scenetree/scene@1\", \"objects\": " + "{\"a\": " * 100000 + "1" + "}" * 100001)' >"$D/deep-objects.json"
bad "100000-deep nested objects" 'deep-objects\.json: line 1, column [0-9]+: .*nested' "$ST" build "$D/deep-objects.json"
"$PY" -c 'import sys; sys.stdout.write("[" * 100000)' >"$D/deep-unclosed.json"
bad "100000 unclosed brackets" 'deep-unclosed\.json: line 1, column [0-9]+: ' "$ST" build "$D/deep-unclosed.json"
"$PY" -c '
import sys
sys.stdout.write("{\"format\": \"scenetree/scene@1\", \"objects\": [], \"bounds\": [" + ",".join(["0"] * 1000001) + "]}")' >"$D/huge-array.json"
bad "an array of 1e6+1 numbers" 'huge-array\.json: /bounds: ' "$ST" build "$D/huge-array.json"
"$PY" -c '
import sys
pts = ",".join("[%d, %d]" % (i % 7, i % 5) for i in range(1000001))
sys.stdout.write("{\"format\": \"scenetree/scene@1\", \"objects\": [{\"id\": \"P\", \"polygon\": [" + pts + "]}]}")' >"$D/huge-polygon.json"
bad "a polygon of 1e6+1 points" 'huge-polygon\.json: /objects/0/polygon: ' "$ST" build "$D/huge-polygon.json"
rm -f "$D/huge-array.json" "$D/huge-polygon.json" "$D/deep-arrays.json" "$D/deep-objects.json"

# A tree the command line asks for but no one could store: two objects that
# overlap everywhere, --max-depth 64: 2^65 nodes. It must be refused (exit 2)
# quickly and in little memory, not built until memory runs out.
echo '{"format": "scenetree/scene@1", "objects": [{"id": "A", "rect": [0, 0, 10, 10]}, {"id": "B", "rect": [0, 0, 10, 10]}]}' >"$D/overlap.json"
if grep -qa '__asan_init' "$ST" 2>/dev/null || ldd "$ST" 2>/dev/null | grep -q libasan; then
  echo "(skipped under AddressSanitizer: the tree-size case needs a memory limit)"
else
  RUN_TIMEOUT=15
  bad "--max-depth 64 over overlapping objects (refused, not built)" 'max-depth|nodes|too (large|many|deep)' \
    bash -c 'ulimit -v 2000000; exec "$@"' _ "$ST" build "$D/overlap.json" --max-depth 64 -o "$TMP/never.json"
  RUN_TIMEOUT=20
fi

# ==== traces ==========================================================================
"$ST" trace "$SCENE" --tree "$TREE" --mode lecture -o "$D/trace.json" || fail "trace (setup) failed"
edit_trace() {  # edit_trace NAME PYTHON: the trace, edited by PYTHON on d
  "$PY" - "$D/trace.json" "$D/$1" "$2" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1], encoding="utf-8"))
exec(sys.argv[3])
json.dump(d, open(sys.argv[2], "w", encoding="utf-8"))
EOF
}
edit_trace bad-node.json 'd["steps"][1]["node"] = 99'
bad "a trace with a bad node id" 'bad-node\.json: /steps/1/node: .*99' "$ST" render "$D/bad-node.json" -o "$TMP/never.pdf"
edit_trace bad-pushed.json 'd["steps"][1]["pushed"] = [2, 42]'
bad "a trace pushing a bad node" 'bad-pushed\.json: /steps/1/pushed/1: ' "$ST" render "$D/bad-pushed.json" -o "$TMP/never.pdf"
edit_trace bad-stack.json 'd["steps"][2]["stack"] = [-1]'
bad "a trace with a negative node on the stack" 'bad-stack\.json: /steps/2/stack/0: ' "$ST" render "$D/bad-stack.json" -o "$TMP/never.pdf"
edit_trace leaf-as-inner.json 'd["steps"][1]["node"] = 1'
bad "a leaf in an inner step" 'leaf-as-inner\.json: /steps/1/node: ' "$ST" render "$D/leaf-as-inner.json" -o "$TMP/never.pdf"
edit_trace bad-index.json 'd["steps"][3]["index"] = 7'
bad "a step index out of order" 'bad-index\.json: /steps/3/index: ' "$ST" render "$D/bad-index.json" -o "$TMP/never.pdf"
edit_trace bad-action.json 'd["steps"][2]["action"] = "jump"'
bad "an unknown action" 'bad-action\.json: /steps/2/action: ' "$ST" render "$D/bad-action.json" -o "$TMP/never.pdf"
edit_trace bad-tested.json 'd["steps"][5]["tested"][0]["object"] = "Q"'
bad "a trace testing an unknown object" 'bad-tested\.json: /steps/5/tested/0/object: ' "$ST" render "$D/bad-tested.json" -o "$TMP/never.pdf"
edit_trace nan-t.json 'd["steps"][5]["tested"][0]["t"] = "NaN"'
bad "a t that is a string" 'nan-t\.json: /steps/5/tested/0/t: ' "$ST" render "$D/nan-t.json" -o "$TMP/never.pdf"
edit_trace bad-scene.json 'd["scene"]["objects"][0]["rect"] = [0, 0, -1, 1]'
bad "a trace whose scene is broken" 'bad-scene\.json: /scene/objects/0/rect: ' "$ST" render "$D/bad-scene.json" -o "$TMP/never.pdf"
edit_trace bad-tree.json 'd["tree"]["root"]["split"]["at"] = 99'
bad "a trace whose tree is broken" 'bad-tree\.json: /tree/root/split/at: ' "$ST" render "$D/bad-tree.json" -o "$TMP/never.pdf"
edit_trace no-steps.json 'd["steps"] = []'
bad "a trace without steps" 'no-steps\.json: /steps: ' "$ST" render "$D/no-steps.json" -o "$TMP/never.pdf"
edit_trace steps-number.json 'd["steps"] = 7'
bad "steps that are a number" 'steps-number\.json: /steps: ' "$ST" render "$D/steps-number.json" -o "$TMP/never.pdf"
expect_no_file "$TMP/never.pdf"

# ==== exercises =========================================================================
mkdir -p "$D/ex"
sed 's#"scenes/sd1.json"#"scenes/none.json"#' "$SRC/exercises/KD1.json" >"$D/ex/no-scene.json"
bad "an exercise whose scene file is missing" 'no-scene\.json: /scene: .*none\.json: ' "$ST" walkthrough "$D/ex/no-scene.json" -o "$TMP/never"
# A device is refused before it is read (it would never end): the exercise
# and its member are named.
sed 's#"scenes/sd1.json"#"/dev/zero"#' "$SRC/exercises/KD1.json" >"$D/ex/zero-scene.json"
bad "an exercise whose scene is /dev/zero" 'zero-scene\.json: /scene: /dev/zero: cannot read file: not a regular file$' "$ST" walkthrough "$D/ex/zero-scene.json" -o "$TMP/never"
bad "a scene that is /dev/zero" '^scenetree: error: /dev/zero: cannot read file: not a regular file$' "$ST" render /dev/zero -o "$TMP/never.svg"
CASE="a submission that is /dev/zero scores 0, and says why"
expect_exit 0 "$ST" grade KD1 /dev/zero -o "$TMP/zero-graded"
expect_stdout_match '^zero	0/10	\(not read\)$'
check "the feedback says it is no regular file" grep -q 'not a regular file' "$TMP/zero-graded/zero/feedback.txt"
CASE=""
mkdir -p "$D/ex/scenes" "$D/ex/trees"
cp "$D/duplicate-id.json" "$D/ex/scenes/sd1.json"
cp "$TREE" "$D/ex/trees/kd1.json"
cp "$SRC/exercises/KD1.json" "$D/ex/KD1.json"
bad "an exercise whose scene is broken" 'ex/scenes/sd1\.json: /objects/2/id: ' "$ST" walkthrough "$D/ex/KD1.json" -o "$TMP/never"
sed 's#"ray": 0#"ray": 4#' "$SRC/exercises/KD1.json" >"$D/ex/ray-4.json"
cp "$SCENE" "$D/ex/scenes/sd1.json"
bad "an exercise naming a ray that is not there" 'ray-4\.json: /ray: ' "$ST" walkthrough "$D/ex/ray-4.json" -o "$TMP/never"
sed 's#"max_depth": 4#"max_depth": -1#' "$SRC/exercises/KD1.json" >"$D/ex/depth.json"
bad "an exercise with max_depth -1" 'depth\.json: /params/max_depth: ' "$ST" walkthrough "$D/ex/depth.json" -o "$TMP/never"
expect_no_file "$TMP/never"

# ==== the command line ====================================================================
bad "unknown option" '--frobnicate' "$ST" build "$SCENE" --frobnicate
bad "unknown option of render" '--colour' "$ST" render "$SCENE" -o "$TMP/never.svg" --colour red
bad "unknown subcommand" 'frobnicate: unknown command' "$ST" frobnicate "$SCENE"
bad "no subcommand" 'command' "$ST"
bad "--max-depth -1" '--max-depth' "$ST" build "$SCENE" --max-depth -1
bad "--max-depth 65" '--max-depth' "$ST" build "$SCENE" --max-depth 65
bad "--max-depth without its value" '--max-depth' "$ST" build "$SCENE" --max-depth
bad "--max-objects -1" '--max-objects' "$ST" build "$SCENE" --max-objects -1
bad "--ray abc" '^scenetree: error: --ray: .*abc' "$ST" trace "$SCENE" --ray abc
bad "--ray 1,2,3" '^scenetree: error: --ray: ' "$ST" trace "$SCENE" --ray 1,2,3
bad "--ray 0x1,0,1,0" '^scenetree: error: --ray: ' "$ST" trace "$SCENE" --ray 0x1,0,1,0
bad "--ray with a newline (still one line)" '^scenetree: error: --ray: .*a\\nb' "$ST" trace "$SCENE" --ray $'a\nb'
bad "--mode with a newline (still one line)" '^scenetree: error: --mode' "$ST" trace "$SCENE" --mode $'x\ny'
bad "--split unknown" '--split' "$ST" build "$SCENE" --split best
bad "--structure unknown" '--structure' "$ST" build "$SCENE" --structure octree
bad "--lang unknown" '--lang' "$ST" walkthrough "$SCENE" -o "$TMP/never" --lang de
bad "--step -1" '--step' "$ST" render "$D/trace.json" -o "$TMP/never.png" --step -1
bad "unknown output extension" 'never\.bmp: ' "$ST" render "$SCENE" -o "$TMP/never.bmp"
mkdir -p "$TMP/cwd"
cd "$TMP/cwd" || exit 1
bad "demo -o '' (not the working directory)" '--output: .*empty' "$ST" demo -o ''
bad "walkthrough -o ''" '--output: .*empty' "$ST" walkthrough "$SRC/exercises/KD1.json" -o ''
bad "build -o '' (not stdout)" '--output: .*empty' "$ST" build "$SCENE" -o ''
bad "trace -o ''" '--output: .*empty' "$ST" trace "$SCENE" -o ''
bad "render -o ''" '--output: .*empty' "$ST" render "$SCENE" -o ''
cd - >/dev/null || exit 1
expect_eq "an empty -o writes nothing into the working directory" "$(ls -A "$TMP/cwd")" ""
bad "a missing --tree file" 'nothere\.json: ' "$ST" trace "$SCENE" --tree "$D/nothere.json"
bad "a missing --theme file" 'nothere\.json: ' "$ST" render "$SCENE" -o "$TMP/never.svg" --theme "$D/nothere.json"
expect_no_file "$TMP/never"
expect_no_file "$TMP/never.svg"

# ==== outputs that cannot be written: exit 1, one line ======================================
CASE="-o /proc/x"
expect_error 1 '/proc/x' "$ST" build "$SCENE" -o /proc/x/tree.json
expect_error 1 '/proc/x' "$ST" trace "$SCENE" -o /proc/x/trace.json
expect_error 1 '/proc/x' "$ST" render "$SCENE" -o /proc/x/scene.svg
expect_error 1 '/proc/x' "$ST" render "$D/trace.json" -o /proc/x/trace.pdf
expect_error 1 '/proc/x' "$ST" render "$D/trace.json" --frames /proc/x
expect_error 1 '/proc/x' "$ST" walkthrough "$SRC/exercises/KD1.json" -o /proc/x
expect_error 1 '/proc/x' "$ST" demo -o /proc/x
CASE="stdout is full"
if [ -w /dev/full ]; then
  LAST_CMD="scenetree build sd1.json > /dev/full"
  RC=0
  "$ST" build "$SCENE" >/dev/full 2>"$ERR" || RC=$?
  expect_eq "build > /dev/full: exit code" "$RC" 1
  expect_stderr_line '^scenetree: error: .*standard output'
  LAST_CMD="scenetree trace sd1.json --text > /dev/full"
  RC=0
  "$ST" trace "$SCENE" --text >/dev/full 2>"$ERR" || RC=$?
  expect_eq "trace --text > /dev/full: exit code" "$RC" 1
  expect_stderr_line '^scenetree: error: .*standard output'
fi
CASE=""

finish
