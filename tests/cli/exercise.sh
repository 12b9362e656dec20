# scenetree exercise: list the built-in exercises, solve each in JSON and in
# the text notation, wrong exercises.
# bash exercise.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

expect_exit 0 "$ST" exercise list
expect_stderr_empty
for id in SD1 SD2 KD1 KD2 QT1 BV1 BV2 BT1 BSP1 BP1 QP1 BVC1 CH1; do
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

# ------------------------------------------------------------ task sheets
# A PDF: the task, then one page per graded part (SD1: quadtree and kD-tree).
for id in KD1 QT1 SD1 BV1 BV2 BT1 BSP1 BVC1 CH1; do
  CASE=$id
  expect_exit 0 "$ST" exercise sheet "$id" -o "$TMP/sheet-$id.pdf"
  expect_stdout_match "sheet-$id\.pdf$"
done
CASE=""
expect_pdf_pages "$TMP/sheet-KD1.pdf" 2
expect_pdf_pages "$TMP/sheet-SD1.pdf" 3
# PNG and SVG: the solution beside the task.
expect_exit 0 "$ST" exercise sheet KD1 --lang cs -o "$TMP/kd1-cs.png"
expect_png "$TMP/kd1-cs.png"
expect_png "$TMP/kd1-cs-solution.png"
expect_exit 0 "$ST" exercise sheet SD1 -o "$TMP/sd1.svg"
expect_svg "$TMP/sd1.svg"
expect_svg "$TMP/sd1-solution.svg"
expect_svg "$TMP/sd1-solution-2.svg"
# The task page holds the task text in the chosen language; the answer
# only on the solution page.
expect_exit 0 "$ST" exercise sheet KD2 --lang cs -o "$TMP/kd2.svg"
expect_file "$TMP/kd2-solution.svg"
expect_error 2 'task\.gif' "$ST" exercise sheet KD1 -o "$TMP/task.gif"
expect_error 2 '' "$ST" exercise sheet KD1
expect_error 2 'KD9: no built-in exercise' "$ST" exercise sheet KD9 -o "$TMP/x.pdf"
expect_error 1 'cannot write' "$ST" exercise sheet KD1 -o "$TMP/no/such/dir/x.pdf"

# --------------------------------------------------------------- variants
for id in KD1 KD2 QT1 SD1 BVC1 CH1; do
  CASE=$id
  expect_exit 0 "$ST" exercise variants "$id" --count 3 --seed 7 -o "$TMP/va-$id"
  expect_exit 0 "$ST" exercise variants "$id" --count 3 --seed 7 -o "$TMP/vb-$id"
  for n in 01 02 03; do
    v=$id-v$n
    for f in "$v.json" "$v-solution.json" "$v-solution.txt" "$v-sheet.pdf"; do
      expect_file "$TMP/va-$id/$f"
    done
    # The same seed: byte-identical files (the PDF's date is fixed).
    for f in "$v.json" "$v-solution.json" "$v-solution.txt" "$v-sheet.pdf"; do
      if cmp -s "$TMP/va-$id/$f" "$TMP/vb-$id/$f"; then pass; else fail "$f differs between two runs"; fi
    done
    expect_json_value "id and title" "$TMP/va-$id/$v.json" \
      '[d["id"], "variant " + str(int("'$n'")) in d["title"]["en"], "varianta" in d["title"]["cs"]]' \
      "[\"$v\", true, true]"
    # Self-contained: the scene inline.
    expect_json_value "scene inline" "$TMP/va-$id/$v.json" 'd["scene"]["format"]' "scenetree/scene@1"
    # Solvable: solve + grade of the written file give full marks.
    expect_exit 0 "$ST" exercise solve "$TMP/va-$id/$v.json" --text -o "$TMP/va-$id/$v-again.txt"
    expect_exit 0 "$ST" grade "$TMP/va-$id/$v.json" "$TMP/va-$id/$v-solution.json" \
      "$TMP/va-$id/$v-again.txt"
    expect_stdout_match '^reference	([0-9.]+)/\1$'
    expect_stdout_match '^reference-2	([0-9.]+)/\1$'
    expect_pdf_pages "$TMP/va-$id/$v-sheet.pdf" "$(json_get "$TMP/va-$id/$v.json" '1 + 1 + len(d.get("parts", []))')"
  done
