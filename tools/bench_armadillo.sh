#!/usr/bin/env bash
# Benchmark of issue #2: CGAL's armadillo at 1920x1080, Phong, 4 point lights
# and a spot light. Reports, on this machine:
#   - the cold first frame (empty program caches: kernel builds included),
#   - the first frame with warm program caches,
#   - the median warm frame over 30 repeats, per pass,
#   - the kernels' error against the double-precision reference.
# Output: build/bench/armadillo.md (and the JSON reports beside it).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
if [ ! -f build/data/armadillo.off ]; then
  if [ ! -f /usr/share/doc/libcgal-dev/data.tar.gz ]; then
    as_root=(); [ "$(id -u)" -eq 0 ] || as_root=(sudo)
    "${as_root[@]}" apt-get install -y -q --no-install-recommends libcgal-demo
  fi
  mkdir -p build/data
  tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C build/data --strip-components=2 data/meshes/armadillo.off
fi
out=build/bench
mkdir -p "$out"
scene=tools/bench/armadillo.json
caches=$(mktemp -d)
export CLSHADE_CACHE_DIR="$caches/clshade" POCL_CACHE_DIR="$caches/pocl"
build/clshade render "$scene" -o "$out/armadillo.png" --report "$out/cold.json" -q
build/clshade render "$scene" -o "$out/armadillo.png" --report "$out/warm_cache.json" -q
build/clshade render "$scene" -o "$out/armadillo.png" --report "$out/warm.json" --repeat 31 -q
build/clshade check "$scene" > "$out/check.txt" || true
# Variants side by side in one run (the machine is shared and noisy).
: > "$out/variants.txt"
for v in "--pow poly" "--pow exp2_log2" "--pow pow" "--pow powr" "--pow native_powr" "--generic" "--fast-math" "--no-simd" "--no-simd --pow exp2_log2"; do
  name=$(echo "$v" | tr -d ' -')
  build/clshade render "$scene" -o "$out/v.png" --report "$out/variant_$name.json" --repeat 16 -q $v
  build/clshade check "$scene" $v > "$out/variant_$name.check" || true
  echo "$v|$out/variant_$name.json|$out/variant_$name.check" >> "$out/variants.txt"
done
rm -rf "$caches"
python3 - "$out" <<'PY'
import json, sys, platform, subprocess
out = sys.argv[1]
cold, cache, warm = (json.load(open(f"{out}/{n}.json")) for n in ("cold", "warm_cache", "warm"))
cpu = subprocess.run(["sh", "-c", "grep -m1 'model name' /proc/cpuinfo | cut -d: -f2"], capture_output=True, text=True).stdout.strip()
lines = [f"# armadillo benchmark", "",
         f"- machine: {cpu}, {subprocess.run(['nproc'], capture_output=True, text=True).stdout.strip()} cores; device: {warm['device']}",
         f"- scene: {warm['width']}x{warm['height']}, {warm['triangles']} triangles, kernel variant `{warm['variant']}`", "",
         "| measure | ms |", "|---|---|",
         f"| cold first frame (empty caches, kernel builds included) | {cold['first_frame_ms']:.1f} |",
         f"| first frame with warm program caches | {cache['first_frame_ms']:.1f} |",
         f"| warm frame, median of {len(warm['frame_times_ms']) - 1} | {warm['frame_ms']:.2f} |", "",
         "| pass | median ms |", "|---|---|"]
lines += [f"| {k} | {v:.2f} |" for k, v in warm["passes"].items()]
lines += ["", "Error against the double-precision reference (`clshade check`):", "", "```", open(f"{out}/check.txt").read().rstrip(), "```"]
import re
def stats(path):
    t = open(path).read()
    m = re.search(r"all pixels .*?max abs (\S+)\s+RMSE (\S+)\s+PSNR (\S+) dB\s+8-bit off by >1: (\d+)", t)
    s = re.search(r"away from discontinuities .*?max abs (\S+)\s+RMSE (\S+)", t)
    return m.groups() + s.groups()
lines += ["", "Variants (median warm frame of 15, and error against the reference):", "",
          "| variant | frame ms | shade ms | RMSE all | PSNR dB | 8-bit off >1 | max abs (smooth) | RMSE (smooth) |",
          "|---|---|---|---|---|---|---|---|"]
for row in open(f"{out}/variants.txt").read().split("\n"):
    if not row: continue
    v, rep, chk = row.split("|")
    r = json.load(open(rep)); mx, rmse, psnr, off, smx, srmse = stats(chk)
    lines.append(f"| `{v}` | {r['frame_ms']:.2f} | {r['passes'].get('shade', 0):.2f} | {rmse} | {psnr} | {off} | {smx} | {srmse} |")
open(f"{out}/armadillo.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
