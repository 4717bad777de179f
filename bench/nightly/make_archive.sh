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
# A [[channel]] table: name, quantity, instrument, A, n, reading noise [deg].
chart() {
  printf '[[channel]]\nname = "%s"\nquantity = "%s"\ninstrument = "%s"\na = %s\nn = %s\nformat = "chart"\n' "$1" "$2" "$3" "$4" "$5"
  printf 'length_m = 92.16\nhalf_base_m = 1.25\npoint_spacing_m = 0.18\njitter = 0.5\ngrid_spacing_m = 0.36\n'
  printf 'x_units = "m"\nx_resolution = 0.001\ny_units = "deg"\ny_resolution = 0.0001\nreading_noise = %s\n' "$6"
}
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

$(chart cross-level cross_level tilt "$a" 2 0.002)

$(chart gradient vertical_profile gradient 5e-8 4 0.005)
TOML
  "$trackride" synth "$spec" --out "$out" > /dev/null
done
