#!/usr/bin/env python3
"""Writes the meshes of scenes/details_house.json (SPEC §6, the chapter's
house with detail polygons) into meshes/: the house (walls with gable ends
and a roof, no floor) and its detail polygons, each in the house's own
object space and in the plane of one of its walls; and the paths on the
ground (in the ground plane's object space, y = 0). Made by the project,
under the project's licence; Python's standard library only. Rerun it to
regenerate them.

Every polygon is written counter-clockwise seen from outside the house (from
+y for the ground), which the script checks with Newell's normal."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "meshes")

# The house: x in [-2, 2], z in [-1.5, 1.5], walls 2.5 high, ridge along z at
# x = 0, y = 3.6 (the gable ends are the front and back walls).
W, D, H, RIDGE = 2.0, 1.5, 2.5, 3.6


def newell(poly):
    n = [0.0, 0.0, 0.0]
    for i, p in enumerate(poly):
        q = poly[(i + 1) % len(poly)]
        n[0] += (p[1] - q[1]) * (p[2] + q[2])
        n[1] += (p[2] - q[2]) * (p[0] + q[0])
        n[2] += (p[0] - q[0]) * (p[1] + q[1])
    return n


def facing(poly, outward):
    """poly, reversed if its normal does not point along `outward`."""
    n = newell(poly)
    return poly if sum(a * b for a, b in zip(n, outward)) > 0 else poly[::-1]


def front(x, y):  # a point of the front wall (z = +D), seen from +z
    return (x, y, D)


def side(zz, y):  # a point of the right wall (x = +W), seen from +x: "right" is −z
    return (W, y, -zz)


def rect(to3, x0, x1, y0, y1):
    return [to3(x0, y0), to3(x1, y0), to3(x1, y1), to3(x0, y1)]


def letter_c(x, y, w, h, s):
    return [(x, y), (x + w, y), (x + w, y + s), (x + s, y + s), (x + s, y + h - s), (x + w, y + h - s),
            (x + w, y + h), (x, y + h)]


def letter_l(x, y, w, h, s):
    return [(x, y), (x + w, y), (x + w, y + s), (x + s, y + s), (x + s, y + h), (x, y + h)]


def letter_s(x, y, w, h, s):
    m0, m1 = (h - s) / 2, (h + s) / 2
    return [(x, y), (x + w, y), (x + w, y + m1), (x + s, y + m1), (x + s, y + h - s), (x + w, y + h - s),
            (x + w, y + h), (x, y + h), (x, y + m0), (x + w - s, y + m0), (x + w - s, y + s), (x, y + s)]


def house():
    walls = [
        ([(-W, 0, D), (W, 0, D), (W, H, D), (0, RIDGE, D), (-W, H, D)], (0, 0, 1)),   # front, a pentagon
        ([(-W, 0, -D), (W, 0, -D), (W, H, -D), (0, RIDGE, -D), (-W, H, -D)], (0, 0, -1)),
        ([(W, 0, D), (W, 0, -D), (W, H, -D), (W, H, D)], (1, 0, 0)),
        ([(-W, 0, D), (-W, 0, -D), (-W, H, -D), (-W, H, D)], (-1, 0, 0)),
        ([(W, H, D), (W, H, -D), (0, RIDGE, -D), (0, RIDGE, D)], (1, 1, 0)),         # roof slopes
        ([(-W, H, D), (-W, H, -D), (0, RIDGE, -D), (0, RIDGE, D)], (-1, 1, 0)),
    ]
    return [facing(p, o) for p, o in walls]


# Windows: two on the front wall, two on the right wall.
FRONT_WINDOWS = [(-1.6, -0.7, 1.0, 1.9), (0.7, 1.6, 1.0, 1.9)]
SIDE_WINDOWS = [(-1.1, -0.3, 1.0, 1.8), (0.3, 1.1, 1.0, 1.8)]
INSET = 0.08


def on_walls(windows, to3, grow):
    out = (0, 0, 1) if to3 is front else (1, 0, 0)
    return [facing(rect(to3, x0 - grow, x1 + grow, y0 - grow, y1 + grow), out) for x0, x1, y0, y1 in windows]


def frames():
    return on_walls(FRONT_WINDOWS, front, 0) + on_walls(SIDE_WINDOWS, side, 0)


def glass():
    return on_walls(FRONT_WINDOWS, front, -INSET) + on_walls(SIDE_WINDOWS, side, -INSET)


def mullions():
    """A cross in each front window, over its glass: the later detail wins."""
    out = []
    for x0, x1, y0, y1 in FRONT_WINDOWS:
        xm, ym, t = (x0 + x1) / 2, (y0 + y1) / 2, 0.03
        out.append(facing(rect(front, xm - t, xm + t, y0, y1), (0, 0, 1)))
        out.append(facing(rect(front, x0, x1, ym - t, ym + t), (0, 0, 1)))
    return out


def door():
    return [facing(rect(front, -0.35, 0.35, 0.0, 1.6), (0, 0, 1))]


def letters():
    """"CLS" in the front gable, concave polygons (ear-clipped)."""
    w, h, s, gap = 0.3, 0.4, 0.08, 0.1
    x = -(3 * w + 2 * gap) / 2
    y = 2.6
    out = []
    for make in (letter_c, letter_l, letter_s):
        out.append(facing([front(px, py) for px, py in make(x, y, w, h, s)], (0, 0, 1)))
        x += w + gap
    return out


def paths():
    """The path from the door and the garage's drive, on the ground (y = 0)."""
    ground = lambda x, z: (x, 0.0, z)
    return [facing([ground(-0.45, 6.0), ground(0.45, 6.0), ground(0.45, 1.5), ground(-0.45, 1.5)], (0, 1, 0)),
            facing([ground(-3.8, 6.0), ground(-2.4, 6.0), ground(-2.4, 1.9), ground(-3.8, 1.9)], (0, 1, 0))]


