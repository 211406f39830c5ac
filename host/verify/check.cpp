#include "verify/check.h"

#include <chrono>
#include <cstdlib>

#include "opencl/renderer.h"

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
  ReferenceComparison c = compare_with_reference(scene, geometry, r.reference, r.kernel.linear);
  r.comparison = c.comparison;
  r.worst_smooth_8bit = c.worst_smooth_8bit;
  r.mask = std::move(c.mask);
  return r;
}

}  // namespace clshade
