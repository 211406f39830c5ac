// Loading a mesh file: pick the reader, read through MeshImporter, then make
// sure OpenMesh's result accounts for every face and vertex of the file.
#include "geometry/mesh_loader.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <fmt/format.h>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include "base/errors.h"
#include "geometry/mesh_importer.h"
#include "geometry/off_reader.h"
#include "geometry/ply_reader.h"
#include "geometry/prescan.h"

namespace clshade {
namespace {

namespace fs = std::filesystem;
using OpenMesh::IO::Options;

// Every problem is reported by us with its place; OpenMesh's own messages
// on stderr ("complex edge", ...) would only repeat or confuse them.
class QuietOpenMesh {
 public:
  QuietOpenMesh() : err_(::omerr().is_enabled()), log_(::omlog().is_enabled()),
                    out_(::omout().is_enabled()) {
    ::omerr().disable();
    ::omlog().disable();
    ::omout().disable();
  }
  ~QuietOpenMesh() {
    if (err_) ::omerr().enable();
    if (log_) ::omlog().enable();
    if (out_) ::omout().enable();
  }

 private:
  bool err_, log_, out_;
};

std::string extension_of(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

std::string read_whole_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "", "no such file");
  if (!fs::is_regular_file(path, ec)) throw InputError(path, "", "not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", fmt::format("cannot open the file: {}", std::strerror(errno)));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "cannot read the file");
  return s.str();
}

FileInventory read_off_file(const std::string& path, const std::string& bytes, MeshImporter& importer,
                            LoadedMesh& out) {
  const OffContents c = read_off(path, bytes, importer);
  if (c.normals) out.normals = AttributeSource::PerVertex;
  if (c.uv) out.uv = AttributeSource::PerVertex;
  FileInventory inv;
  inv.vertices = inv.mesh_vertices = c.vertices;
  inv.faces = c.faces;
  inv.degenerate_faces = importer.faces_dropped;
  return inv;
}

FileInventory read_ply_file(const std::string& path, const std::string& bytes, MeshImporter& importer,
                            LoadedMesh& out) {
  const PlyContents c = read_ply(path, bytes, importer);
  if (c.normals) out.normals = AttributeSource::PerVertex;
  if (c.uv) out.uv = AttributeSource::PerVertex;
  return c.inventory;
}

// OBJ, STL: our check first, then OpenMesh's reader.
FileInventory read_with_openmesh(const std::string& path, const std::string& ext, const std::string& bytes,
                                 MeshImporter& importer, LoadedMesh& out) {
  const FileInventory inv = ext == "obj" ? scan_obj(path, bytes) : scan_stl(path, bytes);
  Options opt;
  if (ext != "stl") opt += Options::VertexNormal, opt += Options::VertexTexCoord;
  if (ext == "obj") opt += Options::FaceTexCoord;
  if (!OpenMesh::IO::IOManager().read(path, importer, opt))
    throw InputError(path, "", fmt::format("OpenMesh's {} reader failed", ext));
  // The STL reader leaves the options as requested; STL has no vertex
  // normals (only facet normals) and no texture coordinates.
  if (ext == "obj") {
    if (opt.check(Options::VertexNormal)) out.normals = AttributeSource::PerCorner;
    if (opt.check(Options::FaceTexCoord)) out.uv = AttributeSource::PerCorner;
  }
  return inv;
}

// OpenMesh's result against the file: every face kept, split or dropped for
// a reason the file shows; every vertex there, plus the copies splitting made.
void check_counts(const std::string& path, const FileInventory& inv, const MeshImporter& importer,
                  const PolyMesh& mesh) {
  if (importer.first_bad_index)
    throw InputError(path, fmt::format("face {}", importer.first_bad_index->face),
                     fmt::format("vertex index {} is out of range", importer.first_bad_index->index));
  if (mesh.n_faces() == 0)
    throw InputError(path, "", inv.faces == 0 ? std::string("the mesh has no faces")
                                              : fmt::format("the mesh has no faces left: all {} have fewer "
                                                            "than 3 distinct vertices", inv.faces));
  if (mesh.n_faces() != inv.faces - inv.degenerate_faces)
    throw InputError(path, "",
                     fmt::format("OpenMesh made {} faces of the file's {} ({} with fewer than 3 distinct "
                                 "vertices); the others were lost", mesh.n_faces(), inv.faces, inv.degenerate_faces));
  if (mesh.n_vertices() != inv.mesh_vertices + importer.vertex_copies)
    throw InputError(path, "",
                     fmt::format("OpenMesh made {} vertices; the file has {} (plus {} copies for split faces)",
                                 mesh.n_vertices(), inv.mesh_vertices, importer.vertex_copies));
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(path, fmt::format("vertex {}", v.idx()), "a coordinate is not finite");
  }
}

}  // namespace

glm::dvec2 corner_uv(const LoadedMesh& m, OpenMesh::FaceHandle f, OpenMesh::HalfedgeHandle h) {
  PolyMesh::TexCoord2D t(0, 0);
  if (m.uv == AttributeSource::PerCorner && m.face_has_uv[f.idx()]) t = m.mesh.texcoord2D(h);
  if (m.uv == AttributeSource::PerVertex) t = m.mesh.texcoord2D(m.mesh.to_vertex_handle(h));
  return {t[0], t[1]};
}

LoadedMesh load_mesh_file(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext != "obj" && ext != "off" && ext != "ply" && ext != "stl")
    throw InputError(path, "", fmt::format("unknown mesh format '{}' (expected .obj, .off, .ply or .stl)",
                                           ext.empty() ? std::string("no extension") : "." + ext));
  const std::string bytes = read_whole_file(path);
  if (bytes.empty()) throw InputError(path, "", "the file is empty");

  LoadedMesh out;
  MeshImporter importer(out.mesh);
  QuietOpenMesh quiet;
  const FileInventory inv = ext == "off"   ? read_off_file(path, bytes, importer, out)
                            : ext == "ply" ? read_ply_file(path, bytes, importer, out)
                                           : read_with_openmesh(path, ext, bytes, importer, out);
  check_counts(path, inv, importer, out.mesh);

  out.face_has_normals = importer.face_has_normals;
  out.face_has_uv = importer.face_has_uv;
  out.face_has_normals.resize(out.mesh.n_faces(), 0);
  out.face_has_uv.resize(out.mesh.n_faces(), 0);
  MeshLoadReport& r = out.report;
  r.source = path;
  r.file_vertices = inv.vertices;
  r.file_faces = inv.faces;
  r.faces_kept = out.mesh.n_faces();
  r.faces_split = importer.faces_split;
  r.faces_dropped = inv.faces - out.mesh.n_faces();
  return out;
}

}  // namespace clshade
