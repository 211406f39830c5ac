#include "opencl/renderer.h"

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

#include "scene/camera.h"
#include "base/errors.h"
#include "kernels/clshade_types.h"
#include "opencl/device_records.h"
#include "opencl/kernel_source.h"

namespace clshade {

using namespace cl_runtime;

namespace {

constexpr size_t kLocal = 64;  // fixed: PoCL compiles each kernel again for every new local size

size_t round_up(size_t n, size_t m) { return n == 0 ? m : (n + m - 1) / m * m; }

template <class T>
cl::Buffer upload(cl::Context& ctx, const std::vector<T>& v, cl_mem_flags flags = CL_MEM_READ_ONLY) {
  // OpenCL refuses zero-sized buffers; keep one element.
  std::vector<T> data = v.empty() ? std::vector<T>(1) : v;
  return cl::Buffer(ctx, flags | CL_MEM_COPY_HOST_PTR, sizeof(T) * data.size(), data.data());
}

// k.setArg(0, a0); k.setArg(1, a1); ...
template <class... Args>
void set_args(cl::Kernel& k, const Args&... args) {
  cl_uint i = 0;
  (k.setArg(i++, args), ...);
}

double event_ms(const cl::Event& e) {
  cl_ulong a = e.getProfilingInfo<CL_PROFILING_COMMAND_START>();
  cl_ulong b = e.getProfilingInfo<CL_PROFILING_COMMAND_END>();
  return double(b - a) * 1e-6;
}

}  // namespace

struct OpenCLRenderer::Impl {
  Runtime& rt;
  const Scene& scene;
  KernelOptions options;
  SceneFeatures features;
  size_t num_vertices = 0, num_triangles = 0, num_polygons = 0, num_pixels = 0;
  // geometry (uploaded once)
  cl::Buffer positions, normals, triangles, objects, materials, lights, vertex_object, polygon_object,
      centroids, poly_normals;
  // per frame
  cl::Buffer frame, clip, setup, tile_count, offsets, vis, vertex_lit, poly_colour, hdr, ldr, partial;
  cl::Buffer pair_triangle;        // per (triangle, tile) pair: its triangle (grown on demand)
  size_t pair_capacity = 0;
  ClsFrame frame_host{};
  bool vis_clear = false;  // the visibility buffer holds background everywhere
  struct Program {
    bool ready = false;
    bool simd = false;  // shade is shade_pixels_x8: 8 pixels per work-item
    cl::Program program;
    cl::Kernel transform, light_vertices, light_polygons, clear, setup, raster, shade, image_max, map_encode;
  };
  Program programs[2];  // [FrameOutput]

  Impl(Runtime& r, const Scene& s) : rt(r), scene(s) {}

