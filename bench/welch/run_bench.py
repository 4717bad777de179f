#!/usr/bin/python3
"""Welch PSD of a 1e7-sample record: trackride (welch_bench) against scipy.signal.welch.

Same data (written once to a temporary file of raw doubles), same settings: 4096-point
periodic Hann segments, 50 % overlap, one-sided density, mean of the segment periodograms;
once with linear and once with mean (scipy: 'constant') detrend. Prints the time of each
(best of --repeats), the ratio scipy / trackride, the largest relative difference of the two
spectra over all bins, and the extra memory each needs beyond the record.
Run with Debian's python3 (numpy, scipy):  /usr/bin/python3 bench/welch/run_bench.py BINARY
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import tracemalloc

import numpy as np
import scipy
import scipy.signal


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("binary", help="path of the built welch_bench executable")
    p.add_argument("--samples", type=int, default=10_000_000)
    p.add_argument("--nperseg", type=int, default=4096)
    p.add_argument("--spacing", type=float, default=0.1, help="sample spacing [m]")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--seed", type=int, default=20261213)
    a = p.parse_args()

    # A track-like record: a random walk (steep, red spectrum) plus white reading noise, with an
    # offset, so that the detrend matters; in metres.
    rng = np.random.default_rng(a.seed)
    x = 0.02 + 1e-4 * np.cumsum(rng.standard_normal(a.samples)) + 1e-3 * rng.standard_normal(a.samples)
    x = np.ascontiguousarray(x, dtype="<f8")
    fs = 1.0 / a.spacing
    print(f"record: {a.samples} samples at {a.spacing} m; segments {a.nperseg} hann, 50 % overlap; "
          f"numpy {np.__version__}, scipy {scipy.__version__}")

    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        rec = os.path.join(tmp, "record.f64")
        x.tofile(rec)
        for ours, theirs in (("linear", "linear"), ("mean", "constant")):
            out = os.path.join(tmp, f"psd_{ours}.f64")
            run = subprocess.run([a.binary, rec, repr(a.spacing), str(a.nperseg), ours, out, str(a.repeats)],
                                 check=True, capture_output=True, text=True)
            tr = json.loads(run.stdout)
            s_tr = np.fromfile(out, dtype="<f8")

            best = float("inf")
            for _ in range(a.repeats):
                t0 = time.perf_counter()
                f, s_sp = scipy.signal.welch(x, fs=fs, window="hann", nperseg=a.nperseg,
                                             noverlap=a.nperseg // 2, detrend=theirs,
                                             scaling="density", average="mean")
                best = min(best, time.perf_counter() - t0)
            tracemalloc.start()
            scipy.signal.welch(x, fs=fs, window="hann", nperseg=a.nperseg, noverlap=a.nperseg // 2,
                               detrend=theirs, scaling="density", average="mean")
            _, scipy_peak = tracemalloc.get_traced_memory()
            tracemalloc.stop()

            rel = np.max(np.abs(s_tr - s_sp) / np.abs(s_sp))
            ratio = best / tr["time_s"]
            print(f"detrend {ours:6s}: trackride {tr['time_s']:.4f} s, scipy {best:.4f} s, "
                  f"ratio scipy/trackride {ratio:.1f}x; max relative difference {rel:.2e} over "
                  f"{s_sp.size} bins ({tr['segments']} segments)")
            print(f"               extra memory: trackride holds {tr['extra_bytes_held'] / 1024:.0f} KiB "
                  f"(max RSS grew {tr['max_rss_growth_kib']} KiB), scipy peak {scipy_peak / 2**20:.0f} MiB "
                  f"(record {x.nbytes / 2**20:.0f} MiB)")
            ok = ok and rel < 1e-9
    print("PASS: spectra agree to < 1e-9" if ok else "FAIL: spectra differ by >= 1e-9")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
