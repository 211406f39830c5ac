// The OpenCL backend: uploads a scene's draw geometry once, builds its
// specialised program once per output kind (cached), then renders frames as
// the list of passes that Features enables (host/opencl/passes/):
//   transform → [light_vertices] → [light_polygons] → clear →
//   setup → tile_offsets (host) → raster → shade →
//   [image_max → image_max_host (host) → map_encode] → readback (host)
// where bracketed passes run only when the scene needs them.
#pragma once
#include <CL/opencl.hpp>
#include <memory>
#include <string>
#include <vector>

#include "backend/frame.h"
#include "geometry/scene_geometry.h"
#include "opencl/program_cache.h"
#include "opencl/runtime.h"
#include "opencl/specialisation.h"
#include "scene/scene.h"

namespace clshade {

class OpenCLRenderer {
 public:
  OpenCLRenderer(cl_runtime::Runtime& rt, const Scene& scene, const SceneGeometry& geometry,
                 const cl_runtime::KernelOptions& options = {});
  ~OpenCLRenderer();
  OpenCLRenderer(const OpenCLRenderer&) = delete;
  OpenCLRenderer& operator=(const OpenCLRenderer&) = delete;

  // Renders one frame. Throws RenderError on an OpenCL failure.
  Frame render(FrameOutput output);

  // Makes sure the program for this output kind is built (timed in build_info()).
  void prepare(FrameOutput output);
  const cl_runtime::BuildInfo& build_info() const { return build_info_; }
  std::string variant() const;
  // The visibility buffer of the last frame: per pixel (depth bits << 32 |
  // triangle), CLS_BACKGROUND_KEY where nothing was drawn (or, with
  // KernelOptions::coverage_count, how many triangles covered the centre).
  // Needs KernelOptions::keep_visibility (or coverage_count).
  std::vector<uint64_t> visibility();
  // The shadow mask of the last frame: per pixel, bit k set where the visible
  // point is in shadow for the k-th shadowed light, k < 64 (FrameBuffers::shadow_mask, both planes);
  // empty when the scene has no shadowed light.
  std::vector<uint64_t> shadow_masks();
  // Tests: per screen tile (row by row, of the kernels' tile size), whether
  // the last frame's raster marked it drawn (passes/raster.h's tile record).
  std::vector<bool> drawn_tiles();
  size_t triangle_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  cl_runtime::BuildInfo build_info_;
};

}  // namespace clshade
