// clshade_subdivide: Loop subdivision of a triangle mesh (OpenMesh's
// Subdivider::Uniform::LoopT), for the benchmark's scaling series (docs/performance.md):
// each step multiplies the triangle count by 4. The input is
// read by the project's strict loader; polygons are fanned into triangles
// first. The output is written by OpenMesh (binary PLY keeps it compact:
// 3.3 M triangles in ~60 MB).
//
//   clshade_subdivide IN OUT --steps N
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>
#pragma GCC diagnostic pop

#include "base/errors.h"
#include "geometry/mesh_loader.h"

namespace {

struct TriTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;  // Loop's averaging in double; written as float
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<TriTraits>;

TriMesh to_triangles(const clshade::PolyMesh& in) {
  TriMesh out;
  std::vector<TriMesh::VertexHandle> vh;
  vh.reserve(in.n_vertices());
  for (auto v : in.vertices()) vh.push_back(out.add_vertex(in.point(v)));
  for (auto f : in.faces()) {
    std::vector<TriMesh::VertexHandle> corners;
    for (auto v : in.fv_range(f)) corners.push_back(vh[v.idx()]);
    for (size_t k = 1; k + 1 < corners.size(); ++k) out.add_face(corners[0], corners[k], corners[k + 1]);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Loop subdivision of a triangle mesh (OpenMesh), for benchmark scaling series"};
  std::string in_path, out_path;
  int steps = 1;
  app.add_option("input", in_path, "Mesh file (OBJ, OFF, PLY, STL)")->required();
  app.add_option("output", out_path, "Output mesh (.ply: binary; .off, .obj: ASCII)")->required();
  app.add_option("--steps", steps, "Subdivision steps (each ×4 triangles)")->check(CLI::Range(1, 6));
  CLI11_PARSE(app, argc, argv);
  try {
    const auto t0 = std::chrono::steady_clock::now();
    TriMesh mesh = to_triangles(clshade::load_mesh_file(in_path).mesh);
    const size_t before = mesh.n_faces();
    OpenMesh::Subdivider::Uniform::LoopT<TriMesh, double> loop;
    if (!loop.attach(mesh) || !loop(steps)) {
      std::fprintf(stderr, "clshade_subdivide: %s: Loop subdivision failed\n", in_path.c_str());
      return 1;
    }
    loop.detach();
    OpenMesh::IO::Options opt;
    if (std::filesystem::path(out_path).extension() == ".ply") opt += OpenMesh::IO::Options::Binary;
    // Atomic: a reader never sees half a mesh. OpenMesh picks the format by
    // the extension, so the temporary keeps it.
    const std::filesystem::path out(out_path);
    const std::string tmp = (out.parent_path() / (out.stem().string() + ".tmp" + out.extension().string())).string();
    if (!OpenMesh::IO::write_mesh(mesh, tmp, opt) || std::rename(tmp.c_str(), out_path.c_str()) != 0) {
      std::remove(tmp.c_str());
      std::fprintf(stderr, "clshade_subdivide: %s: cannot write the mesh\n", out_path.c_str());
      return 1;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %zu -> %zu triangles (%d Loop steps), %zu vertices, %.1f s\n", out_path.c_str(), before,
                size_t(mesh.n_faces()), steps, size_t(mesh.n_vertices()), s);
    return 0;
  } catch (const clshade::InputError& e) {
    std::fprintf(stderr, "clshade_subdivide: error: %s\n", e.what());
    return 2;
  }
}
