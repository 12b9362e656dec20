# scenetree demo: the KD1 walkthrough, its files, -o, --lang cs, --mode exact.
# bash demo.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

# --- -o DIR (a folder that does not exist yet, two levels deep) --------------
D=$TMP/out/kd1
expect_exit 0 "$ST" demo -o "$D"
expect_stderr_empty
expect_stdout_match "7 steps"
expect_stdout_match "$D/index\.html"

expect_file "$D/index.html" 500
expect_file "$D/walkthrough.pdf" 1000
expect_file "$D/trace.json" 1000
expect_pdf_pages "$D/walkthrough.pdf" 7
expect_json "$D/trace.json"
expect_json_value "trace format" "$D/trace.json" 'd["format"]' "scenetree/trace@1"
expect_json_value "trace structure" "$D/trace.json" 'd["structure"]' "kdtree"
expect_json_value "demo mode is the lecture's" "$D/trace.json" 'd["mode"]' "lecture"
expect_json_value "7 steps" "$D/trace.json" 'len(d["steps"])' 7
expect_json_value "step actions" "$D/trace.json" '" ".join(s["action"] for s in d["steps"])' \
  "start inner leaf inner inner leaf done"
expect_json_value "KD1 cases" "$D/trace.json" '" ".join(s["case"] for s in d["steps"] if s["action"] == "inner")' \
  "both far both"
expect_json_value "KD1 result" "$D/trace.json" '[d["result"]["object"], d["result"]["t"]]' '["C", 11.4]'
expect_json_value "every step has both captions" "$D/trace.json" \
  'all(s["caption"]["en"] and s["caption"]["cs"] for s in d["steps"])' true

# frames/step-01 ... step-07 (numbered from 1, as the frames' headers), SVG
# and PNG, nothing more
expect_no_file "$D/frames/step-00.svg"
for i in 01 02 03 04 05 06 07; do
  expect_svg "$D/frames/step-$i.svg"
  expect_png "$D/frames/step-$i.png"
done
expect_no_file "$D/frames/step-08.svg"
expect_no_file "$D/frames/step-08.png"
expect_eq "files in frames/" "$(ls "$D/frames" | wc -l)" 14

# index.html: a self-contained page, English by default, with every step's
# caption (in both languages, the reader may switch)
expect_player "$D" en
check "index.html title" grep -q '<title>KD1: kD-tree: simulate the traversal of a ray</title>' "$D/index.html"
pdftotext "$D/walkthrough.pdf" "$TMP/en.txt" 2>/dev/null
check "PDF page 1 is step 1 of 7 (English)" grep -q "Step 1 / 7" "$TMP/en.txt"
check "PDF has the last step" grep -q "Step 7 / 7" "$TMP/en.txt"

# --- --lang cs, without -o: the default folder scenetree-demo/ in the working
# directory, with Czech captions in the frames, the PDF and the page ----------
mkdir -p "$TMP/cwd"
cd "$TMP/cwd" || exit 1
expect_exit 0 "$ST" demo --lang cs
cd - >/dev/null || exit 1
expect_stdout_match "scenetree-demo/index\.html"
C=$TMP/cwd/scenetree-demo
expect_file "$C/index.html" 500
expect_eq "only scenetree-demo/ is written" "$(ls "$TMP/cwd")" "scenetree-demo"
expect_player "$C" cs
check "index.html has the Czech title" grep -q '<title>KD1: kD-strom: simulace průchodu paprsku</title>' "$C/index.html"
check "index.html has a Czech caption" grep -q 'zásobník' "$C/index.html"
pdftotext "$C/walkthrough.pdf" "$TMP/cs.txt" 2>/dev/null
check "PDF in Czech: Krok 1 / 7" grep -q "Krok 1 / 7" "$TMP/cs.txt"
check "PDF in Czech: zásobník" grep -q "zásobník" "$TMP/cs.txt"
check "PDF in Czech has no English step header" bash -c '! grep -q "Step 1 / 7" "$1"' _ "$TMP/cs.txt"
check "Czech frames differ from English frames" bash -c '! cmp -s "$1" "$2"' _ "$C/frames/step-01.svg" "$D/frames/step-01.svg"
expect_pdf_pages "$C/walkthrough.pdf" 7

# --- --mode exact: the true closest hit, 9 steps -----------------------------
E=$TMP/exact
expect_exit 0 "$ST" demo -o "$E" --mode exact
expect_stdout_match "9 steps"
expect_json_value "exact mode" "$E/trace.json" 'd["mode"]' "exact"
expect_json_value "exact: 9 steps" "$E/trace.json" 'len(d["steps"])' 9
expect_json_value "exact result" "$E/trace.json" 'd["result"]["object"]' "C"
expect_pdf_pages "$E/walkthrough.pdf" 9
expect_svg "$E/frames/step-09.svg"
expect_png "$E/frames/step-09.png"
expect_no_file "$E/frames/step-10.svg"
expect_player "$E" en

# --- wrong command lines -------------------------------------------------------
expect_error 2 '--mode' "$ST" demo --mode fast -o "$TMP/x1"
expect_no_file "$TMP/x1"
expect_error 2 '--lang' "$ST" demo --lang de -o "$TMP/x2"
expect_no_file "$TMP/x2"
expect_error 2 'not expected|--bogus' "$ST" demo --bogus
expect_error 1 '/proc/scenetree-demo' "$ST" demo -o /proc/scenetree-demo

# --- one version: VERSION, --version and the changelog's latest release ---------
CASE="--version"
expect_exit 0 "$ST" --version
expect_stdout_match "^scenetree $(head -n 1 "$SRC/VERSION")\$"
check "CHANGELOG.md has the release of VERSION" grep -q "^## \[$(head -n 1 "$SRC/VERSION")\] - " "$SRC/CHANGELOG.md"
CASE=""

finish
