# scenetree walkthrough: an exercise file or a scene file in, frames, PDF,
# trace and index.html out; --png, --mode, --mailbox, --ray, --lang.
# bash walkthrough.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

SCENE=$SRC/exercises/scenes/sd1.json
TREE=$SRC/exercises/trees/kd1.json
EXERCISE=$SRC/exercises/KD1.json

# expect_walkthrough DIR STEPS PNG(yes|no) [LANG]: every file of a walkthrough.
expect_walkthrough() {
  local dir=$1 steps=$2 png=$3 i last
  expect_file "$dir/index.html" 500
  expect_pdf_pages "$dir/walkthrough.pdf" "$steps"
  expect_json "$dir/trace.json"
  expect_json_value "$dir: steps in trace.json" "$dir/trace.json" 'len(d["steps"])' "$steps"
  # numbered from 1, as the frames' headers ("Step 1 / N") and the PDF's pages
  for ((i = 1; i <= steps; i++)); do
    expect_svg "$dir/frames/$(printf 'step-%02d' "$i").svg"
    if [ "$png" = yes ]; then expect_png "$dir/frames/$(printf 'step-%02d' "$i").png"; fi
  done
  expect_no_file "$dir/frames/step-00.svg"
  last=$(printf 'step-%02d' $((steps + 1)))
  expect_no_file "$dir/frames/$last.svg"
  if [ "$png" = yes ]; then
    expect_eq "$dir: files in frames/" "$(ls "$dir/frames" | wc -l)" $((2 * steps))
  else
    expect_eq "$dir: files in frames/ (no PNG without --png)" "$(ls "$dir/frames" | wc -l)" "$steps"
  fi
  expect_player "$dir" "${4:-en}"
}

# --- an exercise file (its scene and tree are paths relative to it) -----------------
expect_exit 0 "$ST" walkthrough "$EXERCISE" -o "$TMP/kd1"
expect_stderr_line '^walkthrough: 7 steps -> .*kd1/index\.html'
check "stdout is empty" test ! -s "$OUT"
expect_walkthrough "$TMP/kd1" 7 no
expect_json_value "the exercise's mode (lecture)" "$TMP/kd1/trace.json" 'd["mode"]' "lecture"
expect_json_value "KD1's result" "$TMP/kd1/trace.json" '[d["result"]["object"], d["result"]["t"]]' '["C", 11.4]'
check "index.html title is the exercise's" grep -q '<title>KD1: kD-tree: simulate the traversal of a ray</title>' "$TMP/kd1/index.html"

# a copy in another folder, run from there with relative paths
mkdir -p "$TMP/copy/scenes" "$TMP/copy/trees"
cp "$EXERCISE" "$TMP/copy/"
cp "$SCENE" "$TMP/copy/scenes/"
cp "$TREE" "$TMP/copy/trees/"
cd "$TMP/copy" || exit 1
expect_exit 0 "$ST" walkthrough KD1.json -o out --png
cd - >/dev/null || exit 1
expect_walkthrough "$TMP/copy/out" 7 yes
check "same trace from the copy" cmp -s "$TMP/copy/out/trace.json" "$TMP/kd1/trace.json"

# the command line wins over the exercise's params
expect_exit 0 "$ST" walkthrough "$EXERCISE" -o "$TMP/kd1-exact" --mode exact --mailbox
expect_walkthrough "$TMP/kd1-exact" 9 no
expect_json_value "--mode exact --mailbox" "$TMP/kd1-exact/trace.json" \
  '[d["mode"], d["mailbox"], d["stats"]["mailbox_skips"]]' '["exact", true, 1]'
expect_exit 0 "$ST" walkthrough "$EXERCISE" -o "$TMP/kd1-ray" --ray 1,9,1,-0.4
expect_json_value "--ray on an exercise" "$TMP/kd1-ray/trace.json" '[d["ray"]["origin"], d["result"]["object"]]' '[[1, 9], "B"]'

# --lang cs
expect_exit 0 "$ST" walkthrough "$EXERCISE" -o "$TMP/kd1-cs" --lang cs
expect_walkthrough "$TMP/kd1-cs" 7 no cs
check "--lang cs: Czech title" grep -q '<title>KD1: kD-strom: simulace průchodu paprsku</title>' "$TMP/kd1-cs/index.html"
pdftotext "$TMP/kd1-cs/walkthrough.pdf" "$TMP/cs.txt" 2>/dev/null
check "--lang cs: Czech PDF" grep -q 'Krok 1 / 7' "$TMP/cs.txt"

# --- a scene file -------------------------------------------------------------------------
expect_exit 0 "$ST" walkthrough "$SCENE" --tree "$TREE" -o "$TMP/scene" --png
expect_stderr_line '^walkthrough: 9 steps -> '
expect_walkthrough "$TMP/scene" 9 yes
expect_json_value "scene input: exact mode by default" "$TMP/scene/trace.json" 'd["mode"]' "exact"
check "scene input: the scene's name as title" grep -q '<title>sd1</title>' "$TMP/scene/index.html"
expect_exit 0 "$ST" walkthrough "$SCENE" --tree "$TREE" -o "$TMP/scene-lecture" --mode lecture
expect_walkthrough "$TMP/scene-lecture" 7 no
check "scene + tree in lecture mode = the exercise" cmp -s "$TMP/scene-lecture/trace.json" "$TMP/kd1/trace.json"
# built, not given
expect_exit 0 "$ST" walkthrough "$SCENE" --structure kdtree --split sah -o "$TMP/sah" --ray 1,9,1,-0.4
expect_json_value "built with sah: a valid trace" "$TMP/sah/trace.json" 'd["format"]' "scenetree/trace@1"
steps=$(json_get "$TMP/sah/trace.json" 'len(d["steps"])')
expect_pdf_pages "$TMP/sah/walkthrough.pdf" "$steps"
# again into the same folder: overwritten, not appended
expect_exit 0 "$ST" walkthrough "$SCENE" --tree "$TREE" -o "$TMP/scene" --mode lecture
expect_pdf_pages "$TMP/scene/walkthrough.pdf" 7
expect_json_value "rewritten trace" "$TMP/scene/trace.json" 'len(d["steps"])' 7

# --- wrong command lines and inputs ---------------------------------------------------------
expect_error 2 '--output|-o' "$ST" walkthrough "$EXERCISE"
expect_error 2 'INPUT' "$ST" walkthrough -o "$TMP/none"
expect_no_file "$TMP/none"
expect_error 2 'kd1\.json: /format: .*scene@1' "$ST" walkthrough "$TREE" -o "$TMP/none"
expect_error 2 'sd1\.json: /rays: ' "$ST" walkthrough "$SCENE" --ray 3 -o "$TMP/none"
expect_no_file "$TMP/none"
expect_error 2 '--mode' "$ST" walkthrough "$EXERCISE" --mode fast -o "$TMP/none"
expect_error 1 '/proc/no' "$ST" walkthrough "$EXERCISE" -o /proc/no/kd1
touch "$TMP/a-file"
expect_error 1 'a-file' "$ST" walkthrough "$EXERCISE" -o "$TMP/a-file"

finish
