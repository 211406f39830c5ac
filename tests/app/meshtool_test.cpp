// `clshade mesh`: vertex layout (one normal per vertex, creases split),
// device colours against the double-precision reference, colour mapping,
// the writers' round trip through OpenMesh and our own reader, and the
// command end to end (summary, exit codes, no partial output).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>
#include <chrono>
#include <sys/wait.h>
#include <unistd.h>
#include <fmt/format.h>
#include <OpenMesh/Core/IO/MeshIO.hh>

#include "support/backend_harness.h"
#include "support/cgal_data.h"
#include "support/cli_harness.h"
#include "support/kernel_harness.h"
#include "base/errors.h"
#include "geometry/mesh_loader.h"
#include "app/meshtool/shading.h"
#include "app/meshtool/vertex_shadows.h"
#include "app/meshtool/tool.h"
#include "app/meshtool/writer.h"
#include "geometry/primitives.h"
#include "app/meshtool/vertex_layout.h"

namespace fs = std::filesystem;
using namespace clshade;

namespace {

const std::string kSource = CLSHADE_SOURCE_DIR;
constexpr double kTolerance = 1.0 / 255;

using clshade::testing::runtime;

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("clshade_mesh_tool_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

std::string write_file(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

LoadedMesh wrap(PolyMesh mesh, const std::string& name) {
  LoadedMesh m;
  m.mesh = std::move(mesh);
  m.report.source = name;
  m.face_has_normals.assign(m.mesh.n_faces(), 0);
  m.face_has_uv.assign(m.mesh.n_faces(), 0);
  return m;
}

// CGAL's armadillo (support/cgal_data.h), or "" where the archive is missing.
std::string armadillo() { return clshade::testing::cgal_mesh("armadillo.off"); }

// Every light kind and feature, Blinn and Phong, a coloured material.
ShadingSetup busy_setup(const glm::dvec3& lo, const glm::dvec3& hi, SpecularModel specular) {
  ShadingSetup s = default_setup(lo, hi);
  const glm::dvec3 c = 0.5 * (lo + hi);
  const double r = 0.5 * glm::length(hi - lo);
  Light point;
  point.type = LightType::Point;
  point.position = c + r * glm::dvec3(1.5, 1.2, 2.0);
  point.intensity = {0.9, 0.7, 0.5};
  point.attenuation = {1, 0.1 / r, 0.02 / (r * r)};
  Light spot;
  spot.type = LightType::Spot;
  spot.position = c + r * glm::dvec3(-1, 2, 1);
  spot.direction = glm::normalize(c - spot.position);
  spot.exponent = 6;
  spot.cutoff = 25;
  spot.flaps.has[1] = true;
  spot.flaps.lo[1] = lo.y;
  spot.flaps.hi[1] = c.y + 0.3 * r;
  spot.intensity = {0.3, 0.5, 1.0};
  s.scene.lights.push_back(point);
  s.scene.lights.push_back(spot);
  s.scene.ambient = {0.2, 0.25, 0.3};
  s.material.Od = {0.8, 0.5, 0.3};
  s.material.Os = {1.0, 0.9, 0.8};
  s.material.ks = 0.5;
  s.material.n = 40;
  s.material.specular = specular;
  return s;
}

void bounds(const PolyMesh& mesh, glm::dvec3& lo, glm::dvec3& hi) {
  lo = glm::dvec3(1e300), hi = glm::dvec3(-1e300);
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    lo = glm::min(lo, glm::dvec3(p[0], p[1], p[2]));
    hi = glm::max(hi, glm::dvec3(p[0], p[1], p[2]));
  }
}

void expect_device_matches_reference(const std::string& what, const ShadingSetup& setup, const LoadedMesh& mesh,
                                      const NormalOptions& normals = {}) {
  const VertexLayout layout = build_vertex_layout(mesh, normals);
  const auto device = shade_vertices(clshade::testing::opencl_backend(), setup, mesh.mesh, layout);
  const auto reference = shade_vertices_reference(setup, mesh.mesh, layout);
  const VertexComparison c = compare_vertex_colours(device, reference, setup.scene.image);
  std::printf("  %-46s %8zu vertices: max abs %.3g (tolerance %.3g), 8-bit off by >1: %zu\n", what.c_str(),
              layout.size(), c.max_abs, kTolerance, c.off_by_more_than_1);
  EXPECT_LE(c.max_abs, kTolerance) << what << " at vertex " << c.worst_vertex;
  EXPECT_EQ(c.off_by_more_than_1, 0u) << what;
  EXPECT_EQ(c.channels, 3 * layout.size());
}

}  // namespace

// ------------------------------------------------------------ vertex layout --

TEST(VertexLayout, SmoothMeshKeepsItsVerticesInOrder) {
  const LoadedMesh m = wrap(make_icosphere(2), "sphere(2)");
  const VertexLayout l = build_vertex_layout(m, NormalOptions{});
  ASSERT_EQ(l.size(), m.mesh.n_vertices());
  EXPECT_EQ(l.mesh_vertices, m.mesh.n_vertices());
  EXPECT_TRUE(l.copy_of.empty());
  EXPECT_EQ(l.unlit_vertices, 0u);
  for (auto v : m.mesh.vertices()) {  // a sphere's normal is nearly its position
    const auto& p = m.mesh.point(v);
    EXPECT_GT(glm::dot(l.normals[v.idx()], glm::dvec3(p[0], p[1], p[2])), 0.99);
  }
  for (auto h : m.mesh.halfedges())
    if (m.mesh.face_handle(h).is_valid())
      EXPECT_EQ(l.corner_vertex[h.idx()], uint32_t(m.mesh.to_vertex_handle(h).idx()));
}

TEST(VertexLayout, CreasesSplitVerticesAfterTheMeshsOwn) {
  const LoadedMesh m = load_mesh_file(kSource + "/meshes/quad_cube.obj");
  NormalOptions creased;
  creased.crease_angle = 60;
  const VertexLayout l = build_vertex_layout(m, creased);
  // Each corner of the cube meets 3 sides: the vertex keeps one normal, 2 copies.
  ASSERT_EQ(l.size(), 24u);
  EXPECT_EQ(l.mesh_vertices, 8u);
  EXPECT_EQ(l.split_vertices, 8u);
  EXPECT_EQ(l.copy_of.size(), 16u);
  for (auto f : m.mesh.faces()) {
    glm::dvec3 side(0.0);
    for (auto h : m.mesh.fh_range(f)) {
      const auto& p = m.mesh.point(m.mesh.to_vertex_handle(h));
      side += glm::dvec3(p[0], p[1], p[2]);
    }
    side = glm::normalize(side);  // the quad's centre direction is its normal
    for (auto h : m.mesh.fh_range(f)) {
      const uint32_t out = l.corner_vertex[h.idx()];
      EXPECT_EQ(l.source(out), uint32_t(m.mesh.to_vertex_handle(h).idx()));
      EXPECT_NEAR(glm::dot(l.normals[out], side), 1.0, 1e-12);
    }
  }
  // The vertex's own normal is its corner's in the lowest-numbered face (f 0: +x).
  EXPECT_NEAR(l.normals[5].x, 1.0, 1e-12);
}

TEST(VertexLayout, FileNormalsPerCornerSplitToo) {
  const LoadedMesh m = load_mesh_file(kSource + "/meshes/cylinder_uv.obj");
  NormalOptions file;
  file.source = NormalSource::File;
  const VertexLayout l = build_vertex_layout(m, file);
  EXPECT_GT(l.copy_of.size(), 0u);
  for (auto h : m.mesh.halfedges()) {
    if (!m.mesh.face_handle(h).is_valid()) continue;
    const auto& n = m.mesh.normal(h);  // the file's corner normal
    EXPECT_NEAR(glm::dot(l.normals[l.corner_vertex[h.idx()]], glm::normalize(glm::dvec3(n[0], n[1], n[2]))), 1.0,
                1e-12);
  }
}

TEST(VertexLayout, VerticesOnNoDrawnFaceAreUnlit) {
  // Vertex 3 is on no face, vertex 4 only on a zero-area face.
  const std::string path = write_file("unlit.off",
                                      "OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n5 5 5\n2 0 0\n3 0 0\n3 0 1 2\n3 4 5 1\n");
  const LoadedMesh m = load_mesh_file(path);
  const VertexLayout l = build_vertex_layout(m, NormalOptions{});
  EXPECT_EQ(l.size(), 6u);
  EXPECT_EQ(l.unlit_vertices, 3u);  // 3, 4 and 5 (5 is on the zero-area face only)
  EXPECT_EQ(l.zero_area_faces, 1u);
  EXPECT_EQ(l.normals[3], glm::dvec3(0.0));
  EXPECT_EQ(l.normals[4], glm::dvec3(0.0));
  EXPECT_NEAR(l.normals[0].z, 1.0, 1e-12);
  // Unlit vertices get the ambient term alone, in both backends.
  ShadingSetup s = default_setup({0, 0, 0}, {1, 1, 0});
  const auto ref = shade_vertices_reference(s, m.mesh, l);
  const auto dev = shade_vertices(clshade::testing::opencl_backend(), s, m.mesh, l);
  EXPECT_NEAR(ref[3].x, 0.1, 1e-7);  // Ia·ka·Od = 1·0.1·1
  EXPECT_NEAR(dev[3].x, 0.1, 1e-7);
}

// ------------------------------------------- device against the reference --

TEST(MeshShading, DeviceMatchesReferenceOnRealMeshes) {
  std::vector<std::string> files = {"/meshes/star_prism.off", "/meshes/quad_cube.obj", "/meshes/tri_box.obj",
                                    "/meshes/cylinder_uv.obj", "/meshes/octahedron.stl", "/meshes/tetrahedron.ply"};
  for (std::string& f : files) f = kSource + f;
  if (!armadillo().empty()) files.insert(files.begin(), armadillo());
  else std::printf("  (no armadillo: run tools/bench_armadillo.sh for the 26 000-vertex case)\n");
  for (const std::string& path : files) {
    const LoadedMesh m = load_mesh_file(path);
    glm::dvec3 lo, hi;
    bounds(m.mesh, lo, hi);
    const std::string name = fs::path(path).filename().string();
    expect_device_matches_reference(name + " default", default_setup(lo, hi), m);
    expect_device_matches_reference(name + " busy blinn", busy_setup(lo, hi, SpecularModel::Blinn), m);
    NormalOptions creased;
    creased.crease_angle = 40;
    creased.weighting = NormalWeighting::Area;
    expect_device_matches_reference(name + " busy phong crease 40", busy_setup(lo, hi, SpecularModel::Phong), m,
                                    creased);
  }
}

// S_L per vertex (SPEC §7, the exact ray test): a 3×3 grid of floor
// vertices under a light straight above, a small roof triangle between the
// light and the centre vertex only. The centre gets the ambient term alone,
// every other vertex the full light, in both backends; a second, unshadowed
// light lights them all.
TEST(MeshShading, ShadowedLightsAreBakedPerVertex) {
  const std::string path = write_file("roofed.off",
                                      "OFF\n12 9 0\n"
                                      "-1 0 -1\n0 0 -1\n1 0 -1\n-1 0 0\n0 0 0\n1 0 0\n-1 0 1\n0 0 1\n1 0 1\n"
                                      "-0.2 1 -0.2\n0.2 1 -0.2\n0 1 0.3\n"
                                      "4 0 3 4 1\n4 1 4 5 2\n4 3 6 7 4\n4 4 7 8 5\n3 9 11 10\n"
                                      "3 0 1 2\n3 2 5 8\n3 8 7 6\n3 6 3 0\n");
  const LoadedMesh m = load_mesh_file(path);
  const VertexLayout layout = build_vertex_layout(m, NormalOptions{});
  ShadingSetup s = default_setup({-1, 0, -1}, {1, 1, 1});
  s.scene.lights.clear();
  Light above;
  above.position = {0, 5, 0};
  above.shadows = true;
  Light fill = above;
  fill.position = {3, 4, 3};
  fill.shadows = false;
  fill.intensity = {0.2, 0.2, 0.2};
  s.scene.lights = {above, fill};
  s.scene.ambient = {1, 1, 1};
  s.material = Material{};
  s.material.ka = 0.1, s.material.kd = 0.8, s.material.ks = 0;
  const std::vector<uint64_t> masks = vertex_shadow_masks(s.scene, m.mesh, layout);
  ASSERT_EQ(masks.size(), layout.size());
  for (size_t v = 0; v < 9; ++v) EXPECT_EQ(masks[v], v == 4 ? 1u : 0u) << "floor vertex " << v;
  const auto ref = shade_vertices_reference(s, m.mesh, layout, masks);
  const auto dev = shade_vertices(clshade::testing::opencl_backend(), s, m.mesh, layout, nullptr, masks);
  Scene no_shadow = s.scene;
  no_shadow.lights = {fill};
  ShadingSetup fill_only = s;
  fill_only.scene = no_shadow;
  const auto fill_ref = shade_vertices_reference(fill_only, m.mesh, layout);
  // The centre vertex: ambient and the fill light only; its neighbours get the light above too.
  EXPECT_NEAR(ref[4].x, fill_ref[4].x, 1e-12);
  EXPECT_NEAR(dev[4].x, fill_ref[4].x, 1e-6);
  EXPECT_GT(ref[1].x, fill_ref[1].x + 0.1);
  EXPECT_NEAR(dev[1].x, ref[1].x, 1e-6);
  const VertexComparison c = compare_vertex_colours(dev, ref, s.scene.image);
  EXPECT_LE(c.max_abs, kTolerance);
}

TEST(MeshShading, DeviceMatchesReferenceWithCueOrthographicAndMappings) {
  const LoadedMesh m = wrap(make_icosphere(4), "sphere(4)");
  ShadingSetup s = busy_setup({-1, -1, -1}, {1, 1, 1}, SpecularModel::Phong);
  s.material.ka = 1.5;  // above 1 somewhere: the mappings matter
  DepthCue cue;
  cue.front = glm::length(s.scene.camera.eye) - 0.5;
  cue.back = cue.front + 1.2;
  cue.s_front = 1, cue.s_back = 0.2;
  cue.color = {0.1, 0.2, 0.4};
  s.scene.depth_cue = cue;
  for (Mapping mapping : {Mapping::Clamp, Mapping::ScalePixel, Mapping::ScaleImage})
    for (Encoding encoding : {Encoding::Linear, Encoding::SRGB}) {
      s.scene.image.mapping = mapping;
      s.scene.image.encoding = encoding;
      static const char* maps[] = {"clamp", "scale_pixel", "scale_image"}, *encs[] = {"linear", "srgb"};
      expect_device_matches_reference(fmt::format("sphere(4) cue {} {}", maps[int(mapping)], encs[int(encoding)]),
                                      s, m);
    }
  s.scene.camera.projection = Projection::Orthographic;
  s.scene.camera.height = 3;
  expect_device_matches_reference("sphere(4) orthographic", s, m);
}

TEST(MeshShading, StreamsThroughChunksLikeOneBatch) {
  // More vertices than one device chunk: colours must not depend on the chunking.
  const LoadedMesh m = wrap(make_icosphere(8), "sphere(8)");
  ASSERT_GT(m.mesh.n_vertices(), 2 * kChunkVertices);
  const ShadingSetup s = busy_setup({-1, -1, -1}, {1, 1, 1}, SpecularModel::Phong);
  expect_device_matches_reference("sphere(8), 3 chunks", s, m);
}

TEST(MeshShading, MappingUsesAllVerticesForScaleImage) {
  const std::vector<glm::vec3> lit = {{2.0f, 1.0f, 0.5f}, {0.5f, 0.25f, 0.0f}, {-1.0f, 0.0f, 1.0f}};
  ImageSettings img;
  img.mapping = Mapping::ScaleImage;
  EXPECT_EQ(encode_vertex_colours(lit, img),
            (std::vector<uint8_t>{255, 128, 64, 64, 32, 0, 0, 0, 128}));
  img.mapping = Mapping::Clamp;
  EXPECT_EQ(encode_vertex_colours(lit, img), (std::vector<uint8_t>{255, 255, 128, 128, 64, 0, 0, 0, 255}));
  img.mapping = Mapping::ScalePixel;
  EXPECT_EQ(encode_vertex_colours(lit, img), (std::vector<uint8_t>{255, 128, 64, 128, 64, 0, 0, 0, 255}));
}

TEST(MeshShading, DefaultSetupLooksAtTheMeshWithTheLightBehindTheViewer) {
  const ShadingSetup s = default_setup({-1, -2, -3}, {3, 2, 1});
  const glm::dvec3 centre(1, 0, -1);
  const double radius = std::sqrt(16.0 + 16 + 16) / 2;
  EXPECT_EQ(s.scene.camera.target, centre);
  EXPECT_GT(glm::length(s.scene.camera.eye - centre), 2 * radius);
  EXPECT_GT(s.scene.camera.near, 0);
  EXPECT_GT(glm::length(s.scene.camera.eye - centre) - radius, s.scene.camera.near);
  EXPECT_LT(glm::length(s.scene.camera.eye - centre) + radius, s.scene.camera.far);
  ASSERT_EQ(s.scene.lights.size(), 1u);
  const Light& l = s.scene.lights[0];
  EXPECT_EQ(l.type, LightType::Directional);
  const glm::dvec3 toward_light = -l.direction, toward_eye = glm::normalize(s.scene.camera.eye - centre);
  EXPECT_GT(glm::dot(toward_light, toward_eye), 0.6);  // from behind the viewer
  EXPECT_GT(toward_light.y, 0.3);                       // from above
  EXPECT_LT(toward_light.x, -0.2);                      // over the left shoulder
  EXPECT_EQ(s.material.ka, 0.1);
  EXPECT_EQ(s.material.kd, 0.7);
  EXPECT_EQ(s.material.ks, 0.3);
  EXPECT_EQ(s.material.n, 20);
}

// ---------------------------------------------------------------- writers --

namespace {

// The nearest floats. Through volatile: GCC 12.2 at -O2 drops the double →
// float → double round trip of x and y in glm::dvec3(glm::vec3(p)) (its SLP
// vectoriser turns the pair into a plain copy).
glm::dvec3 as_float(const glm::dvec3& p) {
  glm::dvec3 q;
  for (int k = 0; k < 3; ++k) {
    volatile float f = float(p[k]);
    q[k] = f;
  }
  return q;
}

// Positions with float-exact or arbitrary doubles; every byte value appears.
class TestMesh : public ColouredMesh {
 public:
  TestMesh(bool float_exact, bool huge_face) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-3, 3);
    for (int v = 0; v < 300; ++v) {
      glm::dvec3 p(u(rng), u(rng) * 1e-3, u(rng) * 1e5);
      positions.push_back(float_exact ? as_float(p) : p);
      for (int k = 0; k < 3; ++k) rgb.push_back(uint8_t((v * 3 + k * 85) % 256));
    }
    if (huge_face) {  // one 300-gon on a circle
      faces.emplace_back();
      for (uint32_t v = 0; v < 300; ++v) {
        positions[v] = as_float(glm::dvec3(std::cos(v * 2 * M_PI / 300), std::sin(v * 2 * M_PI / 300), 0));
        faces.back().push_back(v);
      }
      return;
    }
    for (uint32_t f = 0; f + 4 < 300; f += 5) {
      faces.push_back({f, f + 1, f + 2});
      faces.push_back({f + 1, f + 3, f + 4, f + 2});
    }
  }
  size_t vertex_count() const override { return positions.size(); }
  glm::dvec3 position(size_t v) const override { return positions[v]; }
  const uint8_t* colour(size_t v) const override { return &rgb[3 * v]; }
  size_t face_count() const override { return faces.size(); }
  void face(size_t f, std::vector<uint32_t>& corners) const override { corners = faces[f]; }

