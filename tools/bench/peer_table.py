#!/usr/bin/env python3
"""The bench's default variant against the llvmpipe peer, one row per case,
with the pass that holds each case and how far it is from its floor.

    tools/bench/peer_table.py RESULTS.json [--goal 0.5] > table.md

RESULTS.json is what `clshade bench` writes (-o DIR/results.json). A case
meets the goal when our frame is at most GOAL times the peer's; for each
case the largest pass is named with its time and its floor (the pass's bytes
at the measured copy bandwidth, or its FLOPs at the float8 peak: the bench's
"floor" row, docs/performance.md "Fixed costs per frame")."""
import json
import sys


def main():
    args = sys.argv[1:]
    if not args:
        sys.exit(__doc__)
    goal = 0.5
    if "--goal" in args:
        goal = float(args[args.index("--goal") + 1])
    with open(args[0]) as f:
        results = json.load(f)
    ours, peer = {}, {}
    for row in results["rows"]:
        if row.get("renderer") == "clshade" and row.get("variant") == "default":
            ours[row["case"]] = row
        elif row.get("renderer") != "clshade":
            peer[row["case"]] = row
    ceiling = results.get("machine_ceiling", {})
    print(f"Measured {results.get('started', '?')} on {results.get('machine', '?')}; "
          f"ceiling: FMA {ceiling.get('fma_w8_gflops', 0):.0f} GFLOP/s (float8), "
          f"{ceiling.get('fma_w16_gflops', 0):.0f} (float16), copy {ceiling.get('copy_gbs', 0):.1f} GB/s; "
          f"median of {results.get('runs', '?')} warm frames.\n")
    print("| case | clshade ms | llvmpipe ms | clshade / llvmpipe | goal ≤ %.2f | largest pass: ms (floor ms) |" % goal)
    print("|---|---|---|---|---|---|")
    met = 0
    for case in (c["name"] for c in results["cases"]):
        if case not in ours:
            continue
        row = ours[case]
        passes = row.get("passes", {})
        floors = row.get("floors", {})
        worst = max(passes, key=passes.get) if passes else None
        floor = f"{floors[worst]:.1f}" if worst in floors else "no floor counted"
        where = f"{worst} {passes[worst]:.1f} ({floor})" if worst else "–"
        if case in peer and peer[case].get("frame_ms"):
            ratio = row["frame_ms"] / peer[case]["frame_ms"]
            ok = ratio <= goal
            met += ok
            print(f"| {case} | {row['frame_ms']:.2f} | {peer[case]['frame_ms']:.2f} | {ratio:.2f} | "
                  f"{'yes' if ok else '**no**'} | {where} |")
        else:
            print(f"| {case} | {row['frame_ms']:.2f} | – | – | – | {where} |")
    print(f"\n{met} of {sum(1 for c in ours if c in peer)} cases with a peer frame meet the goal.")


if __name__ == "__main__":
    main()
