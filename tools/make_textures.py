#!/usr/bin/env python3
"""Writes the textures the project ships (scenes/textures/), made by the
project and dedicated to the public domain (CC0 1.0; see
scenes/textures/README.md). Python's standard library only: a tiny PNG
writer (zlib + CRC-32). Deterministic: the same bytes on every run.

    tools/make_textures.py            # rewrites scenes/textures/*.png

bumps.png, 64 x 64, 8-bit grey: a height map for displacement and bump
  mapping, h = s(i) * s(r) with s(x) = 1/2 - cos(2 pi k (x + 1/2) / 64) / 2,
  8 bumps across (k = 8) and 4 up (k = 4): periodic in both directions, so a
  sphere's uv seam shows no step with "wrap": "repeat".
checker.png, 256 x 256, 8-bit sRGB RGB: 8 x 8 squares of 32 texels over a
  colour gradient (red grows to the right, green upwards, blue 0.5 in code
  values); dark squares at a quarter of the code. Shows orientation (v up),
  the MIP map's blur and perspective distortion.
world.png, 256 x 128, 8-bit sRGB RGB: a made-up "world map" for spherical
  mapping: oceans and continents from a few sines, ice caps, and a dark
  meridian at u = 0 and u = 1/2 so the atan2 seam and the orientation show.
bricks.png, 128 x 128, 8-bit grey: a brick height map (32 x 16 bricks, every
  other row shifted by half a brick, 2-texel mortar at 0, bricks at 1 with a
  2-texel bevel), periodic, for bump mapping beside displacement.
ramp16.png, 64 x 64, 16-bit grey (linear by SPEC section 5's default): code
  round(65535 i / 63) in column i, the same in every row.
odd5x3.png, 5 x 3, 8-bit RGB: texel (i, r), r counted from the bottom row,
  is (60 i, 120 r, 200): odd sizes and row order for tests.
"""
import math
import os
import struct
import zlib


def png(width, height, rows, channels, bits=8):
    """rows: top row first, each a list of width * channels samples."""
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)
    colour_type = {1: 0, 3: 2}[channels]  # grey, RGB
    pack = bytes if bits == 8 else (lambda row: struct.pack(">%dH" % len(row), *row))
    for row in rows:
        assert len(row) == width * channels and all(0 <= v < (1 << bits) for v in row)
    assert len(rows) == height
    raw = b"".join(b"\x00" + pack(row) for row in rows)  # filter type 0 per row
    ihdr = struct.pack(">IIBBBBB", width, height, bits, colour_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9))
            + chunk(b"IEND", b""))


def bumps(size=64):
    def s(x, k):
        return 0.5 - 0.5 * math.cos(2 * math.pi * k * (x + 0.5) / size)
    # Row index from the top; the pattern is symmetric, so v up or down is the same.
    return [[round(255 * s(i, 8) * s(r, 4)) for i in range(size)] for r in range(size)]


def checker(size=256, square=32):
    rows = []
    for row in range(size):
        up = size - 1 - row  # rows counted from the bottom: green grows upwards
        out = []
        for i in range(size):
            dark = ((i // square) + (up // square)) % 2 == 1
            rgb = (40 + (215 * i) // (size - 1), 40 + (215 * up) // (size - 1), 128)
            out += [c // 4 if dark else c for c in rgb]
        rows.append(out)
    return rows


def world(width=256, height=128):
    rows = []
    for row in range(height):
        v = 1 - (row + 0.5) / height  # v up
        lat = math.pi * (v - 0.5)
        out = []
        for i in range(width):
            u = (i + 0.5) / width
            lon = 2 * math.pi * u
            land = (math.sin(3 * lon + 1.0) * math.cos(2 * lat) + 0.6 * math.sin(5 * lon - 2 * lat + 0.5)
                    + 0.4 * math.cos(7 * lon + 3 * lat))
            if abs(lat) > 1.3:
                rgb = (235, 240, 245)  # ice
            elif land > 0.55:
                g = 110 + int(60 * math.cos(lat))
                rgb = (120, g, 60) if land < 1.1 else (150, 120, 80)  # lowland, highland
            else:
                rgb = (20, 60 + int(50 * math.cos(lat)), 120 + int(60 * math.cos(lat)))  # ocean
            if i in (0, width // 2):
                rgb = (10, 10, 10)  # the meridians at u = 0 and u = 1/2
            out += list(rgb)
        rows.append(out)
    return rows


def bricks(size=128, brick_w=32, brick_h=16, mortar=2, bevel=2):
    rows = []
    for row in range(size):
        course = row // brick_h
        y = row % brick_h
        out = []
        for i in range(size):
            x = (i + (brick_w // 2 if course % 2 else 0)) % brick_w
            d = min(x, brick_w - 1 - x, y, brick_h - 1 - y)  # texels to the brick's edge
            if d < mortar // 2:
                h = 0
            else:
                h = min(1.0, (d - mortar // 2 + 1) / (bevel + 1))
            out.append(round(255 * h))
        rows.append(out)
    return rows


def ramp16(size=64):
    return [[round(65535 * i / (size - 1)) for i in range(size)] for _ in range(size)]


def odd5x3():
    return [sum(([60 * i, 120 * r, 200] for i in range(5)), []) for r in (2, 1, 0)]  # top row first


def main():
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "textures")
    os.makedirs(out, exist_ok=True)
    files = {
        "bumps.png": png(64, 64, bumps(), 1),
        "checker.png": png(256, 256, checker(), 3),
        "world.png": png(256, 128, world(), 3),
        "bricks.png": png(128, 128, bricks(), 1),
        "ramp16.png": png(64, 64, ramp16(), 1, bits=16),
        "odd5x3.png": png(5, 3, odd5x3(), 3),
    }
    for name, data in files.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
