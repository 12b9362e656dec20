# Grading in an LMS: the real lms/gradescope/run_autograder and
# lms/prairielearn/entrypoint.sh on temporary trees (file names with spaces
# and diacritics, extra files, no file, a broken file), their results.json
# checked against the documented formats; make-autograder.sh's zip; the
# Dockerfile as far as it can be checked without docker; --submission-dir,
# reports on stdout, Moodle's CSV, the byte order mark, readable names.
# bash lms.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

GS=$SRC/lms/gradescope
PL=$SRC/lms/prairielearn
BIN=$TMP/bin
mkdir -p "$BIN"
ln -s "$ST" "$BIN/scenetree"
export PATH="$BIN:$PATH"

# The wrong case of docs/grading.md (8.4 / 10), by a student with a Czech name.
cat >"$TMP/novak.txt" <<'TXT'
# KD1, hand-written
student Jan Novák
1: both; stack 2 A
A: test A; stack 2
2: both; stack 3 D
D: test D; stack 3
3: both; stack 4 C
C: test C; stack 4
result C
TXT
"$ST" exercise solve KD1 --text -o "$TMP/kd1-reference.txt" 2>/dev/null
printf 'student xbroken\n1: both; stak 2 A\n' >"$TMP/broken.txt"
printf '\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR' >"$TMP/photo.png"

# check_report gradescope|prairielearn FILE: the documented format (every
# member and its type, the tests adding up to the score and the maximum, no
# test above its maximum, images PNGs at most 1024 px wide). Prints "ok" or
# what is wrong.
check_report() {
  "$PY" - "$1" "$2" <<'PYEOF'
import base64, json, re, struct, sys
kind, path = sys.argv[1], sys.argv[2]
d = json.load(open(path, encoding="utf-8"))
def cents(x):
    assert isinstance(x, (int, float)) and not isinstance(x, bool), x
    assert abs(x * 100 - round(x * 100)) < 1e-6, "not hundredths: %r" % x
    return round(x * 100)
def png_width(data):
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    return struct.unpack(">I", data[16:20])[0]
assert isinstance(d, dict), "not one object"
if kind == "gradescope":
    for k, t in (("score", (int, float)), ("max_score", (int, float)), ("output", str),
                 ("visibility", str), ("tests", list)):
        assert isinstance(d.get(k), t), "member " + k
    assert d["visibility"] in ("visible", "hidden", "after_due_date", "after_published")
    assert d.get("output_format", "text") in ("text", "html", "simple_format", "md", "ansi")
    score, top = "score", "max_score"
    for t in d["tests"]:
        for k in ("name", "output", "status", "visibility", "output_format"):
            assert isinstance(t.get(k), str), "test member " + k
        assert t["status"] in ("passed", "failed")
        assert (t["status"] == "passed") == (t["score"] >= t["max_score"]), t["name"]
        assert t["visibility"] == d["visibility"]
        assert t["output_format"] in ("text", "html")
        for src in re.findall(r'src="data:image/png;base64,([^"]*)"', t["output"]):
            assert png_width(base64.b64decode(src)) <= 1024
    total, maximum = cents(d["score"]), cents(d["max_score"])
    points, max_points = "score", "max_score"
else:
    assert isinstance(d.get("gradable"), bool), "gradable"
    assert 0 <= d["score"] <= 1, "score"
    for k, t in (("message", str), ("output", str), ("tests", list), ("images", list)):
        assert isinstance(d.get(k), t), "member " + k
    for t in d["tests"]:
        for k in ("name", "message", "output"):
            assert isinstance(t.get(k), str), "test member " + k
    for i in d["images"]:
        assert isinstance(i.get("label"), str) and i["url"].startswith("data:image/png;base64,")
        assert png_width(base64.b64decode(i["url"][22:])) <= 1024, "an image wider than 1024 px"
    points, max_points = "points", "max_points"
    maximum = sum(cents(t[max_points]) for t in d["tests"])
    total = round(d["score"] * maximum)
for t in d["tests"]:
    assert cents(t[points]) <= cents(t[max_points]), "above its maximum: %s" % t["name"]
assert sum(cents(t[points]) for t in d["tests"]) == total, "the tests do not add up to the score"
assert sum(cents(t[max_points]) for t in d["tests"]) == maximum, "the maxima do not add up"
print("ok")
PYEOF
}
expect_report() {
  local got
  got=$(check_report "$1" "$2" 2>&1) || got="(${got##*$'\n'})"
  expect_eq "$2 is a $1 report" "$got" ok
}

