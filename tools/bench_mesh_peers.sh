#!/usr/bin/env bash
# `clshade mesh` against Open3D doing the same job (tools/meshpeers/open3d_shade.py:
# read a binary PLY, vertex normals, the default Phong colours with numpy,
# write binary PLY), side by side on the same scans: CGAL's elephant
# (44 460 vertices) Loop-subdivided 2 and 3 times (0.71 M and 2.85 M
# vertices, binary PLY of 27 and 108 MB). Runs alternate between the two
# tools, 5 each after a warm-up; prints and writes build/bench/mesh_peers.md
# with the median wall time, the peak resident memory (GNU time) and bytes
# per vertex. Open3D (open3d-cpu) and numpy are installed from PyPI into
# build/venv-open3d on the first run.
# CLSHADE=path/to/clshade picks the binary (default build/clshade, built by
# tools/build.sh); BENCH_DIR the folder for data/ and bench/ (default build).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${CLSHADE:-build/clshade}
[ -n "${CLSHADE:-}" ] || tools/build.sh
subdivide=$(dirname "$bin")/clshade_subdivide
data=${BENCH_DIR:-build}/data
out=${BENCH_DIR:-build}/bench
mkdir -p "$data" "$out"
as_root=(); [ "$(id -u)" -eq 0 ] || as_root=(sudo)
command -v /usr/bin/time > /dev/null || "${as_root[@]}" apt-get install -y -q --no-install-recommends time
if [ ! -f "$data/refined_elephant.off" ]; then
  [ -f /usr/share/doc/libcgal-dev/data.tar.gz ] ||
    "${as_root[@]}" apt-get install -y -q --no-install-recommends libcgal-demo
  tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C "$data" --strip-components=2 data/meshes/refined_elephant.off
fi
for steps in 2 3; do
  [ -f "$data/elephant-loop$steps.ply" ] ||
    "$subdivide" "$data/refined_elephant.off" "$data/elephant-loop$steps.ply" --steps "$steps"
done
venv=${BENCH_DIR:-build}/venv-open3d
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import open3d" 2> /dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q open3d-cpu numpy
fi
log="$out/mesh_peers.txt"
: > "$log"
run() {  # tool input output...
  local tool=$1 input=$2
  shift 2
  { echo "== $tool $input"; /usr/bin/time -f "wall %e s, peak %M KB" "$@" 2>&1; } >> "$log"
}
for input in "$data/elephant-loop2.ply" "$data/elephant-loop3.ply"; do
  "$bin" mesh "$input" -o "$out/shaded.ply" --binary -q  # warm-up: program caches, page cache
  "$venv/bin/python" tools/meshpeers/open3d_shade.py "$input" "$out/shaded_open3d.ply" > /dev/null
  for run in 1 2 3 4 5; do
    run clshade "$input" "$bin" mesh "$input" -o "$out/shaded.ply" --binary
    run open3d "$input" "$venv/bin/python" tools/meshpeers/open3d_shade.py "$input" "$out/shaded_open3d.ply"
  done
done
python3 - "$log" "$out/mesh_peers.md" <<'PY'
import re, statistics, sys
runs, key = {}, None
for line in open(sys.argv[1]):
    if line.startswith("== "):
        key = tuple(line[3:].split())
        runs.setdefault(key, []).append({})
    elif key and (m := re.search(r"wall ([\d.]+) s, peak (\d+) KB", line)):
        runs[key][-1].update(wall=float(m.group(1)), peak=int(m.group(2)) * 1024)
    elif key and (m := re.search(r"(?:lit|; total [\d.]+ ms;) (\d+) vertices", line)):
        runs[key][-1]["vertices"] = int(m.group(1))
    elif key and line.startswith("  lit"):
        runs[key][-1]["vertices"] = int(line.split()[1])
rows = ["| mesh | vertices | clshade s | Open3D s | clshade / Open3D | clshade peak MB (B/vertex) | Open3D peak MB (B/vertex) |",
        "|---|---|---|---|---|---|---|"]
for mesh in dict.fromkeys(k[1] for k in runs):
    c, o = runs[("clshade", mesh)], runs[("open3d", mesh)]
    n = next(r["vertices"] for r in c + o if "vertices" in r)
    med = lambda rs, k: statistics.median(r[k] for r in rs)
    rows.append(f"| {mesh.split('/')[-1]} | {n} | {med(c, 'wall'):.2f} | {med(o, 'wall'):.2f} | "
                f"{med(c, 'wall') / med(o, 'wall'):.2f} | {med(c, 'peak') / 1e6:.0f} ({med(c, 'peak') / n:.0f}) | "
                f"{med(o, 'peak') / 1e6:.0f} ({med(o, 'peak') / n:.0f}) |")
text = "\n".join(rows) + "\n"
open(sys.argv[2], "w").write(text)
print(text)
PY
