# scenetree trace: the KD1 table, the trace file in both modes, --ray,
# --mailbox, and wrong rays.
# bash trace.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

SCENE=$SRC/exercises/scenes/sd1.json
TREE=$SRC/exercises/trees/kd1.json

# --- --text: the lecture's steps of KD1 -----------------------------------------
expect_exit 0 "$ST" trace "$SCENE" --tree "$TREE" --mode lecture --text
expect_stderr_empty
cp "$OUT" "$TMP/kd1.txt"
check "--text prints no JSON" bash -c '! grep -q "scenetree/trace@1" "$1"' _ "$TMP/kd1.txt"
expect_stdout_match '^step +action +node +t_N +t_F +t_P +case +pushed +stack +tested$'
# The rows: step, action, node label, then the case and the stack.
row() { awk -v n="$1" '$1 == n' "$TMP/kd1.txt"; }
expect_eq "step rows" "$(grep -cE '^[0-9]+ ' "$TMP/kd1.txt")" 7
# Numbered from 1, as the frames ("Step 1 / 7" is the start).
expect_eq "step 1" "$(row 1 | awk '{print $2, $9}')" "start [1]"
expect_eq "step 2: node 1, 6.3 both" "$(row 2 | awk '{print $2, $3, $4, $5, $6, $7}')" "inner 1 0.00 15.50 4.50 both"
check "step 2: pushes 2 then A, stack [2 A]" bash -c 'grep -qE "^2 .*both +\[2 A\] +\[2 A\]" "$1"' _ "$TMP/kd1.txt"
expect_eq "step 3: leaf A misses" "$(row 3 | awk '{print $2, $3, $NF}')" "leaf A A:miss"
expect_eq "step 4: node 2, 6.2 far" "$(row 4 | awk '{print $2, $3, $6, $7}')" "inner 2 4.00 far"
check "step 4: stack [3]" bash -c 'grep -qE "^4 .*far +\[3\] +\[3\]" "$1"' _ "$TMP/kd1.txt"
expect_eq "step 5: node 3, 6.3 both" "$(row 5 | awk '{print $2, $3, $6, $7}')" "inner 3 10.50 both"
check "step 5: stack [4 C]" bash -c 'grep -qE "^5 .*both +\[4 C\] +\[4 C\]" "$1"' _ "$TMP/kd1.txt"
check "step 6: leaf C hit at 11.40, accepted" bash -c 'grep -qE "^6 +leaf +C .*C@11\.40 +=> accepted C$" "$1"' _ "$TMP/kd1.txt"
expect_eq "step 7: done" "$(row 7 | awk '{print $2}')" "done"
expect_eq "no step 0" "$(row 0)" ""
expect_stdout_match '^result: C t=11\.40 \(11\.90, 2\.30\)$'

expect_exit 0 "$ST" trace "$SCENE" --tree "$TREE" --mode lecture --text --lang cs
expect_stdout_match '^krok +akce +uzel'
expect_stdout_match '^výsledek: C t=11,40'