# ---------------------------------------------------------------------------
# Gradescope: run_autograder on a temporary /autograder.
gradescope_tree() {  # gradescope_tree NAME EXERCISE [OPTION LINE...]
  local root=$TMP/gs-$1
  mkdir -p "$root/source" "$root/submission"
  printf '%s\n' "$2" >"$root/source/exercise"
  shift 2
  : >"$root/source/options"
  for o in "$@"; do printf '%s\n' "$o" >>"$root/source/options"; done
  echo "$root"
}
run_gradescope() {  # run_gradescope ROOT: the real script, scenetree on PATH
  expect_exit 0 env AUTOGRADER_ROOT="$1" bash "$GS/run_autograder"
  expect_report gradescope "$1/results/results.json"
}

CASE="gradescope: a name with a space, extra files"
R=$(gradescope_tree named KD1 "--visibility after_published")
cp "$TMP/novak.txt" "$R/submission/kd1 answer.txt"
cp "$TMP/photo.png" "$R/submission/obrázek.png"
printf 'Poznámky k úloze: nic.\n' >"$R/submission/čti mě.md"
touch -d '2026-01-01 10:00' "$R/submission/čti mě.md"
run_gradescope "$R"
J=$R/results/results.json
expect_json_value "score" "$J" '[d["score"], d["max_score"]]' '[8.4, 10]'
expect_json_value "visibility, everywhere" "$J" '[d["visibility"]] + sorted({t["visibility"] for t in d["tests"]})' '["after_published", "after_published"]'
expect_json_value "the name as written" "$J" '"KD1 Jan Novák: 8.4 / 10 points" in d["output"]' true
# By default a graded submission says where and why, not the answer.
expect_json_value "the failing test says where and which rule" "$J" \
  '[t["name"] for t in d["tests"] if t["status"] == "failed" and "the case is not right" in t["output"] and "by 6.2" in t["output"]]' '["KD1: step 4"]'
expect_json_value "no answer before the release" "$J" '"P_2 lies before P_N" in json.dumps(d)' false
expect_json_value "the figure in the failing test" "$J" \
  '[t["output_format"] for t in d["tests"] if "data:image/png;base64," in t["output"]]' '["html"]'

CASE="gradescope: the released run gives the answer"
R=$(gradescope_tree released KD1 "--reveal answer")
cp "$TMP/novak.txt" "$R/submission/kd1.txt"
run_gradescope "$R"
J=$R/results/results.json
expect_json_value "the failing test explains the mistake" "$J" \
  '[t["name"] for t in d["tests"] if t["status"] == "failed" and "P_2 lies before P_N" in t["output"]]' '["KD1: step 4"]'
expect_json_value "passed tests" "$J" 'len([t for t in d["tests"] if t["status"] == "passed"])' 5
expect_json_value "the extra files are not graded" "$J" '"Graded" in d["output"]' false

CASE="gradescope: two submissions, the newest graded"
R=$(gradescope_tree two KD1)
cp "$TMP/kd1-reference.txt" "$R/submission/old.txt"
cp "$TMP/novak.txt" "$R/submission/Novák – KD1.txt"
touch -d '2026-01-01 10:00' "$R/submission/old.txt"
touch -d '2026-01-02 10:00' "$R/submission/Novák – KD1.txt"
run_gradescope "$R"
J=$R/results/results.json
expect_json_value "the newest" "$J" 'd["score"]' 8.4
expect_json_value "said in the output" "$J" \
  '"Graded \"Novák – KD1.txt\", the newest of the 2 files that hold a submission (also: old.txt)." in d["output"]' true

