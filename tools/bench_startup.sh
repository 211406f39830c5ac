#!/usr/bin/env bash
# Start-up cost (docs/performance.md, "Start-up"): wall time and CPU time
# (user + system, from wait4) of whole processes, the median of RUNS runs
# (default 21, after 3 warm-ups) of
#   - clshade_empty_main: an empty main linked as clshade is, the floor set
#     by loading its shared libraries;
#   - clshade --help: that plus parsing the command line;
#   - clshade render of the built-in default scene at 640×480 to PNG, warm
#     program cache: the issue's "small render" goal (at most 0.25 s, or the
#     empty main's time + 50 ms where the libraries alone prevent 0.25 s).
# With BASELINE=path/to/old/clshade the same processes of that build run
# interleaved with these (old, new, old, new, ...), so both see the same
# load; its folder must hold its clshade_empty_main too. The machine's load
# average is printed before and after: on a shared machine wall times mean
# little without it, CPU times are the fairer comparison.
# COLD=N adds the armadillo's cold first frame (see the end of this file).
# Prints a table and writes build/bench/startup.md. CLSHADE=path/to/clshade
# picks the binary (its folder must hold clshade_empty_main).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${CLSHADE:-build/clshade}
[ -n "${CLSHADE:-}" ] || tools/build.sh
out=${BENCH_DIR:-build}/bench
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 - "$bin" "${BASELINE:-}" "${RUNS:-21}" "$tmp" <<'EOF' | tee "$out/startup.md"
import os, statistics, subprocess, sys, time
new, old, runs, tmp = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
builds = [("old", old), ("new", new)] if old else [("", new)]

def commands(binary):
    empty = os.path.join(os.path.dirname(binary), "clshade_empty_main")
    return [("empty main", [empty] if os.path.exists(empty) else None), ("clshade --help", [binary, "--help"]),
            ("render default scene 640×480 PNG", [binary, "render", "--width", "640", "--height", "480",
                                                  "-o", os.path.join(tmp, "default.png")])]

def run(argv):  # (wall ms, CPU ms) of one process
    t0 = time.perf_counter()
    p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    wall = (time.perf_counter() - t0) * 1000
    if os.waitstatus_to_exitcode(status) != 0: sys.exit(f"{argv} failed")
    return wall, (usage.ru_utime + usage.ru_stime) * 1000

load_before = os.getloadavg()[0]
results = {}
for i, (label, argv) in enumerate(commands(new)):
    for r in range(3 + runs):
        for name, binary in builds:
            argv = commands(binary)[i][1]
            if argv is None: continue  # an older build without an empty main
            sample = run(argv)
            if r >= 3: results.setdefault((label, name), []).append(sample)
load_after = os.getloadavg()[0]
libs = {name: subprocess.run(["ldd", b], capture_output=True, text=True).stdout.count("\n") for name, b in builds}
print(f"median of {runs} runs; load average {load_before:.1f} before, {load_after:.1f} after "
      f"({os.cpu_count()} cores); shared libraries: " + ", ".join(f"{n or 'clshade'} {c}" for n, c in libs.items()))
print()
print("| process | build | median wall ms | median CPU ms |")
print("|---|---|---|---|")
for (label, name), samples in results.items():
    wall = statistics.median(s[0] for s in samples)
    cpu = statistics.median(s[1] for s in samples)
    print(f"| {label} | {name or '—'} | {wall:.1f} | {cpu:.1f} |")
EOF

# COLD=N: also the armadillo's first frame on empty program caches (a fresh
# POCL_CACHE_DIR and CLSHADE_CACHE_DIR per run), N runs per build, old and
# new alternated: the issue's cold-start goal (first_frame_ms at most 1.5 s),
# with the render's own CPU to its first frame and whether the helper process
# ran (docs/performance.md, "Cold start"; it starts only where the CPU pressure is low).
if [ -n "${COLD:-}" ]; then
  [ -f build/data/armadillo.off ] || { echo "build/data/armadillo.off missing: run tools/bench_armadillo.sh once" >&2; exit 1; }
  python3 - "$bin" "${BASELINE:-}" "$COLD" "$tmp" <<'EOF' | tee -a "$out/startup.md"
import json, os, statistics, subprocess, sys, tempfile, time
new, old, runs, tmp = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
builds = [("old", old), ("new", new)] if old else [("", new)]
rows = {}
load_before = os.getloadavg()[0]
for r in range(runs):
    for name, binary in builds:
        d = tempfile.mkdtemp(dir=tmp)
        env = dict(os.environ, POCL_CACHE_DIR=f"{d}/pocl", CLSHADE_CACHE_DIR=f"{d}/clshade")
        t0 = time.perf_counter()
        p = subprocess.Popen([binary, "render", "tools/bench/armadillo.json", "-o", f"{d}/a.png", "--report",
                              f"{d}/r.json", "-q"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        _, status, usage = os.wait4(p.pid, 0)
        wall = (time.perf_counter() - t0) * 1000
        if os.waitstatus_to_exitcode(status) != 0: sys.exit(f"{binary} failed")
        rep = json.load(open(f"{d}/r.json"))
        rows.setdefault(name, []).append((rep["first_frame_ms"], rep.get("cpu_ms_to_first_frame"), wall,
                                          (usage.ru_utime + usage.ru_stime) * 1000, rep.get("kernel_helper")))
load_after = os.getloadavg()[0]
print()
print(f"armadillo cold first frame, median of {runs} runs; load average {load_before:.1f} before, {load_after:.1f} after")
print()
print("| build | first frame ms | its CPU to first frame ms | process wall ms | CPU, all processes ms | helper ran |")
print("|---|---|---|---|---|---|")
for name, s in rows.items():
    med = lambda i: statistics.median(x[i] for x in s) if all(x[i] is not None for x in s) else float("nan")
    print(f"| {name or '—'} | {med(0):.0f} | {med(1):.0f} | {med(2):.0f} | {med(3):.0f} | {sum(bool(x[4]) for x in s)}/{len(s)} |")
EOF
fi
