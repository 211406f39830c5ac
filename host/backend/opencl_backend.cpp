// The OpenCL kernels behind the backend interface: one runtime (device,
// context, queue) for every scene and the mesh tool's vertices.
#include "backend/backends.h"

#include "opencl/renderer.h"
#include "opencl/runtime.h"
#include "opencl/vertex_shader.h"

namespace clshade {

namespace {

class OpenCLSceneRenderer : public SceneRenderer {
 public:
  OpenCLSceneRenderer(cl_runtime::Runtime& rt, const Scene& scene, const SceneGeometry& geometry,
                      const KernelOptions& options)
      : renderer_(rt, scene, geometry, options) {}
  void prepare(FrameOutput output) override { renderer_.prepare(output); }
  ProgramInfo program_info() const override {
    const cl_runtime::BuildInfo& b = renderer_.build_info();
    return {b.build_ms, b.source()};
  }
  Frame render(FrameOutput output) override { return renderer_.render(output); }
  std::string variant() const override { return renderer_.variant(); }
  std::vector<uint64_t> visibility() override { return renderer_.visibility(); }

 private:
  OpenCLRenderer renderer_;
};

class OpenCLBackend : public Backend {
 public:
  explicit OpenCLBackend(const std::string& device) : rt_(cl_runtime::open_runtime(device)) {}
  std::string name() const override { return "opencl"; }
  std::string device() const override { return rt_.device_description(); }
  std::unique_ptr<SceneRenderer> load(const Scene& scene, const SceneGeometry& geometry,
                                      const KernelOptions& options) override {
    return std::make_unique<OpenCLSceneRenderer>(rt_, scene, geometry, options);
  }
  std::vector<glm::vec3> shade_vertices(const ShadingSetup& setup, const VertexSource& vertices,
                                        VertexShadingInfo* info) override {
    return cl_runtime::shade_vertices(rt_, setup, vertices, info);
  }

 private:
  cl_runtime::Runtime rt_;
};

}  // namespace

std::unique_ptr<Backend> open_opencl_backend(const std::string& device) {
  return std::make_unique<OpenCLBackend>(device);
}

}  // namespace clshade
