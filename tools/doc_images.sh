#!/usr/bin/env bash
# Renders the images docs/shadows.md shows (the shipped shadow and
# displacement scenes at 320x240, drawn by the kernels) into docs/images/. Run after a change that alters them:
#   tools/doc_images.sh [CLSHADE_BINARY]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/clshade}
out=docs/images
mkdir -p "$out"
for scene in scenes/shadows_*.json scenes/displacement.json; do
  name=$(basename "$scene" .json)
  "$bin" render "$scene" --width 320 --height 240 -q -o "$out/$name.png"
done
echo "wrote $(ls "$out" | wc -l) images to $out"
