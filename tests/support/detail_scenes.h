// Scenes with detail polygons (SPEC §6) for the geometry, reference and
// kernel tests: detail meshes written as OFF files into a temporary folder,
// a base plane seen at a chosen elevation, and the closed form of which
// pixels show which detail (the pixel's ray meets the base plane inside the
// detail's square), independent of both backends.
#pragma once
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <fmt/format.h>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "scene/camera.h"
#include "scene/loader.h"
#include "scene/scene.h"

namespace clshade::testing {

inline const std::filesystem::path& detail_temp_dir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / fmt::format("clshade_details_{}", ::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// An OFF file of the given polygons (each its own corners); returns its path.
inline std::string write_detail_off(const std::string& name, const std::vector<std::vector<glm::dvec3>>& polygons) {
  size_t corners = 0;
  for (const auto& p : polygons) corners += p.size();
  std::string text = fmt::format("OFF\n{} {} 0\n", corners, polygons.size());
  for (const auto& p : polygons)
    for (const glm::dvec3& v : p) text += fmt::format("{:.17g} {:.17g} {:.17g}\n", v.x, v.y, v.z);
  size_t next = 0;
  for (const auto& p : polygons) {
    text += std::to_string(p.size());
    for (size_t k = 0; k < p.size(); ++k) text += " " + std::to_string(next++);
    text += "\n";
  }
  const std::string path = (detail_temp_dir() / name).string();
  std::ofstream(path) << text;
  return path;
}

// The square [x0, x1] × [z0, z1] at height y in the xz-plane, counter-clockwise seen from +y.
inline std::vector<glm::dvec3> xz_square(double x0, double x1, double z0, double z1, double y = 0) {
  return {{x0, y, z1}, {x1, y, z1}, {x1, y, z0}, {x0, y, z0}};
}

// A detail square on the base plane, in the plane's own (object) space.
struct SquareDetail {
  double x0, x1, z0, z1;
  double offset = 0;  // off the plane along y, in object units
  int material = 1;   // scene material index
};

// Materials: 0 "base" (red), 1 "detail" (green), 2 "later" (blue). The base
// is the built-in plane of side 4 (object y = 0), turned and moved by
// `transform`; the camera looks at its centre from `elevation` degrees above
// it at distance 6 (world) with vertical field `fovy`. Lights: a point light
// and, with `spot`, a spot. With `caster`, the point light has shadows and a
// small cube (object 1) above the plane casts one across it.
inline Scene detail_plane_scene(const std::string& shading, double elevation, int width, int height,
                                const std::vector<SquareDetail>& squares, bool spot = false, double fovy = 35,
                                bool caster = false) {
  using nlohmann::json;
  const double e = glm::radians(elevation);
  // The plane is tilted 20° about z and raised; the camera looks at its centre.
  const glm::dvec3 centre(0.3, 0.5, -0.2);
  const glm::dvec3 normal = glm::dvec3(-std::sin(glm::radians(20.0)), std::cos(glm::radians(20.0)), 0);
  const glm::dvec3 along = glm::normalize(glm::cross(normal, glm::dvec3(0, 0, 1)));  // in the plane
  const glm::dvec3 eye = centre + 6.0 * (std::cos(e) * along + std::sin(e) * normal);
  json lights = json::array({json{{"type", "point"}, {"position", {2, 5, 3}}, {"intensity", {0.9, 0.9, 0.9}},
                                  {"shadows", caster}}});
  if (spot)
    lights.push_back(json{{"type", "spot"}, {"position", {0.3, 3, -0.2}}, {"direction", {0, -1, 0}},
                          {"intensity", {0.5, 0.5, 0.5}}, {"cutoff", 25}, {"exponent", 4}});
  json j = {
      {"format", "clshade-scene/1"},
      {"image", {{"width", width}, {"height", height}, {"background", {0.02, 0.02, 0.05}}}},
      {"camera", {{"eye", {eye.x, eye.y, eye.z}}, {"target", {centre.x, centre.y, centre.z}}, {"fovy", fovy},
                  {"near", 0.1}, {"far", 50}}},
      {"ambient", {0.3, 0.3, 0.3}},
      {"lights", lights},
      {"materials",
       {{"base", {{"ka", 0.2}, {"kd", 0.6}, {"ks", 0.4}, {"n", 12}, {"Od", {0.8, 0.15, 0.1}}}},
        {"detail", {{"ka", 0.3}, {"kd", 0.7}, {"ks", 0.1}, {"n", 40}, {"Od", {0.1, 0.8, 0.2}}}},
        {"later", {{"ka", 0.25}, {"kd", 0.5}, {"ks", 0.6}, {"n", 5}, {"Od", {0.15, 0.2, 0.9}},
                   {"specular", "blinn"}}}}},
      {"objects",
       {{{"mesh", {{"primitive", "plane"}, {"size", 4}}},
         {"material", "base"},
         {"shading", shading},
         {"transform", {{"translate", {centre.x, centre.y, centre.z}}, {"rotate", {0, 0, 1, 20}}}}}}}};
  if (caster)
    j["objects"].push_back({{"mesh", {{"primitive", "cube"}, {"size", 0.5}}},
                            {"material", "base"},
                            {"transform", {{"translate", {0.5, 1.4, 0.1}}, {"rotate", {1, 1, 0, 30}}}}});
  Scene scene = parse_scene(j.dump(), "details_test.json", "");
  for (size_t k = 0; k < squares.size(); ++k) {
    const SquareDetail& s = squares[k];
    Detail d;
    d.mesh = MeshFile{write_detail_off(fmt::format("square_{}_{}_{}_{}_{}_{}.off", s.x0, s.x1, s.z0, s.z1, s.offset, k),
                                       {xz_square(s.x0, s.x1, s.z0, s.z1, s.offset)})};
    d.material = s.material;
    scene.objects[0].details.push_back(d);
  }
  return scene;
}

// The closed form: per pixel, the index of the last square whose object-space
// extent holds the point where the pixel's ray meets the base plane, -1 for
// none, -2 where the ray misses the plane's square of side 4 (background).
inline std::vector<int> expected_details(const Scene& scene, const std::vector<SquareDetail>& squares) {
  const int W = scene.image.width, H = scene.image.height;
  const CameraMatrices m = camera_matrices(scene.camera, W, H);
  const glm::dmat4 to_object = glm::inverse(scene.objects[0].transform.matrix());
  std::vector<int> out(size_t(W) * H, -2);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const Ray r = camera_ray(m, pixel_ndc(i, j, W, H));
      const glm::dvec3 o = glm::dvec3(to_object * glm::dvec4(r.origin, 1));
      const glm::dvec3 d = glm::dvec3(to_object * glm::dvec4(r.direction, 0));
      if (d.y == 0) continue;
      const double t = -o.y / d.y;
      if (!(t > 0)) continue;
      const glm::dvec3 p = o + t * d;
      if (std::abs(p.x) > 2 || std::abs(p.z) > 2) continue;
      int shown = -1;
      for (size_t k = 0; k < squares.size(); ++k)
        if (p.x >= squares[k].x0 && p.x <= squares[k].x1 && p.z >= squares[k].z0 && p.z <= squares[k].z1)
          shown = int(k);
      out[size_t(j) * W + i] = shown;
    }
  return out;
}

// Whether pixel p's 3×3 neighbourhood holds one value of `cls` (away from
// every detail's and the plane's edge, where a rounding may move the edge).
inline bool interior(const std::vector<int>& cls, int W, int H, int i, int j) {
  const int c = cls[size_t(j) * W + i];
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const int x = i + di, y = j + dj;
      if (x < 0 || y < 0 || x >= W || y >= H || cls[size_t(y) * W + x] != c) return false;
    }
  return true;
}

}  // namespace clshade::testing
