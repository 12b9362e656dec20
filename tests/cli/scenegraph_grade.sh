# The scene-graph exercises on the grading machinery: listed, solved, the
# solution graded with full marks (also in Czech and for the LMS reports),
# hand-made wrong and hostile submissions graded with their feedback.
source "$(dirname "$0")/lib.sh"

IDS="SG1 SG1-2 SG1-3 SG2 SG2-2 SG2-3 SG3 SG3-2 SG3-3 SG4 SG4-2"
expect_exit 0 "$ST" exercise list
for id in $IDS; do
  expect_stdout_match "^$id	scenegraph-"
done

for id in $IDS; do
  CASE=$id
  expect_exit 0 "$ST" exercise solve "$id" -o "$TMP/$id.json"
  expect_json "$TMP/$id.json"
  expect_exit 0 "$ST" grade "$id" "$TMP/$id.json" -o "$TMP/g-$id" --csv "$TMP/$id.csv"
  expect_stdout_match "^reference	10/10$"
  # The exercise file given by path grades the same.
  expect_exit 0 "$ST" grade "$SRC/exercises/$id.json" "$TMP/$id.json"
  expect_stdout_match "10/10"
done
CASE=""
expect_file "$TMP/g-SG1/reference/feedback.txt"
check "SG1's feedback says right" grep -q 'Right: the graph evaluates' "$TMP/g-SG1/reference/feedback.txt"

# A bare scene-graph file is a submission too.
expect_exit 0 "$ST" grade SG1 "$SRC/exercises/scenegraphs/sg1.json"
expect_stdout_match '10/10'
# SG1's table for SG3: right shapes, but no pointer.
expect_exit 0 "$ST" grade SG3 "$SRC/exercises/scenegraphs/sg1.json" -o "$TMP/g3"
expect_stdout_match '7/10'
check "SG3's feedback names the missing pointers" grep -q 'no pointer (use)' "$TMP"/g3/*/feedback.txt
# A leg moved: the leg is named, in Czech too.
"$PY" - "$TMP/SG1.json" "$TMP/moved.json" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["student"] = "xnovak01"
d["graph"]["root"]["children"][2]["translate"] = [2.8, 0]
json.dump(d, open(sys.argv[2], "w"))
PYEOF
expect_exit 0 "$ST" grade SG1 "$TMP/moved.json" -o "$TMP/gm" --lang cs
expect_stdout_match '^xnovak01	8/10$'
check "the Czech feedback names leg-2" grep -q 'vzorové řešení kreslí leg-2' "$TMP/gm/xnovak01/feedback.txt"
expect_json_value "grade.json score" "$TMP/gm/xnovak01/grade.json" 'd["score"]' 8
# The evaluation order with two steps swapped.
"$PY" - "$TMP/SG4.json" "$TMP/swapped.json" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["order"][3], d["order"][4] = d["order"][4], d["order"][3]
json.dump(d, open(sys.argv[2], "w"))
PYEOF
expect_exit 0 "$ST" grade SG4 "$TMP/swapped.json" -o "$TMP/gs"
check "the first difference is step 5 (step 1 is the start)" grep -q 'Step 5: expected enter grey, got leave grey' "$TMP"/gs/*/feedback.txt
# A pointer to the right, a cycle and a hostile graph: 0 points, the rule named.
printf '{"format": "scenetree/scenegraph@1", "root": {"type": "group", "children": [{"type": "use", "ref": "s"}, {"type": "shape", "id": "s", "rect": [0,0,1,1]}]}}' >"$TMP/right.json"
expect_exit 0 "$ST" grade SG3 "$TMP/right.json" -o "$TMP/gr"
expect_stdout_match '0/10'
check "the pointer rule is named" grep -q 'lies to its right; the rule' "$TMP"/gr/*/feedback.txt
"$PY" - "$TMP/doubling.json" <<'PYEOF'
import json, sys
children = [{"type": "group", "id": "g0", "children": [{"type": "shape", "rect": [0, 0, 1, 1]}]}]
for k in range(1, 40):
    children.append({"type": "group", "id": "g%d" % k,
                     "children": [{"type": "use", "ref": "g%d" % (k - 1)}, {"type": "use", "ref": "g%d" % (k - 1)}]})
json.dump({"format": "scenetree/scenegraph@1", "root": {"type": "group", "children": children}},
          open(sys.argv[1], "w"))
PYEOF
RUN_TIMEOUT=30 expect_exit 0 "$ST" grade SG3 "$TMP/doubling.json" -o "$TMP/gd"
expect_stdout_match '0/10'
check "the limit is named" grep -q 'cannot be evaluated: .*multiply the drawn shapes' "$TMP"/gd/*/feedback.txt
printf '{"format": "scenetree/submission@1", "order": [{"enter": "root", "leave": "x"}]}' >"$TMP/both.json"
expect_exit 0 "$ST" grade SG4 "$TMP/both.json" -o "$TMP/gb"
check "a broken step is pointed at" grep -q 'both.json: /order/0: a step has either' "$TMP"/gb/*/feedback.txt
printf '{"format": "scenetree/submission@1", "graph": {"format": "scenetree/scenegraph@1", "root": {"type": "shape", "rect": [0, 0, 1]}}}' >"$TMP/badrect.json"
expect_exit 0 "$ST" grade SG1 "$TMP/badrect.json" -o "$TMP/gbr"
check "a broken value is pointed at in the graph" grep -q 'badrect.json: /graph/root/rect' "$TMP"/gbr/*/feedback.txt

