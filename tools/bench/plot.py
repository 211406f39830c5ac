#!/usr/bin/env python3
"""Plots of `clshade bench` results (docs/performance.md).

    plot.py RESULTS_DIR

reads RESULTS_DIR/results.json and writes, beside it:
  time_vs_error.png  per case with variants: warm frame time against RMSE,
                     the Pareto front joined (as marked by clshade bench),
                     llvmpipe as a separate marker;
  time_vs_smooth_error.png  the same against the RMSE away from
                     discontinuities (where the variants' math differs);
  scaling.png        frame time against triangles and against pixels, with
                     the least-squares lines of results.json's fits;
  peer.png           llvmpipe's frame time over ours, per case.
Needs matplotlib (tools/bench.sh installs it into build/venv from PyPI).
"""
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def ok(row):
    return "failure" not in row and "error" in row


def time_vs_error(res, out, part, label):
    cases = []
    for c in res["cases"]:
        rows = [r for r in res["rows"] if r["case"] == c["name"] and ok(r)]
        if len(rows) >= 3:
            cases.append((c, rows))
    if not cases:
        return
    cols = min(3, len(cases))
    nrows = math.ceil(len(cases) / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(6.2 * cols, 4.4 * nrows), squeeze=False)
    for ax in axes.flat[len(cases):]:
        ax.axis("off")
    for ax, (c, rows) in zip(axes.flat, cases):
        default = next((r for r in rows if r["variant"] == "default"), None)
        base = max(default["error"][part]["rmse"], 1e-12) if default else None
        for r in rows:
            x, y = r["frame_ms"], max(r["error"][part]["rmse"], 1e-12)
            peer = r["renderer"] == "llvmpipe"
            ax.scatter([x], [y], marker="s" if peer else "o", s=36 if r["pareto"] else 18,
                       color="tab:red" if peer else ("tab:blue" if r["pareto"] else "tab:gray"), zorder=3)
            # Labels only where they tell something: the front, the default, the
            # peer, and variants whose error differs from the default's; the
            # rest (same error, slower) are unlabelled grey dots (results.md names them).
            distinct = base is None or abs(y - base) > 0.05 * base
            if r["pareto"] or peer or r["variant"] == "default" or distinct:
                ax.annotate(r["variant"], (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
        front = sorted((r["frame_ms"], max(r["error"][part]["rmse"], 1e-12)) for r in rows if r["pareto"])
        if len(front) > 1 and part == "all":
            ax.step([p[0] for p in front], [p[1] for p in front], where="post", color="tab:blue", lw=1, zorder=2)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(f"{c['name']} ({c['triangles']} tris, {c['width']}x{c['height']})", fontsize=9)
        ax.set_xlabel("warm frame ms (median)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.25)
    fig.suptitle(f"time against error ({label}); {res['machine']}\n"
                 "blue: Pareto front (on RMSE over all pixels), red square: llvmpipe, "
                 "grey: same error as the default, slower", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.7 / fig.get_figheight()))
    fig.savefig(out, dpi=110)
    plt.close(fig)


def scaling(res, out):
    series = [("triangles", "triangles", lambda c: c["triangles"]),
              ("pixels", "pixels", lambda c: c["width"] * c["height"])]
    present = [s for s in series if any(c["series"] == s[0] for c in res["cases"])]
    if not present:
        return
    fig, axes = plt.subplots(1, len(present), figsize=(6.2 * len(present), 4.4), squeeze=False)
    for ax, (name, label, xof) in zip(axes.flat, present):
        cases = [c for c in res["cases"] if c["series"] == name]
        for renderer, color in (("clshade", "tab:blue"), ("llvmpipe", "tab:red")):
            pts = []
            for c in cases:
                for r in res["rows"]:
                    if r["case"] == c["name"] and r["renderer"] == renderer and "failure" not in r and \
                            (r["variant"] == "default" or renderer == "llvmpipe"):
                        pts.append((xof(c), r["frame_ms"]))
            if pts:
                pts.sort()
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=color, label=renderer)
        for f in res.get("fits", []):
            if f["series"] == name:
                xs = sorted(xof(c) for c in cases)
                ax.plot(xs, [f["intercept_ms"] + f["slope_ms"] * x for x in xs], "--", color="tab:blue", lw=1,
                        label=f"fit: {f['intercept_ms']:.1f} ms + {f['slope_ms'] * 1e6:.2f} ms/M (R²={f['r2']:.3f})")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("warm frame ms (median)")
        ax.set_title(f"cost against {label}", fontsize=10)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def peer(res, out):
    pairs = []
    for c in res["cases"]:
        ours = [r for r in res["rows"] if r["case"] == c["name"] and r["variant"] == "default" and "failure" not in r]
        theirs = [r for r in res["rows"] if r["case"] == c["name"] and r["renderer"] == "llvmpipe" and "failure" not in r]
        if ours and theirs:
            pairs.append((c["name"], theirs[0]["frame_ms"] / ours[0]["frame_ms"]))
    if not pairs:
        return
    fig, ax = plt.subplots(figsize=(8, 0.28 * len(pairs) + 1.2))
    names = [p[0] for p in pairs][::-1]
    ratios = [p[1] for p in pairs][::-1]
    ax.barh(names, ratios, color=["tab:blue" if r >= 1 else "tab:red" for r in ratios])
    ax.axvline(1, color="black", lw=0.8)
    ax.set_xlabel("llvmpipe frame time / clshade frame time (> 1: clshade faster)")
    ax.tick_params(axis="y", labelsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = Path(sys.argv[1])
    res = json.loads((d / "results.json").read_text())
    time_vs_error(res, d / "time_vs_error.png", "all", "RMSE, all pixels")
    time_vs_error(res, d / "time_vs_smooth_error.png", "smooth", "RMSE away from discontinuities")
    scaling(res, d / "scaling.png")
    peer(res, d / "peer.png")
    print(f"plots in {d}: time_vs_error.png time_vs_smooth_error.png scaling.png peer.png")


if __name__ == "__main__":
    main()
