#!/usr/bin/env bash
# bench/process: `trackride process` on each bundled sample, as a whole process, against the
# chain of single commands (chain.sh) in alternation; then each stage's median time from
# process's own progress lines.
#   bench/process/run.sh [RUNS]      (TRACKRIDE=path/to/trackride to time another build)
# Needs hyperfine (Debian package hyperfine).
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
t=${TRACKRIDE:-$top/build/app/trackride}
runs=${1:-7}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for s in "$top"/samples/*/; do
  name=$(basename "$s")
  echo "== $name"
  hyperfine -N -w 1 -r "$runs" \
    -n process "$t process $s --out $work/p-$name --quiet" \
    -n chain "$top/bench/process/chain.sh $t $s $work/c-$name"
  # The same bytes either way (the chain's folders against process's).
  for d in 1-ingest 2-psd 3-invert 4-fit 5-speeds; do diff -r "$work/p-$name/$d" "$work/c-$name/$d" >/dev/null; done
  for _ in $(seq "$runs"); do
    "$t" process "$s" --out "$work/p-$name" 2>&1 >/dev/null | sed -n 's/^trackride process: \(.*\) done in \([0-9.]*\) s$/\1 \2/p'
  done | sort -k1,1 -k2,2n | awk -v n="$runs" '
    { v[$1] = v[$1] " " $2; c[$1]++ }
    END { for (k in v) { split(substr(v[k], 2), a, " "); printf "  %-10s median %.3f s\n", k, a[int((c[k] + 1) / 2)] } }' | sort
done
