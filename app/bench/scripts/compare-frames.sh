#!/usr/bin/env bash
# compare-frames.sh BEFORE_BIN AFTER_BIN [ROUNDS] — `phong-bench frame` on the default scene and
# the cat (configs/glmark2-shading.json) at 800x600, 300 frames, with two builds, interleaved:
# each round runs both builds on each scene, the order flipping every round, so load from other
# processes falls on both alike. LP_NUM_THREADS=1; process CPU time from /usr/bin/time. One line
# per run: round scene side(A=before, B=after) JSON "TIME user sys" load-average; then the
# medians and the median of the per-round ratios B/A. Run by `make bench-compare`; GL needs a
# display: run under xvfb-run -a.
set -euo pipefail
A=$1
B=$2
ROUNDS=${3:-7}
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
OUT=$(mktemp -d)
"$B/phong-render" --print-default-scene > "$OUT/default.json"
CAT="$HERE/../configs/glmark2-shading.json"
for round in $(seq 1 "$ROUNDS"); do
    for scene in default cat; do
        s="$OUT/default.json"; [ "$scene" = cat ] && s="$CAT"
        if [ $((round % 2)) = 1 ]; then order="A B"; else order="B A"; fi
        for side in $order; do
            bin=$A; [ "$side" = B ] && bin=$B
            line=$(LP_NUM_THREADS=1 /usr/bin/time -o "$OUT/time" -f "TIME %U %S" \
                "$bin/phong-bench" frame "$s" --size 800x600 --frames 300)
            echo "$round $scene $side $line $(cat "$OUT/time") $(cut -d' ' -f1 /proc/loadavg)"
        done
    done
done | tee "$OUT/runs.txt"
python3 - "$OUT/runs.txt" <<'PY'
import re, statistics as st, sys
rows = {}
for line in open(sys.argv[1]):
    p = line.split()
    wall = float(re.search(r'"wall_ms_median":([\d.]+)', line).group(1))
    t = re.search(r'TIME ([\d.]+) ([\d.]+)', line)
    rows.setdefault((p[1], p[2]), {})[p[0]] = (wall, float(t.group(1)) + float(t.group(2)))
for scene in ("default", "cat"):
    a, b = rows[(scene, "A")], rows[(scene, "B")]
    for i, name in enumerate(("wall ms/frame", "process CPU s")):
        ra = [a[r][i] for r in sorted(a)]
        rb = [b[r][i] for r in sorted(a)]
        ratios = sorted(y / x for x, y in zip(ra, rb))
        print(f"{scene:8s} {name:14s} before {st.median(ra):.3f} after {st.median(rb):.3f} "
              f"paired ratio {st.median(ratios):.3f} [{ratios[0]:.2f}-{ratios[-1]:.2f}]")
PY
