// The ray-cast shadow pass measured (docs/performance.md, "Shadows: ray
// casting"): CGAL's armadillo over a floor at 1920×1080 with 1, 2 and 4
// shadowed point lights — the BVH's build, the pass per traversal variant
// and leaf size, rays per second, the frame against the unshadowed one. It
// asserts what must hold whatever the timings: every variant gives the same
// mask bit for bit, and a sample of its pixels agrees with the exact
// definition in double (disagreements only at shadow boundaries).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "opencl/device_scene.h"
#include "opencl/frame_buffers.h"
#include "opencl/kernel_source.h"
#include "opencl/passes/raster.h"
#include "opencl/passes/shadow_raycast.h"
#include "opencl/passes/vertex_stage.h"
#include "opencl/program_cache.h"
#include "opencl/raster_stream.h"
#include "opencl/renderer.h"
#include "scene/loader.h"
#include "support/cgal_data.h"
#include "support/exact_shadows.h"
#include "support/kernel_harness.h"

using namespace clshade;
using namespace clshade::cl_runtime;
using namespace clshade::testing;

namespace {

constexpr int kRounds = 3;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Scene armadillo_scene(int lights) {
  Scene s = load_scene_file(std::string(CLSHADE_SOURCE_DIR) + "/tools/bench/armadillo.json");
  const std::string mesh = cgal_mesh("armadillo.off");
  EXPECT_FALSE(mesh.empty()) << "needs " << kCgalArchive << " (Debian's libcgal-demo)";
  s.objects[0].mesh = MeshFile{mesh};
  const SceneGeometry g = build_scene_geometry(s);
  double floor_y = 1e30;
  for (const DrawVertex& v : g.vertices) floor_y = std::min(floor_y, v.position.y);
  Object floor = s.objects[0];
  Primitive plane;
  plane.kind = "plane";
  floor.mesh = plane;
  floor.transform = Transform{};
  floor.transform.translate = {0, floor_y, 0};
  floor.transform.scale = glm::dvec3(8);
  s.objects.push_back(floor);
  const glm::dvec3 at[4] = {{1.5, 2.5, 2}, {-2, 3, 1}, {0.5, 3, -2}, {2.5, 1.5, -1}};
  s.lights.clear();
  for (int k = 0; k < lights; ++k) {
    Light l;
    l.position = at[k];
    l.intensity = glm::dvec3(0.5);
    l.shadows = true;
    l.shadow_method = ShadowMethod::Raycast;
    s.lights.push_back(l);
  }
  return s;
}

// transform, clear and the raster stream: the visibility the shadow pass reads.
struct Raster {
  Features features;
  cl::Program program;
  DeviceScene scene;
  FrameBuffers buffers;
  RasterStream stream;
  std::vector<std::unique_ptr<Pass>> passes;

  Raster(const Scene& s, const SceneGeometry& g)
      : features(Features::of(s, g, KernelOptions{}, FrameOutput::Linear)),
        program(get_program(runtime(),
                            assemble_program("#define SHADOW_RAYCAST_VARIANTS 1\n" + features.defines(),
                                             render_program_files()),
                            features.build_options())),
        scene(runtime().context, s, g, features),
        buffers(runtime().context, scene, features),
        stream(runtime().context,
               RasterInput{buffers.clip, scene.positions, scene.triangles_buffer, scene.objects, scene.frame,
                           scene.triangles},
               buffers.vis) {
    stream.tile_record = &buffers.tiles;  // raster marks the tiles it draws in (as the renderer wires it)
    passes.push_back(std::make_unique<TransformPass>(program, scene, buffers));
    passes.push_back(std::make_unique<ClearPass>(program, scene, buffers));
    stream.append_passes(program, passes);
  }
  void draw() { run(passes); }
  // Enqueues the passes, waits; the times by name.
  std::vector<PassTime> run(const std::vector<std::unique_ptr<Pass>>& list) {
    Frame frame;
    PassTimes times;
    FrameContext context{runtime().queue, times, frame};
    for (const auto& p : list) p->enqueue(context);
    runtime().queue.finish();
    return times.resolve();
  }
  double time_of(Pass& pass) {
    Frame frame;
    PassTimes times;
    FrameContext context{runtime().queue, times, frame};
    pass.enqueue(context);
    runtime().queue.finish();
    return times.resolve().at(0).ms;
  }
};

struct Variant {
  const char* name;
  ShadowTraversal traversal;
  int max_leaf;
};

}  // namespace

