#!/usr/bin/env bash
# Installs what is missing, builds trackride with its tests, and runs the whole suite.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
"$top/scripts/install-deps.sh"
build=${BUILD_DIR:-$top/build}
BUILD_DIR=$build "$top/scripts/build.sh" -DTRACKRIDE_BUILD_TESTS=ON
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 300
