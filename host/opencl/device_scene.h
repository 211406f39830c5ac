// A scene's draw geometry and records on the device, uploaded once and read
// by every frame (and by both programs of a renderer): the inputs of the
// passes (host/opencl/passes/).
#pragma once
#include <CL/opencl.hpp>
#include <cstdint>
#include <vector>

#include "geometry/scene_geometry.h"
#include "kernels/clshade_types.h"
#include "opencl/specialisation.h"
#include "scene/scene.h"

namespace clshade::cl_runtime {

// A read-only buffer holding v (one element if v is empty: OpenCL refuses
// zero-sized buffers).
template <class T>
cl::Buffer upload(cl::Context& ctx, std::vector<T> v) {
  if (v.empty()) v.resize(1);
  return cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(T) * v.size(), v.data());
}

struct DeviceScene {
  // Counts as uploaded: with details (SPEC §6), the drawn scene's followed by
  // the details' copies (opencl/detail_copies.h), which raster never draws.
  uint32_t vertices = 0, triangles = 0, polygons = 0;
  uint32_t drawn_triangles = 0;  // SceneGeometry::triangles
  int width = 0, height = 0;
  uint32_t pixels() const { return uint32_t(size_t(width) * height); }
  // per vertex (float4 each; the object index as uint)
  cl::Buffer positions, normals, vertex_object;
  // per triangle: ClsTriangle (its vertices, object and polygon)
  cl::Buffer triangles_buffer;
  // per polygon: centroid, normal (flat shading's), object
  cl::Buffer centroids, poly_normals, polygon_object;
  // records: ClsObject, ClsMaterial, ClsLight (flags from Features)
  cl::Buffer objects, materials, lights;
  // ClsFrame: camera, rays, ambient, depth cue; frame_host is its host copy
  // (image_max_host writes output_scale into it).
  ClsFrame frame_host{};
  cl::Buffer frame;
  // Detail polygons (kernels/detail_types.h; one-element buffers without):
  // per drawn polygon its face (int, -1 none), the faces, their triangles;
  // copy_base maps a copy triangle (index − drawn_triangles) to its base.
  bool has_details = false;
  cl::Buffer polygon_detail_face, detail_faces, detail_triangles;
  std::vector<uint32_t> copy_base;
  // DetailCopies' vertex_source and object_source: the per-vertex and
  // per-object arrays uploaded elsewhere (device_textures.h) extend by them.
  std::vector<uint32_t> copy_vertex_source, copy_object_source;
  std::vector<uint32_t> copy_material;  // per copy triangle: its detail's material
  // A visibility key's triangle as the scene knows it: a copy's base.
  uint32_t drawn_triangle(uint32_t t) const { return t < drawn_triangles ? t : copy_base[t - drawn_triangles]; }

  // Throws RenderError (InputError for coordinates beyond float) on failure.
  DeviceScene(cl::Context& context, const Scene& scene, const SceneGeometry& geometry, const Features& features);
};

}  // namespace clshade::cl_runtime
