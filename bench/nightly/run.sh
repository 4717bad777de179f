#!/usr/bin/env bash
# trackride run over a synthetic archive: a cold run (every survey run processed) and a warm
# rerun (nothing changed: hashing only), at --jobs 1 and --jobs 2, timed as whole processes by hyperfine
# (Debian package hyperfine); runs per second from the medians.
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
  # Cold: DIR emptied before every timed run (outside the timing).
  echo "== cold, --jobs $jobs"
  hyperfine -N -r "$repeats" -w 0 --prepare "rm -rf '$out'" \
    "'$trackride' run '$archive' --out '$out' --jobs $jobs --quiet"
  echo "== warm rerun (nothing changed), --jobs $jobs"
  hyperfine -N -r "$repeats" -w 1 "'$trackride' run '$archive' --out '$out' --jobs $jobs --quiet"
done
# Where a cold run's time goes: one survey run's stages (trackride process prints each).
first=$(find "$archive" -name survey.toml | sort | head -1 | xargs dirname)
echo "== one survey run's stages (trackride process)"
"$trackride" process "$first" --out "$work/one" 2>&1 >/dev/null | sed 's/^/  /'
