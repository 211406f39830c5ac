// The raster stream: triangles → setup (kernels/setup.cl: screen-space edge
// and depth records, how many tiles each touches) → tile_offsets (host: an
// exclusive scan, and each triangle-tile pair's triangle) → raster
// (kernels/raster.cl: per pair, the nearest fragment of each pixel into a
// visibility buffer, depth bits << 32 | triangle).
//
// A frame has one stream: the scene's triangles into FrameBuffers::vis.
// Another set of triangles drawn into another target — shadow polygons
// counted per pixel, transparent fragments in layers — is a second
// RasterStream over its own RasterInput and target, its passes appended to
// the frame where they belong; nothing here knows which triangles it draws.
#pragma once
#include <CL/opencl.hpp>
#include <cstdint>
#include <memory>
#include <vector>

#include "opencl/passes/pass.h"
#include "opencl/tile_record.h"

namespace clshade::cl_runtime {

// What a stream rasterizes: clip-space vertices and the triangles over them
// (with the world positions and objects setup reads for facing and culling).
struct RasterInput {
  const cl::Buffer& clip;       // float4 per vertex
  const cl::Buffer& positions;  // float4 per vertex
  const cl::Buffer& triangles;  // ClsTriangle
  const cl::Buffer& objects;    // ClsObject
  const cl::Buffer& frame;      // ClsFrame
  uint32_t count;               // triangles
};

class RasterStream {
 public:
  // target: the visibility buffer raster writes (cleared by whoever owns it).
  RasterStream(cl::Context& context, const RasterInput& input, cl::Buffer& target);
  // setup, tile_offsets and raster, in that order, with this program's kernels.
  void append_passes(const cl::Program& program, std::vector<std::unique_ptr<Pass>>& frame);
  // ClsSetup per triangle: screen-space records, read by shade too.
  const cl::Buffer& setup() const { return setup_; }

  // The stream's buffers, for its passes (passes/setup.h, tile_offsets.h, raster.h).
  cl::Context& context;
  const RasterInput input;
  cl::Buffer& target;
  cl::Buffer setup_;          // ClsSetup per triangle: setup → raster, shade
  cl::Buffer tile_count;      // uint per triangle: setup → tile_offsets
  cl::Buffer offsets;         // uint per triangle + 1: tile_offsets → raster
  cl::Buffer pair_triangle;   // uint per pair: tile_offsets → raster (grown on demand)
  size_t pair_capacity = 0;
  uint32_t pairs = 0;         // this frame's pairs (tile_offsets → raster)
  TileRecord* tile_record = nullptr;  // the target's (raster marks it); the opaque stream's is FrameBuffers::tiles
  // What its setup and tile_offsets time under (a second stream's differ).
  const char* setup_name = "setup";
  const char* tile_offsets_name = "tile_offsets";
};

}  // namespace clshade::cl_runtime
