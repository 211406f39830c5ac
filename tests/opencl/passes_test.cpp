// The frame as the list of passes Features enables (host/opencl/passes/):
// which passes run, in which order, under which names (the report's and the
// bench's), and the backend interface both backends sit behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "backend/backend.h"
#include "base/errors.h"
#include "opencl/renderer.h"
#include "opencl/specialisation.h"
#include "reference/renderer.h"
#include "scene/loader.h"
#include "support/kernel_harness.h"

using namespace clshade;

namespace {

Scene small_scene(const std::string& name) {
  Scene s = load_scene_file(std::string(CLSHADE_SOURCE_DIR) + "/scenes/" + name);
  s.image.width = 64;
  s.image.height = 48;
  return s;
}

std::vector<std::string> names(const Frame& f) {
  std::vector<std::string> n;
  for (const PassTime& p : f.passes) n.push_back(p.name);
  return n;
}

using Names = std::vector<std::string>;

}  // namespace

TEST(Passes, EveryModelPresentRunsBothLightingPassesAndClearsOnlyOnce) {
  const Scene scene = small_scene("shading_models.json");  // flat, Gouraud and Phong objects
  const SceneGeometry geometry = build_scene_geometry(scene);
  OpenCLRenderer r(clshade::testing::runtime(), scene, geometry);
  const Names first = {"transform", "light_vertices", "light_polygons", "clear", "setup", "tile_offsets",
                       "raster", "shade", "readback"};
  EXPECT_EQ(names(r.render(FrameOutput::Rgba8)), first);
  Names later = first;
  later.erase(later.begin() + 3);  // shade left the visibility buffer clear
  EXPECT_EQ(names(r.render(FrameOutput::Rgba8)), later);
  EXPECT_EQ(names(r.render(FrameOutput::Linear)), later);  // the other program shares the buffers
}

TEST(Passes, KeptVisibilityIsClearedEveryFrame) {
  const Scene scene = small_scene("shading_models.json");
  const SceneGeometry geometry = build_scene_geometry(scene);
  KernelOptions o;
  o.keep_visibility = true;
  OpenCLRenderer r(clshade::testing::runtime(), scene, geometry, o);
  for (int i = 0; i < 2; ++i) {
    const Names n = names(r.render(FrameOutput::Linear));
    EXPECT_EQ(std::count(n.begin(), n.end(), "clear"), 1) << "frame " << i;
  }
}

TEST(Passes, OnlyTheModelsPresentAreLitUnlessGeneric) {
  Scene scene = small_scene("shading_models.json");
  for (Object& o : scene.objects) o.shading = Shading::Phong;
  const SceneGeometry geometry = build_scene_geometry(scene);
  OpenCLRenderer phong(clshade::testing::runtime(), scene, geometry);
  EXPECT_EQ(names(phong.render(FrameOutput::Rgba8)),
            (Names{"transform", "clear", "setup", "tile_offsets", "raster", "shade", "readback"}));
  KernelOptions generic;
  generic.specialise = false;
  OpenCLRenderer all(clshade::testing::runtime(), scene, geometry, generic);
  const Names n = names(all.render(FrameOutput::Rgba8));
  EXPECT_EQ(std::count(n.begin(), n.end(), "light_vertices"), 1);
  EXPECT_EQ(std::count(n.begin(), n.end(), "light_polygons"), 1);
}

TEST(Passes, ScaleImageMapsAfterShadeOnlyForEightBitFrames) {
  const Scene scene = small_scene("mapping_scale_image.json");
  ASSERT_EQ(scene.image.mapping, Mapping::ScaleImage);
  const SceneGeometry geometry = build_scene_geometry(scene);
  OpenCLRenderer r(clshade::testing::runtime(), scene, geometry);
  const Names n8 = names(r.render(FrameOutput::Rgba8));
  const Names tail(n8.end() - 5, n8.end());
  EXPECT_EQ(tail, (Names{"shade", "image_max", "image_max_host", "map_encode", "readback"}));
  const Names linear = names(r.render(FrameOutput::Linear));
  EXPECT_EQ(std::count(linear.begin(), linear.end(), "image_max"), 0);
  EXPECT_EQ(linear.back(), "readback");
}

