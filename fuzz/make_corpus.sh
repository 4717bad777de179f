#!/usr/bin/env bash
# Writes the artefact seeds of fuzz/corpus/ from a short survey run through the built trackride
# (BUILD_DIR, default build): a channel, a spectrum (measured and track), a fit and the stage
# indexes, each JSON joined to its CSV by a line "--8<--" as the harnesses read them. Run it
# again when an artefact's format changes. The TOML seeds are copies of the samples, the
# catalogue and the shipped data files.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$top/build}
trackride=$build/app/trackride
corpus=$top/fuzz/corpus
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/spec.toml" <<'TOML'
seed = 7
[survey]
colliery = "Test"
road = "Test road"
date = 1983-10-04
gauge_m = 0.762
[[channel]]
name = "ch"
quantity = "vertical_profile"
instrument = "direct"
a = 1e-7
n = 3
omega_min_cpm = 0.01
format = "logged"
sample_step = 0.1
length_m = 80
[[channel]]
name = "cl"
quantity = "cross_level"
instrument = "tilt"
a = 1e-7
n = 3
half_base_m = 1.25
format = "chart"
point_spacing_m = 0.3
length_m = 80
TOML
"$trackride" synth "$work/spec.toml" --out "$work/survey" > /dev/null
"$trackride" ingest "$work/survey" --out "$work/ingest" > /dev/null
"$trackride" psd "$work/ingest" --out "$work/psd" --segment-m 40 > /dev/null
"$trackride" invert "$work/psd" --out "$work/invert" > /dev/null
"$trackride" fit "$work/invert" --out "$work/fit" > /dev/null || true  # a doubtful fit still writes
join() {  # join JSON CSV OUT NEWNAME: the JSON with its "csv" renamed to NEWNAME, then the CSV
  python3 - "$1" "$2" "$3" "$4" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]), object_pairs_hook=lambda p: dict(p))
if "csv" in j: j["csv"] = sys.argv[4]
if "residuals_csv" in j: j["residuals_csv"] = sys.argv[4]
open(sys.argv[3], "wb").write(json.dumps(j, indent=2).encode() + b"\n--8<--\n" + open(sys.argv[2], "rb").read())
PY
}
for c in ch cl; do
  join "$work/ingest/$c.json" "$work/ingest/$c.csv" "$corpus/fuzz_channel/$c.seed" ch.csv
  join "$work/psd/$c.psd.json" "$work/psd/$c.psd.csv" "$corpus/fuzz_spectrum/measured-$c.seed" ch.psd.csv
  join "$work/invert/$c.psd.json" "$work/invert/$c.psd.csv" "$corpus/fuzz_spectrum/track-$c.seed" ch.psd.csv
done
[ -f "$work/fit/fits.json" ] && join "$work/fit/fits.json" "$work/fit/residuals.csv" "$corpus/fuzz_fits/fits.seed" residuals.csv
for stage in ingest psd invert fit; do
  [ -f "$work/$stage/index.json" ] && cp "$work/$stage/index.json" "$corpus/fuzz_stage_index/$stage.json"
done
echo "make_corpus: $(ls "$corpus"/*/ | wc -l) seeds"
