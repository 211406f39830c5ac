// The mesh tool's fast path (app/meshtool/tool.cpp, docs/meshtool.md "Fast
// path") seen by the backends and the writers: a FaceList's vertices with
// their smooth normals, and its faces with the vertices' colours. No vertex
// is split on this path, so output vertex v is the file's vertex v and the
// faces are the file's.
#pragma once
#include <cstdint>
#include <vector>
#include "app/meshtool/writer.h"
#include "backend/vertex_shading.h"
#include "geometry/face_list.h"

namespace clshade {

class FaceListVertices : public VertexSource {
 public:
  FaceListVertices(const FaceList& mesh, const std::vector<glm::dvec3>& normals) : mesh_(mesh), normals_(normals) {}
  size_t size() const override { return mesh_.vertex_count(); }
  glm::dvec3 position(size_t v) const override { return mesh_.position(v); }
  glm::dvec3 normal(size_t v) const override { return normals_[v]; }

 private:
  const FaceList& mesh_;
  const std::vector<glm::dvec3>& normals_;
};

class FaceListOutput : public ColouredMesh {
 public:
  FaceListOutput(const FaceList& mesh, const std::vector<uint8_t>& rgb) : mesh_(mesh), rgb_(rgb) {}
  size_t vertex_count() const override { return mesh_.vertex_count(); }
  glm::dvec3 position(size_t v) const override { return mesh_.position(v); }
  const uint8_t* colour(size_t v) const override { return &rgb_[3 * v]; }
  size_t face_count() const override { return mesh_.face_count(); }
  void face(size_t f, std::vector<uint32_t>& corners) const override {
    corners.assign(mesh_.corners.begin() + mesh_.face_start[f], mesh_.corners.begin() + mesh_.face_start[f + 1]);
  }

 private:
  const FaceList& mesh_;
  const std::vector<uint8_t>& rgb_;
};

}  // namespace clshade
