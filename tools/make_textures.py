#!/usr/bin/env python3
"""Writes the textures the project ships (scenes/textures/), made by the
project and under its own licence. Python's standard library only: a tiny PNG
writer (zlib + CRC-32), 8-bit greyscale.

    tools/make_textures.py            # rewrites scenes/textures/*.png

bumps.png, 64 x 64: a height map for displacement (and later bump mapping),
h = s(i) * s(r) with s(x) = 1/2 - cos(2 pi k (x + 1/2) / 64) / 2, 8 bumps
across (k = 8) and 4 up (k = 4): periodic in both directions, so a sphere's
uv seam shows no step with "wrap": "repeat".
"""
import math
import os
import struct
import zlib


def png_grey8(width, height, rows):
    """rows: top row first, each a list of width values in 0..255."""
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + bytes(row) for row in rows)  # filter type 0 per row
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)  # 8-bit greyscale
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9))
            + chunk(b"IEND", b""))


def bumps(size=64):
    def s(x, k):
        return 0.5 - 0.5 * math.cos(2 * math.pi * k * (x + 0.5) / size)
    # Row index from the top; the pattern is symmetric, so v up or down is the same.
    return [[round(255 * s(i, 8) * s(r, 4)) for i in range(size)] for r in range(size)]


def main():
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "textures")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "bumps.png"), "wb") as f:
        f.write(png_grey8(64, 64, bumps()))


if __name__ == "__main__":
    main()
