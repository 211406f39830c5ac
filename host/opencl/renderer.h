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
#include "opencl/texel_store.h"
#include "scene/scene.h"

namespace clshade {

// The source of the render program for these features (defines and every
// kernel file); what OpenCLRenderer builds.
std::string render_program_source(const cl_runtime::Features& features);

// Builds (into the program caches, returning once built) the program a
// renderer of this scene will ask for, where the scene alone settles it
// (Features::of_scene), so the build can run while the scene's geometry is
// still being built on another thread; else does nothing. Errors are left
// to the renderer, which reports them when it builds.
void prebuild_render_program(cl_runtime::Runtime& rt, const Scene& scene, const cl_runtime::KernelOptions& options,
                             FrameOutput output);

class OpenCLRenderer {
 public:
  // `textures`: the texel stores shared with other renderers of rt's context
  // (opencl/texel_store.h); null: this renderer builds its own.
  OpenCLRenderer(cl_runtime::Runtime& rt, const Scene& scene, const SceneGeometry& geometry,
                 const cl_runtime::KernelOptions& options = {}, cl_runtime::TexelStoreCache* textures = nullptr);
  ~OpenCLRenderer();
  OpenCLRenderer(const OpenCLRenderer&) = delete;
  OpenCLRenderer& operator=(const OpenCLRenderer&) = delete;

  // Renders one frame. Throws RenderError on an OpenCL failure.
  Frame render(FrameOutput output);

  // Makes sure the program for this output kind is built (timed in build_info()).
  void prepare(FrameOutput output);
  // Compiles the kernels of the passes that run on a clear frame
  // (Pass::runs_on_a_clear_frame: shade and the output passes), by running
  // them once on a visibility buffer filled with background. PoCL compiles
  // a kernel at its first launch, for that launch's local size and grid
  // class, into its disk cache: a helper process calling this while the
  // renderer's own process compiles the frame's first kernels halves a cold
  // first frame's serial compile (docs/performance.md, "Cold start").
  void compile_ahead(FrameOutput output);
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
