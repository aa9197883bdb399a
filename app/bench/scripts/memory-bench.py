#!/usr/bin/env python3
"""memory-bench.py BUILD_DIR — peak memory of global renders (docs/performance.md, Global renders
in bounded memory), run by `make bench`: `phong-render DEFAULT.json -o OUT --size S
--illumination global --samples 1` on the editor's default scene (--print-default-scene) at
1024², 4096² (.png and .exr) and 8192²; prints per render the peak RSS and CPU time (the
child's own getrusage) beside the bound of docs/performance.md (4 or 12 bytes a pixel).
SIZES ("1024:png 4096:png 4096:exr 8192:png") picks the renders.
"""
import os
import subprocess
import sys
import tempfile


def run(cmd):
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(p.pid, 0)
    err = p.stderr.read().decode(errors="replace")
    if status != 0:
        sys.exit(f"memory-bench: {' '.join(cmd)} failed ({status}):\n{err[-2000:]}")
    return usage.ru_maxrss * 1024 / 1e6, usage.ru_utime + usage.ru_stime


def main():
    if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) >= 2 else 2
    render = os.path.join(os.path.abspath(sys.argv[1]), "bin", "phong-render")
    work = tempfile.mkdtemp(prefix="memory-bench.")
    scene = os.path.join(work, "default.json")
    with open(scene, "w") as f:
        subprocess.run([render, "--print-default-scene"], stdout=f, check=True)
    sizes = os.environ.get("SIZES", "1024:png 4096:png 4096:exr 8192:png").split()
    print("== global renders in bounded memory: the default scene, 1 path a pixel")
    print(f"load: {open('/proc/loadavg').read().split()[:3]} at start")
    print("| size | output | peak RSS | the bound | CPU (user + sys) |")
    print("| --- | --- | ---: | ---: | ---: |")
    for item in sizes:
        n, ext = item.split(":")
        out = os.path.join(work, f"out.{ext}")
        rss, cpu = run([render, scene, "-o", out, "--size", f"{n}x{n}", "--illumination", "global",
                        "--samples", "1"])
        bound = int(n) ** 2 * (12 if ext in ("exr", "pfm") else 4) / 1e6
        extra = "the file" if ext in ("exr", "pfm") else "fixed"
        print(f"| {n}² | .{ext} | {rss:.1f} MB | {bound:.1f} MB + {extra} | {cpu:.2f} s |")
        os.remove(out)
    print(f"load: {open('/proc/loadavg').read().split()[:3]} at end")
    return 0


if __name__ == "__main__":
    sys.exit(main())
