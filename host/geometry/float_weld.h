// Vertices welded by the float position the kernels and GL draw, compared bit
// for bit (−0 and +0 as one): the copies SceneGeometry makes of a vertex at
// creases and uv seams become one vertex again, so edges shared by triangles
// are found by position (SPEC §7's edge multiplicities).
#pragma once
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>
#include <glm/glm.hpp>

#include "geometry/scene_geometry.h"

namespace clshade {

class FloatWelder {
 public:
  explicit FloatWelder(const SceneGeometry& geometry)
      : geometry_(geometry), weld_of_(geometry.vertices.size(), UINT32_MAX) {}
  // The welded id of SceneGeometry vertex v: ids count distinct positions in
  // the order they are first asked for.
  uint32_t operator()(uint32_t v);
  // Per welded id, its float position.
  const std::vector<glm::vec3>& positions() const { return positions_; }

 private:
  struct Key {
    uint32_t x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      return (size_t(k.x) * 0x9E3779B97F4A7C15ull) ^ (size_t(k.y) * 0xC2B2AE3D27D4EB4Full) ^
             (size_t(k.z) * 0x165667B1ull);
    }
  };
  const SceneGeometry& geometry_;
  std::vector<uint32_t> weld_of_;
  std::vector<glm::vec3> positions_;
  std::unordered_map<Key, uint32_t, KeyHash> ids_;
};

}  // namespace clshade
