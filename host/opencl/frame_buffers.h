// The buffers the passes of a frame hand to each other (host/opencl/passes/):
// which exist, and how large, is decided by Features. Kept between frames
// and shared by a renderer's two programs (linear and 8-bit output).
#pragma once
#include <CL/opencl.hpp>

#include "opencl/device_scene.h"
#include "opencl/specialisation.h"
#include "opencl/tile_record.h"

namespace clshade::cl_runtime {

struct FrameBuffers {
  cl::Buffer clip;         // float4 per vertex: transform → setup, raster, shade
  // Features::vertex_lit_stride() float4 per vertex (D, Sp front; D, Sp back;
  // then the same for each shadowed light): light_vertices → shade
  cl::Buffer vertex_lit;
  // Features::poly_colour_stride() float4 per polygon (front, back; then each
  // shadowed light's): light_polygons → shade
  cl::Buffer poly_colour;
  cl::Buffer vis;          // ulong per pixel (depth bits << 32 | triangle): clear, raster → shade
  bool vis_clear = false;  // vis holds background everywhere (shade cleared it): clear can skip
  TileRecord tiles;        // per screen tile, the last frame that drew in it: raster → shade, clear
  cl::Buffer hdr;          // float4 per pixel, linear: shade → image_max, map_encode, readback
  cl::Buffer ldr;          // uchar4 per pixel, RGBA8: shade or map_encode → readback
  cl::Buffer partial;      // float per work-group of image_max: image_max → image_max_host
  // uint per pixel, bit k: the visible point is in shadow for the k-th shadowed
  // light (CLS_LIGHT_SHADOW_BIT); 0 for background: the shadow passes → shade.
  // One element when the scene has no shadowed light. With more than 32
  // (Features::shadow_words() 2), bits 32-63 in a second plane after the
  // first (shadow_planes.h), which shadow_mask_hi views.
  cl::Buffer shadow_mask;
  cl::Buffer shadow_mask_hi;
  // The plane of shadow bit `bit`: shadow_mask below 32, else shadow_mask_hi.
  const cl::Buffer& shadow_plane(uint32_t bit) const { return bit < 32 ? shadow_mask : shadow_mask_hi; }

  // vertex_lit and poly_colour hold one element where Features leaves their
  // pass out (OpenCL refuses zero-sized buffers; shade still takes them).
  FrameBuffers(cl::Context& context, const DeviceScene& scene, const Features& features);
  // Allocates hdr and ldr, where a frame of this output needs them.
  void allocate_outputs(cl::Context& context, const DeviceScene& scene, const Features& features);
};

}  // namespace clshade::cl_runtime