# The text notation: every reference written as text grades 10/10; a broken
# line scores 0 and the feedback names its line and column.
for id in $IDS; do
  CASE="$id text"
  expect_exit 0 "$ST" exercise solve "$id" --text -o "$TMP/$id.txt"
  check "$id's text is no JSON" grep -qv '^{' "$TMP/$id.txt"
  expect_exit 0 "$ST" grade "$id" "$TMP/$id.txt" -o "$TMP/gt-$id"
  expect_stdout_match "^reference	10/10$"
done
CASE=""
sed 's/rect 0 0 8 0.5/rect 0 0 8 zero/' "$TMP/SG1.txt" >"$TMP/broken.txt"
expect_exit 0 "$ST" grade SG1 "$TMP/broken.txt" -o "$TMP/gbt"
expect_stdout_match '0/10'
check "the broken line is named" grep -q 'broken.txt: line 7, column 28: expected a number' \
  "$TMP"/gbt/*/feedback.txt
printf 'exercise SG4\nenter root | - | fill - | lights sun\nleave root |\tfill\n' >"$TMP/badorder.txt"
expect_exit 0 "$ST" grade SG4 "$TMP/badorder.txt" -o "$TMP/gbo"
expect_stdout_match '0/10'
check "the broken step is named" grep -q 'badorder.txt: line 3, column 14: "fill" takes one value' \
  "$TMP"/gbo/*/feedback.txt
printf 'exercise SG1\ngroup g\n\tshape s rect 0 0 1 1\n' >"$TMP/tab.txt"
expect_exit 0 "$ST" grade SG1 "$TMP/tab.txt" -o "$TMP/gtab"
check "a tab is refused" grep -q 'tab.txt: line 3, column 1: a tab in the indentation' "$TMP"/gtab/*/feedback.txt

# Wrong exercises and commands.
expect_error 2 'scenegraph walkthrough' "$ST" walkthrough "$SRC/exercises/SG1.json" -o "$TMP/never"
"$PY" - "$SRC/exercises/SG1.json" "$TMP/ex-bad.json" "$TMP/ex-scene.json" <<'PYEOF'
import json, os, sys
d = json.load(open(sys.argv[1]))
d["graph"] = os.path.join(os.path.dirname(sys.argv[1]), d["graph"])
d["rubric"] = {"geometry": 5, "appearance": 4}
json.dump(d, open(sys.argv[2], "w"))
d.pop("rubric")
d["scene"] = "scenes/sd1.json"
json.dump(d, open(sys.argv[3], "w"))
PYEOF
expect_error 2 'ex-bad\.json: /rubric: the weights add up to 9, the exercise has 10 points' \
  "$ST" grade "$TMP/ex-bad.json" "$TMP/SG1.json"
expect_error 2 'ex-scene\.json: /scene: a scene-graph exercise has a "graph", no scene' \
  "$ST" grade "$TMP/ex-scene.json" "$TMP/SG1.json"

# --- variants are not made of scene-graph exercises: one clear line, no folder ---------------
expect_error 2 '/kind: variants are made of spatial and bounding-volume exercises; SG1 is a scene-graph exercise' \
  "$ST" exercise variants SG1 --count 2 --seed 1 -o "$TMP/sg1-variants"
expect_no_file "$TMP/sg1-variants"

finish