# --- the trace file, lecture mode --------------------------------------------------
expect_exit 0 "$ST" trace "$SCENE" --tree "$TREE" --mode lecture
expect_stderr_empty
cp "$OUT" "$TMP/lecture.json"
expect_json "$TMP/lecture.json"
L=$TMP/lecture.json
expect_json_value "format" "$L" 'd["format"]' "scenetree/trace@1"
expect_json_value "mode, mailbox" "$L" '[d["mode"], d["mailbox"]]' '["lecture", false]'
expect_json_value "lecture: 7 steps" "$L" 'len(d["steps"])' 7
expect_json_value "indices" "$L" '[s["index"] for s in d["steps"]]' '[0, 1, 2, 3, 4, 5, 6]'
expect_json_value "actions" "$L" '" ".join(s["action"] for s in d["steps"])' "start inner leaf inner inner leaf done"
expect_json_value "labels" "$L" '[s.get("label") for s in d["steps"]]' '[null, "1", "A", "2", "3", "C", null]'
expect_json_value "cases" "$L" '[s["case"] for s in d["steps"] if s["action"] == "inner"]' '["both", "far", "both"]'
expect_json_value "start: the root on the stack" "$L" 'd["steps"][0]["stack"]' '[0]'
expect_json_value "6.3 pushes far then near" "$L" '[d["steps"][1]["pushed"], d["steps"][1]["stack"]]' '[[2, 1], [2, 1]]'
expect_json_value "t_split of the root" "$L" 'd["steps"][1]["t_split"]' 4.5
expect_json_value "leaf C accepted in lecture mode" "$L" 'd["steps"][5]["accepted"]' "C"
expect_json_value "the hit lies outside leaf C's cell" "$L" 'd["steps"][5]["hit_outside_cell"]' true
expect_json_value "result" "$L" 'd["result"]' '{"hit": true, "object": "C", "point": [11.9, 2.3], "t": 11.4}'
expect_json_value "stats" "$L" 'd["stats"]' '{"inner_visited": 3, "leaves_visited": 2, "mailbox_skips": 0, "object_tests": 2}'
expect_json_value "embeds scene, tree and ray" "$L" \
  '[d["scene"]["format"], d["tree"]["format"], d["ray"]]' \
  '["scenetree/scene@1", "scenetree/tree@1", {"direction": [1, -0.5], "origin": [0.5, 8]}]'
expect_json_value "every step has en and cs captions" "$L" \
  'all(s["caption"]["en"] and s["caption"]["cs"] for s in d["steps"])' true

# the same through -o: nothing on stdout, the same file
expect_exit 0 "$ST" trace "$SCENE" --tree "$TREE" --mode lecture -o "$TMP/lecture-o.json"
check "-o: stdout is empty" test ! -s "$OUT"
check "-o writes what stdout shows" cmp -s "$TMP/lecture-o.json" "$L"
# -o and --text together: the file and the table
expect_exit 0 "$ST" trace "$SCENE" --tree "$TREE" --mode lecture -o "$TMP/lecture-t.json" --text
check "-o --text: the table on stdout" cmp -s "$OUT" "$TMP/kd1.txt"
check "-o --text: the file" cmp -s "$TMP/lecture-t.json" "$L"

# --- exact mode (the default): the true closest hit ----------------------------------
expect_exit 0 "$ST" trace "$SCENE" --tree "$TREE"
cp "$OUT" "$TMP/exact.json"
X=$TMP/exact.json
expect_json_value "default mode is exact" "$X" 'd["mode"]' "exact"
expect_json_value "exact: 9 steps" "$X" 'len(d["steps"])' 9
expect_json_value "exact: leaf C's hit is not accepted in its cell" "$X" 'd["steps"][5]["accepted"]' null
expect_json_value "exact result" "$X" '[d["result"]["object"], d["result"]["t"]]' '["C", 11.4]'
expect_json_value "exact: C tested twice without mailbox" "$X" \
  '[t["object"] for s in d["steps"] for t in s.get("tested", [])]' '["A", "C", "C"]'
expect_json_value "exact stats" "$X" 'd["stats"]["mailbox_skips"]' 0
expect_exit 0 "$ST" trace "$SCENE" --tree "$TREE" --mode exact --ray 0
check "--mode exact --ray 0 = the defaults" cmp -s "$OUT" "$X"

# --- --mailbox ----------------------------------------------------------------------
expect_exit 0 "$ST" trace "$SCENE" --tree "$TREE" --mode exact --mailbox -o "$TMP/mb.json"
M=$TMP/mb.json
expect_json_value "mailbox on" "$M" 'd["mailbox"]' true
expect_json_value "mailbox_skips 1" "$M" 'd["stats"]["mailbox_skips"]' 1
expect_json_value "mailbox: one test fewer" "$M" 'd["stats"]["object_tests"]' 2
expect_json_value "the second test of C is cached" "$M" \
  '[t.get("cached", False) for s in d["steps"] for t in s.get("tested", []) if t["object"] == "C"]' '[false, true]'
expect_json_value "mailbox: same result" "$M" 'd["result"]["object"]' "C"

