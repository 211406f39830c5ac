// S_L at the mesh tool's vertices (SPEC §7): the mesh casts shadows on
// itself, and each vertex of the layout is tested against every shadowed
// light of the scene with the exact definition, the reference's ray test
// (reference/shadow_rays.h), so both backends light the same mask.
#pragma once
#include <cstdint>
#include <vector>

#include "app/meshtool/vertex_layout.h"
#include "geometry/mesh_loader.h"
#include "scene/scene.h"

namespace clshade {

// Per output vertex of `layout`, bit k set where the vertex is in shadow for
// the k-th shadowed light of `scene` (its lights; objects are not used):
// the mesh's faces, triangulated as SPEC §3 says (zero-area faces left out),
// are the casting triangles. Empty when no light casts shadows.
std::vector<uint64_t> vertex_shadow_masks(const Scene& scene, const PolyMesh& mesh, const VertexLayout& layout);

}  // namespace clshade
