// Writing a mesh with per-vertex colours, for MeshLab, Blender and OpenMesh.
//
// Our own writers, not OpenMesh's: OpenMesh 9.0's OBJ writer refuses vertex
// colours ("VertexColor not supported by OBJ Writer") and its PLY and OFF
// writers store positions as float, rounding double coordinates. Ours stream
// from the caller's data (no copy of the mesh) and write:
//   .ply  "ply", ASCII or binary little-endian; x y z as float when every
//         coordinate is exactly a float (any mesh read from a float file),
//         else as double, so positions are never rounded; uchar red green
//         blue; faces as "list uchar int" (list int int if a face has more
//         than 255 corners).
//   .off  "COFF", ASCII: "x y z r g b 255" (RGBA bytes, MeshLab's and
//         OpenMesh's integer colour form) and "n i0 … i(n−1)".
//   .obj  "v x y z r g b" with r g b in [0, 1] (the de-facto extension
//         MeshLab, Blender and OpenMesh read) and "f i1 … in" (1-based).
//         Each value is byte/255 rounded up at the 4th decimal, so readers
//         that round (OpenMesh) and readers that truncate (MeshLab) both get
//         the byte back.
// ASCII coordinates are the shortest decimal that reads back as the same
// double. The file goes to a temporary in the target's folder, renamed over
// the target once complete: nothing half-written is left behind.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <glm/glm.hpp>

namespace clshade {

enum class MeshFormat { Ply, Off, Obj };

// From the extension (case-insensitive). Throws InputError naming the path
// for anything else.
MeshFormat mesh_output_format(const std::string& path);
const char* mesh_format_name(MeshFormat f, bool binary);  // "binary PLY", "ASCII PLY", "COFF", "OBJ"

// The mesh to write, seen through its owner's data.
class ColouredMesh {
 public:
  virtual ~ColouredMesh() = default;
  virtual size_t vertex_count() const = 0;
  virtual glm::dvec3 position(size_t v) const = 0;
  virtual const uint8_t* colour(size_t v) const = 0;  // r, g, b
  virtual size_t face_count() const = 0;
  // The corners (0-based vertex indices) of face f, in order, into `corners`.
  virtual void face(size_t f, std::vector<uint32_t>& corners) const = 0;
};

// binary: PLY only (OFF and OBJ are always ASCII). Throws RenderError on an
// I/O failure (leaving no file), InputError for an unknown extension.
void write_coloured_mesh(const std::string& path, const ColouredMesh& mesh, bool binary);

}  // namespace clshade
