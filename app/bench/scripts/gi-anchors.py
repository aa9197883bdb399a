#!/usr/bin/env python3
"""gi-anchors.py BUILD_DIR — the peer anchors of issue 13 (docs/performance.md, "Peer anchors:
Blender Cycles and POV-Ray radiosity"), run by `make bench`.

Scene: app/bench/configs/cornell-box.json (CONTRACT §5, 4 bounces, sphere lamp R = 0.12), translated by
app/bench/scripts/peerscenes.py for Blender 3.4 Cycles (CPU) and POV-Ray 3.7 (radiosity). Each renderer
is measured against ITS OWN converged image: the time it takes to reach a given RMSE of the
linear radiance. Ours: phong-gi-tradeoff --render N (N paths per pixel); Cycles: N samples per
pixel; POV-Ray: a ladder of radiosity quality levels (it is not a sampler: see the docs).
Times are each renderer's in-process render time (ours: building the tracer to the last pass;
Cycles: bpy.ops.render.render, i.e. sync, BVH and render; POV-Ray: its whole process, parse to
file, start-up < 0.1 s). The timed runs are interleaved (the order alternates per round).

Environment: ROUNDS (3), SIZE (160x120), LADDER ("4 8 16 32 64", paths/samples per pixel),
REF (1024, paths/samples of the converged images), POV_LEVELS ("1 2 3 4"), WORK (a temp dir).
Prints the tables and one line per target. Exit 2 if a tool is missing.
"""
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import peerscenes as ps  # noqa: E402

# POV-Ray radiosity quality levels: count, error_bound, pretrace_end, nearest_count, and the
# area_light grid (n × n, circular, oriented, jittered) that stands for the sphere lamp.
POV_LEVELS = {
    1: dict(count=35, error_bound=1.8, pretrace_end=0.04, nearest_count=5, area=3),
    2: dict(count=50, error_bound=1.0, pretrace_end=0.02, nearest_count=5, area=5),
    3: dict(count=100, error_bound=0.6, pretrace_end=0.01, nearest_count=8, area=7),
    4: dict(count=200, error_bound=0.4, pretrace_end=0.005, nearest_count=10, area=9),
    # The converged image: ≈ 35 s of CPU here (a tighter error_bound costs ∝ 1/error_bound²).
    "ref": dict(count=400, error_bound=0.25, pretrace_end=0.005, nearest_count=15, area=13),
}
# Every POV-Ray level supersamples each pixel on the same fixed 3 × 3 grid (no AA jitter), so
# that its pixels average over the area as ours and Cycles' do and its own reference agrees.
POV_AA = ["+A0.0", "+AM1", "+R3", "-J"]


def run(cmd, nice=False):
    if nice:
        cmd = ["nice", "-n", "10"] + cmd
    t = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t
    if p.returncode != 0:
        sys.exit(f"gi-anchors: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    return p.stdout, wall


def seconds_of(stdout):
    for line in stdout.splitlines():
        if line.startswith("seconds "):
            return float(line.split()[1])
    sys.exit("gi-anchors: no 'seconds' line in:\n" + stdout[-2000:])


class Ours:
    name = "ours"

    def __init__(self, build, scene_path, w, h, work):
        self.exe = os.path.join(build, "bin", "phong-gi-tradeoff")
        self.scene, self.size, self.work = scene_path, f"{w}x{h}", work

    def render(self, n, seed, out, nice=False):
        o, _ = run([self.exe, self.scene, "--size", self.size, "--render", str(n), "--seed", str(seed),
                    "--pfm", out], nice)
        return seconds_of(o)


class Cycles:
    name = "Cycles"

    def __init__(self, scene, w, h, work):
        self.script = os.path.join(work, "cornell-box-cycles.py")
        with open(self.script, "w") as f:
            f.write(ps.blender_script(scene, w, h, "app/bench/configs/cornell-box.json"))

    def render(self, n, seed, out, nice=False):
        o, _ = run(["blender", "-b", "--factory-startup", "--python", self.script, "--", str(n), str(seed), out], nice)
        return seconds_of(o)


class Pov:
    name = "POV-Ray"

    def __init__(self, scene, w, h, work):
        self.scene, self.w, self.h, self.work = scene, w, h, work

    def render(self, level, out, nice=False):
        q = dict(POV_LEVELS[level])
        area = q.pop("area")
        src = os.path.join(self.work, f"cornell-box-pov-{level}.pov")
        with open(src, "w") as f:
            f.write(ps.pov_scene(self.scene, self.w, self.h, area_n=area, radiosity=q))
        ppm = out + ".ppm"
        _, wall = run(["povray", "+I" + src, "+O" + ppm, "+FP16", f"+W{self.w}", f"+H{self.h}", "-D", "-V",
                       "File_Gamma=1.0"] + POV_AA, nice)
        w, h, rgb = ps.read_ppm(ppm)
        os.remove(ppm)
        ps.write_pfm(out, w, h, rgb)
        return wall


def time_at(points, target):
    """log-log interpolation of (rmse, seconds) points at `target`; extrapolated (flagged) from
    the two nearest points when outside."""
    pts = sorted(points)  # by rmse
    for (e0, t0), (e1, t1) in zip(pts, pts[1:]):
        if e0 <= target <= e1 and e1 > e0:
            u = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(t0) + u * (math.log(t1) - math.log(t0))), False
    (e0, t0), (e1, t1) = (pts[0], pts[1]) if target < pts[0][0] else (pts[-2], pts[-1])
    if e1 == e0:
        return float("nan"), True
    u = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
    return math.exp(math.log(t0) + u * (math.log(t1) - math.log(t0))), True


