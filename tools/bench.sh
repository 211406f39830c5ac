#!/usr/bin/env bash
# The benchmark suite of issue 3 (docs/performance.md): prepares the meshes
# (CGAL's armadillo and Chinese dragon from Debian's libcgal-demo, the
# armadillo Loop-subdivided to 0.2, 0.8 and 3.3 M triangles), runs
# `clshade bench tools/bench/suite.json` with the llvmpipe peer beside it when
# it is built, and plots the results (matplotlib from PyPI in build/venv).
#
#   tools/bench.sh [--publish] [clshade bench options, e.g. --filter armadillo --runs 9]
#
# Output: build/bench/suite/results.{json,csv,md} and *.png; --publish copies
# them to docs/bench/, which the README links. Run it on an otherwise idle
# machine: the figures are only as quiet as the machine.
set -euo pipefail
cd "$(dirname "$0")/.."
publish=0
if [ "${1:-}" = "--publish" ]; then publish=1; shift; fi
tools/build.sh
as_root=(); [ "$(id -u)" -eq 0 ] || as_root=(sudo)

data=build/data
mkdir -p "$data"
if [ ! -f "$data/armadillo.off" ] || [ ! -f "$data/ChineseDragon-10kv.off" ]; then
  if [ ! -f /usr/share/doc/libcgal-dev/data.tar.gz ]; then
    "${as_root[@]}" apt-get install -y -q --no-install-recommends libcgal-demo
  fi
  tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C "$data" --strip-components=2 \
    data/meshes/armadillo.off data/meshes/ChineseDragon-10kv.off
fi
python3 tools/bench/make_bench_textures.py "$data"  # the textured armadillo's 2048² images
for steps in 1 2 3; do
  [ -f "$data/armadillo-loop$steps.ply" ] || build/clshade_subdivide "$data/armadillo.off" "$data/armadillo-loop$steps.ply" --steps "$steps"
done

if [ ! -x build/venv/bin/python ] || ! build/venv/bin/python -c "import matplotlib" 2>/dev/null; then
  python3 -m venv build/venv 2>/dev/null || { "${as_root[@]}" apt-get install -y -q python3-venv; python3 -m venv build/venv; }
  build/venv/bin/pip install -q matplotlib
fi

out=build/bench/suite
build/clshade bench tools/bench/suite.json -o "$out" "$@" || status=$?
build/venv/bin/python tools/bench/plot.py "$out"
if [ "$publish" = 1 ]; then
  mkdir -p docs/bench
  cp "$out"/results.{json,csv,md} "$out"/*.png docs/bench/
  echo "published to docs/bench/"
fi
exit "${status:-0}"
