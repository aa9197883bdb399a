#!/usr/bin/env python3
# The GL shadow pass's cost (docs/performance.md): ROUNDS interleaved rounds of
# `phong-bench frame` on app/bench/configs/shadows-{off,hard,soft}.json at 800x600 (soft = PCSS in the
# frame bench, which draws with GlRenderer::render like the viewport), once with the objects
# still (the maps are cached: the frame cost of reading them) and once turning (--turn 30:
# every frame moves a caster, so every frame renders its map again). Medians of wall_ms and of
# cpu_ms (the process's CPU time per frame, llvmpipe's threads included: less inflated by
# other load than the wall clock).
# Usage: shadows-gl-bench.py ROUNDS   (needs a display)
#   PHONG_BENCH=build/bin/phong-bench by default; several binaries separated by ':' run
#   interleaved within each round (a before/after comparison under the same load).
import json, os, statistics, subprocess, sys
benches = os.environ.get("PHONG_BENCH", "build/bin/phong-bench").split(":")
D = os.path.dirname(os.path.abspath(__file__))
runs = [(b, s, turn) for turn in (False, True) for s in ("off", "hard", "soft") for b in benches]
wall = {r: [] for r in runs}
cpu = {r: [] for r in runs}
for _ in range(int(sys.argv[1])):
    for b, s, turn in runs:
        cmd = [b, "frame", os.path.join(D, "..", "configs", "shadows-" + s + ".json"), "--size", "800x600", "--frames", os.environ.get("FRAMES", "100"), "--warmup", "5"]
        if turn:
            cmd += ["--turn", "30"]
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        line = json.loads(out.strip().splitlines()[-1])
        wall[(b, s, turn)].append(line["wall_ms_median"])
        if "cpu_ms_median" in line:
            cpu[(b, s, turn)].append(line["cpu_ms_median"])
for b, s, turn in runs:
    w, c = wall[(b, s, turn)], cpu[(b, s, turn)]
    name = (b + " ") if len(benches) > 1 else ""
    text = (f"{name}{s:5s} {'turning' if turn else 'still  '}: wall median {statistics.median(w):.2f} ms"
            f" (rounds: {', '.join(f'{x:.2f}' for x in w)})")
    if c:
        text += f"; cpu median {statistics.median(c):.2f} ms (rounds: {', '.join(f'{x:.2f}' for x in c)})"
    print(text)
