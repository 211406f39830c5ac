#!/usr/bin/env bash
# Renders the images docs/shadows.md shows (the shipped shadow and
# displacement scenes at 320x240, drawn by the kernels) and those
# docs/textures.md shows (scenes/texturing/ and the detail-polygon house at
# their own sizes, drawn by the reference) into docs/images/. Run after a change that alters them:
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
for scene in scenes/texturing/*.json scenes/details_house.json; do
  name=$(basename "$scene" .json)
  case "$scene" in scenes/texturing/*) name=texturing_$name ;; esac
  "$bin" render "$scene" --backend host -q -o "$out/$name.png"
done
echo "wrote $(ls "$out" | wc -l) images to $out"
