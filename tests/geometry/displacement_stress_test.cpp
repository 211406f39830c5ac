// Displacement that folds the surface (SPEC §6; label stress): a noisy height
// map with scale −2.5 on the unit sphere, so vertices with heights above 0.4
// pass through the centre while their neighbours stay outside, and many
// triangles turn inside out. The geometry must stay
// finite with unit normals, and both backends must draw it without NaN and
// agree by clshade check's rule.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <fmt/format.h>
#include <OpenImageIO/imageio.h>
#include "geometry/scene_geometry.h"
#include "scene/loader.h"
#include "support/backend_harness.h"
#include "verify/check.h"

using namespace clshade;
namespace fs = std::filesystem;

namespace {

std::string noise_map() {
  const fs::path dir = fs::temp_directory_path() / fmt::format("clshade_displacement_stress_{}", ::getpid());
  fs::create_directories(dir);
  const std::string path = (dir / "noise.exr").string();
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> value(0, 1);
  std::vector<float> texels(16 * 16);
  for (float& t : texels) t = value(rng);
  auto out = OIIO::ImageOutput::create(path);
  EXPECT_TRUE(out && out->open(path, OIIO::ImageSpec(16, 16, 1, OIIO::TypeDesc::FLOAT)));
  EXPECT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, texels.data()));
  out->close();
  return path;
}

size_t non_finite(const Image& im) {
  size_t n = 0;
  for (float v : im.rgb) n += !std::isfinite(v);
  return n;
}

}  // namespace

TEST(DisplacementStress, FoldedSurfaceRendersWithoutNaN) {
  const std::string map = noise_map();
  for (const char* shading : {"phong", "gouraud", "flat"}) {
    const std::string text = fmt::format(R"({{
      "format": "clshade-scene/1",
      "image": {{ "width": 160, "height": 120 }},
      "camera": {{ "eye": [0, 0, 6], "target": [0, 0, 0], "fovy": 40 }},
      "ambient": [0.2, 0.2, 0.2],
      "lights": [ {{ "type": "point", "position": [3, 4, 6] }} ],
      "materials": {{ "m": {{ "ka": 0.2, "kd": 0.6, "ks": 0.4, "n": 20 }} }},
      "objects": [ {{ "mesh": {{ "primitive": "sphere", "subdivisions": 2 }}, "material": "m", "shading": "{}",
                      "cull": "none",
                      "displacement": {{ "file": "{}", "scale": -2.5, "subdivide": 2, "mapping": "spherical",
                                        "wrap": "mirror" }} }} ]
    }})",
                                         shading, map);
    const Scene scene = parse_scene(text, "folded.json", "");
    const SceneGeometry g = build_scene_geometry(scene);
    ASSERT_EQ(g.reports[0].displacement->triangles_after, 320u * 16);
    size_t bad = 0;
    for (const DrawVertex& v : g.vertices)
      bad += !(std::isfinite(v.position.x + v.position.y + v.position.z) && std::abs(glm::length(v.normal) - 1) < 1e-12);
    for (const DrawPolygon& p : g.polygons) bad += !std::isfinite(p.normal.x + p.normal.y + p.normal.z);
    EXPECT_EQ(bad, 0u) << "non-finite positions or non-unit normals";
    // Folded: triangles facing the centre although the sphere's faced out.
    size_t inverted = 0;
    for (const DrawTriangle& t : g.triangles) {
      const glm::dvec3 a = g.vertices[t.v[0]].position, b = g.vertices[t.v[1]].position,
                       c = g.vertices[t.v[2]].position;
      inverted += glm::dot(glm::cross(b - a, c - a), a + b + c) < 0;
    }
    EXPECT_GT(inverted, g.triangles.size() / 10);
    const CheckResult r = check_scene(clshade::testing::opencl_backend(), scene, g, {});
    std::printf("[folded sphere, %s] %zu triangles (%zu inverted, %zu left of zero area); all: max %.3g, %zu values off by >1 "
                "(%.4f%%); smooth: worst 8-bit difference %d\n",
                shading, g.triangles.size(), inverted, g.reports[0].displacement->zero_area_after, r.comparison.all.max_abs,
                r.comparison.all.count_8bit_off, 100 * r.comparison.all.share_8bit_off, r.worst_smooth_8bit);
    EXPECT_EQ(non_finite(r.kernel.linear), 0u) << shading;
    EXPECT_EQ(non_finite(r.reference.frame.linear), 0u) << shading;
    EXPECT_TRUE(r.passes(1, 0.001)) << shading;
  }
}
