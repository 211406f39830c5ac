#!/usr/bin/env bash
# Fuzzes the scene and mesh loaders (docs/fuzzing.md).
#
#   tools/fuzz/run.sh [SECONDS]     # per target, default 60
#
# Configures build-fuzz/ with clang++-14 and -DCLSHADE_FUZZ=ON (libFuzzer,
# ASan, UBSan in everything), builds fuzz_scene_loader and fuzz_mesh_loader,
# seeds build-fuzz/corpus/<target>/ from scenes/*.json (scene) and
# tests/data/*, meshes/* (mesh, each prefixed with its format byte), and runs
# both targets at once for SECONDS each. Crash, leak, timeout and OOM inputs go
# to build-fuzz/findings/; logs to build-fuzz/logs/. Exits 1 on any finding.
# The corpus is kept between runs (it grows); delete build-fuzz/corpus to
# start again from the seeds.
set -euo pipefail
cd "$(dirname "$0")/../.."
DURATION="${1:-60}"
[[ "$DURATION" =~ ^[0-9]+$ ]] || { echo "usage: $0 [SECONDS]" >&2; exit 2; }
CXX_FUZZ="${CXX_FUZZ:-clang++-14}"
B=build-fuzz

cmake -S . -B "$B" -DCMAKE_CXX_COMPILER="$CXX_FUZZ" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCLSHADE_FUZZ=ON -DCLSHADE_TESTS=OFF >/dev/null
cmake --build "$B" --target fuzz_scene_loader fuzz_mesh_loader -j"$(nproc)"

mkdir -p "$B/corpus/fuzz_scene_loader" "$B/corpus/fuzz_mesh_loader" "$B/findings" "$B/logs"
cp scenes/*.json scenes/batch/*.json "$B/corpus/fuzz_scene_loader/"
seed_mesh() {  # file → corpus entry: format byte, then the file's bytes
  local f="$1" byte
  case "${f,,}" in
    *.off) byte=0 ;; *.obj) byte=1 ;; *.ply) byte=2 ;; *.stl) byte=3 ;; *) return 0 ;;
  esac
  { printf '%s' "$byte"; cat "$f"; } >"$B/corpus/fuzz_mesh_loader/seed_$(basename "$f")"
}
for f in tests/data/* meshes/*; do seed_mesh "$f"; done

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
run_target() {
  local t="$1"; shift
  "$B/$t" "$B/corpus/$t" -max_total_time="$DURATION" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$B/findings/$t-" "$@" \
    >"$B/logs/$t.log" 2>&1
}
before=$(find "$B/findings" -type f | wc -l)
status=0
run_target fuzz_scene_loader -dict=tools/fuzz/scene.dict & p1=$!
run_target fuzz_mesh_loader & p2=$!
wait "$p1" || status=1
wait "$p2" || status=1

for t in fuzz_scene_loader fuzz_mesh_loader; do
  log="$B/logs/$t.log"
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 | grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[^ ]+' || echo "?")
  echo "$t: ${DURATION}s, ${execs} executions, $last (log: $log)"
done
after=$(find "$B/findings" -type f | wc -l)
if (( status != 0 || after > before )); then
  echo "FINDINGS (see logs above and $B/findings/):" >&2
  ls -l "$B/findings" >&2
  grep -hE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|==[0-9]+== ERROR|terminate called' \
    "$B"/logs/*.log >&2 || true
  exit 1
fi
echo "no findings"
