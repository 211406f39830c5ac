#include "base/timing.h"
#include "app/meshtool/shading.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "scene/camera.h"
#include "base/errors.h"
#include "image/image.h"
#include "kernels/clshade_types.h"
#include "opencl/device_records.h"
#include "opencl/kernel_source.h"
#include "opencl/program_cache.h"
#include "opencl/specialisation.h"
#include "reference/illumination.h"

namespace clshade {

using namespace cl_runtime;

namespace {

constexpr size_t kLocal = 64;  // the render program's work-group size (PoCL builds once per local size)
size_t grid(size_t count) { return std::max<size_t>(1, (count + kLocal - 1) / kLocal) * kLocal; }

glm::dvec3 position(const PolyMesh& mesh, const VertexLayout& layout, size_t v) {
  const PolyMesh::Point& p = mesh.point(OpenMesh::VertexHandle(int(layout.source(v))));
  return {p[0], p[1], p[2]};
}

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
  return s;
}

template <class T>
cl::Buffer upload(cl::Context& ctx, std::vector<T> v) {
  if (v.empty()) v.resize(1);  // OpenCL refuses zero-sized buffers
  return cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(T) * v.size(), v.data());
}

double event_ms(const cl::Event& e) {
  return double(e.getProfilingInfo<CL_PROFILING_COMMAND_END>() - e.getProfilingInfo<CL_PROFILING_COMMAND_START>()) *
         1e-6;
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

  VertexLighter(Runtime& r, const ShadingSetup& setup, size_t chunk, DeviceShadingInfo* info) : rt(r), capacity(chunk) {
    const auto t0 = Clock::now();
    const Scene scene = kernel_scene(setup);
    build(scene, info);
    upload_records(scene);
    allocate();
    warm_up();
    if (info) info->build_ms = ms_since(t0);
  }

  void build(const Scene& scene, DeviceShadingInfo* info) {
    const KernelOptions options;  // specialised, pow poly: as `render` builds it
    const SceneFeatures features = scene_features(scene);
    const std::string src =
        assemble_program(program_defines(features, options, false), {"lighting.cl", "vertex_stage.cl"});
    BuildInfo build;
    kernel = cl::Kernel(get_program(rt, src, build_options(options), &build), "light_vertices");
    if (!info) return;
    info->program_cache = build.from_memory ? "memory" : build.from_disk ? "disk" : "built";
    info->variant = variant_name(features, options);
    info->device = rt.device_description();
  }

  void upload_records(const Scene& scene) {
    std::vector<ClsLight> lts;
    for (const Light& l : scene.lights) lts.push_back(make_light(l));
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
    lit = cl::Buffer(ctx, mapped, 4 * sizeof(cls_float4) * capacity);  // D, Sp front; back unused (one-sided)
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
  double run(const PolyMesh& mesh, const VertexLayout& layout, const DeviceCombine& combine, size_t first,
             size_t count, std::vector<glm::vec3>& out) {
    cl::CommandQueue& q = rt.queue;
    const size_t bytes = sizeof(cls_float4) * count;
    auto* pos =
        static_cast<cls_float4*>(q.enqueueMapBuffer(positions, CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION, 0, bytes));
    auto* nrm =
        static_cast<cls_float4*>(q.enqueueMapBuffer(normals, CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION, 0, bytes));
    for (size_t i = 0; i < count; ++i) {
      pos[i] = f4(position(mesh, layout, first + i), 1);
      nrm[i] = f4(layout.normals[first + i]);
    }
    q.enqueueUnmapMemObject(positions, pos);
    q.enqueueUnmapMemObject(normals, nrm);
    kernel.setArg(8, uint32_t(count));
    cl::Event ev;
    q.enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(grid(count)), cl::NDRange(kLocal), nullptr, &ev);
    auto* lt = static_cast<const cls_float4*>(q.enqueueMapBuffer(lit, CL_TRUE, CL_MAP_READ, 0, 4 * bytes));
    for (size_t i = 0; i < count; ++i)
      out[first + i] = combine(lt[4 * i], lt[4 * i + 1], [&] { return position(mesh, layout, first + i); });
    q.enqueueUnmapMemObject(lit, const_cast<cls_float4*>(lt));
    q.finish();
    return event_ms(ev);
  }
};

