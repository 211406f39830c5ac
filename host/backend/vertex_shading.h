// Per-vertex shading (the mesh tool): the illumination equation (SPEC §2) at
// every vertex of a mesh, the way Gouraud shading (SPEC §3) evaluates it,
// then depth cueing at the vertex's view distance; unmapped linear colours.
// V points from the vertex to the camera's eye (constant for an
// orthographic camera); each vertex is lit on the side its normal faces.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <glm/glm.hpp>

#include "scene/scene.h"

namespace clshade {

// What lights the vertices: scene.lights, ambient, depth_cue, camera (the
// viewpoint) and image (mapping and encoding; the size only matters for a
// preview). scene.objects and scene.materials are not used.
struct ShadingSetup {
  Scene scene;
  Material material;
};

// Vertices go through a backend this many at a time.
constexpr size_t kChunkVertices = size_t(1) << 18;

// The vertices, read one at a time (a backend streams them in chunks, so
// memory does not grow with the mesh).
class VertexSource {
 public:
  virtual ~VertexSource() = default;
  virtual size_t size() const = 0;
  virtual glm::dvec3 position(size_t v) const = 0;
  virtual glm::dvec3 normal(size_t v) const = 0;  // unit
  // Bit k: the vertex is in shadow for the k-th shadowed light of the
  // setup's scene (S_L = 0, SPEC §7); found by the caller.
  virtual uint64_t shadow(size_t) const { return 0; }
};

struct VertexShadingInfo {
  std::string variant;
  double build_ms = 0;        // program build or cache fetch (0 on the host)
  double kernel_ms = 0;       // device profiling, summed over chunks
  double shade_ms = 0;        // everything after the build
  std::string program_cache;  // "memory", "disk", "driver" or "built"; empty on the host
};

}  // namespace clshade
