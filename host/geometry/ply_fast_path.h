// The binary PLY every scanner and subdivider writes, read at memory speed
// straight into a FaceList (geometry/face_list.h) for the mesh tool's fast
// path. It reads only the plainest case and declines everything else, so
// that the strict reader (geometry/ply_reader.h, through load_mesh_file)
// keeps the whole job of naming the file, place and problem:
//
//   ply / format binary_little_endian 1.0 / comments anywhere /
//   element vertex N with exactly "property T x", "… y", "… z", T float or double /
//   element face M with exactly "property list uchar T vertex_indices" (or
//   vertex_index), T int or uint / end_header, then data of exactly that size.
//
// Declined (nullopt): any other header, data that ends early or runs on, a
// non-finite coordinate, an index out of range, a face with fewer than 3
// corners or a vertex twice (the strict path removes repeats, drops and
// splits faces and says so). The caller then reads the file the strict way;
// a declined file costs one header parse and at most one pass over its data.
#pragma once
#include <optional>
#include <string>
#include "geometry/face_list.h"

namespace clshade {

std::optional<FaceList> read_plain_binary_ply(const std::string& path);

}  // namespace clshade
