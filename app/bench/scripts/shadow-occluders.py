#!/usr/bin/env python3
"""shadow-occluders.py BUILD_DIR [OTHER_BUILD_DIR] — issue 12's "cost grows with the occluders that
can matter, not with everything in the scene" (docs/performance.md, "Shadow cost against the number
of occluders"), run by `make bench`.

The scene is app/bench/configs/shadows-cube-soft.json (a rotated cube on a floor under a sphere
light of radius 0.3 with shadows) plus N small spheres that cast shadows but cannot shadow any
visible point: a grid far to the left of the view (x in [-40, -15], y = 0.2), out of every
light cone of the visible points and out of the camera's view (so the camera rays skip them by
their screen bounds). The same scene with the light's shadows off gives the cost without
shadows; "shadow cost" is the difference. Whole command (start, parse, render, PNG),
`phong-render --backend cpu`, wall clock and CPU time (user + sys), ROUNDS (5) interleaved rounds
over every N and both builds, medians. With OTHER_BUILD_DIR (e.g. the binaries from before the
sphere tree) its figures come in the same rounds.

Environment: ROUNDS (5), SIZE (400x300), COUNTS ("0,10,100,1000,4000"), WORK (a temp dir).
"""
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def timed(cmd):
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        sys.exit(f"shadow-occluders: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    return wall, r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime


def scene_with(base, n, shadows):
    s = json.loads(json.dumps(base))
    for light in s["lights"]:
        if "shadows" in light:
            light["shadows"] = shadows
    side = max(1, int(round(n ** 0.5)))
    for k in range(n):
        i, j = k % side, k // side
        s["objects"].append({
            "name": f"far ball {k}",
            "geometry": {"builtin": "sphere"},
            "transform": {"translate": [-15.0 - 25.0 * i / side, 0.2, -10.0 + 10.0 * j / side], "scale": 0.05},
            "material": "red plastic",
        })
    return s


def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) >= 2 else 2
    builds = [os.path.abspath(b) for b in sys.argv[1:3]]
    rounds = int(os.environ.get("ROUNDS", "5"))
    size = os.environ.get("SIZE", "400x300")
    counts = [int(x) for x in os.environ.get("COUNTS", "0,10,100,1000,4000").split(",")]
    work = os.environ.get("WORK") or tempfile.mkdtemp(prefix="shadow-occluders.")
    with open(os.path.join(HERE, "..", "configs", "shadows-cube-soft.json")) as f:
        base = json.load(f)
    paths = {}
    for n in counts:
        for sh in (True, False):
            p = os.path.join(work, f"cube-{n}-{'on' if sh else 'off'}.json")
            with open(p, "w") as f:
                json.dump(scene_with(base, n, sh), f)
            paths[n, sh] = p
    print(f"== shadow cost against occluders that cannot matter: {size}, {rounds} rounds, N = {counts}")
    print(f"load: {open('/proc/loadavg').read().split()[:3]} at start")
    res = {}
    for _ in range(rounds):
        for n in counts:
            for b in builds:
                for sh in (True, False):
                    out = os.path.join(work, "out.png")
                    cmd = [os.path.join(b, "bin", "phong-render"), paths[n, sh], "-o", out, "--size", size,
                           "--backend", "cpu"]
                    res.setdefault((b, n, sh), []).append(timed(cmd))
    print("| build | N | shadows on: wall (spread), CPU | shadows off: wall, CPU | shadow cost: wall, CPU |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for b in builds:
        for n in counts:
            on, off = res[b, n, True], res[b, n, False]
            wo, co = statistics.median(w for w, _ in on), statistics.median(c for _, c in on)
            wf, cf = statistics.median(w for w, _ in off), statistics.median(c for _, c in off)
            print(f"| {b} | {n} | {wo:.3f} s ({min(w for w, _ in on):.3f}–{max(w for w, _ in on):.3f}), {co:.3f} s "
                  f"| {wf:.3f} s, {cf:.3f} s | {wo - wf:+.3f} s, {co - cf:+.3f} s |")
    print(f"load: {open('/proc/loadavg').read().split()[:3]} at end; work files in {work}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
