#include "opencl/passes/shadow_volumes.h"

#include <algorithm>
#include <map>
#include <string>

#include "base/errors.h"
#include "opencl/device_scene.h"

namespace clshade::cl_runtime {

ShadowVolumeScene::ShadowVolumeScene(cl::Context& ctx, const Scene& scene, const SceneGeometry& g,
                                     const Features& f)
    : topology(build_shadow_topology(scene, g)) {
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    if (!l.shadows) continue;
    if (l.shadow_method == ShadowMethod::Raycast) {
      raycast_bits |= uint64_t(1) << CLS_LIGHT_SHADOW_BIT(f.uses.light_flags[i]);
      continue;
    }
    lights.push_back({int(i), l, shadow_light_vector(l), CLS_LIGHT_SHADOW_BIT(f.uses.light_flags[i])});
  }
  casters = upload(ctx, topology.casters);
  edges = upload(ctx, topology.edges);
  incidence = upload(ctx, topology.incidence);
  positions = upload(ctx, topology.positions);
  std::vector<int32_t> caster_of(g.triangles.size(), -1);
  for (size_t i = 0; i < topology.casters.size(); ++i) caster_of[topology.casters[i].triangle] = int32_t(i);
  triangle_caster = upload(ctx, caster_of);
}

namespace {

// Device passes timed under one name per frame, however many lights: their
// events are summed once the queue has finished.
struct NamedEvents {
  std::map<std::string, std::vector<cl::Event>> events;
  std::vector<const char*> order;  // string literals: PassTimes keeps the pointer
  void add(const char* name, const cl::Event& e) {
    if (!events.count(name)) order.push_back(name);
    events[name].push_back(e);
  }
};

size_t round_up(size_t n) { return std::max<size_t>(kLocal, (n + kLocal - 1) / kLocal * kLocal); }

void launch(cl::CommandQueue& q, cl::Kernel& k, size_t items, NamedEvents& ev, const char* name) {
  cl::Event e;
  q.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(round_up(items)), cl::NDRange(kLocal), nullptr, &e);
  ev.add(name, e);
}

}  // namespace

ShadowVolumesPass::ShadowVolumesPass(const cl::Program& program, const Features& features,
                                     const ShadowVolumeScene& volumes, const DeviceScene& scene, FrameBuffers& buffers, const RasterStream& stream,
                                     ShadowVolumeOptions options)
    : volumes_(volumes),
      scene_(scene),
      buffers_(buffers),
      stream_(stream),
      options_(options),
      orthographic_(features.uses.orthographic),
      tile_(uint32_t(features.options.tile)),
      eight_wide_(options.eight_wide && features.shades_8_wide() && features.options.tile % 8 == 0),
      facing_(program, "shadow_facing"),
      edges_(program, "shadow_edges"),
      planes_(program, "shadow_edge_planes"),
      polygons_(program, "shadow_polygons"),
      tile_depth_(program, "shadow_tile_depth"),
      bin_(program, "shadow_bin"),
      scatter_(program, "shadow_scatter"),
      count_(program, eight_wide_ ? "shadow_count_x8" : "shadow_count") {
  cl::Context& ctx = stream.context;
  const ShadowTopology& t = volumes.topology;
  const size_t C = t.casters.size(), E = t.edges.size(), V = t.positions.size();
  tiles_ = uint32_t(scene.frame_host.tiles_x) * uint32_t(scene.frame_host.tiles_y);
  auto buffer = [&](size_t bytes, cl_mem_flags extra = 0) {
    return cl::Buffer(ctx, CL_MEM_READ_WRITE | extra, std::max<size_t>(bytes, 16));
  };
  facing_buf_ = buffer(sizeof(cl_int) * C);
  multiplicity_ = buffer(sizeof(cl_int) * E);
  plane_buf_ = buffer(sizeof(cls_float4) * (2 * E + V));
  polygon_buf_ = buffer(sizeof(ClsShadowPolygon) * (2 * C + E));
  depth_buf_ = buffer(sizeof(ClsTileDepth) * tiles_);
  // each tile's runs of 8 pixels (shadow_count_x8's work-items), where they fit a list entry's 32 run bits
  const size_t runs = tile_ == 8 || tile_ == 16 ? tile_ * tile_ / 8 : 0;
  run_depth_buf_ = buffer(sizeof(ClsTileDepth) * tiles_ * runs);
  tile_count_ = buffer(sizeof(cl_uint) * tiles_, CL_MEM_ALLOC_HOST_PTR);
  tile_offset_ = buffer(sizeof(cl_uint) * (tiles_ + 1), CL_MEM_ALLOC_HOST_PTR);
  tile_fill_ = buffer(sizeof(cl_uint) * tiles_);
  tile_constant_ = buffer(sizeof(cl_int) * tiles_);
  stats_buf_ = buffer(sizeof(cl_uint) * CLS_SVS_COUNT, CL_MEM_ALLOC_HOST_PTR);
  // [0]: the sides shadow_edges listed; [1], [2]: shadow_polygons' slots written and polygons with a weight
  emitted_buf_ = buffer(sizeof(cl_uint) * 4, CL_MEM_ALLOC_HOST_PTR);
  live_edges_ = buffer(sizeof(cl_uint) * E);
  list_capacity_ = 1;
  tile_list_ = buffer(sizeof(cl_uint));
  tile_groups_ = buffer(sizeof(cl_uint));
  pair_capacity_ = std::max<size_t>(1024, 4 * (C + E));  // grown when a frame needs more
  pair_buf_ = buffer(sizeof(cl_uint4) * pair_capacity_);
  eye_at_.resize(volumes.lights.size());
}

