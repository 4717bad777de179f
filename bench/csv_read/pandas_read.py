"""Reads the same logged CSV with pandas.read_csv and prints throughput and peak memory."""
import os
import resource
import sys
import time

import pandas as pd

path = sys.argv[1]
t0 = time.perf_counter()
c0 = time.process_time()  # CPU time of this process: robust to other load on the machine
df = pd.read_csv(path, comment="#", usecols=["time_s", "accel"], dtype="float64", engine="c")
cpu = time.process_time() - c0
seconds = time.perf_counter() - t0
size = os.path.getsize(path)
peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 / 1e6
print(f"rows={len(df)} seconds={seconds:.4f} cpu_seconds={cpu:.4f} mb_per_s={size / 1e6 / cpu:.1f} "
      f"peak_rss_mb={peak_mb:.1f} checksum={df['accel'].sum():.6f}")
