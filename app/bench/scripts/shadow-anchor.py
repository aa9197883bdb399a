#!/usr/bin/env python3
"""shadow-anchor.py BUILD_DIR — the exact CPU shadows against POV-Ray's area_light at the same
error (docs/performance.md), run by `make bench`. Scenes: app/bench/configs/shadows-soft.json and
shadows-cube-soft.json (sphere light R = 0.3), translated by peerscenes.py. Ours is its own
converged image (every 8-bit value within 1 of the exact V's, CONTRACT §4); POV-Ray's ladder of
area_light grids is measured against its own 33 × 33 reference. Prints per scene a table of
time and error, then POV-Ray's fastest setting with RMSE <= 1 level (and with <= 0.1 % of values
off by more than 1), and ours / POV-Ray in wall and CPU time. Whole commands, interleaved.
Environment: ROUNDS (3), SIZE (400x300), WORK (a temp dir).
"""
import math
import os
import shutil
import statistics
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import benchtime  # noqa: E402
import peerscenes as ps  # noqa: E402

SCENES = ["soft", "cube-soft"]
# (grid n, adaptive level): POV-Ray's adaptive area lights start from a (2^a + 1)² grid and
# subdivide where the corners disagree; adaptive 0 shoots the whole n × n grid.
LADDER = [(3, 0), (5, 0), (9, 0), (5, 1), (9, 1), (17, 1), (17, 2), (33, 2)]
REFERENCE = (33, 0)


CPU = []  # (label, cpu seconds) of every timed command, for the CPU-time summary


def wall_of(cmd, label=None):
    """Wall seconds of the command; its CPU time is kept in CPU under `label`."""
    _, wall, cpu = benchtime.timed(cmd, "shadow-anchor")
    if label is not None:
        CPU.append((label, cpu))
    return wall


def levels8(rgb):
    return [min(255, max(0, int(math.floor(255.0 * v + 0.5)))) for v in rgb]


def errors8(a, b):
    d = [abs(x - y) for x, y in zip(a, b)]
    return math.sqrt(sum(x * x for x in d) / len(d)), max(d), sum(1 for x in d if x > 1) / len(d)


def pov_render(scene, w, h, n, adaptive, work, tag, nice=False):
    src = os.path.join(work, f"{tag}-{n}-{adaptive}.pov")
    with open(src, "w") as f:
        f.write(ps.pov_scene(scene, w, h, area_n=n, adaptive=adaptive))
    out = os.path.join(work, f"{tag}-{n}-{adaptive}.png")
    cmd = ["povray", "+I" + src, "+O" + out, "+FN8", f"+W{w}", f"+H{h}", "-D", "-V", "-A", "File_Gamma=1.0"]
    t = wall_of((["nice", "-n", "10"] if nice else []) + cmd, None if nice else (tag, n, adaptive))
    return t, levels8(ps.read_png(out)[2])


