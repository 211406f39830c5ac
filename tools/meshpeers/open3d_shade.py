#!/usr/bin/env python3
"""The mesh tool's job done with Open3D and numpy, for tools/bench_mesh_peers.sh.

Reads a mesh, computes vertex normals (Open3D's compute_vertex_normals: the
sum of each incident triangle's unnormalised normal, i.e. area weighting),
lights every vertex with the illumination equation clshade's mesh tool uses
by default (docs/meshtool.md: one white directional light over the viewer's
left shoulder, ambient 1, ka 0.1, kd 0.7, ks 0.3, n 20, Phong specular, V
toward the eye, clamped, 8-bit), and writes binary PLY with vertex colours.
Prints one line of stage times in ms, as `clshade mesh` does.

  open3d_shade.py IN.ply OUT.ply
"""
import sys
import time

import numpy as np
import open3d as o3d


def default_view(lo, hi):
    """clshade's default_setup (host/app/meshtool/tool.cpp): eye and light."""
    centre = 0.5 * (lo + hi)
    radius = 0.5 * np.linalg.norm(hi - lo)
    if not (radius > 0 and np.isfinite(radius)):
        radius = 1.0
    fovy = np.radians(40.0)
    toward_eye = np.array([0.0, 0.25, 1.0])
    toward_eye /= np.linalg.norm(toward_eye)
    distance = 1.05 * radius / np.sin(fovy / 2)
    eye = centre + distance * toward_eye
    forward = -toward_eye
    right = np.cross(forward, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    to_light = -0.5 * right + 0.6 * up + toward_eye  # L = −direction
    return eye, to_light / np.linalg.norm(to_light)


def main():
    src, dst = sys.argv[1], sys.argv[2]
    t0 = time.perf_counter()
    mesh = o3d.io.read_triangle_mesh(src)
    t1 = time.perf_counter()
    mesh.compute_vertex_normals()
    t2 = time.perf_counter()
    p = np.asarray(mesh.vertices)
    n = np.asarray(mesh.vertex_normals)
    eye, L = default_view(p.min(axis=0), p.max(axis=0))
    V = eye - p
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    ndotl = n @ L
    R = 2.0 * ndotl[:, None] * n - L
    rdotv = np.maximum(np.einsum("ij,ij->i", R, V), 0.0)
    spec = np.where(ndotl > 0, 0.3 * rdotv ** 20, 0.0)
    I = 0.1 + 0.7 * np.maximum(ndotl, 0.0) + spec
    colours = np.repeat(np.clip(I, 0.0, 1.0)[:, None], 3, axis=1)
    mesh.vertex_colors = o3d.utility.Vector3dVector(colours)
    t3 = time.perf_counter()
    o3d.io.write_triangle_mesh(dst, mesh, write_ascii=False, write_vertex_normals=False)
    t4 = time.perf_counter()
    ms = lambda a, b: 1e3 * (b - a)
    print(f"open3d load {ms(t0, t1):.1f} ms, normals {ms(t1, t2):.1f} ms, light {ms(t2, t3):.1f} ms, "
          f"write {ms(t3, t4):.1f} ms; total {ms(t0, t4):.1f} ms; {len(p)} vertices")


if __name__ == "__main__":
    main()
