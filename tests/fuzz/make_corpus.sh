#!/usr/bin/env bash
# Remakes the seed corpus of the fuzz harnesses (tests/fuzz/corpus/NAME/)
# from the shipped exercises, the examples and what the command writes:
#   bash tests/fuzz/make_corpus.sh build/bin/scenetree
# Needs jq. Seeds above 8 KiB are left out (the harnesses' -max_len).
set -euo pipefail
scenetree=$(realpath "$1")
cd "$(dirname "$0")/../.."
out=tests/fuzz/corpus
rm -rf "$out"
for h in exercise render scene scenegraph_json scenegraph_text structures submission_json \
         submission_text theme trace tree; do
  mkdir -p "$out/$h"
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

seed() {  # seed HARNESS NAME < content
  local file="$out/$1/$2"
  cat >"$file"
  if [ "$(wc -c <"$file")" -gt 8192 ]; then rm "$file"; fi
}

scenes=()
for f in exercises/scenes/*.json docs/examples/*.json docs/examples/bad/*.json; do
  case "$(jq -r '.format? // empty' "$f" 2>/dev/null || true)" in
    scenetree/scene@1) scenes+=("$f") ;;
  esac
done
for f in "${scenes[@]}" docs/examples/bad/trailing-comma.json; do
  seed scene "$(basename "$f")" <"$f"
  seed structures "$(basename "$f")" <"$f"
done
for f in docs/examples/theme-*.json docs/examples/bad/theme-comment.json; do
  seed theme "$(basename "$f")" <"$f"
done
for f in exercises/*.json docs/examples/bad/exercise-missing-scene.json; do
  [ "$(basename "$f")" = catalogue.json ] && continue
  seed exercise "$(basename "$f")" <"$f"
done
for f in exercises/scenegraphs/*.json; do seed scenegraph_json "$(basename "$f")" <"$f"; done
for f in tests/golden/data/*.trace.json; do
  [ "$(jq -r .structure "$f")" = scenegraph ] && continue
  seed trace "golden-$(basename "$f")" <"$f"
done

# Trees and traces of every structure over a few scenes; a trace drawn with
# each example theme.
structures=(kdtree quadtree bvh grid bsp circletree obbtree)
themes=(docs/examples/theme-*.json)
i=0
for scene in exercises/scenes/sd1.json exercises/scenes/bsp1.json exercises/scenes/ch1.json \
             docs/examples/circle-body.json docs/examples/degenerate.json; do
  stem=$(basename "$scene" .json)
  for s in "${structures[@]}"; do
    if "$scenetree" build "$scene" --structure "$s" --max-depth 4 -o "$tmp/tree.json" 2>/dev/null; then
      jq -c -n --slurpfile scene "$scene" --slurpfile tree "$tmp/tree.json" \
        '{scene: $scene[0], tree: $tree[0]}' | seed tree "$stem-$s.json"
    fi
    if "$scenetree" trace "$scene" --structure "$s" --max-depth 3 -o "$tmp/trace.json" 2>/dev/null; then
      seed trace "$stem-$s.json" <"$tmp/trace.json"
      theme=${themes[$((i % ${#themes[@]}))]}
      i=$((i + 1))
      jq -c -n --slurpfile trace "$tmp/trace.json" --slurpfile theme "$theme" \
        '{trace: $trace[0], theme: $theme[0]}' | seed render "$stem-$s.json"
    fi
  done
done

# The reference solutions of every exercise, as JSON and in the notation.
for f in exercises/*.json; do
  [ "$(basename "$f")" = catalogue.json ] && continue
  id=$(jq -r .id "$f")
  if [[ "$(jq -r .kind "$f")" == scenegraph* ]]; then
    "$scenetree" exercise solve "$id" | seed submission_json "$id.json"
    "$scenetree" exercise solve "$id" --text | seed scenegraph_text "$id.txt"
  else
    "$scenetree" exercise solve "$id" | seed submission_json "$id.json"
    "$scenetree" exercise solve "$id" --text | seed submission_text "$id.txt"
  fi
done
for f in docs/examples/grading/*.txt; do seed submission_text "$(basename "$f")" <"$f"; done
for h in "$out"/*; do echo "$(ls "$h" | wc -l) seeds in $h"; done
