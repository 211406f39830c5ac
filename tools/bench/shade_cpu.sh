#!/usr/bin/env bash
# CPU milliseconds per frame spent in PoCL's compiled shade kernel, a figure
# that holds on a loaded machine where wall times do not
# (docs/performance.md, "Shading throughput"): perf samples task-clock every
# 0.25 ms over `clshade render SCENE --repeat N` and counts those in the
# kernel's shared object (shade_pixels_x8.so, or shade_pixels.so with
# --no-simd), divided by the frames rendered (N warm + 1 first).
#   tools/bench/shade_cpu.sh BINARY SCENE [N=60] [render options...]
# Run old and new binaries alternately, several rounds, and compare medians.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 BINARY SCENE [N] [render options...]" >&2; exit 2; }
bin=$1; scene=$2; rep=${3:-60}; shift $(( $# >= 3 ? 3 : 2 ))
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
perf record -q -e task-clock -c 250000 -o "$d/perf.data" -- \
  "$bin" render "$scene" -o "$d/frame.png" --repeat "$rep" -q "$@" > /dev/null 2>&1
perf report -i "$d/perf.data" --stdio --sort dso -F sample,dso 2> /dev/null |
  awk -v frames=$((rep + 1)) '/shade_pixels(_x8)?\.so/ { printf "%.2f\n", $1 * 0.25 / frames }'
