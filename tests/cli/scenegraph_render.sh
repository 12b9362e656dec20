# scenetree scenegraph render|walkthrough, and scenetree render of a
# scene-graph trace: every view and format, one PDF page per evaluation
# step, the frames of --frames, the player page in both languages, errors.
source "$(dirname "$0")/lib.sh"

SG=$SRC/exercises/scenegraphs
G=$SG/sg4.json

# --- figures without steps -------------------------------------------------------------
for view in overview scene graph; do
  for ext in svg png pdf; do
    CASE="$view.$ext"
    expect_exit 0 "$ST" scenegraph render "$G" --view $view -o "$TMP/$view.$ext"
  done
  expect_svg "$TMP/$view.svg"
  expect_png "$TMP/$view.png"
  expect_pdf_pages "$TMP/$view.pdf" 1
done
CASE=""
check "the three views differ" bash -c '! cmp -s "$1" "$2" && ! cmp -s "$2" "$3"' _ \
  "$TMP/overview.svg" "$TMP/scene.svg" "$TMP/graph.svg"
check "overview.svg is well-formed XML" "$PY" -c 'import sys, xml.dom.minidom as m; m.parse(sys.argv[1])' "$TMP/overview.svg"

# --- steps ---------------------------------------------------------------------------------
expect_exit 0 "$ST" scenegraph eval "$G" --trace "$TMP/trace.json" -o "$TMP/eval.json"
STEPS=$(json_get "$TMP/trace.json" 'len(d["steps"])')
expect_exit 0 "$ST" scenegraph render "$G" --frames -o "$TMP/all.pdf"
expect_pdf_pages "$TMP/all.pdf" "$STEPS"
expect_exit 0 "$ST" scenegraph render "$G" --step 3 -o "$TMP/s3.png"
expect_png "$TMP/s3.png"
expect_exit 0 "$ST" scenegraph render "$G" --step 4 -o "$TMP/s4.png"
check "--step 3 and --step 4 differ" bash -c '! cmp -s "$1" "$2"' _ "$TMP/s3.png" "$TMP/s4.png"
expect_exit 0 "$ST" scenegraph render "$G" --step 3 --lang cs -o "$TMP/s3cs.svg"
expect_exit 0 "$ST" scenegraph render "$G" --step 3 -o "$TMP/s3en.svg"
check "Czech and English frames differ" bash -c '! cmp -s "$1" "$2"' _ "$TMP/s3cs.svg" "$TMP/s3en.svg"
mkdir -p "$TMP/frames"
expect_exit 0 "$ST" scenegraph render "$G" --frames -o "$TMP/frames/f.svg"
expect_eq "one SVG per step" "$(ls "$TMP/frames" | grep -c '^f-[0-9][0-9]\.svg$')" "$STEPS"
expect_svg "$TMP/frames/f-01.svg"
expect_no_file "$TMP/frames/f-00.svg"
PAST=$((STEPS + 1))
expect_error 2 "evaluation has $STEPS steps \(1 to $STEPS\), there is no step $PAST" \
  "$ST" scenegraph render "$G" --step "$PAST" -o "$TMP/never.svg"
expect_no_file "$TMP/never.svg"
# The sequential semantics changes what is drawn (the colours leak out of T1).
expect_exit 0 "$ST" scenegraph render "$G" --view scene --semantics sequential -o "$TMP/seq.svg"
check "the sequential scene differs from the scoped one" bash -c '! cmp -s "$1" "$2"' _ "$TMP/seq.svg" "$TMP/scene.svg"

# --- scenetree render of a scene-graph trace: the same frames --------------------------------
expect_exit 0 "$ST" render "$TMP/trace.json" -o "$TMP/trace.pdf"
expect_pdf_pages "$TMP/trace.pdf" "$STEPS"
expect_exit 0 "$ST" render "$TMP/trace.json" --step 3 -o "$TMP/t3.svg"
check "render TRACE --step 3 draws the same frame as scenegraph render --step 3" cmp -s "$TMP/t3.svg" "$TMP/s3en.svg"
expect_exit 0 "$ST" render "$TMP/trace.json" --frames "$TMP/tframes"
expect_eq "render --frames: one file per step" "$(ls "$TMP/tframes" | grep -c '^step-[0-9][0-9]\.svg$')" "$STEPS"
expect_error 2 '--step: the trace has [0-9]+ steps .*there is no step 999' "$ST" render "$TMP/trace.json" --step 999 -o "$TMP/never.svg"
"$PY" - "$TMP/trace.json" "$TMP/badtrace.json" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
d["graph"]["root"]["children"][0]["scope"] = "nowhere"
json.dump(d, open(sys.argv[2], "w"))
PYEOF
expect_error 2 'badtrace\.json: /graph/root/children/0/scope' "$ST" render "$TMP/badtrace.json" -o "$TMP/never.svg"

