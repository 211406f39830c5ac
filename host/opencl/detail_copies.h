// Detail polygons on the device (SPEC §6; kernels/detail_types.h): each
// drawn triangle of a base polygon with details gets one copy per distinct
// detail on that polygon — its vertices copied (lit by light_vertices with
// the detail's material), a copy of the polygon (lit by light_polygons), and
// an object per (base object, detail): the base's shading, flags and cull
// with the detail's material and CLS_OBJ_DETAIL_COPY, which setup reads to
// leave the copy out of raster. The copies go after everything drawn, so no
// drawn index moves and a scene without details uploads exactly what it did.
// The details pass (passes/details.h) points a pixel's key at a copy; shade
// then needs no change to draw it.
#pragma once
#include <cstdint>
#include <vector>

#include "geometry/scene_geometry.h"
#include "kernels/clshade_types.h"
#include "kernels/detail_types.h"
#include "scene/scene.h"

namespace clshade::cl_runtime {

// The device scene's arrays, before upload.
struct DeviceArrays {
  std::vector<cls_float4>& positions;     // per vertex
  std::vector<cls_float4>& normals;       // per vertex
  std::vector<uint32_t>& vertex_object;   // per vertex
  std::vector<cls_float4>& centroids;     // per polygon
  std::vector<cls_float4>& poly_normals;  // per polygon
  std::vector<uint32_t>& polygon_object;  // per polygon
  std::vector<ClsTriangle>& triangles;
  std::vector<ClsObject>& objects;
};

struct DetailCopies {
  std::vector<ClsDetailFace> faces;
  std::vector<ClsDetailTriangle> triangles;
  std::vector<int32_t> polygon_face;  // per drawn polygon: index into faces, -1 none
  std::vector<uint32_t> copy_base;    // per copy triangle, in order: its base triangle
  std::vector<uint32_t> copy_material;  // per copy triangle, in order: its detail's material
  // Per copy vertex and copy polygon, in order: the drawn one it copies. A
  // per-vertex or per-polygon array uploaded beside DeviceArrays' (texture
  // coordinates, say) must append these entries' values too.
  std::vector<uint32_t> vertex_source, polygon_source;
  // Per copy object, in order: the base object it copies (its frame, box and
  // texture coordinates are the base's; its material the detail's).
  std::vector<uint32_t> object_source;
};

// Appends the copies to `arrays` (which hold exactly the drawn scene) and
// returns the pass's records. Nothing is appended without details.
DetailCopies append_detail_copies(const Scene& scene, const SceneGeometry& g, DeviceArrays& arrays);

}  // namespace clshade::cl_runtime