// The vertices as a one-row image, for image/image.cpp's mapping and encoding.
// scale_image needs the peak over all vertices, not one chunk's: it is
// taken once here and handed to the mapping of every chunk.
class VertexMapper {
 public:
  VertexMapper(const std::vector<glm::vec3>& linear, Mapping mapping) : linear_(linear), mapping_(mapping) {
    static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "vertex colours are packed floats");
    if (mapping == Mapping::ScaleImage && !linear.empty()) peak_ = scale_image_peak(&linear.front().x, 3 * linear.size());
  }
  Image mapped(size_t first, size_t count) const {
    Image img(int(count), 1);
    for (size_t i = 0; i < count; ++i)
      for (int k = 0; k < 3; ++k) img.rgb[3 * i + k] = linear_[first + i][k];
    return apply_mapping(img, mapping_, peak_);
  }

 private:
  const std::vector<glm::vec3>& linear_;
  Mapping mapping_;
  float peak_ = 0;
};

}  // namespace

std::vector<glm::vec3> shade_vertices_opencl(Runtime& rt, const ShadingSetup& setup, const PolyMesh& mesh,
                                             const VertexLayout& layout, DeviceShadingInfo* info) {
  std::vector<glm::vec3> out(layout.size());
  try {
    VertexLighter lighter(rt, setup, std::max<size_t>(1, std::min(layout.size(), kChunkVertices)), info);
    const DeviceCombine combine(setup);
    const auto t0 = Clock::now();
    double kernel_ms = 0;
    for (size_t first = 0; first < layout.size(); first += lighter.capacity)
      kernel_ms += lighter.run(mesh, layout, combine, first, std::min(lighter.capacity, layout.size() - first), out);
    if (info) {
      info->kernel_ms = kernel_ms;
      info->shade_ms = ms_since(t0);
    }
  } catch (const cl::Error& e) {
    throw RenderError("lighting the mesh's vertices on the OpenCL device: " + describe(e));
  }
  return out;
}

std::vector<glm::vec3> shade_vertices_reference(const ShadingSetup& setup, const PolyMesh& mesh,
                                                const VertexLayout& layout) {
  const Scene& scene = setup.scene;
  const CameraMatrices cm = camera_matrices(scene.camera, scene.image.width, scene.image.height);
  const glm::dvec3 forward = glm::normalize(scene.camera.target - scene.camera.eye);
  std::vector<glm::vec3> out(layout.size());
  for (size_t v = 0; v < layout.size(); ++v) {
    const glm::dvec3 P = position(mesh, layout, v), N = layout.normals[v];
    glm::dvec3 I = ref::illuminate(scene, setup.material, P, N, ref::view_vector(cm, P, N));
    if (scene.depth_cue) I = ref::apply_depth_cue(*scene.depth_cue, I, glm::dot(P - cm.eye, forward));
    out[v] = glm::vec3(I);
  }
  return out;
}

std::vector<uint8_t> encode_vertex_colours(const std::vector<glm::vec3>& linear, const ImageSettings& image) {
  const VertexMapper mapper(linear, image.mapping);
  std::vector<uint8_t> rgb(3 * linear.size());
  for (size_t first = 0; first < linear.size(); first += kChunkVertices) {
    const size_t count = std::min(kChunkVertices, linear.size() - first);
    const std::vector<uint8_t> bytes = encode_8bit(mapper.mapped(first, count), image.encoding);
    std::copy(bytes.begin(), bytes.end(), rgb.begin() + 3 * first);
  }
  return rgb;
}

VertexComparison compare_vertex_colours(const std::vector<glm::vec3>& device, const std::vector<glm::vec3>& reference,
                                        const ImageSettings& image) {
  if (device.size() != reference.size()) throw RenderError("compare_vertex_colours: different vertex counts");
  const VertexMapper a(device, image.mapping), b(reference, image.mapping);
  VertexComparison c;
  c.channels = 3 * device.size();
  for (size_t first = 0; first < device.size(); first += kChunkVertices) {
    const size_t count = std::min(kChunkVertices, device.size() - first);
    const Image ma = a.mapped(first, count), mb = b.mapped(first, count);
    const std::vector<uint8_t> ea = encode_8bit(ma, image.encoding), eb = encode_8bit(mb, image.encoding);
    for (size_t k = 0; k < ma.rgb.size(); ++k) {
      const double d = std::abs(double(ma.rgb[k]) - double(mb.rgb[k]));
      if (d > c.max_abs) c.max_abs = d, c.worst_vertex = first + k / 3;
      const int d8 = std::abs(int(ea[k]) - int(eb[k]));
      c.worst_8bit = std::max(c.worst_8bit, d8);
      c.off_by_more_than_1 += d8 > 1;
    }
  }
  return c;
}

}  // namespace clshade
