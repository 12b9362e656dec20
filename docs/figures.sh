#!/usr/bin/env bash
# Remakes every figure that README.md and the pages of docs/ show, with the
# commands printed beside the figures on those pages.
#   bash docs/figures.sh [path/to/scenetree]      (default build/bin/scenetree)
# Run it from the repository's folder. The commands run as the pages print
# them, in a temporary folder that sees the repository's `exercises/` and
# `docs/` (so `-o docs/images/...` writes into docs/images/); the frames
# chosen from a walkthrough are copied into docs/images/ (English) and
# docs/images/cs/ (`--lang cs`). The player's screenshot, docs/images/player.png,
# is taken by the browser tests (Chromium, Node.js); set SCENETREE_SKIP_PLAYER=1
# to leave it as it is. The pages of the Beamer decks (docs/examples/beamer/,
# beamer.md) are compiled and drawn when pdflatex with Beamer and pdftoppm
# are installed, and left as they are otherwise.
set -euo pipefail

if [ ! -f docs/figures.sh ] || [ ! -d exercises ]; then
  echo "figures: run from the repository's folder: bash docs/figures.sh [path/to/scenetree]" >&2
  exit 2
fi
binary=${1:-build/bin/scenetree}
if [ ! -x "$binary" ]; then
  echo "figures: $binary is not an executable (build it first, or pass its path)" >&2
  exit 2
fi
binary=$(realpath "$binary")
repo=$(pwd)
images="$repo/docs/images"
mkdir -p "$images/cs"

work=$(mktemp -d "${TMPDIR:-/tmp}/scenetree-figures.XXXXXX")
trap 'rm -rf "$work"' EXIT

# The commands below are the pages' own: `scenetree` is the binary given.
scenetree() { "$binary" "$@"; }

