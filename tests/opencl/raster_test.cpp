// The device rasterizer (kernels/setup.cl, raster.cl): watertightness, the
// top-left rule, slivers, near-plane clipping, triangles behind the eye,
// agreement with the reference's visibility, and run-to-run determinism.
// Geometry is built here by hand so these tests depend on nothing but the
// kernels.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "support/kernel_harness.h"
#include "kernels/clshade_types.h"
#include "opencl/renderer.h"
#include "reference/renderer.h"

using namespace clshade;
using namespace clshade::testing;

namespace {

// Each triangle is its own polygon; vertex normals are the face normals.
SceneGeometry make_geometry(const std::vector<glm::dvec3>& pos, const std::vector<std::array<uint32_t, 3>>& tris) {
  SceneGeometry g;
  for (const auto& p : pos) g.vertices.push_back({p, glm::normalize(p + glm::dvec3(1e-9, 2e-9, 1)), {0, 0}});
  for (uint32_t t = 0; t < tris.size(); ++t) {
    const auto& v = tris[t];
    g.triangles.push_back({v, 0, t});
    glm::dvec3 n = glm::cross(pos[v[1]] - pos[v[0]], pos[v[2]] - pos[v[0]]);
    g.polygons.push_back({glm::length(n) > 0 ? glm::normalize(n) : glm::dvec3(0, 0, 1),
                          (pos[v[0]] + pos[v[1]] + pos[v[2]]) / 3.0, 0});
  }
  ObjectRange r;
  r.vertex_count = uint32_t(pos.size());
  r.triangle_count = r.polygon_count = uint32_t(tris.size());
  g.objects.push_back(r);
  g.reports.resize(1);
  return g;
}

// Orthographic W×H camera where one world unit is one pixel: pixel centre
// (i+0.5, j+0.5) is world (i+0.5-W/2, H/2-j-0.5).
Scene pixel_scene(int W, int H, Cull cull = Cull::Back) {
  Scene s;
  s.image.width = W;
  s.image.height = H;
  s.camera.eye = {0, 0, 10};
  s.camera.target = {0, 0, 0};
  s.camera.projection = Projection::Orthographic;
  s.camera.height = H;
  s.camera.near = 1;
  s.camera.far = 100;
  s.materials.push_back(Material{});
  Object o;
  o.cull = cull;
  s.objects.push_back(o);
  return s;
}

glm::dvec3 px(double x, double y, int W, int H) { return {x - W / 2.0, H / 2.0 - y, 0}; }

std::vector<uint64_t> coverage(const Scene& s, const SceneGeometry& g, int tile = 16) {
  cl_runtime::KernelOptions o;
  o.coverage_count = true;
  o.tile = tile;
  OpenCLRenderer r(runtime(), s, g, o);
  r.render(FrameOutput::Linear);
  return r.visibility();
}

// The icosphere of SPEC §9, built again here.
SceneGeometry icosphere(int levels, double radius, glm::dvec3 centre) {
  const double phi = (1 + std::sqrt(5.0)) / 2;
  std::vector<glm::dvec3> v = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0}, {0, -1, phi}, {0, 1, phi},
                               {0, -1, -phi}, {0, 1, -phi}, {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
  for (auto& p : v) p = glm::normalize(p);
  std::vector<std::array<uint32_t, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto m = [&](uint32_t a, uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(glm::normalize(v[a] + v[b]));
      return mid[key] = uint32_t(v.size() - 1);
    };
    std::vector<std::array<uint32_t, 3>> g;
    for (auto& t : f) {
      uint32_t ab = m(t[0], t[1]), bc = m(t[1], t[2]), ca = m(t[2], t[0]);
      g.push_back({t[0], ab, ca});
      g.push_back({t[1], bc, ab});
      g.push_back({t[2], ca, bc});
      g.push_back({ab, bc, ca});
    }
    f = g;
  }
  for (auto& p : v) p = centre + radius * p;
  SceneGeometry geo = make_geometry(v, f);
  for (size_t i = 0; i < v.size(); ++i) geo.vertices[i].normal = glm::normalize(v[i] - centre);
  return geo;
}

}  // namespace