  Program& program_for(FrameOutput out, BuildInfo* info) {
    Program& p = programs[int(out)];
    if (p.ready) return p;
    const bool ldr = out == FrameOutput::Rgba8 && scene.image.mapping != Mapping::ScaleImage;
    const std::string src = assemble_program(program_defines(features, options, ldr), render_program_files());
    p.program = get_program(rt, src, build_options(options), info);
    p.transform = cl::Kernel(p.program, "transform_vertices");
    if (features.gouraud || !options.specialise) p.light_vertices = cl::Kernel(p.program, "light_vertices");
    if (features.flat || !options.specialise) p.light_polygons = cl::Kernel(p.program, "light_polygons");
    p.clear = cl::Kernel(p.program, "clear_visibility");
    p.setup = cl::Kernel(p.program, "setup_triangles");
    p.raster = cl::Kernel(p.program, "raster_tiles");
    p.simd = uses_simd_shading(features, options);
    p.shade = cl::Kernel(p.program, p.simd ? "shade_pixels_x8" : "shade_pixels");
    p.image_max = cl::Kernel(p.program, "image_max");
    p.map_encode = cl::Kernel(p.program, "map_encode");
    p.ready = true;
    return p;
  }
};

OpenCLRenderer::OpenCLRenderer(Runtime& rt, const Scene& scene, const SceneGeometry& g,
                               const KernelOptions& options)
    : impl_(std::make_unique<Impl>(rt, scene)) {
  Impl& m = *impl_;
  m.options = options;
  m.features = scene_features(scene);
  cull_flags_for_geometry(m.features, scene, g);
  m.num_vertices = g.vertices.size();
  m.num_triangles = g.triangles.size();
  m.num_polygons = g.polygons.size();
  m.num_pixels = size_t(scene.image.width) * scene.image.height;
  if (m.num_triangles >= 0xFFFFFFFFu) throw RenderError("too many triangles for 32-bit triangle ids");
  check_float_range(scene, g);
  try {
    require_double_accumulation(options, rt.device.getInfo<CL_DEVICE_EXTENSIONS>(), rt.device.getInfo<CL_DEVICE_NAME>());
  } catch (const cl::Error& e) {
    throw RenderError("querying the OpenCL device's extensions: " + describe(e));
  }
  try {
    std::vector<cls_float4> pos(m.num_vertices), nrm(m.num_vertices), cen(m.num_polygons), pn(m.num_polygons);
    std::vector<uint32_t> vobj(m.num_vertices), pobj(m.num_polygons);
    for (size_t i = 0; i < m.num_vertices; ++i) {
      pos[i] = f4(g.vertices[i].position, 1);
      nrm[i] = f4(g.vertices[i].normal);
    }
    for (size_t o = 0; o < g.objects.size(); ++o) {
      const ObjectRange& r = g.objects[o];
      for (uint32_t k = 0; k < r.vertex_count; ++k) vobj[r.first_vertex + k] = uint32_t(o);
    }
    for (size_t p = 0; p < m.num_polygons; ++p) {
      cen[p] = f4(g.polygons[p].centroid, 1);
      pn[p] = f4(g.polygons[p].normal);
      pobj[p] = g.polygons[p].object;
    }
    std::vector<ClsTriangle> tris(m.num_triangles);
    for (size_t t = 0; t < m.num_triangles; ++t) {
      const DrawTriangle& d = g.triangles[t];
      tris[t] = ClsTriangle{d.v[0], d.v[1], d.v[2], d.object, d.polygon, 0, 0, 0};
    }
    std::vector<ClsObject> objs;
    for (const auto& o : scene.objects) objs.push_back(make_object(o));
    std::vector<ClsMaterial> mats;
    for (const auto& mt : scene.materials) mats.push_back(make_material(mt));
    std::vector<ClsLight> lts;
    for (size_t i = 0; i < scene.lights.size(); ++i) {
      lts.push_back(make_light(scene.lights[i]));
      lts.back().flags = m.features.light_flags[i];  // with the geometry's CLS_LF_CULL
    }
    cl::Context& ctx = rt.context;
    m.positions = upload(ctx, pos);
    m.normals = upload(ctx, nrm);
    m.triangles = upload(ctx, tris);
    m.objects = upload(ctx, objs);
    m.materials = upload(ctx, mats);
    m.lights = upload(ctx, lts);
    m.vertex_object = upload(ctx, vobj);
    m.polygon_object = upload(ctx, pobj);
    m.centroids = upload(ctx, cen);
    m.poly_normals = upload(ctx, pn);
    m.frame_host = make_frame(scene, options.tile);
    m.frame = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(ClsFrame), &m.frame_host);
    const size_t nv = std::max<size_t>(1, m.num_vertices), nt = std::max<size_t>(1, m.num_triangles);
    m.clip = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cls_float4) * nv);
    m.setup = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(ClsSetup) * nt);
    m.tile_count = cl::Buffer(ctx, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, sizeof(uint32_t) * nt);
    m.offsets = cl::Buffer(ctx, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, sizeof(uint32_t) * (nt + 1));
    m.vis = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cl_ulong) * m.num_pixels);
    const bool need_vlit = m.features.gouraud || !options.specialise;
    const bool need_pcol = m.features.flat || !options.specialise;
    m.vertex_lit = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cls_float4) * 4 * (need_vlit ? nv : 1));
    m.poly_colour = cl::Buffer(ctx, CL_MEM_READ_WRITE,
                               sizeof(cls_float4) * 2 * (need_pcol ? std::max<size_t>(1, m.num_polygons) : 1));
    m.partial = cl::Buffer(ctx, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, sizeof(float) * 256);
  } catch (const cl::Error& e) {
    throw RenderError("uploading the scene to the OpenCL device: " + describe(e));
  }
}

OpenCLRenderer::~OpenCLRenderer() = default;

void OpenCLRenderer::prepare(FrameOutput output) {
  try {
    impl_->program_for(output, &build_info_);
  } catch (const cl::Error& e) {
    throw RenderError("preparing OpenCL kernels: " + describe(e));
  }
}

std::string OpenCLRenderer::variant() const { return variant_name(impl_->features, impl_->options); }
size_t OpenCLRenderer::triangle_count() const { return impl_->num_triangles; }

