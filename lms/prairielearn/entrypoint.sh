#!/usr/bin/env bash
# PrairieLearn's external grader runs this in the container for every
# submission: grades the one submission in $GRADE_ROOT/student (whatever its
# files are named) against the exercise named in $GRADE_ROOT/tests/exercise
# and writes $GRADE_ROOT/results/results.json. docs/grading.md, "PrairieLearn".
#
#   tests/exercise   one line: a built-in exercise (KD1) or an exercise file
#                    in tests/ (kd1-variant.json)
#   tests/options    optional, one option a line: --lang cs, --no-images
# scenetree comes from PATH (the image puts it in /usr/local/bin).
set -uo pipefail

ROOT=${GRADE_ROOT:-/grade}
TESTS=$ROOT/tests
RESULTS=$ROOT/results
mkdir -p "$RESULTS"

json_string() {
  local s=$1
  s=${s//\\/\\\\}
  s=${s//\"/\\\"}
  s=${s//$'\t'/ }
  s=${s//$'\n'/ }
  printf '"%s"' "$s"
}
# Whatever goes wrong, PrairieLearn gets a results.json that says it (not
# gradable: the student's attempt is not counted).
fail() {
  echo "entrypoint.sh: $1" >&2
  local message
  message=$(json_string "The grader could not grade this submission: $1 Please tell the course staff.")
  printf '{"gradable": false, "score": 0, "message": %s, "output": %s, "tests": [], "images": []}\n' \
    "$message" "$message" \
    >"$RESULTS/results.json"
  exit 0
}

ST=$(command -v scenetree 2>/dev/null || true)
[ -n "$ST" ] || { [ -x /usr/local/bin/scenetree ] && ST=/usr/local/bin/scenetree; }
[ -n "$ST" ] || fail "scenetree is not installed in the grading image."

[ -f "$TESTS/exercise" ] || fail "$TESTS/exercise is missing."
EXERCISE=$(head -n 1 "$TESTS/exercise" | tr -d '\r' | sed 's/^[[:space:]]*//; s/[[:space:]]*$//')
[ -n "$EXERCISE" ] || fail "$TESTS/exercise is empty."
[ -f "$TESTS/$EXERCISE" ] && EXERCISE=$TESTS/$EXERCISE

OPTIONS=()
if [ -f "$TESTS/options" ]; then
  while IFS= read -r line || [ -n "$line" ]; do
    line=$(printf '%s' "$line" | tr -d '\r' | sed 's/^[[:space:]]*//; s/[[:space:]]*$//')
    case "$line" in '' | '#'*) continue ;; esac
    read -r -a words <<<"$line"
    OPTIONS+=("${words[@]}")
  done <"$TESTS/options"
fi

mkdir -p "$ROOT/student"
"$ST" grade "$EXERCISE" --submission-dir "$ROOT/student" \
  --prairielearn "$RESULTS/results.json" "${OPTIONS[@]}"
rc=$?
[ $rc -eq 0 ] || fail "scenetree grade exited with $rc."