# A folder in which the pages' commands run: exercises/ and docs/ are the
# repository's, everything else they write stays in the temporary folder.
workdir() {
  mkdir -p "$work/$1"
  ln -s "$repo/exercises" "$work/$1/exercises"
  ln -s "$repo/docs" "$work/$1/docs"
  cd "$work/$1"
}
# frame SOURCE TARGET: copies a frame of a walkthrough into docs/images/.
frame() {
  cp "$1" "$images/$2"
  echo "figures: docs/images/$2 <- $1"
}
made() { echo "figures: docs/images/$1"; }
# deck NAME PAGE IMAGE [PAGE IMAGE ...]: compiles docs/examples/beamer/NAME.tex
# in the current folder with pdfLaTeX (twice: the footline counts the
# frames), stops on an overfull or underfull box, and draws each PAGE into
# docs/images/IMAGE (pdftoppm, 60 dpi). scenetree needs no TeX: without
# pdflatex, Beamer or pdftoppm the images are left as they are.
deck() {
  local name=$1
  shift
  if ! command -v pdflatex >/dev/null || ! command -v pdftoppm >/dev/null ||
    ! kpsewhich beamer.cls >/dev/null 2>&1; then
    while [ $# -gt 1 ]; do
      echo "figures: docs/images/$2 left as it is (no pdflatex with Beamer, or no pdftoppm)"
      shift 2
    done
    return
  fi
  cp "$repo/docs/examples/beamer/$name.tex" .
  local run
  for run in 1 2; do
    if ! pdflatex -interaction=nonstopmode -halt-on-error "$name.tex" >/dev/null; then
      tail -n 20 "$name.log" >&2
      echo "figures: pdflatex $name.tex failed" >&2
      exit 1
    fi
  done
  if grep -E 'Overfull|Underfull' "$name.log" >&2; then
    echo "figures: $name.tex: a box does not fit (above)" >&2
    exit 1
  fi
  while [ $# -gt 1 ]; do
    pdftoppm -png -r 60 -f "$1" -l "$1" -singlefile "$name.pdf" "$images/${2%.png}"
    made "$2"
    shift 2
  done
}

# ---------------------------------------------------------------- English
workdir en

# README.md, traversal.md: the KD1 walkthrough (the lecture's mode).
scenetree walkthrough exercises/KD1.json -o kd1 --png >/dev/null
frame kd1/frames/step-02.png kd1-step-02.png
frame kd1/frames/step-04.png kd1-step-04.png
frame kd1/frames/step-06.png kd1-step-06.png

# traversal.md
scenetree build exercises/scenes/sd1.json --split sah -o sd1-sah.json 2>/dev/null
scenetree render sd1-sah.json --scene exercises/scenes/sd1.json -o docs/images/sd1-sah.png
made sd1-sah.png
scenetree render exercises/trees/kd1.json --scene exercises/scenes/sd1.json -o docs/images/kd1-tree.png
made kd1-tree.png
scenetree walkthrough exercises/KD1.json --ray 0.5,9,1,-0.1 -o kd1-ray2 --png >/dev/null
frame kd1-ray2/frames/step-04.png kd1-ray2-step-04.png
scenetree walkthrough docs/examples/lecture-wrong.json --tree docs/examples/lecture-wrong-tree.json --mode lecture -o lw-lecture --png >/dev/null
frame lw-lecture/frames/step-03.png lecture-wrong-lecture-step-03.png
scenetree walkthrough docs/examples/lecture-wrong.json --tree docs/examples/lecture-wrong-tree.json --mode exact -o lw-exact --png >/dev/null
frame lw-exact/frames/step-04.png lecture-wrong-exact-step-04.png
scenetree walkthrough docs/examples/degenerate.json --tree docs/examples/degenerate-tree.json --ray 0 --mode exact -o deg --png >/dev/null
frame deg/frames/step-02.png degenerate-along-cut-step-02.png

# quadtree.md
scenetree build exercises/scenes/sd1.json --structure quadtree --max-depth 3 -o qt1.json 2>/dev/null
scenetree render qt1.json --scene exercises/scenes/sd1.json -o docs/images/qt1-tree.png
made qt1-tree.png
scenetree walkthrough exercises/QT1.json -o qt1 --png >/dev/null
frame qt1/frames/step-02.png qt1-step-02.png
frame qt1/frames/step-11.png qt1-step-11.png
scenetree walkthrough docs/examples/lecture-wrong.json --structure quadtree --max-depth 1 --ray 1,3,1,0.3 --mode lecture -o qt-lw --png >/dev/null
frame qt-lw/frames/step-04.png lecture-wrong-quadtree-step-04.png

# bvh.md
scenetree build exercises/scenes/bv1.json --structure bvh -o bv1.json 2>/dev/null
scenetree render bv1.json --scene exercises/scenes/bv1.json -o docs/images/bv1-tree.png
made bv1-tree.png
scenetree build exercises/scenes/bv1.json --structure bvh --method median -o bv1-median.json 2>/dev/null
scenetree render bv1-median.json --scene exercises/scenes/bv1.json -o docs/images/bv1-median-tree.png
made bv1-median-tree.png
scenetree walkthrough exercises/BT1.json -o bt1 --png >/dev/null
frame bt1/frames/step-02.png bt1-step-02.png
frame bt1/frames/step-05.png bt1-step-05.png
frame bt1/frames/step-07.png bt1-step-07.png
scenetree walkthrough exercises/scenes/bv1.json --structure bvh --method median --ray 0.5,1.8,1,0 --mode lecture -o bvm --png >/dev/null
frame bvm/frames/step-05.png bv1-median-lecture-step-05.png
scenetree locate exercises/scenes/bv1.json --structure bvh --point 9.5,7.5 --figure docs/images/bv1-locate.png
made bv1-locate.png

# grid.md
scenetree build exercises/scenes/sd1.json --structure grid -o sd1-grid.json 2>/dev/null
scenetree render sd1-grid.json --scene exercises/scenes/sd1.json -o docs/images/sd1-grid.png
made sd1-grid.png
scenetree walkthrough exercises/scenes/sd1.json --structure grid -o grid --png >/dev/null
frame grid/frames/step-04.png sd1-grid-step-04.png
scenetree walkthrough docs/examples/lecture-wrong.json --structure grid --cells 2,1 --mode lecture -o grid-lw --png >/dev/null
frame grid-lw/frames/step-02.png lecture-wrong-grid-step-02.png

# beamer.md and cs/beamer.md (the theme draws in Czech)
scenetree walkthrough exercises/KD1.json --theme docs/examples/theme-slides.json -o kd1-slides --png >/dev/null
frame kd1-slides/frames/step-04.png theme-slides-step-04.png

# beamer.md, "A figure under a frame title": the frames of the two decks
# (the 16:9 deck's full frame is kd1/ above), the decks, a page each.
scenetree walkthrough exercises/KD1.json --theme docs/examples/theme-figure-16x9.json -o kd1-figure >/dev/null
scenetree walkthrough exercises/KD1.json --theme docs/examples/theme-figure-4x3.json -o kd1-4x3 >/dev/null
scenetree walkthrough exercises/KD1.json --theme docs/examples/theme-figure-16x10.json -o kd1-16x10 >/dev/null
deck kd1-figure-169 1 beamer-169-title.png 2 beamer-169-plain.png
deck kd1-figure-43 1 beamer-43-title.png 2 beamer-43-16x10.png

# formats.md
scenetree render docs/examples/lecture-kd.json -o docs/images/lecture-kd-scene.png
made lecture-kd-scene.png

# bsp.md
scenetree build exercises/scenes/bsp1.json --structure bsp -o bsp1.json 2>/dev/null
scenetree render bsp1.json --scene exercises/scenes/bsp1.json -o docs/images/bsp1-tree.png
made bsp1-tree.png
scenetree walkthrough exercises/BSP1.json -o bsp1 --png >/dev/null
frame bsp1/frames/step-04.png bsp1-step-04.png

# volumes.md
scenetree volumes exercises/scenes/bv-shapes.json -o docs/images/volumes-bv-shapes.png
made volumes-bv-shapes.png
scenetree volumes exercises/scenes/bv-shapes.json --object wedge -o docs/images/volumes-wedge.png
made volumes-wedge.png

# grading.md: the task sheet of KD1, page 1 (the task) and page 2 (the solution)
scenetree exercise sheet KD1 -o docs/images/sheet-kd1.png >/dev/null
made sheet-kd1.png
made sheet-kd1-solution.png

# grading.md, "Bounding volumes": BVC1's solution page and a graded mistake
scenetree exercise sheet BVC1 -o docs/images/sheet-bvc1.png >/dev/null
made sheet-bvc1.png
made sheet-bvc1-solution.png
scenetree grade BVC1 docs/examples/grading/bvc1-xnovak01.txt -o grades-bvc1 >/dev/null
frame grades-bvc1/xnovak01/A-hull.png grade-bvc1-hull.png
# grading.md, "What a student gets": a later mistake and a missing reference
scenetree grade KD1 docs/examples/grading/kd1-two-mistakes.txt -o grades-kd1 >/dev/null
frame grades-kd1/xnovak03/KD1-step-03-given.png grade-kd1-two-mistakes-step-03-given.png
scenetree grade SD1 docs/examples/grading/sd1-missing-reference.txt -o grades-sd1 >/dev/null
frame grades-sd1/xdvora03/kdtree-given.png grade-sd1-missing-reference.png
scenetree grade SG4 docs/examples/grading/sg4-pointer-red.txt -o grades-sg4 >/dev/null
frame grades-sg4/xnovak04/SG4-expected.png grade-sg4-expected.png
scenetree grade SG1 docs/examples/grading/sg1-world-legs.json -o grades-sg1 >/dev/null
frame grades-sg1/xnovak05/SG1-given.png grade-sg1-world-legs-given.png
# docs/cs/grading.md: the same figures of the mistakes in Czech
scenetree grade BVC1 docs/examples/grading/bvc1-xnovak01.txt --lang cs -o grades-bvc1-cs >/dev/null
frame grades-bvc1-cs/xnovak01/A-hull.png cs/grade-bvc1-hull.png
scenetree grade KD1 docs/examples/grading/kd1-two-mistakes.txt --lang cs -o grades-kd1-cs >/dev/null
frame grades-kd1-cs/xnovak03/KD1-step-03-given.png cs/grade-kd1-two-mistakes-step-03-given.png
scenetree grade SD1 docs/examples/grading/sd1-missing-reference.txt --lang cs -o grades-sd1-cs >/dev/null
frame grades-sd1-cs/xdvora03/kdtree-given.png cs/grade-sd1-missing-reference.png
scenetree grade SG4 docs/examples/grading/sg4-pointer-red.txt --lang cs -o grades-sg4-cs >/dev/null
frame grades-sg4-cs/xnovak04/SG4-expected.png cs/grade-sg4-expected.png
scenetree grade SG1 docs/examples/grading/sg1-world-legs.json --lang cs -o grades-sg1-cs >/dev/null
frame grades-sg1-cs/xnovak05/SG1-given.png cs/grade-sg1-world-legs-given.png
# volume-trees.md, "The exercise CH1": its solution page
scenetree exercise sheet CH1 -o docs/images/sheet-ch1.png >/dev/null
made sheet-ch1.png
made sheet-ch1-solution.png

# volume-trees.md
scenetree build docs/examples/circle-body.json --structure circletree -o circle-body-ct.json 2>/dev/null
scenetree render circle-body-ct.json --scene docs/examples/circle-body.json -o docs/images/circle-body-circletree.png
made circle-body-circletree.png
scenetree build docs/examples/circle-body.json --structure obbtree -o circle-body-ot.json 2>/dev/null
scenetree render circle-body-ot.json --scene docs/examples/circle-body.json -o docs/images/circle-body-obbtree.png
made circle-body-obbtree.png
scenetree walkthrough docs/examples/circle-body.json --structure circletree -o circle-body --png >/dev/null
frame circle-body/frames/step-02.png circle-body-step-02.png
frame circle-body/frames/step-05.png circle-body-step-05.png

# scenegraph.md
scenetree scenegraph render exercises/scenegraphs/sg4.json -o docs/images/sg4-overview.png
made sg4-overview.png
scenetree scenegraph render exercises/scenegraphs/lecture-pointer.json -o docs/images/lecture-pointer.png
made lecture-pointer.png
scenetree scenegraph render exercises/scenegraphs/sg4.json --step 23 -o docs/images/sg4-step-23.png
made sg4-step-23.png
scenetree scenegraph render exercises/scenegraphs/lecture-wood.json --view scene -o docs/images/lecture-wood-scene.png
made lecture-wood-scene.png

# ---------------------------------------------------------------- Czech
workdir cs

# cs/traversal.md
scenetree build exercises/scenes/sd1.json --split sah -o sd1-sah.json 2>/dev/null
scenetree render sd1-sah.json --scene exercises/scenes/sd1.json --lang cs -o docs/images/cs/sd1-sah.png
made cs/sd1-sah.png
scenetree render exercises/trees/kd1.json --scene exercises/scenes/sd1.json --lang cs -o docs/images/cs/kd1-tree.png
made cs/kd1-tree.png
scenetree walkthrough exercises/KD1.json --lang cs -o kd1 --png >/dev/null
frame kd1/frames/step-02.png cs/kd1-step-02.png
frame kd1/frames/step-04.png cs/kd1-step-04.png
frame kd1/frames/step-06.png cs/kd1-step-06.png
scenetree walkthrough exercises/KD1.json --ray 0.5,9,1,-0.1 --lang cs -o kd1-ray2 --png >/dev/null
frame kd1-ray2/frames/step-04.png cs/kd1-ray2-step-04.png
scenetree walkthrough docs/examples/lecture-wrong.json --tree docs/examples/lecture-wrong-tree.json --mode lecture --lang cs -o lw-lecture --png >/dev/null
frame lw-lecture/frames/step-03.png cs/lecture-wrong-lecture-step-03.png
scenetree walkthrough docs/examples/lecture-wrong.json --tree docs/examples/lecture-wrong-tree.json --mode exact --lang cs -o lw-exact --png >/dev/null
frame lw-exact/frames/step-04.png cs/lecture-wrong-exact-step-04.png
scenetree walkthrough docs/examples/degenerate.json --tree docs/examples/degenerate-tree.json --ray 0 --mode exact --lang cs -o deg --png >/dev/null
frame deg/frames/step-02.png cs/degenerate-along-cut-step-02.png

# cs/quadtree.md
scenetree build exercises/scenes/sd1.json --structure quadtree --max-depth 3 -o qt1.json 2>/dev/null
scenetree render qt1.json --scene exercises/scenes/sd1.json --lang cs -o docs/images/cs/qt1-tree.png
made cs/qt1-tree.png
scenetree walkthrough exercises/QT1.json --lang cs -o qt1 --png >/dev/null
frame qt1/frames/step-02.png cs/qt1-step-02.png
frame qt1/frames/step-11.png cs/qt1-step-11.png
scenetree walkthrough docs/examples/lecture-wrong.json --structure quadtree --max-depth 1 --ray 1,3,1,0.3 --mode lecture --lang cs -o qt-lw --png >/dev/null
frame qt-lw/frames/step-04.png cs/lecture-wrong-quadtree-step-04.png

# cs/bvh.md
scenetree build exercises/scenes/bv1.json --structure bvh -o bv1.json 2>/dev/null
scenetree render bv1.json --scene exercises/scenes/bv1.json --lang cs -o docs/images/cs/bv1-tree.png
made cs/bv1-tree.png
scenetree build exercises/scenes/bv1.json --structure bvh --method median -o bv1-median.json 2>/dev/null
scenetree render bv1-median.json --scene exercises/scenes/bv1.json --lang cs -o docs/images/cs/bv1-median-tree.png
made cs/bv1-median-tree.png
scenetree walkthrough exercises/BT1.json --lang cs -o bt1 --png >/dev/null
frame bt1/frames/step-02.png cs/bt1-step-02.png
frame bt1/frames/step-05.png cs/bt1-step-05.png
frame bt1/frames/step-07.png cs/bt1-step-07.png
scenetree walkthrough exercises/scenes/bv1.json --structure bvh --method median --ray 0.5,1.8,1,0 --mode lecture --lang cs -o bvm --png >/dev/null
frame bvm/frames/step-05.png cs/bv1-median-lecture-step-05.png
scenetree locate exercises/scenes/bv1.json --structure bvh --point 9.5,7.5 --lang cs --figure docs/images/cs/bv1-locate.png
made cs/bv1-locate.png

# cs/grid.md
scenetree build exercises/scenes/sd1.json --structure grid -o sd1-grid.json 2>/dev/null
scenetree render sd1-grid.json --scene exercises/scenes/sd1.json --lang cs -o docs/images/cs/sd1-grid.png
made cs/sd1-grid.png
scenetree walkthrough exercises/scenes/sd1.json --structure grid --lang cs -o grid --png >/dev/null
frame grid/frames/step-04.png cs/sd1-grid-step-04.png
scenetree walkthrough docs/examples/lecture-wrong.json --structure grid --cells 2,1 --mode lecture --lang cs -o grid-lw --png >/dev/null
frame grid-lw/frames/step-02.png cs/lecture-wrong-grid-step-02.png

# cs/bsp.md
scenetree walkthrough exercises/BSP1.json -o bsp1 --png --lang cs >/dev/null
frame bsp1/frames/step-04.png cs/bsp1-step-04.png

# cs/beamer.md, „Obrázek pod titulkem framu“ (the 16:9 deck's full frame is kd1/ above)
scenetree walkthrough exercises/KD1.json --theme docs/examples/theme-figure-16x9.json --lang cs -o kd1-figure >/dev/null
scenetree walkthrough exercises/KD1.json --theme docs/examples/theme-figure-4x3.json --lang cs -o kd1-4x3 >/dev/null
scenetree walkthrough exercises/KD1.json --theme docs/examples/theme-figure-16x10.json --lang cs -o kd1-16x10 >/dev/null
deck kd1-figure-169-cs 1 cs/beamer-169-title.png 2 cs/beamer-169-plain.png
deck kd1-figure-43-cs 1 cs/beamer-43-title.png 2 cs/beamer-43-16x10.png

# cs/volumes.md
scenetree volumes exercises/scenes/bv-shapes.json --lang cs -o docs/images/cs/volumes-bv-shapes.png
made cs/volumes-bv-shapes.png
scenetree volumes exercises/scenes/bv-shapes.json --object wedge --lang cs -o docs/images/cs/volumes-wedge.png
made cs/volumes-wedge.png

# cs/grading.md
scenetree exercise sheet KD1 --lang cs -o docs/images/cs/sheet-kd1.png >/dev/null
made cs/sheet-kd1.png
made cs/sheet-kd1-solution.png
scenetree exercise sheet BVC1 --lang cs -o docs/images/cs/sheet-bvc1.png >/dev/null
made cs/sheet-bvc1.png
made cs/sheet-bvc1-solution.png

# cs/volume-trees.md
scenetree build docs/examples/circle-body.json --structure circletree -o circle-body-ct.json 2>/dev/null
scenetree render circle-body-ct.json --scene docs/examples/circle-body.json --lang cs -o docs/images/cs/circle-body-circletree.png
made cs/circle-body-circletree.png
scenetree build docs/examples/circle-body.json --structure obbtree -o circle-body-ot.json 2>/dev/null
scenetree render circle-body-ot.json --scene docs/examples/circle-body.json --lang cs -o docs/images/cs/circle-body-obbtree.png
made cs/circle-body-obbtree.png
scenetree walkthrough docs/examples/circle-body.json --structure circletree --lang cs -o circle-body --png >/dev/null
frame circle-body/frames/step-02.png cs/circle-body-step-02.png
frame circle-body/frames/step-05.png cs/circle-body-step-05.png

# cs/scenegraph.md
scenetree scenegraph render exercises/scenegraphs/sg4.json --lang cs -o docs/images/cs/sg4-overview.png
made cs/sg4-overview.png
scenetree scenegraph render exercises/scenegraphs/sg4.json --step 23 --lang cs -o docs/images/cs/sg4-step-23.png
made cs/sg4-step-23.png

# ---------------------------------------------------------------- performance.md
# The scaling plot, drawn from the 2D ray benchmark's results kept in
# docs/examples/bench/ray2d.json (that file is remade by the command in
# performance.md, "The 2D ray benchmark"; scenetree-bench-plot is built
# beside scenetree-bench).
cd "$repo"
plot="$(dirname "$binary")/scenetree-bench-plot"
if [ -x "$plot" ]; then
  "$plot" docs/examples/bench/ray2d.json docs/images/ray2d-scaling.png
  made ray2d-scaling.png
else
  echo "figures: docs/images/ray2d-scaling.png left as it is ($plot not built)"
fi

# ---------------------------------------------------------------- the player
# README.md, player.md: the demo's index.html at #step=6, taken by the
# browser tests.
cd "$repo"
if [ "${SCENETREE_SKIP_PLAYER:-0}" = 1 ]; then
  echo "figures: docs/images/player.png left as it is (SCENETREE_SKIP_PLAYER=1)"
else
  SCENETREE_UPDATE_SCREENSHOT=1 bash tests/browser/run.sh "$binary" . >/dev/null
  made player.png
fi
echo "figures: done"