  std::vector<glm::dvec3> positions;
  std::vector<uint8_t> rgb;
  std::vector<std::vector<uint32_t>> faces;
};

struct ColourTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Color);
};
using ColourMesh = OpenMesh::PolyMesh_ArrayKernelT<ColourTraits>;

// Reads back with OpenMesh's own readers (as other tools would).
void expect_openmesh_reads_back(const std::string& path, const TestMesh& t, bool exact_positions) {
  ColourMesh m;
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::VertexColor;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(m, path, opt)) << path;
  EXPECT_TRUE(opt.check(OpenMesh::IO::Options::VertexColor)) << path;
  ASSERT_EQ(m.n_vertices(), t.vertex_count()) << path;
  ASSERT_EQ(m.n_faces(), t.face_count()) << path;
  size_t position_errors = 0, colour_errors = 0;
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    const glm::dvec3 q = t.positions[v.idx()];
    // OpenMesh 9.0's readers store coordinates through float.
    const bool same = exact_positions ? (p[0] == q.x && p[1] == q.y && p[2] == q.z)
                                      : glm::vec3(float(p[0]), float(p[1]), float(p[2])) == glm::vec3(q);
    if (!same && position_errors++ == 0)
      ADD_FAILURE() << path << " vertex " << v.idx() << ": read " << p << ", wrote " << q.x << " " << q.y << " " << q.z;
    const auto c = m.color(v);
    for (int k = 0; k < 3; ++k) colour_errors += c[k] != t.rgb[3 * v.idx() + k];
  }
  EXPECT_EQ(position_errors, 0u) << path;
  EXPECT_EQ(colour_errors, 0u) << path;
  for (auto f : m.faces()) {
    std::vector<uint32_t> corners;
    for (auto v : m.fv_range(f)) corners.push_back(uint32_t(v.idx()));
    // OpenMesh may start a face at another corner: compare as rotations.
    const auto& want = t.faces[f.idx()];
    ASSERT_EQ(corners.size(), want.size());
    auto it = std::find(corners.begin(), corners.end(), want[0]);
    ASSERT_NE(it, corners.end());
    std::rotate(corners.begin(), it, corners.end());
    EXPECT_EQ(corners, want) << path << " face " << f.idx();
  }
}

}  // namespace

