// kernels/shadow_raycast.cl: the "raycast" shadow method's per-pixel mask
// bits, from a BVH of the casting triangles built on the host once per scene.
#pragma once
#include <cstdint>

#include "opencl/passes/pass.h"
#include "opencl/raster_stream.h"
#include "opencl/shadow_bvh.h"

namespace clshade::cl_runtime {

// What the pass reads besides the frame: the BVH (uploaded once), the lights
// whose shadow_method is raycast, their mask bits, ε. Built by the renderer
// when Features::casts_shadow_rays().
struct DeviceShadowRays {
  ShadowBvh bvh;  // host copy: the tests check it, build_ms is its cost
  cl::Buffer nodes, casters;
  uint32_t node_count = 0;
  // One launch per 32-bit shadow plane that has raycast lights
  // (shadow_planes.h): its lights (indices into the scene's), and the
  // plane's bits the launch replaces — every one but the volume lights'
  // (with 32 or fewer shadowed lights the same word as replacing only the
  // raycast lights' bits, since no other bit is ever set).
  struct Plane {
    int word = 0;  // 0: bits 0-31, 1: bits 32-63
    cl::Buffer lights;
    uint32_t light_count = 0;
    uint32_t replaced = 0;
  };
  std::vector<Plane> planes;
  std::vector<uint32_t> light_indices;  // the raycast lights, in the scene's lights
  float epsilon = 0;  // SPEC §7's 1e-6·D

  DeviceShadowRays(cl::Context& context, const Scene& scene, const SceneGeometry& geometry,
                   const Features& features, const ShadowBvhOptions& options = {});
};

// The kernels measured against each other (docs/performance.md, "Shadows:
// ray casting"): 8 pixels of a row per work-item, their rays walking the
// tree together in float8 lanes (the render program's); and, in a program
// built with SHADOW_RAYCAST_VARIANTS, one pixel per work-item (left child
// first or nearer child first) or 16 pixels per work-item.
enum class ShadowTraversal { LeftFirst, NearerFirst, Packet8, Packet16 };

// "shadow_raycast": vis, positions, triangles, setup, lights, frame and the
// BVH → shadow_mask (this pass's bits replaced, a volume pass's kept).
// Runs after raster (and any shadow-volume pass), before shade.
class ShadowRaycastPass : public ScenePass {
 public:
  // Not in a coverage-count frame (a raster test's): vis holds no keys there.
  static bool enabled(const Features& f) { return f.casts_shadow_rays() && !f.options.coverage_count; }
  ShadowRaycastPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers,
                    const RasterStream& stream, const DeviceShadowRays& rays,
                    ShadowTraversal traversal = ShadowTraversal::Packet8);
  void enqueue(FrameContext& frame) override;

 private:
  const unsigned pixels_per_item_;
  const RasterStream& stream_;
  const DeviceShadowRays& rays_;
};

}  // namespace clshade::cl_runtime
