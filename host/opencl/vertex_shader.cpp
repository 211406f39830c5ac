#include "opencl/vertex_shader.h"

#include <algorithm>

#include "base/errors.h"
#include "base/timing.h"
#include "kernels/clshade_types.h"
#include "opencl/device_records.h"
#include "opencl/device_scene.h"
#include "opencl/kernel_source.h"
#include "opencl/passes/pass.h"
#include "opencl/program_cache.h"
#include "opencl/specialisation.h"

namespace clshade::cl_runtime {

namespace {

size_t grid(size_t count) { return std::max<size_t>(1, (count + kLocal - 1) / kLocal) * kLocal; }

// The scene the kernels are specialised for: the mesh as one front-facing
// Gouraud object with the setup's material.
Scene kernel_scene(const ShadingSetup& setup) {
  Scene s = setup.scene;
  s.materials = {setup.material};
  Object o;
  o.material = 0;
  o.shading = Shading::Gouraud;
  o.cull = Cull::Back;
  s.objects = {o};
  // The caller found S_L with the exact ray test on the host (the mesh
  // tool): name it so in the variant.
  for (Light& l : s.lights)
    if (l.shadows) l.shadow_method = ShadowMethod::Raycast;
  return s;
}

// What shade.cl does with a vertex's D and Sp at a pixel, in float:
// I = Od ⊙ D + Sp, then depth cueing at the view distance.
class DeviceCombine {
 public:
  explicit DeviceCombine(const ShadingSetup& s)
      : Od_(s.material.Od), eye_(s.scene.camera.eye),
        forward_(glm::normalize(s.scene.camera.target - s.scene.camera.eye)), cue_(s.scene.depth_cue.has_value()) {
    if (cue_) {
      const DepthCue& dc = *s.scene.depth_cue;
      df_ = float(dc.front), db_ = float(dc.back), sf_ = float(dc.s_front), sb_ = float(dc.s_back);
      colour_ = glm::vec3(dc.color);
    }
  }
  // position(): the vertex's position, needed only for depth cueing.
  template <class Position>
  glm::vec3 operator()(const cls_float4& D, const cls_float4& Sp, Position position) const {
    glm::vec3 I = Od_ * glm::vec3(D.x, D.y, D.z) + glm::vec3(Sp.x, Sp.y, Sp.z);
    if (!cue_) return I;
    const float dist = glm::dot(glm::vec3(position()) - eye_, forward_);
    const float s = dist <= df_ ? sf_ : dist >= db_ ? sb_ : sf_ + (dist - df_) * (sb_ - sf_) / (db_ - df_);
    return s * I + (1.0f - s) * colour_;
  }

 private:
  glm::vec3 Od_, eye_, forward_;
  bool cue_;
  float df_ = 0, db_ = 0, sf_ = 1, sb_ = 1;
  glm::vec3 colour_{0};
};

// light_vertices and its buffers, sized for one chunk of vertices.
struct VertexLighter {
  Runtime& rt;
  cl::Kernel kernel;
  cl::Buffer positions, normals, vertex_object, objects, materials, lights, frame, lit;
  size_t capacity;

  VertexLighter(Runtime& r, const ShadingSetup& setup, size_t chunk, VertexShadingInfo* info) : rt(r), capacity(chunk) {
    const auto t0 = Clock::now();
    const Scene scene = kernel_scene(setup);
    build(scene, info);
    upload_records(scene);
    allocate();
    warm_up();
    if (info) info->build_ms = ms_since(t0);
  }

  size_t stride = 4;  // float4 per vertex in lit: D, Sp front and back, then each shadowed light's

  void build(const Scene& scene, VertexShadingInfo* info) {
    const KernelOptions options;  // specialised, pow poly: as `render` builds it
    const SceneFeatures features = scene_features(scene);
    stride = 4 * (1 + size_t(features.shadowed_lights));
    const std::string src =
        assemble_program(program_defines(features, options, false), {"lighting.cl", "vertex_stage.cl"});
    BuildInfo build;
    kernel = cl::Kernel(get_program(rt, src, build_options(options), &build), "light_vertices");
    if (!info) return;
    info->program_cache = build.source();
    info->variant = variant_name(features, options);
  }

  void upload_records(const Scene& scene) {
    std::vector<ClsLight> lts;
    const SceneFeatures features = scene_features(scene);  // the flags hold each shadowed light's mask bit
    for (size_t i = 0; i < scene.lights.size(); ++i) lts.push_back(make_light(scene.lights[i], features.light_flags[i]));
    cl::Context& ctx = rt.context;
    objects = upload(ctx, std::vector<ClsObject>{make_object(scene.objects[0])});
    materials = upload(ctx, std::vector<ClsMaterial>{make_material(scene.materials[0])});
    lights = upload(ctx, lts);
    ClsFrame f = make_frame(scene, 16);
    frame = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(ClsFrame), &f);
  }

