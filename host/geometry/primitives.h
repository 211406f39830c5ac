// Built-in meshes (SPEC §9), built as OpenMesh PolyMeshes so that their
// normals are computed like any file's (SPEC §4). Exact constructions:
//
// sphere(k) — icosphere, radius 1, centre 0, 10·4^k + 2 vertices and 20·4^k
//   triangles, no texture coordinates. Level 0: φ = (1 + √5)/2 and the
//   vertices normalise() of, in this order,
//     0 (−1, φ, 0)  1 (1, φ, 0)  2 (−1, −φ, 0)  3 (1, −φ, 0)
//     4 (0, −1, φ)  5 (0, 1, φ)  6 (0, −1, −φ)  7 (0, 1, −φ)
//     8 (φ, 0, −1)  9 (φ, 0, 1) 10 (−φ, 0, −1) 11 (−φ, 0, 1)
//   and the 20 faces, counter-clockwise seen from outside,
//     0 11 5, 0 5 1, 0 1 7, 0 7 10, 0 10 11, 1 5 9, 5 11 4, 11 10 2, 10 7 6,
//     7 1 8, 3 9 4, 3 4 2, 3 2 6, 3 6 8, 3 8 9, 4 9 5, 2 4 11, 6 2 10, 8 6 7,
//     9 8 1.
//   Each level replaces every face (a, b, c), in order, by (a, ab, ca),
//   (b, bc, ab), (c, ca, bc), (ab, bc, ca); the midpoint of an edge is
//   normalise(Pa + Pb) (p / sqrt(p·p)), made once and shared by the edge's two
//   faces, and numbered after all older vertices as the faces, in order, first
//   need it (edges ab, bc, ca of each face in turn).
//   k = 0 … 8.
//
// plane(s) — the square of side s in the plane y = 0, centred at 0, normal
//   +y: vertices 0 (−s/2, 0, s/2), 1 (s/2, 0, s/2), 2 (s/2, 0, −s/2),
//   3 (−s/2, 0, −s/2) with uv (0,0), (1,0), (1,1), (0,1): SPEC §9's
//   u = x/s + ½, v = ½ − z/s (u along +x, v along −z, the image upright seen
//   from +y); triangles (0 1 2), (0 2 3).
//
// uv_sphere(segments S ≥ 3, rings R ≥ 2) — radius 1, centre 0, axis y. A
//   point at polar angle θ from +y and longitude λ is
//   (sin θ sin λ, cos θ, sin θ cos λ): λ = 0 is +z, λ = π/2 is +x, so u grows
//   to the right seen from outside. Vertices: the north pole (0, 1, 0), then
//   rings i = 1 … R−1 (θ = πi/R) of S vertices j = 0 … S−1 (λ = 2πj/S), then
//   the south pole (0, −1, 0). Faces, counter-clockwise from outside: a fan
//   (N, ring1[j], ring1[j+1]) at the north pole, quads
//   (ring_i[j], ring_i+1[j], ring_i+1[j+1], ring_i[j+1]), a fan
//   (ring_R−1[j], S, ring_R−1[j+1]) at the south pole (indices j + 1 mod S).
//   Texture coordinates per corner: u = j/S (the seam's corners on the j = S
//   side get u = 1), v = 1 − i/R (1 at the north pole, 0 at the south); a
//   pole corner gets u = (j + ½)/S. The mesh itself is closed (the seam shares
//   vertices, so normals and silhouettes see no seam); draw geometry has
//   separate vertices on the seam because their uv differ.
//
// cube(s) — side s, centre 0: the 8 vertices (±s/2, ±s/2, ±s/2), shared, and
//   6 quads in the order +x, −x, +y, −y, +z, −z. Each quad, seen from outside
//   with its "right" r and "up" t (r × t = outward normal), has corners
//   c − r − t, c + r − t, c + r + t, c − r + t with uv (0,0), (1,0), (1,1), (0,1);
//   (r, t) is (−z, y) for +x, (z, y) for −x, (x, −z) for +y, (x, z) for −y,
//   (x, y) for +z, (−x, y) for −z. With the default smooth normals (crease
//   angle 180) the cube is shaded like a rounded box; give it a crease angle
//   below 90 for flat sides.
//
// torus(R, r, segments S ≥ 3, rings Q ≥ 3) — axis y, centre 0. Vertex (i, j),
//   i = 0 … S−1 around the axis (λ = 2πi/S), j = 0 … Q−1 around the tube
//   (β = 2πj/Q, 0 on the outer equator, growing upwards there), index i·Q + j:
//   ((R + r cos β) sin λ, r sin β, (R + r cos β) cos λ). Quads
//   ((i, j), (i+1, j), (i+1, j+1), (i, j+1)), indices mod S and Q,
//   counter-clockwise from outside; uv per corner (i/S, j/Q) with 1 on the
//   seams' far side. Requires 0 < r < R.
#pragma once
#include "geometry/mesh_loader.h"
#include "scene/scene.h"

namespace clshade {

PolyMesh make_icosphere(int subdivisions);
PolyMesh make_plane(double size);
PolyMesh make_uv_sphere(int segments, int rings);
PolyMesh make_cube(double size);
PolyMesh make_torus(double major_radius, double minor_radius, int segments, int rings);

// The primitive a scene names, with its report and attribute sources.
// Throws std::invalid_argument for an unknown kind or bad parameters.
LoadedMesh make_primitive(const Primitive& p);

// "sphere(subdivisions=3)" and the like: the report's source, and the key
// under which geometry/scene_geometry.cpp shares one mesh between objects.
std::string primitive_name(const Primitive& p);

}  // namespace clshade
