#include "app/batch/geometry_cache.h"

#include <algorithm>
#include <fmt/format.h>
#include <variant>

#include "geometry/displacement.h"
#include "geometry/primitives.h"

namespace clshade {

namespace {

std::string vec(const glm::dvec3& v) { return fmt::format("{:a},{:a},{:a}", v.x, v.y, v.z); }  // hex: bit-exact

std::string object_key(const Object& o) {
  std::string mesh = std::holds_alternative<MeshFile>(o.mesh) ? "file:" + std::get<MeshFile>(o.mesh).path
                                                              : "primitive:" + primitive_name(std::get<Primitive>(o.mesh));
  const Transform& t = o.transform;
  return fmt::format("{}|{}/{}/{:a}|{};{};{:a};{}|{}", mesh, int(o.normals.source), int(o.normals.weighting),
                     o.normals.crease_angle, vec(t.translate), vec(t.rotate_axis), t.rotate_degrees, vec(t.scale),
                     displacement_key(o.displacement));
}

}  // namespace

std::string geometry_key(const Scene& scene) {
  std::string key = scene.path;
  for (const Object& o : scene.objects) key += "\n" + object_key(o);
  return key;
}

std::shared_ptr<const SceneGeometry> GeometryCache::get(const Scene& scene) {
  const std::string key = geometry_key(scene);
  auto it = entries_.find(key);
  if (it == entries_.end()) {
    Entry e;
    ++builds_;
    try {
      e.geometry = std::make_shared<const SceneGeometry>(build_scene_geometry(scene));
    } catch (...) {
      e.error = std::current_exception();
    }
    it = entries_.emplace(key, std::move(e)).first;
    order_.push_front(key);
    if (order_.size() > capacity_) {
      entries_.erase(order_.back());
      order_.pop_back();
    }
  } else {
    order_.remove(key);
    order_.push_front(key);
  }
  if (it->second.error) std::rethrow_exception(it->second.error);
  return it->second.geometry;
}

}  // namespace clshade
