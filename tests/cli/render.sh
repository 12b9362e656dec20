# scenetree render: scenes, trees and traces to SVG, PNG and PDF; --frames,
# --step, --lang, --theme; wrong outputs and inputs.
# bash render.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

SCENE=$SRC/exercises/scenes/sd1.json
TREE=$SRC/exercises/trees/kd1.json

png_size() {
  "$PY" -c 'import struct,sys; d=open(sys.argv[1],"rb").read(24); print("%dx%d" % struct.unpack(">II", d[16:24]))' "$1"
}

# The traces to draw: KD1 in lecture mode (7 steps) and exact mode (9).
"$ST" trace "$SCENE" --tree "$TREE" --mode lecture -o "$TMP/lecture.json" || fail "trace (setup) failed"
"$ST" trace "$SCENE" --tree "$TREE" --mode exact -o "$TMP/exact.json" || fail "trace (setup) failed"

# --- a scene -----------------------------------------------------------------------
for ext in svg png pdf; do
  expect_exit 0 "$ST" render "$SCENE" -o "$TMP/scene.$ext"
  expect_stderr_empty
done
expect_svg "$TMP/scene.svg"
expect_png "$TMP/scene.png"
expect_pdf_pages "$TMP/scene.pdf" 1
check "scene.svg is well-formed XML" "$PY" -c 'import sys, xml.dom.minidom as m; m.parse(sys.argv[1])' "$TMP/scene.svg"
# the extension is not case-sensitive
expect_exit 0 "$ST" render "$SCENE" -o "$TMP/upper.PNG"
expect_png "$TMP/upper.PNG"

# --- a tree, over its scene -------------------------------------------------------
expect_exit 0 "$ST" render "$TREE" --scene "$SCENE" -o "$TMP/tree.svg"
expect_svg "$TMP/tree.svg"
expect_exit 0 "$ST" render "$TREE" --scene "$SCENE" -o "$TMP/tree.pdf"
expect_pdf_pages "$TMP/tree.pdf" 1
check "a tree is drawn differently from its bare scene" bash -c '! cmp -s "$1" "$2"' _ "$TMP/tree.svg" "$TMP/scene.svg"
# a built tree file too
"$ST" build "$SCENE" --split sah -o "$TMP/sah.json" 2>/dev/null
expect_exit 0 "$ST" render "$TMP/sah.json" --scene "$SCENE" -o "$TMP/sah.png"
expect_png "$TMP/sah.png"

# --- a trace: a PDF of one page per step --------------------------------------------
expect_exit 0 "$ST" render "$TMP/lecture.json" -o "$TMP/lecture.pdf"
expect_pdf_pages "$TMP/lecture.pdf" 7
expect_exit 0 "$ST" render "$TMP/exact.json" -o "$TMP/exact.pdf"
expect_pdf_pages "$TMP/exact.pdf" 9
pdftotext "$TMP/lecture.pdf" "$TMP/lecture.txt" 2>/dev/null
check "page 1 is step 1 / 7" grep -q 'Step 1 / 7' "$TMP/lecture.txt"
check "page 7 is step 7 / 7" grep -q 'Step 7 / 7' "$TMP/lecture.txt"
expect_exit 0 "$ST" render "$TMP/lecture.json" -o "$TMP/lecture-cs.pdf" --lang cs
pdftotext "$TMP/lecture-cs.pdf" "$TMP/lecture-cs.txt" 2>/dev/null
check "--lang cs: Krok 1 / 7" grep -q 'Krok 1 / 7' "$TMP/lecture-cs.txt"

