#!/usr/bin/env bash
# Installs what is missing, builds trackride with its tests, and runs the whole suite.
#   scripts/test.sh              the ordinary build and its suite (what CI runs)
#   scripts/test.sh --sanitize   then the same suite built by clang under AddressSanitizer +
#                                UndefinedBehaviorSanitizer (any report is fatal), and every
#                                libFuzzer harness on its corpus and for a few seconds more
#                                (docs/development.md, "Sanitizers and fuzzing")
#   BUILD_DIR            the ordinary build (default build)
#   SANITIZE_BUILD_DIR   the sanitizer build (default build-sanitize)
#   TRACKRIDE_FUZZ_SECONDS     how long each fuzzer runs after its corpus (default 5)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
"$top/scripts/install-deps.sh"
build=${BUILD_DIR:-$top/build}
BUILD_DIR=$build "$top/scripts/build.sh" -DTRACKRIDE_BUILD_TESTS=ON
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 300
[ "${1:-}" = --sanitize ] || exit 0

start=$(date +%s)
san=${SANITIZE_BUILD_DIR:-$top/build-sanitize}
# -O1: the sanitizers' usual level, quicker to build than -O2 and with asserts kept.
CC=clang CXX=clang++ BUILD_DIR=$san "$top/scripts/build.sh" -DTRACKRIDE_BUILD_TESTS=ON -DTRACKRIDE_BUILD_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Excluded under the sanitizers, by label:
#   none at present.
ctest --test-dir "$san" --output-on-failure -j"$(nproc)" --timeout 900
FUZZ_BUILD_DIR=$san "$top/scripts/fuzz.sh" "${TRACKRIDE_FUZZ_SECONDS:-5}"
echo "test: the sanitizer build, its suite and the fuzzers took $(( $(date +%s) - start )) s"