done
CASE=""
# The cases 6.1-6.3 the original needs are in every variant's reference.
"$ST" exercise solve KD2 -o "$TMP/kd2-ref.json" 2>/dev/null
for n in 01 02 03; do
  expect_json_value "KD2-v$n: cases contained" "$TMP/va-KD2/KD2-v$n-solution.json" \
    'set(s["case"] for s in __import__("json").load(open("'"$TMP/kd2-ref.json"'"))["steps"] if "case" in s) <= set(s["case"] for s in d["steps"] if "case" in s)' true
done
# A different seed gives different scenes.
expect_exit 0 "$ST" exercise variants KD1 --count 3 --seed 8 -o "$TMP/vc-KD1"
for n in 01 02 03; do
  expect_json_value "seed 8 differs from seed 7" "$TMP/vc-KD1/KD1-v$n.json" \
    'd["scene"]["objects"] != __import__("json").load(open("'"$TMP/va-KD1/KD1-v$n.json"'"))["scene"]["objects"]' true
done
# The variants of one run differ from each other.
expect_json_value "three different scenes" "$TMP/va-KD1/KD1-v01.json" \
  'len(set(__import__("json").dumps(__import__("json").load(open("'"$TMP/va-KD1"'/KD1-v0%d.json" % i))["scene"]["objects"]) for i in (1, 2, 3)))' 3
for bad in 0 100 -1 x 1.5 ""; do
  expect_error 2 '--count' "$ST" exercise variants KD1 --count "$bad" --seed 1 -o "$TMP/bad"
done
for bad in -1 4294967296 seven 1e3; do
  expect_error 2 '--seed' "$ST" exercise variants KD1 --count 1 --seed "$bad" -o "$TMP/bad"
done
expect_no_file "$TMP/bad"
expect_error 2 '' "$ST" exercise variants KD1 --count 2 -o "$TMP/bad"
sed -e 's/"kdtree-traversal"/"grid-traversal"/' -e "s|scenes/kd2.json|$SRC/exercises/scenes/kd2.json|" \
  "$SRC/exercises/KD2.json" >"$TMP/grid.json"
# A kind the grader cannot prepare still gets a sheet (built by its params);
# a kind without a traversal or a build gets one line.
expect_exit 0 "$ST" exercise sheet "$TMP/grid.json" -o "$TMP/grid.pdf"
expect_pdf_pages "$TMP/grid.pdf" 2
sed -e 's/"grid-traversal"/"bvh-point-query"/' "$TMP/grid.json" >"$TMP/point.json"
expect_error 2 'point\.json: a point-query exercise needs its "point"' "$ST" exercise sheet "$TMP/point.json" -o "$TMP/point.pdf"
# A point query's sheet: the point on the task page, the query on the solution page.
expect_exit 0 "$ST" exercise sheet BP1 -o "$TMP/bp1.pdf"
expect_pdf_pages "$TMP/bp1.pdf" 2
expect_error 2 'cannot be graded yet' "$ST" exercise variants "$TMP/grid.json" --count 1 --seed 1 -o "$TMP/bad"

expect_error 2 'KD9: no built-in exercise' "$ST" exercise solve KD9
expect_error 2 'missing\.json: cannot read file' "$ST" exercise solve "$TMP/missing.json"
expect_error 2 '' "$ST" exercise
expect_error 2 '' "$ST" exercise frobnicate

# A build's solution page: bodies cut in its heading for a subdivision, not
# for a bounding-volume hierarchy (which cuts none).
if command -v pdftotext >/dev/null 2>&1; then
  for lang in en cs; do
    CASE="bodies cut, $lang"
    word=$([ $lang = cs ] && echo "protnutá tělesa" || echo "bodies cut")
    expect_exit 0 "$ST" exercise sheet BV1 --lang $lang -o "$TMP/bv1-$lang.pdf"
    check "BV1 (bvh): no \"$word\"" bash -c '! pdftotext "$1" - | grep -q "$2"' _ "$TMP/bv1-$lang.pdf" "$word"
    expect_exit 0 "$ST" exercise sheet SD1 --lang $lang -o "$TMP/sd1-$lang.pdf"
    check "SD1 (quadtree, kd-tree): \"$word: N\"" bash -c 'pdftotext "$1" - | grep -qE "$2: [0-9]"' _ "$TMP/sd1-$lang.pdf" "$word"
  done
  CASE=""
fi
finish
