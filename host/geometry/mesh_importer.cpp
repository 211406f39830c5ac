#include "geometry/mesh_importer.h"


namespace clshade {
namespace {

// Fills `kept` with the positions in `in` left after removing each corner
// equal to the previous kept one, cyclically.
void kept_corners(const std::vector<OpenMesh::VertexHandle>& in, std::vector<size_t>& kept) {
  kept.clear();
  for (size_t i = 0; i < in.size(); ++i)
    if (kept.empty() || in[i] != in[kept.back()]) kept.push_back(i);
  while (kept.size() > 1 && in[kept.back()] == in[kept.front()]) kept.pop_back();
}

// Whether `v` occurs in used[0, end). Faces are small (a scan's are
// triangles), so a linear search beats any set; a long face (up to
// kMaxFaceCorners) costs O(n²) comparisons, which triangulating it by ear
// clipping costs anyway.
bool occurs_before(const std::vector<OpenMesh::VertexHandle>& used, size_t end, OpenMesh::VertexHandle v) {
  for (size_t i = 0; i < end; ++i)
    if (used[i] == v) return true;
  return false;
}

size_t distinct_count(const std::vector<OpenMesh::VertexHandle>& used) {
  size_t n = 0;
  for (size_t i = 0; i < used.size(); ++i) n += !occurs_before(used, i, used[i]);
  return n;
}

}  // namespace

MeshImporter::FH MeshImporter::add_face(const VHandles& in) {
  const size_t index = faces_seen++;
  // The buffers are members so that a face costs no allocation (a scan has
  // millions); the normals map is empty unless the reader passed normals.
  std::map<VH, OpenMesh::Vec3d> normals;
  normals.swap(pending_normals_);
  last_face_ = FH();
  last_in_ = in;
  last_used_.clear();
  last_kept_.clear();

  for (VH v : in)
    if (!mesh_.is_valid_handle(v)) {
      if (!first_bad_index) first_bad_index = BadIndex{index, v.idx()};
      return FH();
    }
  kept_corners(in, last_kept_);
  VHandles& used = used_;
  used.clear();
  for (size_t k : last_kept_) used.push_back(in[k]);
  if (distinct_count(used) < 3) {
    ++faces_dropped;
    return FH();
  }

  bool split = separate_repeats(used);
  FH f = mesh_.add_face(used);
  if (!f.is_valid()) {
    for (VH& v : used) v = copy_vertex(v);
    f = mesh_.add_face(used);
    split = true;
  }
  if (!f.is_valid()) {  // cannot happen with fresh vertices; counted, not hidden
    ++faces_dropped;
    return FH();
  }
  if (split) {
    ++faces_split;
    mesh_.status(f).set_fixed_nonmanifold(true);
  }
  last_face_ = f;
  last_used_ = used;
  store_corner_normals(f, normals);
  flag(face_has_uv, f, false);
  return f;
}

// Copies position, normal and texture coordinate (the latter two may be
// unset; they are only read when the file gave them).
MeshImporter::VH MeshImporter::copy_vertex(VH v) {
  const PolyMesh::Point p = mesh_.point(v);  // a copy: add_vertex may reallocate
  const VH copy = mesh_.add_vertex(p);
  ++vertex_copies;
  if (mesh_.has_vertex_normals()) mesh_.set_normal(copy, PolyMesh::Normal(mesh_.normal(v)));
  if (mesh_.has_vertex_texcoords2D()) mesh_.set_texcoord2D(copy, PolyMesh::TexCoord2D(mesh_.texcoord2D(v)));
  mesh_.status(copy).set_fixed_nonmanifold(true);
  return copy;
}

// A vertex met again later in the same face (e.g. a polygon touching itself)
// gets a copy there. Returns whether any copy was made.
bool MeshImporter::separate_repeats(VHandles& used) {
  bool any = false;
  for (size_t i = 0; i < used.size(); ++i) {
    if (occurs_before(used, i, used[i])) {
      used[i] = copy_vertex(used[i]);  // a fresh handle, never met before
      any = true;
    }
  }
  return any;
}

OpenMesh::HalfedgeHandle MeshImporter::corner(FH f, VH v) const {
  for (OpenMesh::HalfedgeHandle h : mesh_.fh_range(f))
    if (mesh_.to_vertex_handle(h) == v) return h;
  return OpenMesh::HalfedgeHandle();
}

void MeshImporter::flag(std::vector<char>& flags, FH f, bool value) {
  if (flags.size() <= size_t(f.idx())) flags.resize(f.idx() + 1, 0);
  flags[f.idx()] = value;
}

void MeshImporter::store_corner_normals(FH f, const std::map<VH, OpenMesh::Vec3d>& normals) {
  if (normals.empty() && !mesh_.has_halfedge_normals()) {  // no file normals so far: nothing to keep
    flag(face_has_normals, f, false);
    return;
  }
  if (!mesh_.has_halfedge_normals()) mesh_.request_halfedge_normals();
  bool all = !normals.empty();
  for (size_t k = 0; k < last_used_.size(); ++k) {
    const auto it = normals.find(last_in_[last_kept_[k]]);
    const OpenMesh::HalfedgeHandle h = corner(f, last_used_[k]);
    if (it == normals.end()) {
      all = false;
      mesh_.set_normal(h, PolyMesh::Normal(0, 0, 0));
    } else {
      mesh_.set_normal(h, it->second);
    }
  }
  flag(face_has_normals, f, all);
}

void MeshImporter::set_normal(VH v, const OpenMesh::Vec3f& n) {
  set_normal(v, OpenMesh::Vec3d(n[0], n[1], n[2]));
}

void MeshImporter::set_normal(VH v, const OpenMesh::Vec3d& n) {
  if (!mesh_.has_vertex_normals()) mesh_.request_vertex_normals();
  if (mesh_.is_valid_handle(v)) mesh_.set_normal(v, n);
  pending_normals_[v] = n;
}

void MeshImporter::set_texcoord(VH v, const OpenMesh::Vec2f& t) {
  if (!mesh_.has_vertex_texcoords2D()) mesh_.request_vertex_texcoords2D();
  if (mesh_.is_valid_handle(v)) mesh_.set_texcoord2D(v, PolyMesh::TexCoord2D(t[0], t[1]));
}

void MeshImporter::add_face_texcoords(FH f, VH first, const std::vector<OpenMesh::Vec2f>& uv) {
  // OpenMesh's OBJ reader calls this twice per face, for 2D and for 3D
  // coordinates, one of them empty. A face whose repeated vertices the reader
  // removed has more coordinates than corners, and which go where is lost:
  // that face gets none.
  if (!f.is_valid() || f != last_face_ || uv.empty()) return;
  if (uv.size() != last_in_.size()) {
    flag(face_has_uv, f, false);
    return;
  }
  // uv[j] belongs to the reader's corner (start + j), start being `first`'s place.
  size_t start = 0;
  while (start < last_in_.size() && last_in_[start] != first) ++start;
  if (start == last_in_.size()) start = 0;
  const size_t n = last_in_.size();
  if (!mesh_.has_halfedge_texcoords2D()) mesh_.request_halfedge_texcoords2D();
  for (size_t k = 0; k < last_kept_.size(); ++k) {
    const size_t j = (last_kept_[k] + n - start) % n;
    mesh_.set_texcoord2D(corner(f, last_used_[k]), PolyMesh::TexCoord2D(uv[j][0], uv[j][1]));
  }
  flag(face_has_uv, f, true);
}

void MeshImporter::add_face_texcoords(FH f, VH first, const std::vector<OpenMesh::Vec3f>& uv) {
  std::vector<OpenMesh::Vec2f> uv2;
  for (const OpenMesh::Vec3f& t : uv) uv2.emplace_back(t[0], t[1]);
  add_face_texcoords(f, first, uv2);
}

}  // namespace clshade
