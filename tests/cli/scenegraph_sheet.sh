# scenetree exercise sheet of the scene-graph exercises: every one writes a
# PDF whose pages all have ink, the task page with the task and no answer,
# the solution with the graph; PNG and SVG beside the task; both languages.
# bash scenegraph_sheet.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

# The share of a PDF page's pixels that are not white (pdftoppm, grey, 36 dpi).
page_ink() {
  pdftoppm -f "$2" -l "$2" -r 36 -gray "$1" "$TMP/ink" &&
    "$PY" - "$TMP"/ink*.pgm <<'EOF'
import sys
data = open(sys.argv[1], "rb").read()
# P5 header: magic, width, height, maxval, each ended by whitespace
fields, at = [], 0
while len(fields) < 4:
    while data[at:at + 1].isspace(): at += 1
    start = at
    while not data[at:at + 1].isspace(): at += 1
    fields.append(data[start:at])
pixels = data[at + 1:]
print(round(100 * sum(p < 245 for p in pixels) / len(pixels), 2))
EOF
  rm -f "$TMP"/ink*.pgm
}

# expect_ink PDF PAGE: the page is no blank (the bug: 0 % solution, 1-1.5 % task).
expect_ink() {
  local got
  got=$(page_ink "$1" "$2")
  if "$PY" -c 'import sys; sys.exit(0 if float(sys.argv[1]) > 2.5 else 1)' "${got:-0}"; then
    pass
  else
    fail "$1 page $2: ${got:-?} % ink, expected more than 2.5 %"
  fi
}

page_text() { pdftotext -f "$2" -l "$2" "$1" - 2>/dev/null; }
expect_page_text() {  # PDF PAGE REGEX
  if page_text "$1" "$2" | grep -qE -- "$3"; then pass; else fail "$1 page $2 has no text matching /$3/"; fi
}
expect_no_page_text() {  # PDF PAGE REGEX
  if page_text "$1" "$2" | grep -qE -- "$3"; then fail "$1 page $2 has text matching /$3/"; else pass; fi
}

# --- the bug: SG1 was a dot and a blank page -------------------------------------------
expect_exit 0 "$ST" exercise sheet SG1 -o "$TMP/x.pdf"
expect_stdout_match "x\.pdf$"
expect_stderr_empty
expect_pdf_pages "$TMP/x.pdf" 2
expect_ink "$TMP/x.pdf" 1
expect_ink "$TMP/x.pdf" 2
expect_page_text "$TMP/x.pdf" 1 'The scene graph of a table'
expect_page_text "$TMP/x.pdf" 1 'Build the scene graph of the pictured object'
# The task page pictures the table on its grid, names no node of the answer.
expect_page_text "$TMP/x.pdf" 1 'leg-1'
expect_no_page_text "$TMP/x.pdf" 1 'T-leg-1|T-board|Scene graph'
expect_page_text "$TMP/x.pdf" 2 'Solution · SG1'
expect_page_text "$TMP/x.pdf" 2 'T-leg-1'
expect_page_text "$TMP/x.pdf" 2 '5 geometry nodes'
expect_page_text "$TMP/x.pdf" 2 'translate \[2.3, 0\]'

# --- every scene-graph exercise, both languages -----------------------------------------
for id in SG1 SG1-2 SG1-3 SG2 SG2-2 SG2-3 SG3 SG3-2 SG3-3 SG4 SG4-2; do
  for lang in en cs; do
    CASE="$id $lang"
    pdf=$TMP/$id-$lang.pdf
    expect_exit 0 "$ST" exercise sheet "$id" --lang "$lang" -o "$pdf"
    pages=$(pdf_pages "$pdf")
    case $id in
      SG4*) check "the order: its table after the graph" [ "${pages:-0}" -ge 3 ] ;;
      *) expect_pdf_pages "$pdf" 2 ;;
    esac
    for ((p = 1; p <= ${pages:-0}; p++)); do expect_ink "$pdf" "$p"; done
  done
