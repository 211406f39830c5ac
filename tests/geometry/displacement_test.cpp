// Displacement mapping (SPEC §6) and what it stands on: height-map files,
// the level-0 bilinear sampler and wrap modes, the §5 mappings, the split,
// the move, the recomputed normals and the checks before any work.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <fmt/format.h>
#include <OpenImageIO/imageio.h>
#include "base/errors.h"
#include "geometry/displacement.h"
#include "geometry/primitives.h"
#include "geometry/scene_geometry.h"
#include "geometry/uv_mapping.h"
#include "image/texel_sampler.h"
#include "image/texture_file.h"

using namespace clshade;
namespace fs = std::filesystem;

namespace {

// A fresh folder per test binary run for generated height maps.
const fs::path& temp_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / fmt::format("clshade_displacement_test_{}", ::getpid());
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes a one-channel image; rows top row first, as files store them.
std::string write_image(const std::string& name, int w, int h, const std::vector<float>& top_down,
                        OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT) {
  const std::string path = (temp_dir() / name).string();
  auto out = OIIO::ImageOutput::create(path);
  EXPECT_TRUE(out) << OIIO::geterror();
  OIIO::ImageSpec spec(w, h, 1, type);
  EXPECT_TRUE(out->open(path, spec)) << out->geterror();
  EXPECT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, top_down.data())) << out->geterror();
  out->close();
  return path;
}

