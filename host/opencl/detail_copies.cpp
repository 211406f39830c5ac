#include "opencl/detail_copies.h"

#include <algorithm>
#include <map>
#include <unordered_map>
#include <utility>

#include "base/errors.h"
#include "opencl/device_records.h"

namespace clshade::cl_runtime {

DetailCopies append_detail_copies(const Scene& scene, const SceneGeometry& g, DeviceArrays& a) {
  DetailCopies out;
  if (g.detail_faces.empty()) return out;
  out.polygon_face = g.polygon_detail_face;
  // Each polygon's drawn triangles are contiguous (sorted by object, polygon).
  std::vector<uint32_t> first(g.polygons.size(), 0), count(g.polygons.size(), 0);
  for (size_t t = g.triangles.size(); t-- > 0;) {
    first[g.triangles[t].polygon] = uint32_t(t);
    ++count[g.triangles[t].polygon];
  }
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> copy_object;  // (object, detail) → its copy object
  for (const DetailFace& face : g.detail_faces) {
    ClsDetailFace f{};
    f.origin = f4(face.origin, 1);
    f.axis_u = f4(face.axis_u);
    f.axis_v = f4(face.axis_v);
    f.first_triangle = uint32_t(out.triangles.size());
    f.triangle_count = uint32_t(face.triangles.size());
    f.first_base = first[face.polygon];
    f.base_count = count[face.polygon];
    f.first_copy = uint32_t(a.triangles.size());
    for (const DetailTriangle& t : face.triangles) {
      ClsDetailTriangle d{};
      d.ab = cls_float4{float(t.corner[0].x), float(t.corner[0].y), float(t.corner[1].x), float(t.corner[1].y)};
      d.cx = float(t.corner[2].x);
      d.cy = float(t.corner[2].y);
      // the box of the float corners, so that it never rejects a point the edge functions take
      const float xs[3] = {d.ab.x, d.ab.z, d.cx}, ys[3] = {d.ab.y, d.ab.w, d.cy};
      d.box = cls_float4{std::min({xs[0], xs[1], xs[2]}), std::min({ys[0], ys[1], ys[2]}),
                         std::max({xs[0], xs[1], xs[2]}), std::max({ys[0], ys[1], ys[2]})};
      for (uint32_t s = 0; s < face.details.size(); ++s)
        if (face.details[s] == t.detail) d.slot = s;
      out.triangles.push_back(d);
    }
    for (uint32_t detail : face.details) {
      const auto key = std::make_pair(face.object, detail);
      auto it = copy_object.find(key);
      if (it == copy_object.end()) {
        ClsObject o = a.objects[face.object];
        o.material = uint32_t(scene.objects[face.object].details[detail].material);
        o.flags |= CLS_OBJ_DETAIL_COPY;
        it = copy_object.emplace(key, uint32_t(a.objects.size())).first;
        a.objects.push_back(o);
        out.object_source.push_back(face.object);
      }
      const uint32_t object = it->second;
      const uint32_t polygon = uint32_t(a.centroids.size());
      const cls_float4 centroid = a.centroids[face.polygon], normal = a.poly_normals[face.polygon];
      a.centroids.push_back(centroid);
      a.poly_normals.push_back(normal);
      a.polygon_object.push_back(object);
      out.polygon_source.push_back(face.polygon);
      std::unordered_map<uint32_t, uint32_t> vertex;  // base vertex → its copy, within this slot
      auto copy_vertex = [&](uint32_t v) {
        const auto [at, added] = vertex.try_emplace(v, uint32_t(a.positions.size()));
        if (added) {
          const cls_float4 position = a.positions[v], n = a.normals[v];
          a.positions.push_back(position);
          a.normals.push_back(n);
          a.vertex_object.push_back(object);
          out.vertex_source.push_back(v);
        }
        return at->second;
      };
      for (uint32_t b = 0; b < f.base_count; ++b) {
        const ClsTriangle base = a.triangles[f.first_base + b];  // by value: push_back may move the array
        a.triangles.push_back(ClsTriangle{copy_vertex(base.v0), copy_vertex(base.v1), copy_vertex(base.v2), object,
                                          polygon, 0, 0, 0});
        out.copy_base.push_back(f.first_base + b);
        out.copy_material.push_back(uint32_t(scene.objects[face.object].details[detail].material));
      }
    }
    out.faces.push_back(f);
  }
  if (a.triangles.size() >= 0xFFFFFFFFu) throw RenderError("too many triangles (with the details' copies) for 32-bit ids");
  return out;
}

}  // namespace clshade::cl_runtime
