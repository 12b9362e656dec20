# The limits of docs/limits.md: an input just past each one is refused with
# exit 2 and one error line that names the limit; an input at the limit
# (where it is cheap to make) is accepted.
# bash limits.sh /path/to/scenetree /path/to/source-dir
source "$(dirname "$0")/lib.sh"

RUN_TIMEOUT=120
D=$TMP/data
mkdir -p "$D"
SCENE=$SRC/exercises/scenes/sd1.json

# past NAME REGEX cmd...: exit 2, one error line matching REGEX.
past() {
  CASE=$1
  local regex=$2
  shift 2
  expect_error 2 "$regex" "$@"
  CASE=""
}
# at NAME cmd...: exit 0.
at() {
  CASE=$1
  shift
  expect_exit 0 "$@"
  CASE=""
}
py() { "$PY" -c "$@"; }

# ==== every JSON file ========================================================
truncate -s 64M "$D/64mib.json"
truncate -s $((64 * 1024 * 1024 + 1)) "$D/64mib-and-a-byte.json"
past "a file over 64 MiB" '64mib-and-a-byte\.json: .*too large: more than 64 MiB' \
  "$ST" build "$D/64mib-and-a-byte.json"
# At 64 MiB the file is read (and refused for what it holds, not its size).
past "a file of 64 MiB is read" '64mib\.json: line [0-9]+, column [0-9]+: ' "$ST" build "$D/64mib.json"

nested() {  # nested DEPTH: a scene whose "x-deep" extension member nests DEPTH arrays in all
  py "import sys; d=int(sys.argv[1]) - 1
print('{\"format\": \"scenetree/scene@1\", \"x-deep\": ' + '[' * d + ']' * d + ', \"objects\": []}')" "$1"
}
nested 512 >"$D/depth-512.json"
nested 513 >"$D/depth-513.json"
at "512 nested arrays and objects" "$ST" build "$D/depth-512.json"
past "513 nested arrays and objects" 'depth-513\.json: line 1, column [0-9]+: .*nested deeper than 512' \
  "$ST" build "$D/depth-513.json"

elements() {  # elements N: a scene whose extension member is an array of N zeros
  py "import sys; n=int(sys.argv[1])
sys.stdout.write('{\"format\": \"scenetree/scene@1\", \"objects\": [], \"x-long\": [' + ','.join(['0'] * n) + ']}')" "$1"
}
elements 1000000 >"$D/elements-1000000.json"
elements 1000001 >"$D/elements-1000001.json"
at "an array of 1000000 elements" "$ST" build "$D/elements-1000000.json"
past "an array of 1000001 elements" 'elements-1000001\.json: /x-long: .*more than 1000000 elements' \
  "$ST" build "$D/elements-1000001.json"

coordinate() {  # coordinate X: one box with a corner at x = X
  printf '{"format": "scenetree/scene@1", "objects": [{"id": "A", "rect": [0, 0, %s, 1]}]}\n' "$1"
}
coordinate 1e15 >"$D/x-1e15.json"
coordinate 1.0000000000000002e15 >"$D/x-past-1e15.json"
at "a coordinate of 1e15" "$ST" build "$D/x-1e15.json"
past "a coordinate past 1e15" 'x-past-1e15\.json: /objects/0/rect/2: .*between -1e15 and 1e15' \
  "$ST" build "$D/x-past-1e15.json"

# ==== tree files =============================================================
deep_tree() {  # deep_tree DEPTH: a kD-tree whose leftmost leaf lies at DEPTH
  py "import sys; d=int(sys.argv[1])
node = '{\"objects\": []}'
for i in reversed(range(d)):
    node = '{\"split\": {\"axis\": \"x\", \"at\": %r}, \"children\": [%s, {\"objects\": []}]}' % (16.0 / 2 ** (i + 1), node)
print('{\"format\": \"scenetree/tree@1\", \"structure\": \"kdtree\", \"bounds\": [0, 0, 16, 10], \"root\": ' + node + '}')" "$1"
}
deep_tree 64 >"$D/tree-64.json"
deep_tree 65 >"$D/tree-65.json"
at "a tree 64 levels deep" "$ST" render "$D/tree-64.json" --scene "$SCENE" -o "$TMP/tree-64.svg"
past "a tree 65 levels deep" 'tree-65\.json: /root(/children/0)+: .*deeper than 64 levels' \
  "$ST" render "$D/tree-65.json" --scene "$SCENE" -o "$TMP/tree-65.svg"

grid_tree() {  # grid_tree NX NY
  printf '{"format": "scenetree/tree@1", "structure": "grid", "bounds": [0, 0, 16, 10], "cells": [%s, %s]}\n' "$1" "$2"
}
grid_tree 1024 1025 >"$D/grid-past.json"
past "a grid of more than 1048576 cells" 'grid-past\.json: /cells: .*at most 1048576 cells' \
  "$ST" render "$D/grid-past.json" --scene "$SCENE" -o "$TMP/grid.svg"

bvh_children() {  # bvh_children N: a BVH root with N leaves
  py "import sys; n=int(sys.argv[1])
leaf = '{\"box\": [0, 0, 1, 1], \"objects\": []}'
print('{\"format\": \"scenetree/tree@1\", \"structure\": \"bvh\", \"root\": {\"box\": [0, 0, 16, 10], \"children\": [' + ', '.join([leaf] * n) + ']}}')" "$1"
}
bvh_children 64 >"$D/bvh-64.json"
bvh_children 65 >"$D/bvh-65.json"
past "a BVH node with 65 children" 'bvh-65\.json: /root/children: expected an array of 1 to 64 elements, got 65' \
  "$ST" render "$D/bvh-65.json" --scene "$SCENE" -o "$TMP/bvh.svg"

