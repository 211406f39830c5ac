// Draw geometry shared between the renders of a batch: renders whose objects
// have the same meshes, normal options and transforms and whose materials
// name the same texture files (an orbit, a sweep of material constants or
// lights) load and build their meshes once. Texture images are shared wider
// still: every render that names a file (with one colorspace) uses the same
// image while any cached geometry holds it (image/texture_image_cache.h). A failure (a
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
#include "image/texture_image_cache.h"
#include "scene/scene.h"

namespace clshade {

// Everything build_scene_geometry reads: per object the mesh source, normal
// options, displacement, transform (bit-exact), material and details; per
// material its textures and bump map (files, colorspace, mappings: the
// images it reads and the checks it makes); and the scene's name (its
// errors name it).
std::string geometry_key(const Scene& scene);

class GeometryCache {
 public:
  // capacity: how many geometries are kept (least recently used goes first).
  explicit GeometryCache(std::size_t capacity = 8) : capacity_(capacity) {}
  // Throws what build_scene_geometry threw (InputError for bad meshes).
  std::shared_ptr<const SceneGeometry> get(const Scene& scene);
  std::size_t builds() const { return builds_; }
  // Texture files read (decoded) so far, over all builds.
  std::size_t image_reads() const { return images_.reads(); }

 private:
  struct Entry {
    std::shared_ptr<const SceneGeometry> geometry;
    std::exception_ptr error;
  };
  std::size_t capacity_, builds_ = 0;
  std::list<std::string> order_;  // most recent first
  std::map<std::string, Entry> entries_;
  TextureImageCache images_;
};

}  // namespace clshade
