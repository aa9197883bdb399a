#!/usr/bin/env python3
"""glmark2 and two builds of `phong-bench frame`, interleaved in every round (issue 14 part 1).

    xvfb-run -a -s "-screen 0 1920x1080x24" python3 app/bench/scripts/glmark2-vs-builds.py BEFORE AFTER [ROUNDS]

Section 3's scenes and settings (the glmark2-matched cat at 1, 4 and 16 point lights, 800x600,
`--turn 144`, 100 frames, glmark2 `num-lights=N:duration=4`), but each round runs glmark2,
BEFORE and AFTER back to back at each light count, the order reversed every other round, so
the three share the machine's state of that moment. Prints per light count the medians, the
medians of each round's ratios (after/glmark2, before/glmark2, after/before) and the per-light
slopes (t16 - t1) / 15. BEFORE and AFTER are build directories (their bin/phong-bench).
"""
import json
import os
import re
import statistics
import subprocess
import sys

if len(sys.argv) < 3 or sys.argv[1] in ("-h", "--help"):
    print(__doc__)
    sys.exit(0 if len(sys.argv) > 1 and sys.argv[1] in ("-h", "--help") else 2)
before, after = sys.argv[1], sys.argv[2]
rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 7
configs = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "configs")
scenes = {1: "glmark2-shading.json", 4: "glmark2-shading-lights4.json", 16: "glmark2-shading-lights16.json"}


def ours(build, n):
    out = subprocess.run([os.path.join(build, "bin", "phong-bench"), "frame", os.path.join(configs, scenes[n]),
                          "--size", "800x600", "--frames", "100", "--turn", "144"],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])["wall_ms_median"]


def glmark2(n):
    out = subprocess.run(["glmark2", "--off-screen", "--size", "800x600", "-b",
                          f"shading:shading=phong:num-lights={n}:duration=4"], capture_output=True, text=True).stdout
    return float(re.search(r"FrameTime: ([0-9.]+) ms", out).group(1))


t = {(who, n): [] for who in ("glmark2", "before", "after") for n in scenes}
for r in range(rounds):
    for n in scenes:
        order = ["glmark2", "before", "after"] if r % 2 == 0 else ["after", "before", "glmark2"]
        for who in order:
            t[(who, n)].append(glmark2(n) if who == "glmark2" else ours(before if who == "before" else after, n))
    print(f"round {r + 1}: " + "; ".join(f"{n} lights " + " ".join(f"{w} {t[(w, n)][-1]:.3f}" for w in
                                                                      ("glmark2", "before", "after")) for n in scenes),
          flush=True)
med = statistics.median
paired = lambda a, b, n: med(x / y for x, y in zip(t[(a, n)], t[(b, n)]))
for n in scenes:
    print(f"{n:2d} lights: glmark2 {med(t[('glmark2', n)]):.3f} ms, before {med(t[('before', n)]):.3f}, after "
          f"{med(t[('after', n)]):.3f}; paired after/glmark2 {paired('after', 'glmark2', n):.3f}, before/glmark2 "
          f"{paired('before', 'glmark2', n):.3f}, after/before {paired('after', 'before', n):.3f}")
slope = {w: [(b - a) / 15 for a, b in zip(t[(w, 1)], t[(w, 16)])] for w in ("glmark2", "before", "after")}
print(f"per light (1 -> 16): glmark2 {med(slope['glmark2']):.4f} ms, before {med(slope['before']):.4f}, after "
      f"{med(slope['after']):.4f}; paired after/glmark2 "
      f"{med(a / g for a, g in zip(slope['after'], slope['glmark2'])):.3f}, before/glmark2 "
      f"{med(b / g for b, g in zip(slope['before'], slope['glmark2'])):.3f}")
