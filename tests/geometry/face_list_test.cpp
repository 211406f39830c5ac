// The mesh tool's fast path: the plain binary PLY reader (geometry/ply_fast_path.h)
// reads what the strict reader reads and declines everything else, which the
// strict reader then names; the fan test (is_manifold); and the face-list
// normals against the half-edge path's (geometry/face_list_normals.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <fmt/format.h>
#include "base/errors.h"
#include "geometry/face_list_normals.h"
#include "geometry/mesh_loader.h"
#include "geometry/normals.h"
#include "geometry/ply_fast_path.h"
#include "geometry/polygon.h"
#include "support/cgal_data.h"

namespace clshade {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / fmt::format("clshade_face_list_test_{}", ::getpid());
  fs::create_directories(d);
  return d;
}

struct Polys {
  std::vector<glm::vec3> positions;
  std::vector<std::vector<int32_t>> faces;
};

// A closed torus of quads (or triangles), jittered so that no two faces are
// alike: every vertex has the same fan shape but its own weights.
Polys torus(int nu, int nv, bool triangles, unsigned seed = 1) {
  Polys m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> jitter(-0.02f, 0.02f);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      m.positions.emplace_back(float((2 + std::cos(v)) * std::cos(u)) + jitter(rng),
                               float((2 + std::cos(v)) * std::sin(u)) + jitter(rng), float(std::sin(v)) + jitter(rng));
    }
  const auto at = [&](int i, int j) { return int32_t(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (triangles) m.faces.push_back({a, b, c}), m.faces.push_back({a, c, d});
      else m.faces.push_back({a, b, c, d});
    }
  return m;
}

// An open, bumpy grid of triangles: boundary vertices have open fans.
Polys patch(int n) {
  Polys m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      m.positions.emplace_back(float(i), float(j), float(std::sin(0.7 * i) * std::cos(1.3 * j)));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int32_t a = i * (n + 1) + j, b = a + n + 1;
      m.faces.push_back({a, b, b + 1}), m.faces.push_back({a, b + 1, a + 1});
    }
  return m;
}

template <class T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// A binary little-endian PLY of m; `header` replaces the standard header's
// lines when not empty, `doubles` writes the coordinates as double.
std::string ply_bytes(const Polys& m, bool doubles = false, const std::string& header = "") {
  const char* t = doubles ? "double" : "float";
  std::string s = header.empty() ? fmt::format("ply\nformat binary_little_endian 1.0\ncomment made by a test\n"
                                               "element vertex {}\nproperty {} x\nproperty {} y\nproperty {} z\n"
                                               "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
                                               m.positions.size(), t, t, t, m.faces.size())
                                 : header;
  for (const glm::vec3& p : m.positions)
    for (int k = 0; k < 3; ++k) doubles ? put(s, double(p[k])) : put(s, p[k]);
  for (const auto& f : m.faces) {
    put(s, uint8_t(f.size()));
    for (int32_t v : f) put(s, v);
  }
  return s;
}

std::string write(const std::string& name, const std::string& bytes) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

FaceList from_half_edges(const PolyMesh& mesh) {
  FaceList out;
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    out.double_positions.emplace_back(p[0], p[1], p[2]);
  }
  out.face_start.push_back(0);
  for (auto f : mesh.faces()) {
    for (auto h : mesh.fh_range(f)) out.corners.push_back(uint32_t(mesh.to_vertex_handle(h).idx()));
    out.face_start.push_back(uint32_t(out.corners.size()));
  }
  return out;
}

std::vector<glm::dvec3> positions(const FaceList& f) {
  std::vector<glm::dvec3> out;
  for (size_t v = 0; v < f.vertex_count(); ++v) out.push_back(f.position(v));
  return out;
}