std::string write_bytes(const std::string& name, const std::string& bytes) {
  const std::string path = (temp_dir() / name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string constant_map(double value) {
  return write_image(fmt::format("constant_{}.exr", value), 4, 4, std::vector<float>(16, float(value)));
}

template <class F>
std::string input_error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

void expect_contains(const std::string& text, std::initializer_list<std::string> pieces) {
  for (const std::string& p : pieces) EXPECT_NE(text.find(p), std::string::npos) << "\"" << p << "\" not in: " << text;
}

Primitive primitive(const std::string& kind) {
  Primitive p;
  p.kind = kind;
  return p;
}

Object displaced(MeshSource mesh, Displacement d) {
  Object o;
  o.mesh = std::move(mesh);
  o.displacement = std::move(d);
  return o;
}

Scene scene_of(Object o) {
  Scene s;
  s.path = "scene.json";
  s.materials.push_back(Material{});
  s.objects.push_back(std::move(o));
  return s;
}

// A bit-exact key of a position, so that "the same point" means the same bits.
std::array<uint64_t, 3> bits(const glm::dvec3& p) {
  std::array<uint64_t, 3> b;
  std::memcpy(b.data(), &p, sizeof b);
  return b;
}

// Edges of the drawn triangles by their end positions, bit for bit: how
// many triangles share each. A crack is an edge held by one triangle.
size_t open_edges(const SceneGeometry& g) {
  std::map<std::pair<std::array<uint64_t, 3>, std::array<uint64_t, 3>>, int> count;
  for (const DrawTriangle& t : g.triangles)
    for (int j = 0; j < 3; ++j) {
      auto a = bits(g.vertices[t.v[j]].position), b = bits(g.vertices[t.v[(j + 1) % 3]].position);
      if (b < a) std::swap(a, b);
      ++count[{a, b}];
    }
  size_t open = 0;
  for (const auto& [edge, n] : count) open += n != 2;
  return open;
}

CornerMesh two_triangles() {
  CornerMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const glm::dvec3 n(0, 0, 1);
  m.triangles.push_back({{{0, n, {0, 0}}, {1, n, {1, 0}}, {2, n, {1, 1}}}});
  m.triangles.push_back({{{0, n, {0, 0}}, {2, n, {1, 1}}, {3, n, {0, 1}}}});
  return m;
}

}  // namespace

// ---------------------------------------------------------------------------
// Wrap modes and the bilinear sampler (SPEC §5), against hand-computed values.

TEST(TexelSampler, WrapIndex) {
  const double big = 4503599627370499.0;  // 2^52 + 3: ≡ 3 mod 4 and mod 8; −big ≡ 1 mod 4, ≡ 5 mod 8
  EXPECT_EQ(wrap_index(-1, 4, Wrap::Repeat), 3);
  EXPECT_EQ(wrap_index(-5, 4, Wrap::Repeat), 3);
  EXPECT_EQ(wrap_index(4, 4, Wrap::Repeat), 0);
  EXPECT_EQ(wrap_index(big, 4, Wrap::Repeat), 3);
  EXPECT_EQ(wrap_index(-big, 4, Wrap::Repeat), 1);
  EXPECT_EQ(wrap_index(1e300, 4, Wrap::Repeat), 0);  // 1e300 is a multiple of 4 as a double
  EXPECT_EQ(wrap_index(-7, 4, Wrap::Clamp), 0);
  EXPECT_EQ(wrap_index(9, 4, Wrap::Clamp), 3);
  EXPECT_EQ(wrap_index(2, 4, Wrap::Clamp), 2);
  EXPECT_EQ(wrap_index(-1e300, 4, Wrap::Clamp), 0);
  // mirror, n = 4: k = i mod 8; k < 4 ? k : 7 − k
  const std::map<double, int> mirror = {{-5, 3}, {-2, 1}, {-1, 0}, {0, 0}, {3, 3}, {4, 3},
                                        {5, 2}, {7, 0}, {8, 0}, {11, 3}, {big, 3}, {-big, 2}};
  for (const auto& [i, k] : mirror) EXPECT_EQ(wrap_index(i, 4, Wrap::Mirror), k) << i;
  EXPECT_EQ(wrap_index(-3, 1, Wrap::Mirror), 0);
  EXPECT_EQ(wrap_index(12345, 1, Wrap::Repeat), 0);
}

TEST(TexelSampler, BilinearAtCentresEdgesNegativeAndHuge) {
  // 4 × 2 texels, T(i, r) = i + 10 r (r from the bottom row).
  HeightMap m;
  m.width = 4;
  m.height = 2;
  for (int r = 0; r < 2; ++r)
    for (int i = 0; i < 4; ++i) m.texels.push_back(float(i + 10 * r));
  const Wrap all[] = {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror};
  // Texel centres give the texel itself, in every mode.
  for (Wrap w : all)
    for (int r = 0; r < 2; ++r)
      for (int i = 0; i < 4; ++i) EXPECT_EQ(sample_bilinear(m, i + 0.5, r + 0.5, w), i + 10 * r);
  // Inside: s = 1.25 → x = 0.75 → ¼·T0 + ¾·T1; t = 1 → halfway between the rows.
  for (Wrap w : all) {
    EXPECT_DOUBLE_EQ(sample_bilinear(m, 1.25, 0.5, w), 0.75);
    EXPECT_DOUBLE_EQ(sample_bilinear(m, 2.5, 1.0, w), 2 + 5);
  }
  // The left edge s = 0: x = −½ between texel −1 and 0, half each.
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 0, 0.5, Wrap::Repeat), 0.5 * (3 + 0));  // −1 → 3
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 0, 0.5, Wrap::Clamp), 0);
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 0, 0.5, Wrap::Mirror), 0);            // −1 → 0
  // The bottom edge t = 0: rows −1 and 0; repeat takes row 1 for −1.
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 0.5, 0, Wrap::Repeat), 0.5 * (10 + 0));
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 0.5, 0, Wrap::Clamp), 0);
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 0.5, 0, Wrap::Mirror), 0);
  // The right edge s = 4: texels 3 and 4.
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 4, 0.5, Wrap::Repeat), 0.5 * (3 + 0));
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 4, 0.5, Wrap::Clamp), 3);
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 4, 0.5, Wrap::Mirror), 3);           // 4 → 3
  // Negative: s = −2.25 → x = −2.75, i0 = −3 (repeat 1, clamp 0, mirror 2), i1 = −2 (2, 0, 1), α = ¼.
  EXPECT_DOUBLE_EQ(sample_bilinear(m, -2.25, 0.5, Wrap::Repeat), 0.75 * 1 + 0.25 * 2);
  EXPECT_DOUBLE_EQ(sample_bilinear(m, -2.25, 0.5, Wrap::Clamp), 0);
  EXPECT_DOUBLE_EQ(sample_bilinear(m, -2.25, 0.5, Wrap::Mirror), 0.75 * 2 + 0.25 * 1);
  // Huge: s = 4e15 + 3 → x = 4e15 + 2.5 (both exact), i0 ≡ 2 (mod 4 and mod 8), α = ½.
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 4e15 + 3, 0.5, Wrap::Repeat), 2.5);
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 4e15 + 3, 0.5, Wrap::Clamp), 3);
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 4e15 + 3, 0.5, Wrap::Mirror), 2.5);
  EXPECT_DOUBLE_EQ(sample_bilinear(m, -4e15 + 1.5, 1.5, Wrap::Repeat), 11);  // i0 = −4e15 + 1 ≡ 1, α = 0
  // Beyond 2^53 every double is an integer: α = 0, the texel i0 itself.
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 1e300, 0.5, Wrap::Repeat), 0);
  EXPECT_DOUBLE_EQ(sample_bilinear(m, 1e300, 0.5, Wrap::Clamp), 3);
  // A non-finite coordinate is taken as 0.
  EXPECT_DOUBLE_EQ(sample_bilinear(m, NAN, 0.5, Wrap::Clamp), 0);
  EXPECT_DOUBLE_EQ(sample_bilinear(m, INFINITY, 0.5, Wrap::Repeat), 1.5);
  // (u, v) → (u·W, v·H).
  EXPECT_DOUBLE_EQ(sample_bilinear_uv(m, {0.375, 0.75}, Wrap::Clamp), 1 + 10);
}

