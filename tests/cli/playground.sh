# scenetree playground: the page (KD1 by default, an exercise, a scene), its
# language, refused inputs; built without emscripten, the command says how
# to get the page (exit 1). The page itself runs in tests/browser/.
# bash playground.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

run "$ST" playground -o "$TMP/probe.html"
if [ "$RC" -eq 1 ] && grep -q "without the playground's WebAssembly core" "$ERR"; then
  # A build without emscripten: one error line, exit 1, no page.
  expect_error 1 "emscripten.*docs/playground\.md" "$ST" playground -o "$TMP/none.html"
  expect_no_file "$TMP/none.html"
  finish
fi

# --- the default: KD1 on its own tree, in English ---------------------------
P=$TMP/kd1.html
expect_exit 0 "$ST" playground -o "$P"
expect_stderr_empty
expect_stdout_match "KD1"
expect_file "$P" 1000000
page_json() {
  "$PY" - "$1" <<'PYEOF'
import json, re, sys
text = open(sys.argv[1], encoding="utf-8").read()
m = re.search(r'<script type="application/json" id="initial-document">(.*?)</script>', text, re.S)
print(json.dumps(json.loads(m.group(1)), ensure_ascii=False))
PYEOF
}
page_json "$P" > "$TMP/kd1.json"
expect_json_value "KD1 is embedded" "$TMP/kd1.json" 'd["document"]["id"]' "KD1"
expect_json_value "as an exercise" "$TMP/kd1.json" 'd["document"]["format"]' "scenetree/exercise@1"
expect_json_value "self-contained: its scene embedded" "$TMP/kd1.json" 'd["document"]["scene"]["format"]' "scenetree/scene@1"
expect_json_value "English" "$TMP/kd1.json" 'd["options"]["language"]' "en"
expect_eq "the page's language" "$(grep -c '<html lang="en">' "$P")" 1
expect_eq "the core is embedded, its wasm inside" "$(grep -c 'data:application/octet-stream;base64,AGFzbQ' "$P")" 1
expect_eq "no placeholder left" "$(grep -c '{{[a-z]*}}' "$P")" 0
expect_eq "nothing fetched from elsewhere" "$(grep -cE '(src|href)="https?:' "$P")" 0

# --- an exercise in Czech, a scene --------------------------------------------
expect_exit 0 "$ST" playground "$SRC/exercises/QT1.json" -o "$TMP/qt1.html" --lang cs
page_json "$TMP/qt1.html" > "$TMP/qt1.json"
expect_json_value "QT1" "$TMP/qt1.json" 'd["document"]["kind"]' "quadtree-traversal"
expect_json_value "Czech" "$TMP/qt1.json" 'd["options"]["language"]' "cs"
expect_stdout_match "Hřiště"
expect_exit 0 "$ST" playground "$SRC/exercises/scenes/sd1.json" -o "$TMP/sd1.html"
page_json "$TMP/sd1.html" > "$TMP/sd1.json"
expect_json_value "a scene" "$TMP/sd1.json" 'd["document"]["format"]' "scenetree/scene@1"
expect_json_value "its bodies" "$TMP/sd1.json" '[o["id"] for o in d["document"]["objects"]]' '["A", "B", "C", "D"]'

# A '<' in a name cannot end the script element that holds the document.
cat > "$TMP/angle.json" <<'JSON'
{"format": "scenetree/scene@1", "name": "</script><b>x", "objects": [{"id": "<A>", "rect": [0, 0, 1, 1]}]}
JSON
expect_exit 0 "$ST" playground "$TMP/angle.json" -o "$TMP/angle.html"
expect_eq "no '</script><b>' from the input" "$(grep -c '</script><b>' "$TMP/angle.html")" 0
page_json "$TMP/angle.html" > "$TMP/angle-doc.json"
expect_json_value "the name reads back" "$TMP/angle-doc.json" 'd["document"]["name"]' "</script><b>x"

# --- refused ----------------------------------------------------------------
expect_error 2 "SG1\.json: /kind: .*scenegraph-build" "$ST" playground "$SRC/exercises/SG1.json" -o "$TMP/x.html"
expect_error 2 "BVC1\.json: /kind: .*volumes" "$ST" playground "$SRC/exercises/BVC1.json" -o "$TMP/x.html"
expect_error 2 "bad\.json: line 1" bash -c "printf '{\"format\":' > '$TMP/bad.json'; '$ST' playground '$TMP/bad.json' -o '$TMP/x.html'"
expect_error 2 "radius-string\.json: /objects/1/circle/radius" "$ST" playground "$SRC/docs/examples/bad/radius-string.json" -o "$TMP/x.html"
expect_error 1 "" "$ST" playground -o "$TMP/no/such/dir/x.html"
expect_no_file "$TMP/x.html"

finish
