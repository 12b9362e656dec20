#!/usr/bin/env bash
# Gradescope runs this once, as root, when it builds the autograder's image
# (Ubuntu 24.04). It installs scenetree into /usr/local:
#   - source/bin/scenetree (make-autograder.sh --binary): the runtime
#     libraries (Cairo, Pango, the DejaVu fonts) from apt, then the binary;
#     used when it runs here;
#   - else source/scenetree-src.tar.gz: the build tools and libraries from apt,
#     then a Release build (a few minutes).
# docs/grading.md, "Gradescope".
set -euo pipefail

ROOT=${AUTOGRADER_ROOT:-/autograder}
SOURCE=$ROOT/source
PREFIX=${SCENETREE_PREFIX:-/usr/local}
export DEBIAN_FRONTEND=noninteractive

runtime=(libcairo2 libpango-1.0-0 libpangocairo-1.0-0 libpangoft2-1.0-0 fonts-dejavu-core)
build=(build-essential cmake ninja-build pkg-config libcairo2-dev libpango1.0-dev
       nlohmann-json3-dev libcli11-dev)

apt-get update
apt-get install -y --no-install-recommends "${runtime[@]}"

if [ -x "$SOURCE/bin/scenetree" ] && "$SOURCE/bin/scenetree" --version >/dev/null 2>&1; then
  install -D -m 755 "$SOURCE/bin/scenetree" "$PREFIX/bin/scenetree"
else
  [ -f "$SOURCE/scenetree-src.tar.gz" ] || {
    echo "setup.sh: neither a working source/bin/scenetree nor source/scenetree-src.tar.gz" >&2
    exit 1
  }
  apt-get install -y --no-install-recommends "${build[@]}"
  work=$(mktemp -d)
  tar -xzf "$SOURCE/scenetree-src.tar.gz" -C "$work"
  cmake -S "$work" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DSCENETREE_BUILD_TESTS=OFF -DSCENETREE_BUILD_BENCH=OFF
  cmake --build "$work/build" --target scenetree -j "$(nproc)"
  # The exercises are compiled in: the binary is all there is to install.
  install -D -m 755 "$work/build/viewer/scenetree" "$PREFIX/bin/scenetree"
  rm -rf "$work"
fi
"$PREFIX/bin/scenetree" --version
