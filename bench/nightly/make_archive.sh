#!/usr/bin/env bash
# An archive of N survey runs made by trackride synth: 10 collieries, 5 roads each, surveyed
# in turn over the years (so roads have several surveys), each run with its own seed and a
# cross-level and a gradient chart of 92 m (the samples' size).
# Usage: bench/nightly/make_archive.sh TRACKRIDE ARCHIVE_DIR [N]
set -euo pipefail
trackride=$1
archive=$2
n=${3:-1000}
spec=$(mktemp --suffix=.toml)
trap 'rm -f "$spec"' EXIT
mkdir -p "$archive"
for ((i = 0; i < n; i++)); do
  colliery=$((i % 10)); road=$(((i / 10) % 5)); year=$((1980 + i / 50))
  out="$archive/colliery-$colliery/road-$road/$year-$i"
  [ -f "$out/survey.toml" ] && continue
  a=$(awk -v i="$i" 'BEGIN { printf "%.4g", 3e-8 * exp(0.02 * (i % 7)) }')
  cat > "$spec" <<TOML
seed = $((1000 + i))
[survey]
colliery = "Colliery $colliery"
road = "Road $road"
date = $year-06-01
gauge_m = 0.762

[[channel]]
name = "cross-level"
quantity = "cross_level"
instrument = "tilt"
a = $a
n = 2
format = "chart"
length_m = 92.16
half_base_m = 1.25
point_spacing_m = 0.18
jitter = 0.5
grid_spacing_m = 0.36
x_units = "m"
x_resolution = 0.001
y_units = "deg"
y_resolution = 0.0001
reading_noise = 0.002

[[channel]]
name = "gradient"
quantity = "vertical_profile"
instrument = "gradient"
a = 5e-8
n = 4
format = "chart"
length_m = 92.16
half_base_m = 1.25
point_spacing_m = 0.18
jitter = 0.5
grid_spacing_m = 0.36
x_units = "m"
x_resolution = 0.001
y_units = "deg"
y_resolution = 0.0001
reading_noise = 0.005
TOML
  "$trackride" synth "$spec" --out "$out" > /dev/null
done
