#!/usr/bin/env bash
# The reference for bench/process: the same survey run through the single commands, one process
# per stage, each reading the previous stage's folder from disk, then the report.
#   chain.sh TRACKRIDE SURVEY_DIR OUT_DIR
set -euo pipefail
t=$1 survey=$2 out=$3
mkdir -p "$out"
"$t" ingest "$survey" --out "$out/1-ingest" >/dev/null
"$t" psd "$out/1-ingest" --out "$out/2-psd" >/dev/null
"$t" invert "$out/2-psd" --out "$out/3-invert" >/dev/null
"$t" fit "$out/3-invert" --out "$out/4-fit" >/dev/null
"$t" speeds "$out/4-fit" --ingest "$out/1-ingest" --out "$out/5-speeds" >/dev/null
"$t" report "$out" --out "$out/report.html" >/dev/null
