"""Checks that the reference did the same work: the largest relative difference between
trackride's density and scipy's over the bins trackride does not mask. Exits 1 above 1e-9.
Usage: compare_psd.py TRACKRIDE_PSD_CSV REFERENCE_PSD_CSV"""
import sys

import numpy as np
import pandas as pd

ours = pd.read_csv(sys.argv[1])
theirs = pd.read_csv(sys.argv[2])
if len(ours) != len(theirs):
    sys.exit(f"compare_psd.py: {len(ours)} bins against {len(theirs)}")
kept = ours["masked"].to_numpy() == 0
a, b = ours["density"].to_numpy()[kept], theirs["psd"].to_numpy()[kept]
worst = float(np.max(np.abs(a - b) / np.abs(b)))
print(f"largest relative difference of the two densities over {kept.sum()} bins: {worst:.1e}")
sys.exit(0 if worst < 1e-9 else 1)
