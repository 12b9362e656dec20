# What a person sees, over the whole catalogue (`exercise list`), in English
# and Czech: every page of every task sheet, of every walkthrough PDF and of
# every grading figure has ink, the task page of a spatial exercise shows the bodies in their fill
# colour, and no task page shows the answer (the solution's heading, result,
# statistics or steps). Blank pages once passed tests that only counted them.
# bash figures.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

FILL="#56b4e9"  # the default theme's body fill

# expect_pages PDF WHAT: every page has more than 2.5 % ink (a page with a
# heading and a task text alone has 1-1.5 %); sets FIRST_PAGE_FILL to the
# fill share of page 1.
expect_pages() {
  local stats page=0 ink hue
  FIRST_PAGE_FILL=""
  stats=$(pdf_page_colours "$1" "$FILL")
  if [ -z "$stats" ]; then
    fail "$2: no pages could be read from $1"
    return
  fi
  while read -r ink hue; do
    page=$((page + 1))
    [ -z "$FIRST_PAGE_FILL" ] && FIRST_PAGE_FILL=$hue
    if awk -v v="$ink" 'BEGIN { exit !(v > 2.5) }'; then pass; else fail "$2: page $page has $ink % ink"; fi
  done <<<"$stats"
}

ANSWER='Solution ·|Řešení ·|nearest hit [A-Z]|nejbližší průsečík [A-Z]|, no hit|žádný průsečík|leaves \(|listy: |nodes entered|navštíveno uzlů'

"$ST" exercise list >"$TMP/list" 2>/dev/null
expect_eq "the catalogue lists the exercises" "$(wc -l <"$TMP/list" | tr -d ' ')" \
  "$(json_get "$SRC/exercises/catalogue.json" 'len(d["exercises"])')"
while IFS=$'\t' read -r id kind _; do
  for lang in en cs; do
    CASE="$id $lang"
    pdf=$TMP/$id-$lang.pdf
    expect_exit 0 "$ST" exercise sheet "$id" --lang "$lang" -o "$pdf"
    expect_pages "$pdf" "sheet $id ($lang)"
    # The bodies in their colour: spatial exercises draw them with the theme's
    # fill (the scene graphs' own colours are checked by the render tests; the
    # volume exercises draw the shapes grey under their coloured volumes).
    case $kind in
      scenegraph-* | volumes | circletree-build) ;;
      *)
        if awk -v v="${FIRST_PAGE_FILL:-0}" 'BEGIN { exit !(v > 0.5) }'; then pass; else
          fail "sheet $id ($lang): the task page has ${FIRST_PAGE_FILL:-0} % of the bodies' fill"
        fi
        ;;
    esac
    # The task page shows no answer.
    pdftotext -f 1 -l 1 "$pdf" "$TMP/task.txt" 2>/dev/null
    shown=$(grep -oE "$ANSWER" "$TMP/task.txt" | head -n 1)
    if [ -n "$shown" ]; then fail "sheet $id ($lang): the task page shows the answer: $shown"; else pass; fi
    # A traversal: its walkthrough PDF, one page per step, every one drawn.
    case $kind in
      *-traversal)
        wt=$TMP/wt-$id-$lang
        expect_exit 0 "$ST" walkthrough "$SRC/exercises/$id.json" --lang "$lang" -o "$wt"
        expect_pages "$wt/walkthrough.pdf" "walkthrough $id ($lang)"
        expect_pdf_pages "$wt/walkthrough.pdf" "$(json_get "$wt/trace.json" 'len(d["steps"])')"
        ;;
    esac
  done
done <"$TMP/list"

# The grading figures: every exercise's reference solution with one mistake
# made in it, graded in both languages; every page of every figure has ink.
mutate() {
  "$PY" - "$1" "$2" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
def first_number(v):
    # Moves the first coordinate found by 1.5: a box, a volume, a transform.
    if isinstance(v, dict):
        for k in v:
            if isinstance(v[k], (int, float)) and not isinstance(v[k], bool):
                v[k] += 1.5
                return True
            if first_number(v[k]):
                return True
    if isinstance(v, list):
        for i, x in enumerate(v):
            if isinstance(x, (int, float)) and not isinstance(x, bool):
                v[i] = x + 1.5
                return True
            if first_number(x):
                return True
    return False
def drop_object(v):
    if isinstance(v, dict):
        if v.get("objects"):
            v["objects"].pop()
            return True
        return any(drop_object(x) for x in v.values())
    if isinstance(v, list):
        return any(drop_object(x) for x in v)
    return False
if d.get("steps"):
    steps = d["steps"]
    k = min(1, len(steps) - 1)
    if "case" in steps[k]:
        steps[k]["case"] = {"both": "near", "near": "far"}.get(steps[k]["case"], "both")
    elif len(steps) > 2:
        steps[1], steps[2] = steps[2], steps[1]
elif d.get("order"):
    d["order"][3], d["order"][4] = d["order"][4], d["order"][3]
elif not drop_object(d.get("tree", d.get("trees"))):
    first_number({k: v for k, v in d.items() if k not in ("format", "exercise", "student")})
d["student"] = "mistake"
json.dump(d, open(sys.argv[2], "w"))
PYEOF
}
while IFS=$'\t' read -r id kind _; do
  CASE="grading figures of $id"
  "$ST" exercise solve "$id" -o "$TMP/$id-solution.json" 2>/dev/null
  mutate "$TMP/$id-solution.json" "$TMP/$id-mistake.json"
  for lang in en cs; do
    out=$TMP/graded-$id-$lang
    expect_exit 0 "$ST" grade "$id" "$TMP/$id-mistake.json" --lang "$lang" -o "$out"
    figures=0
    for pdf in "$out"/mistake/*.pdf; do
      [ -e "$pdf" ] || continue
      figures=$((figures + 1))
      expect_pages "$pdf" "grading figure $(basename "$pdf") of $id ($lang)"
    done
    # (The evaluation order's mistakes have no figure yet: the feedback names
    # the step, and `scenegraph render --step N` draws it.)
    case $kind in
      scenegraph-order) ;;
      *) if [ "$figures" -gt 0 ]; then pass; else fail "grading $id ($lang): no figure of the mistake"; fi ;;
    esac
  done
done <"$TMP/list"
CASE=""
finish
