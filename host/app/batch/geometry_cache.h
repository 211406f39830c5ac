// Draw geometry shared between the renders of a batch: renders whose objects
// have the same meshes, normal options and transforms (an orbit, a sweep of
// materials or lights) load and build their meshes once. A failure (a
// missing or malformed mesh) is remembered too, so every render that needs
// that geometry fails at once with the same message.
#pragma once
#include <cstddef>
#include <exception>
#include <list>
#include <map>
#include <memory>
#include <string>

#include "geometry/scene_geometry.h"
#include "scene/scene.h"

namespace clshade {

// Everything build_scene_geometry reads: per object the mesh source, normal
// options, displacement and transform (bit-exact), and the scene's name (its
// errors name it).
std::string geometry_key(const Scene& scene);

class GeometryCache {
 public:
  // capacity: how many geometries are kept (least recently used goes first).
  explicit GeometryCache(std::size_t capacity = 8) : capacity_(capacity) {}
  // Throws what build_scene_geometry threw (InputError for bad meshes).
  std::shared_ptr<const SceneGeometry> get(const Scene& scene);
  std::size_t builds() const { return builds_; }

 private:
  struct Entry {
    std::shared_ptr<const SceneGeometry> geometry;
    std::exception_ptr error;
  };
  std::size_t capacity_, builds_ = 0;
  std::list<std::string> order_;  // most recent first
  std::map<std::string, Entry> entries_;
};

}  // namespace clshade
