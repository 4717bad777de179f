#!/usr/bin/env bash
# The main job's build from scratch (scripts/quickstart.sh: the trackride command, no tests),
# against each source compiled alone at CMake's default RelWithDebInfo (-O2 -g), in turn, each
# in a fresh folder with the compiler cache off. Prints each build's wall and CPU seconds (GNU
# time) and, at the end, the medians and the ratio. Needs the packages time and bc.
# Usage: bench/build_time/run.sh [REPEATS]      (default 1; a build of either kind takes minutes)
set -euo pipefail
repeats=${1:-1}
top=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
main=(-DTRACKRIDE_BUILD_TESTS=OFF -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG")
before=(-DTRACKRIDE_BUILD_TESTS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRACKRIDE_UNITY_BUILD=OFF)
build() {  # build NAME ARGS...: one build from scratch; appends "wall cpu" to $work/NAME
  local name=$1
  shift
  rm -rf "$work/b"
  cmake -S "$top" -B "$work/b" -G Ninja -DCMAKE_CXX_COMPILER_LAUNCHER= "$@" > /dev/null
  CCACHE_DISABLE=1 /usr/bin/time -f '%e %U %S' -o "$work/t" cmake --build "$work/b" -j"$(nproc)" > /dev/null
  read -r wall user sys < "$work/t"
  echo "$wall $(echo "$user + $sys" | bc)" >> "$work/$name"
  printf '%-8s wall %7.1f s   CPU %7.1f s\n' "$name" "$wall" "$(echo "$user + $sys" | bc)"
}
for ((i = 0; i < repeats; i++)); do
  build main "${main[@]}"
  build before "${before[@]}"
done
median() { sort -n | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
for col in 1 2; do
  what=$([ $col = 1 ] && echo wall || echo CPU)
  m=$(cut -d' ' -f$col "$work/main" | median)
  b=$(cut -d' ' -f$col "$work/before" | median)
  printf 'median %-4s main %7.1f s, before %7.1f s, before / main %.2f\n' "$what" "$m" "$b" "$(echo "$b / $m" | bc -l)"
done
