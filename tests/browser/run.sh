#!/usr/bin/env bash
# Browser tests of the walkthrough player: Debian's chromium, headless, driven
# by playwright-core (no browser download); and the playground and the player
# in Debian's firefox-esr (firefox.test.mjs, over WebDriver BiDi), when
# /usr/bin/firefox-esr is there (scripts/bootstrap installs it for CI).
#   bash tests/browser/run.sh SCENETREE_BINARY SOURCE_DIR
# Installs chromium (apt) and playwright-core (npm ci) when missing, writes
# walkthroughs with the binary into a temporary folder and runs
# tests/browser/*.test.mjs with node's test runner. The screenshot goes to
# docs/images/player.png (and the playground's to docs/images/playground*.png)
# only with SCENETREE_UPDATE_SCREENSHOT=1.
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "usage: bash tests/browser/run.sh SCENETREE_BINARY SOURCE_DIR" >&2
  exit 2
fi
binary=$(realpath "$1")
source_dir=$(realpath "$2")
here="$source_dir/tests/browser"

if [ ! -x /usr/bin/chromium ]; then
  echo "browser tests: installing Debian's chromium"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends chromium >/dev/null
fi
if [ ! -x /usr/bin/firefox-esr ]; then
  echo "browser tests: no /usr/bin/firefox-esr, the Firefox tests are skipped"
fi
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "browser tests: node and npm are needed (Node.js 20 or later)" >&2
  exit 1
fi
if [ ! -d "$here/node_modules/playwright-core" ]; then
  echo "browser tests: npm ci in tests/browser"
  (cd "$here" && npm ci --no-audit --no-fund --loglevel=error)
fi

# Under the sanitizer build: fontconfig's caches are not scenetree's leaks.
if [ -f "$source_dir/tests/lsan.supp" ]; then
  export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$source_dir/tests/lsan.supp:print_suppressions=0}
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/scenetree-browser.XXXXXX")
trap 'rm -rf "$work"' EXIT

# The walkthroughs under test: the demo (KD1, the lecture's algorithm, in
# English) and KD1 exact with the mailbox, written in Czech.
"$binary" demo -o "$work/demo" >/dev/null
"$binary" walkthrough "$source_dir/exercises/KD1.json" -o "$work/exact" --mode exact --mailbox --lang cs 2>/dev/null

# Scene-graph walkthroughs: the lecture's lights (sequential, lights and
# appearances) in Czech, SG4's graph (the evaluation order) in English, each
# beside its evaluation trace from `scenegraph eval --trace`.
for graph in lecture-lights:cs sg4:en; do
  name=${graph%%:*}
  lang=${graph##*:}
  "$binary" scenegraph walkthrough "$source_dir/exercises/scenegraphs/$name.json" -o "$work/sg-$name.html" \
    --lang "$lang" 2>/dev/null
  "$binary" scenegraph eval "$source_dir/exercises/scenegraphs/$name.json" -o "$work/sg-$name.eval.json" \
    --trace "$work/sg-$name.trace.json"
done
export SCENETREE_SG_PAGES="[{\"name\": \"lecture-lights, Czech\", \"lang\": \"cs\", \"page\": \"$work/sg-lecture-lights.html\", \"trace\": \"$work/sg-lecture-lights.trace.json\"}, {\"name\": \"SG4, English\", \"lang\": \"en\", \"page\": \"$work/sg-sg4.html\", \"trace\": \"$work/sg-sg4.trace.json\"}]"

# The playground: KD1 (the default) and a scene, when the binary has it
# (built with emscripten); otherwise its tests are skipped.
playground="$work/playground.html"
if ! "$binary" playground -o "$playground" >/dev/null 2>"$work/playground.err"; then
  echo "browser tests: no playground ($(cat "$work/playground.err"))"
  playground=""
else
  "$binary" playground "$source_dir/exercises/scenes/sd1.json" -o "$work/playground-scene.html" >/dev/null
  # Every exercise of the catalogue that is about a structure (the others,
  # scene graphs and bounding volumes, are refused with exit code 2).
  mkdir -p "$work/playground-exercises"
  for exercise in "$source_dir"/exercises/*.json; do
    name=$(basename "$exercise" .json)
    [ "$name" = catalogue ] && continue
    "$binary" playground "$exercise" -o "$work/playground-exercises/$name.html" >/dev/null 2>&1 || true
  done
fi
export SCENETREE_PLAYGROUND="$playground"
export SCENETREE_PLAYGROUND_SCENE="$work/playground-scene.html"
export SCENETREE_PLAYGROUND_EXERCISES="$work/playground-exercises"
export SCENETREE_BINARY="$binary"
export SCENETREE_SOURCE_DIR="$source_dir"
if [ "${SCENETREE_UPDATE_SCREENSHOT:-0}" = 1 ]; then
  export SCENETREE_PLAYGROUND_SHOTS="$source_dir/docs/images"
fi

screenshot="$work/player.png"
if [ "${SCENETREE_UPDATE_SCREENSHOT:-0}" = 1 ]; then
  screenshot="$source_dir/docs/images/player.png"
fi

export SCENETREE_DEMO_DIR="$work/demo"
export SCENETREE_EXACT_DIR="$work/exact"
export SCENETREE_SCREENSHOT="$screenshot"
export SCENETREE_WORK_DIR="$work"
cd "$here"
node --test --test-concurrency=1 ./*.test.mjs
