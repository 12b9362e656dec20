# The bounding-volume exercises BVC1 and CH1: the reference in both forms
# scores full, a student's mistake is named with its figure, sheets and
# variants; hostile submissions are read as 0 points with their line and
# column, hostile exercise files exit 2 with one line.
# bash volume_exercises.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

# A hull that leaves out a corner of A, a circle too small for B.
cat >"$TMP/novak.txt" <<'TXT'
student xnovak01
circle A center 5, 4.5 radius 4.72
aabb A 1 1 9 8
obb A (2.66, -0.07) (9.98, 5.78) (7.73, 8.59) (0.41, 2.73)
kdop A (9, 5) (9, 7) (8, 8) (6, 8) (1, 3) (1, 2) (2, 1) (5, 1)
hull A (1, 2) (3, 1) (9, 5) (9, 7) (7, 8)
tightest A hull obb kdop aabb circle
TXT
expect_exit 0 "$ST" grade BVC1 "$TMP/novak.txt" -o "$TMP/out"
expect_stdout_match '^xnovak01	'
G=$TMP/out/xnovak01/grade.json
expect_json_value "the hull's mistake first" "$G" '[d["first_mistake"]["part"], d["first_mistake"]["where"]]' '["A hull", "line 6, column 1"]'
expect_json_value "the corner named" "$G" '"its corner (2, 4) lies 0.71 outside" in d["first_mistake"]["why"]["en"] and "vrchol [2; 4] leží 0,71 vně" in d["first_mistake"]["why"]["cs"]' true
expect_json_value "B missing" "$G" '[t["output"] for t in d["tests"] if t["name"] == "B circle"]' '["missing"]'
expect_png "$TMP/out/xnovak01/A-hull.png"
expect_file "$TMP/out/xnovak01/A-hull.pdf"
expect_exit 0 "$ST" grade BVC1 "$TMP/novak.txt" -o "$TMP/out-cs" --lang cs
expect_json_value "Czech feedback" "$TMP/out-cs/xnovak01/grade.json" 'd["feedback"][0].startswith("A: konvexní obal")' true

# CH1: a node left out.
"$ST" exercise solve CH1 --text | grep -v -e '^leaf 2\.1 ' -e '^student' >"$TMP/ch.txt"
expect_exit 0 "$ST" grade CH1 "$TMP/ch.txt" -o "$TMP/ch"
expect_json_value "node 2.1 named" "$TMP/ch/ch/grade.json" '[d["first_mistake"]["part"], "Node 2.1 is missing" in d["first_mistake"]["why"]["en"]]' '["nodes", true]'
expect_png "$TMP/ch/ch/node-2.1.png"

# CH1, the question: 2-4 is full, 1-4 and 2-8 half of its point, each with its reason.
"$ST" exercise solve CH1 --text >"$TMP/ch-ref.txt"
if grep -q '^children 2-4$' "$TMP/ch-ref.txt"; then pass; else fail "the reference answers children 2-4"; fi
for answer in 1-4 2-8; do
  CASE="children $answer"
  sed "s/^children 2-4\$/children $answer/; s/^student .*/student c$answer/" "$TMP/ch-ref.txt" >"$TMP/c$answer.txt"
  expect_exit 0 "$ST" grade CH1 "$TMP/c$answer.txt" -o "$TMP/chq"
  expect_stdout_match "^c$answer	9\.5/10\$"
  expect_exit 0 "$ST" grade CH1 "$TMP/c$answer.txt" -o "$TMP/chq-cs" --lang cs
done
CASE=""
expect_json_value "1-4: half the point" "$TMP/chq/c1-4/grade.json" '[(t["score"], t["max_score"]) for t in d["tests"] if t["name"] == "children"]' '[[0.5, 1]]'
expect_json_value "1-4: why, in English and Czech" "$TMP/chq/c1-4/grade.json" '"never has just 1 child" in d["first_mistake"]["why"]["en"] and "jediného potomka" in d["first_mistake"]["why"]["cs"]' true
expect_json_value "2-8: why, in English and Czech" "$TMP/chq/c2-8/grade.json" '"octants of a box in 3D" in d["first_mistake"]["why"]["en"] and "oktanty kvádru ve 3D" in d["first_mistake"]["why"]["cs"]' true
expect_exit 0 "$ST" grade CH1 "$TMP/ch-ref.txt" -o "$TMP/chq"
expect_stdout_match '	10/10$'

