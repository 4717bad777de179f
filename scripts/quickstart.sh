#!/usr/bin/env bash
# The main job on the bundled samples: installs what is missing, builds, and runs the
# pipeline (trackride process: ingest -> psd -> invert -> fit -> speeds) on every sample survey
# run in samples/, printing each road's fitted roughness, its permissible speeds and where the
# outputs are.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
"$top/scripts/install-deps.sh"
build=${BUILD_DIR:-$top/build}
echo "building trackride in $build ..."
mkdir -p "$build"
BUILD_DIR=$build "$top/scripts/build.sh" -DTRACKRIDE_BUILD_TESTS=OFF > "$build/quickstart-build.log" 2>&1 ||
  { tail -30 "$build/quickstart-build.log"; exit 1; }
trackride=$build/app/trackride
out=${OUT_DIR:-$top/out}
for survey in "$top"/samples/*/survey.toml; do
  dir=$(dirname "$survey")
  name=$(basename "$dir")
  o=$out/$name
  echo
  echo "== $name"
  "$trackride" process "$dir" --out "$o" 2> "$o.log" || { cat "$o.log"; exit 2; }
done
echo
echo "outputs: $out/<sample>/ (trackride process: 1-ingest ... 5-speeds/, formats: docs/formats.md);"
echo "each road's speed table: $out/<sample>/speeds.md (method: docs/speeds.md), its report:"
echo "$out/<sample>/report.html (open it in a browser; it prints on A4 with a sign-off block);"
echo "each sample's true A and n are in samples/<sample>/truth.json"
