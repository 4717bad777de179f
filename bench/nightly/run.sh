#!/usr/bin/env bash
# trackride run over a synthetic archive: a cold run (every survey run processed) and a warm
# rerun (nothing changed: hashing only), at --jobs 1 and --jobs 2, timed by farm-bench (wall,
# CPU and peak memory of the whole process); runs per second from the medians.
# Usage: bench/nightly/run.sh [BUILD_DIR] [N_RUNS] [REPEATS]
set -euo pipefail
build=${1:-build-bench}
n=${2:-1000}
repeats=${3:-3}
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
if [ ! -x "$build/app/trackride" ]; then
  cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTRACKRIDE_BUILD_TESTS=OFF > /dev/null
  cmake --build "$build" --target trackride > /dev/null
fi
trackride=$(cd "$build/app" && pwd)/trackride
work=${NIGHTLY_BENCH_DIR:-$(mktemp -d)}
archive="$work/archive-$n"
"$here/make_archive.sh" "$trackride" "$archive" "$n"
echo "archive: $n survey runs in $archive"
for jobs in 1 2; do
  out="$work/out-j$jobs"
  # Cold: DIR emptied before every timed run (rm inside the command, a small part of its time).
  echo "== cold, --jobs $jobs"
  farm-bench -n "$repeats" --warmup 0 --timeout 3600 -- \
    sh -c "rm -rf '$out' && exec '$trackride' run '$archive' --out '$out' --jobs $jobs --quiet > /dev/null"
  echo "== warm rerun (nothing changed), --jobs $jobs"
  farm-bench -n "$repeats" --warmup 1 --timeout 3600 -- "$trackride" run "$archive" --out "$out" --jobs "$jobs" --quiet
done
# Where a cold run's time goes: one survey run's stages (trackride process prints each).
first=$(find "$archive" -name survey.toml | sort | head -1 | xargs dirname)
echo "== one survey run's stages (trackride process)"
"$trackride" process "$first" --out "$work/one" 2>&1 >/dev/null | sed 's/^/  /'
