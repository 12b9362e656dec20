#!/usr/bin/env bash
# Installs the build into a temporary prefix, then builds against it: a
# core-only consumer and a shared library (whose configure must look up none
# of the other components' dependencies), a consumer of every component, and
# the source tree as a subproject.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" >/dev/null

cmake -S "$source_dir/tests/package/core" -B "$work/core" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
for dependency in nlohmann_json_DIR PKG_CONFIG_EXECUTABLE CAIRO_FOUND; do
  if grep -q "^$dependency" "$work/core/CMakeCache.txt"; then
    echo "find_package(scenetree COMPONENTS core) looked up $dependency"
    exit 1
  fi
done
cmake --build "$work/core" >/dev/null
out=$("$work/core/consumer")
[ "$out" = "near 2.0" ] || { echo "core consumer: unexpected output: $out"; exit 1; }
out=$("$work/core/uses_shared")
[ "$out" = "shared 0 1" ] || { echo "shared library: unexpected output: $out"; exit 1; }
echo "package: COMPONENTS core works alone, in a program and in a shared library"

cmake -S "$source_dir/tests/package/all" -B "$work/all" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/all" >/dev/null
out=$("$work/all/consumer" "$work/frame.svg")
[ "$out" = "frames 4, result A" ] || { echo "full consumer: unexpected output: $out"; exit 1; }
grep -q '<svg' "$work/frame.svg" || { echo "full consumer: no SVG written"; exit 1; }
echo "package: every component works: $out"

# The examples of docs/library.md, built against the installed copy and run.
cmake -S "$source_dir/docs/examples/library" -B "$work/examples" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/examples" >/dev/null
ex=$work/examples
expect_out() {
  local want=$1
  shift
  local got
  got=$("$@") || { echo "docs/examples/library: $* failed"; exit 1; }
  [[ "$got" == *"$want"* ]] || { echo "docs/examples/library: $*: expected '$want', got: $got"; exit 1; }
}
expect_out "hit " "$ex/cast_ray"
expect_out "6.3" "$ex/record_trace"
expect_out "6.1: " "$ex/count_tracer"
"$ex/read_scene" "$source_dir/exercises/scenes/sd1.json" "$work/trace.json" &&
  grep -q '"scenetree/trace@1"' "$work/trace.json" || { echo "read_scene wrote no trace"; exit 1; }
expect_out "circle r 2.50, aabb 12.00, obb 12.00, 8-dop 7.50, hull 6.00" "$ex/volumes"
expect_out "steps 4, labels on step 1:" "$ex/draw_frame" "$work/frame1.svg"
grep -q '<svg' "$work/frame1.svg" || { echo "draw_frame wrote no SVG"; exit 1; }
expect_out "KD1 reference: 10/10" "$ex/grade_reference" "$work/prefix/share/scenetree/exercises/KD1.json"
echo "package: the seven examples of docs/library.md build and print what the docs say"

cmake -S "$source_dir/tests/package/subproject" -B "$work/sub" -DCMAKE_BUILD_TYPE=Debug \
  -DSCENETREE_SOURCE="$source_dir" -G Ninja >/dev/null
cmake --build "$work/sub" --target consumer >/dev/null
[ "$("$work/sub/consumer")" = "near 2.0" ] || { echo "subproject consumer failed"; exit 1; }
echo "package: add_subdirectory keeps the parent's build type and builds the library alone"