CASE="gradescope: no submission"
R=$(gradescope_tree none KD1)
cp "$TMP/photo.png" "$R/submission/photo.png"
run_gradescope "$R"
J=$R/results/results.json
expect_json_value "score 0, said" "$J" '[d["score"], "No submission was found" in d["output"], "photo.png" in d["output"]]' '[0, true, true]'
R=$(gradescope_tree empty KD1)
run_gradescope "$R"
expect_json_value "an empty folder" "$R/results/results.json" '[d["score"], "holds no file" in d["output"]]' '[0, true]'

CASE="gradescope: a broken file"
R=$(gradescope_tree broken KD1 "--lang cs")
cp "$TMP/broken.txt" "$R/submission/řešení 1.txt"
run_gradescope "$R"
J=$R/results/results.json
expect_json_value "score 0, where it broke, the file as uploaded" "$J" '[d["score"], "řešení 1.txt: řádek 2, sloupec 10" in d["output"], "/submission/" in d["output"]]' '[0, true, false]'
expect_json_value "the failing test says it" "$J" '[t["status"] for t in d["tests"]]' '["failed"]'

CASE="gradescope: an exercise file shipped in source/"
R=$(gradescope_tree file KD1-v01.json)
"$ST" exercise variants KD1 --count 1 --seed 7 -o "$TMP/variants" >/dev/null 2>&1
cp "$TMP/variants/KD1-v01.json" "$R/source/"
cp "$TMP/variants/KD1-v01-solution.txt" "$R/submission/a.txt"
run_gradescope "$R"
expect_json_value "full marks" "$R/results/results.json" '[d["score"], sorted({t["status"] for t in d["tests"]})]' '[10, ["passed"]]'

CASE="gradescope: no scenetree"
if ! env PATH=/usr/bin:/bin bash -c 'command -v scenetree' >/dev/null && [ ! -e /usr/local/bin/scenetree ]; then
  R=$(gradescope_tree missing KD1)
  run env PATH=/usr/bin:/bin AUTOGRADER_ROOT="$R" bash "$GS/run_autograder"
  expect_eq "exit code" "$RC" 1
  expect_json_value "results.json says it" "$R/results/results.json" '[d["score"], "scenetree is not installed" in d["output"]]' '[0, true]'
fi

CASE="gradescope: make-autograder.sh"
expect_exit 0 bash "$GS/make-autograder.sh" KD1 -o "$TMP/kd1.zip" --lang cs --visibility hidden
expect_stdout_match 'kd1\.zip$'
mkdir -p "$TMP/gs-zip/source"
(cd "$TMP/gs-zip/source" && unzip -q "$TMP/kd1.zip")
for f in setup.sh run_autograder; do
  check "$f at the zip's root, executable" test -x "$TMP/gs-zip/source/$f"
