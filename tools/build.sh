#!/usr/bin/env bash
# Configures (Release) and builds clshade into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
"$(pwd)/tools/install_deps.sh"
mkdir -p build
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build/build.log 2>&1 || { cat build/build.log; exit 1; }
cmake --build build -j"$(nproc)" >> build/build.log 2>&1 || { tail -n 60 build/build.log; exit 1; }