TEST(PlyFastPath, ReadsWhatTheStrictReaderReads) {
  for (const bool doubles : {false, true})
    for (const Polys& m : {torus(20, 13, false), torus(9, 7, true), patch(6)}) {
      const std::string path = write("plain.ply", ply_bytes(m, doubles));
      const std::optional<FaceList> fast = read_plain_binary_ply(path);
      ASSERT_TRUE(fast) << "declined a plain file";
      const FaceList strict = from_half_edges(load_mesh_file(path).mesh);
      EXPECT_EQ(positions(*fast), strict.double_positions);
      EXPECT_EQ(fast->float_positions.empty(), doubles);  // a float file stays float
      EXPECT_EQ(fast->face_start, strict.face_start);
      EXPECT_EQ(fast->corners, strict.corners);  // also: OpenMesh keeps each face's first corner first
      EXPECT_EQ(fast->vertex_count(), m.positions.size());
      EXPECT_EQ(fast->face_count(), m.faces.size());
    }
}

// Each malformed file: the fast path declines it, and the strict reader
// (what the mesh tool falls back to) names the place and the problem.
TEST(PlyFastPath, DeclinesMalformedFilesWhichTheStrictReaderNames) {
  Polys m = torus(4, 3, true);
  const std::string good = ply_bytes(m);
  const size_t body = good.find("end_header\n") + 11;
  struct Case {
    std::string name, bytes, place, problem;
  };
  std::vector<Case> cases;
  cases.push_back({"trailing.ply", good + "x", "", "after the last element"});
  cases.push_back({"cut_in_vertices.ply", good.substr(0, body + 20), "vertex 1", "ends early"});
  cases.push_back({"cut_in_faces.ply", good.substr(0, good.size() - 3), fmt::format("face {}", m.faces.size() - 1), "ends early"});
  std::string more = good;
  more.replace(more.find("element vertex 12"), 17, "element vertex 13");
  cases.push_back({"more_vertices.ply", more, "", ""});  // the strict reader reads it otherwise (faces shifted); repairs, says so
  std::string fewer_faces = good;
  fewer_faces.replace(fewer_faces.find("element face 24"), 15, "element face 23");
  cases.push_back({"fewer_faces.ply", fewer_faces, "", "after the last element"});
  Polys nan = m;
  nan.positions[5].y = std::numeric_limits<float>::quiet_NaN();
  cases.push_back({"nan.ply", ply_bytes(nan), "vertex 5", "not finite"});
  Polys inf = m;
  inf.positions[2].x = std::numeric_limits<float>::infinity();
  cases.push_back({"inf.ply", ply_bytes(inf), "vertex 2", "not finite"});
  Polys out_of_range = m;
  out_of_range.faces[7][1] = 12;
  cases.push_back({"index_12.ply", ply_bytes(out_of_range), "face 7", "out of range"});
  Polys negative = m;
  negative.faces[3][2] = -1;
  cases.push_back({"index_minus_1.ply", ply_bytes(negative), "face 3", "out of range"});
  for (const Case& c : cases) {
    const std::string path = write(c.name, c.bytes);
    EXPECT_FALSE(read_plain_binary_ply(path)) << c.name << " was read";
    if (c.problem.empty()) continue;
    try {
      load_mesh_file(path);
      ADD_FAILURE() << c.name << " was accepted by the strict reader";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      if (!c.place.empty()) EXPECT_EQ(e.place(), c.place) << c.name << ": " << e.what();
      EXPECT_NE(e.problem().find(c.problem), std::string::npos) << c.name << ": " << e.what();
    }
  }
  // Cut anywhere: declined, and refused by the strict reader.
  for (size_t n = 0; n < good.size(); n += 7) {
    const std::string path = write("cut.ply", good.substr(0, n));
    EXPECT_FALSE(read_plain_binary_ply(path)) << "cut at " << n;
    EXPECT_THROW(load_mesh_file(path), InputError) << "cut at " << n;
  }
}

