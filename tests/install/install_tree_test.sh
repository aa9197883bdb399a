#!/usr/bin/env bash
# install_tree_test.sh BUILD_DIR — `cmake --install BUILD_DIR --prefix TMP` gives a tree whose
# phong-render (both backends) and phong-editor (--screenshot) run from an unrelated working
# directory and load the GL module of the installed tree, not the build tree's.
set -euo pipefail
build=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
mkdir "$tmp/elsewhere"
cd "$tmp/elsewhere"
bin="$tmp/prefix/bin"
fail() { echo "install_tree_test: $*" >&2; exit 1; }
[ -x "$bin/phong-render" ] && [ -x "$bin/phong-editor" ] || fail "no phong-render or phong-editor in $bin"
[ -f "$tmp/prefix/lib/libphong_glbackend.so" ] || fail "no lib/libphong_glbackend.so"
[ -f "$tmp/prefix/lib/libphong_assimp.so" ] || fail "no lib/libphong_assimp.so"
[ -f "$tmp/prefix/lib/libphong_embree.so" ] || fail "no lib/libphong_embree.so"
"$bin/phong-render" --print-default-scene > scene.json
"$bin/phong-render" scene.json -o cpu.png --size 64x48 --backend cpu || fail "phong-render --backend cpu failed"
LD_DEBUG=files "$bin/phong-render" scene.json -o gl.png --size 64x48 --backend gl 2> ld.log ||
    fail "phong-render --backend gl failed: $(grep -v '^ *[0-9]*:' ld.log | head -3)"
grep -q "file=$tmp/prefix/bin/../lib/libphong_glbackend.so" ld.log || fail "the GL module was not loaded from the installed tree"
if grep -q "file=$build/lib/" ld.log; then fail "the GL module was loaded from the build tree"; fi
"$bin/phong-editor" scene.json --screenshot editor.png --size 64x48 || fail "phong-editor --screenshot failed"
for f in cpu.png gl.png editor.png; do
    [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "$f is not a PNG"
done
echo "install_tree_test: installed phong-render (cpu, gl) and phong-editor ran from $tmp/elsewhere"