# ==== the command's options ==================================================
at "--max-depth 64" "$ST" build "$SCENE" --max-depth 64 -o "$TMP/t64.json"
past "--max-depth 65" 'max-depth.*64' "$ST" build "$SCENE" --max-depth 65
past "variants --count 100" 'count.*99' "$ST" exercise variants KD1 --count 100 --seed 1 -o "$TMP/v"

# ==== submissions (scenetree grade) ==========================================
# A submission past a limit is not read: 0 points, "read": false, and the
# error line as the report's reason; the other submissions are graded (exit 0).
# not_read NAME FILE REGEX: FILE graded, its report names the limit.
not_read() {
  CASE=$1
  local stem
  stem=$(basename "$2" .txt)
  rm -rf "$TMP/graded"
  expect_exit 0 "$ST" grade KD1 "$2" -o "$TMP/graded"
  expect_json_value "read" "$TMP/graded/$stem/grade.json" 'd["read"]' false
  expect_json_value "the limit named" "$TMP/graded/$stem/grade.json" \
    "__import__('re').search(r'$3', d['tests'][0]['output']) is not None" true
  CASE=""
}
# read_ok NAME FILE: FILE is read.
read_ok() {
  CASE=$1
  rm -rf "$TMP/graded"
  expect_exit 0 "$ST" grade KD1 "$2" -o "$TMP/graded"
  expect_json_value "read" "$(ls "$TMP"/graded/*/grade.json | head -n 1)" 'd["read"]' true
  CASE=""
}
"$ST" exercise solve KD1 --text >"$D/kd1.txt"
{ cat "$D/kd1.txt"; py "print('# ' + 'x' * (1024 * 1024))"; } >"$D/over-1mib.txt"
not_read "a submission over 1 MiB" "$D/over-1mib.txt" 'over-1mib\.txt: the submission is larger than 1 MiB'
steps() {  # steps N: a KD1 submission of N steps
  py "import sys; n=int(sys.argv[1])
print('student limits')
for i in range(n): print('1: both; stack 2 A')
print('result C')" "$1"
}
steps 2000 >"$D/steps-2000.txt"
steps 2001 >"$D/steps-2001.txt"
read_ok "a submission of 2000 steps" "$D/steps-2000.txt"
not_read "a submission of 2001 steps" "$D/steps-2001.txt" 'steps-2001\.txt: line 2002.*more than 2000 steps'
name() {  # name N: a KD1 submission whose student's name has N letters
  { py "import sys; print('student ' + 'a' * int(sys.argv[1]))" "$1"; tail -n +3 "$D/kd1.txt"; }
}
name 200 >"$D/name-200.txt"
name 201 >"$D/name-201.txt"
read_ok "a name of 200 bytes" "$D/name-200.txt"
not_read "a name of 201 bytes" "$D/name-201.txt" 'name-201\.txt: line 1.*longer than 200 bytes'

# ==== scene graphs (scenetree scenegraph) ====================================
graph_depth() {  # graph_depth D: a chain of groups, the shape at depth D
  py "import sys; d=int(sys.argv[1])
node = '{\"type\": \"shape\", \"id\": \"s\", \"rect\": [0, 0, 1, 1]}'
for i in range(d - 1, -1, -1):
    node = '{\"type\": \"group\", \"id\": \"g%d\", \"children\": [%s]}' % (i, node)
print('{\"format\": \"scenetree/scenegraph@1\", \"root\": ' + node + '}')" "$1"
}
graph_depth 200 >"$D/graph-200.json"
graph_depth 201 >"$D/graph-201.json"
at "a scene graph 200 levels deep" "$ST" scenegraph check "$D/graph-200.json"
past "a scene graph 201 levels deep" 'graph-201\.json: .*200' "$ST" scenegraph check "$D/graph-201.json"
doubling() {  # doubling N: each level two pointers to the one below
  py "import sys; n=int(sys.argv[1])
nodes = ['{\"type\": \"group\", \"id\": \"l0\", \"children\": [{\"type\": \"shape\", \"id\": \"s\", \"rect\": [0, 0, 1, 1]}]}']
for i in range(1, n + 1):
    nodes.append('{\"type\": \"group\", \"id\": \"l%d\", \"children\": [{\"type\": \"use\", \"id\": \"a%d\", \"ref\": \"l%d\"}, {\"type\": \"use\", \"id\": \"b%d\", \"ref\": \"l%d\"}]}' % (i, i, i - 1, i, i - 1))
print('{\"format\": \"scenetree/scenegraph@1\", \"root\": {\"type\": \"group\", \"id\": \"root\", \"children\": [{\"type\": \"group\", \"id\": \"defs\", \"children\": [' + ', '.join(nodes[:-1]) + ']}, ' + nodes[-1] + ']}}')" "$1"
}
# Every level is drawn too: 2^(N+1) - 1 drawables in all.
doubling 15 >"$D/drawables-65535.json"
doubling 16 >"$D/drawables-131071.json"
at "65535 drawables" "$ST" scenegraph eval "$D/drawables-65535.json" -o "$TMP/e1.json"
past "131071 drawables" 'drawables-131071\.json: /root(/children/[0-9]+)+: the pointers multiply the drawn shapes beyond 100000' \
  "$ST" scenegraph eval "$D/drawables-131071.json" -o "$TMP/e2.json"

finish
