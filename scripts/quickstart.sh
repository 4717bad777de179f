#!/usr/bin/env bash
# The main job on the bundled samples: installs what is missing, builds, and runs trackride
# on every sample survey run in samples/, printing where the outputs are.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
"$top/scripts/install-deps.sh"
BUILD_DIR=${BUILD_DIR:-$top/build} "$top/scripts/build.sh" -DTRACKRIDE_BUILD_TESTS=OFF > /dev/null
trackride=${BUILD_DIR:-$top/build}/app/trackride
out=${OUT_DIR:-$top/out}
for survey in "$top"/samples/*/survey.toml; do
  dir=$(dirname "$survey")
  name=$(basename "$dir")
  "$trackride" ingest "$dir" --out "$out/$name/ingest"
done
echo
echo "outputs: $out/<sample>/ingest/ (one CSV + JSON per channel, index.json); formats in docs/formats.md"