# --step N: one page or image of that step
expect_exit 0 "$ST" render "$TMP/lecture.json" --step 2 -o "$TMP/x.png"
expect_png "$TMP/x.png"
expect_exit 0 "$ST" render "$TMP/lecture.json" --step 3 -o "$TMP/y.png"
check "--step 2 and --step 3 differ" bash -c '! cmp -s "$1" "$2"' _ "$TMP/x.png" "$TMP/y.png"
expect_exit 0 "$ST" render "$TMP/lecture.json" --step 2 -o "$TMP/x.pdf"
expect_pdf_pages "$TMP/x.pdf" 1
pdftotext "$TMP/x.pdf" "$TMP/x.txt" 2>/dev/null
check "--step 2 is \"Step 2 / 7\"" grep -q 'Step 2 / 7' "$TMP/x.txt"
expect_exit 0 "$ST" render "$TMP/lecture.json" --step 1 -o "$TMP/first.pdf"
pdftotext "$TMP/first.pdf" "$TMP/first.txt" 2>/dev/null
check "--step 1 is the start" grep -q 'Step 1 / 7' "$TMP/first.txt"
expect_exit 0 "$ST" render "$TMP/lecture.json" --step 7 -o "$TMP/last.svg"
expect_svg "$TMP/last.svg"
# without --step, an image shows the last step
expect_exit 0 "$ST" render "$TMP/lecture.json" -o "$TMP/default.svg"
check "an SVG of a trace is its last step" cmp -s "$TMP/default.svg" "$TMP/last.svg"
expect_error 2 '--step: the trace has 7 steps \(1 to 7\), there is no step 8' "$ST" render "$TMP/lecture.json" --step 8 -o "$TMP/no.png"
expect_no_file "$TMP/no.png"
expect_error 2 '--step' "$ST" render "$TMP/lecture.json" --step 0 -o "$TMP/no.png"
expect_no_file "$TMP/no.png"
expect_error 2 '--step' "$ST" render "$TMP/lecture.json" --step -1 -o "$TMP/no.png"
expect_error 2 '--step' "$ST" render "$TMP/lecture.json" --step two -o "$TMP/no.png"

# --frames DIR: one file per step
expect_exit 0 "$ST" render "$TMP/lecture.json" --frames "$TMP/frames"
expect_eq "--frames writes 7 files" "$(ls "$TMP/frames" | wc -l)" 7
for i in 01 02 03 04 05 06 07; do expect_svg "$TMP/frames/step-$i.svg"; done
# (Cairo numbers its surfaces per process: <g id="surfaceN"> may differ)
same_svg() { cmp -s <(sed 's/surface[0-9]*/surface/g' "$1") <(sed 's/surface[0-9]*/surface/g' "$2"); }
check "frames/step-07.svg = --step 7" same_svg "$TMP/frames/step-07.svg" "$TMP/last.svg"
expect_exit 0 "$ST" render "$TMP/exact.json" --frames "$TMP/frames-png/deeper" --frame-format png
expect_eq "--frames (png, exact) writes 9 files" "$(ls "$TMP/frames-png/deeper" | wc -l)" 9
expect_png "$TMP/frames-png/deeper/step-09.png"
# --frames and -o together
expect_exit 0 "$ST" render "$TMP/lecture.json" --frames "$TMP/frames2" -o "$TMP/both.pdf"
expect_eq "--frames with -o: 7 frames" "$(ls "$TMP/frames2" | wc -l)" 7
expect_pdf_pages "$TMP/both.pdf" 7

# --- a theme ------------------------------------------------------------------------------
cat >"$TMP/theme.json" <<'EOF'
{"format": "scenetree/theme@1", "width": 640, "height": 360, "background": "#ffffee"}
EOF
expect_exit 0 "$ST" render "$SCENE" -o "$TMP/default.png"
expect_exit 0 "$ST" render "$SCENE" -o "$TMP/themed.png" --theme "$TMP/theme.json"
expect_eq "the theme sets the size (PNG at twice the size)" "$(png_size "$TMP/themed.png")" "1280x720"
check "the default size differs" test "$(png_size "$TMP/default.png")" != 1280x720
expect_error 2 'theme\.json' "$ST" render "$SCENE" -o "$TMP/no.png" --theme "$TMP/no-theme.json"
echo '{"format": "scenetree/theme@1", "width": "wide"}' >"$TMP/bad-theme.json"
expect_error 2 'bad-theme\.json: /width: ' "$ST" render "$SCENE" -o "$TMP/no.png" --theme "$TMP/bad-theme.json"
expect_no_file "$TMP/no.png"

