#!/usr/bin/env python3
"""`trackride process` on each sample of samples/ writes the files whose hashes
tests/process/sample_outputs.sha256 stores: a guard that a change meant to keep the behaviour
(a refactor) keeps every output.

Usage: sample_outputs_test.py [--update] TRACKRIDE SAMPLES_DIR WORK_DIR [-- PROCESS_OPTION ...]
  Runs `TRACKRIDE process SAMPLES_DIR/<sample> --out <folder in WORK_DIR>` for every sample
  and compares each file written with its stored canonical hash; with
  TRACKRIDE_EXACT_SAMPLE_OUTPUTS=1 also with its stored raw SHA-256. PROCESS_OPTIONs go to every
  run. --update rewrites the stored file from this build's outputs instead (a deliberate change
  of outputs). Prints one line per differing file and exits 1.

Canonical form. The last bits of full-precision numbers depend on the CPU: glibc's libm picks
FMA code at run time and FFTW picks SIMD codelets by the CPU's features, and with those bits
change the hashes and write ids computed from the bytes. So each file is compared reduced to a
form without them: every number rounded to N significant digits, every hash or write id
replaced by a placeholder. JSON: parsed, floats rounded, the strings of write_id and of any
field named *sha256* replaced, other strings treated as text. CSV, Markdown, HTML (any other
file): 16- and 64-hex-digit tokens (write ids, SHA-256) replaced, every decimal number token
rounded. HDF5: every dataset read with h5py, with its dtype, shape and attributes, its floats
rounded. -0 counts as 0.

Why N = 5. Measured on the four samples on x86-64 with AVX2, FMA and AVX-512: against the
normal run, one with GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA (libm without its FMA code)
changes 19 of the 167,916 numbers (floats of JSON and HDF5, decimal number tokens of text),
the largest by a relative 1.6e-15 (a fit residual, 8 units in its last place); hiding AVX-512
from libm changes none. Rounding to N digits splits two values a relative d apart with a
chance below d * 10^N, so one of the n numbers splits with a chance below n * d * 10^N =
1.68e5 * 1.64e-15 * 10^N = 2.8e-10 * 10^N: 2.8e-5 for N = 5, 2.8e-4 for N = 6, 2.8e-3 for
N = 7. N = 5 stays a factor of 36 below 1e-3, a margin for a CPU whose numbers differ more.
It keeps every digit of the speed tables (4) and catches what a change of behaviour does: one
option changed in its 3rd digit (--psd.confidence 0.951) moves the intervals in their 3rd.
Not absorbed: FFTW's SSE2 codelets (an x86-64 CPU without AVX; measured with FFTW's AVX check
made to fail) change 18,727 numbers, the fits' by up to 3e-6 (a likelihood's maximum is
located to about half the digits its values carry, so their last bits move it that far) and
residuals near zero by 5e-5: two residuals.csv then differ at N = 5, one at N = 4. On such a
CPU, or another architecture, the test fails although the speed tables are the same; there,
check a refactor against hashes stored (--update, not committed) from the build before it.

On a failure, a JSON file's line names the first field that differs, with its stored and its
new value, and a text or HDF5 file's the first line of its canonical form: from the canonical
forms of the last run that matched the stored hashes, which WORK_DIR/stored-forms/ keeps.
"""
import hashlib
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

