#include "opencl/renderer.h"

#include "base/errors.h"
#include "opencl/device_scene.h"
#include "opencl/device_textures.h"
#include "opencl/frame_buffers.h"
#include "opencl/kernel_source.h"
#include "opencl/passes/details.h"
#include "opencl/layer_records.h"
#include "opencl/passes/layers.h"
#include "opencl/passes/output.h"
#include "opencl/passes/pass.h"
#include "opencl/passes/polygon_stage.h"
#include "opencl/passes/raster.h"
#include "opencl/passes/readback.h"
#include "opencl/passes/shade.h"
#include "opencl/passes/shadow_volumes.h"
#include "opencl/passes/shadow_raycast.h"
#include "opencl/passes/vertex_stage.h"
#include "opencl/passes/screen_door.h"
#include "opencl/raster_stream.h"

namespace clshade {

using namespace cl_runtime;

struct OpenCLRenderer::Impl {
  Runtime& rt;
  const Features features;  // the scene's; each output's program varies only its `output`
  DeviceScene scene;
  DeviceTextures textures;  // pyramids and records; empty buffers without textures
  FrameBuffers buffers;
  RasterStream stream;  // the scene's triangles into buffers.vis
  std::unique_ptr<ShadowVolumeScene> volumes;  // casters and edges, when some light counts shadow volumes
  std::unique_ptr<DeviceShadowRays> shadow_rays;  // the BVH and raycast lights, when some light casts rays
  std::unique_ptr<DeviceLayers> layers;  // the layer stream and k-buffer, when some material makes layers
  // One program and pass list per FrameOutput, built on first use.
  struct Plan {
    bool ready = false;
    cl::Program program;
    std::vector<std::unique_ptr<Pass>> passes;
  };
  Plan plans[2];

  Impl(Runtime& r, const Scene& s, const SceneGeometry& g, const KernelOptions& options, TexelStoreCache* cache)
      : rt(r),
        features(Features::of(s, g, options, FrameOutput::Rgba8)),
        scene(r.context, s, g, features),
        textures(r.context, s, g, scene, options.texels, cache),
        buffers(r.context, scene, features),
        stream(r.context,
               RasterInput{buffers.clip, scene.positions, scene.triangles_buffer, scene.objects, scene.frame,
                           scene.triangles},
               buffers.vis) {
    stream.tile_record = &buffers.tiles;
    if (ShadowVolumesPass::enabled(features)) volumes = std::make_unique<ShadowVolumeScene>(r.context, s, g, features);
    if (features.casts_shadow_rays()) shadow_rays = std::make_unique<DeviceShadowRays>(r.context, s, g, features);
    if (features.has_layers()) layers = std::make_unique<DeviceLayers>(r.context, s, scene, buffers.clip);
  }

