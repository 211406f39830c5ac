#!/usr/bin/env bash
# Renders every shipped scene (scenes/*.json, scenes/texturing/*.json,
# scenes/transparency/*.json and the default scene) with two
# clshade binaries — the kernels 8-wide (default) and --no-simd, as PNG (8-bit,
# mapped) and EXR (linear float), and the host reference (--backend host) as
# EXR — and compares the files' pixels value for value. Used to show
# that a change keeps every image (docs/architecture.md, "Changing the code").
#   tools/compare_builds.sh OLD_BINARY NEW_BINARY [OUT_DIR]
# Exit 0 when every image is identical, 1 otherwise (each difference listed,
# with its largest difference in 8-bit levels). A scene the old binary
# refuses as input (exit 2: a feature it does not have yet, such as
# displacement.json before displacement mapping) is rendered by the new one
# alone, which must succeed, and listed as new instead of compared.
set -euo pipefail
cd "$(dirname "$0")/.."
old=$(realpath "$1"); new=$(realpath "$2"); out=${3:-build/compare_builds}
rm -rf "$out"; mkdir -p "$out/old" "$out/new"
scenes=(default scenes/*.json scenes/texturing/*.json scenes/transparency/*.json)
status=0
new_scenes=()
for scene in "${scenes[@]}"; do
  # scenes/texturing/bump.json -> texturing_bump; top-level scenes keep their name
  name=${scene#scenes/}; name=${name%.json}; name=${name//\//_}
  arg=(); [ "$scene" = default ] || arg=("$scene")
  old_rc=0; "$old" render "${arg[@]}" -q -o "$out/old/$name.probe.png" 2>/dev/null || old_rc=$?
  if [ $old_rc -eq 2 ]; then
    if "$new" render "${arg[@]}" -q -o "$out/new/$name.png"; then
      echo "NEW $name: the old binary refuses it (exit 2); rendered by the new one only"; new_scenes+=("$name")
    else
      echo "FAILS $name: the new binary cannot render it"; status=1
    fi
    continue
  fi
  for variant in simd no_simd host; do
    case $variant in simd) flags=();; no_simd) flags=(--no-simd);; host) flags=(--backend host);; esac
    exts=(png exr); [ "$variant" = host ] && exts=(exr)
    for ext in "${exts[@]}"; do
      f="$name.$variant.$ext"
      "$old" render "${arg[@]}" "${flags[@]}" -q -o "$out/old/$f"
      "$new" render "${arg[@]}" "${flags[@]}" -q -o "$out/new/$f"
      # Pixels only: OpenImageIO stamps EXR files with the time of writing.
      if ! diff=$(build/clshade_image_diff "$out/old/$f" "$out/new/$f"); then
        echo "DIFFERS $f: $diff"; status=1
      fi
    done
  done
done
compared=$(( ${#scenes[@]} - ${#new_scenes[@]} ))
extra=""; [ ${#new_scenes[@]} -gt 0 ] && extra="; ${#new_scenes[@]} new, rendered by the new binary only: ${new_scenes[*]}"
[ $status -eq 0 ] && echo "all $compared scenes identical (kernels 8-wide and --no-simd, PNG and EXR; reference EXR)$extra"
exit $status
