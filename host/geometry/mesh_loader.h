// Mesh files → OpenMesh (SPEC §9 "Meshes": OBJ, OFF, PLY, STL).
//
// OBJ and STL are read by OpenMesh's own readers, through MeshImporter
// (geometry/mesh_importer.h) instead of read_mesh's plain ImporterT so that
// every face the reader hands over is accounted for. OpenMesh 9.0's readers
// accept broken files quietly (a NaN coordinate or a truncated file gives a
// smaller mesh and "success"), so each such file is first checked by
// geometry/prescan.h, which names the place of any problem, and OpenMesh's
// result is then compared with the scan's counts.
//
// OFF and PLY are read by our own strict readers (geometry/off_reader.h,
// geometry/ply_reader.h) feeding the same importer, in one pass: OpenMesh
// 9.0's OFF reader returns an empty or garbage mesh and success for valid
// files (a comment line after the header, counts on the OFF line) and
// repeats the last face for a file with too few faces; its PLY reader loops
// forever on a header without end_header, rounds double properties to
// float, and would have to follow a full strict scan (a large scan parsed
// twice).
//
// Faces: a repeat of the previous corner's vertex is removed; a face with
// fewer than 3 distinct vertices is dropped (MeshLoadReport::faces_dropped);
// a face OpenMesh refuses (complex edge or vertex) or one using a vertex
// twice is kept on copies of its vertices (faces_split). One limit: OpenMesh's
// OBJ reader itself removes every repeated vertex of a face before we see
// it, so such an OBJ face keeps its other corners in order and loses its
// texture coordinates.
//
// Faces and vertices are numbered from 0 in error places, lines from 1.
#pragma once
#include <string>
#include <vector>
// OpenMesh's VectorT has a default constructor that leaves its values unset
// on purpose; GCC then warns inside OpenMesh's property containers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#pragma GCC diagnostic pop
#include "geometry/scene_geometry.h"

namespace clshade {

// Double precision throughout (the host reference is double). Texture
// coordinates and file normals live per vertex (OFF, PLY) or per halfedge, that
// is per face corner (OBJ, primitives): the corner of face(h) at to_vertex(h).
// They are requested only when a file (or primitive) has them — the
// importer asks on the first value — so a scan without them does not carry
// 40 bytes per halfedge and per vertex it never uses (LoadedMesh::normals
// and uv say which exist; face normals are computed in geometry/normals.h).
struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  using TexCoord2D = OpenMesh::Vec2d;
  VertexAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge);
  FaceAttributes(OpenMesh::Attributes::Status);  // vertices and faces mark fixed_nonmanifold; edges nothing
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<MeshTraits>;

// Where a mesh's file normals or texture coordinates are stored.
enum class AttributeSource { None, PerVertex, PerCorner };

struct LoadedMesh {
  PolyMesh mesh;
  AttributeSource normals = AttributeSource::None;  // normals given by the file
  AttributeSource uv = AttributeSource::None;
  // PerCorner only, indexed by face: did the file give every corner a value?
  // (OBJ lets each face choose.)
  std::vector<char> face_has_normals, face_has_uv;
  MeshLoadReport report;
};

// The texture coordinates of the corner of face f at to_vertex(h): the
// file's per-corner or per-vertex value, (0, 0) when it gives none there.
glm::dvec2 corner_uv(const LoadedMesh& m, OpenMesh::FaceHandle f, OpenMesh::HalfedgeHandle h);

// Reads a mesh file; the format comes from the extension (case-insensitive).
// Throws InputError(path, place, problem) for a missing or unreadable file,
// an unknown extension, malformed content, NaN/Inf coordinates, indices out
// of range, an OpenMesh failure, a mesh with no faces, or faces lost by
// OpenMesh for reasons the file does not show.
LoadedMesh load_mesh_file(const std::string& path);

}  // namespace clshade
