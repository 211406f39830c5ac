#!/usr/bin/env bash
# Start-up cost (docs/performance.md, "Start-up"): the median wall time of
# 21 runs (after 3 warm-ups) of
#   - clshade_empty_main: an empty main linked as clshade is, the floor set
#     by loading its shared libraries (OpenImageIO brings 250 of them);
#   - clshade --help: that plus parsing the command line;
#   - clshade render of the built-in default scene at 640×480 to PNG, warm
#     program cache: the issue's "small render" goal (at most 0.25 s, or the
#     empty main's time + 50 ms where the libraries alone prevent 0.25 s).
# Prints a table and writes build/bench/startup.md. CLSHADE=path/to/clshade
# picks the binary (its folder must hold clshade_empty_main).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${CLSHADE:-build/clshade}
[ -n "${CLSHADE:-}" ] || tools/build.sh
empty=$(dirname "$bin")/clshade_empty_main
out=${BENCH_DIR:-build}/bench
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
median_ms() {  # command...: the median wall time of 21 runs, in ms
  for _ in 1 2 3; do "$@" > /dev/null 2>&1; done
  for _ in $(seq 21); do
    local t0 t1
    t0=$(date +%s%N)
    "$@" > /dev/null 2>&1
    t1=$(date +%s%N)
    echo $(((t1 - t0) / 1000))
  done | sort -n | sed -n 11p | awk '{printf "%.1f", $1 / 1000}'
}
e=$(median_ms "$empty")
h=$(median_ms "$bin" --help)
r=$(median_ms "$bin" render -o "$tmp/default.png")
libs=$(ldd "$bin" | wc -l)
{
  echo "| process | median wall ms |"
  echo "|---|---|"
  echo "| empty main, clshade's $libs shared libraries | $e |"
  echo "| clshade --help | $h |"
  echo "| clshade render (default scene, 640×480 PNG, warm cache) | $r |"
  echo
  echo "render − empty main: $(awk -v r="$r" -v e="$e" 'BEGIN { printf "%.1f", r - e }') ms (goal: at most 250 ms, or at most 50 ms over the empty main)"
} | tee "$out/startup.md"
