// The reference's shadows on a real mesh (label stress: a few seconds each):
// CGAL's armadillo (52 000 triangles) on a floor under one shadowed light,
// rendered with the chapter's scan-line shadows and with the exact ray test.
// The two shadow masks may differ only at shadow boundaries; the times of
// both methods are printed (docs/accuracy.md, "Shadows").
#include <gtest/gtest.h>

#include <cstdio>

#include "base/timing.h"
#include "geometry/scene_geometry.h"
#include "reference/renderer.h"
#include "reference/scanline_shadows.h"
#include "reference/shadow_rays.h"
#include "scene/loader.h"
#include "support/cgal_data.h"

using namespace clshade;

namespace {

double pass_ms(const ReferenceFrame& f, const std::string& name) {
  for (const PassTime& p : f.frame.passes)
    if (p.name == name) return p.ms;
  return -1;
}

// The armadillo of tools/bench/armadillo.json standing on a floor, lit by a
// spot (the shadowed light) and a point light without shadows.
Scene armadillo_on_a_floor(const std::string& mesh, int width, int height) {
  Scene scene = parse_scene(R"({
    "image": {"width": 320, "height": 240, "background": [0.05, 0.05, 0.07]},
    "camera": {"eye": [0, 0.9, 3.7], "target": [0, -0.1, 0], "fovy": 45, "near": 0.1, "far": 100},
    "ambient": [0.2, 0.2, 0.2],
    "lights": [
      {"type": "spot", "position": [1.2, 3, 1.5], "direction": [-0.35, -0.85, -0.4], "exponent": 4,
       "cutoff": 40, "intensity": [0.9, 0.9, 0.8], "shadows": true},
      {"type": "point", "position": [-3, 2, 3], "intensity": [0.3, 0.3, 0.35]}
    ],
    "materials": {"clay": {"ka": 0.2, "kd": 0.6, "ks": 0.3, "n": 30, "Od": [0.8, 0.6, 0.4]},
                  "floor": {"ka": 0.2, "kd": 0.7, "Od": [0.7, 0.7, 0.7]}},
    "objects": [
      {"mesh": "armadillo.off", "material": "clay",
       "transform": {"translate": [0, -0.318, 0], "rotate": [0, 1, 0, 180], "scale": 0.0148}},
      {"mesh": {"primitive": "plane", "size": 8}, "material": "floor",
       "transform": {"translate": [0, -0.95, 0]}}
    ]
  })", "armadillo_shadows", "");
  std::get<MeshFile>(scene.objects.at(0).mesh).path = mesh;
  scene.image.width = width;
  scene.image.height = height;
  return scene;
}

}  // namespace

TEST(ShadowStress, ArmadilloScanlineAgreesWithRays) {
  const std::string mesh = clshade::testing::cgal_mesh("armadillo.off");
  ASSERT_FALSE(mesh.empty()) << "CGAL's armadillo is not available: " << clshade::testing::kCgalArchive
                             << " is missing (tools/install_deps.sh installs Debian's libcgal-demo)";
  for (const auto& [W, H] : {std::pair{320, 240}, std::pair{640, 480}}) {
    const Scene scene = armadillo_on_a_floor(mesh, W, H);
    const SceneGeometry geometry = build_scene_geometry(scene);
    const auto t0 = Clock::now();
    const ref::ShadowCasters casters(scene, geometry);
    const double bvh_ms = ms_since(t0);
    ASSERT_TRUE(ref::use_scanline_shadows(casters));
    const ReferenceFrame scan = render_reference(scene, geometry, &casters);
    const ReferenceFrame rays = render_reference(scene, geometry, &casters, /*force_ray_test=*/true);
    ASSERT_EQ(scan.shadow_method, "scanline");
    ASSERT_EQ(rays.shadow_method, "raycast");
    EXPECT_EQ(scan.triangle, rays.triangle);
    // Pixels whose bits differ must lie on a shadow boundary: a 4-neighbour
    // differs in the ray test's own mask.
    size_t shadowed = 0, differ = 0, off_boundary = 0;
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) {
        const size_t p = size_t(j) * W + i;
        shadowed += rays.shadow[p] != 0;
        if (scan.shadow[p] == rays.shadow[p]) continue;
        ++differ;
        bool boundary = false;
        for (const auto& [di, dj] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
          const int ni = i + di, nj = j + dj;
          if (ni >= 0 && nj >= 0 && ni < W && nj < H) boundary |= rays.shadow[size_t(nj) * W + ni] != rays.shadow[p];
        }
        off_boundary += !boundary;
      }
    std::printf("armadillo %dx%d, %zu casting triangles: BVH %.1f ms; scan-line shadows %.1f ms, ray test %.1f ms "
                "(frame %.0f / %.0f ms); %zu shadowed pixels, %zu differ (%zu off a boundary)\n",
                W, H, casters.size(), bvh_ms, pass_ms(scan, "shadows"), pass_ms(rays, "shadows"),
                pass_ms(scan, "raster") + pass_ms(scan, "shadows") + pass_ms(scan, "shade"),
                pass_ms(rays, "raster") + pass_ms(rays, "shadows") + pass_ms(rays, "shade"), shadowed, differ,
                off_boundary);
    EXPECT_GT(shadowed, size_t(W) * H / 20);
    EXPECT_EQ(off_boundary, 0u);
    EXPECT_LE(differ, size_t(W + H) / 10);  // a few per boundary row at most
  }
}