// Files the strict reader takes but the fast path leaves to it: repairs,
// other layouts, other properties.
TEST(PlyFastPath, LeavesEverythingButThePlainCaseToTheStrictReader) {
  const Polys m = torus(4, 3, true);
  const std::string n = std::to_string(m.positions.size()), f = std::to_string(m.faces.size());
  const std::string plain = ply_bytes(m);
  const std::string body = plain.substr(plain.find("end_header\n") + 11);
  const auto header = [&](const std::string& vertex, const std::string& face, const std::string& format) {
    return "ply\nformat " + format + " 1.0\nelement vertex " + n + "\n" + vertex + "element face " + f + "\n" + face +
           "end_header\n";
  };
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const std::string list = "property list uchar int vertex_indices\n";
  Polys repeated = m, two = m;
  repeated.faces[4] = {1, 5, 5};
  two.faces[2] = {0, 1};
  const std::vector<std::pair<std::string, std::string>> files = {
      {"repeated_vertex.ply", ply_bytes(repeated)},
      {"two_corners.ply", ply_bytes(two)},
      {"crlf.ply", header("property float x\r\nproperty float y\nproperty float z\n", list, "binary_little_endian") + body},
      {"zyx.ply", header("property float z\nproperty float y\nproperty float x\n", list, "binary_little_endian") + body},
      {"uint_list.ply", header(xyz, "property list uint8 uint vertex_indices\n", "binary_little_endian") + body},
  };
  for (const auto& [name, bytes] : files) {
    const std::string path = write(name, bytes);
    if (name == "uint_list.ply") {
      EXPECT_TRUE(read_plain_binary_ply(path)) << name;  // the same bytes, spelled otherwise
      continue;
    }
    EXPECT_FALSE(read_plain_binary_ply(path)) << name;
    EXPECT_NO_THROW(load_mesh_file(path)) << name;
  }
  // Big-endian, an extra property, ASCII: declined.
  std::string big = header(xyz, list, "binary_big_endian");
  for (const glm::vec3& p : m.positions)
    for (int k = 0; k < 3; ++k) {
      uint32_t u;
      std::memcpy(&u, &p[k], 4);
      put(big, __builtin_bswap32(u));
    }
  for (const auto& face : m.faces) {
    put(big, uint8_t(3));
    for (int32_t v : face) put(big, __builtin_bswap32(uint32_t(v)));
  }
  std::string extra = header(xyz + "property uchar quality\n", list, "binary_little_endian");
  for (const glm::vec3& p : m.positions) put(extra, p.x), put(extra, p.y), put(extra, p.z), put(extra, uint8_t(7));
  extra += body.substr(m.positions.size() * 12);
  for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"big.ply", big}, {"extra.ply", extra}}) {
    const std::string path = write(name, bytes);
    EXPECT_FALSE(read_plain_binary_ply(path)) << name;
    const FaceList strict = from_half_edges(load_mesh_file(path).mesh);
    EXPECT_EQ(strict.vertex_count(), m.positions.size()) << name;
  }
  EXPECT_FALSE(read_plain_binary_ply(CLSHADE_SOURCE_DIR "/meshes/tetrahedron.ply"));  // ASCII
  EXPECT_FALSE(read_plain_binary_ply(temp_dir() / "missing.ply"));
  // Every shipped bad PLY: declined.
  for (const auto& e : fs::directory_iterator(CLSHADE_SOURCE_DIR "/tests/data"))
    if (e.path().extension() == ".ply") {
      bool strict_ok = true;
      try {
        load_mesh_file(e.path().string());
      } catch (const InputError&) {
        strict_ok = false;
      }
      if (!strict_ok) EXPECT_FALSE(read_plain_binary_ply(e.path().string())) << e.path();
    }
}

