#!/usr/bin/env python3
"""The bench's textured armadillo's images (docs/performance.md, "Textures"):
a 2048x2048 colour texture with detail at every scale (32-texel checks,
5-texel stripes, a colour ramp) and a 2048x2048 height map (sums of sines),
written to build/data/ by tools/bench.sh. Made here, deterministic, CC0 like
the project's other textures; too big to commit."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from make_textures import png  # noqa: E402


def colour(size=2048):
    rows = []
    for row in range(size):
        up = size - 1 - row
        out = []
        for i in range(size):
            dark = ((i >> 5) + (up >> 5)) & 1
            stripe = ((i + up) // 5) & 1
            r = 60 + (180 * i) // (size - 1)
            g = 60 + (180 * up) // (size - 1)
            b = 200 if stripe else 90
            k = 3 if dark else 1
            out += (r // k, g // k, b // k)
        rows.append(out)
    return rows


def height(size=2048):
    rows = []
    for row in range(size):
        y = 2 * math.pi * row / size
        sy = math.sin(24 * y)
        out = []
        for i in range(size):
            x = 2 * math.pi * i / size
            v = 0.5 + 0.3 * math.sin(48 * x) * sy + 0.2 * math.sin(200 * x + 3 * y)
            out.append(max(0, min(255, round(255 * v))))
        rows.append(out)
    return rows


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "build/data"
    os.makedirs(out, exist_ok=True)
    for name, make, channels in (("bench_colour_2048.png", colour, 3), ("bench_height_2048.png", height, 1)):
        path = os.path.join(out, name)
        if os.path.exists(path):
            continue
        # A temporary name of this process's own: tests running in parallel may
        # make the same texture at once, and the last rename wins harmlessly.
        tmp = "%s.%d.tmp" % (path, os.getpid())
        with open(tmp, "wb") as f:
            f.write(png(2048, 2048, make(), channels))
        os.replace(tmp, path)
        print("wrote", path)


if __name__ == "__main__":
    main()
