"""Runs a command REPEATS times and prints the medians of its wall time, CPU time (user +
system of the process and its children) and peak resident memory, as one line of key=value.
With --fresh DIR, DIR is removed before each run, outside the timing (a command's output folder).
Usage: measure.py REPEATS [--fresh DIR] COMMAND [ARG...]"""
import os
import shutil
import statistics
import subprocess
import sys
import time

repeats = int(sys.argv[1])
command = sys.argv[2:]
fresh = None
if command[:1] == ["--fresh"]:
    fresh, command = command[1], command[2:]
walls, cpus, peaks = [], [], []
for _ in range(repeats):
    if fresh:
        shutil.rmtree(fresh, ignore_errors=True)
    t0 = time.perf_counter()
    pid = subprocess.Popen(command, stdout=subprocess.DEVNULL).pid
    _, status, usage = os.wait4(pid, 0)
    walls.append(time.perf_counter() - t0)
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"measure.py: {' '.join(command)} exited {os.waitstatus_to_exitcode(status)}")
    cpus.append(usage.ru_utime + usage.ru_stime)
    peaks.append(usage.ru_maxrss / 1024)  # KiB -> MiB
print(f"wall_s={statistics.median(walls):.3f} cpu_s={statistics.median(cpus):.3f} "
      f"peak_mib={statistics.median(peaks):.1f}")
