#!/usr/bin/env bash
# Installs what is missing, builds trackride with its tests and runs the whole suite twice:
# the ordinary build, then a clang build under AddressSanitizer + UndefinedBehaviorSanitizer
# (any report is fatal) with every libFuzzer harness on its corpus and for a few seconds more
# (docs/development.md, "Sanitizers and fuzzing"). This is what CI runs.
#   scripts/test.sh              both halves
#   scripts/test.sh --quick      the ordinary build and its suite only
#   BUILD_DIR            the ordinary build (default build)
#   SANITIZE_BUILD_DIR   the sanitizer build (default build-sanitize)
#   TRACKRIDE_FUZZ_SECONDS     how long each fuzzer runs after its corpus (default 5)
# Neither build carries full debug information: the suite needs none (a sanitizer's report
# names file and line from line tables alone), -g does not change the code generated, and
# without it the ordinary build's compilers take a fifth less time.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
"$top/scripts/install-deps.sh"
start=$(date +%s)
build=${BUILD_DIR:-$top/build}
BUILD_DIR=$build "$top/scripts/build.sh" -DTRACKRIDE_BUILD_TESTS=ON \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 300
echo "test: the ordinary build and its suite took $(( $(date +%s) - start )) s"
[ "${1:-}" != --quick ] || exit 0

start=$(date +%s)
san=${SANITIZE_BUILD_DIR:-$top/build-sanitize}
# -O1: the sanitizers' usual level, quicker to build than -O2 and with asserts kept; line
# tables are all a sanitizer's report needs to name file and line.
CC=clang CXX=clang++ BUILD_DIR=$san "$top/scripts/build.sh" -DTRACKRIDE_BUILD_TESTS=ON -DTRACKRIDE_BUILD_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Not run again under the sanitizers (the ordinary half runs them): tests whose time goes to
# repeating code paths that other tests already take under the sanitizers, or to programs that
# are not ours.
#   ChartNoise, ChartResampling   30 seeded survey runs each, through the same commands
#   RunArchive.Killed, KilledWrite   kill -9 at 20 or more moments of runs whose paths the
#                                 run, process and folder tests take whole
#   Install                       cmake --install and a .deb, then the same commands again
#   ReportInBrowser               Chromium, on a report the report tests write and check
#   Samples.ProcessOutputs        every sample through process, as Process.EverySampleEndToEnd
#                                 does, to compare the files with their stored hashes
not_again='^(ChartNoise|ChartResampling|KilledWrite|Install|ReportInBrowser)\.|^RunArchive\.Killed|^Samples\.ProcessOutputs'
ctest --test-dir "$san" --output-on-failure -j"$(nproc)" --timeout 900 -E "$not_again"
FUZZ_BUILD_DIR=$san "$top/scripts/fuzz.sh" "${TRACKRIDE_FUZZ_SECONDS:-5}"
echo "test: the sanitizer build, its suite and the fuzzers took $(( $(date +%s) - start )) s"
