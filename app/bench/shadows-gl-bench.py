#!/usr/bin/env python3
# The GL shadow pass's cost (docs/performance.md): ROUNDS interleaved rounds of
# `phong-bench frame` on app/bench/shadows-{off,hard,soft}.json at 800x600 (soft = PCSS in the
# frame bench, which draws with GlRenderer::render like the viewport), once with the objects
# still (the maps are cached: the frame cost of reading them) and once turning (--turn 30:
# every frame moves a caster, so every frame renders its map again). Medians of wall_ms.
# Usage: shadows-gl-bench.py ROUNDS   (PHONG_BENCH=build/bin/phong-bench by default; needs a display)
import json, os, statistics, subprocess, sys
B = os.environ.get("PHONG_BENCH", "build/bin/phong-bench")
D = os.path.dirname(os.path.abspath(__file__))
runs = [(s, turn) for turn in (False, True) for s in ("off", "hard", "soft")]
wall = {r: [] for r in runs}
for _ in range(int(sys.argv[1])):
    for s, turn in runs:
        cmd = [B, "frame", os.path.join(D, "shadows-" + s + ".json"), "--size", "800x600", "--frames", os.environ.get("FRAMES", "100"), "--warmup", "5"]
        if turn:
            cmd += ["--turn", "30"]
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        line = json.loads(out.strip().splitlines()[-1])
        wall[(s, turn)].append(line["wall_ms_median"])
for s, turn in runs:
    w = wall[(s, turn)]
    print(f"{s:5s} {'turning' if turn else 'still  '}: median of medians {statistics.median(w):.2f} ms"
          f" (rounds: {', '.join(f'{x:.2f}' for x in w)})")