// Random damage to a plain file (bytes changed, header counts edited, cut):
// whatever the fast path reads and finds manifold, the strict reader reads
// too, to the same arrays, without splitting or dropping a face; whatever
// the strict reader refuses, the fast path declines.
TEST(PlyFastPath, DamagedFilesAreReadAlikeOrDeclined) {
  const std::string good = ply_bytes(torus(5, 4, true));
  const size_t body = good.find("end_header\n") + 11;
  std::mt19937 rng(11);
  size_t fast_read = 0, strict_read = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string bytes = good;
    const int damage = i % 4;
    if (damage == 0) {
      bytes[rng() % bytes.size()] = char(rng());
    } else if (damage == 1) {
      bytes[body + rng() % (bytes.size() - body)] = char(rng() % 8);  // small values: often valid indices and counts
    } else if (damage == 2) {
      const size_t at = bytes.find(rng() % 2 ? "vertex 20" : "face 40");
      bytes.replace(bytes.find(' ', at) + 1, 2, std::to_string(rng() % 100));
    } else {
      bytes.resize(bytes.size() - 1 - rng() % 40);
      bytes += std::string(rng() % 3, char(rng()));
    }
    const std::string path = write("damaged.ply", bytes);
    const std::optional<FaceList> fast = read_plain_binary_ply(path);
    std::optional<FaceList> strict;
    try {
      const LoadedMesh loaded = load_mesh_file(path);
      if (loaded.report.faces_split == 0 && loaded.report.faces_dropped == 0) strict = from_half_edges(loaded.mesh);
      ++strict_read;
    } catch (const InputError&) {
    }
    if (!fast) continue;
    if (!is_manifold(*fast, vertex_faces(*fast))) continue;  // the mesh tool then takes the half-edge path
    ++fast_read;
    ASSERT_TRUE(strict) << "case " << i << ": the fast path read a file the strict reader refuses or repairs";
    EXPECT_EQ(positions(*fast), strict->double_positions) << "case " << i;
    EXPECT_EQ(fast->corners, strict->corners) << "case " << i;
    EXPECT_EQ(fast->face_start, strict->face_start) << "case " << i;
  }
  std::printf("damaged files: %zu read by the fast path (and manifold), %zu by the strict reader, of 3000\n",
              fast_read, strict_read);
  EXPECT_GT(fast_read, 100u);  // the damage often leaves a valid file: the comparison above has work
}

FaceList face_list(const Polys& m) {
  FaceList out;
  for (const glm::vec3& p : m.positions) out.double_positions.emplace_back(p);
  out.face_start.push_back(0);
  for (const auto& f : m.faces) {
    for (int32_t v : f) out.corners.push_back(uint32_t(v));
    out.face_start.push_back(uint32_t(out.corners.size()));
  }
  return out;
}

TEST(FaceListNormals, FanTestTellsManifoldFromNot) {
  for (const Polys& m : {torus(5, 4, false), torus(6, 5, true), patch(4)}) {
    const FaceList f = face_list(m);
    EXPECT_TRUE(is_manifold(f, vertex_faces(f)));
  }
  Polys bowtie;  // two triangles sharing vertex 0 only
  bowtie.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  bowtie.faces = {{0, 1, 2}, {0, 3, 4}};
  Polys fin = patch(2);  // a third face on an inner edge
  fin.positions.emplace_back(1, 1, 5);
  fin.faces.push_back({4, 5, int32_t(fin.positions.size() - 1)});
  Polys flipped = patch(2);  // one face turned over: its edges run the same way as its neighbours'
  std::swap(flipped.faces[3][1], flipped.faces[3][2]);
  Polys two_disks = torus(4, 4, true);  // a vertex whose faces form a closed fan and a second, separate one
  two_disks.positions.emplace_back(0, 0, 9), two_disks.positions.emplace_back(1, 0, 9);
  const int32_t a = int32_t(two_disks.positions.size()) - 2;
  two_disks.faces.push_back({0, a, a + 1});
  for (const Polys* m : {&bowtie, &fin, &flipped, &two_disks}) {
    const FaceList f = face_list(*m);
    EXPECT_FALSE(is_manifold(f, vertex_faces(f))) << (m == &bowtie ? "bowtie" : m == &fin ? "fin" : m == &flipped ? "flipped" : "two fans");
  }
}

// The half-edge path's normal at each vertex (app/meshtool/vertex_layout.cpp's
// smooth layout): normalised_or(smooth_vertex_sums).
std::vector<glm::dvec3> half_edge_normals(const LoadedMesh& m, NormalWeighting w) {
  const FaceNormals faces = face_normals(m.mesh, w == NormalWeighting::Area);
  std::vector<glm::dvec3> sums = smooth_vertex_sums(m.mesh, faces, w);
  for (glm::dvec3& s : sums) s = normalised_or(s, glm::dvec3(0.0));
  return sums;
}

constexpr double kNormalTolerance = 1e-15;  // the sums' order differs: a few ulps of a unit vector