TEST(TexelSampler, MatchesTheFormulaAtRandomPoints) {
  // Bilinear against the formula written out on a random 5 × 3 grid.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(0, 1), coord(-20, 20);
  HeightMap m;
  m.width = 5;
  m.height = 3;
  for (int k = 0; k < 15; ++k) m.texels.push_back(float(value(rng)));
  double worst = 0;
  for (int n = 0; n < 5000; ++n) {
    const double s = coord(rng), t = coord(rng);
    const double x = s - 0.5, y = t - 0.5, i0 = std::floor(x), r0 = std::floor(y);
    const double a = x - i0, b = y - r0;
    auto rep = [](double i, int w) { return int(((long long)i % w + w) % w); };
    auto T = [&](double i, double r) { return double(m.at(rep(i, 5), rep(r, 3))); };
    const double expected = (1 - b) * ((1 - a) * T(i0, r0) + a * T(i0 + 1, r0)) +
                            b * ((1 - a) * T(i0, r0 + 1) + a * T(i0 + 1, r0 + 1));
    worst = std::max(worst, std::abs(sample_bilinear(m, s, t, Wrap::Repeat) - expected));
  }
  std::printf("bilinear (repeat) vs the formula at 5000 random points: worst error %.3g (tolerance 1e-15)\n", worst);
  EXPECT_LE(worst, 1e-15);
}

// ---------------------------------------------------------------------------
// Height-map files

TEST(HeightMapFile, FirstChannelNormalisedBottomRowFirst) {
  // 8-bit, 3 × 2, three channels: only the first counts, as value / 255.
  const std::string path = (temp_dir() / "rgb8.png").string();
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(path, OIIO::ImageSpec(3, 2, 3, OIIO::TypeDesc::UINT8)));
  const uint8_t px[] = {0, 9, 9, 51, 9, 9, 255, 9, 9,    // top row
                        102, 1, 1, 153, 1, 1, 204, 1, 1};  // bottom row
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px));
  out->close();
  const HeightMap m = read_height_map(path);
  ASSERT_EQ(m.width, 3);
  ASSERT_EQ(m.height, 2);
  EXPECT_FLOAT_EQ(m.at(0, 0), 0.4f);  // r = 0 is the bottom row
  EXPECT_FLOAT_EQ(m.at(2, 0), 0.8f);
  EXPECT_FLOAT_EQ(m.at(1, 1), 0.2f);
  EXPECT_FLOAT_EQ(m.at(2, 1), 1.0f);
  // No colour decoding: 51/255 = 0.2 stays 0.2 (sRGB would give 0.0331).
  EXPECT_EQ(read_texture_header(path).channels, 3);
  // Float files keep their values, beyond [0, 1] too.
  const HeightMap f = read_height_map(write_image("float.exr", 2, 1, {-0.5f, 2.5f}));
  EXPECT_EQ(f.at(0, 0), -0.5f);
  EXPECT_EQ(f.at(1, 0), 2.5f);
}

TEST(HeightMapFile, BadFilesAreInputErrors) {
  const std::string good = write_image("good.png", 16, 16, std::vector<float>(256, 0.5f), OIIO::TypeDesc::UINT8);
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string missing = (temp_dir() / "missing.png").string();
  const std::string truncated = write_bytes("truncated.png", bytes.substr(0, bytes.size() / 2));
  const std::string empty = write_bytes("empty.png", "");
  const std::string zero = write_bytes("zero.pgm", "P5\n0 0\n255\n");
  const std::string huge = write_bytes("huge.pgm", "P5\n100000 100000\n255\n");  // 1e10 texels declared, none there
  const std::string over = write_bytes("over.pgm", "P5\n8193 8192\n255\n");
  const std::string pixels_short = write_bytes("short.pgm", "P5\n4 4\n255\n" + std::string(5, '\x40'));
  const std::string garbage = write_bytes("garbage.png", "this is not an image at all");
  const std::string folder = (temp_dir() / "folder.png").string();
  fs::create_directories(folder);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {missing, "no such file"}, {truncated, "cannot read"}, {empty, "empty"},      {zero, ""},
      {huge, "over the budget"}, {over, "over the budget"},  {pixels_short, "cannot read"},
      {garbage, "cannot read"},  {folder, "not a regular file"}};
  for (const auto& [path, problem] : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string msg = input_error_of([&] { read_height_map(path); });
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %s (%.1f ms)\n", fs::path(path).filename().c_str(), msg.c_str(), ms);
    expect_contains(msg, {path, problem});
    EXPECT_LT(ms, 1000) << "refused before reading pixels";
  }
  EXPECT_NO_THROW(read_height_map(good));
  // A NaN texel in a float file.
  const std::string nan = write_image("nan.exr", 2, 2, {0, 0, NAN, 0});
  expect_contains(input_error_of([&] { read_height_map(nan); }), {nan, "texel (0, 1)", "not finite"});
}

// ---------------------------------------------------------------------------
// Mappings (SPEC §5) at chosen points

