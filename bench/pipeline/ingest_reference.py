"""What `trackride ingest` does to a logged axle-accelerometer record, in pandas: read the
CSV, turn time into distance at the run's speed, and write distance, acceleration and the
segment index with pandas's shortest round-trip floats (as trackride writes them).
Usage: ingest_reference.py IN_CSV SPEED_MPS OUT_CSV"""
import sys

import pandas as pd

src, speed_mps, dst = sys.argv[1], float(sys.argv[2]), sys.argv[3]
df = pd.read_csv(src, comment="#", usecols=["time_s", "accel"], dtype="float64", engine="c")
out = pd.DataFrame({"distance_m": df["time_s"] * speed_mps, "accel_mps2": df["accel"], "segment": 0})
out.to_csv(dst, index=False)
