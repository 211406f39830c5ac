#!/usr/bin/env bash
# Throughput of `clshade mesh` (docs/meshtool.md): CGAL's armadillo
# (26 002 vertices) and an icosphere of level 8 (655 362 vertices, 1 310 720
# triangles) written as ASCII OFF and as binary PLY, each shaded 5 times
# into binary PLY with the default light and viewpoint. Prints the median
# of each stage and the peak memory; writes build/bench/mesh_tool.md.
# CLSHADE=path/to/clshade picks the binary (default build/clshade, built by
# tools/build.sh); BENCH_DIR the folder for data/ and bench/ (default build).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${CLSHADE:-build/clshade}
[ -n "${CLSHADE:-}" ] || tools/build.sh
data=${BENCH_DIR:-build}/data
out=${BENCH_DIR:-build}/bench
mkdir -p "$data" "$out"
if [ ! -f "$data/armadillo.off" ]; then
  if [ ! -f /usr/share/doc/libcgal-dev/data.tar.gz ]; then
    as_root=(); [ "$(id -u)" -eq 0 ] || as_root=(sudo)
    "${as_root[@]}" apt-get install -y -q --no-install-recommends libcgal-demo
  fi
  tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C "$data" --strip-components=2 data/meshes/armadillo.off
fi
# The icosphere of SPEC §9 (host/geometry/primitives.h), level 8, as OFF.
if [ ! -f "$data/icosphere8.off" ]; then
  python3 - "$data/icosphere8.off" <<'PY'
import math, sys
p = (1 + 5 ** 0.5) / 2
def unit(v):
    l = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    return (v[0] / l, v[1] / l, v[2] / l)
V = [unit(v) for v in [(-1, p, 0), (1, p, 0), (-1, -p, 0), (1, -p, 0), (0, -1, p), (0, 1, p), (0, -1, -p),
                       (0, 1, -p), (p, 0, -1), (p, 0, 1), (-p, 0, -1), (-p, 0, 1)]]
F = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
     (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
     (8, 6, 7), (9, 8, 1)]
for _ in range(8):
    mid, G = {}, []
    def m(a, b):
        k = (min(a, b), max(a, b))
        if k not in mid:
            V.append(unit(tuple(x + y for x, y in zip(V[a], V[b]))))
            mid[k] = len(V) - 1
        return mid[k]
    for a, b, c in F:
        ab, bc, ca = m(a, b), m(b, c), m(c, a)
        G += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
    F = G
with open(sys.argv[1], "w") as f:
    f.write(f"OFF\n{len(V)} {len(F)} 0\n")
    f.write("".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in V))
    f.write("".join(f"3 {a} {b} {c}\n" for a, b, c in F))
PY
fi
"$bin" mesh "$data/icosphere8.off" -o "$data/icosphere8.ply" --binary -q
: > "$out/mesh_tool.txt"
for input in "$data/armadillo.off" "$data/icosphere8.off" "$data/icosphere8.ply"; do
  for run in 1 2 3 4 5; do
    echo "== $input" >> "$out/mesh_tool.txt"
    "$bin" mesh "$input" -o "$out/shaded.ply" --binary >> "$out/mesh_tool.txt"
  done
done
"$bin" mesh "$data/armadillo.off" -o "$out/shaded.ply" --check | grep check >> "$out/mesh_tool.txt"
python3 - "$out/mesh_tool.txt" "$out/mesh_tool.md" <<'PY'
import re, statistics, sys
runs, current = {}, None
for line in open(sys.argv[1]):
    if line.startswith("== "):
        current = line[3:].strip()
        runs.setdefault(current, []).append({})
    elif current and line.startswith("  time"):
        runs[current][-1].update({k: float(v) for k, v in re.findall(r"(\w+) ([\d.]+) ms", line)})
    elif current and line.startswith("  lit"):
        runs[current][-1]["vertices"] = int(line.split()[1])
    elif current and line.startswith("  speed"):
        runs[current][-1]["peak_mb"] = float(re.search(r"peak memory (\d+)", line).group(1))
rows = ["| input | vertices | load ms | normals ms | light ms | Mvertices/s (light) | write ms | total ms | kvertices/s (end to end) | peak MB |",
        "|---|---|---|---|---|---|---|---|---|---|"]
for name, rs in runs.items():
    med = lambda k: statistics.median(r[k] for r in rs)
    n = rs[0]["vertices"]
    rows.append(f"| {name.split('/')[-1]} | {n} | {med('load'):.0f} | {med('normals'):.0f} | {med('light'):.1f} | "
                f"{n / med('light') / 1e3:.1f} | {med('write'):.0f} | {med('total'):.0f} | {n / med('total'):.0f} | {med('peak_mb'):.0f} |")
text = "\n".join(rows) + "\n"
open(sys.argv[2], "w").write(text)
print(text)
PY
grep "^  check" "$out/mesh_tool.txt"
