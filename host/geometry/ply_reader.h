// Our PLY reader (ascii, binary_little_endian, binary_big_endian), used
// instead of OpenMesh 9.0's: it checks and reads the file in one pass and
// feeds the same MeshImporter as every reader, so faces go through the same
// checks, splitting and counting (geometry/mesh_loader.h).
//
// Why not OpenMesh's: it accepts broken files quietly (a NaN coordinate or a
// truncated file gives a smaller mesh and "success"; a header without
// end_header loops forever), so each file had to be walked by a strict scan
// first and parsed again by OpenMesh — twice the work on a large scan, and
// OpenMesh reads every value through an istream. It also rounds double
// properties to float and does not know SPEC §5's texture_u / texture_v.
//
// Accepted: a complete header; a vertex element with x, y, z (any numeric
// type; values kept in double); optional nx, ny, nz (vertex normals) and
// u/s/texture_u, v/t/texture_v (texture coordinates), other properties
// skipped; a face element with a vertex_indices (or vertex_index) list;
// other elements and properties walked and checked, not kept. Refused,
// naming the place ("header, line N", "vertex k", "face k"): malformed
// headers, data that ends early or runs on after the last element, values
// that do not fit their type, non-finite coordinates, indices out of range,
// faces of more than kMaxFaceCorners corners, a face element before the
// vertex element.
#pragma once
#include <string>
#include "geometry/mesh_importer.h"
#include "geometry/prescan.h"

namespace clshade {

struct PlyContents {
  FileInventory inventory;
  bool normals = false, uv = false;  // per vertex
};

// path: for error messages; bytes: the file's contents.
PlyContents read_ply(const std::string& path, const std::string& bytes, MeshImporter& importer);

}  // namespace clshade
