#!/usr/bin/env bash
# Writes the autograder zip that a course uploads to Gradescope ("Configure
# Autograder" > "Zip file upload"). docs/grading.md, "Gradescope".
#
#   bash lms/gradescope/make-autograder.sh KD1 [-o kd1-autograder.zip]
#        [--binary PATH] [--no-source] [--lang cs] [--visibility after_published]
#        [--no-images]
#
# EX is a built-in exercise (KD1) or an exercise file (copied into the zip).
# The zip holds setup.sh, run_autograder, exercise, options, the project's
# source (scenetree-src.tar.gz, built by setup.sh) and, with --binary, a
# prebuilt scenetree (bin/scenetree, used by setup.sh when it runs there).
set -euo pipefail

usage() {
  echo "usage: bash $0 EXERCISE [-o FILE.zip] [--binary PATH] [--no-source] [--lang en|cs]" \
    "[--visibility visible|after_due_date|after_published|hidden] [--no-images]" >&2
  exit 2
}

HERE=$(cd "$(dirname "$0")" && pwd)
TOP=$(cd "$HERE/../.." && pwd)
[ $# -ge 1 ] || usage
EXERCISE=$1
shift
OUT=""
BINARY=""
SOURCE_TAR=1
OPTIONS=()
while [ $# -gt 0 ]; do
  case "$1" in
    -o) [ $# -ge 2 ] || usage; OUT=$2; shift 2 ;;
    --binary) [ $# -ge 2 ] || usage; BINARY=$2; shift 2 ;;
    --no-source) SOURCE_TAR=0; shift ;;
    --lang)
      [ $# -ge 2 ] || usage
      case "$2" in en | cs) ;; *) echo "make-autograder.sh: --lang: en or cs, not $2" >&2; exit 2 ;; esac
      OPTIONS+=("--lang $2"); shift 2 ;;
    --visibility)
      [ $# -ge 2 ] || usage
      case "$2" in visible | after_due_date | after_published | hidden) ;;
        *) echo "make-autograder.sh: --visibility: visible, after_due_date, after_published or hidden, not $2" >&2; exit 2 ;;
      esac
      OPTIONS+=("--visibility $2"); shift 2 ;;
    --no-images) OPTIONS+=("--no-images"); shift ;;
    *) usage ;;
  esac
done

# The exercise must be one scenetree can grade: checked here, not on upload.
ST=${SCENETREE:-$(command -v scenetree || true)}
if [ -z "$BINARY" ] && [ "$SOURCE_TAR" = 0 ]; then
  echo "make-autograder.sh: --no-source needs --binary" >&2
  exit 2
fi
if [ -n "$BINARY" ]; then
  [ -x "$BINARY" ] || { echo "make-autograder.sh: not an executable: $BINARY" >&2; exit 2; }
  ST=$BINARY
fi
if [ -n "$ST" ]; then
  "$ST" exercise solve "$EXERCISE" -o /dev/null >/dev/null ||
    { echo "make-autograder.sh: $EXERCISE is not an exercise scenetree can solve" >&2; exit 2; }
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$HERE/setup.sh" "$HERE/run_autograder" "$work/"
chmod +x "$work/setup.sh" "$work/run_autograder"
if [ -f "$EXERCISE" ]; then
  name=$(basename "$EXERCISE")
  cp "$EXERCISE" "$work/$name"
  printf '%s\n' "$name" >"$work/exercise"
  stem=${name%.*}
  # Alone in the zip it must still read: its scene inside it, not beside it.
  if [ -n "$ST" ] && ! "$ST" exercise solve "$work/$name" -o /dev/null >/dev/null 2>&1; then
    echo "make-autograder.sh: $EXERCISE names files beside it; write it with its scene inside" \
      "(as scenetree exercise variants does)" >&2
    exit 2
  fi
else
  printf '%s\n' "$EXERCISE" >"$work/exercise"
  stem=$EXERCISE
fi
: >"$work/options"
for o in "${OPTIONS[@]+"${OPTIONS[@]}"}"; do printf '%s\n' "$o" >>"$work/options"; done
if [ -n "$BINARY" ]; then
  install -D -m 755 "$BINARY" "$work/bin/scenetree"
fi
if [ "$SOURCE_TAR" = 1 ]; then
  # What a build of the command needs (no tests, no docs).
  tar -czf "$work/scenetree-src.tar.gz" -C "$TOP" \
    --exclude=build --exclude='build-*' --exclude=.git \
    CMakeLists.txt VERSION LICENSE cmake lib viewer exercises
fi
[ -n "$OUT" ] || OUT=$(printf '%s' "$stem" | tr '[:upper:]' '[:lower:]')-autograder.zip
case "$OUT" in /*) ;; *) OUT=$PWD/$OUT ;; esac
rm -f "$OUT"
(cd "$work" && zip -q -r "$OUT" .)
echo "$OUT"
