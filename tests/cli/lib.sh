# Shared helpers of the command-line tests, sourced by every script here.
# Run directly (CTest does: cli.lib), it tests its own helpers.
#
#   source "$(dirname "$0")/lib.sh"      # with "$1" = scenetree, "$2" = source dir
#   expect_exit 0 "$ST" build "$SRC/exercises/scenes/sd1.json"
#   expect_stdout_match '"format": "scenetree/tree@1"'
#   finish
#
# Every check counts as one pass or one failure; `finish` prints
# "cli.NAME: P passed, F failed" and exits non-zero if anything failed.
# After `run`/`expect_exit`, $OUT, $ERR and $RC hold the last command's
# stdout file, stderr file and exit code.

set -u

if [ $# -lt 2 ]; then
  echo "usage: bash $0 /path/to/scenetree /path/to/source-dir" >&2
  exit 2
fi
ST=$1
SRC=$2
case "$ST" in /*) ;; *) ST="$PWD/$ST" ;; esac
case "$SRC" in /*) ;; *) SRC="$PWD/$SRC" ;; esac
if [ ! -x "$ST" ]; then
  echo "not an executable: $ST" >&2
  exit 2
fi

TEST_NAME=cli.$(basename "$0" .sh)
# The interpreter itself, not a wrapper (a pyenv shim costs ~0.2 s a call).
PY=$(python3 -c 'import sys; print(sys.executable)' 2>/dev/null)
[ -x "$PY" ] || PY=python3
PASSED=0
FAILED=0
TMP=$(mktemp -d "${TMPDIR:-/tmp}/scenetree-cli.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
OUT=$TMP/.stdout
ERR=$TMP/.stderr
RC=0
LAST_CMD=""
CASE=""  # set it to name the case in failure messages

# A sanitizer build (scripts/bootstrap sets ASAN_OPTIONS, UBSAN_OPTIONS):
# its reports on stderr count as crashes, see crashed().
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Fontconfig's process-lifetime cache is no leak of ours (see tests/lsan.supp).
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/lsan.supp:print_suppressions=0}

pass() {
  PASSED=$((PASSED + 1))
}

fail() {
  FAILED=$((FAILED + 1))
  echo "FAIL: ${CASE:+[$CASE] }$*" >&2
  if [ -n "$LAST_CMD" ]; then
    echo "  command: $LAST_CMD" >&2
    echo "  exit code: $RC" >&2
    if [ -s "$ERR" ]; then
      echo "  stderr:" >&2
      head -c 2000 "$ERR" | sed 's/^/    /' >&2
    fi
  fi
}

# check DESCRIPTION cmd...: passes when cmd succeeds.
check() {
  local what=$1
  shift
  if "$@"; then pass; else fail "$what"; fi
}

# Quotes a command for a message.
quote_cmd() {
  local out="" a
  for a in "$@"; do
    case "$a" in
      *[!A-Za-z0-9_./,:=@+-]* | "") out+=" '${a//\'/\'\\\'\'}'" ;;
      *) out+=" $a" ;;
    esac
  done
  printf '%s' "${out# }"
}

# Crash detection: a signal (exit >= 128) or sanitizer output is never fine.
crashed() {
  [ "$RC" -ge 128 ] && return 0
  grep -qE 'AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|runtime error:|terminate called|Assertion .* failed' "$ERR" 2>/dev/null
}

# run cmd...: runs it with empty stdin and a time limit ($RUN_TIMEOUT
# seconds, 60 by default), filling $OUT, $ERR, $RC. Counts nothing.
run() {
  LAST_CMD=$(quote_cmd "$@")
  RC=0
  timeout -k 5 "${RUN_TIMEOUT:-60}" "$@" </dev/null >"$OUT" 2>"$ERR" || RC=$?
  if [ "$RC" -eq 124 ] || [ "$RC" -eq 137 ]; then
    echo "  (timed out after ${RUN_TIMEOUT:-60} s)" >>"$ERR"
  fi
}

# expect_exit CODE cmd...: runs cmd; one check that it exited with CODE and
# did not crash.
expect_exit() {
  local want=$1
  shift
  run "$@"
  if crashed; then
    fail "crashed (exit $RC), expected exit $want"
  elif [ "$RC" -ne "$want" ]; then
    fail "exit code $RC, expected $want"
  else
    pass
  fi
}

# expect_stderr_line REGEX: stderr of the last command is exactly one line
# and matches the extended REGEX.
expect_stderr_line() {
  local lines
  lines=$(wc -l <"$ERR")
  if [ "$lines" -ne 1 ] || [ -n "$(tail -c 1 "$ERR")" ]; then
    fail "stderr is $lines line(s), expected exactly one line matching /$1/"
  elif ! grep -qE -- "$1" "$ERR"; then
    fail "stderr does not match /$1/"
  else
    pass
  fi
}

# expect_error CODE REGEX cmd...: exit CODE, no crash, stderr one line
# "scenetree: error: ..." matching REGEX. Three checks in one (counts once).
expect_error() {
  local want=$1 regex=$2
  shift 2
  run "$@"
  local lines
  lines=$(wc -l <"$ERR")
  if crashed; then
    fail "crashed (exit $RC), expected exit $want"
  elif [ "$RC" -ne "$want" ]; then
    fail "exit code $RC, expected $want"
  elif [ "$lines" -ne 1 ] || [ -n "$(tail -c 1 "$ERR")" ]; then
    fail "stderr is $lines line(s), expected exactly one"
  elif ! grep -qE '^scenetree: error: ' "$ERR"; then
    fail "stderr does not start with 'scenetree: error: '"
  elif ! grep -qE -- "$regex" "$ERR"; then
    fail "stderr does not match /$regex/"
  else
    pass
  fi
}

# expect_stderr_empty: the last command printed nothing on stderr.
expect_stderr_empty() {
  if [ -s "$ERR" ]; then fail "stderr is not empty"; else pass; fi
}

# expect_stdout_match REGEX / expect_stderr_match REGEX: some line matches.
expect_stdout_match() {
  if grep -qE -- "$1" "$OUT"; then pass; else fail "stdout has no line matching /$1/"; fi
}
expect_stderr_match() {
  if grep -qE -- "$1" "$ERR"; then pass; else fail "stderr has no line matching /$1/"; fi
}

# expect_file PATH [MIN_BYTES]: the file exists and is not empty (or at
# least MIN_BYTES long).
expect_file() {
  local path=$1 min=${2:-1} size
  if [ ! -f "$path" ]; then
    fail "missing file $path"
    return
  fi
  size=$(wc -c <"$path")
  if [ "$size" -lt "$min" ]; then fail "$path is $size bytes, expected at least $min"; else pass; fi
}

# expect_no_file PATH: nothing was written there.
expect_no_file() {
  if [ -e "$1" ]; then fail "$1 exists but should not"; else pass; fi
}

# expect_eq WHAT GOT WANT
expect_eq() {
  if [ "$2" = "$3" ]; then pass; else fail "$1: got '$2', expected '$3'"; fi
}

# File kinds, by their magic numbers and tools.
is_json() { "$PY" -c 'import json,sys; json.load(open(sys.argv[1], encoding="utf-8"))' "$1" 2>/dev/null; }
is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
is_pdf() { [ "$(head -c 5 "$1")" = "%PDF-" ]; }
is_svg() { grep -q '<svg' "$1" 2>/dev/null; }
pdf_pages() { pdfinfo "$1" 2>/dev/null | awk '/^Pages:/{print $2}'; }

expect_json() { if is_json "$1"; then pass; else fail "$1 is not valid JSON"; fi; }
expect_png() { if [ -f "$1" ] && is_png "$1"; then pass; else fail "$1 is not a PNG file"; fi; }
expect_svg() { if [ -f "$1" ] && is_svg "$1"; then pass; else fail "$1 is not an SVG file"; fi; }
expect_pdf_pages() {
  local got
  got=$(pdf_pages "$1")
  if [ -f "$1" ] && is_pdf "$1" && [ "$got" = "$2" ]; then pass; else fail "$1: a PDF of ${got:-?} pages, expected $2"; fi
}

# jq-like queries with python3: json_get FILE EXPR prints eval(EXPR) with
# the document as `d` (strings plain, everything else as JSON with sorted
# keys).
json_get() {
  "$PY" - "$1" "$2" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1], encoding="utf-8"))
v = eval(sys.argv[2], {"d": d, "json": json, "len": len, "all": all, "any": any, "sorted": sorted})
print(v if isinstance(v, str) else json.dumps(v, sort_keys=True))
EOF
}
# expect_json_value WHAT FILE EXPR WANT
expect_json_value() {
  local got
  got=$(json_get "$2" "$3" 2>&1) || got="(error: ${got##*$'\n'})"
  expect_eq "$1 [$3]" "$got" "$4"
}

# expect_player DIR LANG: DIR/index.html is a page in LANG ("en" or "cs")
# that holds the caption of every step of DIR/trace.json in both languages
# and needs nothing but the files it names next to it (no http(s), no
# missing local file in any src or href).
expect_player() {
  local why
  if why=$("$PY" - "$1" "$2" 2>&1 <<'EOF'
import html, json, os, re, sys
d, lang = sys.argv[1], sys.argv[2]
page = open(os.path.join(d, "index.html"), encoding="utf-8").read()
trace = json.load(open(os.path.join(d, "trace.json"), encoding="utf-8"))
assert re.search(r'<html[^>]* lang="%s"' % lang, page), "the page is not lang=%s" % lang
def present(text):
    forms = {text, html.escape(text), html.escape(text, quote=False),
             json.dumps(text)[1:-1], json.dumps(text, ensure_ascii=False)[1:-1],
             json.dumps(text, ensure_ascii=False)[1:-1].replace("/", "\\/")}
    return any(f in page for f in forms)
for s in trace["steps"]:
    for l in ("en", "cs"):
        assert present(s["caption"][l]), "step %d: the %s caption is missing" % (s["index"], l)
for ref in re.findall(r'(?:src|href)="([^"]*)"', page):
    if ref == "" or ref.startswith(("#", "data:")):
        continue
    assert not re.match(r"[a-z]+://|//", ref), "not self-contained: " + ref
    assert os.path.isfile(os.path.join(d, html.unescape(ref))), "missing " + ref
EOF
  ); then pass; else fail "$1/index.html: ${why##*$'\n'}"; fi
}

# pdf_page_colours PDF [FILL]: one line per page of PDF (pdftoppm, 36 dpi):
# the percentage of pixels that are not white ("ink"), then, for page 1
# only (0 for the others), the percentage of the hue of FILL ("#rrggbb":
# pixels between it and white, a body drawn with transparency included).
# What a person sees, in numbers.
pdf_page_colours() {
  local dir
  dir=$(mktemp -d "$TMP/pages.XXXXXX")
  pdftoppm -r 36 -gray "$1" "$dir/g" 2>/dev/null && pdftoppm -r 36 -f 1 -l 1 "$1" "$dir/c" 2>/dev/null ||
    return 1
  "$PY" - "${2:-#000000}" "$dir" <<'EOF'
import glob, os, sys
fill = [int(sys.argv[1][i:i + 2], 16) for i in (1, 3, 5)]
def body(path):
    data = open(path, "rb").read()
    fields, at = [], 0
    while len(fields) < 4:  # PGM/PPM header: magic, width, height, maxval
        while data[at:at + 1].isspace(): at += 1
        start = at
        while not data[at:at + 1].isspace(): at += 1
        fields.append(data[start:at])
    return data[at + 1:]
def of_fill(p):
    # p = white + a * (fill - white) for some a in [0.3, 1], within 24 a channel
    d = [f - 255 for f in fill]
    a = sum((c - 255) * k for c, k in zip(p, d)) / max(1, sum(k * k for k in d))
    return 0.3 <= a <= 1.05 and all(abs(255 + a * k - c) <= 24 for c, k in zip(p, d))
number = lambda p: int(p.rsplit("-", 1)[1].split(".")[0])
colour = body(glob.glob(os.path.join(sys.argv[2], "c*.ppm"))[0])
pixels = [colour[i:i + 3] for i in range(0, len(colour), 3)]
hue = 100 * sum(1 for p in pixels if min(p) < 245 and of_fill(p)) / len(pixels)
for page, path in enumerate(sorted(glob.glob(os.path.join(sys.argv[2], "g*.pgm")), key=number)):
    grey = body(path)
    ink = sum(grey.count(bytes([v])) for v in range(245))  # counted in C, not pixel by pixel
    print("%.2f %.2f" % (100 * ink / len(grey), hue if page == 0 else 0))
EOF
  rm -rf "$dir"
}

finish() {
  echo "$TEST_NAME: $PASSED passed, $FAILED failed"
  [ "$FAILED" -eq 0 ] && [ "$PASSED" -gt 0 ]
  exit $?
}

# ---------------------------------------------------------------------------
# Run directly (CTest runs every tests/cli/*.sh, this file too as cli.lib),
# it tests its own helpers: a helper that cannot fail would make every
# other script pass.
if [ "${BASH_SOURCE[0]}" = "$0" ]; then
  # must_fail helper args...: the helper records exactly one failure.
  must_fail() {
    local p=$PASSED f=$FAILED df
    "$@" 2>/dev/null
    df=$((FAILED - f))
    PASSED=$p
    FAILED=$f
    if [ "$df" -eq 1 ]; then pass; else fail "expected '$*' to record one failure, it recorded $df"; fi
  }

  expect_exit 0 true
  expect_exit 3 bash -c 'exit 3'
  must_fail expect_exit 0 false
  must_fail expect_exit 2 bash -c 'kill -SEGV $$'
  must_fail expect_exit 2 bash -c 'echo "==1==ERROR: AddressSanitizer: heap-buffer-overflow" >&2; exit 2'
  must_fail expect_exit 1 bash -c 'echo "x.cpp:3:5: runtime error: signed integer overflow" >&2; exit 1'
  must_fail expect_exit 134 bash -c 'kill -ABRT $$'
  RUN_TIMEOUT=1 run sleep 10
  expect_eq "a hung command is stopped" "$RC" 124

  expect_error 2 'f\.json: /a: bad' bash -c 'echo "scenetree: error: f.json: /a: bad" >&2; exit 2'
  must_fail expect_error 2 'x' bash -c 'echo "scenetree: error: x" >&2; echo "more" >&2; exit 2'
  must_fail expect_error 2 'x' bash -c 'printf "scenetree: error: x" >&2; exit 2'
  must_fail expect_error 2 'x' bash -c 'echo "error: x" >&2; exit 2'
  must_fail expect_error 2 'y' bash -c 'echo "scenetree: error: x" >&2; exit 2'
  must_fail expect_error 2 'x' bash -c 'echo "scenetree: error: x" >&2; exit 1'
  must_fail expect_error 2 'x' bash -c 'exit 2'

  run bash -c 'echo one >&2'
  expect_stderr_line '^one$'
  run bash -c 'echo one >&2; echo two >&2'
  must_fail expect_stderr_line 'one'
  must_fail expect_stderr_empty
  run bash -c 'echo "a b"; echo c'
  expect_stdout_match '^a b$'
  must_fail expect_stdout_match '^b'

  echo '{"a": [1, 2], "b": "x"}' >"$TMP/ok.json"
  echo '{"a": [1, 2],}' >"$TMP/bad.json"
  expect_json "$TMP/ok.json"
  must_fail expect_json "$TMP/bad.json"
  must_fail expect_json "$TMP/missing.json"
  expect_json_value "a number" "$TMP/ok.json" 'len(d["a"])' 2
  expect_json_value "a string" "$TMP/ok.json" 'd["b"]' x
  expect_json_value "a list" "$TMP/ok.json" 'd["a"]' '[1, 2]'
  must_fail expect_json_value "a wrong value" "$TMP/ok.json" 'd["b"]' y
  must_fail expect_json_value "a missing key" "$TMP/ok.json" 'd["c"]' x
  must_fail expect_file "$TMP/missing.json"
  must_fail expect_file "$TMP/ok.json" 1000
  must_fail expect_no_file "$TMP/ok.json"
  must_fail expect_png "$TMP/ok.json"
  must_fail expect_svg "$TMP/ok.json"
  must_fail expect_pdf_pages "$TMP/ok.json" 1
  must_fail expect_eq "different" a b
  must_fail check "a false check" false

  # the real thing: the scenetree binary's files pass them
  if "$ST" render "$SRC/exercises/scenes/sd1.json" -o "$TMP/s.pdf" 2>/dev/null &&
    "$ST" render "$SRC/exercises/scenes/sd1.json" -o "$TMP/s.png" 2>/dev/null &&
    "$ST" render "$SRC/exercises/scenes/sd1.json" -o "$TMP/s.svg" 2>/dev/null; then
    expect_pdf_pages "$TMP/s.pdf" 1
    must_fail expect_pdf_pages "$TMP/s.pdf" 2
    expect_png "$TMP/s.png"
    expect_svg "$TMP/s.svg"
    must_fail expect_png "$TMP/s.svg"
  else
    fail "scenetree render failed"
  fi
  finish
fi