TEST(UvMapping, PlanarAxesAndAuto) {
  const MappingBox box{{-1, -2, -3}, {1, 2, 3}};
  const glm::dvec3 p(0.5, 1, -1.5);
  using G = glm::dvec2;
  EXPECT_EQ(computed_uv(UvMapping::Planar, PlanarAxis::Z, box, p), G(0.75, 0.75));
  EXPECT_EQ(computed_uv(UvMapping::Planar, PlanarAxis::Z, box, {-1, -2, 3}), G(0, 0));
  EXPECT_EQ(computed_uv(UvMapping::Planar, PlanarAxis::Y, box, p), G(0.75, 0.75));  // v = (3 − (−1.5))/6
  EXPECT_EQ(computed_uv(UvMapping::Planar, PlanarAxis::Y, box, {1, 0, 3}), G(1, 0));  // upright seen from +y
  EXPECT_EQ(computed_uv(UvMapping::Planar, PlanarAxis::X, box, p), G(0.75, 0.75));  // u = (3 − (−1.5))/6
  EXPECT_EQ(computed_uv(UvMapping::Planar, PlanarAxis::X, box, {0, 2, -3}), G(1, 1));
  // auto: the thinnest extent; ties z, then y, then x.
  auto axis_of = [](glm::dvec3 e) { return resolve_planar_axis(PlanarAxis::Auto, {glm::dvec3(0), e}); };
  EXPECT_EQ(axis_of({2, 4, 6}), PlanarAxis::X);
  EXPECT_EQ(axis_of({4, 2, 6}), PlanarAxis::Y);
  EXPECT_EQ(axis_of({4, 6, 2}), PlanarAxis::Z);
  EXPECT_EQ(axis_of({2, 2, 2}), PlanarAxis::Z);
  EXPECT_EQ(axis_of({1, 2, 1}), PlanarAxis::Z);
  EXPECT_EQ(axis_of({2, 1, 2}), PlanarAxis::Y);
  EXPECT_EQ(axis_of({1, 1, 2}), PlanarAxis::Y);
  EXPECT_EQ(axis_of({1, 2, 2}), PlanarAxis::X);
  EXPECT_EQ(resolve_planar_axis(PlanarAxis::X, {glm::dvec3(0), {4, 6, 2}}), PlanarAxis::X);
  // The built-in plane maps along y.
  const LoadedMesh plane = make_primitive(primitive("plane"));
  EXPECT_EQ(resolve_planar_axis(PlanarAxis::Auto, mesh_box(plane.mesh)), PlanarAxis::Y);
}

TEST(UvMapping, CylindricalAndSpherical) {
  const MappingBox box{{1, 0, 1}, {3, 4, 3}};  // centre (2, 2, 2)
  const glm::dvec3 c(2, 2, 2);
  auto cyl = [&](glm::dvec3 d) { return computed_uv(UvMapping::Cylindrical, PlanarAxis::Z, box, c + d); };
  auto sph = [&](glm::dvec3 d) { return computed_uv(UvMapping::Spherical, PlanarAxis::Z, box, c + d); };
  EXPECT_DOUBLE_EQ(cyl({0, 0, 1}).x, 0.5);   // atan2(0, 1) = 0
  EXPECT_DOUBLE_EQ(cyl({1, 0, 0}).x, 0.75);  // atan2(1, 0) = π/2
  EXPECT_DOUBLE_EQ(cyl({-1, 0, 0}).x, 0.25);
  EXPECT_DOUBLE_EQ(cyl({0, 0, -1}).x, 1.0);  // atan2(+0, −1) = π
  EXPECT_DOUBLE_EQ(cyl({1, 1, 0}).y, 0.75);  // v as planar: (3 − 0)/4
  EXPECT_DOUBLE_EQ(cyl({1, -2, 0}).y, 0.0);
  EXPECT_DOUBLE_EQ(sph({0, 1, 0}).y, 1.0);
  EXPECT_DOUBLE_EQ(sph({0, -5, 0}).y, 0.0);
  EXPECT_DOUBLE_EQ(sph({1, 0, 0}).y, 0.5);
  EXPECT_NEAR(sph({1, 1, 0}).y, 0.75, 1e-15);  // ½ + (π/4)/π
  EXPECT_NEAR(sph({0, -1, -std::sqrt(3.0)}).y, 0.5 - 1.0 / 6, 1e-15);  // asin(−½) = −π/6
  EXPECT_DOUBLE_EQ(sph({1, 1, 0}).x, 0.75);
  EXPECT_EQ(sph({0, 0, 0}), glm::dvec2(0.5, 0.5));  // the centre: the project's choice
  // scale_uv, then offset.
  TextureCoordinates tc;
  tc.mapping = UvMapping::Planar;
  tc.axis = PlanarAxis::Z;
  tc.scale_uv = {2, 3};
  tc.offset = {0.5, -1};
  EXPECT_EQ(UvMapper(tc, box).at({2, 2, 0}, {9, 9}), glm::dvec2(0.5 * 2 + 0.5, 0.5 * 3 - 1));
  tc.mapping = UvMapping::Uv;
  EXPECT_EQ(UvMapper(tc, box).at({2, 2, 0}, {0.25, 0.5}), glm::dvec2(1, 0.5));  // the corner's own uv
}

