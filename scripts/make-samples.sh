#!/bin/sh
# Regenerates every sample survey run in samples/ from its synth.toml with the built trackride.
# Usage: scripts/make-samples.sh [path/to/trackride]   (default: build/app/trackride)
# The same spec gives the same bytes, so a clean run leaves `git status` unchanged.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
trackride=${1:-"$root/build/app/trackride"}
if [ ! -x "$trackride" ]; then
  echo "make-samples.sh: no trackride executable at $trackride (build it, or pass its path)" >&2
  exit 1
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for spec in "$root"/samples/*/synth.toml; do
  dir=$(dirname "$spec")
  # trackride writes a folder whole and never into one holding its input (the spec): write
  # beside, then replace what an earlier spec wrote, keeping the spec (the folder's hidden
  # .trackride-folder.json is not copied: the samples are data, not an output to replace).
  "$trackride" synth "$spec" --out "$tmp/run"
  find "$dir" -mindepth 1 -maxdepth 1 ! -name synth.toml -exec rm -f {} +
  cp "$tmp"/run/* "$dir"/
done
