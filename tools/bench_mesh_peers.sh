#!/usr/bin/env bash
# `clshade mesh` against Open3D doing the same job (tools/meshpeers/open3d_shade.py:
# read a binary PLY, vertex normals, the default Phong colours with numpy,
# write binary PLY), side by side on the same scans: CGAL's bear (13 826
# vertices) Loop-subdivided 3 and 4 times (884 738 and 3 538 946 vertices,
# binary PLY of 34 and 134 MB; issue 12's 0.9 M and 3.5 M-vertex files).
# clshade runs twice per round: its default (angle-weighted normals) and
# --weighting area (Open3D's weighting). Rounds alternate the tools, RUNS
# of them (default 3) after a warm-up; each run is timed by GNU time (wall,
# user + system, peak resident memory). Prints and writes
# build/bench/mesh_peers.md: the medians, bytes per vertex, the load
# average before and after, the machine and the date.
# CLSHADE=path/to/clshade picks the binary (default build/clshade, built by
# tools/build.sh); BENCH_DIR the folder for data/ and bench/ (default
# build); OPEN3D_VENV a virtual environment with open3d (default
# $BENCH_DIR/venv-open3d, made with open3d-cpu and numpy from PyPI on the
# first run); CLSHADE_BASELINE=path/to/older/clshade adds its default run
# to each round (a "before" row).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${CLSHADE:-build/clshade}
[ -n "${CLSHADE:-}" ] || tools/build.sh
subdivide=$(dirname "$bin")/clshade_subdivide
data=${BENCH_DIR:-build}/data
out=${BENCH_DIR:-build}/bench
runs=${RUNS:-3}
mkdir -p "$data" "$out"
as_root=(); [ "$(id -u)" -eq 0 ] || as_root=(sudo)
command -v /usr/bin/time > /dev/null || "${as_root[@]}" apt-get install -y -q --no-install-recommends time
if [ ! -f "$data/bear.off" ]; then
  [ -f /usr/share/doc/libcgal-dev/data.tar.gz ] ||
    "${as_root[@]}" apt-get install -y -q --no-install-recommends libcgal-demo
  tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C "$data" --strip-components=2 data/meshes/bear.off
fi
for steps in 3 4; do
  [ -f "$data/bear-loop$steps.ply" ] || "$subdivide" "$data/bear.off" "$data/bear-loop$steps.ply" --steps "$steps"
done
venv=${OPEN3D_VENV:-${BENCH_DIR:-build}/venv-open3d}
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import open3d" 2> /dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q open3d-cpu numpy
fi
log="$out/mesh_peers.txt"
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
: > "$log"
run() {  # label input command...
  local label=$1 input=$2
  shift 2
  { echo "== $label $input"; /usr/bin/time -f "wall %e s, user %U s, system %S s, peak %M KB" "$@" 2>&1; } >> "$log"
}
for input in "$data/bear-loop3.ply" "$data/bear-loop4.ply"; do
  "$bin" mesh "$input" -o "$out/shaded.ply" --binary -q  # warm-up: program caches, page cache
  "$venv/bin/python" tools/meshpeers/open3d_shade.py "$input" "$out/shaded_open3d.ply" > /dev/null
  for run in $(seq "$runs"); do
    run clshade "$input" "$bin" mesh "$input" -o "$out/shaded.ply" --binary
    run open3d "$input" "$venv/bin/python" tools/meshpeers/open3d_shade.py "$input" "$out/shaded_open3d.ply"
    run clshade_area "$input" "$bin" mesh "$input" -o "$out/shaded_area.ply" --binary --weighting area
    if [ -n "${CLSHADE_BASELINE:-}" ]; then
      run baseline "$input" "$CLSHADE_BASELINE" mesh "$input" -o "$out/shaded_baseline.ply" --binary
      cmp -s "$out/shaded.ply" "$out/shaded_baseline.ply" || echo "DIFFERS: $input, the baseline's output" | tee -a "$log"
    fi
  done
done
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
cpu=$(grep -m1 "model name" /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')
python3 - "$log" "$out/mesh_peers.md" "$load_before" "$load_after" "$cpu" "$(nproc)" "$runs" <<'PY'
import datetime, re, statistics, sys
log, md, before, after, cpu, cores, nruns = sys.argv[1:]
runs, key = {}, None
for line in open(log):
    if line.startswith("== "):
        key = tuple(line[3:].split())
        runs.setdefault(key, []).append({})
    elif key and (m := re.search(r"wall ([\d.]+) s, user ([\d.]+) s, system ([\d.]+) s, peak (\d+) KB", line)):
        runs[key][-1].update(wall=float(m.group(1)), cpu=float(m.group(2)) + float(m.group(3)),
                             peak=int(m.group(4)) * 1024)
    elif key and (m := re.search(r"; (\d+) vertices$", line.strip())):
        runs[key][-1]["vertices"] = int(m.group(1))
    elif key and line.startswith("  lit"):
        runs[key][-1]["vertices"] = int(line.split()[1])
names = {"clshade": "`clshade mesh` (angle weights)", "clshade_area": "`clshade mesh --weighting area`",
         "open3d": "Open3D + numpy (area weights)", "baseline": "`clshade mesh`, the baseline binary"}
rows = [f"Measured {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC on {cores} cores of {cpu}; "
        f"load average (1, 5, 15 min) {before} before, {after} after; medians of {nruns} alternated runs "
        "(GNU time; CPU = user + system).", "",
        "| mesh | vertices | tool | wall s | CPU s | peak MiB | B per vertex | wall / Open3D's |",
        "|---|---|---|---|---|---|---|---|"]
for mesh in dict.fromkeys(k[1] for k in runs):
    n = next(r["vertices"] for k, rs in runs.items() if k[1] == mesh for r in rs if "vertices" in r)
    med = lambda rs, k: statistics.median(r[k] for r in rs)
    o3d = med(runs[("open3d", mesh)], "wall")
    for tool in ("clshade", "clshade_area", "open3d", "baseline"):
        if (tool, mesh) not in runs:
            continue
        rs = runs[(tool, mesh)]
        rows.append(f"| {mesh.split('/')[-1]} | {n} | {names[tool]} | {med(rs, 'wall'):.2f} | {med(rs, 'cpu'):.2f} | "
                    f"{med(rs, 'peak') / 2**20:.0f} | {med(rs, 'peak') / n:.0f} | {med(rs, 'wall') / o3d:.2f} |")
text = "\n".join(rows) + "\n"
open(md, "w").write(text)
print(text)
PY