TEST(UvMapping, ZeroExtentProblems) {
  const MappingBox flat{{-1, 0, -1}, {1, 0, 1}};  // zero extent in y
  TextureCoordinates tc;
  tc.mapping = UvMapping::Planar;
  EXPECT_EQ(mapping_box_problem(tc, flat), "");  // auto → along y, divides by x and z
  tc.axis = PlanarAxis::Z;
  expect_contains(mapping_box_problem(tc, flat), {"zero extent in y", "planar (along z)"});
  tc.axis = PlanarAxis::X;
  expect_contains(mapping_box_problem(tc, flat), {"zero extent in y", "planar (along x)"});
  tc.mapping = UvMapping::Cylindrical;
  expect_contains(mapping_box_problem(tc, flat), {"zero extent in y", "cylindrical"});
  tc.mapping = UvMapping::Spherical;
  EXPECT_EQ(mapping_box_problem(tc, flat), "");
  tc.mapping = UvMapping::Uv;
  EXPECT_EQ(mapping_box_problem(tc, {glm::dvec3(0), glm::dvec3(0)}), "");
}

// SPEC §9: the plane carries u = x/s + ½, v = ½ − z/s.
TEST(UvMapping, BuiltInPlaneCoordinates) {
  Primitive p = primitive("plane");
  p.size = 3;
  const LoadedMesh plane = make_primitive(p);
  int corners = 0;
  for (OpenMesh::FaceHandle f : plane.mesh.faces())
    for (OpenMesh::HalfedgeHandle h : plane.mesh.fh_range(f)) {
      const auto& q = plane.mesh.point(plane.mesh.to_vertex_handle(h));
      const glm::dvec2 uv = corner_uv(plane, f, h);
      EXPECT_DOUBLE_EQ(uv.x, q[0] / 3 + 0.5);
      EXPECT_DOUBLE_EQ(uv.y, 0.5 - q[2] / 3);
      ++corners;
    }
  EXPECT_EQ(corners, 6);
}

// ---------------------------------------------------------------------------
// The split

TEST(Subdivision, FaceOrderAndCountsAreFourToTheK) {
  const CornerMesh base = two_triangles();
  CornerMesh parent = base;
  for (int k = 1; k <= 3; ++k) {
    const CornerMesh child = subdivide(base, k);
    ASSERT_EQ(child.triangles.size(), base.triangles.size() << (2 * k));
    ASSERT_EQ(child.triangles.size(), subdivided_triangle_count(2, k));
    // Level k face 4f + j from level k − 1 face f (a, b, c):
    // (a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca).
    for (size_t f = 0; f < parent.triangles.size(); ++f) {
      const auto& P = parent.triangles[f];
      const auto* C = &child.triangles[4 * f];
      auto at = [&](const CornerMesh::Corner& c) { return child.positions[c.position]; };
      auto ppos = [&](int j) { return parent.positions[P[j].position]; };
      EXPECT_EQ(C[0][0].position, P[0].position);
      EXPECT_EQ(C[1][0].position, P[1].position);
      EXPECT_EQ(C[2][0].position, P[2].position);
      const uint32_t ab = C[0][1].position, bc = C[1][1].position, ca = C[0][2].position;
      EXPECT_EQ(C[1][2].position, ab);
      EXPECT_EQ(C[2][1].position, ca);
      EXPECT_EQ(C[2][2].position, bc);
      EXPECT_EQ(C[3][0].position, ab);
      EXPECT_EQ(C[3][1].position, bc);
      EXPECT_EQ(C[3][2].position, ca);
      EXPECT_EQ(at(C[0][1]), 0.5 * (ppos(0) + ppos(1)));
      EXPECT_EQ(at(C[1][1]), 0.5 * (ppos(1) + ppos(2)));
      EXPECT_EQ(at(C[0][2]), 0.5 * (ppos(2) + ppos(0)));
      EXPECT_EQ(C[0][1].uv, 0.5 * (P[0].uv + P[1].uv));  // uv and normals linear
      EXPECT_EQ(C[3][2].uv, 0.5 * (P[2].uv + P[0].uv));
      EXPECT_EQ(C[1][1].normal, 0.5 * (P[1].normal + P[2].normal));
    }
    parent = child;
  }
  EXPECT_EQ(subdivide(base, 0).triangles.size(), 2u);
  EXPECT_EQ(subdivided_triangle_count(3, 8), 3u * 65536);
  EXPECT_EQ(subdivided_triangle_count(uint64_t(1) << 60, 8), UINT64_MAX);
}

