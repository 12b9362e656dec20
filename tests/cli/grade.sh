# scenetree grade: solve-then-grade gives full marks for every exercise;
# wrong, broken and hostile submissions; the reports; exit codes.
# bash grade.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

for id in SD1 SD2 KD1 KD2 QT1 BV1 BV2 BT1 BSP1 BP1 QP1 BVC1 CH1; do
  CASE=$id
  "$ST" exercise solve "$id" -o "$TMP/$id.json" 2>/dev/null
  "$ST" exercise solve "$id" --text -o "$TMP/$id.txt" 2>/dev/null
  expect_exit 0 "$ST" grade "$id" "$TMP/$id.json" "$TMP/$id.txt" -o "$TMP/out-$id"
  expect_stdout_match '^reference	10/10$'
  expect_stdout_match '^reference-2	10/10$'
  expect_json_value "grade: full marks" "$TMP/out-$id/reference/grade.json" '[d["format"], d["score"], d["max_score"]]' '["scenetree/grade@1", 10, 10]'
  expect_json_value "no mistake" "$TMP/out-$id/reference/grade.json" 'd["first_mistake"]' null
done
CASE=""

# A wrong case in KD1: the first mistake, its figure, the reports.
cat >"$TMP/novak.txt" <<'TXT'
# KD1, hand-written
student xnovak01
1: both; stack 2 A
A: test A; stack 2
2: both; stack 3 D
D: test D; stack 3
3: both; stack 4 C
C: test C; stack 4
result C
TXT
printf 'student ../../evil\n1: both; stak 2 A\n' >"$TMP/broken.txt"
printf '{"format": "scenetree/submission@1", "student": "/etc/x", "steps": [' >"$TMP/broken.json"
expect_exit 0 "$ST" grade KD1 "$TMP/novak.txt" "$TMP/broken.txt" "$TMP/broken.json" "$TMP/none.txt" \
  -o "$TMP/out" --csv "$TMP/grades.csv" --gradescope "$TMP/gs.json" --prairielearn "$TMP/pl.json"
expect_stdout_match '^xnovak01	8\.4/10$'
expect_stdout_match '^broken	0/10	\(not read\)$'
expect_stdout_match '^none	0/10	\(not read\)$'
G=$TMP/out/xnovak01/grade.json
expect_json_value "score" "$G" 'd["score"]' 8.4
expect_json_value "first mistake: step 4 (step 1 is the start), case" "$G" '[d["first_mistake"]["step"], d["first_mistake"]["expected"]["case"], d["first_mistake"]["got"]["case"]]' '[4, "far", "both"]'
expect_json_value "why, in the lecture's words" "$G" '"P_2 lies before P_N" in d["first_mistake"]["why"]["en"] and "6(2)" in d["first_mistake"]["why"]["cs"]' true
expect_png "$TMP/out/xnovak01/KD1-step-04.png"
expect_png "$TMP/out/xnovak01/KD1-step-04-given.png"
expect_pdf_pages "$TMP/out/xnovak01/KD1-step-04.pdf" 1
expect_file "$TMP/out/xnovak01/feedback.txt"
check "feedback says what was right" grep -q 'Steps 1-3 are right' "$TMP/out/xnovak01/feedback.txt"
B=$TMP/out/broken/grade.json
expect_json_value "broken: line and column" "$B" '"line 2, column 10" in d["feedback"][0]' true
check "nothing escapes the output folder" bash -c '[ -z "$(find "$1" -mindepth 1 -maxdepth 1 ! -type d)" ] && [ ! -e "$1/../evil" ]' _ "$TMP/out"
expect_eq "CSV lines" "$(wc -l <"$TMP/grades.csv")" 5
expect_json "$TMP/gs.json"
expect_json_value "Gradescope fields" "$TMP/gs.json" \
  'all(all(k in r for k in ("score", "max_score", "tests")) and all(all(k in t for k in ("name", "score", "max_score", "output", "visibility")) for t in r["tests"]) for r in d)' true
expect_json_value "PrairieLearn fields" "$TMP/pl.json" \
  'all(0 <= r["score"] <= 1 and "gradable" in r and "tests" in r and "images" in r for r in d)' true
