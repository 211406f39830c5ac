// Checks of OBJ, PLY and STL files before OpenMesh reads them (geometry/mesh_loader.h says
// why): each names the place of the first problem in an InputError, and
// returns the counts OpenMesh's result must match.
#pragma once
#include <string>

namespace clshade {

struct FileInventory {
  size_t vertices = 0;          // as the file lists them (STL: 3 per triangle)
  size_t mesh_vertices = 0;     // what a reader makes of them (STL: distinct positions)
  size_t faces = 0;
  size_t degenerate_faces = 0;  // fewer than 3 distinct vertices: dropped
};

// OBJ: "v", "vt", "vn" must hold finite numbers, "f" corners valid indices
// (1-based, or negative = relative); other known OBJ statements are ignored,
// unknown ones refused. Places: "line N".
FileInventory scan_obj(const std::string& path, const std::string& text);

// PLY (ascii, binary_little_endian, binary_big_endian): a complete header
// (without end_header OpenMesh's reader never returns), a vertex element with
// x, y, z, every element's data present and nothing after it, finite
// coordinates, face indices in range. Places: "header, line N", "vertex k",
// "face k".
FileInventory scan_ply(const std::string& path, const std::string& bytes);

// STL: binary when the size is exactly 84 + 50·(triangle count in the
// header), ASCII when it starts with "solid", refused otherwise; finite
// coordinates. Places: "triangle k", "line N".
FileInventory scan_stl(const std::string& path, const std::string& bytes);

}  // namespace clshade
