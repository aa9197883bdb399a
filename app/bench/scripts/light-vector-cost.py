#!/usr/bin/env python3
"""light-vector-cost.py BUILD_DIR [ROUNDS] — what plain normalize of l saves (docs/performance.md,
"Plain normalize of l against glmark2").

One binary, three programs per light count (1, 4, 16 point lights, the glmark2 cat scenes of
app/bench/configs), interleaved within each round (the order reverses every other round):
  glmark2   glmark2 --off-screen -b shading:shading=phong:num-lights=N
  plain     phong-bench frame on the scene as it is: VariantKey::extremeGeometry false, l by normalize
  safe      the same scene with the first point light's x moved from 0 to 1e-13: a nonzero
            coordinate below 1e-12 sets extremeGeometry (docs/numerics.md), so l takes the scaled
            safeNormalize, as every variant did before the flag; the picture is the same
Per light = (t16 - t1) / 15 of the medians. Prints wall and CPU (user + sys of the process,
llvmpipe's threads included) per frame. Run under X (xvfb-run -a -s "-screen 0 1920x1080x24").
"""
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIGS = os.path.join(HERE, "..", "configs")
SIZE = "800x600"
DURATION = 4
TURN = 36 * DURATION


def scene_path(n):
    return os.path.join(CONFIGS, "glmark2-shading.json" if n == 1 else f"glmark2-shading-lights{n}.json")


def safe_copy(path, tmpdir):
    with open(path) as f:
        scene = json.load(f)
    point = next(l for l in scene["lights"] if l["type"] == "point")
    if point["position"][0] != 0:
        sys.exit(f"{path}: the first point light's x is not 0")
    point["position"][0] = 1e-13
    out = os.path.join(tmpdir, "safe-" + os.path.basename(path))
    with open(out, "w") as f:
        json.dump(scene, f)
    return out


def glmark2_ms(n):
    out = subprocess.run(
        ["glmark2", "--off-screen", "--size", SIZE, "-b", f"shading:shading=phong:num-lights={n}:duration={DURATION}"],
        capture_output=True, text=True).stdout
    return float(re.search(r"FrameTime: ([0-9.]+)", out).group(1))


def ours(bench, scene):
    out = subprocess.run([bench, "frame", scene, "--size", SIZE, "--frames", "100", "--turn", str(TURN)],
                         capture_output=True, text=True, check=True).stdout
    d = json.loads(out.strip().splitlines()[-1])
    return d["wall_ms_median"], d.get("cpu_ms_median", float("nan")), d["variant"]


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    bench = os.path.join(sys.argv[1], "bin", "phong-bench")
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    print("load at start:", open("/proc/loadavg").read().split()[:3])
    med = {}
    with tempfile.TemporaryDirectory() as tmp:
        for n in (1, 4, 16):
            plain_scene, safe_scene = scene_path(n), safe_copy(scene_path(n), tmp)
            runs = {"glmark2": [], "plain": [], "safe": [], "plain_cpu": [], "safe_cpu": []}
            variants = {}
            for r in range(rounds):
                order = ["glmark2", "plain", "safe"] if r % 2 == 0 else ["safe", "plain", "glmark2"]
                for what in order:
                    if what == "glmark2":
                        runs["glmark2"].append(glmark2_ms(n))
                    else:
                        wall, cpu, variant = ours(bench, plain_scene if what == "plain" else safe_scene)
                        runs[what].append(wall)
                        runs[what + "_cpu"].append(cpu)
                        variants[what] = variant
            for k, v in runs.items():
                med[(n, k)] = statistics.median(v)
            print(f"lights {n}: glmark2 {med[(n, 'glmark2')]:.3f} ms; plain {med[(n, 'plain')]:.3f} ms wall "
                  f"{med[(n, 'plain_cpu')]:.3f} CPU ({med[(n, 'plain')] / med[(n, 'glmark2')]:.2f}x glmark2); "
                  f"safe {med[(n, 'safe')]:.3f} ms wall {med[(n, 'safe_cpu')]:.3f} CPU "
                  f"({med[(n, 'safe')] / med[(n, 'glmark2')]:.2f}x)")
            print(f"  rounds: " + "; ".join(f"{k} " + " ".join(f"{x:.3f}" for x in v) for k, v in runs.items()))
            print(f"  variants: plain {variants['plain']}, safe {variants['safe']}")
    for k in ("glmark2", "plain", "safe", "plain_cpu", "safe_cpu"):
        med[("per", k)] = (med[(16, k)] - med[(1, k)]) / 15
    g = med[("per", "glmark2")]
    print(f"per light (1 -> 16): glmark2 {g:.4f} ms; plain {med[('per', 'plain')]:.4f} ms "
          f"({med[('per', 'plain')] / g:.2f}x); safe {med[('per', 'safe')]:.4f} ms ({med[('per', 'safe')] / g:.2f}x); "
          f"plain/safe wall {med[('per', 'plain')] / med[('per', 'safe')]:.2f}, "
          f"CPU {med[('per', 'plain_cpu')] / med[('per', 'safe_cpu')]:.2f}")
    print("load at end:", open("/proc/loadavg").read().split()[:3])


if __name__ == "__main__":
    main()
