# scenetree scenegraph check|eval: every shipped graph checks and evaluates;
# the evaluation and trace files; --semantics; hostile input and wrong
# command lines give exit 2 and exactly one error line.
# bash scenegraph.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

GRAPHS=$SRC/exercises/scenegraphs
D=$TMP/graphs
mkdir -p "$D"

# --- check: every shipped graph ---------------------------------------------------
for f in "$GRAPHS"/*.json; do
  CASE="check $(basename "$f")"
  expect_exit 0 "$ST" scenegraph check "$f"
  expect_stderr_empty
  check "one summary line" test "$(wc -l <"$OUT")" -eq 1
  expect_stdout_match '^.*\.json: a valid scene graph: [0-9]+ nodes \([0-9]+ transforms?, [0-9]+ shapes?, [0-9]+ pointers?\), (scoped|sequential) semantics, [0-9]+ drawables?$'
done
CASE=""

# --- the contract's example -------------------------------------------------------
cat >"$D/contract.json" <<'EOF'
{
  "format": "scenetree/scenegraph@1",
  "semantics": "scoped",
  "root": {"type": "group", "id": "room", "children": [
    {"type": "camera", "id": "cam", "view": [0, 0, 20, 12]},
    {"type": "transform", "id": "T1", "translate": [2, 1], "children": [
      {"type": "property", "id": "wood", "texture": "wood", "fill": "#a0522d"},
      {"type": "transform", "id": "T2", "rotate": 90, "children": [
        {"type": "shape", "id": "chair", "rect": [0, 0, 2, 3]}]},
      {"type": "transform", "id": "T3", "translate": [5, 0], "children": [
        {"type": "use", "id": "table", "ref": "chair"}]}]},
    {"type": "light", "id": "lamp", "position": [3, 9], "scope": "subtree"}]}
}
EOF
expect_exit 0 "$ST" scenegraph check "$D/contract.json"
expect_stdout_match 'contract\.json: a valid scene graph: 9 nodes \(3 transforms, 1 shape, 1 pointer\), scoped semantics, 2 drawables$'

# eval to stdout
expect_exit 0 "$ST" scenegraph eval "$D/contract.json"
expect_stderr_empty
cp "$OUT" "$TMP/eval-stdout.json"
expect_json "$TMP/eval-stdout.json"
E=$TMP/eval-stdout.json
expect_json_value "format" "$E" 'd["format"]' "scenetree/evaluation@1"
expect_json_value "chair path" "$E" 'd["drawables"][0]["path"]' '["room", "T1", "T2", "chair"]'
expect_json_value "chair matrix" "$E" 'd["drawables"][0]["matrix"]' '[0, 1, -1, 0, 2, 1]'
expect_json_value "chair appearance" "$E" 'd["drawables"][0]["appearance"]' '{"fill": "#a0522d", "texture": "wood"}'
expect_json_value "chair lights" "$E" 'd["drawables"][0]["lights"]' '["lamp"]'
expect_json_value "table path" "$E" 'd["drawables"][1]["path"]' '["room", "T1", "T3", "table"]'
expect_json_value "table shape" "$E" 'd["drawables"][1]["shape"]' 'chair'
expect_json_value "table matrix" "$E" 'd["drawables"][1]["matrix"]' '[1, 0, 0, 1, 7, 1]'
expect_json_value "camera" "$E" '[d["camera"]["id"], d["camera"]["matrix"]]' '["cam", [1, 0, 0, 1, 0, 0]]'

# -o and --trace
expect_exit 0 "$ST" scenegraph eval "$D/contract.json" -o "$TMP/eval.json" --trace "$TMP/trace.json"
expect_stderr_empty
check "stdout is empty with -o" test ! -s "$OUT"
check "-o writes what stdout showed" cmp -s "$TMP/eval.json" "$TMP/eval-stdout.json"
expect_json "$TMP/trace.json"
T=$TMP/trace.json
expect_json_value "trace format" "$T" '[d["format"], d["structure"]]' '["scenetree/trace@1", "scenegraph"]'
expect_json_value "one step per node entered and left" "$T" \
  'len(d["steps"]) == 2 * d["result"]["stats"]["nodes_visited"] + 2' 'true'
expect_json_value "first and last" "$T" '[d["steps"][0]["action"], d["steps"][-1]["action"]]' '["start", "done"]'
expect_json_value "every step has both captions" "$T" \
  'all(s["caption"]["en"] and s["caption"]["cs"] for s in d["steps"])' 'true'
expect_json_value "indices" "$T" '[s["index"] for s in d["steps"]] == list(range(len(d["steps"])))' 'true'
expect_json_value "enter T2: the stack of matrices" "$T" \
  '[[t["id"], t["matrix"]] for t in d["steps"][7]["transforms"]]' '[["T1", [1, 0, 0, 1, 2, 1]], ["T2", [0, 1, -1, 0, 0, 0]]]'
expect_json_value "enter T2: the product" "$T" '[d["steps"][7]["matrix"], d["steps"][7]["product"]]' '[[0, 1, -1, 0, 2, 1], "T1\u00b7T2"]'
expect_json_value "the result is the evaluation" "$T" 'd["result"]' "$(json_get "$TMP/eval.json" 'd')"
expect_json_value "the graph is embedded" "$T" 'd["graph"]["root"]["id"]' 'room'

# --trace alone still writes the evaluation to stdout
expect_exit 0 "$ST" scenegraph eval "$D/contract.json" --trace "$TMP/trace2.json"
check "stdout has the evaluation" cmp -s "$OUT" "$TMP/eval-stdout.json"
check "the trace is the same" cmp -s "$TMP/trace.json" "$TMP/trace2.json"

# stdin
expect_exit 0 bash -c '"$1" scenegraph check - <"$2"' _ "$ST" "$D/contract.json"
expect_stdout_match '^<stdin>: a valid scene graph'

# --- the semantics -----------------------------------------------------------------
expect_exit 0 "$ST" scenegraph eval "$GRAPHS/sg4-2.json" -o "$TMP/seq.json"
expect_exit 0 "$ST" scenegraph eval "$GRAPHS/sg4-2.json" --semantics scoped -o "$TMP/scoped.json"
expect_json_value "sequential: red leaks out of T1" "$TMP/seq.json" \
  '[x["appearance"].get("fill") for x in d["drawables"]]' '["red", "red", "blue", "red", "red"]'
expect_json_value "scoped: it does not" "$TMP/scoped.json" \
  '[x["appearance"].get("fill") for x in d["drawables"]]' '["red", null, "blue", null, null]'
expect_json_value "--semantics is recorded" "$TMP/scoped.json" 'd["semantics"]' 'scoped'
expect_json_value "the matrices do not depend on it" "$TMP/scoped.json" \
  '[x["matrix"] for x in d["drawables"]]' "$(json_get "$TMP/seq.json" '[x["matrix"] for x in d["drawables"]]')"

# --- hostile input: exit 2, exactly one error line ---------------------------------
bad() {  # bad NAME REGEX JSON-TEXT: check and eval both reject it
  printf '%s' "$3" >"$D/$1.json"
  CASE="check $1"
  expect_error 2 "$2" "$ST" scenegraph check "$D/$1.json"
  CASE="eval $1"
  expect_error 2 "$2" "$ST" scenegraph eval "$D/$1.json" -o "$TMP/never.json"
  expect_no_file "$TMP/never.json"
  CASE=""
}
G='"format": "scenetree/scenegraph@1"'

expect_error 2 'missing\.json: cannot read file' "$ST" scenegraph check "$D/missing.json"
bad empty 'empty\.json: line 1, column 1: invalid JSON: the file is empty' ''
bad trailing-comma 'line 1, column [0-9]+: invalid JSON: trailing comma' "{$G, \"root\": {\"type\": \"group\",}}"
bad not-object 'not-object\.json: expected an object' '[1, 2]'
bad wrong-format 'wrong-format\.json: /format: expected "scenetree/scenegraph@1", got "scenetree/scene@1"' \
  '{"format": "scenetree/scene@1", "objects": []}'
bad no-root 'missing member "root"' "{$G}"
bad unknown-type '/root/type: unknown node type "grup"' "{$G, \"root\": {\"type\": \"grup\"}}"
bad unknown-member '/root/colour: unknown member "colour"' "{$G, \"root\": {\"type\": \"group\", \"colour\": 1}}"
bad shape-children '/root/children/0/children: a shape has no children' \
  "{$G, \"root\": {\"type\": \"group\", \"children\": [{\"type\": \"shape\", \"rect\": [0,0,1,1], \"children\": []}]}}"
bad ancestor '/root/children/0/children/0/ref: use "u" at r/T/u points to transform "T" at r/T, its own ancestor; the rule: a pointer never points to an ancestor' \
  "{$G, \"root\": {\"type\": \"group\", \"id\": \"r\", \"children\": [{\"type\": \"transform\", \"id\": \"T\", \"children\": [{\"type\": \"use\", \"id\": \"u\", \"ref\": \"T\"}]}]}}"
bad self '/root/children/0/ref: use "u" at r/u points to itself' \
  "{$G, \"root\": {\"type\": \"group\", \"id\": \"r\", \"children\": [{\"type\": \"use\", \"id\": \"u\", \"ref\": \"u\"}]}}"
bad right '/root/children/0/ref: use "u" at r/u points to shape "s" at r/s, which lies to its right' \
  "{$G, \"root\": {\"type\": \"group\", \"id\": \"r\", \"children\": [{\"type\": \"use\", \"id\": \"u\", \"ref\": \"s\"}, {\"type\": \"shape\", \"id\": \"s\", \"rect\": [0,0,1,1]}]}}"
bad unknown-ref '/root/children/0/ref: use at r/0 points to "vase", and no node has that id' \
  "{$G, \"root\": {\"type\": \"group\", \"id\": \"r\", \"children\": [{\"type\": \"use\", \"ref\": \"vase\"}]}}"
bad duplicate '/root/children/1/id: duplicate id "a": shape "a" at r/a and shape "a" at r/a' \
  "{$G, \"root\": {\"type\": \"group\", \"id\": \"r\", \"children\": [{\"type\": \"shape\", \"id\": \"a\", \"rect\": [0,0,1,1]}, {\"type\": \"shape\", \"id\": \"a\", \"rect\": [0,0,1,1]}]}}"
bad duplicate-member '/root/id: duplicate member "id"' "{$G, \"root\": {\"type\": \"group\", \"id\": \"a\", \"id\": \"b\"}}"
bad colour '/root/children/0/fill: not a colour: "bluish"' \
  "{$G, \"root\": {\"type\": \"group\", \"children\": [{\"type\": \"property\", \"fill\": \"bluish\"}]}}"
bad scale-zero '/root/scale: a scale of 0' "{$G, \"root\": {\"type\": \"transform\", \"scale\": 0}}"
bad big-number 'line 1, column [0-9]+: number 1e999 is out of range' "{$G, \"root\": {\"type\": \"transform\", \"rotate\": 1e999}}"
bad nan 'line 1, column [0-9]+: invalid JSON' "{$G, \"root\": {\"type\": \"transform\", \"rotate\": NaN}}"
bad huge-coordinate '/root/translate/0: must be a number between -1e15 and 1e15' \
  "{$G, \"root\": {\"type\": \"transform\", \"translate\": [1e300, 0]}}"
bad newline-in-id '/root/children/0/ref: use at 0/0 points to "a\\nb", and no node' \
  "{$G, \"root\": {\"type\": \"group\", \"children\": [{\"type\": \"use\", \"ref\": \"a\\nb\"}]}}"
bad scope '/root/children/0/scope: unknown scope "room"' \
  "{$G, \"root\": {\"type\": \"group\", \"children\": [{\"type\": \"light\", \"position\": [0, 0], \"scope\": \"room\"}]}}"

# Nesting: JSON deeper than the parser allows, and nodes deeper than a graph may be.
"$PY" - "$D" <<'EOF'
import json, sys
d = sys.argv[1]
node = {"type": "shape", "rect": [0, 0, 1, 1]}
for _ in range(220):
    node = {"type": "group", "children": [node]}
json.dump({"format": "scenetree/scenegraph@1", "root": node}, open(d + "/deep.json", "w"))
open(d + "/deeper.json", "w").write('{"format": "scenetree/scenegraph@1", "root": ' + "[" * 5000 + "]" * 5000 + "}")
# Pointers doubling 60 times: 2^60 drawables if nothing stopped them.
children = [{"type": "shape", "id": "g0", "rect": [0, 0, 1, 1]}]
for k in range(1, 61):
    children.append({"type": "group", "id": "g%d" % k, "children": [
        {"type": "use", "ref": "g%d" % (k - 1)}, {"type": "use", "ref": "g%d" % (k - 1)}]})
json.dump({"format": "scenetree/scenegraph@1", "root": {"type": "group", "children": children}},
          open(d + "/doubling.json", "w"))
# Pointer chains: a flat tree whose evaluation nests 2000 levels.
children = [{"type": "shape", "id": "g0", "rect": [0, 0, 1, 1]}]
for k in range(1, 1001):
    children.append({"type": "group", "id": "g%d" % k, "children": [{"type": "use", "ref": "g%d" % (k - 1)}]})
json.dump({"format": "scenetree/scenegraph@1", "root": {"type": "group", "children": children}},
          open(d + "/chain.json", "w"))
# Scales multiplying beyond the doubles.
node = {"type": "shape", "rect": [0, 0, 1, 1]}
for _ in range(30):
    node = {"type": "transform", "scale": 1e15, "children": [node]}
json.dump({"format": "scenetree/scenegraph@1", "root": node}, open(d + "/overflow.json", "w"))
EOF
CASE=deep
expect_error 2 'deep\.json: /root(/children/0)+: nodes nested deeper than 200 levels' "$ST" scenegraph check "$D/deep.json"
CASE=deeper
expect_error 2 'deeper\.json: line 1, column [0-9]+: arrays and objects nested deeper than 512 levels' "$ST" scenegraph check "$D/deeper.json"
CASE=doubling
RUN_TIMEOUT=30 expect_error 2 'doubling\.json: /root/children/0: the pointers multiply the drawn shapes beyond 100000 ' \
  "$ST" scenegraph eval "$D/doubling.json" -o "$TMP/never.json"
expect_no_file "$TMP/never.json"
RUN_TIMEOUT=30 expect_error 2 'doubling\.json: /root/children/0: the pointers multiply the drawn shapes' \
  "$ST" scenegraph check "$D/doubling.json"
CASE=chain
expect_error 2 'chain\.json: /root/children/[0-9]+(/children/0)?: pointers nest the evaluation deeper than 1000 levels' \
  "$ST" scenegraph eval "$D/chain.json"
CASE=overflow
expect_error 2 'overflow\.json: /root(/children/0)+: the world matrix at transform at .* overflows' \
  "$ST" scenegraph eval "$D/overflow.json"
CASE=""

# --- the text notation that students write --------------------------------------------
# check, eval and render read it as the grader does; its errors give the line.
"$ST" exercise solve SG1 --text >"$D/sg1.txt" 2>/dev/null
check "exercise solve SG1 --text writes the notation" grep -q 'shape' "$D/sg1.txt"
expect_exit 0 "$ST" scenegraph check "$D/sg1.txt"
expect_stdout_match 'shape'
text_summary=$("$ST" scenegraph check "$D/sg1.txt" 2>/dev/null | sed 's/^[^:]*: //')
json_summary=$("$ST" scenegraph check "$GRAPHS/sg1.json" 2>/dev/null | sed 's/^[^:]*: //')
check "the text and the JSON check alike" test -n "$text_summary" -a "$text_summary" = "$json_summary"
expect_exit 0 "$ST" scenegraph eval "$D/sg1.txt" -o "$TMP/sg1-text.json"
check "the text evaluates" test -s "$TMP/sg1-text.json"
expect_exit 0 "$ST" scenegraph render "$D/sg1.txt" -o "$TMP/sg1-text.svg"
printf 'group root\n  shape A rect 0 0 1 1\n  frobnicate B\n' >"$D/bad-notation.txt"
CASE="text with an unknown node type"
expect_error 2 'bad-notation\.txt: line 3, column 3: ' "$ST" scenegraph check "$D/bad-notation.txt"
CASE=""

# --- the command line ---------------------------------------------------------------
expect_error 2 'scenegraph: a command is required: check, eval, render or walkthrough' "$ST" scenegraph
expect_error 2 'frob' "$ST" scenegraph frob "$D/contract.json"
expect_error 2 'GRAPH' "$ST" scenegraph eval
expect_error 2 'semantics' "$ST" scenegraph eval "$D/contract.json" --semantics inventor
expect_error 2 'output: .*empty' "$ST" scenegraph eval "$D/contract.json" -o ''
expect_error 2 'trace: .*empty' "$ST" scenegraph eval "$D/contract.json" --trace ''
expect_error 1 '/proc/x' "$ST" scenegraph eval "$D/contract.json" -o /proc/x/out.json
expect_exit 0 "$ST" scenegraph --help
expect_stdout_match 'check'
expect_stdout_match 'eval'

finish
