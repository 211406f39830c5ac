// The OpenCL kernels behind the backend interface: one runtime (device,
// context, queue) for every scene and the mesh tool's vertices, and one
// cache of texel stores for the renderers it loads.
#include "backend/backends.h"

#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

#include "opencl/program_cache.h"
#include "opencl/renderer.h"
#include "opencl/runtime.h"
#include "opencl/vertex_shader.h"

namespace clshade {

namespace {

class OpenCLSceneRenderer : public SceneRenderer {
 public:
  OpenCLSceneRenderer(cl_runtime::Runtime& rt, const Scene& scene, const SceneGeometry& geometry,
                      const KernelOptions& options, cl_runtime::TexelStoreCache& textures)
      : renderer_(rt, scene, geometry, options, &textures) {}
  void prepare(FrameOutput output) override { renderer_.prepare(output); }
  void compile_ahead(FrameOutput output) override { renderer_.compile_ahead(output); }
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
    return std::make_unique<OpenCLSceneRenderer>(rt_, scene, geometry, options, textures_);
  }
  TextureSharing texture_sharing() const override { return textures_.counts(); }
  void prebuild(const Scene& scene, const KernelOptions& options, FrameOutput output) override {
    prebuild_render_program(rt_, scene, options, output);
  }
  std::vector<glm::vec3> shade_vertices(const ShadingSetup& setup, const VertexSource& vertices,
                                        VertexShadingInfo* info) override {
    return cl_runtime::shade_vertices(rt_, setup, vertices, info);
  }

 private:
  cl_runtime::Runtime rt_;
  // Every renderer of this context shares the pyramids of the same images (a batch's jobs).
  cl_runtime::TexelStoreCache textures_;
};

// The marker of a scene-level program whose kernels a render has compiled:
// a file named by a digest of everything that picks PoCL's cache entry
// (the device selector, POCL_CACHE_DIR, the build options and the program
// as the scene alone gives it, before the geometry refines a spot's cull
// flag), in clshade's cache folder; empty where there is none.
std::string compiled_marker(const std::string& device, const Scene& scene, const KernelOptions& options,
                            FrameOutput output) {
  const std::string dir = cl_runtime::cache_directory();
  if (dir.empty()) return "";
  const cl_runtime::Features f{cl_runtime::scene_features(scene), options, output};
  const char* selector = std::getenv("CLSHADE_DEVICE");
  const char* pocl_cache = std::getenv("POCL_CACHE_DIR");
  const std::string text = fmt::format("{}\n{}\n{}\n{}\n{}", device, selector ? selector : "",
                                       pocl_cache ? pocl_cache : "", f.build_options(), render_program_source(f));
  return dir + "/compiled/" + cl_runtime::digest(text);
}

}  // namespace

bool opencl_kernels_likely_compiled(const std::string& device, const Scene& scene, const KernelOptions& options,
                                    FrameOutput output) {
  try {
    const std::string marker = compiled_marker(device, scene, options, output);
    return !marker.empty() && std::filesystem::exists(marker);
  } catch (const std::exception&) {
    return false;  // e.g. options that the renderer will refuse, with a message
  }
}

void note_opencl_kernels_compiled(const std::string& device, const Scene& scene, const KernelOptions& options,
                                  FrameOutput output) {
  try {
    const std::string marker = compiled_marker(device, scene, options, output);
    if (marker.empty()) return;
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(marker).parent_path(), ec);
    std::ofstream(marker).flush();  // an empty file; one that cannot be written is only slower next time
  } catch (const std::exception&) {
  }
}

std::unique_ptr<Backend> open_opencl_backend(const std::string& device) {
  return std::make_unique<OpenCLBackend>(device);
}

}  // namespace clshade
