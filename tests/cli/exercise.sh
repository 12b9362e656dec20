# scenetree exercise: list the built-in exercises, solve each in JSON and in
# the text notation, wrong exercises.
# bash exercise.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

expect_exit 0 "$ST" exercise list
expect_stderr_empty
for id in SD1 SD2 KD1 KD2 QT1 BV1 BV2 BSP1 BP1 QP1; do
  expect_stdout_match "^$id	"
done
expect_stdout_match '^SD1	quadtree-build\+kdtree-build	'

for id in SD1 KD1 KD2; do
  CASE=$id
  expect_exit 0 "$ST" exercise solve "$id" -o "$TMP/$id.json"
  expect_json "$TMP/$id.json"
  expect_json_value "format" "$TMP/$id.json" 'd["format"]' "scenetree/submission@1"
  expect_json_value "exercise" "$TMP/$id.json" 'd["exercise"]' "$id"
  expect_exit 0 "$ST" exercise solve "$id" --text
  expect_stdout_match "^exercise $id$"
done
CASE=""
expect_json_value "KD1: the lecture's walk" "$TMP/KD1.json" \
  '[[s["node"], s.get("case")] for s in d["steps"]]' \
  '[["1", "both"], ["A", null], ["2", "far"], ["3", "both"], ["C", null]]'
expect_json_value "KD1: the result" "$TMP/KD1.json" 'd["result"]' "C"
expect_json_value "SD1: two trees" "$TMP/SD1.json" '[t["structure"] for t in d["trees"]]' '["quadtree", "kdtree"]'
# KD2 needs every case of step 6.
expect_json_value "KD2: cases 6.1-6.3" "$TMP/KD2.json" \
  'sorted(set(s["case"] for s in d["steps"] if "case" in s))' '["both", "far", "near"]'

# A path works as well as an id.
expect_exit 0 "$ST" exercise solve "$SRC/exercises/KD1.json"
expect_stdout_match '"format": "scenetree/submission@1"'

expect_error 2 'KD9: no built-in exercise' "$ST" exercise solve KD9
expect_error 2 'missing\.json: cannot read file' "$ST" exercise solve "$TMP/missing.json"
expect_error 2 '' "$ST" exercise
expect_error 2 '' "$ST" exercise frobnicate
finish
