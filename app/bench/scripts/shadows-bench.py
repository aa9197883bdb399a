#!/usr/bin/env python3
# CPU renderer with and without shadows (docs/performance.md): ROUNDS interleaved rounds of
# the five app/bench/configs/shadows-*.json scenes; medians of wall and CPU time. Usage: shadows-bench.py ROUNDS
# PHONG_RENDER: the phong-render to time (build/bin/phong-render); several separated by ':' are
# interleaved within every round (e.g. a build from before a change and one after it).
import subprocess, time, resource, statistics, sys
import os
B=os.environ.get("PHONG_RENDER", "build/bin/phong-render").split(":")
D=os.path.dirname(os.path.abspath(__file__))
scenes=["off","hard","soft","cube-off","cube-soft"]  # app/bench/configs/shadows-NAME.json, interleaved
wall={(b,s):[] for b in B for s in scenes}; cpu={(b,s):[] for b in B for s in scenes}
for r in range(int(sys.argv[1])):
    for s in scenes:
        for b in B:
            ru0=resource.getrusage(resource.RUSAGE_CHILDREN)
            t=time.perf_counter()
            subprocess.run([b, os.path.join(D, "..", "configs", "shadows-" + s + ".json"), "-o", "/tmp/shadows-" + s + ".png", "--backend", "cpu"], check=True)
            wall[b,s].append(time.perf_counter()-t)
            ru1=resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu[b,s].append(ru1.ru_utime-ru0.ru_utime+ru1.ru_stime-ru0.ru_stime)
for b in B:
    for s in scenes:
        print(f"{b if len(B) > 1 else ''} {s}: median wall {statistics.median(wall[b,s])*1000:.0f} ms, median CPU {statistics.median(cpu[b,s])*1000:.0f} ms, min wall {min(wall[b,s])*1000:.0f} ms")