# --- walkthrough -----------------------------------------------------------------------
mkdir -p "$TMP/walk"
expect_exit 0 "$ST" scenegraph walkthrough "$SG/sg3.json" -o "$TMP/walk/index.html"
expect_stderr_match 'steps -> '
expect_exit 0 "$ST" scenegraph eval "$SG/sg3.json" --trace "$TMP/walk/trace.json" -o /dev/null
expect_player "$TMP/walk" en
check "no scratch folder is left" bash -c '[ -z "$(ls -A "$1" | grep -v -e index.html -e trace.json)" ]' _ "$TMP/walk"
mkdir -p "$TMP/walkcs"
expect_exit 0 "$ST" scenegraph walkthrough "$SG/sg3.json" --lang cs -o "$TMP/walkcs/index.html"
cp "$TMP/walk/trace.json" "$TMP/walkcs/"
expect_player "$TMP/walkcs" cs
# -o without an extension is a folder, as for `scenetree walkthrough -o DIR`.
expect_exit 0 "$ST" scenegraph walkthrough "$SG/sg3.json" -o "$TMP/sg4wt"
expect_stderr_match 'steps -> .*/sg4wt/index\.html$'
check "no file sg4wt: a folder" test -d "$TMP/sg4wt"
expect_player "$TMP/sg4wt" en
check "the folder holds index.html and trace.json" bash -c '[ "$(ls -A "$1" | tr "\n" " ")" = "index.html trace.json " ]' _ "$TMP/sg4wt"
mkdir -p "$TMP/walk.d"
expect_exit 0 "$ST" scenegraph walkthrough "$SG/sg3.json" -o "$TMP/walk.d"
expect_player "$TMP/walk.d" en

# --- every exercise graph draws ------------------------------------------------------------
for f in "$SG"/*.json; do
  CASE=$(basename "$f")
  expect_exit 0 "$ST" scenegraph render "$f" -o "$TMP/x.png"
  expect_exit 0 "$ST" scenegraph render "$f" --frames -o "$TMP/x.pdf"
done
CASE=""

# --- errors ----------------------------------------------------------------------------
expect_error 2 'not both' "$ST" scenegraph render "$G" --step 1 --frames -o "$TMP/never.pdf"
expect_error 2 'unknown output format "\.gif"' "$ST" scenegraph render "$G" -o "$TMP/x.gif"
expect_error 2 'view' "$ST" scenegraph render "$G" --view diagram -o "$TMP/never.svg"
expect_error 2 'output' "$ST" scenegraph render "$G"
expect_error 2 'output' "$ST" scenegraph walkthrough "$G"
expect_error 2 'sg-missing\.json' "$ST" scenegraph render "$SG/sg-missing.json" -o "$TMP/never.svg"
printf '{"format": "scenetree/scenegraph@1", "root": {"type": "group", "children": [{"type": "use", "ref": "g"}], "id": "g"}}' >"$TMP/cycle.json"
expect_error 2 'cycle\.json: /root/children/0/ref: .*' "$ST" scenegraph render "$TMP/cycle.json" -o "$TMP/never.svg"
expect_error 2 'cycle\.json' "$ST" scenegraph walkthrough "$TMP/cycle.json" -o "$TMP/never.html"
expect_no_file "$TMP/never.svg"
expect_no_file "$TMP/never.html"
expect_error 1 '/proc/x' "$ST" scenegraph render "$G" -o /proc/x/out.svg

# --format and -o -: one file anywhere, standard output included.
expect_exit 0 "$ST" scenegraph render "$G" -o -
check "scenegraph render -o - writes SVG to stdout" grep -q '^<svg' "$OUT"
expect_exit 0 "$ST" scenegraph render "$G" --frames -o - --format pdf
cp "$OUT" "$TMP/sg-stdout.pdf"
check "every step is a page of the PDF on stdout" test "$(pdf_pages "$TMP/sg-stdout.pdf")" -gt 20
expect_exit 0 "$ST" scenegraph render "$G" --step 3 -o "$TMP/sg-step" --format png
expect_png "$TMP/sg-step"
expect_error 2 'frames as svg writes a file per step' "$ST" scenegraph render "$G" --frames -o -
expect_error 2 'names a png file, --format says pdf' "$ST" scenegraph render "$G" -o "$TMP/a.png" --format pdf

finish
