#!/usr/bin/env bash
# Quick start, part 1: install what is missing, build, and render the built-in
# default scene (the chapter's sphere grid) to build/default.png.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
build/clshade render -o build/default.png --report build/default.json "$@"
