#!/usr/bin/env python3
"""shadows-cost.py BUILD_DIR [OTHER_BUILD_DIR] — what shadows cost in both renderers
(docs/performance.md, shadows), run by `make bench`. CPU: `phong-render --backend cpu` on the
five app/bench/configs/shadows-{off,hard,soft,cube-off,cube-soft}.json, whole command, wall and
CPU time (user + sys). GL: `phong-bench frame` on shadows-{off,hard,soft}.json at 800x600 (soft
is PCSS), still (the maps are cached) and turning (--turn 30: every frame renders the maps
again), medians of wall_ms and cpu_ms per frame. ROUNDS interleaved rounds; with
OTHER_BUILD_DIR its binaries run in the same rounds. Prints one line per build, scene and mode.
Environment: ROUNDS (5), FRAMES (100). The GL part runs under xvfb-run when there is no DISPLAY.
"""
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIGS = os.path.join(HERE, "..", "configs")
sys.path.insert(0, HERE)
import benchtime  # noqa: E402
CPU_SCENES = ["off", "hard", "soft", "cube-off", "cube-soft"]
GL_SCENES = ["off", "hard", "soft"]


def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) >= 2 else 2
    if not os.environ.get("DISPLAY") and shutil.which("xvfb-run"):
        return subprocess.call(["xvfb-run", "-a", "-s", "-screen 0 1920x1080x24", sys.executable] + sys.argv)
    builds = [os.path.abspath(b) for b in sys.argv[1:3]]
    rounds = int(os.environ.get("ROUNDS", "5"))
    frames = os.environ.get("FRAMES", "100")
    work = tempfile.mkdtemp(prefix="shadows-cost.")
    label = (lambda b: b + " ") if len(builds) > 1 else (lambda b: "")
    print(f"== shadows' cost: {rounds} rounds; load {open('/proc/loadavg').read().split()[:3]} at start")

    wall, cpu = {}, {}
    for _ in range(rounds):
        for s in CPU_SCENES:
            for b in builds:
                _, w, c = benchtime.timed([os.path.join(b, "bin", "phong-render"), os.path.join(CONFIGS, f"shadows-{s}.json"),
                                 "-o", os.path.join(work, f"{s}.png"), "--backend", "cpu"], "shadows-cost")
                wall.setdefault((b, s), []).append(1000 * w)
                cpu.setdefault((b, s), []).append(1000 * c)
    print("-- CPU renderer, whole command (ms)")
    for b in builds:
        for s in CPU_SCENES:
            w, c = wall[(b, s)], cpu[(b, s)]
            print(f"{label(b)}{s:9s}: wall median {statistics.median(w):.0f} ms (min {min(w):.0f}), "
                  f"CPU median {statistics.median(c):.0f} ms")

    gw, gc = {}, {}
    for _ in range(rounds):
        for turn in (False, True):
            for s in GL_SCENES:
                for b in builds:
                    cmd = [os.path.join(b, "bin", "phong-bench"), "frame", os.path.join(CONFIGS, f"shadows-{s}.json"),
                           "--size", "800x600", "--frames", frames, "--warmup", "5"] + (["--turn", "30"] if turn else [])
                    line = json.loads(benchtime.timed(cmd, "shadows-cost")[0].strip().splitlines()[-1])
                    gw.setdefault((b, s, turn), []).append(line["wall_ms_median"])
                    gc.setdefault((b, s, turn), []).append(line.get("cpu_ms_median", float("nan")))
    print("-- GL frame (phong-bench frame, 800x600), medians over the rounds of each run's median")
    for b in builds:
        for turn in (False, True):
            for s in GL_SCENES:
                w, c = gw[(b, s, turn)], gc[(b, s, turn)]
                print(f"{label(b)}{s:5s} {'turning' if turn else 'still  '}: wall {statistics.median(w):.2f} ms, "
                      f"CPU {statistics.median(c):.2f} ms per frame")
    shutil.rmtree(work)
    return 0


if __name__ == "__main__":
    sys.exit(main())
