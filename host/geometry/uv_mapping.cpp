#include "geometry/uv_mapping.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace clshade {
namespace {

const char* axis_name(int a) { return a == 0 ? "x" : a == 1 ? "y" : "z"; }

// The box extents (0 = x, 1 = y, 2 = z) the planar mapping along `axis` divides by.
std::pair<int, int> planar_divisors(PlanarAxis axis) {
  switch (axis) {
    case PlanarAxis::X: return {2, 1};
    case PlanarAxis::Y: return {0, 2};
    default: return {0, 1};
  }
}

}  // namespace

PlanarAxis resolve_planar_axis(PlanarAxis axis, const MappingBox& box) {
  if (axis != PlanarAxis::Auto) return axis;
  const glm::dvec3 e = box.extent();
  if (e.z <= e.y && e.z <= e.x) return PlanarAxis::Z;
  if (e.y <= e.x) return PlanarAxis::Y;
  return PlanarAxis::X;
}

std::string mapping_box_problem(const TextureCoordinates& c, const MappingBox& box) {
  const glm::dvec3 e = box.extent();
  auto zero = [&](int a, const std::string& mapping) {
    return e[a] > 0 ? std::string()
                    : fmt::format("the mesh's bounding box has zero extent in {}, which the {} mapping divides by",
                                  axis_name(a), mapping);
  };
  switch (c.mapping) {
    case UvMapping::Uv:
    case UvMapping::Spherical: return "";
    case UvMapping::Cylindrical: return zero(1, "cylindrical");
    case UvMapping::Planar: {
      const PlanarAxis axis = resolve_planar_axis(c.axis, box);
      const std::string name = fmt::format("planar (along {})", axis_name(axis == PlanarAxis::X ? 0
                                                                           : axis == PlanarAxis::Y ? 1 : 2));
      const auto [a, b] = planar_divisors(axis);
      const std::string first = zero(a, name);
      return first.empty() ? zero(b, name) : first;
    }
  }
  return "";
}

glm::dvec2 computed_uv(UvMapping mapping, PlanarAxis axis, const MappingBox& box, const glm::dvec3& p) {
  const glm::dvec3 lo = box.lo, hi = box.hi;
  const double v_from_y = (p.y - lo.y) / (hi.y - lo.y);
  if (mapping == UvMapping::Planar) {
    switch (axis) {
      case PlanarAxis::X: return {(hi.z - p.z) / (hi.z - lo.z), v_from_y};
      case PlanarAxis::Y: return {(p.x - lo.x) / (hi.x - lo.x), (hi.z - p.z) / (hi.z - lo.z)};
      default: return {(p.x - lo.x) / (hi.x - lo.x), v_from_y};
    }
  }
  const glm::dvec3 d = p - box.centre();
  const double u = 0.5 + std::atan2(d.x, d.z) / (2 * M_PI);
  if (mapping == UvMapping::Cylindrical) return {u, v_from_y};
  const double r = glm::length(d);
  if (r == 0) return {u, 0.5};
  return {u, 0.5 + std::asin(std::clamp(d.y / r, -1.0, 1.0)) / M_PI};
}

UvMapper::UvMapper(const TextureCoordinates& c, const MappingBox& box) : c_(c), box_(box) {
  c_.axis = resolve_planar_axis(c.axis, box);
}

glm::dvec2 UvMapper::at(const glm::dvec3& p, const glm::dvec2& corner_uv) const {
  const glm::dvec2 uv = c_.mapping == UvMapping::Uv ? corner_uv : computed_uv(c_.mapping, c_.axis, box_, p);
  return uv * c_.scale_uv + c_.offset;
}

}  // namespace clshade