// A grid of quads with every vertex on a pixel centre: each centre inside the
// half-open region (left and top edges in, right and bottom out) is covered
// exactly once, for every tile size.
TEST(Raster, GridOnPixelCentresCoversEachPixelOnce) {
  const int W = 64, H = 48;
  for (int tile : {8, 16, 32}) {
    std::vector<glm::dvec3> pos;
    std::vector<std::array<uint32_t, 3>> tris;
    const int x0 = 5, y0 = 4, cols = 9, rows = 7, step = 5;  // region [5.5, 50.5] × [4.5, 39.5]
    for (int r = 0; r <= rows; ++r)
      for (int c = 0; c <= cols; ++c) pos.push_back(px(x0 + 0.5 + c * step, y0 + 0.5 + r * step, W, H));
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        uint32_t a = r * (cols + 1) + c, b = a + 1, d = a + cols + 1, e = d + 1;
        // counter-clockwise seen from +z (the eye); alternate the diagonal
        if ((r + c) % 2) {
          tris.push_back({a, d, b});
          tris.push_back({b, d, e});
        } else {
          tris.push_back({a, d, e});
          tris.push_back({a, e, b});
        }
      }
    auto cov = coverage(pixel_scene(W, H), make_geometry(pos, tris), tile);
    int bad = 0;
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) {
        const bool inside = i >= x0 && i < x0 + cols * step && j >= y0 && j < y0 + rows * step;
        if (cov[j * W + i] != (inside ? 1u : 0u)) ++bad;
      }
    EXPECT_EQ(bad, 0) << "tile " << tile;
  }
}

// Random off-grid fans: no pixel is covered twice, none inside is missed.
TEST(Raster, RandomFansAreWatertight) {
  const int W = 96, H = 96;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  int overlaps = 0, holes = 0, checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const glm::dvec2 c(30 + 36 * u(rng), 30 + 36 * u(rng));
    const int n = 3 + int(rng() % 40);
    std::vector<glm::dvec2> ring;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * (k + 0.8 * u(rng)) / n;  // convex, randomly spaced
      ring.push_back(c + 28.0 * glm::dvec2(std::cos(a), std::sin(a)));
    }
    std::vector<glm::dvec3> pos = {px(c.x, c.y, W, H)};
    for (auto& p : ring) pos.push_back(px(p.x, p.y, W, H));
    std::vector<std::array<uint32_t, 3>> tris;
    for (int k = 0; k < n; ++k) {
      uint32_t a = 1 + k, b = 1 + (k + 1) % n;
      // angles grow counter-clockwise in pixel space (y down) = clockwise on screen: flip
      tris.push_back({0, b, a});
    }
    auto cov = coverage(pixel_scene(W, H), make_geometry(pos, tris));
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) {
        const glm::dvec2 q(i + 0.5, j + 0.5);
        // distance from q to the ring (inside if on the inner side of every edge)
        double dmin = 1e9;
        bool inside = true;
        for (int k = 0; k < n; ++k) {
          glm::dvec2 a = ring[k], b = ring[(k + 1) % n], e = b - a;
          const double cross = e.x * (q.y - a.y) - e.y * (q.x - a.x);
          inside &= cross > 0;
          dmin = std::min(dmin, std::abs(cross) / glm::length(e));
        }
        const uint64_t k = cov[j * W + i];
        if (k > 1) ++overlaps;
        if (dmin > 0.01) {
          ++checked;
          if (k != (inside ? 1u : 0u)) ++holes;
        }
      }
  }
  EXPECT_EQ(overlaps, 0);
  EXPECT_EQ(holes, 0) << "of " << checked << " pixel centres away from the boundary";
}

// 400 slivers (a pie of hair-thin slices and a strip of needles) tile their
// region without a crack or a double hit.
TEST(Raster, SliversLeaveNoCracks) {
  const int W = 128, H = 64;
  std::vector<glm::dvec3> pos;
  std::vector<std::array<uint32_t, 3>> tris;
  pos.push_back(px(2.3, 31.7, W, H));
  const int n = 400;
  for (int k = 0; k <= n; ++k) pos.push_back(px(120.1, 3.2 + 57.0 * k / n, W, H));
  for (int k = 0; k < n; ++k) tris.push_back({0, uint32_t(1 + k), uint32_t(2 + k)});
  // winding: fix to counter-clockwise on screen
  const SceneGeometry g0 = make_geometry(pos, tris);
  std::vector<std::array<uint32_t, 3>> ccw;
  for (auto t : tris) {
    glm::dvec3 a = pos[t[0]], b = pos[t[1]], c = pos[t[2]];
    if (glm::cross(b - a, c - a).z < 0) std::swap(t[1], t[2]);
    ccw.push_back(t);
  }
  auto cov = coverage(pixel_scene(W, H), make_geometry(pos, ccw));
  int covered = 0, overlaps = 0;
  for (uint64_t c : cov) {
    covered += c > 0;
    overlaps += c > 1;
  }
  EXPECT_EQ(overlaps, 0);
  // the pie's area is ½·57·117.8 ≈ 3357 px²: the centres counted must be close
  EXPECT_NEAR(covered, 0.5 * 57.0 * (120.1 - 2.3), 120);
}

