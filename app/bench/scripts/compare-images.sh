#!/usr/bin/env bash
# compare-images.sh BEFORE_BIN AFTER_BIN [OUTDIR] — renders the test scenes of
# make-test-scenes.py plus app/bench/configs' scenes with two builds' phong-render, on both backends
# (--backend cpu and gl, 400x300, and gl with 4 samples), and reports for each image whether
# the two PNG files decode to the same pixels. Exit status 1 when any pair differs.
# Run by `make bench-compare`; GL needs a display: run under xvfb-run -a when there is none.
set -euo pipefail
BEFORE=$1
AFTER=$2
OUT=${3:-$(mktemp -d)}
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mkdir -p "$OUT/scenes" "$OUT/before" "$OUT/after"
"$AFTER/phong-render" --print-default-scene > "$OUT/default.json"
python3 "$HERE/make-test-scenes.py" "$OUT/default.json" "$OUT/scenes"
cp "$HERE"/../configs/glmark2-shading*.json "$HERE"/../configs/tradeoff-*.json "$OUT/scenes/"
differ=0
for scene in "$OUT"/scenes/*.json; do
    name=$(basename "$scene" .json)
    for mode in "cpu 1" "gl 1" "gl 4"; do
        set -- $mode
        tag="$name-$1-s$2"
        "$BEFORE/phong-render" "$scene" -o "$OUT/before/$tag.png" --size 400x300 --backend "$1" --samples "$2"
        "$AFTER/phong-render" "$scene" -o "$OUT/after/$tag.png" --size 400x300 --backend "$1" --samples "$2"
        if python3 - "$OUT/before/$tag.png" "$OUT/after/$tag.png" <<'PY'
import sys, zlib, struct
def pixels(path):
    data = open(path, "rb").read()
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            ihdr = chunk
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + n
    return ihdr, zlib.decompress(idat)
sys.exit(0 if pixels(sys.argv[1]) == pixels(sys.argv[2]) else 1)
PY
        then echo "same     $tag"; else echo "DIFFERS  $tag"; differ=1; fi
    done
done
exit $differ