done
expect_eq "exercise" "$(cat "$TMP/gs-zip/source/exercise")" KD1
expect_eq "options" "$(tr '\n' ' ' <"$TMP/gs-zip/source/options")" "--lang cs --visibility hidden "
check "the source to build" bash -c 'tar -tzf "$1" | grep -qx CMakeLists.txt && tar -tzf "$1" | grep -q "^viewer/cli/cmd_grade.cpp$" && tar -tzf "$1" | grep -q "^exercises/"' _ "$TMP/gs-zip/source/scenetree-src.tar.gz"
mkdir -p "$TMP/gs-zip/submission"
cp "$TMP/novak.txt" "$TMP/gs-zip/submission/odevzdání.txt"
run_gradescope "$TMP/gs-zip"
J=$TMP/gs-zip/results/results.json
expect_json_value "Czech, hidden" "$J" '[d["visibility"], "KD1 Jan Novák: 8,4 / 10 b." in d["output"]]' '["hidden", true]'
expect_exit 0 bash "$GS/make-autograder.sh" KD1 -o "$TMP/kd1-bin.zip" --binary "$ST" --no-source
check "--binary: bin/scenetree in the zip" bash -c 'unzip -l "$1" | grep -q " bin/scenetree$" && ! unzip -l "$1" | grep -q scenetree-src' _ "$TMP/kd1-bin.zip"
run bash "$GS/make-autograder.sh" KD9 -o "$TMP/kd9.zip"
expect_eq "an unknown exercise: exit 2" "$RC" 2
expect_no_file "$TMP/kd9.zip"
run bash "$GS/make-autograder.sh" "$SRC/exercises/KD1.json" -o "$TMP/kd1-file.zip"
expect_eq "an exercise file that names its scene beside it: exit 2" "$RC" 2
expect_exit 0 bash "$GS/make-autograder.sh" "$TMP/variants/KD1-v01.json" -o "$TMP/kd1-v01.zip"
check "a self-contained exercise file in the zip" bash -c '[ "$(unzip -p "$1" exercise)" = KD1-v01.json ] && unzip -l "$1" | grep -q " KD1-v01.json$"' _ "$TMP/kd1-v01.zip"
check "setup.sh: bash syntax" bash -n "$GS/setup.sh"
check "setup.sh installs the runtime libraries by name" grep -q 'libcairo2 libpango-1.0-0 libpangocairo-1.0-0 libpangoft2-1.0-0 fonts-dejavu-core' "$GS/setup.sh"

# ---------------------------------------------------------------------------
# PrairieLearn: entrypoint.sh on a temporary /grade.
prairielearn_tree() {  # prairielearn_tree NAME EXERCISE [OPTION LINE...]
  local root=$TMP/pl-$1
  mkdir -p "$root/tests" "$root/student"
  printf '%s\n' "$2" >"$root/tests/exercise"
  shift 2
  for o in "$@"; do printf '%s\n' "$o" >>"$root/tests/options"; done
  echo "$root"
}
run_prairielearn() {
  expect_exit 0 env GRADE_ROOT="$1" bash "$PL/entrypoint.sh"
  expect_report prairielearn "$1/results/results.json"
}

CASE="prairielearn: diacritics, an extra file"
R=$(prairielearn_tree named KD1)
cp "$TMP/novak.txt" "$R/student/kd1 řešení.txt"
cp "$TMP/photo.png" "$R/student/náčrt.png"
run_prairielearn "$R"
J=$R/results/results.json
expect_json_value "score, gradable" "$J" '[d["gradable"], abs(d["score"] - 8.4 / 10) < 1e-15]' '[true, true]'
expect_json_value "message: where the mistake is" "$J" '"the case is not right" in d["message"] and d["message"].startswith("KD1: 8.4 / 10 points.")' true
expect_json_value "the failing test says where" "$J" \
  '[t["name"] for t in d["tests"] if "the case is not right" in t["message"]]' '["KD1: step 4"]'
expect_json_value "no answer before the release" "$J" '"P_2 lies before P_N" in json.dumps(d)' false
expect_json_value "the student's own figure only" "$J" '[i["label"] for i in d["images"]]' '["KD1-step-04-given"]'
check "the results are small (under 250 KB)" test "$(wc -c <"$J")" -lt 256000

CASE="prairielearn: the released run gives the answer"
R=$(prairielearn_tree released KD1 "--reveal answer")
cp "$TMP/novak.txt" "$R/student/kd1.txt"
run_prairielearn "$R"
J=$R/results/results.json
expect_json_value "message: the mistake" "$J" '"P_2 lies before P_N" in d["message"] and d["message"].startswith("KD1: 8.4 / 10 points.")' true
expect_json_value "the failing test explains it" "$J" \
  '[t["name"] for t in d["tests"] if "P_2 lies before P_N" in t["message"]]' '["KD1: step 4"]'
expect_json_value "the figures" "$J" '[i["label"] for i in d["images"]]' '["KD1-step-04", "KD1-step-04-given"]'

