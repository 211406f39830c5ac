#!/usr/bin/env bash
# The texture filters and texel formats on the textured armadillo (1920x1080,
# 2048² texture, spherical mapping): `clshade bench`'s variants nearest,
# bilinear, trilinear (half, float, srgb8 texels), area and --no-simd, each
# timed and compared with the reference drawn with the area filter, then
# plotted with the Pareto front (docs/performance.md, "Texture filters: time
# against error").
#
#   tools/bench/filters.sh [--publish] [clshade bench options, e.g. --runs 9]
#
# Output: build/bench/filters/results.{json,csv,md}, filters_time_vs_error.png,
# filters.md; --publish copies the plot and table to docs/bench/.
set -euo pipefail
cd "$(dirname "$0")/../.."
publish=0
if [ "${1:-}" = "--publish" ]; then publish=1; shift; fi
[ -x build/clshade ] || tools/build.sh
data=build/data
mkdir -p "$data"
if [ ! -f "$data/armadillo.off" ]; then
  tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C "$data" --strip-components=2 data/meshes/armadillo.off
fi
[ -f "$data/bench_colour_2048.png" ] || python3 tools/bench/make_bench_textures.py "$data"
if [ ! -x build/venv/bin/python ] || ! build/venv/bin/python -c "import matplotlib" 2>/dev/null; then
  python3 -m venv build/venv
  build/venv/bin/pip install -q matplotlib
fi
out=build/bench/filters
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
build/clshade bench tools/bench/suite.json --filter "armadillo textured" --peer none -o "$out" "$@"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
build/venv/bin/python tools/bench/plot_filters.py "$out"
if [ "$publish" = 1 ]; then
  mkdir -p docs/bench
  cp "$out/filters_time_vs_error.png" "$out/filters.md" docs/bench/
  echo "published to docs/bench/"
fi