# Sheets: PDF of 2 pages, PNG task and solution, SVG.
for id in BVC1 CH1; do
  CASE=$id
  expect_exit 0 "$ST" exercise sheet $id -o "$TMP/$id.pdf"
  expect_pdf_pages "$TMP/$id.pdf" 2
  expect_exit 0 "$ST" exercise sheet $id --lang cs -o "$TMP/$id.png"
  expect_png "$TMP/$id.png"
  expect_png "$TMP/$id-solution.png"
  expect_exit 0 "$ST" exercise sheet $id -o "$TMP/$id.svg"
  expect_svg "$TMP/$id-solution.svg"
done
CASE=""

# Hostile submissions: read as 0 points, the feedback names the line and column.
i=0
while IFS= read -r line; do
  i=$((i + 1))
  CASE="bad $i: $line"
  printf '%s\n' "$line" >"$TMP/bad$i.txt"
  expect_exit 0 "$ST" grade BVC1 "$TMP/bad$i.txt" -o "$TMP/bad"
  expect_stdout_match "^bad$i	0/10	\\(not read\\)$"
  expect_json_value "line and column" "$TMP/bad/bad$i/grade.json" '"bad'$i'.txt: line 1, column " in d["feedback"][0] and d["read"] == False' true
done <<'LINES'
circle A center 1, 2
circle A center nan, 2 radius 1
circle A center 1, 2 radius inf
circle A center 1e999, 2 radius 1
aabb A 3 3 1 1
obb A (1, 2) (3, 4) (5, 6)
kdop A (0, 0) (1, 1)
hull A
tightest A sphere
node 0.4 center 1, 1 radius 1
children 3-1
circle center 1, 2 radius 3
LINES
CASE=""
printf '{"format": "scenetree/submission@1", "volumes": [{"object": "A", "hull": []}]}' >"$TMP/empty-hull.json"
expect_exit 0 "$ST" grade BVC1 "$TMP/empty-hull.json" -o "$TMP/bad"
expect_json_value "JSON pointer" "$TMP/bad/empty-hull/grade.json" '"/volumes/0/hull" in d["feedback"][0]' true

# Hostile exercise files: exit 2, one line naming the file and the member.
sed 's|"scenes/bvc1.json"|"'"$SRC"'/exercises/scenes/bvc1.json"|' "$SRC/exercises/BVC1.json" >"$TMP/bvc1.json"
sed 's/"area_zero": 0.3/"area_zero": 0.01/' "$TMP/bvc1.json" >"$TMP/x1.json"
expect_error 2 'x1\.json: /params: area_zero must be greater' "$ST" grade "$TMP/x1.json" "$TMP/novak.txt"
sed 's/"enclose_tolerance": 0.02/"enclose_tolerance": 7/' "$TMP/bvc1.json" >"$TMP/x2.json"
expect_error 2 'x2\.json: /params/enclose_tolerance' "$ST" exercise sheet "$TMP/x2.json" -o "$TMP/x2.pdf"
sed 's/"points": 10/"points": 10, "rubric": {"steps": 1}/' "$TMP/bvc1.json" >"$TMP/x3.json"
expect_error 2 'x3\.json: /rubric' "$ST" exercise solve "$TMP/x3.json"
sed -e 's/"max_depth": 4/"max_depth": 4, "leaf_edges": 2/' -e "s|\"scenes/|\"$SRC/exercises/scenes/|" \
  -e "s|\"trees/|\"$SRC/exercises/trees/|" "$SRC/exercises/KD1.json" >"$TMP/x4.json"
expect_error 2 'x4\.json: /params/leaf_edges: only the bounding-volume exercises' "$ST" exercise solve "$TMP/x4.json"

# Variants: the same seed gives the same files; each one grades its own solution full.
expect_exit 0 "$ST" exercise variants CH1 --count 2 --seed 3 -o "$TMP/va"
expect_exit 0 "$ST" exercise variants CH1 --count 2 --seed 3 -o "$TMP/vb"
for f in CH1-v01.json CH1-v02-solution.txt CH1-v02-sheet.pdf; do
  if cmp -s "$TMP/va/$f" "$TMP/vb/$f"; then pass; else fail "$f differs between two runs"; fi
done
expect_exit 0 "$ST" grade "$TMP/va/CH1-v02.json" "$TMP/va/CH1-v02-solution.txt"
expect_stdout_match '^reference	10/10$'
finish
