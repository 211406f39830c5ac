#!/usr/bin/env bash
# Quick start, part 2: install what is missing, build, and run the whole test
# suite (ctest; labels: unit, kernel, stress, cluster — tests/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
