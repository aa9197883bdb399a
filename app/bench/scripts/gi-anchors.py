#!/usr/bin/env python3
"""gi-anchors.py BUILD_DIR — global illumination against Blender Cycles and POV-Ray radiosity
at equal error (docs/performance.md, "Peer anchors"), run by `make bench`. Per scene of SCENES
(app/bench/configs/NAME.json, translated by peerscenes.py) each renderer is measured against
its own converged image: ours (phong-gi-tradeoff --render N paths per pixel), Cycles (N samples,
CPU) and POV-Ray (a ladder of radiosity levels, not a sampler). Prints the converged agreement
with ours (mean ratio, RMSE), a table of time and RMSE per setting, and the time each needs to a
common RMSE, as wall and as CPU time (user + sys; the figure to trust on a shared machine).
Timed: ours and POV-Ray the whole process; Cycles bpy.ops.render.render (sync, BVH, render).
Environment: SCENES ("cornell-box mirror-room open-scene"), ROUNDS (3), SIZE (160x120), LADDER
("4 8 16 32 64"), REF (1024), POV_LEVELS ("1 2 3 4"), WORK (a temp dir). Exit 2: a tool missing.
"""
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import benchtime  # noqa: E402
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
    """(stdout, wall seconds, CPU seconds of the process and its threads)"""
    return benchtime.timed(cmd, "gi-anchors", nice=nice)


def seconds_of(stdout, key="seconds"):
    for line in stdout.splitlines():
        if line.startswith(key + " "):
            return float(line.split()[1])
    sys.exit(f"gi-anchors: no '{key}' line in:\n" + stdout[-2000:])


class Ours:
    name = "ours"

    def __init__(self, build, scene_path, w, h, work):
        self.exe = os.path.join(build, "bin", "phong-gi-tradeoff")
        self.scene, self.size, self.work = scene_path, f"{w}x{h}", work

    def render(self, n, seed, out, nice=False):
        o, _, cpu = run([self.exe, self.scene, "--size", self.size, "--render", str(n), "--seed", str(seed),
                         "--pfm", out], nice)
        return seconds_of(o), cpu


class Cycles:
    name = "Cycles"

    def __init__(self, scene, tag, w, h, work, meshes):
        self.script = os.path.join(work, f"{tag}-cycles.py")
        with open(self.script, "w") as f:
            f.write(ps.blender_script(scene, w, h, f"app/bench/configs/{tag}.json", meshes=meshes))

    def render(self, n, seed, out, nice=False):
        o, _, _ = run(["blender", "-b", "--factory-startup", "--python", self.script, "--", str(n), str(seed), out],
                      nice)
        return seconds_of(o), seconds_of(o, "cpu_seconds")


class Pov:
    name = "POV-Ray"

    def __init__(self, scene, tag, w, h, work, meshes):
        self.scene, self.tag, self.w, self.h, self.work, self.meshes = scene, tag, w, h, work, meshes

    def render(self, level, out, nice=False):
        q = dict(POV_LEVELS[level])
        area = q.pop("area")
        src = os.path.join(self.work, f"{self.tag}-pov-{level}.pov")
        with open(src, "w") as f:
            f.write(ps.pov_scene(self.scene, self.w, self.h, area_n=area, radiosity=q, meshes=self.meshes))
        ppm = out + ".ppm"
        _, wall, cpu = run(["povray", "+I" + src, "+O" + ppm, "+FP16", f"+W{self.w}", f"+H{self.h}", "-D", "-V",
                            "File_Gamma=1.0"] + POV_AA, nice)
        w, h, rgb = ps.read_ppm(ppm)
        os.remove(ppm)
        ps.write_pfm(out, w, h, rgb)
        return wall, cpu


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


def load():
    return open("/proc/loadavg").read().split()[:3]


