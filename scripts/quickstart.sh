#!/usr/bin/env bash
# The main job on the bundled samples: installs what is missing, builds, and runs the
# pipeline (trackride process: ingest -> psd -> invert -> fit -> speeds) on every sample survey
# run in samples/, printing each road's fitted roughness, its permissible speeds and where the
# outputs are.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
"$top/scripts/install-deps.sh"
build=${BUILD_DIR:-$top/build}
mkdir -p "$build"
log=$build/quickstart-build.log
echo "building trackride in $build (a few minutes on a fresh machine; full log: $log)"
# The build's progress as it goes: ninja's "[done/total]" counter, on one line on a terminal,
# else a line at every tenth of the way; the whole output goes to the log.
progress() {
  local line shown=-1 done total step
  while IFS= read -r line; do
    printf '%s\n' "$line" >> "$log"
    [[ $line =~ ^\[([0-9]+)/([0-9]+)\]\ (.*)$ ]] || continue
    done=${BASH_REMATCH[1]} total=${BASH_REMATCH[2]}
    if [[ -t 1 ]]; then
      step="${BASH_REMATCH[3]}"
      printf '\r\033[K  [%s/%s] %.60s' "$done" "$total" "$step"
    elif (( done * 10 / total > shown )); then
      shown=$(( done * 10 / total ))
      echo "  [$done/$total] $(( done * 100 / total )) %"
    fi
  done
  [[ -t 1 ]] && echo
  return 0
}
: > "$log"
status=0
# The code the test suite builds (scripts/test.sh: -O2), without the debug information of
# CMake's default RelWithDebInfo, which took more than half of the compilers' time.
BUILD_DIR=$build "$top/scripts/build.sh" -DTRACKRIDE_BUILD_TESTS=OFF \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" 2>&1 | progress || status=$?
if (( status != 0 )) || [[ ! -x $build/app/trackride ]]; then
  echo "the build failed; the end of $log:"
  tail -30 "$log"
  exit 1
fi
echo "built $build/app/trackride"
trackride=$build/app/trackride
out=${OUT_DIR:-$top/out}
mkdir -p "$out"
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