expect_json_value "PrairieLearn: the figure inline" "$TMP/pl.json" 'd[0]["images"][0]["url"][:22]' "data:image/png;base64,"
expect_json_value "PrairieLearn: unreadable is not gradable" "$TMP/pl.json" '[r["gradable"] for r in d]' '[true, false, false, false]'

# One submission: the reports are single objects; Czech feedback.
expect_exit 0 "$ST" grade KD1 "$TMP/novak.txt" --gradescope "$TMP/gs1.json" --prairielearn "$TMP/pl1.json" --lang cs -o "$TMP/cs"
expect_json_value "Gradescope: one object" "$TMP/gs1.json" '[d["score"], d["max_score"]]' '[8.4, 10]'
expect_json_value "PrairieLearn: one object, the fraction at full precision" "$TMP/pl1.json" 'd["score"] == 8.4 / 10' true
check "Czech feedback" grep -q 'Kroky 1-3 jsou správně' "$TMP/cs/xnovak01/feedback.txt"

# Stacks written top first: read the other way round, one deduction.
printf 'student xtop\n1: both; stack A 2\nA: test A; stack 2\n2: far; stack 3\n3: both; stack C 4\nC: test C; stack 4\nresult C\n' >"$TMP/top.txt"
expect_exit 0 "$ST" grade KD1 "$TMP/top.txt" -o "$TMP/top" --lang cs
expect_stdout_match '^xtop	8\.4/10$'
check "Czech score with a decimal comma" grep -q '^KD1 xtop: 8,4 / 10 b\.$' "$TMP/top/xtop/feedback.txt"
check "one sentence on the reversed stacks" grep -q 'Zásobníky máte zapsané od vrcholu' "$TMP/top/xtop/feedback.txt"

# A wrong build: a cut outside its cell.
sed 's/"at": 5}/"at": 17}/' "$TMP/SD1.json" >"$TMP/sd1-cut.json"
expect_exit 0 "$ST" grade SD1 "$TMP/sd1-cut.json" -o "$TMP/sd1"
expect_json_value "cut outside its cell" "$TMP/sd1/reference/grade.json" '"does not lie inside its cell" in d["first_mistake"]["why"]["en"]' true
expect_png "$TMP/sd1/reference/kdtree-expected.png"

# The examples of docs/grading.md (and of docs/cs/grading.md in Czech) give
# the feedback printed there.
for example in "KD1 xnovak01 xnovak01.txt" "SD1 xdvora02 sd1-cut-outside.txt" \
  "KD1 xnovak02 kd1-top-first.txt" "KD1 xnovak03 kd1-two-mistakes.txt" \
  "SD1 xdvora03 sd1-missing-reference.txt" "SG4 xnovak04 sg4-pointer-red.txt" \
  "SG1 xnovak05 sg1-world-legs.json" "KD1 xnovak06 kd1-own-tree.txt"; do
  set -- $example
  for lang in en cs; do
    CASE="docs: $1 $2 $lang"
    doc=$SRC/docs/grading.md
    [ "$lang" = cs ] && doc=$SRC/docs/cs/grading.md
    expect_exit 0 "$ST" grade "$1" "$SRC/docs/examples/grading/$3" -o "$TMP/docs-$lang" --lang "$lang"
    check "every feedback line is in $(basename "$(dirname "$doc")")/grading.md" "$PY" - "$TMP/docs-$lang/$2/feedback.txt" "$doc" <<'PYEOF'
import sys
doc = open(sys.argv[2], encoding="utf-8").read()
for line in open(sys.argv[1], encoding="utf-8"):
    assert line.rstrip("\n") in doc, line
PYEOF
  done
done
CASE=""

# -j: a batch graded on several threads gives the output of one thread,
# byte for byte, in the submissions' order (equal names numbered alike).
CASE="-j"
BATCH=()
for k in 1 2 3 4 5 6; do
  for f in novak.txt top.txt broken.json broken.txt KD1.txt KD1.json; do
    cp "$TMP/$f" "$TMP/batch-$k-$f"
    BATCH+=("$TMP/batch-$k-$f")
  done
