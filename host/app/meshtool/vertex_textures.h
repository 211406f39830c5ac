// Baking a material's Od texture or solid texture into the mesh tool's
// vertex colours (SPEC §5, §6; issue 9 item 8).
//
// Od per output vertex of the layout (app/meshtool/vertex_layout.h):
// - an Od texture: OpenGL's bilinear rule on level 0 (image/texel_sampler.h)
//   at the vertex's final (u, v) — for "mapping": "uv" the mesh's own
//   coordinates of the vertex's corner in the lowest-numbered face (a
//   vertex with several uv, on a seam, takes that one); for a computed
//   mapping the mapping at the vertex's position (the mesh's own space is
//   the object space) on the box of the vertices the tool lights; then
//   scale_uv and offset;
// - a solid texture: its colour at the vertex's position (the reference's
//   Perlin noise and patterns, reference/solid_noise.h).
//
// The equation is affine in Od at a vertex (Gouraud's I = Od ⊙ D + Sp, and
// depth cueing mixes linearly), so the tool lights every vertex twice, with
// Od = 1 and Od = 0, and combines: I = Od ⊙ (I₁ − I₀) + I₀. Both backends go
// through the same combination, so --check compares like with like.
#pragma once
#include <string>
#include <vector>
#include <glm/glm.hpp>

#include "app/meshtool/vertex_layout.h"
#include "geometry/mesh_loader.h"
#include "scene/scene.h"

namespace clshade {

// The material's Od varies over the surface: an Od texture or a solid texture.
bool bakes_od(const Material& m);
// Its Od texture maps with the mesh's own coordinates (they must be kept).
bool bakes_mesh_uv(const Material& m);

// Od at every output vertex (above). Throws InputError naming scene_path and
// the material's key: a "uv" mapping on a mesh without texture coordinates,
// a computed mapping on a box of zero extent where it divides, or an
// unreadable texture file.
std::vector<glm::dvec3> baked_od(const Material& m, const LoadedMesh& mesh, const VertexLayout& layout,
                                 const std::string& scene_path);

// I = Od ⊙ (lit_white − lit_black) + lit_black, per vertex.
std::vector<glm::vec3> combine_baked(const std::vector<glm::dvec3>& od, const std::vector<glm::vec3>& lit_white,
                                     const std::vector<glm::vec3>& lit_black);

}  // namespace clshade
