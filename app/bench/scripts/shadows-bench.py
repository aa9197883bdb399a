#!/usr/bin/env python3
# CPU renderer with and without shadows (docs/performance.md): ROUNDS interleaved rounds of
# the five app/bench/configs/shadows-*.json scenes; medians of wall and CPU time. Usage: shadows-bench.py ROUNDS
import subprocess, time, resource, statistics, sys
import os
B=os.environ.get("PHONG_RENDER", "build/bin/phong-render")
D=os.path.dirname(os.path.abspath(__file__))
scenes=["off","hard","soft","cube-off","cube-soft"]  # app/bench/configs/shadows-NAME.json, interleaved
wall={s:[] for s in scenes}; cpu={s:[] for s in scenes}
for r in range(int(sys.argv[1])):
    for s in scenes:
        ru0=resource.getrusage(resource.RUSAGE_CHILDREN)
        t=time.perf_counter()
        subprocess.run([B, os.path.join(D, "..", "configs", "shadows-" + s + ".json"), "-o", "/tmp/shadows-" + s + ".png", "--backend", "cpu"], check=True)
        wall[s].append(time.perf_counter()-t)
        ru1=resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu[s].append(ru1.ru_utime-ru0.ru_utime+ru1.ru_stime-ru0.ru_stime)
for s in scenes:
    print(f"{s}: median wall {statistics.median(wall[s])*1000:.0f} ms, median CPU {statistics.median(cpu[s])*1000:.0f} ms, min wall {min(wall[s])*1000:.0f} ms")