  void allocate() {
    cl::Context& ctx = rt.context;
    vertex_object = upload(ctx, std::vector<uint32_t>(capacity, 0));  // every vertex is object 0
    const cl_mem_flags mapped = CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR;  // zero-copy on a CPU device
    positions = cl::Buffer(ctx, mapped, sizeof(cls_float4) * capacity);
    normals = cl::Buffer(ctx, mapped, sizeof(cls_float4) * capacity);
    lit = cl::Buffer(ctx, mapped, stride * sizeof(cls_float4) * capacity);  // back sides unused (one-sided)
    const cl::Buffer* args[] = {&positions, &normals, &vertex_object, &objects, &materials, &lights, &frame, &lit};
    for (cl_uint i = 0; i < 8; ++i) kernel.setArg(i, *args[i]);
  }

  // PoCL compiles the kernel again for its launch (work-group size, grid) at
  // the first enqueue, 0.1 to 0.3 s: an empty launch of a full chunk's grid
  // here counts that as build time.
  void warm_up() {
    kernel.setArg(8, uint32_t(0));
    rt.queue.enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(grid(capacity)), cl::NDRange(kLocal));
    rt.queue.finish();
  }

  // Lights vertices [first, first + count) into out; returns the kernel's ms.
  double run(const VertexSource& vertices, const DeviceCombine& combine, size_t first, size_t count,
             std::vector<glm::vec3>& out) {
    cl::CommandQueue& q = rt.queue;
    const size_t bytes = sizeof(cls_float4) * count;
    auto* pos =
        static_cast<cls_float4*>(q.enqueueMapBuffer(positions, CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION, 0, bytes));
    auto* nrm =
        static_cast<cls_float4*>(q.enqueueMapBuffer(normals, CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION, 0, bytes));
    for (size_t i = 0; i < count; ++i) {
      pos[i] = f4(vertices.position(first + i), 1);
      nrm[i] = f4(vertices.normal(first + i));
    }
    q.enqueueUnmapMemObject(positions, pos);
    q.enqueueUnmapMemObject(normals, nrm);
    kernel.setArg(8, uint32_t(count));
    cl::Event ev;
    q.enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(grid(count)), cl::NDRange(kLocal), nullptr, &ev);
    auto* lt = static_cast<const cls_float4*>(q.enqueueMapBuffer(lit, CL_TRUE, CL_MAP_READ, 0, stride * bytes));
    for (size_t i = 0; i < count; ++i) {
      const cls_float4* v = lt + stride * i;
      cls_float4 D = v[0], Sp = v[1];
      // the lit shadowed lights' own D_L, Sp_L, added as shade.cl adds them
      const uint64_t mask = stride > 4 ? vertices.shadow(first + i) : 0u;
      for (size_t k = 0; 4 * (1 + k) < stride; ++k)
        if (!((mask >> k) & 1u)) {
          const cls_float4 &d = v[4 * (1 + k)], &s = v[4 * (1 + k) + 1];
          D = cls_float4{D.x + d.x, D.y + d.y, D.z + d.z, 0};
          Sp = cls_float4{Sp.x + s.x, Sp.y + s.y, Sp.z + s.z, 0};
        }
      out[first + i] = combine(D, Sp, [&] { return vertices.position(first + i); });
    }
    q.enqueueUnmapMemObject(lit, const_cast<cls_float4*>(lt));
    q.finish();
    return event_ms(ev);
  }
};

}  // namespace

std::vector<glm::vec3> shade_vertices(Runtime& rt, const ShadingSetup& setup, const VertexSource& vertices,
                                      VertexShadingInfo* info) {
  const size_t n = vertices.size();
  std::vector<glm::vec3> out(n);
  try {
    VertexLighter lighter(rt, setup, std::max<size_t>(1, std::min(n, kChunkVertices)), info);
    const DeviceCombine combine(setup);
    const auto t0 = Clock::now();
    double kernel_ms = 0;
    for (size_t first = 0; first < n; first += lighter.capacity)
      kernel_ms += lighter.run(vertices, combine, first, std::min(lighter.capacity, n - first), out);
    if (info) {
      info->kernel_ms = kernel_ms;
      info->shade_ms = ms_since(t0);
    }
  } catch (const cl::Error& e) {
    throw RenderError("lighting the mesh's vertices on the OpenCL device: " + describe(e));
  }
  return out;
}

}  // namespace clshade::cl_runtime
