#!/usr/bin/env bash
# Regenerates docs/validation.md: the thesis's resonance tables and chapter 5 checks beside the
# vehicle models (trackride modes --validation). Usage: scripts/validation.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
"$build/app/trackride" modes --validation --out "$root/docs/validation.md"
echo "wrote $root/docs/validation.md"