def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) >= 2 else 2
    if shutil.which("povray") is None:
        print("shadow-anchor: povray not found (Debian package povray: make bench installs it)", file=sys.stderr)
        return 2
    build = os.path.abspath(sys.argv[1])
    render = os.path.join(build, "bin", "phong-render")
    rounds = int(os.environ.get("ROUNDS", "3"))
    size = os.environ.get("SIZE", "400x300")
    w, h = (int(x) for x in size.split("x"))
    work = os.environ.get("WORK") or tempfile.mkdtemp(prefix="shadow-anchor.")
    os.makedirs(work, exist_ok=True)
    print(f"== POV-Ray area_light anchor: {SCENES}, {w}x{h}, {rounds} rounds; POV-Ray ladder (n, adaptive) "
          f"{LADDER}, reference {REFERENCE}")
    print(f"load: {open('/proc/loadavg').read().split()[:3]} at start")
    met = True
    for tag in SCENES:
        path = os.path.join(HERE, "..", "configs", f"shadows-{tag}.json")
        scene = ps.load_scene(path)
        ours_png = os.path.join(work, f"ours-{tag}.png")
        ours_cmd = [render, path, "-o", ours_png, "--size", size, "--backend", "cpu"]
        wall_of(ours_cmd)
        ours = levels8(ps.read_png(ours_png)[2])
        tref, ref = pov_render(scene, w, h, *REFERENCE, work, tag, nice=True)
        e, mx, frac = errors8(ours, ref)
        print(f"\n{tag}: POV-Ray reference {REFERENCE} {tref:.1f} s; ours vs POV-Ray's reference (the translation): "
              f"RMSE {e:.3f} levels, max {mx}, {100 * frac:.2f} % of values differ by more than 1")
        tours, tpov, epov = [], {c: [] for c in LADDER}, {}
        # POV-Ray's floor on this scene: the same command with a point light (hard shadows).
        thard = statistics.median(pov_render(scene, w, h, 0, 0, work, tag + "-hard")[0] for _ in range(3))
        print(f"{tag}: POV-Ray with a point light instead (hard shadows, its floor here): {thard:.3f} s")
        for rd in range(rounds):
            if rd % 2 == 0:
                tours.append(wall_of(ours_cmd, (tag, "ours")))
            for c in LADDER:
                t, img = pov_render(scene, w, h, *c, work, tag)
                tpov[c].append(t)
                epov[c] = errors8(img, ref)  # POV-Ray is deterministic (its jitter is seeded)
            if rd % 2 == 1:
                tours.append(wall_of(ours_cmd, (tag, "ours")))
        to = statistics.median(tours)
        print(f"| renderer | setting | median wall (s) | spread (s) | RMSE vs its converged (8-bit levels) | max | > 1 level |")
        print("| --- | --- | ---: | ---: | ---: | ---: | ---: |")
        print(f"| ours | exact / bounded V | {to:.3f} | {min(tours):.3f}–{max(tours):.3f} | ≤ 1 (max, by construction) | ≤ 1 | 0 |")
        for c in LADDER:
            t = statistics.median(tpov[c])
            er, mx, frac = epov[c]
            print(f"| POV-Ray | area_light {c[0]}×{c[0]}, adaptive {c[1]} | {t:.3f} | {min(tpov[c]):.3f}–"
                  f"{max(tpov[c]):.3f} | {er:.3f} | {mx} | {100 * frac:.2f} % |")
        # "The same error", two readings: (a) RMSE <= 1 level; (b) also at most 0.1 % of the
        # values off by more than 1 (nearer our max <= 1). POV-Ray's time: its fastest setting that
        # meets it (its times are nearly flat across settings here, so no interpolation).
        for label, ok in (("RMSE <= 1", lambda er, mx, fr: er <= 1.0),
                          ("RMSE <= 1 and <= 0.1 % of values off by > 1", lambda er, mx, fr: er <= 1.0 and fr <= 0.001)):
            meet = sorted((statistics.median(tpov[c]), c) for c in LADDER if ok(*epov[c]))
            if not meet:
                print(f"{tag}, {label}: no POV-Ray setting of the ladder meets it")
                met = False
                continue
            tp, c = meet[0]
            r = to / tp
            print(f"{tag}, {label}: POV-Ray's fastest setting {c} {tp:.3f} s; ours {to:.3f} s; "
                  f"ours / POV-Ray = {r:.3f} (target <= 0.5: {'met' if r <= 0.5 else 'NOT met'})")
            met = met and r <= 0.5
            cpu_ours = statistics.median(c for l, c in CPU if l == (tag, "ours"))
            cpu_pov = statistics.median(x for l, x in CPU if l == (tag,) + c)
            print(f"  the same pair in CPU time (user + sys, median): ours {cpu_ours:.3f} s, POV-Ray {cpu_pov:.3f} s, "
                  f"ratio {cpu_ours / cpu_pov:.3f}")
    print(f"\nload: {open('/proc/loadavg').read().split()[:3]} at end; work files in {work}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
