#include "verify/check.h"

#include "base/timing.h"

namespace clshade {

CheckResult check_scene(Backend& backend, const Scene& scene, const SceneGeometry& geometry,
                        const KernelOptions& options) {
  CheckResult r;
  auto t0 = Clock::now();
  r.reference = render_reference(scene, geometry);
  r.reference_ms = ms_since(t0);
  const std::unique_ptr<SceneRenderer> renderer = backend.load(scene, geometry, options);
  renderer->prepare(FrameOutput::Linear);
  t0 = Clock::now();
  r.kernel = renderer->render(FrameOutput::Linear);
  r.kernel_ms = ms_since(t0);
  r.variant = renderer->variant();
  ReferenceComparison c = compare_with_reference(scene, geometry, r.reference, r.kernel.linear);
  r.comparison = c.comparison;
  r.worst_smooth_8bit = c.worst_smooth_8bit;
  r.mask = std::move(c.mask);
  return r;
}

}  // namespace clshade