CASE="prairielearn: without images, Czech"
R=$(prairielearn_tree noimages KD1 --no-images "--lang cs")
cp "$TMP/novak.txt" "$R/student/a.txt"
cp "$TMP/kd1-reference.txt" "$R/student/b.txt"
touch -d '2026-01-02 10:00' "$R/student/a.txt"
touch -d '2026-01-01 10:00' "$R/student/b.txt"
run_prairielearn "$R"
expect_json_value "no images, Czech" "$R/results/results.json" '[d["images"], d["message"].startswith("KD1: 8,4 / 10 b.")]' '[[], true]'
expect_json_value "the newest, said in Czech" "$R/results/results.json" \
  '"Hodnocen soubor „a.txt“, nejnovější ze souborů s odevzdáním (celkem 2; další: b.txt)." in d["output"]' true

CASE="prairielearn: broken, none"
R=$(prairielearn_tree broken KD1)
cp "$TMP/broken.txt" "$R/student/answer.txt"
run_prairielearn "$R"
expect_json_value "not gradable, where it broke" "$R/results/results.json" '[d["gradable"], "line 2, column 10" in d["message"]]' '[false, true]'
R=$(prairielearn_tree none KD1)
run_prairielearn "$R"
expect_json_value "no submission" "$R/results/results.json" '[d["gradable"], "No submission was found" in d["message"]]' '[false, true]'
R=$(prairielearn_tree noexercise "")
rm "$R/tests/exercise"
run_prairielearn "$R"
expect_json_value "no exercise: said, not gradable" "$R/results/results.json" '[d["gradable"], "tests/exercise is missing" in d["message"]]' '[false, true]'