TEST(FaceListNormals, MatchTheHalfEdgePathWithinRounding) {
  std::vector<std::string> paths = {write("torus_quads.ply", ply_bytes(torus(200, 170, false, 3))),
                                    write("torus_tris.ply", ply_bytes(torus(150, 120, true, 4))),
                                    write("patch.ply", ply_bytes(patch(40)))};
  const std::string armadillo = testing::cgal_mesh("armadillo.off");
  ASSERT_FALSE(armadillo.empty()) << "needs libcgal-demo's data (tools/install_deps.sh)";
  paths.push_back(armadillo);
  for (const std::string& path : paths) {
    const LoadedMesh loaded = load_mesh_file(path);
    const FaceList f = from_half_edges(loaded.mesh);
    const VertexFaces around = vertex_faces(f);
    ASSERT_TRUE(is_manifold(f, around)) << path;
    for (const NormalWeighting w : {NormalWeighting::Angle, NormalWeighting::Area, NormalWeighting::Uniform}) {
      const std::vector<glm::dvec3> expected = half_edge_normals(loaded, w);
      const std::optional<FaceListNormals> got = smooth_face_list_normals(f, w);
      ASSERT_TRUE(got) << path;
      ASSERT_EQ(got->normals.size(), expected.size());
      double worst = 0;
      size_t equal = 0;
      for (size_t v = 0; v < expected.size(); ++v) {
        const glm::dvec3 d = glm::abs(got->normals[v] - expected[v]);
        worst = std::max({worst, d.x, d.y, d.z});
        equal += got->normals[v] == expected[v];
      }
      std::printf("%s, weighting %d: worst |difference| %.3g over %zu vertices (%zu bit for bit)\n",
                  fs::path(path).filename().c_str(), int(w), worst, expected.size(), equal);
      EXPECT_LE(worst, kNormalTolerance) << path << " weighting " << int(w);
      EXPECT_GT(equal, expected.size() / 4) << "the same terms should often round alike";
      EXPECT_EQ(got->unlit_vertices, 0u);
    }
  }
}

TEST(FaceListNormals, SameBytesOnOneAndTwoThreads) {
  const FaceList f = face_list(torus(220, 200, true, 5));  // above parallel_for's threshold
  const VertexFaces around = vertex_faces(f);
  std::vector<std::vector<glm::dvec3>> runs;
  for (const char* threads : {"1", "2"}) {
    ::setenv("CLSHADE_HOST_THREADS", threads, 1);
    ASSERT_TRUE(is_manifold(f, around));
    runs.push_back(smooth_face_list_normals(f, NormalWeighting::Angle)->normals);
  }
  ::unsetenv("CLSHADE_HOST_THREADS");
  EXPECT_EQ(runs[0], runs[1]);
}

TEST(FaceListNormals, ZeroAreaFacesAndLoneVerticesAndZeroSums) {
  Polys m = patch(3);
  m.positions.emplace_back(7, 7, 7);  // on no face
  m.positions.emplace_back(0, 0.5f, 0);  // on a face of zero area only: between vertices 0 and 1
  m.faces.push_back({0, int32_t(m.positions.size() - 1), 1});
  const FaceList f = face_list(m);
  const std::optional<FaceListNormals> n = smooth_face_list_normals(f, NormalWeighting::Angle);
  ASSERT_TRUE(n);
  EXPECT_EQ(n->unlit_vertices, 2u);
  EXPECT_EQ(n->normals[m.positions.size() - 1], glm::dvec3(0.0));
  EXPECT_EQ(n->normals[m.positions.size() - 2], glm::dvec3(0.0));
  EXPECT_EQ(n->zero_area.back(), 1);
  // Two faces back to back: the sums at their vertices are zero, which the
  // half-edge path splits; the fast path declines.
  Polys sheet;
  sheet.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  sheet.faces = {{0, 1, 2}, {0, 2, 1}};
  const FaceList s = face_list(sheet);
  EXPECT_FALSE(smooth_face_list_normals(s, NormalWeighting::Uniform));
}

}  // namespace
}  // namespace clshade
