"""Checks that the reference did the same work: the largest relative difference between
trackride's density and scipy's over the bins trackride does not mask. Exits 1 above 1e-9.
Usage: compare_psd.py TRACKRIDE_PSD REFERENCE_PSD_CSV   (TRACKRIDE_PSD: its .psd.h5 or .psd.csv)"""
import sys

import h5py
import numpy as np
import pandas as pd

if sys.argv[1].endswith(".h5"):
    with h5py.File(sys.argv[1], "r") as f:
        ours = pd.DataFrame({name: f[name][:] for name in ("density", "masked")})
else:
    ours = pd.read_csv(sys.argv[1])
theirs = pd.read_csv(sys.argv[2])
if len(ours) != len(theirs):
    sys.exit(f"compare_psd.py: {len(ours)} bins against {len(theirs)}")
kept = ours["masked"].to_numpy() == 0
a, b = ours["density"].to_numpy()[kept], theirs["psd"].to_numpy()[kept]
worst = float(np.max(np.abs(a - b) / np.abs(b)))
print(f"largest relative difference of the two densities over {kept.sum()} bins: {worst:.1e}")
sys.exit(0 if worst < 1e-9 else 1)
