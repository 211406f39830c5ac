#!/usr/bin/env python3
"""Rewrites a binary little-endian triangle PLY (float x y z; uchar/int lists of
three) in another order, to measure what the order of a mesh costs the passes
(docs/performance.md, "Vertex order"):

  first-use     faces as they are, vertices renumbered by first use in face order
  morton-faces  faces sorted by the Morton code of their centroid (10 bits an
                axis), then vertices by first use: changes the triangle order,
                so SPEC §1's ties, and is a measurement only

It prints how far apart consecutive corners' vertex ids are before and after.
Needs numpy (e.g. /work/data/o3d-venv/bin/python).

  mesh_order_probe.py first-use|morton-faces IN.ply OUT.ply
"""
import sys

import numpy as np


def morton(c):
    lo, hi = c.min(0), c.max(0)
    q = ((c - lo) / max((hi - lo).max(), 1e-30) * 1023).astype(np.uint64)

    def spread(x):
        x = x & np.uint64(0x3FF)
        for shift, mask in ((16, 0x030000FF), (8, 0x0300F00F), (4, 0x030C30C3), (2, 0x09249249)):
            x = (x | (x << np.uint64(shift))) & np.uint64(mask)
        return x

    return spread(q[:, 0]) | (spread(q[:, 1]) << np.uint64(1)) | (spread(q[:, 2]) << np.uint64(2))


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("first-use", "morton-faces"):
        sys.exit(__doc__)
    mode, src, dst = sys.argv[1:]
    data = open(src, "rb").read()
    end = data.find(b"end_header\n")
    if end < 0:
        sys.exit(f"{src}: no end_header line")
    end += len(b"end_header\n")
    header = data[:end].decode("ascii")
    expected = ["format binary_little_endian 1.0", "property float x", "property float y", "property float z",
                "property list uchar int vertex_indices"]
    if any(line not in header for line in expected) or header.count("property") != 4:
        sys.exit(f"{src}: only binary little-endian PLYs with float x y z and uchar/int face lists are handled")
    nv = int(header.split("element vertex ")[1].split()[0])
    nf = int(header.split("element face ")[1].split()[0])
    face_t = np.dtype([("n", "u1"), ("i", "<i4", 3)])
    if len(data) != end + 12 * nv + face_t.itemsize * nf:
        sys.exit(f"{src}: size does not match {nv} vertices and {nf} triangles")
    verts = np.frombuffer(data, "<f4", 3 * nv, end).reshape(nv, 3)
    faces = np.frombuffer(data, face_t, nf, end + 12 * nv)
    if not (faces["n"] == 3).all():
        sys.exit(f"{src}: a face is not a triangle")
    fi = faces["i"]
    if mode == "morton-faces":
        fi = fi[np.argsort(morton(verts[fi].mean(axis=1)), kind="stable")]
    corners = fi.reshape(-1)
    used, first = np.unique(corners, return_index=True)
    order = used[np.argsort(first)]  # old ids in first-use order
    new_of_old = np.full(nv, -1, np.int64)
    new_of_old[order] = np.arange(len(order))
    before = np.abs(np.diff(faces["i"].reshape(-1).astype(np.int64)))
    after = np.abs(np.diff(new_of_old[corners]))
    print(f"{nv} vertices ({nv - len(order)} unused, dropped), {nf} triangles; |id step| between consecutive "
          f"corners: median {np.median(before):.0f} -> {np.median(after):.0f}, mean {before.mean():.0f} -> {after.mean():.0f}")
    out = np.empty(nf, face_t)
    out["n"] = 3
    out["i"] = new_of_old[fi]
    header = header.replace(f"element vertex {nv}\n", f"element vertex {len(order)}\n")
    with open(dst, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(verts[order].astype("<f4").tobytes())
        f.write(out.tobytes())


if __name__ == "__main__":
    main()
