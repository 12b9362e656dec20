# Czech figures write every number with a decimal comma: scenes, trees and
# traces of every structure, point queries, bounding volumes, scene graphs,
# task sheets and the grader's figures, drawn to PDF with --lang cs and read
# back with pdftotext. The same figures in English keep their decimal points.
# bash czech_figures.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

EX=$SRC/exercises
if ! command -v pdftotext >/dev/null 2>&1; then
  echo "cli.czech_figures: skipped (no pdftotext)" >&2
  exit 0
fi

# no_decimal_point PDF [SKIP]: no "7.5" in its text (a decimal comma
# instead); SKIP an extended regex of what is no number there (the quadrant
# paths 2.1, 3.2.0 of a circle hierarchy).
no_decimal_point() {
  local text skip=${2:-}
  if ! text=$(pdftotext -layout "$1" - 2>/dev/null); then
    fail "$1: pdftotext cannot read it"
    return
  fi
  local bad
  [ -n "$skip" ] && text=$(printf '%s\n' "$text" | sed -E "s/$skip/ /g")
  bad=$(printf '%s\n' "$text" | grep -nE '[0-9]\.[0-9]' | head -5)
  if [ -z "$bad" ]; then pass; else fail "$1: a decimal point in Czech text:"$'\n'"$bad"; fi
}
# has_decimal_point PDF: the English figure has one (so that the check above
# looks at figures with fractions at all).
has_decimal_point() {
  if pdftotext -layout "$1" - 2>/dev/null | grep -qE '[0-9]\.[0-9]'; then pass; else
    fail "$1: the English figure has no decimal point, the Czech check proves nothing"
  fi
}

# Traces of every structure over SD1 (frames with t, P_N, P_F, the walk panel).
for s in kdtree quadtree bvh grid bsp; do
  CASE="trace $s"
  expect_exit 0 "$ST" trace "$EX/scenes/sd1.json" --structure $s -o "$TMP/$s.json"
  expect_exit 0 "$ST" render "$TMP/$s.json" --lang cs -o "$TMP/$s-cs.pdf"
  no_decimal_point "$TMP/$s-cs.pdf"
done
CASE="trace kdtree, mailbox"
expect_exit 0 "$ST" trace "$EX/scenes/sd1.json" --structure kdtree --mailbox -o "$TMP/mb.json"
expect_exit 0 "$ST" render "$TMP/mb.json" --lang cs -o "$TMP/mb-cs.pdf"
no_decimal_point "$TMP/mb-cs.pdf"
expect_exit 0 "$ST" render "$TMP/kdtree.json" -o "$TMP/kdtree-en.pdf"
has_decimal_point "$TMP/kdtree-en.pdf"

# A scene and a tree with tick labels of halves (a scene 0..3 wide).
CASE="ticks"
cat >"$TMP/small.json" <<'JSON'
{"format": "scenetree/scene@1", "bounds": [0, 0, 3, 2],
 "objects": [{"id": "A", "rect": [0.5, 0.5, 1.25, 1.5]}, {"id": "B", "circle": {"center": [2.2, 1], "radius": 0.4}}],
 "rays": [{"origin": [0.1, 1.9], "direction": [1, -0.45]}]}
JSON
expect_exit 0 "$ST" render "$TMP/small.json" --lang cs -o "$TMP/small-cs.pdf"
no_decimal_point "$TMP/small-cs.pdf"
expect_exit 0 "$ST" render "$TMP/small.json" -o "$TMP/small-en.pdf"
has_decimal_point "$TMP/small-en.pdf"
expect_exit 0 "$ST" trace "$TMP/small.json" --structure kdtree -o "$TMP/small-trace.json"
expect_exit 0 "$ST" render "$TMP/small-trace.json" --lang cs -o "$TMP/small-trace-cs.pdf"
no_decimal_point "$TMP/small-trace-cs.pdf"

# Bounding volumes and the volume hierarchies.
CASE="volumes"
expect_exit 0 "$ST" volumes "$EX/scenes/bvc1.json" --lang cs -o "$TMP/volumes-cs.pdf"
no_decimal_point "$TMP/volumes-cs.pdf"
expect_exit 0 "$ST" volumes "$EX/scenes/bvc1.json" -o "$TMP/volumes-en.pdf"
has_decimal_point "$TMP/volumes-en.pdf"

# Scene graphs: the overview, every evaluation step.
for g in sg3 lecture-lights; do
  CASE="scenegraph $g"
  expect_exit 0 "$ST" scenegraph render "$EX/scenegraphs/$g.json" --lang cs -o "$TMP/$g-cs.pdf"
  no_decimal_point "$TMP/$g-cs.pdf"
  expect_exit 0 "$ST" scenegraph render "$EX/scenegraphs/$g.json" --frames --lang cs -o "$TMP/$g-frames-cs.pdf"
  no_decimal_point "$TMP/$g-frames-cs.pdf"
done

# The grader's figure of a mistake, its title the Czech feedback.
CASE="grade figure"
cat >"$TMP/novak.txt" <<'TXT'
student xnovak01
circle A center 5, 4.5 radius 4.72
aabb A 1 1 9 8
obb A (2.66, -0.07) (9.98, 5.78) (7.73, 8.59) (0.41, 2.73)
kdop A (9, 5) (9, 7) (8, 8) (6, 8) (1, 3) (1, 2) (2, 1) (5, 1)
hull A (1, 2) (3, 1) (9, 5) (9, 7) (7, 8)
tightest A hull obb kdop aabb circle
TXT
expect_exit 0 "$ST" grade BVC1 "$TMP/novak.txt" -o "$TMP/g-cs" --lang cs
no_decimal_point "$TMP/g-cs/xnovak01/A-hull.pdf"
expect_json_value "Czech feedback has decimal commas" "$TMP/g-cs/xnovak01/grade.json" \
  '[f for f in d["feedback"] if __import__("re").search(r"[0-9][.][0-9]", f)]' '[]'
expect_json_value "the report itself keeps numbers" "$TMP/g-cs/xnovak01/grade.json" 'isinstance(d["score"], (int, float))' true

# Every exercise's task sheet and solution.
for f in "$EX"/[A-Z]*.json; do
  id=$(basename "$f" .json)
  CASE="sheet $id"
  expect_exit 0 "$ST" exercise sheet "$id" --lang cs -o "$TMP/sheet-$id-cs.pdf"
  case $id in
    CH1) no_decimal_point "$TMP/sheet-$id-cs.pdf" '(^|[ (,])[0-3](\.[0-3])+\*?' ;;
    *) no_decimal_point "$TMP/sheet-$id-cs.pdf" ;;
  esac
done
CASE=""

finish
