// Meshes → draw geometry: primitives, file loading and its failures, vertex
// normals (SPEC §4), triangulation, and build_scene_geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <glm/gtc/matrix_transform.hpp>
#include "base/errors.h"
#include "geometry/scene_geometry.h"
#include "geometry/mesh_loader.h"
#include "geometry/polygon.h"
#include "geometry/primitives.h"
#include "geometry/triangulate.h"
#include "geometry/normals.h"
#include "geometry/prescan.h"
#include "scene/loader.h"
#include "base/parallel_for.h"
#include <fmt/format.h>

using namespace clshade;
using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;

namespace {

std::string src(const std::string& rel) { return std::string(CLSHADE_SOURCE_DIR) + "/" + rel; }

glm::dvec3 point(const PolyMesh& m, VertexHandle v) {
  const auto& p = m.point(v);
  return {p[0], p[1], p[2]};
}

glm::dvec3 centroid(const std::vector<glm::dvec3>& ring) {
  glm::dvec3 c(0.0);
  for (const auto& p : ring) c += p;
  return c / double(ring.size());
}

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Every face's Newell normal points away from `inside` (true for convex and
// star-shaped closed meshes around that point).
void expect_outward(const PolyMesh& m, const glm::dvec3& inside = glm::dvec3(0)) {
  for (FaceHandle f : m.faces()) {
    const auto ring = face_ring(m, f);
    EXPECT_GT(glm::dot(newell_vector(ring), centroid(ring) - inside), 0) << "face " << f.idx();
  }
}

void expect_closed(const PolyMesh& m) {
  for (HalfedgeHandle h : m.halfedges()) EXPECT_FALSE(m.is_boundary(h)) << "halfedge " << h.idx();
}

LoadedMesh wrap(PolyMesh mesh) {
  LoadedMesh m;
  m.mesh = std::move(mesh);
  m.report.source = "test mesh";
  return m;
}

// The halfedge of face f that points to vertex v: f's corner at v.
HalfedgeHandle corner_of(const PolyMesh& m, FaceHandle f, VertexHandle v) {
  for (HalfedgeHandle h : m.fh_range(f))
    if (m.to_vertex_handle(h) == v) return h;
  return HalfedgeHandle();
}

void expect_near(const glm::dvec3& a, const glm::dvec3& b, double tol, const std::string& what = "") {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

double triangle_area(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  return glm::length(glm::cross(b - a, c - a)) / 2;
}

// ---------------------------------------------------------------------------
// Primitives
// ---------------------------------------------------------------------------

TEST(Icosphere, CountsUnitRadiusOutwardClosed) {
  for (int k = 0; k <= 4; ++k) {
    const PolyMesh m = make_icosphere(k);
    const size_t pow4 = size_t(1) << (2 * k);
    EXPECT_EQ(m.n_faces(), 20 * pow4) << "k=" << k;
    EXPECT_EQ(m.n_vertices(), 10 * pow4 + 2) << "k=" << k;
    for (VertexHandle v : m.vertices()) EXPECT_NEAR(glm::length(point(m, v)), 1.0, 1e-15);
    for (FaceHandle f : m.faces()) EXPECT_EQ(m.valence(f), 3u);
    expect_outward(m);
    expect_closed(m);
  }
}

TEST(Icosphere, LevelZeroIsTheSpecIcosahedron) {
  const PolyMesh m = make_icosphere(0);
  const double phi = (1 + std::sqrt(5.0)) / 2;
  expect_near(point(m, VertexHandle(0)), glm::normalize(glm::dvec3(-1, phi, 0)), 1e-15);
  expect_near(point(m, VertexHandle(4)), glm::normalize(glm::dvec3(0, -1, phi)), 1e-15);
  expect_near(point(m, VertexHandle(11)), glm::normalize(glm::dvec3(-phi, 0, 1)), 1e-15);
  // Every SPEC vertex (±1, ±φ, 0), (0, ±1, ±φ), (±φ, 0, ±1) is there.
  std::set<std::array<long, 3>> want, got;
  for (int a : {-1, 1})
    for (int b : {-1, 1}) {
      for (auto p : {glm::dvec3(a, b * phi, 0), glm::dvec3(0, a, b * phi), glm::dvec3(a * phi, 0, b)}) {
        const glm::dvec3 q = glm::normalize(p) * 1e6;
        want.insert({std::lround(q.x), std::lround(q.y), std::lround(q.z)});
      }
    }
  for (VertexHandle v : m.vertices()) {
    const glm::dvec3 q = point(m, v) * 1e6;
    got.insert({std::lround(q.x), std::lround(q.y), std::lround(q.z)});
  }
  EXPECT_EQ(want, got);
}

TEST(Icosphere, SubdivisionSplitsEachFaceAsSpecified) {
  const PolyMesh m0 = make_icosphere(0), m1 = make_icosphere(1);
  // Face 0 (a, b, c) = (0, 11, 5) becomes (a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca).
  auto corners = [](const PolyMesh& m, int f) {
    std::vector<glm::dvec3> r = face_ring(m, FaceHandle(f));
    return r;
  };
  const auto abc = corners(m0, 0);
  const glm::dvec3 a = abc[0], b = abc[1], c = abc[2];
  auto mid = [](glm::dvec3 p, glm::dvec3 q) { return glm::normalize(p + q); };
  const std::vector<std::vector<glm::dvec3>> expected = {
      {a, mid(a, b), mid(c, a)}, {b, mid(b, c), mid(a, b)}, {c, mid(c, a), mid(b, c)}, {mid(a, b), mid(b, c), mid(c, a)}};
  for (int k = 0; k < 4; ++k) {
    const auto got = corners(m1, k);
    for (int i = 0; i < 3; ++i) expect_near(got[i], expected[k][i], 1e-15, "face " + std::to_string(k));
  }
}

TEST(Plane, NormalUpTwoTrianglesUv) {
  LoadedMesh lm = make_primitive(Primitive{"plane", 3, 32, 16, 3.0});
  const PolyMesh& m = lm.mesh;
  ASSERT_EQ(m.n_faces(), 2u);
  ASSERT_EQ(m.n_vertices(), 4u);
  for (FaceHandle f : m.faces()) {
    const auto ring = face_ring(m, f);
    expect_near(glm::normalize(newell_vector(ring)), {0, 1, 0}, 1e-15);
    for (const auto& p : ring) {
      EXPECT_EQ(p.y, 0);
      EXPECT_EQ(std::abs(p.x), 1.5);
      EXPECT_EQ(std::abs(p.z), 1.5);
    }
    for (HalfedgeHandle h : m.fh_range(f)) {
      const glm::dvec3 p = point(m, m.to_vertex_handle(h));
      const auto t = m.texcoord2D(h);
      EXPECT_EQ(t[0], p.x > 0 ? 1.0 : 0.0);  // u along +x
      EXPECT_EQ(t[1], p.z < 0 ? 1.0 : 0.0);  // v along −z
    }
  }
  EXPECT_EQ(lm.uv, AttributeSource::PerCorner);
}

TEST(UvSphere, CountsOutwardClosedAndUvContinuousPerFace) {
  const int S = 12, R = 6;
  const PolyMesh m = make_uv_sphere(S, R);
  EXPECT_EQ(m.n_vertices(), size_t(2 + (R - 1) * S));
  EXPECT_EQ(m.n_faces(), size_t(S * R));
  for (VertexHandle v : m.vertices()) EXPECT_NEAR(glm::length(point(m, v)), 1.0, 1e-15);
  expect_outward(m);
  expect_closed(m);
  for (FaceHandle f : m.faces()) {
    double umin = 2, umax = -1;
    for (HalfedgeHandle h : m.fh_range(f)) {
      const auto t = m.texcoord2D(h);
      const glm::dvec3 p = point(m, m.to_vertex_handle(h));
      umin = std::min(umin, t[0]);
      umax = std::max(umax, t[0]);
      EXPECT_NEAR(t[1], std::acos(std::clamp(-p.y, -1.0, 1.0)) / M_PI, 1e-12);  // v: 0 south, 1 north
      if (std::abs(p.y) < 1 - 1e-12) {  // u = longitude / 2π, measured from +z towards +x
        double lon = std::atan2(p.x, p.z) / (2 * M_PI);
        if (lon < 0) lon += 1;
        if (t[0] == 1.0 && lon < 0.5) lon += 1;  // the seam's far side
        EXPECT_NEAR(t[0], lon, 1e-12);
      }
    }
    EXPECT_LE(umax - umin, 1.0 / S + 1e-12) << "face " << f.idx();
  }
}

TEST(Cube, EightVerticesSixOutwardQuads) {
  const PolyMesh m = make_cube(2);
  EXPECT_EQ(m.n_vertices(), 8u);
  EXPECT_EQ(m.n_faces(), 6u);
  expect_outward(m);
  expect_closed(m);
  for (FaceHandle f : m.faces()) {
    EXPECT_EQ(m.valence(f), 4u);
    const glm::dvec3 n = glm::normalize(newell_vector(face_ring(m, f)));
    EXPECT_NEAR(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0, 1e-15);
  }
}

TEST(Torus, CountsOutwardClosed) {
  const double R = 1, r = 0.25;
  const PolyMesh m = make_torus(R, r, 16, 8);
  EXPECT_EQ(m.n_vertices(), 128u);
  EXPECT_EQ(m.n_faces(), 128u);
  expect_closed(m);
  for (FaceHandle f : m.faces()) {
    const auto ring = face_ring(m, f);
    const glm::dvec3 c = centroid(ring);
    const glm::dvec3 tube = R * glm::normalize(glm::dvec3(c.x, 0, c.z));
    EXPECT_GT(glm::dot(newell_vector(ring), c - tube), 0) << "face " << f.idx();
  }
}

TEST(Primitives, BadParametersAreRefused) {
  EXPECT_THROW(make_primitive(Primitive{"sphere", -1}), std::invalid_argument);
  EXPECT_THROW(make_primitive(Primitive{"sphere", 9}), std::invalid_argument);
  EXPECT_THROW(make_primitive(Primitive{"cube", 3, 32, 16, 0.0}), std::invalid_argument);
  EXPECT_THROW(make_primitive(Primitive{"uv_sphere", 3, 2, 16}), std::invalid_argument);
  EXPECT_THROW(make_primitive(Primitive{"torus", 3, 32, 16, 1, 1, 2}), std::invalid_argument);
  EXPECT_THROW(make_primitive(Primitive{"teapot"}), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Loading
// ---------------------------------------------------------------------------

struct GoodFile {
  const char* path;
  size_t vertices, faces;
  AttributeSource normals, uv;
};

TEST(MeshIo, EachFormatLoads) {
  using A = AttributeSource;
  const GoodFile files[] = {
      {"meshes/quad_cube.obj", 8, 6, A::None, A::None},
      {"meshes/tri_box.obj", 8, 12, A::None, A::None},
      {"meshes/cylinder_uv.obj", 32, 18, A::PerCorner, A::PerCorner},
      {"meshes/star_prism.off", 20, 12, A::None, A::None},
      {"meshes/tetrahedron.ply", 4, 4, A::None, A::None},
      {"meshes/octahedron.stl", 6, 8, A::None, A::None},
      {"tests/data/tetra_le.ply", 4, 4, A::None, A::None},
      {"tests/data/tetra_be.ply", 4, 4, A::None, A::None},
      {"tests/data/square_ascii.stl", 4, 2, A::None, A::None},
      {"tests/data/noff_stoff.off", 3, 1, A::PerVertex, A::PerVertex},
      {"tests/data/negative_indices.obj", 3, 1, A::None, A::None},
      {"tests/data/comment_after_header.off", 4, 2, A::None, A::None},
      {"tests/data/counts_on_off_line.off", 4, 2, A::None, A::None},
  };
  for (const GoodFile& g : files) {
    SCOPED_TRACE(g.path);
    const LoadedMesh m = load_mesh_file(src(g.path));
    EXPECT_EQ(m.mesh.n_vertices(), g.vertices);
    EXPECT_EQ(m.mesh.n_faces(), g.faces);
    EXPECT_EQ(m.report.faces_kept, g.faces);
    EXPECT_EQ(m.report.file_faces, g.faces);
    EXPECT_EQ(m.report.faces_dropped + m.report.faces_split, 0u);
    EXPECT_EQ(m.normals, g.normals);
    EXPECT_EQ(m.uv, g.uv);
  }
}

TEST(MeshIo, ClosedMeshFilesAreOutwardAndClosed) {
  for (const char* path : {"meshes/quad_cube.obj", "meshes/tri_box.obj", "meshes/cylinder_uv.obj",
                           "meshes/star_prism.off", "meshes/tetrahedron.ply", "meshes/octahedron.stl",
                           "tests/data/tetra_le.ply"}) {
    SCOPED_TRACE(path);
    const LoadedMesh m = load_mesh_file(src(path));
    glm::dvec3 c(0.0);
    for (VertexHandle v : m.mesh.vertices()) c += point(m.mesh, v);
    expect_outward(m.mesh, c / double(m.mesh.n_vertices()));
    expect_closed(m.mesh);
  }
}

TEST(MeshIo, FileAttributesAreRead) {
  const LoadedMesh off = load_mesh_file(src("tests/data/noff_stoff.off"));
  const auto t = off.mesh.texcoord2D(VertexHandle(1));
  EXPECT_EQ(t[0], 1.0);
  EXPECT_EQ(t[1], 0.0);
  EXPECT_EQ(off.mesh.normal(VertexHandle(2))[2], 1.0);

  const LoadedMesh cyl = load_mesh_file(src("meshes/cylinder_uv.obj"));
  for (FaceHandle f : cyl.mesh.faces()) {
    EXPECT_TRUE(cyl.face_has_normals[f.idx()]);
    EXPECT_TRUE(cyl.face_has_uv[f.idx()]);
  }
  // Side face 0 has corners (bottom 0, bottom 1, top 1, top 0) with vt 1, 2, 19, 18.
  const FaceHandle f0(0);
  const HalfedgeHandle h = corner_of(cyl.mesh, f0, VertexHandle(17));  // top ring, k = 1
  ASSERT_TRUE(h.is_valid());
  EXPECT_NEAR(cyl.mesh.texcoord2D(h)[0], 1.0 / 16, 1e-6);
  EXPECT_EQ(cyl.mesh.texcoord2D(h)[1], 1.0);
}

struct BadFile {
  const char* path;
  const char* place;    // expected in InputError::place()
  const char* problem;  // expected in InputError::problem()
};

TEST(MeshIo, EveryBadFileNamesFileAndPlace) {
  const BadFile files[] = {
      {"tests/data/all_degenerate.off", "", "fewer than 3 distinct"},
      {"tests/data/bad_ascii.stl", "line 6", "vertex"},
      {"tests/data/bad_header.off", "header", "OFX"},
      {"tests/data/bad_syntax.obj", "line 4", "'x'"},
      // Fuzzer finding: OpenMesh's PLY reader loops forever on a bad version.
      {"tests/data/bad_version.ply", "header, line 2", "version"},
      {"tests/data/empty.off", "", "empty"},
      // Fuzzer finding: OpenMesh's OBJ reader misreads a comment after a face.
      {"tests/data/face_trailing_comment.obj", "line 8", "comment after a face"},
      // Fuzzer finding: OpenMesh drops an OBJ vertex beyond float range (then writes out of bounds).
      {"tests/data/float_overflow.obj", "line 2", "single-precision"},
      {"tests/data/index_out_of_range.obj", "line 5", "out of range"},
      {"tests/data/index_out_of_range.off", "face 1", "out of range"},
      {"tests/data/index_out_of_range.ply", "face 3", "out of range"},
      {"tests/data/inf.ply", "vertex 2", "not finite"},
      {"tests/data/nan.obj", "line 2", "not a finite number"},
      {"tests/data/nan.off", "vertex 1", "not a finite number"},
      {"tests/data/nan.stl", "triangle 0", "not finite"},
      {"tests/data/no_end_header.ply", "header", "end_header"},
      // Fuzzer finding: end_header as the last line without a newline threw std::out_of_range.
      {"tests/data/no_newline_after_end_header.ply", "vertex 0", "ends early"},
      {"tests/data/only_comments.obj", "", "no faces"},
      {"tests/data/trailing_data.ply", "", "after the last element"},
      {"tests/data/truncated.ply", "face 2", "ends early"},
      {"tests/data/truncated_binary.ply", "face 3", "ends early"},
      {"tests/data/unknown.xyz", "", "unknown mesh format"},
      {"tests/data/unknown_statement.obj", "line 4", "'vx'"},
      {"tests/data/wrong_counts_few.off", "line 8", "2 of the header's 3 faces"},
      {"tests/data/wrong_counts_many.off", "line 8", "more data"},
      {"tests/data/wrong_size.stl", "header", "must be 234 bytes"},
      // Issue 13: statements that are malformed, not merely degenerate (docs/inputs.md).
      {"tests/data/obj_face_no_vertices.obj", "line 7", "at least 3 vertices, found 0"},
      {"tests/data/obj_face_two_vertices.obj", "line 6", "at least 3 vertices, found 2"},
      {"tests/data/obj_face_mixed_forms.obj", "line 8", "same form"},
      {"tests/data/obj_vertex_five_numbers.obj", "line 5", "found 5"},
      {"tests/data/obj_usemtl_without_name.obj", "line 5", "'usemtl' needs a material name"},
      {"tests/data/obj_mtllib_without_name.obj", "line 1", "'mtllib' needs"},
      {"tests/data/obj_line_continuation.obj", "line 5", "continued with '\\'"},
      {"tests/data/obj_corner_empty_texcoord.obj", "line 5", "texture coordinate index missing"},
      {"tests/data/off_face_colour_two_numbers.off", "face 0", "a face colour is 1, 3 or 4 numbers"},
      {"tests/data/off_vertex_colour_two_numbers.off", "vertex 0", "a colour of 1, 3 or 4 numbers"},
      {"tests/data/ply_second_vertex_element.ply", "header, line 7", "a second element 'vertex'"},
      {"tests/data/ply_duplicate_property.ply", "header, line 7", "a second property 'y'"},
      {"tests/data/ply_second_format.ply", "header, line 3", "a second format line"},
      {"tests/data/ply_uchar_out_of_range.ply", "vertex 1", "outside its range"},
      {"tests/data/stl_facet_without_normal.stl", "line 2", "facet"},
      {"tests/data/stl_facet_normal_not_a_number.stl", "line 2", "'zero' is not a number"},
      {"tests/data/stl_outer_without_loop.stl", "line 3", "expected 'outer loop'"},
      {"tests/data/does_not_exist.obj", "", "no such file"},
      {"tests/data", "", "unknown mesh format"},
  };
  for (const BadFile& b : files) {
    SCOPED_TRACE(b.path);
    const std::string path = src(b.path);
    try {
      load_mesh_file(path);
      ADD_FAILURE() << "loaded without an error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_NE(e.place().find(b.place), std::string::npos) << e.what();
      if (*b.place == '\0') EXPECT_EQ(e.place(), "") << e.what();
      EXPECT_NE(e.problem().find(b.problem), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    }
  }
}

// Legal but degenerate, or legal and unused: read, with a note where faces drop.
TEST(MeshIo, LegalStatementsThatClshadeDoesNotUseAreAccepted) {
  // usemtl naming a material no file defines (and an mtllib that is never opened).
  const LoadedMesh obj = load_mesh_file(src("tests/data/obj_usemtl_undefined.obj"));
  EXPECT_EQ(obj.mesh.n_faces(), 1u);
  // COFF colours of 1 (index), 3 (RGB) and 4 (RGBA) numbers, and a face colour.
  const LoadedMesh off = load_mesh_file(src("tests/data/off_colours_legal.off"));
  EXPECT_EQ(off.mesh.n_faces(), 1u);
  EXPECT_EQ(off.mesh.n_vertices(), 3u);
}

// A face longer than kMaxFaceCorners is refused in every format, naming the
// place, before OpenMesh or the triangulation sees it.
TEST(MeshIo, FaceCornerBoundInEveryFormat) {
  const size_t n = kMaxFaceCorners + 1;
  const std::string dir = ::testing::TempDir();
  std::string ring_v, obj_f = "f", off_f = std::to_string(n), ply_f = std::to_string(n);
  for (size_t i = 0; i < n; ++i) {
    const double a = 2 * M_PI * double(i) / double(n);
    ring_v += fmt::format("{} {} 0\n", std::cos(a), std::sin(a));
    obj_f += " " + std::to_string(i + 1);
    off_f += " " + std::to_string(i);
    ply_f += " " + std::to_string(i);
  }
  {
    std::ofstream o(dir + "/long_face.obj");
    std::string::size_type at = 0;
    while (at < ring_v.size()) {
      const auto nl = ring_v.find('\n', at);
      o << "v " << ring_v.substr(at, nl - at) << "\n";
      at = nl + 1;
    }
    o << obj_f << "\n";
  }
  std::ofstream(dir + "/long_face.off") << "OFF\n" << n << " 1 0\n" << ring_v << off_f << "\n";
  // The list count type int: "uchar" could not even say n.
  std::ofstream(dir + "/long_face.ply")
      << "ply\nformat ascii 1.0\nelement vertex " << n
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
         "property list int int vertex_indices\nend_header\n"
      << ring_v << ply_f << "\n";
  const std::pair<const char*, const char*> files[] = {
      {"long_face.obj", "line 4098"}, {"long_face.off", "face 0"}, {"long_face.ply", "face 0"}};
  for (const auto& [name, place] : files) {
    SCOPED_TRACE(name);
    try {
      load_mesh_file(dir + "/" + name);
      ADD_FAILURE() << "loaded without an error";
    } catch (const InputError& e) {
      EXPECT_NE(e.place().find(place), std::string::npos) << e.what();
      EXPECT_NE(e.problem().find(fmt::format("a face of {} vertices; at most {}", n, kMaxFaceCorners)),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(MeshIo, NonManifoldFacesAreSplitNeverLost) {
  // Three triangles on one edge: the third cannot share it and is kept on
  // copies of its vertices.
  const LoadedMesh edge = load_mesh_file(src("tests/data/nonmanifold_edge.off"));
  EXPECT_EQ(edge.report.file_faces, 3u);
  EXPECT_EQ(edge.report.faces_kept, 3u);
  EXPECT_EQ(edge.report.faces_split, 1u);
  EXPECT_EQ(edge.report.faces_dropped, 0u);
  EXPECT_EQ(edge.mesh.n_vertices(), 5u + 3u);
  size_t marked = 0;
  for (FaceHandle f : edge.mesh.faces()) marked += edge.mesh.status(f).fixed_nonmanifold();
  EXPECT_EQ(marked, 1u);

  // A closed fan at vertex 0, then two faces touching only that vertex.
  const LoadedMesh bowtie = load_mesh_file(src("tests/data/bowtie.off"));
  EXPECT_EQ(bowtie.report.file_faces, 6u);
  EXPECT_EQ(bowtie.report.faces_kept, 6u);
  EXPECT_GE(bowtie.report.faces_split, 1u);
  EXPECT_EQ(bowtie.report.faces_dropped, 0u);
  EXPECT_EQ(bowtie.report.faces_kept + bowtie.report.faces_dropped, bowtie.report.file_faces);
}

TEST(MeshIo, DegenerateFacesDroppedAndCounted) {
  const LoadedMesh off = load_mesh_file(src("tests/data/degenerate.off"));
  EXPECT_EQ(off.report.file_faces, 4u);
  EXPECT_EQ(off.report.faces_dropped, 1u);  // "3 0 0 3"
  EXPECT_EQ(off.report.faces_kept, 3u);     // "4 0 2 2 3" kept as the triangle 0 2 3
  EXPECT_EQ(off.mesh.valence(FaceHandle(2)), 3u);

  const LoadedMesh stl = load_mesh_file(src("tests/data/degenerate.stl"));
  EXPECT_EQ(stl.report.file_faces, 3u);
  EXPECT_EQ(stl.report.faces_dropped, 1u);
  EXPECT_EQ(stl.report.faces_kept, 2u);
}

// Legal in the grammar but degenerate: read, dropped and counted (the render's
// note), never an error (docs/inputs.md).
TEST(MeshIo, LegalDegenerateFacesAreANoteInEveryFormat) {
  const std::pair<const char*, size_t> files[] = {
      {"tests/data/obj_degenerate_faces.obj", 2},  // f 1 1 2, f 2 3 3 2
      {"tests/data/ply_degenerate_faces.ply", 3},  // lists of 0, 2, and 3 with a repeat
      {"tests/data/off_short_faces.off", 2}};      // faces of 1 and 2 corners
  for (const auto& [file, dropped] : files) {
    SCOPED_TRACE(file);
    const LoadedMesh m = load_mesh_file(src(file));
    EXPECT_EQ(m.report.faces_dropped, dropped);
    EXPECT_EQ(m.report.faces_kept, 1u);
  }
}

// Our PLY reader (geometry/ply_reader.h) against what OpenMesh's did not do.
std::string write_binary_ply(const std::string& name, const std::string& vertex_properties,
                             const std::string& vertex_bytes, const std::string& face_header,
                             const std::string& face_bytes, int vertices, int faces) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\nelement vertex " << vertices << "\n"
      << vertex_properties << "element face " << faces << "\n" << face_header << "end_header\n"
      << vertex_bytes << face_bytes;
  return path;
}

template <class T>
std::string bytes_of(std::initializer_list<T> values) {
  std::string s;
  for (T v : values) s.append(reinterpret_cast<const char*>(&v), sizeof v);
  return s;
}

TEST(PlyReader, DoublesStayDoubleAndIntegersAreRead) {
  // OpenMesh 9.0 rounds double coordinates to float and reads integer ones as 0.
  const double x = 0.1, y = 1.0 + 1e-12;
  const std::string verts = bytes_of<double>({x, y, 0, 1, 0, 0, 0, 1, 0});
  const std::string faces = std::string(1, char(3)) + bytes_of<int32_t>({0, 1, 2});
  const LoadedMesh m = load_mesh_file(write_binary_ply(
      "clshade_double.ply", "property double x\nproperty double y\nproperty double z\n", verts,
      "property list uchar int vertex_indices\n", faces, 3, 1));
  EXPECT_EQ(m.mesh.point(VertexHandle(0))[0], x);
  EXPECT_EQ(m.mesh.point(VertexHandle(0))[1], y);

  const std::string ints = bytes_of<int16_t>({-3, 7, 0, 1, 0, 0, 0, 1, 0});
  const LoadedMesh n = load_mesh_file(write_binary_ply(
      "clshade_short.ply", "property short x\nproperty short y\nproperty short z\n", ints,
      "property list uchar int vertex_indices\n", faces, 3, 1));
  EXPECT_EQ(n.mesh.point(VertexHandle(0))[0], -3.0);
  EXPECT_EQ(n.mesh.point(VertexHandle(0))[1], 7.0);
}

TEST(PlyReader, EveryTextureCoordinateNameOfSpecFiveIsRead) {
  const std::string faces = std::string(1, char(3)) + bytes_of<int32_t>({0, 1, 2});
  for (const auto& [u, v] : {std::pair{"u", "v"}, std::pair{"s", "t"}, std::pair{"texture_u", "texture_v"}}) {
    SCOPED_TRACE(u);
    // x y z, then a colour to skip, then the coordinates.
    std::string verts;
    for (int k = 0; k < 3; ++k)
      verts += bytes_of<float>({float(k == 1), float(k == 2), 0}) + std::string(1, char(200)) +
               bytes_of<float>({0.25f * float(k), 0.5f + 0.125f * float(k)});
    const LoadedMesh m = load_mesh_file(write_binary_ply(
        "clshade_uv.ply",
        fmt::format("property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
                    "property float {}\nproperty float {}\n", u, v),
        verts, "property list uchar int vertex_indices\n", faces, 3, 1));
    ASSERT_EQ(m.uv, AttributeSource::PerVertex);
    EXPECT_EQ(m.normals, AttributeSource::None);
    EXPECT_EQ(m.mesh.texcoord2D(VertexHandle(2))[0], 0.5);
    EXPECT_EQ(m.mesh.texcoord2D(VertexHandle(2))[1], 0.75);
    EXPECT_EQ(m.mesh.point(VertexHandle(2))[1], 1.0);
  }
}

TEST(PlyReader, OtherFaceListsAreSkippedAndBadLayoutsRefused) {
  // A face with a texcoord list after its indices (as MeshLab writes) and a flag.
  const std::string verts = bytes_of<float>({0, 0, 0, 1, 0, 0, 0, 1, 0});
  const std::string face = std::string(1, char(3)) + bytes_of<int32_t>({0, 1, 2}) + std::string(1, char(6)) +
                           bytes_of<float>({0, 0, 1, 0, 0, 1}) + std::string(1, char(9));
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const LoadedMesh m = load_mesh_file(write_binary_ply(
      "clshade_face_lists.ply", xyz, verts,
      "property list uchar int vertex_indices\nproperty list uchar float texcoord\nproperty uchar flags\n", face, 3,
      1));
  EXPECT_EQ(m.mesh.n_faces(), 1u);

  const std::string no_indices = write_binary_ply("clshade_no_indices.ply", xyz, verts, "property uchar flags\n",
                                                  std::string(1, char(1)), 3, 1);
  try {
    load_mesh_file(no_indices);
    FAIL() << "a face element without vertex_indices was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "header");
    EXPECT_NE(e.problem().find("vertex_indices"), std::string::npos) << e.problem();
  }

  const std::string path = ::testing::TempDir() + "clshade_face_first.ply";
  std::ofstream(path) << "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
                         "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
                         "3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n";
  try {
    load_mesh_file(path);
    FAIL() << "a face element before the vertex element was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("before the vertex element"), std::string::npos) << e.problem();
  }
}

TEST(PlyReader, AsciiFloatIsTheNearestFloat) {
  // A float property holds the float nearest the text, a double one the double.
  const std::string path = ::testing::TempDir() + "clshade_ascii_float.ply";
  std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                         "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                         "0.1 0 0.1\n1 0 0\n0 1 0\n3 0 1 2\n";
  const LoadedMesh m = load_mesh_file(path);
  EXPECT_EQ(m.mesh.point(VertexHandle(0))[0], double(0.1f));
  EXPECT_EQ(m.mesh.point(VertexHandle(0))[2], 0.1);
}

TEST(MeshIo, PolygonTouchingItselfKeepsItsShape) {
  // A hexagon 0 1 2 0 3 4 through vertex 0 twice: two triangles meeting at 0.
  const std::string path = ::testing::TempDir() + "clshade_touching.off";
  std::ofstream(path) << "OFF\n5 1 0\n0 0 0\n1 0 0\n1 1 0\n-1 0 0\n-1 -1 0\n6 0 1 2 0 3 4\n";
  const LoadedMesh m = load_mesh_file(path);
  EXPECT_EQ(m.report.faces_kept, 1u);
  EXPECT_EQ(m.report.faces_split, 1u);
  EXPECT_EQ(m.mesh.valence(FaceHandle(0)), 6u);
  const auto ring = face_ring(m.mesh, FaceHandle(0));
  double area = 0;
  for (const CornerTriangle& t : triangulate_polygon(ring)) area += triangle_area(ring[t[0]], ring[t[1]], ring[t[2]]);
  EXPECT_NEAR(area, 1.0, 1e-15);
}

// ---------------------------------------------------------------------------
// Vertex normals
// ---------------------------------------------------------------------------

// Two triangles around v = 0 sharing the edge 0–1:
//   A = (0, 2, 1): v, (1,0,0), (0,1,0): normal +z, area 1/2, angle at v 90°;
//   B = (0, 1, 3): v, (0,1,0), (0,2,2): normal +x, area 1, angle at v 45°.
LoadedMesh two_faces_at_a_vertex() {
  PolyMesh m;
  const VertexHandle v = m.add_vertex({0, 0, 0}), b = m.add_vertex({0, 1, 0}), a = m.add_vertex({1, 0, 0}),
                     c = m.add_vertex({0, 2, 2});
  m.add_face(v, a, b);
  m.add_face(v, b, c);
  return wrap(std::move(m));
}

glm::dvec3 normal_at(const LoadedMesh& m, int face, int vertex, NormalOptions o) {
  const FaceNormals faces = face_normals(m.mesh);
  const auto normals = corner_normals(m, faces, o);
  return normals[corner_of(m.mesh, FaceHandle(face), VertexHandle(vertex)).idx()];
}

TEST(VertexNormals, WeightingsWorkedOutByHand) {
  const LoadedMesh m = two_faces_at_a_vertex();
  NormalOptions o;
  o.weighting = NormalWeighting::Angle;  // (π/2)·z + (π/4)·x
  expect_near(normal_at(m, 0, 0, o), glm::dvec3(1, 0, 2) / std::sqrt(5.0), 1e-15);
  o.weighting = NormalWeighting::Area;  // (1/2)·z + 1·x
  expect_near(normal_at(m, 0, 0, o), glm::dvec3(2, 0, 1) / std::sqrt(5.0), 1e-15);
  o.weighting = NormalWeighting::Uniform;
  expect_near(normal_at(m, 0, 0, o), glm::dvec3(1, 0, 1) / std::sqrt(2.0), 1e-15);
  // Vertex 3 belongs to B only.
  expect_near(normal_at(m, 1, 3, o), glm::dvec3(1, 0, 0), 1e-15);
}

TEST(VertexNormals, CreaseAngleIsInclusive) {
  const LoadedMesh m = two_faces_at_a_vertex();  // the faces meet at exactly 90°
  NormalOptions o;
  o.weighting = NormalWeighting::Uniform;
  o.crease_angle = 90;
  expect_near(normal_at(m, 0, 0, o), glm::dvec3(1, 0, 1) / std::sqrt(2.0), 1e-15);
  o.crease_angle = 89.999;
  expect_near(normal_at(m, 0, 0, o), glm::dvec3(0, 0, 1), 0);
  expect_near(normal_at(m, 1, 0, o), glm::dvec3(1, 0, 0), 0);
  o.crease_angle = 0;
  expect_near(normal_at(m, 0, 0, o), glm::dvec3(0, 0, 1), 0);

  // 45° exactly: a roof with faces tilted ±22.5°... here normals (0,0,1) and (1,0,1)/√2.
  PolyMesh r;
  const VertexHandle v0 = r.add_vertex({0, 0, 0}), v1 = r.add_vertex({0, 1, 0}), v2 = r.add_vertex({-1, 0, 0}),
                     v3 = r.add_vertex({1, 0, -1});
  r.add_face(v0, v1, v2);  // z = 0 plane, normal +z
  r.add_face(v0, v3, v1);  // normal (1, 0, 1)/√2
  const LoadedMesh roof = wrap(std::move(r));
  const double angle = std::acos(glm::dot(glm::normalize(newell_vector(face_ring(roof.mesh, FaceHandle(1)))),
                                          glm::dvec3(0, 0, 1)));
  ASSERT_NEAR(angle * 180 / M_PI, 45, 1e-12);
  o.crease_angle = 45;
  expect_near(normal_at(roof, 0, 0, o), glm::normalize(glm::dvec3(0, 0, 1) + glm::dvec3(1, 0, 1) / std::sqrt(2.0)),
              1e-15);
  o.crease_angle = 44.99;
  expect_near(normal_at(roof, 0, 0, o), glm::dvec3(0, 0, 1), 1e-15);
}

TEST(VertexNormals, UniformMatchesOpenMesh) {
  std::vector<LoadedMesh> meshes;
  meshes.push_back(wrap(make_icosphere(2)));
  meshes.push_back(wrap(make_uv_sphere(10, 5)));
  meshes.push_back(wrap(make_torus(1, 0.4, 9, 7)));
  meshes.push_back(load_mesh_file(src("meshes/star_prism.off")));
  meshes.push_back(load_mesh_file(src("meshes/tri_box.obj")));
  meshes.push_back(load_mesh_file(src("tests/data/degenerate.off")));
  for (const LoadedMesh& m : meshes) {
    PolyMesh om = m.mesh;
    om.request_face_normals();
    om.request_vertex_normals();
    om.update_face_normals();
    om.update_vertex_normals();
    NormalOptions o;
    o.weighting = NormalWeighting::Uniform;
    const FaceNormals faces = face_normals(m.mesh);
    const auto ours = corner_normals(m, faces, o);
    for (FaceHandle f : m.mesh.faces()) {
      if (faces.zero_area[f.idx()]) continue;
      for (HalfedgeHandle h : m.mesh.fh_range(f)) {
        const auto& n = om.normal(m.mesh.to_vertex_handle(h));
        expect_near(ours[h.idx()], {n[0], n[1], n[2]}, 1e-12, m.report.source);
      }
    }
  }
}

// The normals run on every host thread above kParallelMinimum elements
// (base/parallel_for.h); each element is written by one thread, so one and
// two threads give the same bits, with every weighting and crease.
TEST(VertexNormals, SameBitsOnOneAndTwoThreads) {
  const LoadedMesh m = wrap(make_icosphere(6));  // 40 962 vertices, 81 920 faces
  ASSERT_GT(m.mesh.n_faces(), kParallelMinimum);
  auto run = [&](const char* threads, NormalOptions o) {
    setenv("CLSHADE_HOST_THREADS", threads, 1);
    const FaceNormals faces = face_normals(m.mesh);
    auto corners = corner_normals(m, faces, o);
    unsetenv("CLSHADE_HOST_THREADS");
    return std::pair(faces.unit, corners);
  };
  for (NormalWeighting w : {NormalWeighting::Angle, NormalWeighting::Area, NormalWeighting::Uniform})
    for (double crease : {180.0, 30.0}) {
      NormalOptions o;
      o.weighting = w;
      o.crease_angle = crease;
      const auto one = run("1", o), two = run("2", o);
      EXPECT_TRUE(one.first == two.first);
      EXPECT_TRUE(one.second == two.second) << "weighting " << int(w) << ", crease " << crease;
    }
}

TEST(VertexNormals, CreaseZeroGivesFaceNormalsAnd180Smooth) {
  const LoadedMesh m = load_mesh_file(src("meshes/star_prism.off"));
  const FaceNormals faces = face_normals(m.mesh);
  NormalOptions o;
  o.crease_angle = 0;
  const auto sharp = corner_normals(m, faces, o);
  for (FaceHandle f : m.mesh.faces())
    for (HalfedgeHandle h : m.mesh.fh_range(f)) expect_near(sharp[h.idx()], faces.unit[f.idx()], 1e-15);
  o.crease_angle = 180;
  const auto smooth = corner_normals(m, faces, o);
  for (VertexHandle v : m.mesh.vertices()) {
    std::set<std::array<double, 3>> distinct;
    for (HalfedgeHandle h : m.mesh.vih_range(v))
      if (!m.mesh.is_boundary(h)) distinct.insert({smooth[h.idx()].x, smooth[h.idx()].y, smooth[h.idx()].z});
    EXPECT_EQ(distinct.size(), 1u) << "vertex " << v.idx();  // bit for bit the same at every corner
  }
}

TEST(VertexNormals, ZeroSumFallsBackToTheFaceNormal) {
  // A two-sided sheet: the same triangle twice, opposite windings. OpenMesh
  // takes it as a closed two-face mesh; every vertex sum is exactly zero.
  PolyMesh s;
  const VertexHandle a = s.add_vertex({0, 0, 0}), b = s.add_vertex({1, 0, 0}), c = s.add_vertex({0, 1, 0});
  ASSERT_TRUE(s.add_face(a, b, c).is_valid());
  ASSERT_TRUE(s.add_face(a, c, b).is_valid());
  const LoadedMesh m = wrap(std::move(s));
  const FaceNormals faces = face_normals(m.mesh);
  for (NormalWeighting w : {NormalWeighting::Angle, NormalWeighting::Area, NormalWeighting::Uniform}) {
    NormalOptions o;
    o.weighting = w;
    const auto n = corner_normals(m, faces, o);
    for (FaceHandle f : m.mesh.faces())
      for (HalfedgeHandle h : m.mesh.fh_range(f)) EXPECT_EQ(n[h.idx()], faces.unit[f.idx()]);
  }
  EXPECT_EQ(faces.unit[0], glm::dvec3(0, 0, 1));
  EXPECT_EQ(faces.unit[1], glm::dvec3(0, 0, -1));
}

TEST(VertexNormals, NeverNaNAndZeroAreaFacesContributeNothing) {
  const LoadedMesh m = load_mesh_file(src("tests/data/degenerate.off"));
  const FaceNormals faces = face_normals(m.mesh);
  EXPECT_TRUE(faces.zero_area[1]);  // "3 1 4 5": collinear
  EXPECT_EQ(faces.area[1], 0.0);
  for (double crease : {0.0, 30.0, 180.0})
    for (NormalWeighting w : {NormalWeighting::Angle, NormalWeighting::Area, NormalWeighting::Uniform}) {
      NormalOptions o;
      o.weighting = w;
      o.crease_angle = crease;
      for (const glm::dvec3& n : corner_normals(m, faces, o)) {
        EXPECT_TRUE(finite(n));
        EXPECT_NEAR(glm::length(n), 1.0, 1e-15);
      }
    }
  // Vertex 1 is in the triangle 0 1 2 (+z) and the zero-area face: its normal is +z.
  NormalOptions o;
  expect_near(normal_at(m, 0, 1, o), {0, 0, 1}, 1e-15);
}

// An L-shaped hexagon 0 (0,0) 1 (2,0) 2 (2,1) 3 (1,1) 4 (1,2) 5 (0,2): vertex 2
// is a convex corner (90°), vertex 3 the reflex one (270°). A triangle
// hinged on one of its edges, tilted out of the plane, shares the corner.
LoadedMesh l_with_flap(int a, int b, glm::dvec3 tip) {
  PolyMesh p;
  std::vector<VertexHandle> v;
  for (glm::dvec3 q : {glm::dvec3(0, 0, 0), glm::dvec3(2, 0, 0), glm::dvec3(2, 1, 0), glm::dvec3(1, 1, 0),
                       glm::dvec3(1, 2, 0), glm::dvec3(0, 2, 0), tip})
    v.push_back(p.add_vertex({q.x, q.y, q.z}));
  p.add_face(std::vector<VertexHandle>{v[0], v[1], v[2], v[3], v[4], v[5]});
  p.add_face(v[b], v[a], v[6]);  // the hexagon has a→b, the flap b→a
  return wrap(std::move(p));
}

double corner_angle(glm::dvec3 at, glm::dvec3 p, glm::dvec3 q) {
  const glm::dvec3 e1 = p - at, e2 = q - at;
  return std::acos(glm::dot(e1, e2) / (glm::length(e1) * glm::length(e2)));
}

TEST(VertexNormals, AngleWeightingUsesInteriorAnglesAboveHalfATurn) {
  NormalOptions o;  // angle weighting, crease 180
  {
    const glm::dvec3 tip(3, 0.5, 1);
    const LoadedMesh m = l_with_flap(1, 2, tip);  // flap on the edge 1–2
    const double flap = corner_angle({2, 1, 0}, {2, 0, 0}, tip);
    const glm::dvec3 want = glm::normalize(M_PI / 2 * glm::dvec3(0, 0, 1) + flap * face_normals(m.mesh).unit[1]);
    expect_near(normal_at(m, 0, 2, o), want, 1e-14);
  }
  {
    const glm::dvec3 tip(1.5, 1.5, 1);
    const LoadedMesh m = l_with_flap(2, 3, tip);  // flap on the edge 2–3
    const double flap = corner_angle({1, 1, 0}, {2, 1, 0}, tip);
    const glm::dvec3 want = glm::normalize(3 * M_PI / 2 * glm::dvec3(0, 0, 1) + flap * face_normals(m.mesh).unit[1]);
    expect_near(normal_at(m, 0, 3, o), want, 1e-14);
    expect_near(normal_at(m, 0, 4, o), {0, 0, 1}, 1e-15);  // only in the hexagon
  }
}

TEST(VertexNormals, FileSource) {
  NormalOptions o;
  o.source = NormalSource::File;
  const LoadedMesh cyl = load_mesh_file(src("meshes/cylinder_uv.obj"));
  const FaceNormals faces = face_normals(cyl.mesh);
  const auto n = corner_normals(cyl, faces, o);
  for (FaceHandle f : cyl.mesh.faces()) {
    for (HalfedgeHandle h : cyl.mesh.fh_range(f)) {
      const glm::dvec3 p = point(cyl.mesh, cyl.mesh.to_vertex_handle(h));
      const glm::dvec3 want = f.idx() < 16 ? glm::normalize(glm::dvec3(p.x, 0, p.z)) : glm::dvec3(0, f.idx() == 16 ? 1 : -1, 0);
      expect_near(n[h.idx()], want, 1e-6, "face " + std::to_string(f.idx()));
    }
  }
  const LoadedMesh off = load_mesh_file(src("tests/data/noff_stoff.off"));
  for (const glm::dvec3& v : corner_normals(off, face_normals(off.mesh), o)) expect_near(v, {0, 0, 1}, 0);

  const LoadedMesh partial = load_mesh_file(src("tests/data/partial_normals.obj"));
  try {
    corner_normals(partial, face_normals(partial.mesh), o);
    ADD_FAILURE() << "no error for a face without normals";
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "face 1");
    EXPECT_EQ(e.file(), src("tests/data/partial_normals.obj"));
  }
  const LoadedMesh none = load_mesh_file(src("meshes/quad_cube.obj"));
  EXPECT_THROW(corner_normals(none, face_normals(none.mesh), o), InputError);
}

// ---------------------------------------------------------------------------
// Triangulation
// ---------------------------------------------------------------------------

double polygon_area(const std::vector<glm::dvec3>& ring) { return glm::length(newell_vector(ring)) / 2; }

// Triangles cover the polygon exactly: same total area, each wound like the
// polygon, none with zero area, each inside (centroid inside the polygon).
void expect_exact_cover(const std::vector<glm::dvec3>& ring, const std::vector<CornerTriangle>& tris) {
  const glm::dvec3 n = glm::normalize(newell_vector(ring));
  double area = 0;
  for (const CornerTriangle& t : tris) {
    const glm::dvec3 a = ring[t[0]], b = ring[t[1]], c = ring[t[2]];
    const glm::dvec3 tn = glm::cross(b - a, c - a);
    EXPECT_GT(glm::dot(tn, n), 0) << "triangle wound against the polygon";
    EXPECT_GT(glm::length(tn), 0);
    area += glm::length(tn) / 2;
    // Centroid inside: winding number of the polygon around it, in its plane.
    const glm::dvec3 m = (a + b + c) / 3.0;
    double winding = 0;
    for (size_t i = 0; i < ring.size(); ++i) {
      const glm::dvec3 p = ring[i] - m, q = ring[(i + 1) % ring.size()] - m;
      if (glm::length(p) == 0 || glm::length(q) == 0) continue;
      winding += std::atan2(glm::dot(glm::cross(p, q), n), glm::dot(p, q));
    }
    EXPECT_NEAR(winding, 2 * M_PI, 1e-9) << "triangle outside the polygon";
  }
  EXPECT_NEAR(area, polygon_area(ring), 1e-12 * std::max(1.0, polygon_area(ring)));
}

std::vector<glm::dvec3> star(int points, double outer, double inner, const glm::dmat3& frame = glm::dmat3(1)) {
  std::vector<glm::dvec3> ring;
  for (int k = 0; k < 2 * points; ++k) {
    const double a = M_PI / 2 + k * M_PI / points, r = k % 2 ? inner : outer;
    ring.push_back(frame * glm::dvec3(r * std::cos(a), r * std::sin(a), 0));
  }
  return ring;
}

TEST(Triangulate, ConvexIsAFanOfNMinus2) {
  std::vector<glm::dvec3> hexagon;
  for (int k = 0; k < 6; ++k) hexagon.push_back({std::cos(k * M_PI / 3), std::sin(k * M_PI / 3), 0});
  const auto tris = triangulate_polygon(hexagon);
  ASSERT_EQ(tris.size(), 4u);
  for (uint32_t k = 0; k < 4; ++k) EXPECT_EQ(tris[k], (CornerTriangle{0, k + 1, k + 2}));
  expect_exact_cover(hexagon, tris);
  const std::vector<glm::dvec3> tri{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_EQ(triangulate_polygon(tri), (std::vector<CornerTriangle>{{0, 1, 2}}));
}

TEST(Triangulate, ConcaveStarCoveredExactly) {
  const auto s = star(5, 1, 0.4);
  const auto tris = triangulate_polygon(s);
  EXPECT_EQ(tris.size(), 8u);
  expect_exact_cover(s, tris);
  // The same star tilted in space and wound the other way.
  const glm::dmat3 frame = glm::dmat3(glm::rotate(glm::dmat4(1), 1.1, glm::normalize(glm::dvec3(1, 2, 3))));
  auto t = star(7, 2, 0.3, frame);
  std::reverse(t.begin(), t.end());
  expect_exact_cover(t, triangulate_polygon(t));
}

TEST(Triangulate, CollinearAndRepeatedVertices) {
  // A square with a vertex in the middle of each side, and a repeated corner.
  const std::vector<glm::dvec3> sq{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 0, 0}, {2, 1, 0}, {2, 2, 0},
                                   {1, 2, 0}, {0, 2, 0}, {0, 1, 0}, {0, 0, 0}};
  const auto tris = triangulate_polygon(sq);
  expect_exact_cover(sq, tris);
  EXPECT_LE(tris.size(), 6u);
  // Concave with collinear runs: an L with extra points on its edges.
  const std::vector<glm::dvec3> l{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {3, 1, 0}, {2, 1, 0},
                                  {1, 1, 0}, {1, 2, 0}, {1, 3, 0}, {0, 3, 0}, {0, 2, 0}, {0, 1, 0}};
  expect_exact_cover(l, triangulate_polygon(l));
  // Two triangles joined at a repeated vertex (a polygon touching itself).
  const std::vector<glm::dvec3> touching{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {-1, 0, 0}, {-1, -1, 0}};
  const auto tt = triangulate_polygon(touching);
  double area = 0;
  for (const CornerTriangle& t : tt) area += triangle_area(touching[t[0]], touching[t[1]], touching[t[2]]);
  EXPECT_NEAR(area, 1.0, 1e-15);
}

TEST(Triangulate, DegeneratePolygonsGiveNothing) {
  EXPECT_TRUE(triangulate_polygon({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}).empty());
  EXPECT_TRUE(triangulate_polygon({{0, 0, 0}, {1, 0, 0}, {1, 0, 0}}).empty());
  EXPECT_TRUE(triangulate_polygon({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}}).empty());
  EXPECT_TRUE(triangulate_polygon({}).empty());
}

TEST(Triangulate, SelfIntersectingPolygonsEndAndKeepWinding) {
  // A pentagram {5/2}: turns left everywhere but is not convex.
  std::vector<glm::dvec3> pentagram;
  for (int k = 0; k < 5; ++k) {
    const double a = M_PI / 2 + k * 4 * M_PI / 5;
    pentagram.push_back({std::cos(a), std::sin(a), 0});
  }
  const auto tris = triangulate_polygon(pentagram);
  EXPECT_LE(tris.size(), 3u);
  const glm::dvec3 n = newell_vector(pentagram);
  for (const CornerTriangle& t : tris)
    EXPECT_GT(glm::dot(glm::cross(pentagram[t[1]] - pentagram[t[0]], pentagram[t[2]] - pentagram[t[0]]), n), 0);
  // A figure eight: ends, whatever it emits.
  triangulate_polygon({{0, 0, 0}, {2, 2, 0}, {2, 0, 0}, {0, 2, 0}, {-1, 1, 0}});
}

TEST(Triangulate, RandomStarShapedPolygons) {
  std::mt19937 rng(20240613);
  std::uniform_real_distribution<double> radius(0.1, 1.0), jitter(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 4 + trial % 30;
    std::vector<glm::dvec3> ring;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * (k + 0.8 * jitter(rng)) / n;
      const double r = radius(rng);
      ring.push_back({r * std::cos(a), r * std::sin(a), 0.0});
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_exact_cover(ring, triangulate_polygon(ring));
  }
}

// ---------------------------------------------------------------------------
// Scene geometry
// ---------------------------------------------------------------------------

Object object_of(MeshSource mesh) {
  Object o;
  o.mesh = std::move(mesh);
  return o;
}

Primitive primitive(const std::string& kind) {
  Primitive p;
  p.kind = kind;
  return p;
}

TEST(Geometry, PositionsByMNormalsByInverseTranspose) {
  Scene scene;
  Object o = object_of(primitive("sphere"));
  std::get<Primitive>(o.mesh).subdivisions = 2;
  o.transform.translate = {1, 2, 3};
  o.transform.rotate_axis = {0, 0, 1};
  o.transform.rotate_degrees = 30;
  o.transform.scale = {3, 1, 0.5};
  scene.objects.push_back(o);
  const SceneGeometry g = build_scene_geometry(scene);
  const glm::dmat4 M = o.transform.matrix();
  const glm::dmat3 N = glm::transpose(glm::inverse(glm::dmat3(M)));
  const PolyMesh sphere = make_icosphere(2);
  ASSERT_EQ(g.vertices.size(), sphere.n_vertices());  // smooth: one draw vertex per mesh vertex
  // On the unit sphere the smooth normal is close to the position; in world
  // space it must follow N, not M (an ellipsoid's normal).
  double worst_n = 0, worst_m = 0;
  for (const DrawVertex& v : g.vertices) {
    const glm::dvec3 p = glm::dvec3(glm::inverse(M) * glm::dvec4(v.position, 1));
    EXPECT_NEAR(glm::length(p), 1, 1e-12);
    EXPECT_NEAR(glm::length(v.normal), 1, 1e-15);
    worst_n = std::max(worst_n, glm::length(v.normal - glm::normalize(N * p)));
    worst_m = std::max(worst_m, glm::length(v.normal - glm::normalize(glm::dmat3(M) * p)));
  }
  EXPECT_LT(worst_n, 0.05);  // vertex normals ≈ sphere normals
  EXPECT_GT(worst_m, 0.3);   // transforming normals by M would be far off
  // Polygon normals are exactly perpendicular to their world-space triangles.
  for (const DrawTriangle& t : g.triangles) {
    const glm::dvec3 a = g.vertices[t.v[0]].position, b = g.vertices[t.v[1]].position, c = g.vertices[t.v[2]].position;
    const glm::dvec3 n = g.polygons[t.polygon].normal;
    EXPECT_NEAR(glm::dot(n, glm::normalize(b - a)), 0, 1e-12);
    EXPECT_NEAR(glm::dot(n, glm::normalize(c - a)), 0, 1e-12);
    EXPECT_GT(glm::dot(glm::cross(b - a, c - a), n), 0);
    const glm::dvec3 centre = (a + b + c) / 3.0;
    expect_near(g.polygons[t.polygon].centroid, centre, 1e-12);
  }
  for (const DrawVertex& v : g.vertices) {
    const glm::dvec3 p = glm::dvec3(glm::inverse(M) * glm::dvec4(v.position, 1));
    bool found = false;
    for (VertexHandle h : sphere.vertices()) found |= glm::length(point(sphere, h) - p) < 1e-12;
    EXPECT_TRUE(found);
  }
}

TEST(Geometry, MirroringTransformKeepsWindingWithNormals) {
  Scene scene;
  Object o = object_of(primitive("cube"));
  o.transform.scale = {-1, 1, 1};
  scene.objects.push_back(o);
  const SceneGeometry g = build_scene_geometry(scene);
  for (const DrawTriangle& t : g.triangles) {
    const glm::dvec3 a = g.vertices[t.v[0]].position, b = g.vertices[t.v[1]].position, c = g.vertices[t.v[2]].position;
    EXPECT_GT(glm::dot(glm::cross(b - a, c - a), g.polygons[t.polygon].normal), 0);
    EXPECT_GT(glm::dot(g.polygons[t.polygon].normal, (a + b + c) / 3.0), 0);  // outward
  }
}

TEST(Geometry, SortedByObjectThenPolygonWithRanges) {
  Scene scene;
  scene.objects.push_back(object_of(MeshFile{src("meshes/star_prism.off")}));
  scene.objects.push_back(object_of(primitive("plane")));
  scene.objects.push_back(object_of(MeshFile{src("meshes/quad_cube.obj")}));
  scene.objects.push_back(object_of(MeshFile{src("meshes/star_prism.off")}));
  const SceneGeometry g = build_scene_geometry(scene);
  ASSERT_EQ(g.objects.size(), 4u);
  ASSERT_EQ(g.reports.size(), 4u);
  for (size_t i = 1; i < g.triangles.size(); ++i) {
    const auto& p = g.triangles[i - 1];
    const auto& q = g.triangles[i];
    EXPECT_TRUE(p.object < q.object || (p.object == q.object && p.polygon <= q.polygon)) << i;
  }
  for (uint32_t k = 0; k < 4; ++k) {
    const ObjectRange& r = g.objects[k];
    for (uint32_t t = r.first_triangle; t < r.first_triangle + r.triangle_count; ++t) {
      EXPECT_EQ(g.triangles[t].object, k);
      EXPECT_GE(g.triangles[t].polygon, r.first_polygon);
      EXPECT_LT(g.triangles[t].polygon, r.first_polygon + r.polygon_count);
      for (uint32_t v : g.triangles[t].v) {
        EXPECT_GE(v, r.first_vertex);
        EXPECT_LT(v, r.first_vertex + r.vertex_count);
      }
    }
    for (uint32_t p = r.first_polygon; p < r.first_polygon + r.polygon_count; ++p) EXPECT_EQ(g.polygons[p].object, k);
  }
  EXPECT_EQ(g.objects[0].polygon_count, 12u);
  EXPECT_EQ(g.objects[0].triangle_count, 2u * 8 + 10 * 2);  // two stars (8 each) and 10 quads
  EXPECT_EQ(g.objects[1].triangle_count, 2u);
  EXPECT_EQ(g.objects[2].triangle_count, 12u);
  EXPECT_EQ(g.objects[0].vertex_count, g.objects[3].vertex_count);  // the same mesh, shared
  EXPECT_EQ(g.objects.back().first_triangle + g.objects.back().triangle_count, g.triangles.size());
  EXPECT_EQ(g.reports[2].source, src("meshes/quad_cube.obj"));
  EXPECT_EQ(g.reports[1].source, "plane(size=1)");
}

// The device upload (opencl/device_scene.cpp) sends these vertices as they
// are: numbered by first use in triangle order, every object's one after the
// other, which is the renumbering issue 12 asked for (docs/performance.md,
// "Vertex order"). Checked on files, primitives, sharp and smooth corners and
// a displaced object, by the rule itself: each triangle's corners name no
// vertex past the next one unused so far.
TEST(Geometry, VerticesNumberedByFirstUseInTriangleOrder) {
  auto expect_first_use = [](const SceneGeometry& g, const std::string& what) {
    uint32_t next = 0;  // the lowest vertex no triangle has used yet
    for (size_t t = 0; t < g.triangles.size(); ++t)
      for (uint32_t v : g.triangles[t].v) {
        ASSERT_LE(v, next) << what << ": triangle " << t << " uses vertex " << v << " before " << next;
        if (v == next) ++next;
      }
    EXPECT_EQ(next, g.vertices.size()) << what << ": vertices no triangle uses";
  };
  Scene scene;
  scene.objects.push_back(object_of(MeshFile{src("meshes/star_prism.off")}));
  scene.objects.push_back(object_of(primitive("sphere")));
  Object sharp = object_of(primitive("cube"));
  sharp.normals.crease_angle = 45;
  scene.objects.push_back(sharp);
  scene.objects.push_back(object_of(MeshFile{src("meshes/quad_cube.obj")}));
  const SceneGeometry g = build_scene_geometry(scene);
  ASSERT_GT(g.triangles.size(), 100u);
  expect_first_use(g, "four objects");
  // A mesh whose own vertex order is not first use: reversed ids.
  const std::string path = std::string(CLSHADE_BINARY_DIR) + "/tests/first_use_reversed.off";
  {
    std::ofstream f(path);
    f << "OFF\n5 2 0\n0 0 0\n1 1 0\n0 1 0\n1 0 0\n9 9 9\n3 3 2 1\n3 3 1 0\n";
  }
  Scene reversed;
  reversed.objects.push_back(object_of(MeshFile{path}));
  const SceneGeometry r = build_scene_geometry(reversed);
  ASSERT_EQ(r.vertices.size(), 4u);  // the unused fifth vertex is not drawn
  expect_first_use(r, "reversed");
  // the first triangle is the file's vertices 3, 2, 1: draw vertices 0, 1, 2
  std::set<std::tuple<double, double, double>> first;
  for (uint32_t v = 0; v < 3; ++v) first.insert({r.vertices[v].position.x, r.vertices[v].position.y, r.vertices[v].position.z});
  EXPECT_EQ(first, (std::set<std::tuple<double, double, double>>{{1, 0, 0}, {0, 1, 0}, {1, 1, 0}}));
  const SceneGeometry d = build_scene_geometry(load_scene_file(src("scenes/displacement.json")));
  ASSERT_TRUE(d.reports[1].displacement.has_value());
  expect_first_use(d, "displacement.json");
}

TEST(Geometry, IdenticalCornersShareVertices) {
  Scene scene;
  Object cube = object_of(primitive("cube"));
  scene.objects.push_back(cube);                 // smooth
  cube.normals.crease_angle = 45;
  scene.objects.push_back(cube);                 // sharp: 24
  Object sphere = object_of(primitive("sphere"));
  scene.objects.push_back(sphere);               // smooth, no uv: 642
  Object uv = object_of(primitive("uv_sphere"));
  std::get<Primitive>(uv.mesh).segments = 8;
  std::get<Primitive>(uv.mesh).rings = 4;
  scene.objects.push_back(uv);
  scene.objects.push_back(object_of(MeshFile{src("meshes/quad_cube.obj")}));  // no uv: 8
  const SceneGeometry g = build_scene_geometry(scene);
  // Smooth cube: one normal per vertex, so as many draw vertices as distinct
  // (vertex, uv) corners; sharp cube: one per (vertex, side).
  const PolyMesh c = make_cube(1);
  std::set<std::tuple<int, double, double>> vertex_uv;
  for (HalfedgeHandle h : c.halfedges())
    if (!c.is_boundary(h)) vertex_uv.insert({c.to_vertex_handle(h).idx(), c.texcoord2D(h)[0], c.texcoord2D(h)[1]});
  EXPECT_EQ(g.objects[0].vertex_count, vertex_uv.size());
  EXPECT_LT(vertex_uv.size(), 24u);
  EXPECT_EQ(g.objects[1].vertex_count, 24u);
  EXPECT_EQ(g.objects[2].vertex_count, 642u);
  // Rings: 3 × 8 vertices + 3 seam copies; each pole one per fan triangle.
  EXPECT_EQ(g.objects[3].vertex_count, 3u * 8 + 3 + 2 * 8);
  EXPECT_EQ(g.objects[4].vertex_count, 8u);
  // Watertight: in the closed icosphere every edge joins exactly two triangles.
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  const ObjectRange& r = g.objects[2];
  for (uint32_t t = r.first_triangle; t < r.first_triangle + r.triangle_count; ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = g.triangles[t].v[k], b = g.triangles[t].v[(k + 1) % 3];
      ++edges[std::minmax(a, b)];
    }
  for (const auto& [e, count] : edges) EXPECT_EQ(count, 2);
}

TEST(Geometry, ZeroAreaPolygonsStayButAreNotDrawn) {
  Scene scene;
  scene.objects.push_back(object_of(MeshFile{src("tests/data/degenerate.off")}));
  const SceneGeometry g = build_scene_geometry(scene);
  EXPECT_EQ(g.polygons.size(), 3u);
  EXPECT_EQ(g.triangles.size(), 2u);
  EXPECT_EQ(g.reports[0].zero_area_faces, 1u);
  EXPECT_EQ(g.reports[0].faces_dropped, 1u);
  for (const DrawTriangle& t : g.triangles) EXPECT_NE(t.polygon, 1u);
  for (const DrawPolygon& p : g.polygons) {
    EXPECT_TRUE(finite(p.normal));
    EXPECT_NEAR(glm::length(p.normal), 1, 1e-15);
  }
  for (const DrawVertex& v : g.vertices) EXPECT_TRUE(finite(v.normal));
}

TEST(Geometry, FileNormalsAndUvReachDrawVertices) {
  Scene scene;
  Object o = object_of(MeshFile{src("meshes/cylinder_uv.obj")});
  o.normals.source = NormalSource::File;
  o.transform.scale = {2, 2, 2};
  scene.objects.push_back(o);
  const SceneGeometry g = build_scene_geometry(scene);
  bool top_uv_seen = false;
  for (const DrawVertex& v : g.vertices) {
    if (std::abs(v.normal.y) < 1e-9) EXPECT_NEAR(glm::dot(v.normal, glm::normalize(glm::dvec3(v.position.x, 0, v.position.z))), 1, 1e-6);
    top_uv_seen |= v.uv.y == 1.0 && std::abs(v.normal.y) < 1e-9;
  }
  EXPECT_TRUE(top_uv_seen);
}

TEST(Geometry, ErrorsNameTheirPlace) {
  Scene scene;
  scene.path = "scene.json";
  Primitive p = primitive("sphere");
  p.subdivisions = 12;
  scene.objects.push_back(object_of(p));
  try {
    build_scene_geometry(scene);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "scene.json");
    EXPECT_EQ(e.place(), "/objects/0/mesh");
  }
  scene.objects[0] = object_of(MeshFile{"/nonexistent/no_such.obj"});
  try {
    build_scene_geometry(scene);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/no_such.obj");
  }
  scene.objects[0] = object_of(primitive("cube"));
  scene.objects[0].transform.scale = {1, 0, 1};
  try {
    build_scene_geometry(scene);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.place(), "/objects/0/transform");
  }
}

}  // namespace
