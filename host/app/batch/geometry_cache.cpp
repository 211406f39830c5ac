#include "app/batch/geometry_cache.h"

#include <algorithm>
#include <fmt/format.h>
#include <variant>

#include "geometry/displacement.h"
#include "geometry/primitives.h"

namespace clshade {

namespace {

std::string vec(const glm::dvec3& v) { return fmt::format("{:a},{:a},{:a}", v.x, v.y, v.z); }  // hex: bit-exact

std::string mesh_key(const MeshSource& m) {
  return std::holds_alternative<MeshFile>(m) ? "file:" + std::get<MeshFile>(m).path
                                             : "primitive:" + primitive_name(std::get<Primitive>(m));
}

std::string object_key(const Object& o) {
  const Transform& t = o.transform;
  std::string key = fmt::format("{}|{}/{}/{:a}|{};{};{:a};{}|{}|m{}", mesh_key(o.mesh), int(o.normals.source),
                                int(o.normals.weighting), o.normals.crease_angle, vec(t.translate),
                                vec(t.rotate_axis), t.rotate_degrees, vec(t.scale), displacement_key(o.displacement),
                                o.material);
  for (const Detail& d : o.details) key += fmt::format("|detail:{}:m{}", mesh_key(d.mesh), d.material);
  return key;
}

std::string coordinates_key(const TextureCoordinates& c) {
  return fmt::format("{}/{}/{:a},{:a}/{:a},{:a}", int(c.mapping), int(c.axis), c.scale_uv.x, c.scale_uv.y, c.offset.x,
                     c.offset.y);
}

// The files a material makes build_scene_geometry read, and the mappings it checks.
std::string material_key(const Material& m) {
  std::string key = "material:" + m.name;
  for (const Texture& t : m.textures)
    key += fmt::format("|texture:{}:{}:{}", t.file, t.colorspace ? int(*t.colorspace) : -1,
                       coordinates_key(t.coordinates));
  if (m.bump) key += fmt::format("|bump:{}:{}", m.bump->file, coordinates_key(m.bump->coordinates));
  return key;
}

}  // namespace

std::string geometry_key(const Scene& scene) {
  std::string key = scene.path;
  for (const Object& o : scene.objects) key += "\n" + object_key(o);
  for (const Material& m : scene.materials) key += "\n" + material_key(m);
  return key;
}

std::shared_ptr<const SceneGeometry> GeometryCache::get(const Scene& scene) {
  const std::string key = geometry_key(scene);
  auto it = entries_.find(key);
  if (it == entries_.end()) {
    Entry e;
    ++builds_;
    try {
      e.geometry = std::make_shared<const SceneGeometry>(build_scene_geometry(scene, images_));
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