TEST(MeshWriter, EachFormatRoundTripsThroughOpenMesh) {
  for (bool float_exact : {true, false}) {
    const TestMesh t(float_exact, false);
    const std::string tag = float_exact ? "f" : "d";
    for (const auto& [name, binary] : std::vector<std::pair<std::string, bool>>{
             {"a.ply", false}, {"b.ply", true}, {"c.off", false}, {"d.obj", false}}) {
      const std::string path = (temp_dir() / (tag + name)).string();
      write_coloured_mesh(path, t, binary);
      expect_openmesh_reads_back(path, t, float_exact);
    }
  }
}

TEST(MeshWriter, OurReaderGetsEveryDoubleBack) {
  // Our strict OFF reader parses doubles exactly: ASCII coordinates are the
  // shortest decimals that round-trip.
  const TestMesh t(false, false);
  const std::string path = (temp_dir() / "exact.off").string();
  write_coloured_mesh(path, t, false);
  const LoadedMesh m = load_mesh_file(path);
  ASSERT_EQ(m.mesh.n_vertices(), t.vertex_count());
  for (auto v : m.mesh.vertices()) {
    const auto& p = m.mesh.point(v);
    EXPECT_EQ(glm::dvec3(p[0], p[1], p[2]), t.positions[v.idx()]);
  }
  // And the binary PLY stores doubles when the coordinates need them.
  const std::string ply = (temp_dir() / "exact.ply").string();
  write_coloured_mesh(ply, t, true);
  std::ifstream in(ply, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("property double x"), std::string::npos);
  EXPECT_EQ(text.find("property float x"), std::string::npos);
  // Float coordinates stay float (the usual PLY).
  const TestMesh f(true, false);
  write_coloured_mesh(ply, f, true);
  std::ifstream in_f(ply, std::ios::binary);
  text.assign(std::istreambuf_iterator<char>(in_f), {});
  EXPECT_NE(text.find("property float x"), std::string::npos);
}

