#!/usr/bin/env bash
# Whole commands on a large logged record against the same work in pandas and scipy, in the
# same run: `trackride ingest` of an axle-accelerometer record against ingest_reference.py,
# and `trackride psd` of that ingest output against psd_reference.py; each as trackride hands
# its data on (HDF5) and with --csv (text, as the references do). Prints the medians of wall
# time, CPU time and peak memory of each whole process, and the ratios.
#   bench/pipeline/run.sh [BUILD_DIR] [ROWS] [REPEATS]     default: build-bench 10000000 3
#   bench/pipeline/run.sh --scaling [BUILD_DIR] [REPEATS]  trackride alone, 1e5 to 3e7 rows
set -euo pipefail
scaling=0
if [ "${1:-}" = --scaling ]; then scaling=1; shift; fi
build=${1:-build-bench}
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
"$top/scripts/install-deps.sh" --bench > /dev/null
if [ ! -x "$build/app/trackride" ] || [ ! -x "$build/bench/csv_read/csv_read_bench" ]; then
  cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTRACKRIDE_BUILD_BENCH=ON \
        -DTRACKRIDE_BUILD_TESTS=OFF > /dev/null
  cmake --build "$build" --target trackride csv_read_bench > /dev/null
fi
trackride=$(cd "$build/app" && pwd)/trackride
generate=$(cd "$build/bench/csv_read" && pwd)/csv_read_bench
python=/usr/bin/python3  # Debian's, with numpy, scipy and pandas (install-deps.sh --bench)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
speed_mph=21
speed_mps=9.38784  # 21 mph: 21 x 0.44704 m/s
# The scaling table's largest record at 21 mph would be longer than any survey (1000 km):
# it runs at 5 mph, 335 km for 3e7 rows.
[ "$scaling" = 0 ] || speed_mph=5

# A survey folder of one logged axle-accelerometer channel of $1 rows (200 Hz, m/s2).
make_survey() {
  rm -rf "$work/survey" && mkdir -p "$work/survey"
  "$generate" generate "$work/survey/axle.csv" "$1"
  cat > "$work/survey/survey.toml" <<TOML
[survey]
colliery = "Bench"
road = "Logged road"
date = 2026-12-20
gauge_m = 0.762

[[channel]]
name = "axle-accel"
file = "axle.csv"
quantity = "vertical_profile"
instrument = "axle_accelerometer"
format = "logged"
x = { column = "time_s", units = "s" }
y = { column = "accel", units = "m/s2" }
speed_mph = $speed_mph
TOML
  cat "$work/survey/axle.csv" > /dev/null  # every reader starts from a warm page cache
}
measure() { "$python" "$here/measure.py" "$repeats" "$@"; }
field() { sed -n "s/.*$2=\([^ ]*\).*/\1/p" <<< "$1"; }
# Each command writes a fresh folder: the previous one is removed before each run, outside the timing.
# ingest [--csv] into $work/ingest (or ingest-csv); psd [--csv] of it into $work/psd (psd-csv).
ingest() { measure --fresh "$work/ingest$2" "$trackride" ingest "$work/survey" --out "$work/ingest$2" $1; }
psd() { measure --fresh "$work/psd$2" "$trackride" psd "$work/ingest$2" --out "$work/psd$2" $1; }

if [ "$scaling" = 1 ]; then
  repeats=${2:-3}
  echo "| rows | ingest wall s | ingest s per 10^6 rows | ingest peak MiB | psd wall s | psd s per 10^6 rows | psd peak MiB | peak / parsed samples (ingest, psd) |"
  echo "|---|---|---|---|---|---|---|---|"
  for rows in 100000 300000 1000000 3000000 10000000 30000000; do
    make_survey "$rows"
    i=$(ingest "" "")
    p=$(psd "" "")
    # The parsed samples: distance and value, 8 bytes each, per row.
    awk -v r="$rows" -v iw="$(field "$i" wall_s)" -v ip="$(field "$i" peak_mib)" \
        -v pw="$(field "$p" wall_s)" -v pp="$(field "$p" peak_mib)" 'BEGIN {
      parsed = r * 16 / 1048576
      printf "| %d | %.3f | %.3f | %.0f | %.3f | %.3f | %.0f | %.2f, %.2f |\n",
             r, iw, iw / r * 1e6, ip, pw, pw / r * 1e6, pp, ip / parsed, pp / parsed
    }'
  done
  exit 0
fi

rows=${2:-10000000}
repeats=${3:-3}
make_survey "$rows"
echo "record: $rows rows, $(du -m "$work/survey/axle.csv" | cut -f1) MB; medians of $repeats runs"
ours_ingest=$(ingest "" "")
ours_ingest_csv=$(ingest --csv -csv)
ref_ingest=$(measure "$python" "$here/ingest_reference.py" "$work/survey/axle.csv" "$speed_mps" "$work/reference-ingest.csv")
ours_psd=$(psd "" "")
ours_psd_csv=$(psd --csv -csv)
# The reference reads the channel as text: trackride's own CSV form of it.
ref_psd=$(measure "$python" "$here/psd_reference.py" "$work/ingest-csv/axle-accel.csv" "$work/psd/axle-accel.psd.json" \
                  "$work/reference-psd.csv")
row() {  # name, trackride's line, the reference's line
  awk -v name="$1" -v tw="$(field "$2" wall_s)" -v tc="$(field "$2" cpu_s)" -v tp="$(field "$2" peak_mib)" \
      -v rw="$(field "$3" wall_s)" -v rc="$(field "$3" cpu_s)" -v rp="$(field "$3" peak_mib)" 'BEGIN {
    printf "| %s | %.2f s wall, %.2f s CPU, %.0f MiB | %.2f s wall, %.2f s CPU, %.0f MiB | %.1fx | %.1fx |\n",
           name, tw, tc, tp, rw, rc, rp, rw / tw, rc / tc
  }'
}
echo "| work | trackride | reference | ratio (wall) | ratio (CPU) |"
echo "|---|---|---|---|---|"
row "ingest, HDF5 out (reference: pandas read_csv, time to distance, to_csv)" "$ours_ingest" "$ref_ingest"
row "ingest --csv" "$ours_ingest_csv" "$ref_ingest"
row "psd of that output, HDF5 in and out (reference: read_csv, scipy.signal.welch)" "$ours_psd" "$ref_psd"
row "psd --csv of the --csv output" "$ours_psd_csv" "$ref_psd"
"$python" "$here/compare_psd.py" "$work/psd/axle-accel.psd.h5" "$work/reference-psd.csv"
"$python" "$here/compare_psd.py" "$work/psd-csv/axle-accel.psd.csv" "$work/reference-psd.csv"
