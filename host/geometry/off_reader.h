// Our strict reader for ASCII OFF ([ST][C][N]OFF), used instead of OpenMesh
// 9.0's, which returns an empty or garbage mesh and success for some valid
// files (geometry/mesh_loader.h). It feeds the same MeshImporter as OpenMesh's readers, so
// faces go through the same checks, splitting and counting.
//
// Accepted: "#" comments anywhere; blank lines; counts "V F [E]" on the OFF
// line or the next; one vertex per line: x y z [nx ny nz] [colour] [s t];
// one face per line: n i0 … i(n−1) [colour]. Refused, naming the line: other
// headers (4OFF, nOFF, binary OFF), non-numbers, NaN/Inf, wrong counts (too
// few or too many vertices or faces), indices out of range.
#pragma once
#include <string>
#include "geometry/mesh_importer.h"

namespace clshade {

struct OffContents {
  size_t vertices = 0, faces = 0;
  bool normals = false, uv = false;
};

// path: for error messages; text: the file's contents.
OffContents read_off(const std::string& path, const std::string& text, MeshImporter& importer);

}  // namespace clshade