done
BATCH+=("$TMP/none.txt")
for jobs in 1 3; do
  expect_exit 0 "$ST" grade KD1 "${BATCH[@]}" -j "$jobs" -o "$TMP/batch-j$jobs" \
    --csv "$TMP/batch-j$jobs.csv" --moodle "$TMP/batch-j$jobs-moodle.csv" \
    --gradescope "$TMP/batch-j$jobs-gs.json" --prairielearn "$TMP/batch-j$jobs-pl.json"
  cp "$OUT" "$TMP/batch-j$jobs.out"
done
expect_eq "summary lines" "$(wc -l <"$TMP/batch-j1.out")" 37
check "-j 3: the same summary" cmp -s "$TMP/batch-j1.out" "$TMP/batch-j3.out"
for report in .csv -moodle.csv -gs.json -pl.json; do
  check "-j 3: the same $report" cmp -s "$TMP/batch-j1$report" "$TMP/batch-j3$report"
done
# The same files, byte for byte; a PDF's creation date (the time it was
# written) aside.
same_tree() {
  "$PY" - "$1" "$2" <<'PYEOF'
import os, re, sys
def files(root):
    return sorted(os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs)
a, b = sys.argv[1], sys.argv[2]
assert files(a) == files(b), "different files"
undated = lambda data: re.sub(rb"/CreationDate \(D:[0-9]+Z?\)", b"", data)
for f in files(a):
    x, y = (open(os.path.join(root, f), "rb").read() for root in (a, b))
    assert undated(x) == undated(y), f
PYEOF
}
check "-j 3: the same student files" same_tree "$TMP/batch-j1" "$TMP/batch-j3"
check "-j 3: figures in the folders" test "$(find "$TMP/batch-j3" -name '*.png' | wc -l)" -ge 6
expect_eq "one folder per student" "$(find "$TMP/batch-j3" -mindepth 1 -maxdepth 1 -type d | wc -l)" 37
expect_error 2 '' "$ST" grade KD1 "$TMP/novak.txt" -j 0
CASE=""

# Exit 2: the exercise or the command line is wrong.
expect_error 2 'KD9: no built-in exercise' "$ST" grade KD9 "$TMP/novak.txt"
echo '{"format": "scenetree/exercise@1"}' >"$TMP/bad-ex.json"
expect_error 2 'bad-ex\.json: .*missing member' "$ST" grade "$TMP/bad-ex.json" "$TMP/novak.txt"
expect_error 2 '' "$ST" grade KD1
expect_error 2 '' "$ST" grade KD1 "$TMP/novak.txt" --lang de
# --reveal: the answer, where and why, or the score only.
"$ST" exercise solve KD1 --text >"$TMP/reveal.txt" || fail "exercise solve (setup) failed"
sed -i '5s/.*/2: near; push 3; stack 3/' "$TMP/reveal.txt"
for level in answer where score; do
  expect_exit 0 "$ST" grade KD1 "$TMP/reveal.txt" --reveal "$level" -o "$TMP/reveal-$level"
done
check "answer: names the right case" grep -q 'the case is "far", you wrote "near"' "$TMP"/reveal-answer/*/feedback.txt
check "where: says where and what was written" grep -q 'Step 4 (line 5, column 1): the case is not right (you wrote "near")' "$TMP"/reveal-where/*/feedback.txt
check "where: no right answer" bash -c '! grep -q "\"far\"" "$0"/reveal-where/*/feedback.txt' "$TMP"
check "where: no reference figure" bash -c '! ls "$0"/reveal-where/*/KD1-step-04.png' "$TMP"
check "where: the student's own figure" bash -c 'ls "$0"/reveal-where/*/KD1-step-04-given.png' "$TMP"
check "score: the score alone" test "$(grep -c '^- ' "$TMP"/reveal-score/*/feedback.txt)" -le 1
check "score: same points" grep -q '8.4 / 10' "$TMP"/reveal-score/*/feedback.txt
expect_error 2 'reveal' "$ST" grade KD1 "$TMP/reveal.txt" --reveal all

finish
