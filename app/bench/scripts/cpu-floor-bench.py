#!/usr/bin/env python3
"""cpu-floor-bench.py BUILD_DIR [BEFORE_PHONG_RENDER] — the CPU renderer against its floor
(docs/performance.md, the CPU render against the naive loop), run by `make bench`: `phong-render
--backend cpu` on app/bench/configs/ball.json at 800x600, `phong-naive-loop` (the same picture
by a plain two-thread loop writing PPM) and `phong-render --version` (start-up alone), and an
older phong-render when given. ROUNDS (15) interleaved rounds, each command one `hyperfine -N -r 1`
run; prints per command the median, minimum and interquartile range of the wall times and the
median CPU time (user + sys).
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile

if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
    print(__doc__)
    sys.exit(0 if len(sys.argv) >= 2 else 2)
build = sys.argv[1]
before = sys.argv[2] if len(sys.argv) > 2 else None
rounds = int(os.environ.get("ROUNDS", "15"))
render = os.path.join(build, "bin", "phong-render")
naive = os.path.join(build, "bin", "phong-naive-loop")

tmp = tempfile.mkdtemp(prefix="phong-floor-")
# The naive loop's scene: core::ballScene (one sphere, an ambient and a point light).
scene = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "configs", "ball.json")

commands = {"phong-render --backend cpu 800x600": f"{render} {scene} -o {tmp}/a.png --backend cpu",
            "naive 2-thread loop, PPM": f"{naive} {tmp}/n.ppm 800x600",
            "phong-render --version": f"{render} --version"}
if before:
    commands["before: phong-render --backend cpu"] = f"{before} {scene} -o {tmp}/b.png --backend cpu"
    commands["before: phong-render --version"] = f"{before} --version"

times = {name: [] for name in commands}
cpu = {name: [] for name in commands}
for _ in range(rounds):
    for name, cmd in commands.items():
        out = os.path.join(tmp, "h.json")
        subprocess.run(["hyperfine", "-N", "-r", "1", "--export-json", out, cmd], capture_output=True, check=True)
        with open(out) as f:
            r = json.load(f)["results"][0]
            times[name].append(1000.0 * r["times"][0])
            cpu[name].append(1000.0 * (r["user"] + r["system"]))

for name, t in times.items():
    t.sort()
    q1, q3 = t[len(t) // 4], t[(3 * len(t)) // 4]
    print(f"{name:40s} wall median {statistics.median(t):7.1f} ms  min {t[0]:7.1f}  IQR {q1:.1f}-{q3:.1f}"
          f"  | CPU (user+sys) median {statistics.median(cpu[name]):6.1f} ms  min {min(cpu[name]):6.1f}  n={len(t)}")
