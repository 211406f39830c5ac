// The importer every mesh reader feeds (OpenMesh's readers and our OFF
// reader): OpenMesh's ImporterT, with add_face taken over so that no face is
// lost silently and the places of bad faces are known.
#pragma once
#include <map>
#include <optional>
#include <vector>
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // as in geometry/mesh_loader.h
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#pragma GCC diagnostic pop
#include "geometry/mesh_loader.h"

namespace clshade {

class MeshImporter : public OpenMesh::IO::ImporterT<PolyMesh> {
 public:
  using VH = OpenMesh::VertexHandle;
  using FH = OpenMesh::FaceHandle;

  explicit MeshImporter(PolyMesh& mesh) : ImporterT(mesh), mesh_(mesh) {}

  using ImporterT::add_face;
  using ImporterT::add_face_texcoords;
  using ImporterT::set_normal;
  using ImporterT::set_texcoord;

  // Face k (in the order the reader hands them over):
  //  - an invalid vertex handle: remembered in first_bad_index, not added;
  //  - repeats of the previous corner's vertex are removed (cyclically);
  //    fewer than 3 distinct vertices left: dropped and counted;
  //  - a vertex used twice, non-consecutively, gets a copy for its second use,
  //    and a face OpenMesh refuses (complex edge or vertex) is added on copies
  //    of all its vertices, as OpenMesh's ImporterT does: both are counted in
  //    faces_split and marked fixed_nonmanifold, nothing else changes.
  FH add_face(const VHandles& corners) override;

  // Normals the reader gives just before a face are that face's corner normals
  // (this is how OpenMesh's OBJ reader passes "vn"); they are also the
  // vertex's normal (OFF and PLY pass them with the vertices).
  void set_normal(VH v, const OpenMesh::Vec3f& n) override;
  void set_normal(VH v, const OpenMesh::Vec3d& n) override;
  // A vertex's texture coordinate (OFF, PLY); the property is requested on the first.
  void set_texcoord(VH v, const OpenMesh::Vec2f& t) override;

  // Per-corner texture coordinates of the face just added, in the reader's
  // corner order starting at `first` (OBJ "vt"). ImporterT's version misplaces
  // them on a split face, whose vertices are copies.
  void add_face_texcoords(FH f, VH first, const std::vector<OpenMesh::Vec2f>& uv) override;
  void add_face_texcoords(FH f, VH first, const std::vector<OpenMesh::Vec3f>& uv) override;

  struct BadIndex {
    size_t face;
    int index;
  };
  size_t faces_seen = 0, faces_dropped = 0, faces_split = 0;
  size_t vertex_copies = 0;  // vertices added by splitting
  std::optional<BadIndex> first_bad_index;
  std::vector<char> face_has_normals, face_has_uv;  // by face index

 private:
  VH copy_vertex(VH v);
  bool separate_repeats(std::vector<VH>& used);
  void store_corner_normals(FH f, const std::map<VH, OpenMesh::Vec3d>& normals);
  OpenMesh::HalfedgeHandle corner(FH f, VH v) const;
  void flag(std::vector<char>& flags, FH f, bool value);

  PolyMesh& mesh_;
  std::map<VH, OpenMesh::Vec3d> pending_normals_;
  // The face just added: the reader's corners, the positions among them that
  // were kept, and the vertex used for each kept corner.
  FH last_face_;
  VHandles last_in_, last_used_;
  VHandles used_;  // add_face's working copy, kept for its capacity
  std::vector<size_t> last_kept_;
};

}  // namespace clshade
