#!/usr/bin/env python3
"""Another tool reads trackride's HDF5 data files: h5py finds in every channel and spectrum file
of a processed sample the numbers of the CSV form, bit for bit, with the units the JSON states
and the types docs/formats.md gives; and a second process writes the same bytes.
Usage: hdf5_interop_test.py TRACKRIDE SAMPLE_DIR WORK_DIR"""
import csv
import json
import math
import os
import subprocess
import sys

import h5py

trackride, sample, work = sys.argv[1], sys.argv[2], sys.argv[3]
h5_out, csv_out = os.path.join(work, "h5"), os.path.join(work, "csv")
again = os.path.join(work, "h5-again")
for out, more in ((h5_out, []), (csv_out, ["--csv"]), (again, [])):
    subprocess.run([trackride, "process", sample, "--out", out, "--quiet"] + more, check=True,
                   stdout=subprocess.DEVNULL)


def csv_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    # float() of trackride's shortest round-trip text is the double it wrote; empty is NaN.
    return {name: [float(r[i]) if r[i] else math.nan for r in rows[1:]] for i, name in enumerate(rows[0])}


def same(a, b):
    return len(a) == len(b) and all(x == y or (math.isnan(x) and math.isnan(y)) for x, y in zip(a, b))


checked = 0
for stage in ("1-ingest", "2-psd", "3-invert"):
    index = json.load(open(os.path.join(h5_out, stage, "index.json")))
    for item in index["items"]:
        meta = json.load(open(os.path.join(h5_out, stage, item)))
        csv_meta = json.load(open(os.path.join(csv_out, stage, item)))
        h5 = h5py.File(os.path.join(h5_out, stage, meta["hdf5"]), "r")
        text = csv_columns(os.path.join(csv_out, stage, csv_meta["csv"]))
        assert sorted(h5.keys()) == sorted(text.keys()), (item, list(h5.keys()), list(text.keys()))
        units = {c["name"]: c["unit"] for c in meta.get("columns", [])}
        if not units:  # a channel: distance, value, segment
            units = {"distance_m": "m", meta["channel"]["value_column"]: meta["channel"]["value_unit"], "segment": "1"}
        for name, values in text.items():
            assert same([float(v) for v in h5[name][:]], values), (item, name)
            want = {"segment": "<u4", "masked": "|u1"}.get(name, "<f8")
            assert h5[name].dtype.str == want, (item, name, h5[name].dtype.str)
            assert h5[name].attrs["unit"].decode() == units[name], (item, name, h5[name].attrs["unit"])
            checked += 1
        with open(os.path.join(h5_out, stage, meta["hdf5"]), "rb") as a, \
                open(os.path.join(again, stage, meta["hdf5"]), "rb") as b:
            assert a.read() == b.read(), (item, "another process wrote other bytes")
print(f"h5py read {checked} columns, each equal to its CSV form")
