#!/usr/bin/env python3
"""import-bench.py BUILD_DIR — model import against `assimp info` (docs/performance.md, Import),
run by `make bench`. For each glmark2-data model: `phong-render SCENE -o x.png --backend cpu
--size 8x8` on glmark2-shading.json with the model in it, the same scene with a builtin sphere
(the floor: start-up, parse, render, PNG), `assimp info FILE` and `assimp info FILE -r` (raw).
ROUNDS (9) rounds, the order reversed every other round; prints per model the median CPU time
(user + sys, children included) of each command and ours / `assimp info`.
"""
import json
import os
import statistics
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import benchtime  # noqa: E402
MODELS = "/usr/share/glmark2/models"
NAMES = ["bunny.obj", "asteroid-high.3ds", "cat.3ds", "horse.3ds"]


def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) >= 2 else 2
    render = os.path.join(os.path.abspath(sys.argv[1]), "bin", "phong-render")
    rounds = int(os.environ.get("ROUNDS", "9"))
    missing = [n for n in NAMES if not os.path.exists(os.path.join(MODELS, n))]
    if missing:
        print(f"import-bench: {missing} not in {MODELS} (Debian package glmark2-data)", file=sys.stderr)
        return 2
    work = tempfile.mkdtemp(prefix="import-bench.")
    base = json.load(open(os.path.join(HERE, "..", "configs", "glmark2-shading.json")))
    scenes = {}
    for name in NAMES + [None]:
        scene = json.loads(json.dumps(base))
        geometry = {"builtin": "sphere", "segments": 64} if name is None else {"file": os.path.join(MODELS, name)}
        scene["objects"][0]["geometry"] = geometry
        scenes[name] = os.path.join(work, f"{name or 'floor'}.json")
        json.dump(scene, open(scenes[name], "w"))
    commands = {("ours", n): [render, scenes[n], "-o", os.path.join(work, "x.png"), "--backend", "cpu",
                              "--size", "8x8"] for n in NAMES + [None]}
    for n in NAMES:
        commands["info", n] = ["assimp", "info", os.path.join(MODELS, n)]
        commands["raw", n] = ["assimp", "info", os.path.join(MODELS, n), "-r"]
    print(f"== import: {rounds} rounds, CPU time (user + sys, children included)")
    print(f"load: {open('/proc/loadavg').read().split()[:3]} at start")
    cpu = {}
    for r in range(rounds):
        for key in (list(commands) if r % 2 == 0 else list(reversed(commands))):
            cpu.setdefault(key, []).append(benchtime.timed(commands[key], "import-bench")[2])
    med = {k: statistics.median(v) * 1000 for k, v in cpu.items()}
    floor = med["ours", None]
    print("| model | ours | ours - floor | assimp info | assimp info -r | ours / assimp info |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for n in NAMES:
        print(f"| {n} | {med['ours', n]:.0f} ms | {med['ours', n] - floor:.0f} ms | {med['info', n]:.0f} ms |"
              f" {med['raw', n]:.0f} ms | {med['ours', n] / med['info', n]:.2f} |")
    print(f"| floor: one builtin sphere | {floor:.0f} ms | | | | |")
    print(f"load: {open('/proc/loadavg').read().split()[:3]} at end")
    return 0


if __name__ == "__main__":
    sys.exit(main())