TEST(MeshWriter, ObjColoursSurviveRoundingAndTruncatingReaders) {
  TestMesh t(true, false);
  for (int b = 0; b < 256; ++b) t.rgb[b] = uint8_t(b);
  const std::string path = (temp_dir() / "channels.obj").string();
  write_coloured_mesh(path, t, false);
  std::ifstream in(path);
  std::string line;
  size_t seen = 0;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream s(line.substr(2));
    double x, y, z, c[3];
    s >> x >> y >> z >> c[0] >> c[1] >> c[2];
    for (int k = 0; k < 3; ++k) {
      const int byte = t.rgb[3 * seen + k];
      const float cf = std::strtof(fmt::format("{:.4f}", c[k]).c_str(), nullptr);
      EXPECT_EQ(int(c[k] * 255.0), byte) << line;             // truncating, double (MeshLab)
      EXPECT_EQ(int(cf * 255.0f), byte) << line;              // truncating, float
      EXPECT_EQ(int(std::lround(c[k] * 255.0)), byte) << line;  // rounding (OpenMesh)
      EXPECT_LE(c[k], 1.0);
    }
    ++seen;
  }
  EXPECT_EQ(seen, t.vertex_count());
}

TEST(MeshWriter, PlyFacesWithMoreThan255Corners) {
  const TestMesh t(true, true);
  for (bool binary : {false, true}) {
    const std::string path = (temp_dir() / (binary ? "huge_b.ply" : "huge_a.ply")).string();
    write_coloured_mesh(path, t, binary);
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(text.find("property list int int vertex_indices"), std::string::npos);
    expect_openmesh_reads_back(path, t, true);
  }
}

