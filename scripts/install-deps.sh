#!/usr/bin/env bash
# Installs what trackride needs to build, test and benchmark on Debian 12, with apt-get.
# Idempotent: packages already present are left alone. Run as root (or with sudo).
#   scripts/install-deps.sh           what building and testing need
#   scripts/install-deps.sh --bench   also the references the benchmarks compare against
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libfftw3-dev libeigen3-dev libboost-program-options-dev libboost-dev
  libtomlplusplus-dev nlohmann-json3-dev libssl-dev libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev
)
# The report: Chart.js, inlined into report.html by the build; headless Chromium and poppler's
# PDF tools, with which its tests load, screenshot and print the page.
packages+=(libjs-chart.js chromium poppler-utils)
# The sanitizer build and the fuzzers (scripts/test.sh, scripts/fuzz.sh): clang with its
# ASan/UBSan/libFuzzer runtimes, and llvm-symbolizer for readable reports.
packages+=(clang libclang-rt-14-dev llvm)
# The test that another tool reads the HDF5 data files (h5py), and HDF5's own tools (h5dump, h5ls).
packages+=(hdf5-tools python3 python3-h5py)
if [ "${1:-}" = "--bench" ]; then
  packages+=(python3 python3-numpy python3-scipy python3-pandas)
  # The whole-process timers of bench/nightly (hyperfine) and bench/build_time (GNU time, bc).
  packages+=(hyperfine time bc)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
