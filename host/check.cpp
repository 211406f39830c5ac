#include "check.h"

#include <chrono>
#include <cstdlib>

#include "opencl/opencl_renderer.h"

namespace clshade {

CheckResult check_scene(cl_runtime::Runtime& rt, const Scene& scene, const SceneGeometry& geometry,
                        const cl_runtime::KernelOptions& options) {
  using Clock = std::chrono::steady_clock;
  CheckResult r;
  auto t0 = Clock::now();
  r.reference = render_reference(scene, geometry);
  r.reference_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  OpenCLRenderer renderer(rt, scene, geometry, options);
  renderer.prepare(FrameOutput::Linear);
  t0 = Clock::now();
  r.kernel = renderer.render(FrameOutput::Linear);
  r.kernel_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  r.variant = renderer.variant();
  DiscontinuityInputs in;
  in.width = scene.image.width;
  in.height = scene.image.height;
  in.triangle = &r.reference.triangle;
  in.region = &r.reference.region;
  for (const auto& t : geometry.triangles) {
    in.triangle_object.push_back(t.object);
    in.triangle_polygon.push_back(t.polygon);
    in.triangle_vertices.push_back(t.v);
  }
  for (const auto& obj : scene.objects) in.object_flat.push_back(obj.shading == Shading::Flat);
  r.mask = discontinuity_mask(in);
  r.comparison = compare_images(r.kernel.linear, r.reference.frame.linear, scene.image, r.mask);
  const auto k8 = encode_8bit(apply_mapping(r.kernel.linear, scene.image.mapping), scene.image.encoding);
  const auto r8 = encode_8bit(apply_mapping(r.reference.frame.linear, scene.image.mapping), scene.image.encoding);
  for (size_t i = 0; i < k8.size(); ++i)
    if (!r.mask[i / 3]) r.worst_smooth_8bit = std::max(r.worst_smooth_8bit, std::abs(int(k8[i]) - int(r8[i])));
  return r;
}

}  // namespace clshade