TEST(Subdivision, MidpointsAreSharedByTheirEdges) {
  // The icosahedron: V = 12, E = 30, F = 20, closed. Each level adds one
  // position per edge: V' = V + E, E' = 2E + 3F, F' = 4F.
  CornerMesh m = triangulated_corner_mesh(make_primitive([] {
                                            Primitive p = primitive("sphere");
                                            p.subdivisions = 0;
                                            return p;
                                          }()),
                                          NormalOptions{});
  uint64_t V = 12, E = 30, F = 20;
  ASSERT_EQ(m.positions.size(), V);
  ASSERT_EQ(m.triangles.size(), F);
  for (int k = 1; k <= 3; ++k) {
    m = subdivide(m, 1);
    V += E;
    E = 2 * E + 3 * F;
    F *= 4;
    EXPECT_EQ(m.positions.size(), V) << "level " << k;
    EXPECT_EQ(m.triangles.size(), F);
    std::set<std::array<uint64_t, 3>> distinct;
    for (const glm::dvec3& p : m.positions) distinct.insert(bits(p));
    EXPECT_EQ(distinct.size(), V) << "no duplicate positions";
  }
}

// ---------------------------------------------------------------------------
// The move, end to end through build_scene_geometry

TEST(Displacement, ConstantMapMovesTheIcosphereToRadiusOnePlusScale) {
  // B = scale × value everywhere, so P′ = P + B·N̂: on the icosahedron
  // (level 0) the normal is radial by symmetry, so |P′| = 1 + B exactly; on
  // a finer icosphere the angle-weighted normal leans off the radius a little.
  const double value = 0.75, scale = 0.4;
  for (int level : {0, 3}) {
    Primitive p = primitive("sphere");
    p.subdivisions = level;
    Displacement d;
    d.file = constant_map(value);
    d.scale = scale;
    d.coordinates.mapping = UvMapping::Spherical;
    const SceneGeometry g = build_scene_geometry(scene_of(displaced(p, d)));
    double worst = 0;
    for (const DrawVertex& v : g.vertices) worst = std::max(worst, std::abs(glm::length(v.position) - (1 + value * scale)));
    const double tolerance = level == 0 ? 1e-15 : 1e-5;
    std::printf("icosphere level %d, constant height %.2f: worst | |P'| - (1 + B) | = %.3g (tolerance %.0e)\n", level,
                value * scale, worst, tolerance);
    EXPECT_LE(worst, tolerance);
    EXPECT_EQ(g.triangles.size(), 20u << (2 * level));
    ASSERT_TRUE(g.reports[0].displacement);
    EXPECT_EQ(g.reports[0].displacement->triangles_before, 20u << (2 * level));
    EXPECT_EQ(g.reports[0].displacement->triangles_after, 20u << (2 * level));
  }
}

TEST(Displacement, LinearRampOnThePlane) {
  // 8 × 1 texels (i + ½)/8 with clamp: bilinear gives B(u) = scale·u on
  // [1/16, 15/16] and the edge texels outside. The plane (size 2) carries
  // u = x/2 + ½; its normal is +y, so each vertex rises to y = B(u).
  std::vector<float> ramp;
  for (int i = 0; i < 8; ++i) ramp.push_back((i + 0.5f) / 8);
  Displacement d;
  d.file = write_image("ramp.exr", 8, 1, ramp);
  d.scale = 0.5;
  d.subdivide = 2;
  d.wrap = Wrap::Clamp;
  Primitive p = primitive("plane");
  p.size = 2;
  const SceneGeometry g = build_scene_geometry(scene_of(displaced(p, d)));
  ASSERT_EQ(g.triangles.size(), 2u * 16);
  const DisplacementReport& r = *g.reports[0].displacement;
  EXPECT_EQ(r.triangles_before, 2u);
  EXPECT_EQ(r.triangles_after, 32u);
  EXPECT_GE(r.ms, 0);
  double worst = 0;
  for (const DrawVertex& v : g.vertices) {
    const double u = v.position.x / 2 + 0.5;
    EXPECT_DOUBLE_EQ(v.uv.x, u);
    const double expected = 0.5 * std::clamp(u, 1.0 / 16, 15.0 / 16);
    worst = std::max(worst, std::abs(v.position.y - expected));
  }
  std::printf("ramp on the plane: worst |y - B(u)| = %.3g (tolerance 1e-15)\n", worst);
  EXPECT_LE(worst, 1e-15);
  // Where all three corners have u in [¼, ¾] the moved surface is the plane
  // y = ¼·x + ¼ (slope 0.5 in u, u = x/2 + ½): normals recomputed from it.
  const glm::dvec3 tilted = glm::normalize(glm::dvec3(-0.25, 1, 0));
  int inner = 0;
  for (const DrawTriangle& t : g.triangles) {
    bool in = true;
    for (uint32_t k : t.v) in = in && std::abs(g.vertices[k].position.x) <= 0.5;
    if (!in) continue;
    ++inner;
    EXPECT_NEAR(glm::length(g.polygons[t.polygon].normal - tilted), 0, 1e-12);
    for (uint32_t k : t.v)  // vertices whose every neighbour lies on the ramp
      if (std::abs(g.vertices[k].position.x) < 0.25) EXPECT_NEAR(glm::length(g.vertices[k].normal - tilted), 0, 1e-12);
  }
  EXPECT_GT(inner, 0);
}

