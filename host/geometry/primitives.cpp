// Built-in meshes; geometry/primitives.h documents each construction exactly.
#include "geometry/primitives.h"

#include <cmath>
#include <map>
#include <stdexcept>
#include <fmt/format.h>

namespace clshade {
namespace {

struct Corner {
  int v;
  glm::dvec2 uv{0};
};

// Adds vertices and faces to a PolyMesh, with per-corner (halfedge) texture
// coordinates when `with_uv`.
class Builder {
 public:
  explicit Builder(bool with_uv) : with_uv_(with_uv) {
    if (with_uv_) mesh_.request_halfedge_texcoords2D();
  }
  int vertex(const glm::dvec3& p) {
    return mesh_.add_vertex(PolyMesh::Point(p.x, p.y, p.z)).idx();
  }
  void face(std::initializer_list<Corner> corners) {
    std::vector<OpenMesh::VertexHandle> vh;
    for (const Corner& c : corners) vh.emplace_back(c.v);
    const OpenMesh::FaceHandle f = mesh_.add_face(vh);
    if (!f.is_valid()) throw std::logic_error("primitive face refused by OpenMesh");  // a bug here, not input
    if (!with_uv_) return;
    for (OpenMesh::HalfedgeHandle h : mesh_.fh_range(f))
      for (const Corner& c : corners)
        if (mesh_.to_vertex_handle(h).idx() == c.v) mesh_.set_texcoord2D(h, PolyMesh::TexCoord2D(c.uv.x, c.uv.y));
  }
  PolyMesh take() { return std::move(mesh_); }

