#!/usr/bin/env python3
"""What the shading guards cost per light in the baked program (docs/performance.md, issue 14 part 1).

    xvfb-run -a -s "-screen 0 1024x768x24" python3 app/bench/scripts/guard-cost.py BUILD [ROUNDS]

Dumps the fragment shaders `phong-bench frame` compiles for the glmark2 cat at 1 and 16 point
lights (Mesa's MESA_SHADER_DUMP_PATH), writes three edited copies of each, and reads them back
in place of the originals (MESA_SHADER_READ_PATH; Qt's program-binary cache is switched off so
that the source is compiled):

  A  as shipped
  B  l = normalize(toLight) instead of safeNormalize(toLight) in pointLight
  D  glmark2's specular, pow(max(dot(r, v), 0.0), alpha), instead of powCosine(oneMinusCos(r, v), alpha)
  C  B and D

The runs are interleaved (A B C D at 1 and 16 lights per round). Prints, per variant, the medians
of cpu_ms_median (process CPU per frame, llvmpipe's threads included: steadier than wall on a
loaded machine) and wall_ms_median, and the cost per light (t16 - t1) / 15. Changes no file of
the project; a measurement tool only.
"""
import glob
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

build = sys.argv[1] if len(sys.argv) > 1 else "build"
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
here = os.path.dirname(os.path.abspath(__file__))
configs = os.path.join(here, "..", "configs")
bench = os.path.join(build, "bin", "phong-bench")
scenes = {1: os.path.join(configs, "glmark2-shading.json"), 16: os.path.join(configs, "glmark2-shading-lights16.json")}
args = ["frame", "--frames", "100", "--warmup", "10", "--turn", "144"]
tmp = tempfile.mkdtemp(prefix="phong-guards-")
base = dict(os.environ, QT_DISABLE_SHADER_DISK_CACHE="1")


def run(scene, env):
    out = subprocess.run([bench, args[0], scene] + args[1:], env=env, capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


dump = os.path.join(tmp, "dump")
os.makedirs(dump)
for scene in scenes.values():
    run(scene, dict(base, MESA_SHADER_DUMP_PATH=dump))

LIGHT = ("vec3 l = safeNormalize(toLight);", "vec3 l = normalize(toLight);")
SPEC_C = re.compile(r"float specC = oneMinusCos\(r, v\);")
SPEC = ("powCosine(specC, alpha)", "pow(max(dot(r, v), 0.0), alpha)")
edits = {"B": [LIGHT], "D": [SPEC], "C": [LIGHT, SPEC]}
for variant, changes in edits.items():
    os.makedirs(os.path.join(tmp, variant))
    for path in glob.glob(os.path.join(dump, "FS_*.glsl")):
        text = open(path).read()
        for old, new in changes:
            if old not in text:
                sys.exit(f"{path}: '{old}' not found: the shader changed, update this script")
            text = text.replace(old, new)
        if SPEC in changes:  # the chord is no longer read
            text = SPEC_C.sub("float specC = 0.0;", text)
        with open(os.path.join(tmp, variant, os.path.basename(path)), "w") as f:
            f.write(text)

cpu = {(v, n): [] for v in "ABCD" for n in scenes}
wall = {(v, n): [] for v in "ABCD" for n in scenes}
for _ in range(rounds):
    for v in "ABCD":
        env = base if v == "A" else dict(base, MESA_SHADER_READ_PATH=os.path.join(tmp, v))
        for n, scene in scenes.items():
            r = run(scene, env)
            cpu[(v, n)].append(r["cpu_ms_median"])
            wall[(v, n)].append(r["wall_ms_median"])

med = statistics.median
a = (med(cpu[("A", 16)]) - med(cpu[("A", 1)])) / 15
for v in "ABCD":
    c1, c16 = med(cpu[(v, 1)]), med(cpu[(v, 16)])
    w1, w16 = med(wall[(v, 1)]), med(wall[(v, 16)])
    per = (c16 - c1) / 15
    print(f"{v}: CPU 1 light {c1:.2f} ms, 16 lights {c16:.2f} ms, per light {per:.3f} ms ({per / a:.2f} of A)"
          f" | wall {w1:.2f} / {w16:.2f} ms, per light {(w16 - w1) / 15:.3f}"
          f" | 16-light CPU rounds {' '.join(f'{x:.2f}' for x in cpu[(v, 16)])}")
