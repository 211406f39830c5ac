#include "opencl/passes/shadow_raycast.h"

#include "opencl/device_scene.h"

namespace clshade::cl_runtime {

namespace {

const char* kernel_name(ShadowTraversal t) {
  switch (t) {
    case ShadowTraversal::LeftFirst: return "shadow_raycast";
    case ShadowTraversal::NearerFirst: return "shadow_raycast_ordered";
    case ShadowTraversal::Packet8: return "shadow_raycast_x8";
    case ShadowTraversal::Packet16: break;
  }
  return "shadow_raycast_x16";
}

}  // namespace

DeviceShadowRays::DeviceShadowRays(cl::Context& context, const Scene& scene, const SceneGeometry& geometry,
                                   const Features& features, const ShadowBvhOptions& options)
    : bvh(build_shadow_bvh(scene, geometry, options)) {
  std::vector<uint32_t> plane_lights[2];
  uint32_t volume_bits[2] = {0, 0};
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const unsigned flags = features.uses.light_flags[i];
    if (!(flags & CLS_LF_SHADOW)) continue;
    const unsigned bit = CLS_LIGHT_SHADOW_BIT(flags);
    if (scene.lights[i].shadow_method != ShadowMethod::Raycast) {
      volume_bits[bit / 32] |= 1u << (bit % 32);
      continue;
    }
    plane_lights[bit / 32].push_back(uint32_t(i));
    light_indices.push_back(uint32_t(i));
  }
  for (int w = 0; w < 2; ++w)
    if (!plane_lights[w].empty())
      planes.push_back({w, upload(context, plane_lights[w]), uint32_t(plane_lights[w].size()), ~volume_bits[w]});
  nodes = upload(context, bvh.nodes);
  casters = upload(context, bvh.triangles);
  node_count = uint32_t(bvh.nodes.size());
  epsilon = float(shadow_epsilon(geometry));
}

ShadowRaycastPass::ShadowRaycastPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers,
                                     const RasterStream& stream, const DeviceShadowRays& rays,
                                     ShadowTraversal traversal)
    : ScenePass(program, kernel_name(traversal), scene, buffers),
      pixels_per_item_(traversal == ShadowTraversal::Packet8 ? 8 : traversal == ShadowTraversal::Packet16 ? 16 : 1),
      stream_(stream),
      rays_(rays) {}

void ShadowRaycastPass::enqueue(FrameContext& frame) {
  const DeviceScene& s = scene_;
  const DeviceShadowRays& r = rays_;
  const unsigned n = pixels_per_item_;  // of a row
  for (const DeviceShadowRays::Plane& plane : r.planes) {  // the kernel writes bit k as bit k mod 32 of its plane
    set_args(kernel_, buffers_.vis, s.positions, s.triangles_buffer, stream_.setup(), s.lights, s.frame, r.nodes,
             r.node_count, r.casters, plane.lights, plane.light_count, plane.replaced, r.epsilon,
             buffers_.shadow_plane(32 * plane.word));
    // one report entry per launch (medians of one name would mix the planes)
    frame.launch(plane.word ? "shadow_raycast_hi" : "shadow_raycast", kernel_, size_t((s.width + n - 1) / n) * s.height);
  }
  for (uint32_t light : r.light_indices) {  // for the render report
    ShadowStats st;
    st.light = int(light);
    st.method = "raycast";
    st.bvh_build_ms = r.bvh.build_ms;
    frame.frame.shadows.push_back(st);
  }
}

}  // namespace clshade::cl_runtime
