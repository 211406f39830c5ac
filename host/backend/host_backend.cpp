// The double-precision host reference behind the backend interface
// (`--backend host`): scan lines, the equation and the chapter's scan-line
// shadows in double, one thread.
// Its frames are linear only; the image writers map and encode them.
#include "backend/backends.h"

#include "base/errors.h"
#include "base/timing.h"
#include "reference/illumination.h"
#include "reference/renderer.h"
#include "reference/shadow_rays.h"
#include "scene/camera.h"

namespace clshade {

namespace {

class HostSceneRenderer : public SceneRenderer {
 public:
  // The casting triangles' BVH depends on the geometry only: built once here
  // when a light has shadows, reused by every frame.
  HostSceneRenderer(const Scene& scene, const SceneGeometry& geometry) : scene_(scene), geometry_(geometry) {
    if (shadowed_light_count(scene) > 0) casters_ = std::make_unique<ref::ShadowCasters>(scene, geometry);
  }
  void prepare(FrameOutput) override {}
  ProgramInfo program_info() const override { return {}; }
  Frame render(FrameOutput) override {
    if (!casters_ && shadowed_light_count(scene_) > 0)
      casters_ = std::make_unique<ref::ShadowCasters>(scene_, geometry_);
    ReferenceFrame r = render_reference(scene_, geometry_, casters_.get());
    for (size_t i = 0; i < scene_.lights.size(); ++i)  // for the render report
      if (scene_.lights[i].shadows) {
        ShadowStats st;
        st.light = int(i);
        st.method = r.shadow_method == "scanline" ? "scanline" : "ray test";
        r.frame.shadows.push_back(st);
      }
    return std::move(r.frame);
  }
  std::string variant() const override { return "reference"; }
  std::vector<uint64_t> visibility() override {
    throw RenderError("the host reference keeps no visibility buffer");
  }

 private:
  const Scene& scene_;
  const SceneGeometry& geometry_;
  std::unique_ptr<ref::ShadowCasters> casters_;
};

class HostBackend : public Backend {
 public:
  std::string name() const override { return "host"; }
  std::string device() const override { return "host reference (double precision, 1 thread)"; }
  std::unique_ptr<SceneRenderer> load(const Scene& scene, const SceneGeometry& geometry,
                                      const KernelOptions&) override {
    return std::make_unique<HostSceneRenderer>(scene, geometry);
  }
  // ref::illuminate and ref::apply_depth_cue in double at each vertex.
  std::vector<glm::vec3> shade_vertices(const ShadingSetup& setup, const VertexSource& vertices,
                                        VertexShadingInfo* info) override {
    const auto t0 = Clock::now();
    const Scene& scene = setup.scene;
    const CameraMatrices cm = camera_matrices(scene.camera, scene.image.width, scene.image.height);
    const glm::dvec3 forward = glm::normalize(scene.camera.target - scene.camera.eye);
    std::vector<glm::vec3> out(vertices.size());
    const bool shadows = shadowed_light_count(scene) > 0;
    std::vector<bool> lit(scene.lights.size(), true);
    for (size_t v = 0; v < out.size(); ++v) {
      const glm::dvec3 P = vertices.position(v), N = vertices.normal(v);
      glm::dvec3 I;
      if (shadows) {  // S_L per light from the vertex's mask bits
        const uint64_t mask = vertices.shadow(v);
        for (size_t l = 0, bit = 0; l < scene.lights.size(); ++l)
          if (scene.lights[l].shadows) lit[l] = !((mask >> bit++) & 1u);
        ref::Surface s;
        s.P = P, s.N = N, s.V = ref::view_vector(cm, P, N);
        s.material = ref::material_inputs(setup.material);
        I = ref::illuminate(scene, s, lit);
      } else {
        I = ref::illuminate(scene, setup.material, P, N, ref::view_vector(cm, P, N));
      }
      if (scene.depth_cue) I = ref::apply_depth_cue(*scene.depth_cue, I, glm::dot(P - cm.eye, forward));
      out[v] = glm::vec3(I);
    }
    if (info) {
      info->variant = "reference";
      info->shade_ms = ms_since(t0);
    }
    return out;
  }
};

}  // namespace

std::unique_ptr<Backend> open_host_backend() { return std::make_unique<HostBackend>(); }

}  // namespace clshade