def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) >= 2 else 2
    build = os.path.abspath(sys.argv[1])
    for tool in ("blender", "povray"):
        if shutil.which(tool) is None:
            print(f"gi-anchors: {tool} not found (Debian packages blender and povray: make bench installs them)",
                  file=sys.stderr)
            return 2
    rounds = int(os.environ.get("ROUNDS", "3"))
    w, h = (int(x) for x in os.environ.get("SIZE", "160x120").split("x"))
    ladder = [int(x) for x in os.environ.get("LADDER", "4 8 16 32 64").split()]
    ref_n = int(os.environ.get("REF", "1024"))
    levels = [int(x) for x in os.environ.get("POV_LEVELS", "1 2 3 4").split()]
    scene_path = os.path.join(HERE, "..", "configs", "cornell-box.json")
    scene = ps.load_scene(scene_path)
    work = os.environ.get("WORK") or tempfile.mkdtemp(prefix="gi-anchors.")
    os.makedirs(work, exist_ok=True)
    ours, cy, pov = Ours(build, scene_path, w, h, work), Cycles(scene, w, h, work), Pov(scene, w, h, work)
    print(f"== GI anchors: {os.path.basename(scene_path)}, {w}x{h}, {scene['illumination']['bounces']} bounces; "
          f"{rounds} rounds; ladder {ladder}; references {ref_n} paths/samples per pixel; POV-Ray levels {levels}")
    print(f"load: {open('/proc/loadavg').read().split()[:3]} at start; blender {subprocess.run(['blender', '--version'], capture_output=True, text=True).stdout.split(chr(10))[0]}")

    # The converged images (niced: they are long), each renderer its own.
    refs = {}
    for r, args in ((ours, (ref_n, 1000)), (cy, (ref_n, 1000))):
        path = os.path.join(work, f"ref-{r.name}.pfm")
        t = r.render(*args, path, nice=True)
        refs[r.name] = ps.read_pfm(path)[2]
        print(f"reference {r.name}: {ref_n} per pixel, {t:.1f} s")
    path = os.path.join(work, "ref-pov.pfm")
    t = pov.render("ref", path, nice=True)
    refs[pov.name] = ps.read_pfm(path)[2]
    print(f"reference POV-Ray: level ref {POV_LEVELS['ref']}, {t:.1f} s")
    mo = ps.mean(refs["ours"])
    # Below the top quarter of the picture, i.e. without the ceiling round the lamp, where a
    # sphere light lit from its centre (CONTRACT §4) and Cycles' disc or POV-Ray's oriented grid
    # differ most (they are 0.15 from the ceiling, R = 0.12).
    low = slice(3 * w * (h // 4), None)
    for other in ("Cycles", "POV-Ray"):
        e = ps.rmse(refs[other], refs["ours"])
        el = ps.rmse(refs[other][low], refs["ours"][low])
        print(f"converged {other} vs converged ours: mean ratio {ps.mean(refs[other]) / mo:.4f}, "
              f"RMSE {e:.4g} ({100 * e / mo:.2f} % of our mean {mo:.4g}); below the top quarter: mean ratio "
              f"{ps.mean(refs[other][low]) / ps.mean(refs['ours'][low]):.4f}, RMSE {el:.4g}")

    # Timed, interleaved.
    T = {(n, k): [] for n in ("ours", "Cycles") for k in ladder}
    E = {(n, k): [] for n in ("ours", "Cycles") for k in ladder}
    TP = {k: [] for k in levels}
    EP = {}
    for rd in range(rounds):
        order = [ours, cy] if rd % 2 == 0 else [cy, ours]
        for k in ladder:
            for r in order:
                out = os.path.join(work, f"{r.name}-{k}.pfm")
                t = r.render(k, rd + 1, out)
                e = ps.rmse(ps.read_pfm(out)[2], refs[r.name])
                T[(r.name, k)].append(t)
                E[(r.name, k)].append(e)
        for k in levels:
            out = os.path.join(work, f"pov-{k}.pfm")
            TP[k].append(pov.render(k, out))
            EP[k] = ps.rmse(ps.read_pfm(out)[2], refs[pov.name])  # POV-Ray is deterministic
        print(f"round {rd + 1} done; load {open('/proc/loadavg').read().split()[:3]}", flush=True)

    curves = {}
    print("\n| renderer | per pixel | median time (s) | spread (s) | median RMSE vs its own converged |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for name in ("ours", "Cycles"):
        curves[name] = []
        for k in ladder:
            t, e = statistics.median(T[(name, k)]), statistics.median(E[(name, k)])
            curves[name].append((e, t))
            print(f"| {name} | {k} | {t:.3f} | {min(T[(name, k)]):.3f}–{max(T[(name, k)]):.3f} | {e:.4g} |")
    curves["POV-Ray"] = []
    for k in levels:
        t = statistics.median(TP[k])
        curves["POV-Ray"].append((EP[k], t))
        q = POV_LEVELS[k]
        print(f"| POV-Ray | level {k} (count {q['count']}, error_bound {q['error_bound']}, area {q['area']}²) "
              f"| {t:.3f} | {min(TP[k]):.3f}–{max(TP[k]):.3f} | {EP[k]:.4g} |")

    # The common RMSE: the geometric middle of the range both ours and Cycles reach.
    lo = max(min(e for e, _ in curves["ours"]), min(e for e, _ in curves["Cycles"]))
    hi = min(max(e for e, _ in curves["ours"]), max(e for e, _ in curves["Cycles"]))
    target = math.sqrt(lo * hi) if lo <= hi else lo
    print(f"\ncommon RMSE {target:.4g} ({100 * target / mo:.2f} % of the mean radiance)")
    tt = {}
    for name in ("ours", "Cycles", "POV-Ray"):
        tt[name], ext = time_at(curves[name], target)
        print(f"time to it: {name} {tt[name]:.3f} s{' (extrapolated)' if ext else ''}")
    rc = tt["ours"] / tt["Cycles"]
    print(f"ours / Cycles = {rc:.3f} (target <= 0.5: {'met' if rc <= 0.5 else 'NOT met'})")
    # The ratio depends on the RMSE asked for (Cycles pays a fixed sync/BVH time, its samples
    # converge a little faster): the same ratio at both ends of the common range.
    for e in (lo, hi):
        a, xa = time_at(curves["ours"], e)
        b, xb = time_at(curves["Cycles"], e)
        print(f"  at RMSE {e:.4g}: ours {a:.3f} s, Cycles {b:.3f} s, ours / Cycles = {a / b:.3f}"
              f"{' (extrapolated)' if xa or xb else ''}")
    print(f"ours / POV-Ray radiosity = {tt['ours'] / tt['POV-Ray']:.3f} (a reference point, no target)")
    print(f"load: {open('/proc/loadavg').read().split()[:3]} at end; work files in {work}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
