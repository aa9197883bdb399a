#!/usr/bin/env python3
"""phong-render --backend cpu against its floor (docs/performance.md, issue 14 part 3).

Runs the commands interleaved (A B C A B C ...) so that the load of a shared machine hits
them alike, each under `hyperfine -N -r 1` (one timed run, no shell), and prints the median,
minimum and interquartile range of the wall times per command, and the median CPU time.

    python3 app/bench/scripts/cpu-floor-bench.py ROUNDS [BEFORE_PHONG_RENDER]

BUILD (environment, default build) holds bin/phong-render and bin/phong-naive-loop; a second
phong-render (an older build) is compared when given.
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile

rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 15
before = sys.argv[2] if len(sys.argv) > 2 else None
build = os.environ.get("BUILD", "build")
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