TEST(ShadowRaycastBench, ArmadilloOverAFloor) {
  const Variant variants[] = {{"8 per item, leaf 8", ShadowTraversal::Packet8, 8},  // the renderer's
                              {"8 per item, leaf 4", ShadowTraversal::Packet8, 4},
                              {"16 per item, leaf 8", ShadowTraversal::Packet16, 8},
                              {"1 per item, left first", ShadowTraversal::LeftFirst, 8},
                              {"1 per item, nearer first", ShadowTraversal::NearerFirst, 8}};
  for (int lights : {1, 2, 4}) {
    const Scene s = armadillo_scene(lights);
    const SceneGeometry g = build_scene_geometry(s);
    Raster r(s, g);
    r.draw();
    const std::vector<uint64_t> vis = read_back<uint64_t>(r.buffers.vis, r.scene.pixels());
    const size_t visible = size_t(std::count_if(vis.begin(), vis.end(), [](uint64_t k) { return k != CLS_BACKGROUND_KEY; }));
    std::vector<std::unique_ptr<DeviceShadowRays>> rays;
    std::vector<std::unique_ptr<ShadowRaycastPass>> pass;
    for (const Variant& v : variants) {
      ShadowBvhOptions o;
      o.max_leaf = v.max_leaf;
      rays.push_back(std::make_unique<DeviceShadowRays>(runtime().context, s, g, r.features, o));
      pass.push_back(std::make_unique<ShadowRaycastPass>(r.program, r.scene, r.buffers, r.stream, *rays.back(),
                                                         v.traversal));
    }
    std::vector<std::vector<double>> ms(std::size(variants));
    std::vector<uint32_t> first_mask;
    for (int round = 0; round < kRounds; ++round)  // interleaved: the machine is shared
      for (size_t k = 0; k < std::size(variants); ++k) {
        ms[k].push_back(r.time_of(*pass[k]));
        if (round > 0) continue;
        const std::vector<uint32_t> mask = read_back<uint32_t>(r.buffers.shadow_mask, r.scene.pixels());
        if (k == 0) first_mask = mask;
        else EXPECT_TRUE(mask == first_mask) << variants[k].name << ": not the same mask as " << variants[0].name;
      }
    std::printf("armadillo + floor, 1920x1080, %d shadowed point light(s): %zu triangles (%zu casting), %zu visible pixels\n",
                lights, g.triangles.size(), rays[0]->bvh.triangles.size(), visible);
    for (size_t k = 0; k < std::size(variants); ++k) {
      const double m = median(ms[k]);
      std::printf("  %-22s BVH %5.1f ms (%zu nodes, depth %d)  pass %7.1f ms  %5.2f Mrays/s\n", variants[k].name,
                  rays[k]->bvh.build_ms, rays[k]->bvh.nodes.size(), rays[k]->bvh.depth, m,
                  double(visible) * lights / (m * 1e3));
    }

    // a sample of the pixels against the exact definition
    const CameraMatrices cam = camera_matrices(s.camera, s.image.width, s.image.height);
    const std::vector<uint32_t> casters = casters_of(s, g);
    const double D = diagonal(g), eps = 1e-6 * D;
    size_t tested = 0, shadowed = 0, disagreements = 0, far_from_boundary = 0;
    for (size_t p = 0; p < vis.size(); p += 997) {
      if (vis[p] == CLS_BACKGROUND_KEY) continue;
      const uint32_t own = uint32_t(vis[p]);
      const glm::dvec3 P = visible_point(cam, s, g, own, int(p % s.image.width), int(p / s.image.width));
      for (int k = 0; k < lights; ++k) {
        const Segment seg = shadow_segment(s.lights[k], P, eps, 10 * D);
        const bool host = exactly_shadowed(g, casters, seg), device = (first_mask[p] >> k) & 1u;
        ++tested;
        shadowed += host;
        if (host == device) continue;
        ++disagreements;
        if (boundary_margin(g, casters, seg, own) >= 1e-5 * D) ++far_from_boundary;
      }
    }
    std::printf("  exact definition on %zu sampled pixel-lights: %zu shadowed, %zu disagreements (%zu away from a boundary)\n",
                tested, shadowed, disagreements, far_from_boundary);
    EXPECT_EQ(far_from_boundary, 0u);
    EXPECT_GT(shadowed, tested / 20);

    // the frame: unshadowed, and with the shadow pass (shade does not read the mask yet)
    Scene plain = s;
    for (Light& l : plain.lights) l.shadows = false;
    OpenCLRenderer with(runtime(), s, g), without(runtime(), plain, g);
    std::vector<double> t_with, t_without, t_pass;
    for (int round = 0; round < kRounds; ++round) {
      for (auto* renderer : {&with, &without}) {
        const Frame f = renderer->render(FrameOutput::Rgba8);
        double total = 0, shadow = 0;
        for (const PassTime& pt : f.passes) {
          total += pt.ms;
          if (pt.name == "shadow_raycast") shadow = pt.ms;
        }
        (renderer == &with ? t_with : t_without).push_back(total);
        if (renderer == &with) t_pass.push_back(shadow);
      }
    }
    std::printf("  frame (sum of passes, median of %d): unshadowed %.1f ms, with shadow_raycast %.1f ms (pass %.1f ms)\n",
                kRounds, median(t_without), median(t_with), median(t_pass));
  }
}
