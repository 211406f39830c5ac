#!/bin/sh
# The llvmpipe peer's shadow measurements (tools/peer/README.md, "Shadows"):
# the armadillo on a floor at 1920x1080 without shadows, with 1 and with 4
# shadowed lights (each with SPEC §7's full volumes and with --closed-volumes),
# RUNS interleaved runs of REPEAT frames each; reports go to
# OUT (default build/peer_shadows/). Needs build/llvmpipe_peer and the
# armadillo in build/data/ (tests/support/cgal_data.h extracts it; or:
# tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C build/data --strip-components=2 data/meshes/armadillo.off).
set -eu
cd "$(dirname "$0")/../.."
RUNS=${RUNS:-3}
REPEAT=${REPEAT:-11}
OUT=${OUT:-build/peer_shadows}
mkdir -p "$OUT"
# Each shadowed case twice: SPEC §7's full volumes, and --closed-volumes.
for run in $(seq "$RUNS"); do
  for s in noshadows shadows1 shadows4 shadows1_closed shadows4_closed; do
    scene=${s%_closed}
    flag=; [ "$s" = "$scene" ] || flag=--closed-volumes
    build/llvmpipe_peer tools/peer/scenes/armadillo_floor_$scene.json --repeat "$REPEAT" --no-check $flag \
      --report "$OUT/${s}_run$run.json" > /dev/null
  done
done
python3 - "$OUT" "$RUNS" <<'PY'
import json, sys
out, runs = sys.argv[1], int(sys.argv[2])
for s in ("noshadows", "shadows1", "shadows4", "shadows1_closed", "shadows4_closed"):
    for r in range(1, runs + 1):
        j = json.load(open(f"{out}/{s}_run{r}.json"))
        p = j["passes"]
        stencil = sum(v for k, v in p.items() if k.startswith("stencil_"))
        lit = sum(v for k, v in p.items() if k.startswith("lit_"))
        sh = j.get("shadows")
        frags = sum(l["volume_fragments"] for l in sh["lights"]) if sh else 0
        print(f"{s:16s} run {r}: frame {j['frame_ms']:8.1f} ms  volumes {j.get('shadow_volumes_ms', 0):6.2f} ms  "
              f"diagnostics: base/draw {p.get('base', p.get('draw', 0)):7.1f}  stencil {stencil:7.1f}  lit {lit:6.1f}  "
              f"volume fragments {frags / 1e6:6.1f}M")
PY