// One decision each: the defines, the passes and the buffers read the same predicate.
TEST(Features, DefinesFollowTheDecisions) {
  Scene scene = small_scene("shading_models.json");
  const SceneGeometry geometry = build_scene_geometry(scene);
  using cl_runtime::Features;
  const Features f = Features::of(scene, geometry, {}, FrameOutput::Rgba8);
  EXPECT_TRUE(f.lights_vertices() && f.lights_polygons());
  EXPECT_FALSE(f.shade_writes_linear());
  EXPECT_NE(f.defines().find("#define SHADE_OUTPUT_LDR 1\n"), std::string::npos);
  const Features lin = Features::of(scene, geometry, {}, FrameOutput::Linear);
  EXPECT_NE(lin.defines().find("#define SHADE_OUTPUT_LDR 0\n"), std::string::npos);
  for (Object& o : scene.objects) o.shading = Shading::Flat;
  const Features flat = Features::of(scene, build_scene_geometry(scene), {}, FrameOutput::Rgba8);
  EXPECT_FALSE(flat.lights_vertices());
  EXPECT_NE(flat.defines().find("#define HAS_GOURAUD 0\n"), std::string::npos);
  EXPECT_NE(flat.defines().find("#define HAS_FLAT 1\n"), std::string::npos);
  scene.image.mapping = Mapping::ScaleImage;
  const Features scaled = Features::of(scene, geometry, {}, FrameOutput::Rgba8);
  EXPECT_TRUE(scaled.shade_writes_linear() && scaled.maps_after_shade());
  EXPECT_THROW(cl_runtime::program_defines(scaled.uses, scaled.options, true), RenderError);
}

TEST(Backend, HostBackendIsTheReference) {
  const Scene scene = small_scene("shading_models.json");
  const SceneGeometry geometry = build_scene_geometry(scene);
  const std::unique_ptr<Backend> host = open_backend("host");
  EXPECT_EQ(host->name(), "host");
  const std::unique_ptr<SceneRenderer> r = host->load(scene, geometry);
  r->prepare(FrameOutput::Rgba8);
  EXPECT_EQ(r->variant(), "reference");
  EXPECT_TRUE(r->program_info().cache.empty());
  const Frame f = r->render(FrameOutput::Rgba8);
  EXPECT_TRUE(f.rgba8.empty());  // mapped by the image writers
  EXPECT_EQ(f.linear.rgb, render_reference(scene, geometry).frame.linear.rgb);
  EXPECT_THROW(r->visibility(), RenderError);
  EXPECT_THROW(open_backend("vulkan"), RenderError);
}

TEST(Backend, OpenCLBackendGivesTheRenderersFrames) {
  const Scene scene = small_scene("shading_models.json");
  const SceneGeometry geometry = build_scene_geometry(scene);
  const std::unique_ptr<Backend> cl = open_backend("opencl");
  EXPECT_EQ(cl->name(), "opencl");
  EXPECT_FALSE(cl->device().empty());
  const std::unique_ptr<SceneRenderer> r = cl->load(scene, geometry);
  r->prepare(FrameOutput::Rgba8);
  const std::string cache = r->program_info().cache;
  EXPECT_TRUE(cache == "memory" || cache == "disk" || cache == "driver" || cache == "built") << cache;
  OpenCLRenderer direct(clshade::testing::runtime(), scene, geometry);
  EXPECT_EQ(r->render(FrameOutput::Rgba8).rgba8, direct.render(FrameOutput::Rgba8).rgba8);
  EXPECT_EQ(r->variant(), direct.variant());
}
