# scenetree volumes: the volumes@1 file of a small scene (its members and
# values worked out by hand), the figures in SVG, PNG and PDF, --object,
# --rays, --k, and wrong input (exit 2, one error line).
# bash volumes.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

SHAPES=$SRC/exercises/scenes/bv-shapes.json
cat >"$TMP/small.json" <<'JSON'
{"format": "scenetree/scene@1", "name": "small",
 "objects": [{"id": "R", "rect": [0, 0, 4, 2]},
             {"id": "T", "polygon": [[0, 0], [4, 0], [0, 3]]},
             {"id": "O", "circle": {"center": [10, 10], "radius": 1}},
             {"id": "S", "segment": [[0, 0], [3, 4]]}]}
JSON

# --- the JSON file ------------------------------------------------------------------
expect_exit 0 "$ST" volumes "$TMP/small.json" -o "$TMP/v.json"
expect_stderr_empty
expect_json "$TMP/v.json"
expect_json_value "format" "$TMP/v.json" 'd["format"]' "scenetree/volumes@1"
expect_json_value "one entry per object" "$TMP/v.json" '[o["id"] for o in d["objects"]]' '["R", "T", "O", "S"]'
expect_json_value "members" "$TMP/v.json" 'list(d["objects"][0])' \
  '["id", "circle", "aabb", "obb", "kdop", "hull", "area", "tightness", "measures"]'
# R: the 4 x 2 box is its own AABB, OBB, k-DOP and hull; circle radius sqrt(5)
expect_json_value "R aabb" "$TMP/v.json" 'd["objects"][0]["aabb"]' '[0, 0, 4, 2]'
expect_json_value "R circle" "$TMP/v.json" 'd["objects"][0]["circle"]["center"]' '[2, 1]'
expect_json_value "R circle radius sqrt(5), at full precision" "$TMP/v.json" \
  'abs(d["objects"][0]["circle"]["radius"] - 5 ** 0.5) < 1e-15' true
expect_json_value "R obb" "$TMP/v.json" 'd["objects"][0]["obb"]' '{"axes": [[1, 0], [0, 1]], "center": [2, 1], "half": [2, 1]}'
expect_json_value "R tightness" "$TMP/v.json" '[d["objects"][0]["tightness"][k] for k in ("aabb", "hull", "kdop", "obb")]' \
  '[1, 1, 1, 1]'
expect_json_value "R circle's tightness 5 pi / 8, at full precision" "$TMP/v.json" \
  'abs(d["objects"][0]["tightness"]["circle"] - 5 * 3.141592653589793 / 8) < 1e-15' true
# T: the right triangle's circle stands on its hypotenuse: centre (2, 1.5), radius 2.5
# (its 8-DOP: the slab at 135 degrees reaches down to (4, 0): -4 / sqrt(2), at full precision)
expect_json_value "T circle" "$TMP/v.json" 'd["objects"][1]["circle"]' '{"center": [2, 1.5], "radius": 2.5}'
expect_json_value "T hull" "$TMP/v.json" 'd["objects"][1]["hull"]' '[[0, 0], [4, 0], [0, 3]]'
expect_json_value "T areas" "$TMP/v.json" '[d["objects"][1]["area"][k] for k in ("shape", "aabb", "hull")]' '[6, 12, 6]'
expect_json_value "T 8-DOP" "$TMP/v.json" '[d["objects"][1]["kdop"]["k"], d["objects"][1]["kdop"]["min"][:3]]' '[8, [0, 0, 0]]'
expect_json_value "T 8-DOP's slab at 135 degrees" "$TMP/v.json" \
  'abs(d["objects"][1]["kdop"]["min"][3] + 8 ** 0.5) < 1e-15' true
# O: a circle is its own circle; the AABB and OBB are the 2 x 2 square
expect_json_value "O circle" "$TMP/v.json" 'd["objects"][2]["circle"]' '{"center": [10, 10], "radius": 1}'
expect_json_value "O areas" "$TMP/v.json" '[d["objects"][2]["area"][k] for k in ("aabb", "obb")]' '[4, 4]'
expect_json_value "O hull: the 64-gon around it" "$TMP/v.json" 'len(d["objects"][2]["hull"])' 64
# S: no area, so no tightness
expect_json_value "S tightness" "$TMP/v.json" 'sorted(set(d["objects"][3]["tightness"].values()), key=str)' '[null]'
expect_json_value "S obb" "$TMP/v.json" 'd["objects"][3]["obb"]["half"]' '[2.5, 0]'
expect_json_value "measures" "$TMP/v.json" \
  'all(o["measures"]["rays"] == 1000 and 0 <= o["measures"]["misses"] <= 1000 and all(v is None or 0 <= v <= 1 for v in o["measures"]["false_maybe"].values()) for o in d["objects"])' true
expect_json_value "R: its own boxes let no missing ray through" "$TMP/v.json" \
  '[d["objects"][0]["measures"]["false_maybe"][k] for k in ("aabb", "hull")]' '[0, 0]'

