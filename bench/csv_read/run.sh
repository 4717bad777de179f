#!/usr/bin/env bash
# Reading a 10-million-row logged CSV: trackride's reader against pandas.read_csv on the same
# file, in the same run: REPEATS interleaved rounds (the order of the readers turned each round,
# so that none always meets fresh memory first), medians of each figure.
# Usage: bench/csv_read/run.sh [BUILD_DIR] [ROWS] [REPEATS]   default: build-bench 10000000 3
set -euo pipefail
build=${1:-build-bench}
rows=${2:-10000000}
repeats=${3:-3}
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
"$top/scripts/install-deps.sh" --bench > /dev/null
if [ ! -x "$build/bench/csv_read/csv_read_bench" ]; then
  cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTRACKRIDE_BUILD_BENCH=ON \
        -DTRACKRIDE_BUILD_TESTS=OFF > /dev/null
  cmake --build "$build" --target csv_read_bench > /dev/null
fi
bench="$build/bench/csv_read/csv_read_bench"
file=$(mktemp --suffix=.csv)
trap 'rm -f "$file"' EXIT
"$bench" generate "$file" "$rows"
cat "$file" > /dev/null  # both readers start from a warm page cache
field() { sed -n "s/.*$2=\([^ ]*\).*/\1/p" <<< "$1"; }
readers=(hash nohash pandas)
run_reader() {
  case $1 in
    hash) "$bench" read "$file" ;;
    nohash) "$bench" read "$file" --no-hash ;;
    pandas) /usr/bin/python3 "$here/pandas_read.py" "$file" ;;
  esac
}
declare -A lines
for ((round = 0; round < repeats; ++round)); do
  for ((k = 0; k < 3; ++k)); do
    r=${readers[$(((k + round) % 3))]}
    lines[$r]+="$(run_reader "$r")"$'\n'
  done
done
# The run whose wall time is the median of a reader's runs.
median_run() {
  local all=${lines[$1]}
  local sorted
  sorted=$(while IFS= read -r l; do [ -n "$l" ] && echo "$(field "$l" " seconds") $l"; done <<< "$all" | sort -g | cut -d' ' -f2-)
  sed -n "$(( (repeats + 1) / 2 ))p" <<< "$sorted"
}
ours=$(median_run hash)
ours_nohash=$(median_run nohash)
theirs=$(median_run pandas)
echo "medians of $repeats interleaved rounds (by wall time):"
echo "trackride (with SHA-256): $ours"
echo "trackride (no hash):      $ours_nohash"
echo "pandas.read_csv:          $theirs"
# CPU seconds (user + system) of each reader, so that other load on the machine cancels out;
# and wall seconds, what a user waits for, where the hash runs on a second core beside the
# parsing (only meaningful on an otherwise idle machine).
awk -v a="$(field "$ours" cpu_seconds)" -v b="$(field "$ours_nohash" cpu_seconds)" -v p="$(field "$theirs" cpu_seconds)" \
    -v wa="$(field "$ours" " seconds")" -v wb="$(field "$ours_nohash" " seconds")" -v wp="$(field "$theirs" " seconds")" \
    -v peak="$(field "$ours" peak_rss_mb)" -v base="$(field "$ours" baseline_rss_mb)" \
    -v parsed="$(field "$ours" parsed_doubles_mb)" 'BEGIN {
  printf "speed vs pandas (CPU time):  %.1fx with hashing, %.1fx without (aim: >= 5x)\n", p / a, p / b
  printf "speed vs pandas (wall time): %.1fx with hashing, %.1fx without (hash on a second thread)\n", wp / wa, wp / wb
  printf "peak memory: %.0f MB above a %.0f MB baseline for %.0f MB of parsed doubles: %.2fx (aim: < 2x)\n",
         peak - base, base, parsed, (peak - base) / parsed
}'
