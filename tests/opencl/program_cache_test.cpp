// The program cache's in-process side (host/opencl/program_cache.h): callers
// of one program at once share one build, and the early build's features
// (Features::of_scene) are the renderer's wherever the scene settles them.
#include <gtest/gtest.h>

#include <future>
#include <string>

#include "base/errors.h"
#include "geometry/scene_geometry.h"
#include "opencl/program_cache.h"
#include "opencl/renderer.h"
#include "opencl/specialisation.h"
#include "scene/loader.h"
#include "support/kernel_harness.h"

using namespace clshade;
using clshade::testing::runtime;

namespace {

// A program no other test builds: the in-memory cache is process-wide.
std::string unique_source(const std::string& tag) {
  return "kernel void k_" + tag + "(global float* x) { x[0] = 2.0f; }\n";
}

}  // namespace

// Two threads asking for one program while it builds get the same program
// object: the second waits for the first build instead of building again
// (PoCL would only start it once the first finished: one compiler lock).
TEST(ProgramCache, ConcurrentRequestsShareOneBuild) {
  const std::string src = unique_source("concurrent");
  cl_runtime::BuildInfo a, b;
  auto first = std::async(std::launch::async, [&] { return cl_runtime::get_program(runtime(), src, "-cl-std=CL1.2", &a); });
  auto second = std::async(std::launch::async, [&] { return cl_runtime::get_program(runtime(), src, "-cl-std=CL1.2", &b); });
  const cl::Program pa = first.get(), pb = second.get();
  EXPECT_EQ(pa(), pb());  // one cl_program: built once
  EXPECT_EQ(a.key, b.key);
  EXPECT_GE(a.build_ms, 0.0);
  EXPECT_GE(b.build_ms, 0.0);
  cl_runtime::BuildInfo c;
  const cl::Program pc = cl_runtime::get_program(runtime(), src, "-cl-std=CL1.2", &c);
  EXPECT_EQ(pc(), pa());
  EXPECT_TRUE(c.from_memory);
}

// A build that fails reaches every caller waiting on it, and is not kept:
// the next request builds (and fails) again with the log.
TEST(ProgramCache, FailedBuildIsNotKept) {
  const std::string src = "#line 1 \"broken_shared.cl\"\nkernel void k(global float* x) { x[0] = missing_name; }\n";
  auto attempt = [&] {
    try {
      cl_runtime::get_program(runtime(), src, "-cl-std=CL1.2");
      return std::string("built");
    } catch (const RenderError& e) {
      return std::string(e.what());
    }
  };
  auto first = std::async(std::launch::async, attempt), second = std::async(std::launch::async, attempt);
  for (const std::string& msg : {first.get(), second.get(), attempt()})
    EXPECT_NE(msg.find("missing_name"), std::string::npos) << msg;
}

// Where the scene alone settles the features (no spot, no details), the
// early build's program is the renderer's, byte for byte; with a spot it is
// not built early (the geometry may clear the spot's CLS_LF_CULL).
TEST(ProgramCache, SceneFeaturesMatchTheRenderersWhereSettled) {
  const Scene scene = default_scene();
  const SceneGeometry geometry = build_scene_geometry(scene);
  for (FrameOutput output : {FrameOutput::Rgba8, FrameOutput::Linear}) {
    const auto early = cl_runtime::Features::of_scene(scene, {}, output);
    ASSERT_TRUE(early.has_value());
    const cl_runtime::Features late = cl_runtime::Features::of(scene, geometry, {}, output);
    EXPECT_EQ(render_program_source(*early), render_program_source(late));
    EXPECT_EQ(early->build_options(), late.build_options());
  }
  Scene spot = scene;
  Light l;
  l.type = LightType::Spot;
  l.position = {0, 5, 0};
  l.cutoff = 60.0;  // whether its cone holds every vertex only the geometry says
  spot.lights.push_back(l);
  EXPECT_FALSE(cl_runtime::Features::of_scene(spot, {}, FrameOutput::Rgba8).has_value());
}