# stdout without -o; the same rays every run
expect_exit 0 "$ST" volumes "$TMP/small.json"
check "stdout is the same file" cmp -s "$OUT" "$TMP/v.json"
# --object, --rays 0 (no measures), --k 12
expect_exit 0 "$ST" volumes "$TMP/small.json" --object T --rays 0 --k 12 -o "$TMP/t.json"
expect_json_value "--object T" "$TMP/t.json" '[o["id"] for o in d["objects"]]' '["T"]'
expect_json_value "--rays 0: no measures" "$TMP/t.json" '"measures" in d["objects"][0]' false
expect_json_value "--k 12" "$TMP/t.json" '[d["objects"][0]["kdop"]["k"], len(d["objects"][0]["kdop"]["max"])]' '[12, 6]'
expect_exit 0 "$ST" volumes "$TMP/small.json" --rays 50 -o "$TMP/r.json"
expect_json_value "--rays 50" "$TMP/r.json" 'd["objects"][0]["measures"]["rays"]' 50

# --- the figures -----------------------------------------------------------------------
for ext in svg png pdf; do
  expect_exit 0 "$ST" volumes "$SHAPES" -o "$TMP/all.$ext"
  expect_stderr_empty
  expect_exit 0 "$ST" volumes "$SHAPES" --object bar -o "$TMP/bar.$ext"
done
expect_svg "$TMP/all.svg"
expect_svg "$TMP/bar.svg"
check "all.svg is well-formed XML" "$PY" -c 'import sys, xml.dom.minidom as m; m.parse(sys.argv[1])' "$TMP/all.svg"
expect_png "$TMP/all.png"
expect_png "$TMP/bar.png"
expect_pdf_pages "$TMP/all.pdf" 1
expect_pdf_pages "$TMP/bar.pdf" 1
pdftotext "$TMP/bar.pdf" "$TMP/bar.txt" 2>/dev/null
check "the legend names the volumes" grep -q '8-DOP' "$TMP/bar.txt"
check "the legend has the tightness" grep -q 'tightness' "$TMP/bar.txt"
pdftotext "$TMP/all.pdf" "$TMP/all.txt" 2>/dev/null
check "the table lists every object" bash -c 'for id in bar wheel crate ell wedge rod; do grep -q "$id" "$1" || exit 1; done' _ "$TMP/all.txt"
expect_exit 0 "$ST" volumes "$SHAPES" --object wheel --lang cs -o "$TMP/wheel-cs.pdf"
pdftotext "$TMP/wheel-cs.pdf" "$TMP/wheel-cs.txt" 2>/dev/null
check "--lang cs: těsnost" grep -q 'těsnost' "$TMP/wheel-cs.txt"

# --- a huge polygon: the measures' rays are capped (a second, not minutes) ---------------
"$PY" - "$TMP/huge.json" <<'PYEOF'
import json, math, sys
n = 200000
pts = [[50 + (40 if i % 2 else 36) * math.cos(2 * math.pi * i / n),
        50 + (30 if i % 2 else 27) * math.sin(2 * math.pi * i / n)] for i in range(n)]
json.dump({"format": "scenetree/scene@1", "objects": [{"id": "huge", "polygon": pts}]},
          open(sys.argv[1], "w"))
PYEOF
expect_exit 0 "$ST" volumes "$TMP/huge.json" -o "$TMP/huge-volumes.json"
expect_stderr_line '^scenetree: note: huge: [0-9]+ rays instead of 1000'
expect_json_value "capped rays" "$TMP/huge-volumes.json" "100 <= d['objects'][0]['measures']['rays'] < 1000" true
expect_json_value "the hull of the huge polygon" "$TMP/huge-volumes.json" "len(d['objects'][0]['hull']) > 1000" true

# --- wrong input --------------------------------------------------------------------------
expect_error 2 '--object: no object "Z" in .*small.json \(its objects are R, T, O, S\)' \
  "$ST" volumes "$TMP/small.json" --object Z -o "$TMP/no.json"
expect_no_file "$TMP/no.json"
expect_error 2 'unknown output format "\.txt"' "$ST" volumes "$TMP/small.json" -o "$TMP/no.txt"
expect_no_file "$TMP/no.txt"
expect_error 2 '--k: .*even' "$ST" volumes "$TMP/small.json" --k 7
expect_error 2 '--k' "$ST" volumes "$TMP/small.json" --k 2
expect_error 2 '--rays' "$ST" volumes "$TMP/small.json" --rays -1
expect_error 2 'missing\.json' "$ST" volumes "$TMP/missing.json"
echo '{"format": "scenetree/scene@1", "objects": [{"id": "A", "circle": {"center": [0, 0], "radius": -1}}]}' >"$TMP/bad.json"
expect_error 2 'bad\.json: /objects/0/circle/radius' "$ST" volumes "$TMP/bad.json"
echo '{"format": "scenetree/scene@1", "objects": [{"id": "A", "rect": [0, 0, 1, 1]},]}' >"$TMP/broken.json"
expect_error 2 'broken\.json: line 1, column' "$ST" volumes "$TMP/broken.json"
echo '{"format": "scenetree/scene@1", "objects": []}' >"$TMP/empty.json"
expect_error 2 'empty\.json: /objects: the scene has no objects' "$ST" volumes "$TMP/empty.json"
expect_error 2 'SCENE' "$ST" volumes

finish
