// Checks of OBJ and STL files before OpenMesh reads them (geometry/mesh_loader.h says
// why): each names the place of the first problem in an InputError, and
// returns the counts OpenMesh's result must match.
#pragma once
#include <string>

namespace clshade {

// The most corners one face may have, in every format. Triangulating a
// concave face by ear clipping costs O(n²) steps as a rule and O(n³) for a
// self-intersecting one (geometry/triangulate.h); at this bound the worst
// case measured takes about a second, so a file cannot buy minutes or hours
// with one long face line. (docs/inputs.md)
inline constexpr size_t kMaxFaceCorners = 4096;

struct FileInventory {
  size_t vertices = 0;          // as the file lists them (STL: 3 per triangle)
  size_t mesh_vertices = 0;     // what a reader makes of them (STL: distinct positions)
  size_t faces = 0;
  size_t degenerate_faces = 0;  // fewer than 3 distinct vertices: dropped
};

// OBJ: "v" (3, 4 or 6 numbers), "vt" (1 to 3), "vn" (3) must hold finite
// numbers; "f" 3 to kMaxFaceCorners corners of one form (v, v/vt, v/vt/vn or
// v//vn), each a valid index (1-based, or negative = relative); "usemtl" and
// "mtllib" a name; other known OBJ statements are ignored, unknown ones and
// "\" line continuations refused. Places: "line N". (docs/inputs.md lists
// each decision.)
FileInventory scan_obj(const std::string& path, const std::string& text);

// STL: binary when the size is exactly 84 + 50·(triangle count in the
// header), ASCII when it starts with "solid", refused otherwise; finite
// coordinates. Places: "triangle k", "line N".
FileInventory scan_stl(const std::string& path, const std::string& bytes);

}  // namespace clshade
