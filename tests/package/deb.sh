#!/usr/bin/env bash
# The Debian package: `cpack -G DEB` from the build, then what it holds and
# declares, and the command, the manual page, the completion and the
# pkg-config files taken out of it (dpkg -x; nothing is installed here).
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "deb: $*"; exit 1; }
version=$(head -n 1 "$source_dir/VERSION")

(cd "$build_dir" && cpack -G DEB -B "$work/out" >/dev/null) || fail "cpack -G DEB failed"
deb=$work/out/scenetree_${version}_amd64.deb
[ -f "$deb" ] || deb=$(ls "$work"/out/scenetree_"$version"_*.deb 2>/dev/null | head -n 1)
[ -f "$deb" ] || fail "no scenetree_${version}_*.deb written"

[ "$(dpkg-deb -f "$deb" Package)" = scenetree ] || fail "package name"
[ "$(dpkg-deb -f "$deb" Version)" = "$version" ] || fail "version is not $version"
depends=$(dpkg-deb -f "$deb" Depends)
for needed in libcairo2 libpango-1.0-0 libpangocairo-1.0-0 fonts-dejavu-core; do
  [[ ",$depends," == *"$needed"* ]] || fail "Depends lacks $needed: $depends"
done

contents=$(dpkg-deb -c "$deb" | awk '{ print $6 }')
for path in ./usr/bin/scenetree ./usr/share/man/man1/scenetree.1 \
  ./usr/share/bash-completion/completions/scenetree ./usr/lib/pkgconfig/scenetree.pc \
  ./usr/lib/pkgconfig/scenetree-core.pc ./usr/lib/cmake/scenetree/scenetreeConfig.cmake \
  ./usr/include/scenetree/structures/kdtree.hpp ./usr/share/doc/scenetree/README.md \
  ./usr/share/doc/scenetree/LICENSE ./usr/share/doc/scenetree/grading.md; do
  grep -qxF "$path" <<<"$contents" || fail "the package lacks $path"
done

dpkg -x "$deb" "$work/root"
bin=$work/root/usr/bin/scenetree
[ "$("$bin" --version)" = "scenetree $version" ] || fail "--version is not scenetree $version"
(cd "$work" && "$bin" demo >/dev/null 2>&1) || fail "scenetree demo failed"
[ -s "$work/scenetree-demo/index.html" ] || fail "scenetree demo wrote no index.html"

# The manual page has a section for every command that --help lists.
man=$work/root/usr/share/man/man1/scenetree.1
grep -q '^\.TH SCENETREE 1' "$man" || fail "the manual page has no .TH line"
commands=$("$bin" --help | awk '/^Subcommands:/ { on = 1; next } on && NF { print $1 }')
[ -n "$commands" ] || fail "no commands in --help"
for c in $commands; do
  [ "$c" = completion ] || grep -qF ".SS \"scenetree $c\"" "$man" || fail "the manual page lacks $c"
done
grep -qF '.SS "scenetree exercise sheet"' "$man" || fail "the manual page lacks exercise sheet"

# The completion completes commands, option values and exercise ids.
completion=$work/root/usr/share/bash-completion/completions/scenetree
complete_words() {
  bash -c 'source "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(( $# - 1 )); _scenetree;
    printf "%s\n" "${COMPREPLY[@]}"' _ "$completion" "$@"
}
# (Captured first: grep -q would end the pipe early, and pipefail fail it.)
[ "$(cd "$work" && complete_words scenetree exercise sh)" = sheet ] || fail "completion of exercise sh"
words=$(complete_words scenetree build --structure q)
grep -qx quadtree <<<"$words" || fail "completion of --structure: $words"
words=$(cd "$work" && complete_words scenetree grade KD)
grep -qx KD1 <<<"$words" || fail "completion of exercise ids: $words"
words=$(complete_words scenetree "")
for c in $commands; do
  grep -qx "$c" <<<"$words" || fail "completion lacks the command $c"
done

# pkg-config from the package's tree builds a core-only program.
export PKG_CONFIG_PATH=$work/root/usr/lib/pkgconfig
[ "$(pkg-config --modversion scenetree)" = "$version" ] || fail "pkg-config --modversion"
pkg-config --exists scenetree-grade || fail "scenetree-grade.pc does not resolve"
# shellcheck disable=SC2046
c++ -o "$work/consumer" "$source_dir/tests/package/core/main.cpp" $(pkg-config --cflags --libs scenetree-core) ||
  fail "a program does not build with pkg-config scenetree-core"
[ "$("$work/consumer")" = "near 2.0" ] || fail "the pkg-config consumer printed the wrong hit"
echo "deb: $(basename "$deb"): contents, Depends, --version, demo, man page, completion, pkg-config"