  Plan& plan_for(FrameOutput output, BuildInfo* info) {
    Plan& p = plans[int(output)];
    if (p.ready) return p;
    Features f = features;
    f.output = output;
    p.program = get_program(rt, render_program_source(f), f.build_options(), info);
    buffers.allocate_outputs(rt.context, scene, f);
    std::vector<std::unique_ptr<Pass>>& v = p.passes;
    v.clear();
    v.push_back(std::make_unique<TransformPass>(p.program, scene, buffers));
    if (LightVerticesPass::enabled(f)) v.push_back(std::make_unique<LightVerticesPass>(p.program, scene, buffers));
    if (LightPolygonsPass::enabled(f)) v.push_back(std::make_unique<LightPolygonsPass>(p.program, scene, buffers));
    v.push_back(std::make_unique<ClearPass>(p.program, scene, buffers));
    stream.append_passes(p.program, v);  // setup, tile_offsets, raster
    if (DoorRasterPass::enabled(f))  // SPEC §8: screen doors with a kt texture, sampled per centre
      v.push_back(std::make_unique<DoorRasterPass>(p.program, scene, buffers, stream, textures));
    // SPEC §8: the transparent fragments in front of vis, before shade clears it
    if (f.has_layers()) v.push_back(std::make_unique<LayerCapturePass>(p.program, *layers, buffers));
    if (ShadowVolumesPass::enabled(f)) {
      auto pass = std::make_unique<ShadowVolumesPass>(p.program, f, *volumes, scene, buffers, stream);
      if (f.has_layers()) pass->count_layers(p.program, *layers);  // each layer's S_L too
      v.push_back(std::move(pass));
    }
    // after any shadow-volume pass: it replaces only its own lights' mask bits
    if (ShadowRaycastPass::enabled(f))
      v.push_back(std::make_unique<ShadowRaycastPass>(p.program, scene, buffers, stream, *shadow_rays));
    if (LayerShadowRaycastPass::enabled(f))
      v.push_back(std::make_unique<LayerShadowRaycastPass>(p.program, scene, buffers, *layers, *shadow_rays));
    // after every pass that reads the drawn triangle of a key: details may point it at a copy
    if (DetailsPass::enabled(f)) v.push_back(std::make_unique<DetailsPass>(p.program, scene, buffers, stream));
    v.push_back(std::make_unique<ShadePass>(p.program, f, scene, buffers, stream, textures));
    if (f.has_layers())
      v.push_back(std::make_unique<LayerCompositePass>(p.program, f, scene, buffers, *layers, textures));
    if (ImageMaxPass::enabled(f)) {  // the two together: an 8-bit scale_image frame
      v.push_back(std::make_unique<ImageMaxPass>(p.program, scene, buffers));
      v.push_back(std::make_unique<ImageMaxHostPass>(scene, buffers));
    }
    if (MapEncodePass::enabled(f)) v.push_back(std::make_unique<MapEncodePass>(p.program, scene, buffers));
    v.push_back(std::make_unique<ReadbackPass>(f, scene, buffers));
    p.ready = true;
    return p;
  }
};

std::string render_program_source(const Features& features) {
  return assemble_program(features.defines(), render_program_files());
}

void prebuild_render_program(Runtime& rt, const Scene& scene, const KernelOptions& options, FrameOutput output) {
  try {
    const std::optional<Features> f = Features::of_scene(scene, options, output);
    if (f) get_program(rt, render_program_source(*f), f->build_options(), nullptr, /*early=*/true);
  } catch (const std::exception&) {
    // the renderer builds again and reports it
  }
}

OpenCLRenderer::OpenCLRenderer(Runtime& rt, const Scene& scene, const SceneGeometry& g, const KernelOptions& options,
                               TexelStoreCache* textures) {
  try {
    require_double_accumulation(options, rt.device.getInfo<CL_DEVICE_EXTENSIONS>(), rt.device.getInfo<CL_DEVICE_NAME>());
  } catch (const cl::Error& e) {
    throw RenderError("querying the OpenCL device's extensions: " + describe(e));
  }
  check_layer_memory(scene);  // before anything is allocated
  try {
    impl_ = std::make_unique<Impl>(rt, scene, g, options, textures);
  } catch (const cl::Error& e) {
    throw RenderError("uploading the scene to the OpenCL device: " + describe(e));
  }
}

OpenCLRenderer::~OpenCLRenderer() = default;

void OpenCLRenderer::prepare(FrameOutput output) {
  try {
    impl_->plan_for(output, &build_info_);
  } catch (const cl::Error& e) {
    throw RenderError("preparing OpenCL kernels: " + describe(e));
  }
}

void OpenCLRenderer::compile_ahead(FrameOutput output) {
  Impl& m = *impl_;
  try {
    Impl::Plan& plan = m.plan_for(output, &build_info_);
    m.rt.queue.enqueueFillBuffer(m.buffers.vis, cl_ulong(CLS_BACKGROUND_KEY), 0, sizeof(cl_ulong) * m.scene.pixels());
    Frame frame;
    PassTimes times;
    FrameContext context{m.rt.queue, times, frame};
    for (const auto& pass : plan.passes)
      if (pass->runs_on_a_clear_frame()) pass->enqueue(context);
    m.rt.queue.finish();
  } catch (const cl::Error& e) {
    throw RenderError("compiling OpenCL kernels ahead: " + describe(e));
  }
}

std::string OpenCLRenderer::variant() const { return impl_->features.variant(); }
size_t OpenCLRenderer::triangle_count() const { return impl_->scene.drawn_triangles; }

std::vector<uint64_t> OpenCLRenderer::visibility() {
  if (impl_->features.shade_clears_visibility())
    throw RenderError("visibility() needs KernelOptions::keep_visibility: shade clears the buffer");
  std::vector<uint64_t> v(impl_->scene.pixels());
  try {
    impl_->rt.queue.enqueueReadBuffer(impl_->buffers.vis, CL_TRUE, 0, sizeof(uint64_t) * v.size(), v.data());
  } catch (const cl::Error& e) {
    throw RenderError("reading the visibility buffer: " + describe(e));
  }
  if (impl_->scene.has_details)  // a detail's copy (SPEC §6) names its base triangle
    for (uint64_t& key : v)
      if (key != CLS_BACKGROUND_KEY)
        key = (key & 0xFFFFFFFF00000000ull) | impl_->scene.drawn_triangle(uint32_t(key));
  return v;
}

std::vector<uint64_t> OpenCLRenderer::shadow_masks() {
  if (!impl_->features.has_shadows()) return {};
  const size_t n = impl_->scene.pixels();
  std::vector<uint32_t> lo(n), hi(impl_->features.shadow_words() > 1 ? n : 0);
  try {
    impl_->rt.queue.enqueueReadBuffer(impl_->buffers.shadow_mask, CL_TRUE, 0, sizeof(uint32_t) * n, lo.data());
    if (!hi.empty())
      impl_->rt.queue.enqueueReadBuffer(impl_->buffers.shadow_mask_hi, CL_TRUE, 0, sizeof(uint32_t) * n, hi.data());
  } catch (const cl::Error& e) {
    throw RenderError("reading the shadow mask: " + describe(e));
  }
  std::vector<uint64_t> v(n);
  for (size_t p = 0; p < n; ++p) v[p] = lo[p] | (hi.empty() ? 0 : uint64_t(hi[p]) << 32);
  return v;
}

std::vector<bool> OpenCLRenderer::drawn_tiles() {
  const TileRecord& t = impl_->buffers.tiles;
  std::vector<uint32_t> stamps(t.tiles());
  try {
    impl_->rt.queue.enqueueReadBuffer(t.buffer(), CL_TRUE, 0, sizeof(uint32_t) * stamps.size(), stamps.data());
  } catch (const cl::Error& e) {
    throw RenderError("reading the tile record: " + describe(e));
  }
  std::vector<bool> drawn(stamps.size());
  for (size_t k = 0; k < stamps.size(); ++k) drawn[k] = t.stamp() != 0 && stamps[k] == t.stamp();
  return drawn;
}

Frame OpenCLRenderer::render(FrameOutput output) {
  Impl& m = *impl_;
  Frame frame;
  frame.width = m.scene.width;
  frame.height = m.scene.height;
  try {
    Impl::Plan& plan = m.plan_for(output, &build_info_);
    PassTimes times;
    FrameContext context{m.rt.queue, times, frame};
    for (const auto& pass : plan.passes) pass->enqueue(context);
    frame.passes = times.resolve();
    frame.textures = m.textures.reports;
    if (m.layers) frame.layers = m.layers->stats_of_last_frame(m.scene.pixels());
  } catch (const cl::Error& e) {
    throw RenderError("OpenCL render failed: " + describe(e));
  }
  return frame;
}

}  // namespace clshade