done
CASE=""
# Czech: the lecture's words, decimal commas.
expect_page_text "$TMP/SG1-cs.pdf" 1 'Graf scény stolu'
expect_page_text "$TMP/SG1-cs.pdf" 2 'uzly geometrie: 5'
expect_page_text "$TMP/SG1-cs.pdf" 2 'posun \[2,3; 0\]'
expect_page_text "$TMP/SG1-cs.pdf" 2 'obdélník \[0; 0\]–\[8; 0,5\]'
expect_no_page_text "$TMP/SG1-cs.pdf" 2 'těleso|[0-9]\.[0-9]'
expect_page_text "$TMP/SG3-cs.pdf" 2 'uzly geometrie: 2, ukazatele: 3'
expect_page_text "$TMP/SG3-en.pdf" 2 'must not point to an ancestor'

# The order: the task is the graph and what its nodes set, without the
# evaluation; the table holds every step, numbered as the grader numbers them.
expect_page_text "$TMP/SG4-en.pdf" 1 'scoped semantics'
expect_page_text "$TMP/SG4-en.pdf" 1 'lamp.*subtree'
expect_no_page_text "$TMP/SG4-en.pdf" 1 'enter root|leave |T1·T2|T3·T2'
expect_pdf_pages "$TMP/SG4-en.pdf" 3
expect_page_text "$TMP/SG4-en.pdf" 3 'Evaluation order'
expect_page_text "$TMP/SG4-en.pdf" 3 'transform stack'
expect_page_text "$TMP/SG4-en.pdf" 3 'T1·T2'
expect_page_text "$TMP/SG4-en.pdf" 3 'T2 \(through D\)'
"$ST" exercise solve SG4 -o "$TMP/sg4-solution.json"
STEPS=$(json_get "$TMP/sg4-solution.json" 'len(d["order"])')
expect_page_text "$TMP/SG4-en.pdf" 3 "^$STEPS\$"
expect_page_text "$TMP/SG4-cs.pdf" 3 'Pořadí vyhodnocení'
expect_page_text "$TMP/SG4-cs.pdf" 3 'vstup do'
expect_page_text "$TMP/SG4-2-cs.pdf" 1 'sekvenční sémantika'

# --- PNG and SVG: the solution pages beside the task -------------------------------------
expect_exit 0 "$ST" exercise sheet SG1 -o "$TMP/sg1.png"
expect_stdout_match 'sg1\.png$'
expect_stdout_match 'sg1-solution\.png$'
expect_png "$TMP/sg1.png"
expect_png "$TMP/sg1-solution.png"
expect_no_file "$TMP/sg1-solution-2.png"
expect_exit 0 "$ST" exercise sheet SG4 -o "$TMP/sg4.svg"
expect_eq "SG4: a file per PDF page" "$(wc -l <"$OUT")" 3
expect_svg "$TMP/sg4.svg"
expect_svg "$TMP/sg4-solution.svg"
expect_svg "$TMP/sg4-solution-2.svg"
expect_exit 0 "$ST" exercise sheet SG4 --lang cs -o "$TMP/sg4cs.svg"
check "Czech and English task pages differ" bash -c '! cmp -s "$1" "$2"' _ "$TMP/sg4.svg" "$TMP/sg4cs.svg"
# The same exercise gives the same PDF, byte for byte.
expect_exit 0 "$ST" exercise sheet SG4 -o "$TMP/again.pdf"
check "the same PDF twice" cmp -s "$TMP/again.pdf" "$TMP/SG4-en.pdf"

# --- errors -------------------------------------------------------------------------
sed "s|scenegraphs/sg1.json|$TMP/missing.json|" "$SRC/exercises/SG1.json" >"$TMP/nograph.json"
expect_error 2 'missing\.json' "$ST" exercise sheet "$TMP/nograph.json" -o "$TMP/never.pdf"
expect_no_file "$TMP/never.pdf"
expect_error 2 'task\.gif' "$ST" exercise sheet SG1 -o "$TMP/task.gif"
finish