TEST(MeshWriter, UnknownExtensionIsInputErrorAndNothingIsLeft) {
  const TestMesh t(true, false);
  const fs::path dir = temp_dir() / "unknown_ext";
  fs::create_directories(dir);
  EXPECT_THROW(write_coloured_mesh((dir / "out.stl").string(), t, false), InputError);
  EXPECT_THROW(write_coloured_mesh((dir / "out").string(), t, false), InputError);
  EXPECT_THROW(write_coloured_mesh((temp_dir() / "no_such_folder" / "out.ply").string(), t, false), RenderError);
  EXPECT_TRUE(fs::is_empty(dir));
}

// -------------------------------------------------------- the command line --

namespace {

using clshade::testing::read_bytes;
using clshade::testing::RunResult;

RunResult run(const std::string& args, const std::string& env = "") { return clshade::testing::run_clshade(args, env); }

std::string src(const std::string& rel) { return kSource + "/" + rel; }

}  // namespace

TEST(MeshCli, ShadesEachFormatWithSummaryAndCheck) {
  const fs::path dir = temp_dir() / "cli_ok";
  fs::create_directories(dir);
  const std::string in = armadillo().empty() ? src("meshes/star_prism.off") : armadillo();
  for (const std::string out : {"s.ply", "s.off", "s.obj"}) {
    const RunResult ok = run("mesh " + in + " -o " + (dir / out).string() + " --check" +
                             (out == "s.ply" ? " --binary --preview " + (dir / "p.png").string() +
                                                   " --preview-size 64 48"
                                             : ""));
    ASSERT_EQ(ok.code, 0) << ok.output;
    for (const char* word : {"read ", "vertices ", "lit ", "check ", "PASS", "wrote ", "time ", "vertices/s",
                             "peak memory"})
      EXPECT_NE(ok.output.find(word), std::string::npos) << word << "\n" << ok.output;
    const LoadedMesh back = load_mesh_file((dir / out).string());
    const LoadedMesh orig = load_mesh_file(in);
    EXPECT_EQ(back.mesh.n_vertices(), orig.mesh.n_vertices());
    EXPECT_EQ(back.mesh.n_faces(), orig.mesh.n_faces());
  }
  EXPECT_TRUE(fs::exists(dir / "p.png"));
  for (const auto& e : fs::directory_iterator(dir))  // no temporaries left
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

// Issue 13: the mesh tool's outputs are the same bytes in another run, another
// second and with another thread count (meshes carry no date; the preview is
// written like every image, without one).
TEST(MeshCli, OutputsAreByteIdenticalAcrossRunsSecondsAndThreads) {
  const fs::path dir = temp_dir() / "cli_reproducible";
  fs::create_directories(dir);
  const std::string in = src("meshes/star_prism.off");
  const std::vector<std::pair<std::string, std::string>> outputs = {
      {"a.ply", " --binary --preview {dir}/a.png --preview-size 64 48"},
      {"t.ply", " --preview {dir}/t.tif --preview-size 64 48"},
      {"m.off", " --preview {dir}/m.exr --preview-size 64 48"},
      {"m.obj", ""}};
  auto run_all = [&](const std::string& sub, const char* env) {
    fs::create_directories(dir / sub);
    for (const auto& [out, extra] : outputs) {
      std::string args = extra;
      for (auto at = args.find("{dir}"); at != std::string::npos; at = args.find("{dir}"))
        args.replace(at, 5, (dir / sub).string());
      const RunResult r = run("mesh " + in + " -o " + (dir / sub / out).string() + args, env);
      ASSERT_EQ(r.code, 0) << r.output;
    }
  };
  run_all("a", "POCL_MAX_PTHREAD_COUNT=1");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  run_all("b", "POCL_MAX_PTHREAD_COUNT=2");
  std::size_t compared = 0;
  for (const auto& e : fs::directory_iterator(dir / "a")) {
    const fs::path other = dir / "b" / e.path().filename();
    EXPECT_EQ(read_bytes(e.path()), read_bytes(other)) << e.path().filename() << " differs between the runs";
    ++compared;
  }
  EXPECT_EQ(compared, 7u);
}

// The fast path (plain binary PLY, no half-edge mesh) writes the bytes the
// half-edge path writes: the same armadillo as a plain binary PLY and with an
// extra vertex property, which the fast path leaves to the strict reader.
TEST(MeshCli, FastPathWritesTheHalfEdgePathsBytes) {
  ASSERT_FALSE(armadillo().empty()) << "needs libcgal-demo's data (tools/install_deps.sh)";
  const PolyMesh mesh = load_mesh_file(armadillo()).mesh;
  const fs::path dir = temp_dir() / "cli_fast_path";
  fs::create_directories(dir);
  const auto write_ply = [&](const std::string& name, bool extra) {
    std::ofstream out(dir / name, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex " << mesh.n_vertices()
        << "\nproperty double x\nproperty double y\nproperty double z\n"
        << (extra ? "property uchar quality\n" : "") << "element face " << mesh.n_faces()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (auto v : mesh.vertices()) {
      out.write(reinterpret_cast<const char*>(mesh.point(v).data()), 24);
      if (extra) out.put(char(7));
    }
    for (auto f : mesh.faces()) {
      out.put(char(mesh.valence(f)));
      for (auto fv : mesh.fv_range(f)) {
        const int32_t i = fv.idx();
        out.write(reinterpret_cast<const char*>(&i), 4);
      }
    }
  };
  write_ply("plain.ply", false);
  write_ply("extra.ply", true);
  for (const std::string& options : std::vector<std::string>{" --binary", " --binary --weighting area", " --weighting uniform --backend host",
                                    " --binary --check --scene " + src("scenes/lights_colored.json")})
    for (const char* ext : {".ply", ".off"}) {
      std::string out[2];
      for (const char* in : {"plain", "extra"}) {
        const fs::path o = dir / ("shaded_" + std::string(in) + ext);
        std::string args = options;
        if (std::string(ext) == ".off" && args.find(" --binary") == 0) args.erase(0, 9);  // OFF is text
        const RunResult r = run("mesh " + (dir / (std::string(in) + ".ply")).string() + " -o " + o.string() + args);
        ASSERT_EQ(r.code, 0) << r.output;
        EXPECT_EQ(r.output.find("(fast path)") != std::string::npos, std::string(in) == "plain") << in << "\n" << r.output;
        out[in[0] == 'e'] = read_bytes(o);
      }
      EXPECT_FALSE(out[0].empty());
      EXPECT_TRUE(out[0] == out[1]) << options << " " << ext << ": the fast path's output differs";
    }
}

TEST(MeshCli, SceneMaterialAndOverrides) {
  const fs::path dir = temp_dir() / "cli_scene";
  fs::create_directories(dir);
  const std::string scene = src("scenes/lights_colored.json");
  const std::string in = src("meshes/tri_box.obj");
  EXPECT_EQ(run("mesh " + in + " -o " + (dir / "a.ply").string() + " --scene " + scene + " --check -q").code, 0);
  EXPECT_TRUE(fs::exists(dir / "a.ply"));
  const RunResult quiet = run("mesh " + in + " -o " + (dir / "b.ply").string() +
                              " --ka 0.2 --kd 0.5 --ks 0.8 --n 50 --od 1 0.5 0.25 --specular blinn --weighting area"
                              " --crease 30 --mapping scale_pixel --encoding srgb --backend host --check -q");
  EXPECT_EQ(quiet.code, 0) << quiet.output;
  EXPECT_EQ(quiet.output, "");
  const RunResult bad = run("mesh " + in + " -o " + (dir / "c.ply").string() + " --scene " + scene +
                            " --material nosuch");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("nosuch"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "c.ply"));
}

TEST(MeshCli, FailedCheckExitsOneAndWritesNothing) {
  // --tolerance 0 accepts only identical colours; float and double differ.
  const fs::path out = temp_dir() / "failed_check.ply";
  const RunResult r = run("mesh " + src("meshes/star_prism.off") + " -o " + out.string() + " --check --tolerance 0");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("FAIL"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("wrote    nothing"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(MeshCli, RepairsAreReported) {
  const fs::path out = temp_dir() / "repaired.obj";
  const RunResult deg = run("mesh " + src("tests/data/degenerate.off") + " -o " + out.string());
  ASSERT_EQ(deg.code, 0) << deg.output;
  EXPECT_NE(deg.output.find("6 vertices, 4 faces; 3 faces kept, 0 split (non-manifold), 1 dropped"),
            std::string::npos) << deg.output;
  EXPECT_NE(deg.output.find("1 of zero area"), std::string::npos) << deg.output;
  EXPECT_NE(deg.output.find("clshade: note: "), std::string::npos) << deg.output;
  const RunResult bow = run("mesh " + src("tests/data/bowtie.off") + " -o " + out.string());
  ASSERT_EQ(bow.code, 0) << bow.output;
  EXPECT_NE(bow.output.find("2 split (non-manifold)"), std::string::npos) << bow.output;
  EXPECT_NE(bow.output.find("13 in the mesh (6 copies for split faces)"), std::string::npos) << bow.output;
  const RunResult stl = run("mesh " + src("meshes/octahedron.stl") + " -o " + out.string());
  EXPECT_NE(stl.output.find("6 in the mesh (identical STL corners merged)"), std::string::npos) << stl.output;
}

TEST(MeshCli, CreaseSplitsAreWrittenAndCounted) {
  const fs::path out = temp_dir() / "cube_creased.ply";
  const RunResult r = run("mesh " + src("meshes/quad_cube.obj") + " -o " + out.string() + " --crease 60");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("8 split into 16 copies"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("24 vertices, 6 faces"), std::string::npos) << r.output;
  const LoadedMesh back = load_mesh_file(out.string());
  EXPECT_EQ(back.mesh.n_vertices(), 24u);
}

TEST(MeshCli, BadInputExitsTwoNamingTheProblemAndLeavesNothing) {
  const fs::path dir = temp_dir() / "cli_bad";
  fs::create_directories(dir);
  const std::string out = (dir / "out.ply").string();
  const std::string good = src("meshes/star_prism.off");
  const std::string bad_scene = write_file("bad_scene.json", "{ \"format\": \"clshade-scene/1\", \"lights\": 3 ");
  const std::string glass_scene =
      write_file("glass_scene.json",
                 R"({ "format": "clshade-scene/1", "camera": { "eye": [0, 0, 5], "target": [0, 0, 0] },
                      "materials": { "glass": { "kt": 0.5 } },
                      "objects": [ { "mesh": { "primitive": "sphere" }, "material": "glass" } ] })");
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"mesh " + src("tests/data/nan.off") + " -o " + out, "nan.off"},
      {"mesh " + src("tests/data/truncated.ply") + " -o " + out, "truncated.ply"},
      // Binary: tried by the fast path first, which leaves them to the strict reader.
      {"mesh " + src("tests/data/truncated_binary.ply") + " -o " + out, "truncated_binary.ply: face 3: "},
      {"mesh " + src("tests/data/index_out_of_range.ply") + " -o " + out, "index_out_of_range.ply: face 3: "},
      {"mesh " + (dir / "missing.obj").string() + " -o " + out, "no such file"},
      {"mesh " + src("tests/data/unknown.xyz") + " -o " + out, "unknown mesh format"},
      {"mesh " + good + " -o " + (dir / "out.xyz").string(), "unknown output mesh format"},
      {"mesh " + good + " -o " + (dir / "out.obj").string() + " --binary", "--binary"},
      {"mesh " + good + " -o " + (dir / "nofolder" / "out.ply").string(), "does not exist"},
      {"mesh " + good + " -o " + out + " --preview " + (dir / "p.gif").string(), "p.gif"},
      {"mesh " + good + " -o " + out + " --scene " + bad_scene, "bad_scene.json"},
      {"mesh " + good + " -o " + out + " --scene " + (dir / "none.json").string(), "none.json"},
      {"mesh " + src("meshes/octahedron.stl") + " -o " + out + " --normals file", "normals"},
      {"mesh " + good + " -o " + out + " --material clay", "--material"},
      {"mesh " + good + " -o " + out + " --scene " + glass_scene, "/materials/glass/kt: a transparent material"},
      {"mesh " + good + " -o " + out + " --crease 200", "crease"},
      {"mesh " + good + " -o " + out + " --kd -1", "kd"},
      {"mesh " + good, "output"},
  };
  for (const Case& c : cases) {
    const RunResult r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_TRUE(fs::is_empty(dir)) << "something was left in " << dir;
}