std::vector<uint64_t> OpenCLRenderer::visibility() {
  if (!(impl_->options.keep_visibility || impl_->options.coverage_count))
    throw RenderError("visibility() needs KernelOptions::keep_visibility: shade clears the buffer");
  std::vector<uint64_t> v(impl_->num_pixels);
  try {
    impl_->rt.queue.enqueueReadBuffer(impl_->vis, CL_TRUE, 0, sizeof(uint64_t) * v.size(), v.data());
  } catch (const cl::Error& e) {
    throw RenderError("reading the visibility buffer: " + describe(e));
  }
  return v;
}

Frame OpenCLRenderer::render(FrameOutput output) {
  Impl& m = *impl_;
  Frame frame;
  frame.width = m.scene.image.width;
  frame.height = m.scene.image.height;
  try {
    auto& p = m.program_for(output, &build_info_);
    cl::CommandQueue& q = m.rt.queue;
    std::vector<std::pair<std::string, cl::Event>> events;
    auto run = [&](const char* name, cl::Kernel& k, size_t n) {
      cl::Event ev;
      q.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(round_up(n, kLocal)), cl::NDRange(kLocal), nullptr, &ev);
      events.emplace_back(name, ev);
    };
    const uint32_t nv = uint32_t(m.num_vertices), nt = uint32_t(m.num_triangles), np = uint32_t(m.num_polygons);
    const uint32_t npx = uint32_t(m.num_pixels);
    const bool linear_out = output == FrameOutput::Linear;
    const bool scale_image = m.scene.image.mapping == Mapping::ScaleImage;
    const bool shade_to_hdr = linear_out || scale_image;
    if (shade_to_hdr && !m.hdr()) m.hdr = cl::Buffer(m.rt.context, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR,
                                                     sizeof(cls_float4) * m.num_pixels);
    if (!linear_out && !m.ldr()) m.ldr = cl::Buffer(m.rt.context, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR,
                                                    4 * m.num_pixels);

    set_args(p.transform, m.positions, m.frame, m.clip, nv);
    run("transform", p.transform, nv);
    if (p.light_vertices()) {  // Gouraud objects present
      set_args(p.light_vertices, m.positions, m.normals, m.vertex_object, m.objects, m.materials, m.lights, m.frame,
               m.vertex_lit, nv);
      run("light_vertices", p.light_vertices, nv);
    }
    if (p.light_polygons()) {  // flat objects present
      set_args(p.light_polygons, m.centroids, m.poly_normals, m.polygon_object, m.objects, m.materials, m.lights,
               m.frame, m.poly_colour, np);
      run("light_polygons", p.light_polygons, np);
    }
    if (!m.vis_clear) {  // the first frame; later ones find it cleared by shade
      set_args(p.clear, m.vis, npx);
      run("clear", p.clear, npx);
    }
    m.vis_clear = false;
    set_args(p.setup, m.clip, m.positions, m.triangles, m.objects, m.frame, m.setup, m.tile_count, nt);
    run("setup", p.setup, nt);
    // Host: exclusive scan of the tile counts, and each pair's triangle, so
    // that a raster work-item reads its triangle instead of searching the
    // offsets (a binary search per pair was a third of raster's time).
    // Waiting for setup first keeps that wait out of its time.
    q.finish();
    auto scan_start = std::chrono::steady_clock::now();
    uint32_t pairs = 0;
    {
      const size_t n = std::max<uint32_t>(1, nt);
      auto* counts = static_cast<uint32_t*>(q.enqueueMapBuffer(m.tile_count, CL_TRUE, CL_MAP_READ, 0, 4 * n));
      auto* offs = static_cast<uint32_t*>(q.enqueueMapBuffer(m.offsets, CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION, 0,
                                                             4 * (n + 1)));
      uint64_t sum = 0;
      for (uint32_t t = 0; t < nt; ++t) {
        offs[t] = uint32_t(sum);
        sum += counts[t];
      }
      if (sum >= 0xFFFFFFFFull) throw RenderError("too many triangle-tile pairs in one frame");
      offs[nt] = uint32_t(sum);
      pairs = uint32_t(sum);
      if (pairs > m.pair_capacity) {
        m.pair_capacity = size_t(pairs) + pairs / 4;  // room for a moving camera
        m.pair_triangle = cl::Buffer(m.rt.context, CL_MEM_READ_ONLY | CL_MEM_ALLOC_HOST_PTR, 4 * m.pair_capacity);
      }
      if (pairs > 0) {
        auto* owner = static_cast<uint32_t*>(
            q.enqueueMapBuffer(m.pair_triangle, CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION, 0, 4 * size_t(pairs)));
        for (uint32_t t = 0; t < nt; ++t) std::fill_n(owner + offs[t], counts[t], t);
        q.enqueueUnmapMemObject(m.pair_triangle, owner);
      }
      q.enqueueUnmapMemObject(m.tile_count, counts);
      q.enqueueUnmapMemObject(m.offsets, offs);
    }
    const double scan_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - scan_start).count();
    if (pairs > 0) {
      set_args(p.raster, m.setup, m.offsets, m.pair_triangle, pairs, m.clip, m.triangles, m.frame, m.vis);
      run("raster", p.raster, pairs);
    }
    const cl::Buffer& shade_out = shade_to_hdr ? m.hdr : m.ldr;
    set_args(p.shade, m.vis, m.positions, m.normals, m.clip, m.triangles, m.objects, m.materials, m.lights, m.frame,
             m.poly_colour, m.poly_normals, m.vertex_lit, m.setup, shade_out);
    if (p.simd)  // 8 pixels of a row per work-item
      run("shade", p.shade, size_t((m.scene.image.width + 7) / 8) * m.scene.image.height);
    else
      run("shade", p.shade, npx);
    m.vis_clear = !(m.options.keep_visibility || m.options.coverage_count);
    double reduce_ms = 0;
    if (!linear_out && scale_image) {
      // SPEC §2 scale_image: divide by the image's largest channel value when above 1.
      const size_t groups = 64;
      set_args(p.image_max, m.hdr, npx, m.partial);
      cl::Event ev;
      q.enqueueNDRangeKernel(p.image_max, cl::NullRange, cl::NDRange(groups * kLocal), cl::NDRange(kLocal), nullptr, &ev);
      events.emplace_back("image_max", ev);
      auto t0 = std::chrono::steady_clock::now();
      auto* part = static_cast<float*>(q.enqueueMapBuffer(m.partial, CL_TRUE, CL_MAP_READ, 0, sizeof(float) * groups));
      float peak = 0;
      for (size_t g = 0; g < groups; ++g) peak = std::max(peak, part[g]);
      q.enqueueUnmapMemObject(m.partial, part);
      m.frame_host.output_scale = peak > 1.0f ? 1.0f / peak : 1.0f;
      q.enqueueWriteBuffer(m.frame, CL_TRUE, 0, sizeof(ClsFrame), &m.frame_host);
      reduce_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      set_args(p.map_encode, m.hdr, m.frame, m.ldr, npx);
      run("map_encode", p.map_encode, npx);
    }
    // Read back (after the kernels are done, so the time is the copy alone).
    q.finish();
    auto rb0 = std::chrono::steady_clock::now();
    if (linear_out) {
      frame.linear = Image(frame.width, frame.height);
      auto* src = static_cast<const cls_float4*>(
          q.enqueueMapBuffer(m.hdr, CL_TRUE, CL_MAP_READ, 0, sizeof(cls_float4) * m.num_pixels));
      for (size_t i = 0; i < m.num_pixels; ++i) {
        frame.linear.rgb[3 * i] = src[i].x;
        frame.linear.rgb[3 * i + 1] = src[i].y;
        frame.linear.rgb[3 * i + 2] = src[i].z;
      }
      q.enqueueUnmapMemObject(m.hdr, const_cast<cls_float4*>(src));
    } else {
      // Mapping a host-allocated buffer is free on a CPU device; one copy out.
      auto* src = static_cast<const uint8_t*>(q.enqueueMapBuffer(m.ldr, CL_TRUE, CL_MAP_READ, 0, 4 * m.num_pixels));
      frame.rgba8.assign(src, src + 4 * m.num_pixels);
      q.enqueueUnmapMemObject(m.ldr, const_cast<uint8_t*>(src));
    }
    q.finish();
    const double readback_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - rb0).count();
    for (auto& [name, ev] : events) {
      frame.passes.push_back({name, event_ms(ev)});
      if (name == std::string("setup")) frame.passes.push_back({"tile_offsets", scan_ms});
      if (name == std::string("image_max")) frame.passes.push_back({"image_max_host", reduce_ms});
    }
    frame.passes.push_back({"readback", readback_ms});
  } catch (const cl::Error& e) {
    throw RenderError("OpenCL render failed: " + describe(e));
  }
  return frame;
}

}  // namespace clshade