# --- wrong outputs and inputs: exit 2 (1 for a file that cannot be written) ----------------
expect_error 2 'x\.gif: .*\.gif' "$ST" render "$TMP/lecture.json" -o "$TMP/x.gif"
expect_no_file "$TMP/x.gif"
expect_error 2 'noext: .*extension' "$ST" render "$SCENE" -o "$TMP/noext"
expect_error 2 'kd1\.json: .*--scene' "$ST" render "$TREE" -o "$TMP/no.svg"
expect_no_file "$TMP/no.svg"
expect_error 2 '--frames: ' "$ST" render "$SCENE" -o "$TMP/no.svg" --frames "$TMP/noframes"
expect_no_file "$TMP/no.svg"
expect_no_file "$TMP/noframes"
expect_error 2 '--step: ' "$ST" render "$SCENE" -o "$TMP/no.svg" --step 1
expect_error 2 '^scenetree: error: -o: ' "$ST" render "$TMP/lecture.json"
expect_error 2 '--frame-format' "$ST" render "$TMP/lecture.json" --frames "$TMP/nof" --frame-format gif
expect_error 2 'INPUT' "$ST" render -o "$TMP/no.svg"
cp "$SRC/exercises/KD1.json" "$TMP/KD1.json"
expect_error 2 'KD1\.json: /format: .*exercise@1' "$ST" render "$TMP/KD1.json" -o "$TMP/no.svg"
echo '{"objects": []}' >"$TMP/noformat.json"
expect_error 2 'noformat\.json: .*"format"' "$ST" render "$TMP/noformat.json" -o "$TMP/no.svg"
expect_error 2 'lecture\.json: /format: .*scene@1' \
  "$ST" render "$TREE" --scene "$TMP/lecture.json" -o "$TMP/no.svg"
expect_error 1 '/proc/no/x\.svg' "$ST" render "$SCENE" -o /proc/no/x.svg
expect_error 1 '/proc/no/x\.png' "$ST" render "$SCENE" -o /proc/no/x.png
expect_error 1 '/proc/no/x\.pdf' "$ST" render "$TMP/lecture.json" -o /proc/no/x.pdf
expect_error 1 '/proc/no/frames' "$ST" render "$TMP/lecture.json" --frames /proc/no/frames

# --- --format and -o - ----------------------------------------------------------------
# Standard output: SVG unless told; nothing else on stdout.
expect_exit 0 "$ST" render "$SCENE" -o -
expect_stderr_empty
check "-o - writes an SVG document to stdout" grep -q '^<svg' "$OUT"
check "-o - writes only the SVG" "$PY" -c 'import sys, xml.dom.minidom as m; m.parse(sys.argv[1])' "$OUT"
expect_exit 0 "$ST" render "$SCENE" -o - --format png
check "-o - --format png writes a PNG" is_png "$OUT"
expect_exit 0 "$ST" render "$TMP/lecture.json" -o - --format pdf
cp "$OUT" "$TMP/stdout.pdf"
expect_pdf_pages "$TMP/stdout.pdf" 7
# A name that does not say the format, with --format.
expect_exit 0 "$ST" render "$SCENE" -o "$TMP/figure" --format pdf
expect_pdf_pages "$TMP/figure" 1
check "no temporary file is left beside it" test ! -e "$TMP/figure.pdf"
expect_exit 0 "$ST" render "$TMP/lecture.json" --step 2 -o "$TMP/step2.img" --format png
expect_png "$TMP/step2.img"
expect_exit 0 "$ST" render "$SCENE" -o "$TMP/agree.svg" --format svg
expect_svg "$TMP/agree.svg"
# A name and --format that disagree, an unknown format, a name without either.
expect_error 2 'disagree\.png names a png file, --format says svg' "$ST" render "$SCENE" -o "$TMP/disagree.png" --format svg
expect_error 2 'format' "$ST" render "$SCENE" -o "$TMP/x" --format gif
expect_error 2 'no file extension' "$ST" render "$SCENE" -o "$TMP/noext"
expect_no_file "$TMP/disagree.png"

finish