# --- --ray ox,oy,dx,dy ------------------------------------------------------------------
expect_exit 0 "$ST" trace "$SCENE" --tree "$TREE" --ray 1,9,1,-0.4 -o "$TMP/ray.json"
R=$TMP/ray.json
expect_json_value "the ray given" "$R" 'd["ray"]' '{"direction": [1, -0.4], "origin": [1, 9]}'
expect_json_value "it hits B at t=11.5" "$R" '[d["result"]["object"], d["result"]["t"]]' '["B", 11.5]'
expect_json_value "first step: the root on the stack" "$R" 'd["steps"][0]["stack"]' '[0]'
expect_exit 0 "$ST" trace "$SCENE" --tree "$TREE" --ray 1,9,1,-0.4 --text
expect_stdout_match '^result: B t=11\.50'
# a ray that misses the scene's bounds: the start step has an empty stack
expect_exit 0 "$ST" trace "$SCENE" --tree "$TREE" --ray -5,-5,-1,0 -o "$TMP/miss.json"
expect_json_value "a ray outside: start with an empty stack, then done" "$TMP/miss.json" \
  '[[s["action"], s.get("stack")] for s in d["steps"]]' '[["start", []], ["done", []]]'
expect_json_value "a ray outside: no hit" "$TMP/miss.json" 'd["result"]["hit"]' false

# --- a built structure instead of --tree ----------------------------------------------------
for split in midpoint median sah; do
  expect_exit 0 "$ST" trace "$SCENE" --structure kdtree --split "$split" --max-depth 4 -o "$TMP/b-$split.json"
  expect_json_value "--split $split: the closest hit" "$TMP/b-$split.json" 'd["result"]["object"]' "C"
done

# --- wrong rays --------------------------------------------------------------------------
expect_error 2 'sd1\.json: /rays: .*ray' "$ST" trace "$SCENE" --tree "$TREE" --ray 5
expect_error 2 'sd1\.json: /rays: ' "$ST" trace "$SCENE" --tree "$TREE" --ray 1
expect_error 2 '^scenetree: error: --ray: ' "$ST" trace "$SCENE" --tree "$TREE" --ray abc
expect_error 2 '^scenetree: error: --ray: ' "$ST" trace "$SCENE" --tree "$TREE" --ray -1
expect_error 2 '^scenetree: error: --ray: .*four' "$ST" trace "$SCENE" --tree "$TREE" --ray 1,2,3
expect_error 2 '^scenetree: error: --ray: .*four' "$ST" trace "$SCENE" --tree "$TREE" --ray 1,2,3,4,5
expect_error 2 '^scenetree: error: --ray: .*zero' "$ST" trace "$SCENE" --tree "$TREE" --ray 1,2,0,0
expect_error 2 '^scenetree: error: --ray: .*"nan"' "$ST" trace "$SCENE" --tree "$TREE" --ray 1,2,nan,1
expect_error 2 '^scenetree: error: --ray: .*"inf"' "$ST" trace "$SCENE" --tree "$TREE" --ray 1,2,inf,1
expect_error 2 '^scenetree: error: --ray: .*"1e999"' "$ST" trace "$SCENE" --tree "$TREE" --ray 1e999,2,1,1
expect_error 2 '^scenetree: error: --ray: ' "$ST" trace "$SCENE" --tree "$TREE" --ray 0,5,1e300,1e300
expect_error 2 '^scenetree: error: --ray: ' "$ST" trace "$SCENE" --tree "$TREE" --ray 0,5,1e-320,0
expect_error 2 '^scenetree: error: --ray: ' "$ST" trace "$SCENE" --tree "$TREE" --ray 1,,2,3
expect_error 2 '--mode' "$ST" trace "$SCENE" --tree "$TREE" --mode fast
expect_error 2 'kd1\.json: /format: .*scene@1' "$ST" trace "$TREE" --tree "$TREE"
expect_error 2 'sd1\.json: /format: .*tree@1' "$ST" trace "$SCENE" --tree "$SCENE"
expect_error 1 '/proc/no/trace\.json' "$ST" trace "$SCENE" --tree "$TREE" -o /proc/no/trace.json

finish