TEST(Displacement, NoCrackAtTheUvSeamOrCreases) {
  // A random map (repeat), so vertices on the uv sphere's seam (u = 0 and
  // u = 1 at one position) would move apart if each corner moved itself.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> value(0, 1);
  std::vector<float> noise(32 * 16);
  for (float& x : noise) x = value(rng);
  const std::string map = write_image("noise.exr", 32, 16, noise);
  struct Case {
    const char* name;
    MeshSource mesh;
    double crease;
    UvMapping mapping;
  };
  Primitive uvs = primitive("uv_sphere");
  uvs.segments = 12;
  uvs.rings = 6;
  const Case cases[] = {{"uv sphere, uv", uvs, 180, UvMapping::Uv},
                        {"cube, crease 45, uv", primitive("cube"), 45, UvMapping::Uv},
                        {"cube, crease 45, planar", primitive("cube"), 45, UvMapping::Planar},
                        {"torus, uv", primitive("torus"), 180, UvMapping::Uv},
                        // OBJ vt per corner, a seam down the side and caps creased at 45°
                        {"cylinder_uv.obj, crease 45, uv", MeshFile{CLSHADE_SOURCE_DIR "/meshes/cylinder_uv.obj"}, 45,
                         UvMapping::Uv}};
  for (const Case& c : cases) {
    for (int k : {0, 1, 2}) {
      Displacement d;
      d.file = map;
      d.scale = 0.1;
      d.subdivide = k;
      d.coordinates.mapping = c.mapping;
      Object o = displaced(c.mesh, d);
      o.normals.crease_angle = c.crease;
      const SceneGeometry g = build_scene_geometry(scene_of(o));
      const size_t open = open_edges(g);
      std::printf("%s, subdivide %d: %zu triangles, %zu open edges\n", c.name, k, g.triangles.size(), open);
      EXPECT_EQ(open, 0u) << c.name << " k = " << k;
      EXPECT_EQ(g.reports[0].displacement->zero_area_after, 0u);
    }
  }
}

TEST(Displacement, EightLevelsOnOneTriangle) {
  CornerMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const glm::dvec3 n(0, 0, 2);  // not unit: the move uses N/|N|
  m.triangles.push_back({{{0, n, {0, 0}}, {1, n, {1, 0}}, {2, n, {0, 1}}}});
  m = subdivide(m, 8);
  ASSERT_EQ(m.triangles.size(), 65536u);
  ASSERT_EQ(m.positions.size(), 257u * 258 / 2);  // the triangular grid of side 256
  displace(m, [](const glm::dvec3& p, const CornerMesh::Corner&) { return 0.25 + p.x; });
  for (const glm::dvec3& p : m.positions) EXPECT_EQ(p.z, 0.25 + p.x);
  const MovedFaces faces = recompute_normals(m, NormalOptions{}, "test");
  const glm::dvec3 expected = glm::normalize(glm::dvec3(-1, 0, 1));  // the plane z = 0.25 + x
  double worst = 0;
  for (const auto& t : m.triangles)
    for (const auto& c : t) worst = std::max(worst, glm::length(c.normal - expected));
  for (const glm::dvec3& u : faces.unit) worst = std::max(worst, glm::length(u - expected));
  std::printf("k = 8 on one triangle: 65536 triangles, worst normal error %.3g (tolerance 1e-12)\n", worst);
  EXPECT_LE(worst, 1e-12);
}

TEST(Displacement, LowestFaceChoosesAtSharedVertices) {
  // Two triangles share positions 0 and 2 with different uv: B = u picks
  // the corner of face 0 there.
  CornerMesh m = two_triangles();
  m.triangles[1][0].uv = {0.5, 0};
  m.triangles[1][1].uv = {0.25, 1};
  m.triangles[1][1].normal = {0, 1, 0};  // and a different normal at position 2
  displace(m, [](const glm::dvec3&, const CornerMesh::Corner& c) { return c.uv.x; });
  EXPECT_EQ(m.positions[0], glm::dvec3(0, 0, 0));    // face 0's u = 0
  EXPECT_EQ(m.positions[2], glm::dvec3(1, 1, 1));    // face 0's u = 1 and normal +z
  EXPECT_EQ(m.positions[3], glm::dvec3(0, 1, 0));    // face 1's own corner, u = 0
  // A zero normal falls back to the face's own normal.
  CornerMesh z = two_triangles();
  for (auto& t : z.triangles)
    for (auto& c : t) c.normal = glm::dvec3(0);
  displace(z, [](const glm::dvec3&, const CornerMesh::Corner&) { return 2.0; });
  for (const glm::dvec3& p : z.positions) EXPECT_EQ(p.z, 2.0);
}

// ---------------------------------------------------------------------------
// Checks before any work: exit 2 (InputError), naming file, place, problem

