#include "opencl/passes/layers.h"

#include <algorithm>

#include "kernels/layer_types.h"
#include "opencl/device_records.h"
#include "opencl/layer_records.h"
#include "opencl/passes/setup.h"
#include "opencl/passes/tile_offsets.h"
#include "opencl/shadow_planes.h"

namespace clshade::cl_runtime {

namespace {

std::vector<ClsObject> device_objects(const Scene& scene) {
  std::vector<ClsObject> v;
  for (const Object& o : scene.objects) v.push_back(make_object(o));
  return v;
}

}  // namespace

DeviceLayers::DeviceLayers(cl::Context& ctx, const Scene& scene, const DeviceScene& ds, const cl::Buffer& clip)
    : capacity(uint32_t(scene.image.max_layers)),
      objects(upload(ctx, layer_stream_objects(scene, device_objects(scene)))),
      stream(ctx, RasterInput{clip, ds.positions, ds.triangles_buffer, objects, ds.frame, ds.triangles}, slots) {
  stream.setup_name = "layer_setup";
  stream.tile_offsets_name = "layer_tile_offsets";
  std::vector<ClsLayerMaterial> mats;
  for (const Material& m : scene.materials) mats.push_back(make_layer_material(m));
  materials = upload(ctx, mats);
  const size_t pixels_n = std::max<size_t>(1, ds.pixels());
  slots = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cl_ulong) * capacity * pixels_n);
  counts = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cl_uint) * pixels_n);
  pixels = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cl_uint) * pixels_n);
  pixel_count = cl::Buffer(ctx, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, sizeof(cl_uint));
  counters.assign(CLS_LS_HISTOGRAM + capacity, 0);
  stats = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cl_uint) * counters.size());
  const int words = shadowed_light_count(scene) > 32 ? 2 : 1;
  shadow = cl::Buffer(ctx, CL_MEM_READ_WRITE,
                      sizeof(cl_uint) * (shadowed_light_count(scene) > 0 ? shadow_buffer_words(capacity * pixels_n, words) : 1));
  if (words > 1) shadow_hi = shadow_high_plane(shadow, capacity * pixels_n);
  tiles = uint32_t(std::max(1, ds.frame_host.tiles_x * ds.frame_host.tiles_y));
  tile_fill = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cl_uint) * tiles);
  tile_start = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cl_uint) * (tiles + 1));
  rows = uint32_t(std::max(1, ds.height));
  row_n = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cl_uint) * rows);
  row_start = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cl_uint) * rows);
  // Counts zero once; from then on layer_composite resets what it used (a
  // slot past its pixel's count is never read, so the slots need nothing).
  cl::CommandQueue q(ctx);
  q.enqueueFillBuffer(counts, cl_uint(0), 0, sizeof(cl_uint) * pixels_n);
  q.finish();
}

LayerStats DeviceLayers::stats_of_last_frame(size_t image_pixels) const {
  LayerStats s;
  s.max_layers = int(capacity);
  s.layered_pixels = counters[CLS_LS_LAYERED_PIXELS];
  s.layers = counters[CLS_LS_LAYERS];
  s.overflow_pixels = counters[CLS_LS_OVERFLOW_PIXELS];
  s.overflow_fragments = counters[CLS_LS_OVERFLOW_FRAGMENTS];
  s.histogram.assign(capacity + 1, 0);
  s.histogram[0] = image_pixels - s.layered_pixels;
  for (uint32_t k = 1; k <= capacity; ++k) s.histogram[k] = counters[CLS_LS_HISTOGRAM + k - 1];
  return s;
}

LayerCapturePass::LayerCapturePass(const cl::Program& program, DeviceLayers& layers, FrameBuffers& buffers)
    : bin_count_(program, "layer_bin_count"),
      bin_scan_(program, "layer_bin_scan"),
      bin_scatter_(program, "layer_bin_scatter"),
      kernel_(program, "layer_capture"),
      list_count_(program, "layer_list_count"),
      list_scan_(program, "layer_list_scan"),
      list_write_(program, "layer_list_write"),
      layers_(layers),
      buffers_(buffers) {
  stream_passes_.push_back(std::make_unique<SetupPass>(program, layers.stream));
  stream_passes_.push_back(std::make_unique<TileOffsetsPass>(layers.stream));
}

