# Figures for a Beamer frame with its own title: --figure-only and the theme
# key "figure_only" (no header, no caption in the frames; the player keeps
# the captions), the example themes of docs/beamer.md at their page sizes,
# and the key's check.
# bash beamer.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

EXERCISE=$SRC/exercises/KD1.json
EXAMPLES=$SRC/docs/examples

# page_text PDF PAGE: the text of one page (pdftotext).
page_text() {
  pdftotext -f "$2" -l "$2" "$1" - 2>/dev/null
}
# page_size PDF: "W x H" in points, of the first page.
page_size() {
  pdfinfo "$1" 2>/dev/null | awk '/^Page size:/ {print $3 " x " $5}'
}

# --- walkthrough --figure-only ------------------------------------------------------
expect_exit 0 "$ST" walkthrough "$EXERCISE" -o "$TMP/full"
expect_exit 0 "$ST" walkthrough "$EXERCISE" --figure-only -o "$TMP/figure"
expect_stderr_line '^walkthrough: 7 steps -> .*figure/index\.html'
expect_pdf_pages "$TMP/figure/walkthrough.pdf" 7
expect_eq "the frame keeps its size" "$(page_size "$TMP/figure/walkthrough.pdf")" "1024 x 576"
for ((i = 1; i <= 7; i++)); do expect_svg "$TMP/figure/frames/$(printf 'step-%02d' "$i").svg"; done
check "the frames differ from the full ones" bash -c '! cmp -s "$1" "$2"' _ \
  "$TMP/full/frames/step-04.svg" "$TMP/figure/frames/step-04.svg"
check "the full frame has its header" grep -q 'Step 4 / 7' <(page_text "$TMP/full/walkthrough.pdf" 4)
check "the full frame has its caption" grep -q 'Pop node 2' <(page_text "$TMP/full/walkthrough.pdf" 4)
check "a figure has no header" bash -c '! grep -q "Step 4 / 7" <(pdftotext -f 4 -l 4 "$1" -)' _ \
  "$TMP/figure/walkthrough.pdf"
check "a figure has no caption" bash -c '! grep -q "Pop node 2" <(pdftotext -f 4 -l 4 "$1" -)' _ \
  "$TMP/figure/walkthrough.pdf"
check "a figure keeps its panels" grep -q 'Stack' <(page_text "$TMP/figure/walkthrough.pdf" 4)
# The player shows the captions itself, from the trace: they are all there.
expect_player "$TMP/figure" en
check "the same trace" cmp -s "$TMP/full/trace.json" "$TMP/figure/trace.json"
check "the player's captions are the full walkthrough's" bash -c \
  'diff <(grep -o "<p class=\"frame-caption\"[^<]*" "$1") <(grep -o "<p class=\"frame-caption\"[^<]*" "$2")' _ \
  "$TMP/full/index.html" "$TMP/figure/index.html"
# The other language's frames of the player are figures too.
expect_exit 0 "$ST" walkthrough "$EXERCISE" --figure-only --lang cs -o "$TMP/figure-cs"
expect_player "$TMP/figure-cs" cs
check "a Czech figure has no header" bash -c '! grep -q "Krok 4 / 7" <(pdftotext -f 4 -l 4 "$1" -)' _ \
  "$TMP/figure-cs/walkthrough.pdf"
check "a Czech figure keeps its panels" grep -q 'Zásobník' <(page_text "$TMP/figure-cs/walkthrough.pdf" 4)

# --- render with the example themes ---------------------------------------------------
"$ST" trace "$SRC/exercises/scenes/sd1.json" --tree "$SRC/exercises/trees/kd1.json" --mode lecture \
  -o "$TMP/kd1.json" 2>/dev/null || fail "trace (setup) failed"
