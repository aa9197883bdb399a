#!/usr/bin/env python3
"""shadow-occluders.py BUILD_DIR [OTHER_BUILD_DIR] — the shadows' cost grows with the occluders that
can matter, not with everything in the scene (docs/performance.md), run by `make bench`. Scene:
app/bench/configs/shadows-cube-soft.json plus N small shadow-casting spheres far outside every
light cone and the view; the shadow cost is the difference from the same scene with shadows
off. Prints per N (and build) the medians of wall and CPU time of `phong-render --backend cpu`,
whole command, over interleaved rounds.
Environment: ROUNDS (5), SIZE (400x300), COUNTS ("0,10,100,1000,4000"), WORK (a temp dir).
"""
import json
import os
import statistics
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import benchtime  # noqa: E402


def timed(cmd):
    return benchtime.timed(cmd, "shadow-occluders")[1:]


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