def roof():
    """The roof's colour as two details covering its slopes exactly."""
    return [p for p in house() if newell(p)[1] > 0]


def garage_door():
    """On the +z face (z = 0.5) of the built-in cube of side 1."""
    return [facing([(-0.4, -0.5, 0.5), (0.4, -0.5, 0.5), (0.4, 0.25, 0.5), (-0.4, 0.25, 0.5)], (0, 0, 1))]


def write(name, comment, polygons):
    """An OBJ file; corners at the same position are one vertex."""
    lines = ["# clshade: " + comment, "# Written by tools/make_house.py (made by the project, under its licence)."]
    index, faces = {}, []
    for p in polygons:
        face = []
        for v in p:
            key = tuple(round(c, 9) for c in v)
            if key not in index:
                index[key] = len(index) + 1
                lines.append("v {:.6g} {:.6g} {:.6g}".format(*key))
            face.append(index[key])
        faces.append(face)
    for face in faces:
        lines.append("f " + " ".join(map(str, face)))
    with open(os.path.join(OUT, name), "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    write("house.obj", "a house of 6 polygons: walls with gable ends (front and back pentagons) and a roof, no floor",
          house())
    write("house_roof.obj", "detail polygons: the roof's two slopes, exactly the house's own faces", roof())
    write("house_frames.obj", "detail polygons: window frames on the house's front and right walls", frames())
    write("house_glass.obj", "detail polygons: window panes inside the frames", glass())
    write("house_mullions.obj", "detail polygons: a cross over each front window's pane", mullions())
    write("house_door.obj", "detail polygon: the front door", door())
    write("house_letters.obj", "detail polygons: the letters C L S in the front gable (concave)", letters())
    write("house_paths.obj", "detail polygons: a path and a drive on the ground plane (y = 0)", paths())
    write("garage_door.obj", "detail polygon: a door on the +z face of the built-in cube of side 1", garage_door())
    return 0


if __name__ == "__main__":
    sys.exit(main())
