// The one interface every command renders through (`render`, `check`,
// `bench`, `batch`, `clshade mesh`): a Backend is a device chosen once
// (OpenCL kernels, or the double-precision host reference); load() uploads a
// scene's geometry and gives a SceneRenderer, whose frames reuse it; the
// kernels' program cache and options stay behind it.
#pragma once
#include <memory>
#include <string>
#include <vector>
#include <glm/glm.hpp>

#include "backend/frame.h"
#include "backend/options.h"
#include "backend/vertex_shading.h"
#include "geometry/scene_geometry.h"
#include "scene/scene.h"

namespace clshade {

struct ProgramInfo {
  double build_ms = 0;  // the build or the cache fetch
  std::string cache;    // "memory", "disk", "driver" or "built"; empty where no program is built
};

// One scene, uploaded: renders frames of it. Keeps references to the Scene
// and SceneGeometry it was loaded with; they must outlive it.
class SceneRenderer {
 public:
  virtual ~SceneRenderer() = default;
  // Builds (or fetches) what frames of this output need, so frames time only frames.
  virtual void prepare(FrameOutput output) = 0;
  // Compiles ahead what frames of this output will compile on first use,
  // where that can run without a frame (a cold start's helper process); a
  // backend that compiles nothing lazily does nothing.
  virtual void compile_ahead(FrameOutput /*output*/) {}
  virtual ProgramInfo program_info() const = 0;
  // A backend that does not map on the device leaves Frame::rgba8 empty.
  virtual Frame render(FrameOutput output) = 0;
  virtual std::string variant() const = 0;
  // The visibility buffer of the last frame (KernelOptions::keep_visibility
  // or coverage_count); throws RenderError where the backend has none.
  virtual std::vector<uint64_t> visibility() = 0;
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;    // "opencl" or "host"
  virtual std::string device() const = 0;  // for reports
  virtual std::unique_ptr<SceneRenderer> load(const Scene& scene, const SceneGeometry& geometry,
                                              const KernelOptions& options = {}) = 0;
  // Builds what load() and prepare(output) will most likely need from the
  // scene alone, so a caller can overlap it with building the geometry (on
  // another thread; safe beside load()). Never throws: prepare reports errors.
  virtual void prebuild(const Scene& /*scene*/, const KernelOptions& /*options*/, FrameOutput /*output*/) {}
  // What the device textures shared between this backend's renderers did
  // (a batch's summary); zeros where nothing is shared.
  virtual TextureSharing texture_sharing() const { return {}; }
  // The linear colour of every vertex (backend/vertex_shading.h).
  virtual std::vector<glm::vec3> shade_vertices(const ShadingSetup& setup, const VertexSource& vertices,
                                                VertexShadingInfo* info = nullptr) = 0;
};

// Whether a render of this scene on `kind` will most likely find its
// kernels already compiled in the program caches: a render on this device
// selector, with these caches (CLSHADE_CACHE_DIR's, POCL_CACHE_DIR), of the
// same scene-level program (docs/performance.md, "Cold start") has noted
// them so with note_kernels_compiled. Only a hint, for whether a helper
// process is worth starting; false where it cannot be known.
bool kernels_likely_compiled(const std::string& kind, const std::string& device, const Scene& scene,
                             const KernelOptions& options, FrameOutput output);
void note_kernels_compiled(const std::string& kind, const std::string& device, const Scene& scene,
                           const KernelOptions& options, FrameOutput output);

// kind: "opencl" (device: "platform substring[:device substring]", "" =
// CLSHADE_DEVICE or PoCL) or "host". Throws RenderError when no device matches.
std::unique_ptr<Backend> open_backend(const std::string& kind, const std::string& device = "");

}  // namespace clshade