for spec in "4x3:640 x 480" "16x10:768 x 480" "16x9:800 x 450"; do
  name=${spec%%:*}
  size=${spec#*:}
  CASE="theme-figure-$name"
  expect_exit 0 "$ST" render "$TMP/kd1.json" --theme "$EXAMPLES/theme-figure-$name.json" -o "$TMP/$name.pdf"
  expect_stderr_empty
  expect_pdf_pages "$TMP/$name.pdf" 7
  expect_eq "the page size" "$(page_size "$TMP/$name.pdf")" "$size"
  check "no header" bash -c '! grep -q "Step 4 / 7" <(pdftotext -f 4 -l 4 "$1" -)' _ "$TMP/$name.pdf"
  check "the panels" grep -q 'kD-tree' <(page_text "$TMP/$name.pdf" 4)
  expect_exit 0 "$ST" render "$TMP/kd1.json" --theme "$EXAMPLES/theme-figure-$name.json" --step 4 \
    -o "$TMP/$name.png"
  expect_png "$TMP/$name.png"
done
CASE=""
# --figure-only on a theme without the key, one step
expect_exit 0 "$ST" render "$TMP/kd1.json" --theme "$EXAMPLES/theme-slides.json" --figure-only --step 4 \
  -o "$TMP/slides-figure.pdf"
expect_eq "theme-slides.json keeps its size" "$(page_size "$TMP/slides-figure.pdf")" "800 x 600"
check "--figure-only on a theme without the key" bash -c '! grep -q "Krok 4 / 7" <(pdftotext "$1" -)' _ \
  "$TMP/slides-figure.pdf"
# a scene or a tree alone is no step frame: its heading stays
expect_exit 0 "$ST" render "$SRC/exercises/trees/kd1.json" --scene "$SRC/exercises/scenes/sd1.json" \
  --figure-only -o "$TMP/tree.pdf"
check "a tree figure keeps its heading" grep -q 'nodes' <(page_text "$TMP/tree.pdf" 1)

# --- scene graphs ------------------------------------------------------------------
GRAPH=$SRC/exercises/scenegraphs/sg4.json
expect_exit 0 "$ST" scenegraph render "$GRAPH" --frames -o "$TMP/sg4.pdf"
expect_exit 0 "$ST" scenegraph render "$GRAPH" --frames --figure-only -o "$TMP/sg4-figure.pdf"
expect_pdf_pages "$TMP/sg4-figure.pdf" "$(pdf_pages "$TMP/sg4.pdf")"
check "an evaluation frame has its header" grep -q 'Step 23 / ' <(page_text "$TMP/sg4.pdf" 23)
check "an evaluation figure has no header" bash -c '! grep -q "Step 23 / " <(pdftotext -f 23 -l 23 "$1" -)' _ \
  "$TMP/sg4-figure.pdf"
check "an evaluation figure keeps its panels" grep -q 'Transform stack' <(page_text "$TMP/sg4-figure.pdf" 23)
expect_exit 0 "$ST" scenegraph walkthrough "$GRAPH" --figure-only -o "$TMP/sg4-walk"
expect_player "$TMP/sg4-walk" en

# --- the grader's figures keep their words, the theme notwithstanding ---------------
expect_exit 0 "$ST" grade KD1 "$SRC/docs/examples/grading/xnovak01.txt" \
  --theme "$EXAMPLES/theme-figure-4x3.json" -o "$TMP/grades"
check "a feedback figure has its header" grep -q 'Step 4 / ' <(page_text "$TMP/grades/xnovak01/KD1-step-04.pdf" 1)

# --- where the flag is offered ----------------------------------------------------------
for cmd in "walkthrough" "render" "demo" "scenegraph render" "scenegraph walkthrough"; do
  # shellcheck disable=SC2086
  check "$cmd --help offers --figure-only" grep -q -- '--figure-only' <("$ST" $cmd --help 2>&1)
done
expect_exit 0 "$ST" exercise sheet KD1 -o "$TMP/sheet.pdf"
# a task sheet is a page, not a figure: it takes no --figure-only
expect_error 2 'not expected: --figure-only' "$ST" exercise sheet KD1 --figure-only -o "$TMP/sheet-figure.pdf"
expect_no_file "$TMP/sheet-figure.pdf"

# --- the key's check -----------------------------------------------------------------
for bad in '"yes"' '1' 'null' '[true]'; do
  echo "{\"format\": \"scenetree/theme@1\", \"figure_only\": $bad}" >"$TMP/bad-theme.json"
  CASE="figure_only: $bad"
  expect_error 2 'bad-theme\.json: /figure_only: expected true or false' \
    "$ST" walkthrough "$EXERCISE" --theme "$TMP/bad-theme.json" -o "$TMP/never"
  expect_no_file "$TMP/never"
  expect_error 2 'bad-theme\.json: /figure_only: ' \
    "$ST" render "$TMP/kd1.json" --theme "$TMP/bad-theme.json" -o "$TMP/never.pdf"
done
CASE=""
echo '{"figure_only": false}' >"$TMP/off.json"
expect_exit 0 "$ST" render "$TMP/kd1.json" --theme "$TMP/off.json" --step 4 -o "$TMP/off.pdf"
check "figure_only false keeps the header" grep -q 'Step 4 / 7' <(page_text "$TMP/off.pdf" 1)

finish
