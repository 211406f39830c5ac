#!/usr/bin/env python3
"""The texture filters' time against their error (docs/performance.md,
"Texture filters: time against error"), from a `clshade bench` run of the
textured armadillo (tools/bench/filters.sh):

    plot_filters.py RESULTS_DIR [CASE]

reads RESULTS_DIR/results.json and writes beside it filters_time_vs_error.png
(warm frame time against the RMSE from the area-filtered reference, every
variant labelled, the Pareto front — no other variant both faster and
closer — joined) and filters.md (the same as a table). CASE defaults to
"armadillo textured". Needs matplotlib (tools/bench.sh puts it in build/venv).
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NAMES = {"default": "trilinear, half texels (default)", "texels_float": "trilinear, float texels",
         "texels_srgb8": "trilinear, srgb8 texels", "filter_nearest": "nearest", "filter_bilinear": "bilinear",
         "filter_area": "area (the truth's own filter)", "no_simd": "trilinear, --no-simd"}


def main():
    out = Path(sys.argv[1])
    case = sys.argv[2] if len(sys.argv) > 2 else "armadillo textured"
    res = json.loads((out / "results.json").read_text())
    rows = [r for r in res["rows"] if r["case"] == case and "failure" not in r and "error" in r]
    if not rows:
        sys.exit(f"plot_filters.py: no measured rows of case '{case}' in {out / 'results.json'}")
    # The front from the numbers themselves (what clshade bench marks too).
    for r in rows:
        t, e = r["frame_ms"], r["error"]["all"]["rmse"]
        r["front"] = not any(o is not r and o["frame_ms"] <= t and o["error"]["all"]["rmse"] <= e and
                             (o["frame_ms"] < t or o["error"]["all"]["rmse"] < e) for o in rows)
    fig, ax = plt.subplots(figsize=(7.5, 5))
    placed = []
    for r in sorted(rows, key=lambda r: r["frame_ms"]):
        x, y = r["frame_ms"], max(r["error"]["all"]["rmse"], 1e-9)
        ax.scatter([x], [y], s=50 if r["front"] else 25, color="tab:blue" if r["front"] else "tab:gray", zorder=3)
        # Labels of points with the same error stacked downwards.
        near = sum(1 for px, py in placed if abs(py / y - 1) < 0.05)
        placed.append((x, y))
        ax.annotate(NAMES.get(r["variant"], r["variant"]), (x, y), fontsize=8, xytext=(4, 4 - 11 * near),
                    textcoords="offset points")
    front = sorted((r["frame_ms"], max(r["error"]["all"]["rmse"], 1e-9)) for r in rows if r["front"])
    ax.step([p[0] for p in front], [p[1] for p in front], where="post", color="tab:blue", lw=1.2, zorder=2,
            label="Pareto front")
    ax.set_xscale("log")
    ax.set_yscale("log")
    c = next(c for c in res["cases"] if c["name"] == case)
    ax.set_title(f"{case}: {c['width']}x{c['height']}, {c['triangles']} triangles, 2048² texture\n"
                 f"error against the area-filtered reference; {res['machine']}", fontsize=9)
    ax.set_xlabel("warm frame, ms (median)")
    ax.set_ylabel("RMSE against the area filter's reference (all pixels)")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(out / "filters_time_vs_error.png", dpi=110)
    lines = ["| variant | frame (ms, median) | RMSE vs area truth | RMSE away from discontinuities | "
             "worst 8-bit away from discontinuities | on the front |", "|---|---|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: r["frame_ms"]):
        e = r["error"]
        lines.append(f"| {NAMES.get(r['variant'], r['variant'])} | {r['frame_ms']:.1f} | {e['all']['rmse']:.4g} | "
                     f"{e['smooth']['rmse']:.4g} | {e['worst_smooth_8bit']} | {'yes' if r['front'] else ''} |")
    (out / "filters.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out / 'filters_time_vs_error.png'} and {out / 'filters.md'}")


if __name__ == "__main__":
    main()
