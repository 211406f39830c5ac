// The vertices the mesh tool (`clshade mesh`) lights and writes: one normal
// per vertex, where SPEC §4 gives one per face corner.
//
// Output vertex v < mesh_vertices is the mesh's vertex v, in the mesh's order
// (the file's order; for STL, OpenMesh's merged vertices; then the loader's
// copies for split non-manifold faces, geometry/mesh_loader.h). A vertex whose corners get
// different normals — a crease angle below 180, or the zero-sum fallback to
// face normals at a vertex between opposite faces — is split: the vertex
// keeps the normal of its corner in the lowest-numbered face, and each
// further distinct normal (compared exactly) becomes a copy, appended after
// all the mesh's vertices in the order the faces first use them. The faces
// written then use the copies, so a viewer shows the crease.
//
// A vertex on no face of non-zero area (an isolated vertex, or one only on
// zero-area faces) has no normal: it holds (0, 0, 0), which the equation
// lights with the ambient term alone (N·L = 0). Corners of zero-area faces
// use their vertex itself.
#pragma once
#include <cstdint>
#include <vector>
#include <glm/glm.hpp>
#include "geometry/mesh_loader.h"
#include "scene/scene.h"

namespace clshade {

struct VertexLayout {
  size_t mesh_vertices = 0;              // output vertices [0, mesh_vertices) are the mesh's own
  std::vector<uint32_t> copy_of;         // output vertex mesh_vertices + k copies mesh vertex copy_of[k]
  std::vector<glm::dvec3> normals;       // per output vertex: unit, or 0 for an unlit vertex
  std::vector<uint32_t> corner_vertex;   // per halfedge with a face: the output vertex of that corner
  size_t split_vertices = 0;             // mesh vertices that got at least one copy
  size_t unlit_vertices = 0;             // vertices without a normal
  size_t zero_area_faces = 0;            // faces that light no vertex (geometry/polygon.h's test)

  size_t size() const { return normals.size(); }
  // The mesh vertex whose position output vertex v has.
  uint32_t source(size_t v) const { return v < mesh_vertices ? uint32_t(v) : copy_of[v - mesh_vertices]; }
};

// Computes the corner normals (geometry/normals.h) and lays the vertices out as
// above. Throws InputError like corner_normals (normals from a file without
// them).
VertexLayout build_vertex_layout(const LoadedMesh& mesh, const NormalOptions& options);

}  // namespace clshade
