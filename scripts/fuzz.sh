#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, ASan + UBSan) and runs each on its corpus.
#   scripts/fuzz.sh [SECONDS]   each harness first replays every input of fuzz/corpus/<harness>/,
#                               then fuzzes for SECONDS (default 60; 0: replay only)
# New inputs that only add coverage stay in a scratch folder; an input that crashes, leaks,
# hangs or runs out of memory is copied into fuzz/corpus/<harness>/ (commit it: it stays a
# regression test) and the script exits 1. FUZZ_BUILD_DIR (default build-sanitize) is the build;
# FUZZ_ONLY=name runs one harness.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
build=${FUZZ_BUILD_DIR:-$top/build-sanitize}
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ BUILD_DIR=$build "$top/scripts/build.sh" -DTRACKRIDE_BUILD_TESTS=ON -DTRACKRIDE_BUILD_FUZZ=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only"
fi
cmake --build "$build" --target fuzzers -j"$(nproc)"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
work=$(mktemp -d "${TMPDIR:-/tmp}/trackride-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
# One harness: replay its corpus, fuzz, keep what it found; its status in $work/NAME/status.
run_harness() {
  local harness=$1 name corpus status=0
  name=$(basename "$harness")
  corpus=$top/fuzz/corpus/$name
  mkdir -p "$corpus" "$work/$name/new" "$work/$name/found"
  local flags=(-timeout=10 -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$work/$name/found/" -print_final_stats=0)
  if [ -n "$(ls -A "$corpus")" ]; then
    "$harness" "${flags[@]}" -runs=0 "$work/$name/new" "$corpus" > "$work/$name/replay.log" 2>&1 || status=$?
  fi
  if [ "$status" -eq 0 ] && [ "$seconds" -gt 0 ]; then
    "$harness" "${flags[@]}" -max_total_time="$seconds" "$work/$name/new" "$corpus" > "$work/$name/fuzz.log" 2>&1 || status=$?
  fi
  for f in "$work/$name/found"/*; do
    [ -e "$f" ] || continue
    cp "$f" "$corpus/$(basename "$f")"
  done
  echo "$status" > "$work/$name/status"
}

# The harnesses, one per core at a time (each fuzzes on one thread).
names=()
for harness in "$build"/fuzz/fuzz_*; do
  name=$(basename "$harness")
  [ -x "$harness" ] && [ -f "$harness" ] || continue
  [ -z "${FUZZ_ONLY:-}" ] || [ "$FUZZ_ONLY" = "$name" ] || continue
  while [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; do wait -n || true; done
  run_harness "$harness" &
  names+=("$name")
done
wait

failed=()
for name in "${names[@]}"; do
  if [ "$(cat "$work/$name/status" 2>/dev/null || echo 1)" -ne 0 ]; then
    failed+=("$name")
    echo "fuzz: $name FAILED; its log:" >&2
    tail -n 60 "$work/$name"/*.log >&2
    echo "fuzz: the input is kept in fuzz/corpus/$name/" >&2
  else
    echo "fuzz: $name: $(ls "$top/fuzz/corpus/$name" | wc -l) corpus inputs replayed, ${seconds} s fuzzed, nothing found"
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: findings in ${failed[*]}" >&2
  exit 1
fi
