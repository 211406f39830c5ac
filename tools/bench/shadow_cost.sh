#!/usr/bin/env bash
# The shadow-volume count's cost against the tiles it counts (issue 10): the
# armadillo on its floor (tools/bench/armadillo_floor.json, one shadowed point
# light, z-pass) at four image sizes and four light heights, each frame's
# shadow_count time beside the polygon-tile pairs met (the shadow polygons'
# screen footprint in tiles) and kept by depth-bounds culling, from the
# render reports. Writes build/shadow_cost/results.csv and, with matplotlib
# (build/venv, as tools/bench.sh sets up), shadow_cost.png.
#   tools/bench/shadow_cost.sh [CLSHADE_BINARY]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-build/clshade}
out=build/shadow_cost
mkdir -p "$out"
echo "width,height,light_y,polygons,pairs_met,pairs_kept,shadow_count_ms,frame_ms" > "$out/results.csv"
for size in "960 540" "1920 1080" "2560 1440" "3840 2160"; do
  set -- $size
  for y in 2 3 5 8; do
    scene="$out/scene.json"
    sed "s|\"position\": \[2, 3, 2\], \"intensity\": \[0.9, 0.85, 0.8\], \"attenuation\": \[1, 0.05, 0.01\] }|\"position\": [2, $y, 2], \"intensity\": [0.9, 0.85, 0.8], \"attenuation\": [1, 0.05, 0.01], \"shadows\": true, \"shadow_method\": \"zpass\" }|; s|\"../../build/data/armadillo.off\"|\"$PWD/build/data/armadillo.off\"|" \
      tools/bench/armadillo_floor.json > "$scene"
    "$bin" render "$scene" --width "$1" --height "$2" --repeat 5 -q -o "$out/frame.png" --report "$out/report.json"
    python3 - "$out/report.json" "$1" "$2" "$y" >> "$out/results.csv" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); s = r["shadows"][0]
print(",".join(map(str, [sys.argv[2], sys.argv[3], sys.argv[4], s["polygons"], s["tile_pairs_met"],
                         s["tile_pairs_kept"], r["passes"]["shadow_count"], r["frame_ms"]])))
PY
  done
done
cat "$out/results.csv"
py=python3
[ -x build/venv/bin/python ] && py=build/venv/bin/python
if $py -c "import matplotlib" 2>/dev/null; then
  $py - "$out" <<'PY'
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
rows = list(csv.DictReader(open(sys.argv[1] + "/results.csv")))
fig, ax = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
for a, key, label in ((ax[0], "pairs_kept", "polygon-tile pairs kept by depth-bounds culling"),
                      (ax[1], "pairs_met", "polygon-tile pairs met (screen footprint)")):
    for y in sorted({r["light_y"] for r in rows}, key=float):
        pts = [(float(r[key]), float(r["shadow_count_ms"])) for r in rows if r["light_y"] == y]
        a.plot(*zip(*sorted(pts)), "o-", label=f"light at y = {y}")
    a.set_xlabel(label); a.grid(alpha=0.3)
ax[0].set_ylabel("shadow_count ms"); ax[0].legend()
fig.suptitle("Shadow-volume count: cost against tiles (armadillo on a floor, 1 light, z-pass; sizes 0.5-8 MP)")
fig.tight_layout(); fig.savefig(sys.argv[1] + "/shadow_cost.png", dpi=110)
print("wrote", sys.argv[1] + "/shadow_cost.png")
PY
fi