void LayerCapturePass::enqueue(FrameContext& frame) {
  DeviceLayers& L = layers_;
  RasterStream& s = L.stream;
  frame.queue.enqueueFillBuffer(L.pixel_count, cl_uint(0), 0, sizeof(cl_uint));
  frame.queue.enqueueFillBuffer(L.stats, cl_uint(0), 0, sizeof(cl_uint) * L.counters.size());
  for (auto& pass : stream_passes_) pass->enqueue(frame);
  if (s.pairs > 0) {
    if (s.pairs > L.tile_pair_capacity) {
      L.tile_pair_capacity = s.pair_capacity;  // tile_offsets grew its own with room to spare
      L.tile_pairs = cl::Buffer(s.context, CL_MEM_READ_WRITE, sizeof(cl_uint) * L.tile_pair_capacity);
    }
    frame.queue.enqueueFillBuffer(L.tile_fill, cl_uint(0), 0, sizeof(cl_uint) * L.tiles);
    set_args(bin_count_, s.setup_, s.offsets, s.pair_triangle, s.pairs, s.input.frame, L.tile_fill);
    frame.launch("layer_bin_count", bin_count_, s.pairs);
    set_args(bin_scan_, L.tile_fill, L.tile_start, L.tiles);
    frame.launch("layer_bin_scan", bin_scan_, 1);
    set_args(bin_scatter_, s.setup_, s.offsets, s.pair_triangle, s.pairs, s.input.frame, L.tile_fill, L.tile_pairs);
    frame.launch("layer_bin_scatter", bin_scatter_, s.pairs);
    set_args(kernel_, s.setup_, s.offsets, s.pair_triangle, L.tile_start, L.tile_pairs, s.input.clip,
             s.input.triangles, s.input.frame, buffers_.vis, L.slots, L.counts, L.capacity);
    frame.launch("layer_capture", kernel_, L.tiles);
    set_args(list_count_, s.input.frame, L.tile_start, L.counts, L.capacity, L.row_n, L.stats);
    frame.launch("layer_list_count", list_count_, L.rows);
    set_args(list_scan_, L.row_n, L.row_start, L.rows, L.pixel_count);
    frame.launch("layer_list_scan", list_scan_, 1);
    set_args(list_write_, s.input.frame, L.tile_start, L.counts, L.row_start, L.pixels);
    frame.launch("layer_list_write", list_write_, L.rows);
  }
  // read while shade runs; composite waits for it
  frame.queue.enqueueReadBuffer(L.pixel_count, CL_FALSE, 0, sizeof(cl_uint), &L.listed, nullptr, &L.listed_read);
}

LayerCompositePass::LayerCompositePass(const cl::Program& program, const Features& f, const DeviceScene& scene,
                                       FrameBuffers& buffers, DeviceLayers& layers, const DeviceTextures& textures)
    : ScenePass(program, f.shades_8_wide() ? "layer_composite_x8" : "layer_composite", scene, buffers),
      layers_(layers),
      lanes_(f.shades_8_wide() ? 8 : 1),
      textured_(f.textures_surface()),
      textures_(textures) {}

void LayerCompositePass::enqueue(FrameContext& frame) {
  DeviceLayers& L = layers_;
  const DeviceScene& s = scene_;
  const FrameBuffers& b = buffers_;
  cl::CommandQueue& q = frame.queue;
  std::fill(L.counters.begin(), L.counters.end(), 0u);  // capture zeroed and filled the device's
  if (L.listed_pixels() > 0) {
    // after the composite's own arguments, shade's inputs in shade's order (kernels/shade.cl)
    // (and, with HAS_TEXTURING, CLS_TEX_INPUTS: each layer's textures, kernels/surface_textures.h)
    if (textured_) {
      const DeviceTextures& t = textures_;
      set_args(kernel_, L.pixels, L.listed, L.counts, L.slots, L.capacity, L.materials, L.shadow,
               s.positions, s.normals, b.clip, s.triangles_buffer, s.objects, s.materials, s.lights, s.frame,
               b.poly_colour, s.poly_normals, b.vertex_lit, L.stream.setup(), b.shadow_mask, t.object_space,
               t.material_textures, t.textures, t.levels, t.texels, t.solids, t.bump_frames, t.uvs, b.hdr);
    } else {
      set_args(kernel_, L.pixels, L.listed, L.counts, L.slots, L.capacity, L.materials, L.shadow,
               s.positions, s.normals, b.clip, s.triangles_buffer, s.objects, s.materials, s.lights, s.frame,
               b.poly_colour, s.poly_normals, b.vertex_lit, L.stream.setup(), b.shadow_mask, b.hdr);
    }
    frame.launch("layer_composite", kernel_, (L.listed + lanes_ - 1) / lanes_);
    q.enqueueReadBuffer(L.stats, CL_TRUE, 0, sizeof(cl_uint) * L.counters.size(), L.counters.data());
  }
}

LayerShadowRaycastPass::LayerShadowRaycastPass(const cl::Program& program, const DeviceScene& scene,
                                               FrameBuffers& buffers, DeviceLayers& layers,
                                               const DeviceShadowRays& rays)
    : ScenePass(program, "layer_shadow_raycast", scene, buffers), layers_(layers), rays_(rays) {}

void LayerShadowRaycastPass::enqueue(FrameContext& frame) {
  DeviceLayers& L = layers_;
  const DeviceScene& s = scene_;
  const DeviceShadowRays& r = rays_;
  if (L.listed_pixels() == 0) return;
  for (const DeviceShadowRays::Plane& plane : r.planes) {
    set_args(kernel_, L.pixels, L.listed, L.counts, L.slots, L.capacity, s.positions, s.triangles_buffer,
             L.stream.setup(), s.lights, s.frame, r.nodes, r.node_count, r.casters, plane.lights, plane.light_count,
             plane.replaced, r.epsilon, L.shadow_plane(32 * plane.word));
    frame.launch(plane.word ? "layer_shadow_raycast_hi" : "layer_shadow_raycast", kernel_, L.listed);
  }
}

}  // namespace clshade::cl_runtime