DIGITS = 5
HERE = os.path.dirname(os.path.abspath(__file__))
STORED = os.path.join(HERE, "sample_outputs.sha256")
# Not the digits after a decimal point, nor a part of a longer word.
HASH_TOKEN = re.compile(r"(?<![0-9A-Za-z_.])(?:[0-9a-f]{64}|[0-9a-f]{16})(?![0-9A-Za-z_]|\.\d)")
NUMBER_TOKEN = re.compile(r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?")
PLACEHOLDER = "<hash>"


def rounded(x):
    """x to DIGITS significant digits, as text; -0 as 0."""
    return f"{x + 0.0:.{DIGITS}g}" if math.isfinite(x) else repr(x)


def canonical_text(text):
    text = HASH_TOKEN.sub(PLACEHOLDER, text)
    return NUMBER_TOKEN.sub(lambda m: rounded(float(m.group())), text)


def is_hash_field(key):
    return key == "write_id" or "sha256" in key


def canonical_json_value(value, key=""):
    if isinstance(value, dict):
        return {k: canonical_json_value(v, k) for k, v in value.items()}
    if isinstance(value, list):
        return [canonical_json_value(v, key) for v in value]  # a list of hashes keeps its key
    if isinstance(value, str):
        return PLACEHOLDER if is_hash_field(key) else canonical_text(value)
    if isinstance(value, float):
        return float(rounded(value)) if math.isfinite(value) else repr(value)
    return value  # int, bool, null: exact


def canonical_hdf5_values(name, values):
    flat = values.reshape(-1)
    if values.dtype.kind == "f":
        return [f"{name}[{i}] {rounded(float(v))}" for i, v in enumerate(flat)]
    return [f"{name}[{i}] {v!r}" for i, v in enumerate(flat.tolist())]


def canonical_attribute(value):
    value = np.asarray(value)
    if value.dtype.kind == "S":
        items = [canonical_text(v.decode("utf-8", "backslashreplace")) for v in value.reshape(-1)]
    elif value.dtype.kind == "f":
        items = [rounded(float(v)) for v in value.reshape(-1)]
    else:
        items = [repr(v) for v in value.reshape(-1).tolist()]
    return f"{value.dtype.str} {value.shape} {items}"


def canonical_hdf5(path):
    lines = []

    def attributes(name, obj):
        for a in sorted(obj.attrs):
            lines.append(f"{name} attribute {a}: {canonical_attribute(obj.attrs[a])}")

    def visit(group, prefix):
        attributes(prefix or "/", group)
        for key in sorted(group):
            obj, name = group[key], prefix + "/" + key
            if isinstance(obj, h5py.Group):
                lines.append(f"{name} group")
                visit(obj, name)
            else:
                lines.append(f"{name} dataset {obj.dtype.str} {obj.shape}")
                attributes(name, obj)
                lines.extend(canonical_hdf5_values(name, np.asarray(obj[()])))

    with h5py.File(path, "r") as f:
        visit(f, "")
    return "\n".join(lines) + "\n"


def canonical_form(path):
    """The file reduced to what does not depend on the CPU, as text."""
    if path.endswith(".h5"):
        return canonical_hdf5(path)
    with open(path, "rb") as f:
        data = f.read()
    if path.endswith(".json"):
        tree = canonical_json_value(json.loads(data))
        return json.dumps(tree, indent=1, ensure_ascii=False) + "\n"
    try:
        return canonical_text(data.decode("utf-8"))
    except UnicodeDecodeError:
        return data.hex() + "\n"  # not text: its bytes, whose hash is then the raw one's


def sha256(data):
    return hashlib.sha256(data).hexdigest()


def outputs(trackride, samples_dir, out, options):
    """{sample/path: (canonical form, raw SHA-256)} of every file the runs write."""
    found = {}
    for sample in sorted(os.listdir(samples_dir)):
        if not os.path.isfile(os.path.join(samples_dir, sample, "survey.toml")):
            continue
        folder = os.path.join(out, sample)
        command = [trackride, "process", os.path.join(samples_dir, sample), "--out", folder, "--quiet"]
        run = subprocess.run(command + options, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if run.returncode != 0:
            sys.exit(f"trackride process {sample} exited with {run.returncode}:\n{run.stdout}")
        for top, _, files in os.walk(folder):
            for name in files:
                path = os.path.join(top, name)
                with open(path, "rb") as f:
                    raw = sha256(f.read())
                relative = os.path.relpath(path, folder).replace(os.sep, "/")
                found[f"{sample}/{relative}"] = (canonical_form(path), raw)
    if not found:
        sys.exit(f"no sample (a folder with a survey.toml) in {samples_dir}")
    return found


def read_stored():
    stored = {}
    with open(STORED) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                canonical, raw, path = line.split(maxsplit=2)
                stored[path.rstrip("\n")] = (canonical, raw)
    return stored


def write_stored(found):
    flags = set()
    if os.path.exists("/proc/cpuinfo"):
        with open("/proc/cpuinfo") as f:
            flags = set(next((ln.split(":", 1)[1].split() for ln in f if ln.startswith("flags")), []))
    features = ", ".join(x for x in ("avx", "avx2", "fma", "avx512f") if x in flags) or "no avx, avx2, fma"
    header = f"""\
# The files `trackride process samples/<sample> --out DIR` writes for each sample: canonical
# SHA-256 (numbers to {DIGITS} significant digits, hashes and write ids replaced, as
# tests/process/sample_outputs_test.py reduces each file), raw SHA-256, path (the sample, then the
# path in its output folder). The raw hashes come from {platform.machine()} with {features}
# (TRACKRIDE_EXACT_SAMPLE_OUTPUTS=1 compares them too).
# Regenerate only for a deliberate change of outputs, and say so in the commit message:
#   /usr/bin/python3 tests/process/sample_outputs_test.py --update build/app/trackride samples build/tests/sample-outputs
"""
    with open(STORED + ".tmp", "w") as f:
        f.write(header)
        for path, (form, raw) in sorted(found.items()):
            f.write(f"{sha256(form.encode())}  {raw}  {path}\n")
    os.replace(STORED + ".tmp", STORED)


def first_json_difference(old, new, where=""):
    """The first field path where two canonical JSON values differ, with both values."""
    field = where.lstrip(".") or "(the whole file)"
    if type(old) is not type(new) or not isinstance(old, (dict, list)):
        return None if old == new else f"{field}: {json.dumps(old)[:60]} -> {json.dumps(new)[:60]}"
    if isinstance(old, dict):
        for k in old:
            if k not in new:
                return f"{where}.{k}".lstrip(".") + ": no longer written"
            d = first_json_difference(old[k], new[k], f"{where}.{k}")
            if d:
                return d
        added = [k for k in new if k not in old]
        if added:
            return f"{where}.{added[0]}".lstrip(".") + ": new"
        return None if list(old) == list(new) else f"{field}: the same fields in another order"
    for i, (a, b) in enumerate(zip(old, new)):
        d = first_json_difference(a, b, f"{where}[{i}]")
        if d:
            return d
    return None if len(old) == len(new) else f"{field}: {len(old)} items -> {len(new)}"


def first_text_difference(old, new):
    a, b = old.splitlines(), new.splitlines()
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            at = next((j for j, (p, q) in enumerate(zip(x, y)) if p != q), min(len(x), len(y)))
            start = max(0, at - 20)
            return f"line {i + 1}: {x[start:at + 30]!r} -> {y[start:at + 30]!r}"
    return f"{len(a)} lines -> {len(b)}"


def what_differs(path, form, canonical, forms_dir):
    stored_form = None
    kept = os.path.join(forms_dir, canonical)
    if os.path.exists(kept):
        with open(kept, encoding="utf-8") as f:
            stored_form = f.read()
    if stored_form is None or sha256(stored_form.encode()) != canonical:
        return (f"canonical SHA-256 {sha256(form.encode())[:16]}..., stored {canonical[:16]}... "
                f"({forms_dir} holds no form of it to compare with: run this on a build that passes first)")
    if path.endswith(".json"):
        old, new = json.loads(stored_form), json.loads(form)
        return first_json_difference(old, new) or "the same fields, other text"
    return first_text_difference(stored_form, form)


def keep_form(form, canonical, forms_dir):
    """Keeps the form behind a stored hash, for the line of a later run that differs."""
    kept = os.path.join(forms_dir, canonical)
    if not os.path.exists(kept):
        os.makedirs(forms_dir, exist_ok=True)
        with open(kept + ".tmp", "w", encoding="utf-8") as f:
            f.write(form)
        os.replace(kept + ".tmp", kept)


def main():
    args = sys.argv[1:]
    options = args[args.index("--") + 1:] if "--" in args else []
    args = args[:args.index("--")] if "--" in args else args
    update = "--update" in args
    args = [a for a in args if a != "--update"]
    if len(args) != 3 or (update and options):
        sys.exit(__doc__.split("\n\n")[1])
    trackride, samples_dir, work = args
    exact = os.environ.get("TRACKRIDE_EXACT_SAMPLE_OUTPUTS") == "1"
    forms_dir = os.path.join(work, "stored-forms")
    out = os.path.join(work, "outputs")  # a failed run's outputs stay there until the next run
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    found = outputs(trackride, samples_dir, out, options)

    if update:
        write_stored(found)
        shutil.rmtree(forms_dir, ignore_errors=True)
    stored = read_stored()
    failures = []
    for path in sorted(set(stored) | set(found)):
        if path not in found:
            failures.append(f"{path}: stored, not written")
            continue
        if path not in stored:
            failures.append(f"{path}: written, not stored")
            continue
        (form, raw), (canonical, stored_raw) = found[path], stored[path]
        if sha256(form.encode()) != canonical:
            failures.append(f"{path}: {what_differs(path, form, canonical, forms_dir)}")
            continue
        keep_form(form, canonical, forms_dir)
        if exact and raw != stored_raw:
            failures.append(f"{path}: other bytes than the stored raw SHA-256 (the same canonical form)")

    if failures:
        for line in failures:
            print(line)
        print(f"files that differ: {len(failures)} ({len(stored)} stored in {STORED}); the outputs are in "
              f"{out}.\nAfter a deliberate change of outputs: {sys.argv[0]} --update TRACKRIDE SAMPLES_DIR WORK_DIR")
        sys.exit(1)
    shutil.rmtree(out)
    what = "raw bytes and canonical forms" if exact else "canonical forms"
    print(f"{'stored' if update else 'checked'}: {len(found)} output files of "
          f"{len({p.split('/')[0] for p in found})} samples, {what}")


if __name__ == "__main__":
    main()
