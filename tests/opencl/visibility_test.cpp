// Visibility against the double reference where float used to pick another
// surface (issue 13.1): a synthetic fold (two sheets 1e-5 × the scene's size
// apart at grazing incidence, at sizes 1e3 and 1e-3), where a depth plane
// through snapped vertices put the farther sheet in front; and CGAL's
// Chinese dragon at the bench's view, where 8 sub-pixel bits put pixel
// centres inside a nearer triangle whose silhouette passes 1e-3 pixel away.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "geometry/scene_geometry.h"
#include "kernels/clshade_types.h"
#include "reference/renderer.h"
#include "scene/loader.h"
#include "support/backend_harness.h"
#include "support/cgal_data.h"
#include "verify/check.h"

using namespace clshade;
namespace fs = std::filesystem;

namespace {

struct VisibilityDiff {
  int drawn = 0;    // pixels the reference draws
  int differ = 0;   // pixels where the kernels name another triangle
};

// Kernels against the reference, triangle by triangle, over the whole frame.
VisibilityDiff compare_visibility(const Scene& s, const SceneGeometry& g, std::vector<uint64_t>* keys = nullptr) {
  KernelOptions keep;
  keep.keep_visibility = true;
  std::unique_ptr<SceneRenderer> r = clshade::testing::opencl_backend().load(s, g, keep);
  r->render(FrameOutput::Linear);
  const std::vector<uint64_t> vis = r->visibility();
  const ReferenceFrame ref = render_reference(s, g);
  VisibilityDiff d;
  for (size_t p = 0; p < vis.size(); ++p) {
    const int64_t dev = vis[p] == CLS_BACKGROUND_KEY ? -1 : int64_t(vis[p] & 0xFFFFFFFFu);
    d.drawn += ref.triangle[p] >= 0;
    d.differ += dev != ref.triangle[p];
  }
  if (keys) *keys = vis;
  return d;
}

// A fold: two sheets of small sheared triangles, the upper one `gap` above
// the lower one (gap = 1e-5 × size), seen at `grazing` degrees. The lower
// sheet is larger and listed first, so it would win an exact tie (SPEC §1);
// wherever the upper sheet is drawn (away from its own border) it is nearer
// along every ray, and the kernels must show it, as the reference does.
struct Fold {
  Scene scene;
  SceneGeometry geometry;
  uint32_t upper_first = 0;  // first triangle of the upper sheet
};

Fold make_fold(double size, double grazing_degrees) {
  Fold f;
  Scene& s = f.scene;
  s.image.width = 320;
  s.image.height = 240;
  const double a = grazing_degrees * M_PI / 180;
  const double dist = 4.0 * size;
  s.camera.eye = {0, dist * std::sin(a), dist * std::cos(a)};
  s.camera.target = {0, 0, 0};
  s.camera.up = {0, 1, 0};
  s.camera.fovy = 40;
  s.camera.near = 0.01 * size;
  s.camera.far = 10 * size;
  s.materials.push_back(Material{});
  s.objects.push_back(Object{});

  const double gap = 1e-5 * size;
  std::vector<glm::dvec3> pos;
  std::vector<std::array<uint32_t, 3>> tris;
  auto sheet = [&](double half, int n, double y, double shear) {
    const uint32_t base = uint32_t(pos.size());
    for (int r = 0; r <= n; ++r)
      for (int c = 0; c <= n; ++c)
        pos.push_back({-half + 2 * half * c / n + shear * r / n, y, -half + 2 * half * r / n});
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) {
        const uint32_t v = base + uint32_t(r * (n + 1) + c);
        tris.push_back({v, v + uint32_t(n + 1), v + 1});
        tris.push_back({v + 1, v + uint32_t(n + 1), v + uint32_t(n + 2)});
      }
  };
  sheet(4.0 * size, 37, 0.0, 0.0);
  f.upper_first = uint32_t(tris.size());
  sheet(2.0 * size, 41, gap, 0.13 * size);
  SceneGeometry& g = f.geometry;
  for (const auto& p : pos) g.vertices.push_back({p, {0, 1, 0}, {0, 0}});
  for (uint32_t t = 0; t < tris.size(); ++t) {
    g.triangles.push_back({tris[t], 0, t});
    g.polygons.push_back({{0, 1, 0}, (pos[tris[t][0]] + pos[tris[t][1]] + pos[tris[t][2]]) / 3.0, 0});
  }
  ObjectRange range;
  range.vertex_count = uint32_t(pos.size());
  range.triangle_count = range.polygon_count = uint32_t(tris.size());
  g.objects.push_back(range);
  g.reports.resize(1);
  return f;
}

void expect_fold_resolved(double size, double grazing_degrees) {
  Fold f = make_fold(size, grazing_degrees);
  KernelOptions keep;
  keep.keep_visibility = true;
  std::unique_ptr<SceneRenderer> r = clshade::testing::opencl_backend().load(f.scene, f.geometry, keep);
  r->render(FrameOutput::Linear);
  const std::vector<uint64_t> vis = r->visibility();
  const ReferenceFrame ref = render_reference(f.scene, f.geometry);
  const int W = f.scene.image.width, H = f.scene.image.height;
  auto upper = [&](int32_t t) { return t >= int32_t(f.upper_first); };
  int inside = 0, wrong = 0;
  for (int j = 1; j + 1 < H; ++j)
    for (int i = 1; i + 1 < W; ++i) {
      bool interior = true;  // the reference shows the upper sheet in the whole 3×3
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) interior = interior && upper(ref.triangle[size_t(j + dj) * W + i + di]);
      if (!interior) continue;
      ++inside;
      const uint64_t k = vis[size_t(j) * W + i];
      if (k == CLS_BACKGROUND_KEY || !upper(int32_t(k & 0xFFFFFFFFu))) ++wrong;
    }
  std::printf("[fold size %g at %g deg] %d pixels inside the upper sheet, %d show the lower one\n", size,
              grazing_degrees, inside, wrong);
  EXPECT_GT(inside, 3000);
  EXPECT_EQ(wrong, 0);
}

// The dragon's mesh, extracted from Debian's libcgal-demo into the build tree.
std::string dragon_mesh() { return clshade::testing::cgal_mesh("ChineseDragon-10kv.off"); }

}  // namespace

TEST(Fold, SceneOfSizeOneThousand) { expect_fold_resolved(1e3, 5); }
TEST(Fold, SceneOfSizeOneThousandth) { expect_fold_resolved(1e-3, 5); }
TEST(Fold, SceneOfSizeOneThousandAtTwoDegrees) { expect_fold_resolved(1e3, 2); }
TEST(Fold, SceneOfSizeOneThousandthAtTwoDegrees) { expect_fold_resolved(1e-3, 2); }

// The bench's dragon at its view and size: the kernels pass `clshade check`
// (issue 13.1), and name the reference's triangle at the three pixels that
// showed another surface.
TEST(RealMesh, DragonMatchesReference) {
  const std::string mesh = dragon_mesh();
  ASSERT_FALSE(mesh.empty()) << "CGAL's Chinese dragon is not available: /usr/share/doc/libcgal-dev/data.tar.gz "
                                "is missing (tools/install_deps.sh installs Debian's libcgal-demo)";
  Scene scene = load_scene_file(CLSHADE_SOURCE_DIR "/tools/bench/dragon.json");
  std::get<MeshFile>(scene.objects.at(0).mesh).path = mesh;
  SceneGeometry geometry = build_scene_geometry(scene);
  CheckResult r = check_scene(clshade::testing::opencl_backend(), scene, geometry);
  std::printf("[dragon 1920x1080] worst 8-bit difference away from discontinuities %d, %.4f%% of values off by >1\n",
              r.worst_smooth_8bit, 100 * r.comparison.all.share_8bit_off);
  EXPECT_TRUE(r.passes(1, 0.001));
  // The pixels that showed a nearer triangle whose silhouette edge passes
  // 3e-4 to 1.1e-3 pixel beside their centres (8 sub-pixel bits put the
  // centres inside it): now the reference's triangle, behind.
  std::vector<uint64_t> keys;
  VisibilityDiff d = compare_visibility(scene, geometry, &keys);
  std::printf("[dragon] %d of %d drawn pixels name another triangle than the reference\n", d.differ, d.drawn);
  const int W = scene.image.width;
  for (auto [i, j] : {std::pair{721, 840}, {741, 351}, {703, 807}}) {
    const size_t p = size_t(j) * W + i;
    EXPECT_EQ(int64_t(keys[p] & 0xFFFFFFFFu), r.reference.triangle[p]) << "pixel (" << i << ", " << j << ")";
  }
  EXPECT_LT(d.differ, 20);
}