// A closed mesh with both sides drawn covers every centre 0 or 2 times
// (one front, one back face), never once; with culling, 0 or 1.
TEST(Raster, ClosedMeshIsWatertightInPerspective) {
  for (Cull cull : {Cull::None, Cull::Back}) {
    Scene s;
    s.image.width = 200;
    s.image.height = 150;
    s.camera.eye = {0.3, 0.4, 3.5};
    s.camera.target = {0, 0, 0};
    s.camera.fovy = 40;
    s.materials.push_back(Material{});
    Object o;
    o.cull = cull;
    s.objects.push_back(o);
    SceneGeometry g = icosphere(3, 1.0, {0.05, -0.02, 0});
    auto cov = coverage(s, g);
    std::map<uint64_t, int> histogram;
    for (uint64_t c : cov) histogram[c]++;
    const uint64_t full = cull == Cull::None ? 2 : 1;
    for (auto [k, count] : histogram)
      EXPECT_TRUE(k == 0 || k == full) << count << " pixels covered " << k << " times (cull "
                                       << (cull == Cull::None ? "none" : "back") << ")";
    EXPECT_GT(histogram[full], 5000);
  }
}

// A ground plane that runs behind the eye is clipped, never wrapped: the
// device covers what the reference covers (away from its far edge), and a
// triangle wholly behind the eye draws nothing.
TEST(Raster, NearPlaneClippingMatchesReference) {
  Scene s;
  s.image.width = 160;
  s.image.height = 120;
  s.camera.eye = {0, 1, 0};
  s.camera.target = {0, 0.6, -4};
  s.camera.near = 0.05;
  s.camera.far = 60;
  s.materials.push_back(Material{});
  s.objects.push_back(Object{});
  std::vector<glm::dvec3> pos = {{-30, 0, 30}, {30, 0, 30}, {30, 0, -30}, {-30, 0, -30},
                                 // behind the eye, facing it
                                 {-1, 0, 5}, {1, 0, 5}, {0, 2, 5}};
  std::vector<std::array<uint32_t, 3>> tris = {{0, 1, 2}, {0, 2, 3}, {4, 6, 5}};
  SceneGeometry g = make_geometry(pos, tris);
  auto cov = coverage(s, g);
  ReferenceFrame ref = render_reference(s, g);
  int mismatch = 0, covered = 0;
  for (size_t p = 0; p < cov.size(); ++p) {
    EXPECT_LE(cov[p], 1u);
    const bool dev = cov[p] > 0, host = ref.triangle[p] >= 0;
    covered += dev;
    if (ref.triangle[p] == 2) ADD_FAILURE() << "reference drew the triangle behind the eye";
    mismatch += dev != host;
  }
  EXPECT_GT(covered, 160 * 40);
  // the far clip line is the only boundary: at most a couple of rows may differ
  EXPECT_LE(mismatch, 2 * 160);
}

// The device's visible triangle equals the reference's nearly everywhere,
// and the frame is the same bit for bit when rendered again.
TEST(Raster, VisibilityMatchesReferenceAndIsDeterministic) {
  Scene s;
  s.image.width = 240;
  s.image.height = 180;
  s.camera.eye = {0.5, 1.2, 4};
  s.camera.target = {0, 0, 0};
  s.materials.push_back(Material{});
  s.objects.push_back(Object{});
  // two interpenetrating spheres as one object: intersections, silhouettes
  SceneGeometry a = icosphere(3, 1.0, {-0.4, 0, 0}), b = icosphere(3, 0.8, {0.5, 0.1, 0.3});
  uint32_t base = uint32_t(a.vertices.size()), tb = uint32_t(a.triangles.size());
  for (auto v : b.vertices) a.vertices.push_back(v);
  for (auto t : b.triangles) {
    for (auto& i : t.v) i += base;
    t.polygon += tb;
    a.triangles.push_back(t);
  }
  for (auto p : b.polygons) a.polygons.push_back(p);
  a.objects[0].vertex_count = uint32_t(a.vertices.size());
  a.objects[0].triangle_count = a.objects[0].polygon_count = uint32_t(a.triangles.size());
  cl_runtime::KernelOptions keep;
  keep.keep_visibility = true;
  OpenCLRenderer r(runtime(), s, a, keep);
  Frame f1 = r.render(FrameOutput::Linear);
  auto vis = r.visibility();
  Frame f2 = r.render(FrameOutput::Linear);
  EXPECT_EQ(vis, r.visibility());
  EXPECT_EQ(f1.linear.rgb, f2.linear.rgb);
  ReferenceFrame ref = render_reference(s, a);
  int differ = 0, drawn = 0;
  for (size_t p = 0; p < vis.size(); ++p) {
    const int64_t dev = vis[p] == CLS_BACKGROUND_KEY ? -1 : int64_t(vis[p] & 0xFFFFFFFFu);
    drawn += dev >= 0;
    differ += dev != ref.triangle[p];
  }
  std::printf("[visibility] %d of %d drawn pixels name another triangle than the reference\n", differ, drawn);
  EXPECT_GT(drawn, 10000);
  EXPECT_LT(differ, drawn / 50);  // only where edges are shared or surfaces cross
}