CASE="prairielearn: the Dockerfile"
D=$PL/Dockerfile
check "Debian base" bash -c '[ "$(grep -c "^FROM debian:" "$1")" = 2 ]' _ "$D"
check "the runtime packages by name" grep -q 'libcairo2 libpango-1.0-0 libpangocairo-1.0-0' "$D"
check "the fonts" grep -q 'fonts-dejavu-core' "$D"
check "every COPY source exists" bash -c '
  top=$2
  grep "^COPY" "$1" | grep -v -- "--from=" | while read -r _ args; do
    set -- $args; while [ $# -gt 1 ]; do [ -e "$top/$1" ] || { echo "missing $1" >&2; exit 1; }; shift; done
  done' _ "$D" "$SRC"
check "the entrypoint it copies is the one tested here" grep -q '^COPY lms/prairielearn/entrypoint.sh /usr/local/bin/scenetree-pl-entrypoint$' "$D"
check "CMD runs it" grep -q '^CMD \["/usr/local/bin/scenetree-pl-entrypoint"\]$' "$D"
# The libraries the command links, by package: each one the image installs.
if command -v ldd >/dev/null && command -v dpkg >/dev/null; then
  for lib in $(ldd "$ST" | awk '/(cairo|pango)/ {print $3}'); do
    pkg=$(dpkg -S "$(readlink -f "$lib")" 2>/dev/null | head -n 1 | cut -d: -f1)
    [ -n "$pkg" ] || pkg=$(dpkg -S "$lib" 2>/dev/null | head -n 1 | cut -d: -f1)
    check "the image installs $pkg ($lib)" grep -qw -- "$pkg" "$D"
  done
fi

# ---------------------------------------------------------------------------
# The command: --submission-dir, stdout, Moodle, the byte order mark, names.
CASE="grade --submission-dir"
mkdir -p "$TMP/dir"
cp "$TMP/novak.txt" "$TMP/dir/my answer.txt"
expect_exit 0 "$ST" grade KD1 --submission-dir "$TMP/dir" --gradescope -
expect_json "$OUT"
expect_json_value "stdout is the report alone" "$OUT" 'd["score"]' 8.4
expect_stderr_match '^Jan Novák	8\.4/10$'
expect_stderr_match '^graded: my answer\.txt$'
expect_exit 0 "$ST" grade KD1 --submission-dir "$TMP/dir" --prairielearn - --no-images
expect_json_value "PrairieLearn on stdout" "$OUT" '[abs(d["score"] - 8.4 / 10) < 1e-15, d["images"]]' '[true, []]'
expect_error 2 'excludes' "$ST" grade KD1 "$TMP/novak.txt" --submission-dir "$TMP/dir"
expect_error 2 'submission' "$ST" grade KD1
mkdir -p "$TMP/empty-dir"
expect_exit 0 "$ST" grade KD1 --submission-dir "$TMP/empty-dir" --gradescope "$TMP/empty.json"
expect_stdout_match '^graded: \(no submission found\)$'
expect_error 2 'only one report can go to standard output' "$ST" grade KD1 "$TMP/novak.txt" --gradescope - --csv -
expect_error 2 'visibility' "$ST" grade KD1 "$TMP/novak.txt" --visibility soon
expect_error 2 'submission-dir' "$ST" grade KD1 --submission-dir "$TMP/no-such-dir"

CASE="Moodle CSV, BOM, names"
expect_exit 0 "$ST" grade KD1 "$TMP/novak.txt" "$TMP/kd1-reference.txt" "$TMP/broken.txt" \
  --moodle "$TMP/moodle.csv" --moodle-id email --csv "$TMP/grades.csv" -o "$TMP/out"
expect_stdout_match '^Jan Novák	8\.4/10$'
expect_stdout_match '^reference	10/10$'
check "the folder's name is safe and readable" test -f "$TMP/out/Jan_Novak-$(ls "$TMP/out" | sed -n 's/^Jan_Novak-//p')/grade.json"
expect_eq "CSV begins with a BOM" "$(head -c 3 "$TMP/grades.csv" | od -An -tx1 | tr -d ' \n')" efbbbf
check "Moodle's CSV" "$PY" - "$TMP/moodle.csv" <<'PYEOF'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], encoding="utf-8-sig", newline="")))
assert rows[0] == ["email", "KD1", "KD1 feedback"], rows[0]
assert rows[1][:2] == ["Jan Novák", "8.4"], rows[1]
assert "P_2 lies before P_N" in rows[1][2] and "\n" not in rows[1][2]
assert rows[2][:2] == ["reference", "10"] and rows[3][:2] == ["broken", "0"], rows[2:]
assert len(rows) == 4
PYEOF
expect_exit 0 "$ST" grade KD1 "$TMP/novak.txt" --csv - --no-csv-bom
expect_eq "--no-csv-bom" "$(head -c 7 "$OUT")" "student"
expect_stderr_match '^Jan Novák	8\.4/10$'

CASE="the tests add up, for every exercise"
for id in SD1 SD2 KD1 KD2 QT1 BV1 BV2 BT1 BSP1 BP1 QP1 BVC1 CH1; do
  "$ST" exercise solve "$id" --text -o "$TMP/$id.txt" 2>/dev/null
  run "$ST" grade "$id" "$TMP/$id.txt" --gradescope "$TMP/$id-gs.json"
  expect_report gradescope "$TMP/$id-gs.json"
done
expect_json_value "BT1: six steps, no step of its own for rounding" "$TMP/BT1-gs.json" \
  '[[t["score"], t["max_score"]] for t in d["tests"]]' '[[1.34, 1.34], [1.34, 1.34], [1.33, 1.33], [1.33, 1.33], [1.33, 1.33], [1.33, 1.33], [2, 2]]'
# BT1 with its first step's case wrong: still adding up.
sed '0,/^[A-Za-z0-9]*: /s/stack/stack X/' "$TMP/BT1.txt" >"$TMP/bt1-wrong.txt"
run "$ST" grade BT1 "$TMP/bt1-wrong.txt" --gradescope "$TMP/bt1-wrong.json" --prairielearn "$TMP/bt1-wrong-pl.json"
expect_report gradescope "$TMP/bt1-wrong.json"
expect_report prairielearn "$TMP/bt1-wrong-pl.json"
finish
