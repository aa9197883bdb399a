"""benchtime: the one timed command of the bench scripts (a module they import, so run by
`make bench` through them). timed(cmd, who) -> (stdout, wall seconds, CPU seconds): CPU is user
+ sys of the process and its threads, which waiting for a core on a loaded machine does not
inflate. A command that fails ends the script with "WHO: CMD failed (STATUS)" and its stderr.
"""
import resource
import subprocess
import sys
import time


def timed(cmd, who, env=None, nice=False):
    if nice:
        cmd = ["nice", "-n", "10"] + cmd
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    wall = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        sys.exit(f"{who}: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    return p.stdout, wall, r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime
