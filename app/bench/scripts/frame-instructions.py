#!/usr/bin/env python3
"""frame-instructions.py BUILD [OTHER_BUILD ...] — instructions per frame of `phong-bench frame`,
a cost that no load can move; section 8 of run-benchmarks.sh (`make bench`; run it under X).
Counts every instruction of the process under callgrind, llvmpipe on the main thread
(LP_NUM_THREADS=0), Mesa's and Qt's shader caches off; per frame = (Ir(N2) − Ir(N1)) / (N2 − N1),
so start-up and compiles cancel. Scenes: the glmark2-matched cat at 1, 4 and 16 point lights
(`--turn 144`). Prints Mi instructions per frame per scene and build, and each further BUILD as
a ratio to the first. glmark2 cannot be counted so (app/bench/README.md).
"""
import os
import re
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
    print(__doc__)
    sys.exit(0 if len(sys.argv) > 1 else 2)
builds = sys.argv[1:]
here = os.path.dirname(os.path.abspath(__file__))
configs = os.path.join(here, "..", "configs")
scenes = {1: os.path.join(configs, "glmark2-shading.json"), 4: os.path.join(configs, "glmark2-shading-lights4.json"),
          16: os.path.join(configs, "glmark2-shading-lights16.json")}
N1, N2 = 4, 24
tmp = tempfile.mkdtemp(prefix="phong-frame-ir-")
env = dict(os.environ, LP_NUM_THREADS="0", QT_DISABLE_SHADER_DISK_CACHE="1", MESA_SHADER_CACHE_DISABLE="true")


def instructions(tag, cmd):
    out = os.path.join(tmp, tag)
    run = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}"] + cmd, env=env,
                         capture_output=True, text=True)
    if run.returncode != 0 or not os.path.exists(out):
        sys.exit(f"frame-instructions.py: {' '.join(cmd)} failed:\n{run.stderr[-1500:]}")
    with open(out) as f:
        return int(re.search(r"^summary: (\d+)", f.read(), re.M).group(1))


jobs = []
for n in scenes:
    for frames in (N1, N2):
        for b in builds:
            jobs.append(((b, n, frames), [os.path.join(b, "bin", "phong-bench"), "frame", scenes[n], "--frames",
                                          str(frames), "--warmup", "2", "--turn", "144"]))
with ThreadPoolExecutor(2) as pool:
    counts = dict(zip([j[0] for j in jobs],
                      pool.map(lambda j: instructions(f"{abs(hash(j[0]))}", j[1]), jobs)))
per = {(who, n): (counts[(who, n, N2)] - counts[(who, n, N1)]) / (N2 - N1) / 1e6 for who in builds for n in scenes}
ref = builds[0]
print(f"== 8. instructions per frame (callgrind, one thread, {N2 - N1} frames), millions; ratio to {ref}")
for who in builds:
    cells = "; ".join(f"{n} lights {per[(who, n)]:.2f} ({per[(who, n)] / per[(ref, n)]:.3f})" for n in scenes)
    light = (per[(who, 16)] - per[(who, 1)]) / 15
    ref_light = (per[(ref, 16)] - per[(ref, 1)]) / 15
    print(f"{who}: {cells}; per light {light:.3f} ({light / ref_light:.3f})", flush=True)