TEST(Displacement, TriangleBudgetRefusedBeforeWork) {
  // 20·4^5 = 20480 triangles split 8 times would be 1.3 G: refused at once,
  // before the (missing) height map is even opened.
  Primitive p = primitive("sphere");
  p.subdivisions = 5;
  Displacement d;
  d.file = "/nonexistent/height.png";
  d.subdivide = 8;
  d.coordinates.mapping = UvMapping::Spherical;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string msg = input_error_of([&] { build_scene_geometry(scene_of(displaced(p, d))); });
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s (%.1f ms)\n", msg.c_str(), ms);
  expect_contains(msg, {"scene.json", "/objects/0/displacement/subdivide", "20480", "1342177280", "16777216"});
  EXPECT_LT(ms, 2000);
  // The budget's edge: 256 triangles × 4^8 = exactly 16 M is allowed, 257 not.
  for (int n : {256, 257}) {
    LoadedMesh fan;
    const auto centre = fan.mesh.add_vertex({0, 0, 0});
    std::vector<OpenMesh::VertexHandle> rim;
    for (int i = 0; i < n; ++i)
      rim.push_back(fan.mesh.add_vertex({std::cos(2 * M_PI * i / n), 0, -std::sin(2 * M_PI * i / n)}));
    for (int i = 0; i < n; ++i) fan.mesh.add_face(centre, rim[i], rim[(i + 1) % n]);
    fan.report.source = "fan";
    Displacement e = d;
    e.coordinates.mapping = UvMapping::Planar;  // along y, the fan's thin direction
    const Scene s = scene_of(displaced(primitive("plane"), e));
    if (n == 256)
      EXPECT_NO_THROW(check_displacement(s, 0, fan));
    else
      expect_contains(input_error_of([&] { check_displacement(s, 0, fan); }), {"/subdivide", "16842752"});
  }
}

TEST(Displacement, MappingErrorsNameObjectAndMesh) {
  Displacement d;
  d.file = constant_map(0.5);
  // The icosphere has no texture coordinates; uv is the default mapping.
  expect_contains(input_error_of([&] { build_scene_geometry(scene_of(displaced(primitive("sphere"), d))); }),
                  {"scene.json", "/objects/0/displacement/mapping", "sphere(subdivisions=3)", "no texture coordinates"});
  // A mesh file without uv (the quad cube OBJ).
  expect_contains(input_error_of([&] {
                    build_scene_geometry(scene_of(displaced(MeshFile{CLSHADE_SOURCE_DIR "/meshes/quad_cube.obj"}, d)));
                  }),
                  {"/objects/0/displacement/mapping", "quad_cube.obj", "no texture coordinates"});
  // The plane has zero extent in y, which planar along z divides by.
  d.coordinates.mapping = UvMapping::Planar;
  d.coordinates.axis = PlanarAxis::Z;
  expect_contains(input_error_of([&] { build_scene_geometry(scene_of(displaced(primitive("plane"), d))); }),
                  {"scene.json", "/objects/0/displacement/mapping", "zero extent in y"});
  d.coordinates.axis = PlanarAxis::Auto;
  EXPECT_NO_THROW(build_scene_geometry(scene_of(displaced(primitive("plane"), d))));
  // A bad height map names its own file.
  d.file = (temp_dir() / "absent.png").string();
  expect_contains(input_error_of([&] { build_scene_geometry(scene_of(displaced(primitive("plane"), d))); }),
                  {"absent.png", "no such file"});
  // A move beyond float range (1e39), and one to infinity (B = 2 × 1.7e308).
  d.coordinates.mapping = UvMapping::Spherical;
  for (double scale : {1e39, 1.7e308}) {
    d.file = constant_map(2);
    d.scale = scale;
    expect_contains(input_error_of([&] { build_scene_geometry(scene_of(displaced(primitive("cube"), d))); }),
                    {"/objects/0/displacement/scale", "beyond float range"});
  }
  d.scale = 1e37;
  EXPECT_NO_THROW(build_scene_geometry(scene_of(displaced(primitive("cube"), d))));
}

TEST(Displacement, SharedOnlyWhenEqual) {
  // Two objects on one mesh: the same displacement is built once, another
  // scale makes its own geometry, no displacement keeps the plain mesh.
  Displacement d;
  d.file = constant_map(1);
  d.coordinates.mapping = UvMapping::Spherical;
  Primitive p = primitive("sphere");
  p.subdivisions = 0;
  Scene s = scene_of(displaced(p, d));
  s.objects.push_back(s.objects[0]);
  s.objects.push_back(s.objects[0]);
  s.objects[2].displacement->scale = 2;
  s.objects.push_back(s.objects[0]);
  s.objects[3].displacement.reset();
  const SceneGeometry g = build_scene_geometry(s);
  auto radius = [&](size_t o) { return glm::length(g.vertices[g.objects[o].first_vertex].position); };
  EXPECT_NEAR(radius(0), 2, 1e-15);
  EXPECT_NEAR(radius(1), 2, 1e-15);
  EXPECT_NEAR(radius(2), 3, 1e-15);
  EXPECT_NEAR(radius(3), 1, 1e-15);
  EXPECT_FALSE(g.reports[3].displacement);
  EXPECT_NE(displacement_key(s.objects[0].displacement), displacement_key(s.objects[2].displacement));
  EXPECT_EQ(displacement_key(std::nullopt), "");
}