 private:
  bool with_uv_;
  PolyMesh mesh_;
};

glm::dvec3 normalise(const glm::dvec3& p) { return p / std::sqrt(glm::dot(p, p)); }

using Tri = std::array<int, 3>;

void icosahedron(std::vector<glm::dvec3>& p, std::vector<Tri>& f) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
       {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (glm::dvec3& q : p) q = normalise(q);
  f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
       {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
       {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
}

// One level: each face (a, b, c) → (a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca).
void subdivide(std::vector<glm::dvec3>& p, std::vector<Tri>& f) {
  std::map<std::pair<int, int>, int> midpoints;
  auto mid = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto it = midpoints.find(key);
    if (it != midpoints.end()) return it->second;
    p.push_back(normalise(p[a] + p[b]));
    return midpoints[key] = int(p.size()) - 1;
  };
  std::vector<Tri> out;
  out.reserve(4 * f.size());
  for (const Tri& t : f) {
    const int a = t[0], b = t[1], c = t[2];
    const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    out.push_back({a, ab, ca});
    out.push_back({b, bc, ab});
    out.push_back({c, ca, bc});
    out.push_back({ab, bc, ca});
  }
  f = std::move(out);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

LoadedMesh wrap(PolyMesh mesh, const Primitive& p, bool with_uv) {
  LoadedMesh out;
  out.mesh = std::move(mesh);
  out.uv = with_uv ? AttributeSource::PerCorner : AttributeSource::None;
  out.face_has_uv.assign(out.mesh.n_faces(), with_uv ? 1 : 0);
  out.face_has_normals.assign(out.mesh.n_faces(), 0);
  MeshLoadReport& r = out.report;
  r.source = primitive_name(p);
  r.file_vertices = out.mesh.n_vertices();
  r.file_faces = r.faces_kept = out.mesh.n_faces();
  return out;
}

}  // namespace

PolyMesh make_icosphere(int subdivisions) {
  std::vector<glm::dvec3> p;
  std::vector<Tri> f;
  icosahedron(p, f);
  for (int k = 0; k < subdivisions; ++k) subdivide(p, f);
  Builder b(false);
  for (const glm::dvec3& q : p) b.vertex(q);
  for (const Tri& t : f) b.face({{t[0]}, {t[1]}, {t[2]}});
  return b.take();
}

PolyMesh make_plane(double size) {
  const double h = size / 2;
  Builder b(true);
  b.vertex({-h, 0, h});
  b.vertex({h, 0, h});
  b.vertex({h, 0, -h});
  b.vertex({-h, 0, -h});
  b.face({{0, {0, 0}}, {1, {1, 0}}, {2, {1, 1}}});
  b.face({{0, {0, 0}}, {2, {1, 1}}, {3, {0, 1}}});
  return b.take();
}

PolyMesh make_uv_sphere(int segments, int rings) {
  const int S = segments, R = rings;
  Builder b(true);
  b.vertex({0, 1, 0});
  for (int i = 1; i < R; ++i) {
    const double theta = M_PI * i / R;
    for (int j = 0; j < S; ++j) {
      const double lambda = 2 * M_PI * j / S;
      b.vertex({std::sin(theta) * std::sin(lambda), std::cos(theta), std::sin(theta) * std::cos(lambda)});
    }
  }
  const int south = b.vertex({0, -1, 0});
  auto ring = [&](int i, int j) { return 1 + (i - 1) * S + j % S; };
  auto uv = [&](int i, int j) { return glm::dvec2(double(j) / S, 1 - double(i) / R); };
  for (int j = 0; j < S; ++j) {
    const double pole_u = (j + 0.5) / S;
    b.face({{0, {pole_u, 1}}, {ring(1, j), uv(1, j)}, {ring(1, j + 1), uv(1, j + 1)}});
    for (int i = 1; i + 1 < R; ++i)
      b.face({{ring(i, j), uv(i, j)}, {ring(i + 1, j), uv(i + 1, j)},
              {ring(i + 1, j + 1), uv(i + 1, j + 1)}, {ring(i, j + 1), uv(i, j + 1)}});
    b.face({{ring(R - 1, j), uv(R - 1, j)}, {south, {pole_u, 0}}, {ring(R - 1, j + 1), uv(R - 1, j + 1)}});
  }
  return b.take();
}

PolyMesh make_cube(double size) {
  const double h = size / 2;
  Builder b(true);
  // Vertex 4·[x > 0] + 2·[y > 0] + [z > 0].
  for (int k = 0; k < 8; ++k) b.vertex({k & 4 ? h : -h, k & 2 ? h : -h, k & 1 ? h : -h});
  auto index = [](const glm::dvec3& p) { return (p.x > 0 ? 4 : 0) + (p.y > 0 ? 2 : 0) + (p.z > 0 ? 1 : 0); };
  struct Side {
    glm::dvec3 n, r, t;
  };
  const Side sides[6] = {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                         {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                         {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}}};
  for (const Side& s : sides) {
    b.face({{index(s.n - s.r - s.t), {0, 0}}, {index(s.n + s.r - s.t), {1, 0}},
            {index(s.n + s.r + s.t), {1, 1}}, {index(s.n - s.r + s.t), {0, 1}}});
  }
  return b.take();
}

PolyMesh make_torus(double major_radius, double minor_radius, int segments, int rings) {
  const int S = segments, Q = rings;
  Builder b(true);
  for (int i = 0; i < S; ++i) {
    const double lambda = 2 * M_PI * i / S;
    for (int j = 0; j < Q; ++j) {
      const double beta = 2 * M_PI * j / Q;
      const double w = major_radius + minor_radius * std::cos(beta);
      b.vertex({w * std::sin(lambda), minor_radius * std::sin(beta), w * std::cos(lambda)});
    }
  }
  auto at = [&](int i, int j) { return (i % S) * Q + j % Q; };
  auto uv = [&](int i, int j) { return glm::dvec2(double(i) / S, double(j) / Q); };
  for (int i = 0; i < S; ++i)
    for (int j = 0; j < Q; ++j)
      b.face({{at(i, j), uv(i, j)}, {at(i + 1, j), uv(i + 1, j)},
              {at(i + 1, j + 1), uv(i + 1, j + 1)}, {at(i, j + 1), uv(i, j + 1)}});
  return b.take();
}

std::string primitive_name(const Primitive& p) {
  if (p.kind == "sphere") return fmt::format("sphere(subdivisions={})", p.subdivisions);
  if (p.kind == "plane" || p.kind == "cube") return fmt::format("{}(size={})", p.kind, p.size);
  if (p.kind == "uv_sphere") return fmt::format("uv_sphere(segments={}, rings={})", p.segments, p.rings);
  if (p.kind == "torus")
    return fmt::format("torus(major_radius={}, minor_radius={}, segments={}, rings={})", p.major_radius,
                       p.minor_radius, p.segments, p.rings);
  return p.kind;
}

LoadedMesh make_primitive(const Primitive& p) {
  // Upper limits keep a typo from asking for gigabytes.
  const int max_count = 4096;
  if (p.kind == "sphere") {
    require(p.subdivisions >= 0 && p.subdivisions <= 8, "sphere subdivisions must be 0 to 8");
    return wrap(make_icosphere(p.subdivisions), p, false);
  }
  if (p.kind == "plane" || p.kind == "cube") {
    require(std::isfinite(p.size) && p.size > 0, p.kind + " size must be a positive number");
    return wrap(p.kind == "plane" ? make_plane(p.size) : make_cube(p.size), p, true);
  }
  if (p.kind == "uv_sphere") {
    require(p.segments >= 3 && p.segments <= max_count, "uv_sphere segments must be 3 to 4096");
    require(p.rings >= 2 && p.rings <= max_count, "uv_sphere rings must be 2 to 4096");
    return wrap(make_uv_sphere(p.segments, p.rings), p, true);
  }
  if (p.kind == "torus") {
    require(p.segments >= 3 && p.segments <= max_count, "torus segments must be 3 to 4096");
    require(p.rings >= 3 && p.rings <= max_count, "torus rings must be 3 to 4096");
    require(std::isfinite(p.major_radius) && std::isfinite(p.minor_radius) && p.minor_radius > 0 &&
                p.minor_radius < p.major_radius,
            "torus radii must satisfy 0 < minor_radius < major_radius");
    return wrap(make_torus(p.major_radius, p.minor_radius, p.segments, p.rings), p, true);
  }
  throw std::invalid_argument("unknown primitive '" + p.kind + "' (expected sphere, plane, uv_sphere, cube or torus)");
}

}  // namespace clshade