def anchor(build, tag, cfg):
    """One scene: converged agreement, the timed ladder, the time to a common RMSE."""
    w, h, rounds, ladder, ref_n, levels, work = cfg
    scene_path = os.path.join(HERE, "..", "configs", tag + ".json")
    scene = ps.load_scene(scene_path)
    meshes = ps.PeerMeshes(work)
    ours = Ours(build, scene_path, w, h, work)
    cy, pov = Cycles(scene, tag, w, h, work, meshes), Pov(scene, tag, w, h, work, meshes)
    print(f"\n== {tag}: {w}x{h}, {scene['illumination']['bounces']} bounces; {rounds} rounds; ladder {ladder}; "
          f"references {ref_n} per pixel; POV-Ray levels {levels}; load {load()}")

    # The converged images (niced: they are long), each renderer its own.
    refs = {}
    for r, args in ((ours, (ref_n, 1000)), (cy, (ref_n, 1000))):
        path = os.path.join(work, f"{tag}-ref-{r.name}.pfm")
        t, c = r.render(*args, path, nice=True)
        refs[r.name] = ps.read_pfm(path)[2]
        print(f"reference {r.name}: {ref_n} per pixel, {t:.1f} s wall, {c:.1f} s CPU")
    path = os.path.join(work, f"{tag}-ref-pov.pfm")
    t, c = pov.render("ref", path, nice=True)
    refs[pov.name] = ps.read_pfm(path)[2]
    print(f"reference POV-Ray: level ref {POV_LEVELS['ref']}, {t:.1f} s wall, {c:.1f} s CPU")
    mo = ps.mean(refs["ours"])
    # Below the top quarter too: in the boxes, the ceiling round the lamp is where a sphere
    # light lit from its centre (CONTRACT §4) and Cycles' disc or POV-Ray's grid differ most.
    low = slice(3 * w * (h // 4), None)
    agreement = {}
    for other in ("Cycles", "POV-Ray"):
        e = ps.rmse(refs[other], refs["ours"])
        el = ps.rmse(refs[other][low], refs["ours"][low])
        agreement[other] = (ps.mean(refs[other]) / mo, e)
        print(f"converged {other} vs converged ours: mean ratio {agreement[other][0]:.4f}, "
              f"RMSE {e:.4g} ({100 * e / mo:.2f} % of our mean {mo:.4g}); below the top quarter: mean ratio "
              f"{ps.mean(refs[other][low]) / ps.mean(refs['ours'][low]):.4f}, RMSE {el:.4g}")

    # Timed, interleaved. T: wall, C: CPU, E: RMSE against the renderer's own converged image.
    T, C, E = ({(n, k): [] for n in ("ours", "Cycles") for k in ladder} for _ in range(3))
    TP, CP, EP = {k: [] for k in levels}, {k: [] for k in levels}, {}
    for rd in range(rounds):
        order = [ours, cy] if rd % 2 == 0 else [cy, ours]
        for k in ladder:
            for r in order:
                out = os.path.join(work, f"{tag}-{r.name}-{k}.pfm")
                t, c = r.render(k, rd + 1, out)
                T[(r.name, k)].append(t)
                C[(r.name, k)].append(c)
                E[(r.name, k)].append(ps.rmse(ps.read_pfm(out)[2], refs[r.name]))
        for k in levels:
            out = os.path.join(work, f"{tag}-pov-{k}.pfm")
            t, c = pov.render(k, out)
            TP[k].append(t)
            CP[k].append(c)
            EP[k] = ps.rmse(ps.read_pfm(out)[2], refs[pov.name])  # POV-Ray is deterministic
        print(f"round {rd + 1} done; load {load()}", flush=True)

    wall, cpu = {}, {}
    med = statistics.median
    print("\n| renderer | per pixel | median wall (s) | spread (s) | median CPU (s) | median RMSE vs its own converged |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for name in ("ours", "Cycles"):
        wall[name], cpu[name] = [], []
        for k in ladder:
            t, c, e = med(T[(name, k)]), med(C[(name, k)]), med(E[(name, k)])
            wall[name].append((e, t))
            cpu[name].append((e, c))
            print(f"| {name} | {k} | {t:.3f} | {min(T[(name, k)]):.3f}–{max(T[(name, k)]):.3f} | {c:.3f} | {e:.4g} |")
    wall["POV-Ray"], cpu["POV-Ray"] = [], []
    for k in levels:
        wall["POV-Ray"].append((EP[k], med(TP[k])))
        cpu["POV-Ray"].append((EP[k], med(CP[k])))
        q = POV_LEVELS[k]
        print(f"| POV-Ray | level {k} (count {q['count']}, error_bound {q['error_bound']}, area {q['area']}²) "
              f"| {med(TP[k]):.3f} | {min(TP[k]):.3f}–{max(TP[k]):.3f} | {med(CP[k]):.3f} | {EP[k]:.4g} |")

    # The common RMSE: the geometric middle of the range both ours and Cycles reach.
    lo = max(min(e for e, _ in wall["ours"]), min(e for e, _ in wall["Cycles"]))
    hi = min(max(e for e, _ in wall["ours"]), max(e for e, _ in wall["Cycles"]))
    target = math.sqrt(lo * hi) if lo <= hi else lo
    print(f"\ncommon RMSE {target:.4g} ({100 * target / mo:.2f} % of the mean radiance)")
    at = {}
    for name in ("ours", "Cycles", "POV-Ray"):
        (tw, xw), (tc, xc) = time_at(wall[name], target), time_at(cpu[name], target)
        at[name] = (tw, tc)
        print(f"time to it: {name} {tw:.3f} s wall, {tc:.3f} s CPU{' (extrapolated)' if xw or xc else ''}")
    rw, rc = at["ours"][0] / at["Cycles"][0], at["ours"][1] / at["Cycles"][1]
    print(f"ours / Cycles = {rw:.3f} wall, {rc:.3f} CPU")
    # The ratio depends on the RMSE asked for (Cycles pays a fixed sync/BVH time): both ends.
    for e in (lo, hi):
        a, xa = time_at(cpu["ours"], e)
        b, xb = time_at(cpu["Cycles"], e)
        print(f"  at RMSE {e:.4g}: ours {a:.3f} s CPU, Cycles {b:.3f} s CPU, ours / Cycles = {a / b:.3f}"
              f"{' (extrapolated)' if xa or xb else ''}")
    print(f"ours / POV-Ray radiosity = {at['ours'][1] / at['POV-Ray'][1]:.3f} CPU (a reference point)")
    return agreement, target / mo, at


def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) >= 2 else 2
    build = os.path.abspath(sys.argv[1])
    for tool in ("blender", "povray", "assimp"):
        if shutil.which(tool) is None:
            print(f"gi-anchors: {tool} not found (Debian packages blender, povray, assimp-utils: make bench "
                  "installs them)", file=sys.stderr)
            return 2
    w, h = (int(x) for x in os.environ.get("SIZE", "160x120").split("x"))
    work = os.environ.get("WORK") or tempfile.mkdtemp(prefix="gi-anchors.")
    os.makedirs(work, exist_ok=True)
    cfg = (w, h, int(os.environ.get("ROUNDS", "3")), [int(x) for x in os.environ.get("LADDER", "4 8 16 32 64").split()],
           int(os.environ.get("REF", "1024")), [int(x) for x in os.environ.get("POV_LEVELS", "1 2 3 4").split()], work)
    tags = os.environ.get("SCENES", "cornell-box mirror-room open-scene").split()
    blender = subprocess.run(["blender", "--version"], capture_output=True, text=True).stdout.split("\n")[0]
    print(f"== GI anchors: {tags}; {blender}; load {load()} at start")
    rows = [(tag,) + anchor(build, tag, cfg) for tag in tags]
    print("\n| scene | Cycles mean ratio | Cycles RMSE | POV-Ray mean ratio | POV-Ray RMSE "
          "| common RMSE (% of mean) | ours CPU (s) | Cycles CPU (s) | ours / Cycles CPU | ours / Cycles wall |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for tag, ag, rel, at in rows:
        print(f"| {tag} | {ag['Cycles'][0]:.4f} | {ag['Cycles'][1]:.4g} | {ag['POV-Ray'][0]:.4f} | {ag['POV-Ray'][1]:.4g} "
              f"| {100 * rel:.2f} | {at['ours'][1]:.3f} | {at['Cycles'][1]:.3f} | {at['ours'][1] / at['Cycles'][1]:.3f} "
              f"| {at['ours'][0] / at['Cycles'][0]:.3f} |")
    print(f"load: {load()} at end; work files in {work}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
