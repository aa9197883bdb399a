#!/usr/bin/env python3
"""mesh-shadow-rays.py BUILD_DIR [OTHER_BUILD_DIR] — how the exact CPU renderer's sampled V asks
Embree for mesh occluders (docs/performance.md), run by `make bench`. Scene:
app/bench/configs/shadows-cat-soft.json (glmark2's cat over a floor under a sphere light with
shadows). Each run sets PHONG_MESH_SHADOW_RAYS: 1 (rtcOccluded1 per ray), 1M (one stream per
point), 4, 8, 16 (packets); checks that every mode gives the same image byte for byte, and prints
per mode (and OTHER_BUILD_DIR's default) the medians of wall and CPU time of the whole command.
Environment: ROUNDS (5), SIZE (400x300), WORK (a temp dir).
"""
import os
import statistics
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import benchtime  # noqa: E402
MODES = ["1", "1M", "4", "8", "16"]


def timed(cmd, env):
    return benchtime.timed(cmd, "mesh-shadow-rays", env=env)[1:]


def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) >= 2 else 2
    build = os.path.abspath(sys.argv[1])
    other = os.path.abspath(sys.argv[2]) if len(sys.argv) > 2 else None
    rounds = int(os.environ.get("ROUNDS", "5"))
    size = os.environ.get("SIZE", "400x300")
    work = os.environ.get("WORK") or tempfile.mkdtemp(prefix="mesh-shadow-rays.")
    scene = os.path.join(HERE, "..", "configs", "shadows-cat-soft.json")
    if not os.path.exists("/usr/share/glmark2/models/cat.3ds"):
        print("mesh-shadow-rays: /usr/share/glmark2/models/cat.3ds not found (Debian package glmark2-data)",
              file=sys.stderr)
        return 2
    runs = [(build, m) for m in MODES] + ([(other, None)] if other else [])
    print(f"== mesh occluders through Embree: {size}, {rounds} rounds, modes {MODES}")
    print(f"load: {open('/proc/loadavg').read().split()[:3]} at start")
    res, images = {}, {}
    for _ in range(rounds):
        for b, m in runs:
            env = dict(os.environ)
            env.pop("PHONG_MESH_SHADOW_RAYS", None)
            if m is not None:
                env["PHONG_MESH_SHADOW_RAYS"] = m
            out = os.path.join(work, f"{'other' if m is None else m}.png")
            res.setdefault((b, m), []).append(
                timed([os.path.join(b, "bin", "phong-render"), scene, "-o", out, "--size", size, "--backend", "cpu"],
                      env))
            with open(out, "rb") as f:
                images[b, m] = f.read()
    same = len({images[build, m] for m in MODES}) == 1
    print(f"every mode's image the same bytes: {same}")
    print("| build, mode | wall: median (spread) | CPU (user + sys): median |")
    print("| --- | ---: | ---: |")
    for b, m in runs:
        r = res[b, m]
        print(f"| {b}, {m or 'its default'} | {statistics.median(w for w, _ in r):.3f} s "
              f"({min(w for w, _ in r):.3f}–{max(w for w, _ in r):.3f}) | {statistics.median(c for _, c in r):.3f} s |")
    print(f"load: {open('/proc/loadavg').read().split()[:3]} at end; work files in {work}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