void ShadowVolumesPass::enqueue(FrameContext& frame) {
  cl::CommandQueue& q = frame.queue;
  const ShadowTopology& t = volumes_.topology;
  const cl_uint C = cl_uint(t.casters.size()), E = cl_uint(t.edges.size()), V = cl_uint(t.positions.size());
  const ClsFrame& fr = scene_.frame_host;
  const float eps = float(t.epsilon);
  NamedEvents ev;
  double auto_ms = 0, eye_ms = 0, offsets_ms = 0;
  bool any_auto = false, any_eye = false;
  const glm::dvec3 eye(fr.eye.x, fr.eye.y, fr.eye.z);
  stats_.clear();
  // Per 32-bit shadow plane (shadow_planes.h), the bits a light's count leaves as they are.
  uint32_t keep_plane[2] = {uint32_t(volumes_.raycast_bits), uint32_t(volumes_.raycast_bits >> 32)};

  set_args(tile_depth_, buffers_.vis, scene_.frame, depth_buf_, run_depth_buf_);
  if (layers_) {  // the ranges span the layers' depths too (HAS_LAYERS)
    tile_depth_.setArg(4, layers_->slots);
    tile_depth_.setArg(5, layers_->counts);
    tile_depth_.setArg(6, layers_->capacity);
  }
  launch(q, tile_depth_, tiles_, ev, "shadow_tile_depth");
  const uint32_t layered = layers_ ? layers_->listed_pixels() : 0;

  for (const ShadowVolumeScene::VolumeLight& vl : volumes_.lights) {
    // the light's plane and its bit there: the kernels write `bit` of the buffer they are given
    uint32_t& keep = keep_plane[vl.bit / 32];
    const cl_uint bit = cl_uint(vl.bit % 32);
    ShadowLightStats st;
    st.light = vl.index;
    st.bit = vl.bit;
    // z-fail's count behind a point is the z-pass count in front of it plus
    // the volumes that hold the eye (every ray starts there, and W = 0 at
    // infinity): in perspective, where that number is clear of ties, the
    // lists are z-pass's and the number starts every tile's count
    // Neither the eye nor a light moves within a renderer: the count is
    // taken once, on the first frame, and kept.
    const size_t li = size_t(&vl - volumes_.lights.data());
    const bool eye_counts = !orthographic_ && options_.zfail_from_eye;
    const bool wants_count = !orthographic_ && (vl.light.shadow_method == ShadowMethod::Auto ||
                                                (vl.light.shadow_method == ShadowMethod::ZFail && eye_counts));
    if (wants_count && !eye_at_[li]) {
      const auto t0 = Clock::now();
      eye_at_[li] = count_volumes_at(t, vl.light, eye);
      (vl.light.shadow_method == ShadowMethod::Auto ? auto_ms : eye_ms) += ms_since(t0);
      (vl.light.shadow_method == ShadowMethod::Auto ? any_auto : any_eye) = true;
    }
    const VolumeCount at_eye = eye_at_[li].value_or(VolumeCount{});
    switch (vl.light.shadow_method) {
      case ShadowMethod::ZFail: st.zfail = true; break;
      case ShadowMethod::ZPass: st.zfail = false; break;
      default:  // auto: z-fail where the eye lies inside a volume (docs/decisions.md)
        st.zfail = orthographic_ || at_eye.volumes > 0;
    }
    st.from_eye = st.zfail && eye_counts && at_eye.clear;
    st.eye_volumes = st.from_eye ? at_eye.volumes : 0;
    const bool counts_behind = st.zfail && !st.from_eye;  // the kernels' z-fail: far caps, polygons behind P
    const cl_float4 light{{vl.vector.x, vl.vector.y, vl.vector.z, vl.vector.w}};
    cl_uint written = 0;  // the polygons shadow_polygons wrote (densely)
    cl_uint polygons = 0;  // its work-items: every caster, the sides, far caps where counted behind
    cl_uint sides = 0;    // the edges whose multiplicity is not 0 (shadow_edges lists them)
    if (C > 0) {
      set_args(facing_, volumes_.casters, volumes_.positions, light, C, facing_buf_);
      launch(q, facing_, C, ev, "shadow_geometry");
      const cl_uint zero = 0;
      cl::Event e;
      q.enqueueFillBuffer(emitted_buf_, zero, 0, 3 * sizeof(cl_uint), nullptr, &e);
      ev.add("shadow_geometry", e);
      set_args(edges_, volumes_.edges, volumes_.incidence, facing_buf_, E, multiplicity_, live_edges_, emitted_buf_);
      launch(q, edges_, E, ev, "shadow_geometry");
      set_args(planes_, volumes_.edges, volumes_.positions, light, scene_.frame, E, V, plane_buf_);
      launch(q, planes_, size_t(E) + V, ev, "shadow_geometry");
      q.enqueueReadBuffer(emitted_buf_, CL_TRUE, 0, sizeof(cl_uint), &sides);
      polygons = C + sides + (counts_behind && vl.light.type != LightType::Directional ? C : 0);
      const cl_uint skip_drawn = !counts_behind;  // z-pass: a drawn cap is the point's own (own_cap_count)
      set_args(polygons_, volumes_.casters, facing_buf_, volumes_.edges, multiplicity_, volumes_.positions,
               plane_buf_, light, scene_.frame, C, E, V, live_edges_, sides, polygons, stream_.tile_count,
               stream_.setup(), skip_drawn, emitted_buf_, polygon_buf_);
      launch(q, polygons_, polygons, ev, "shadow_geometry");
      cl_uint emitted[3];
      q.enqueueReadBuffer(emitted_buf_, CL_TRUE, 0, sizeof(emitted), emitted);
      written = emitted[1];
      st.polygons = emitted[2];
    }
    // binning: the pairs and counts, the scan (host), the lists
    const cl_uint zfail = counts_behind, cull = options_.depth_cull, spans = options_.row_spans;
    const cl_uint bin_items = written;
    double host_ms = 0;
    uint32_t slots = 0;
    for (;;) {  // once, or twice when the pair buffer had to grow
      cl::Event e;
      const cl_uint zero = 0;
      for (cl::Buffer* b : {&tile_count_, &tile_fill_}) {
        q.enqueueFillBuffer(*b, zero, 0, sizeof(cl_uint) * tiles_, nullptr, &e);
        ev.add("shadow_bin", e);
      }
      const cl_int start = st.eye_volumes;  // every tile's count starts from the eye's
      q.enqueueFillBuffer(tile_constant_, start, 0, sizeof(cl_int) * tiles_, nullptr, &e);
      ev.add("shadow_bin", e);
      q.enqueueFillBuffer(stats_buf_, zero, 0, sizeof(cl_uint) * CLS_SVS_COUNT, nullptr, &e);
      ev.add("shadow_bin", e);
      set_args(bin_, polygon_buf_, bin_items, depth_buf_, run_depth_buf_, scene_.frame, zfail, cull, spans, eps, tile_count_, tile_constant_,
               pair_buf_, cl_uint(pair_capacity_), stats_buf_);
      if (bin_items) launch(q, bin_, bin_items, ev, "shadow_bin");
      q.finish();
      const auto t0 = Clock::now();
      cl_uint sv[CLS_SVS_COUNT];
      q.enqueueReadBuffer(stats_buf_, CL_TRUE, 0, sizeof(sv), sv);
      st.pairs = sv[CLS_SVS_PAIRS];
      st.kept = sv[CLS_SVS_KEPT];
      st.met = sv[CLS_SVS_MET];
      st.constant = sv[CLS_SVS_CONSTANT];
      slots = sv[CLS_SVS_SLOTS];
      host_ms += ms_since(t0);
      if (slots >= 0xFFFFFF00u) throw RenderError("too many shadow polygon-tile pairs in one frame");
      if (slots <= pair_capacity_) break;
      pair_capacity_ = size_t(slots) + slots / 4;  // room for a moving camera
      pair_buf_ = cl::Buffer(stream_.context, CL_MEM_READ_WRITE, sizeof(cl_uint4) * pair_capacity_);
    }
    const auto t0 = Clock::now();
    auto* counts = static_cast<cl_uint*>(q.enqueueMapBuffer(tile_count_, CL_TRUE, CL_MAP_READ, 0, 4 * tiles_));
    auto* offs = static_cast<cl_uint*>(
        q.enqueueMapBuffer(tile_offset_, CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION, 0, 4 * (size_t(tiles_) + 1)));
    uint64_t sum = 0;
    for (uint32_t k = 0; k < tiles_; ++k) {
      offs[k] = uint32_t(sum);
      sum += counts[k];
    }
    offs[tiles_] = uint32_t(sum);
    q.enqueueUnmapMemObject(tile_count_, counts);
    q.enqueueUnmapMemObject(tile_offset_, offs);
    if (sum > list_capacity_) {
      list_capacity_ = size_t(sum) + sum / 4;
      tile_list_ = cl::Buffer(stream_.context, CL_MEM_READ_WRITE, 4 * list_capacity_);
      tile_groups_ = cl::Buffer(stream_.context, CL_MEM_READ_WRITE, 4 * list_capacity_);
    }
    offsets_ms += host_ms + ms_since(t0);
    if (slots) {
      set_args(scatter_, pair_buf_, cl_uint(slots), tile_offset_, tile_fill_, tile_list_, tile_groups_);
      launch(q, scatter_, slots, ev, "shadow_bin");
    }
    if (eight_wide_)  // the same arguments, with the lists' runs of 8 after the lists
      set_args(count_, buffers_.vis, scene_.positions, scene_.triangles_buffer, stream_.setup(), scene_.frame,
               polygon_buf_, tile_offset_, tile_list_, tile_groups_, tile_constant_, volumes_.triangle_caster,
               volumes_.casters, facing_buf_, volumes_.positions, zfail, eps, bit, cl_uint(keep),
               buffers_.shadow_plane(vl.bit));
    else
      set_args(count_, buffers_.vis, scene_.positions, scene_.triangles_buffer, stream_.setup(), scene_.frame,
               polygon_buf_, tile_offset_, tile_list_, tile_constant_, volumes_.triangle_caster, volumes_.casters,
               facing_buf_, volumes_.positions, zfail, eps, bit, cl_uint(keep), buffers_.shadow_plane(vl.bit));
    keep |= 1u << bit;
    launch(q, count_, size_t(tiles_) * tile_ * tile_ / (eight_wide_ ? 8 : 1), ev, "shadow_count");
    if (layered > 0) {
      const DeviceLayers& L = *layers_;
      if (eight_wide_)  // layer_shadow_count_x8 also skips what tile_groups rule out
        set_args(layer_count_, L.pixels, layered, L.counts, L.slots, L.capacity, scene_.positions,
                 scene_.triangles_buffer, L.stream.setup(), scene_.frame, polygon_buf_, tile_offset_, tile_list_,
                 tile_groups_, tile_constant_, zfail, eps, bit, cl_uint(keep & ~(1u << bit)), L.shadow_plane(vl.bit));
      else
        set_args(layer_count_, L.pixels, layered, L.counts, L.slots, L.capacity, scene_.positions,
                 scene_.triangles_buffer, L.stream.setup(), scene_.frame, polygon_buf_, tile_offset_, tile_list_,
                 tile_constant_, zfail, eps, bit, cl_uint(keep & ~(1u << bit)), L.shadow_plane(vl.bit));
      launch(q, layer_count_, eight_wide_ ? (layered + 7) / 8 : layered, ev, "layer_shadow_count");
    }
    last_count_ = written;
    stats_.push_back(st);
  }
  q.finish();
  if (any_auto) frame.times.host("shadow_auto", auto_ms);
  if (any_eye) frame.times.host("shadow_eye", eye_ms);
  for (const char* name : ev.order) {
    double ms = 0;
    for (const cl::Event& e : ev.events[name]) ms += event_ms(e);
    frame.times.host(name, ms);
    if (std::string(name) == "shadow_bin") frame.times.host("shadow_bin_offsets", offsets_ms);
  }
  for (const ShadowLightStats& st : stats_) {  // for the render report
    ShadowStats r;
    r.light = st.light;
    r.method = st.zfail ? "zfail" : "zpass";
    r.polygons = st.polygons;
    r.pairs = st.pairs, r.met = st.met, r.kept = st.kept, r.constant = st.constant;
    frame.frame.shadows.push_back(r);
  }
}

void ShadowVolumesPass::count_layers(const cl::Program& program, DeviceLayers& layers) {
  layers_ = &layers;
  layer_count_ = cl::Kernel(program, eight_wide_ ? "layer_shadow_count_x8" : "layer_shadow_count");
}

std::vector<ClsShadowPolygon> ShadowVolumesPass::last_polygons(cl::CommandQueue& q) const {
  std::vector<ClsShadowPolygon> v(last_count_);
  if (!v.empty()) q.enqueueReadBuffer(polygon_buf_, CL_TRUE, 0, sizeof(ClsShadowPolygon) * v.size(), v.data());
  return v;
}

}  // namespace clshade::cl_runtime
