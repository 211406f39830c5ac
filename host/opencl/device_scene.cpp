#include "opencl/device_scene.h"

#include "base/errors.h"
#include "opencl/detail_copies.h"
#include "opencl/device_records.h"
#include "opencl/layer_records.h"
#include "opencl/runtime.h"

namespace clshade::cl_runtime {

DeviceScene::DeviceScene(cl::Context& ctx, const Scene& scene, const SceneGeometry& g, const Features& features) {
  if (g.triangles.size() >= 0xFFFFFFFFu) throw RenderError("too many triangles for 32-bit triangle ids");
  check_float_range(scene, g);
  vertices = uint32_t(g.vertices.size());
  triangles = uint32_t(g.triangles.size());
  polygons = uint32_t(g.polygons.size());
  drawn_triangles = triangles;
  width = scene.image.width;
  height = scene.image.height;
  try {
    std::vector<cls_float4> pos(vertices), nrm(vertices), cen(polygons), pn(polygons);
    std::vector<uint32_t> vobj(vertices), pobj(polygons);
    for (size_t i = 0; i < vertices; ++i) {
      pos[i] = f4(g.vertices[i].position, 1);
      nrm[i] = f4(g.vertices[i].normal);
    }
    for (size_t o = 0; o < g.objects.size(); ++o) {
      const ObjectRange& r = g.objects[o];
      for (uint32_t k = 0; k < r.vertex_count; ++k) vobj[r.first_vertex + k] = uint32_t(o);
    }
    for (size_t p = 0; p < polygons; ++p) {
      cen[p] = f4(g.polygons[p].centroid, 1);
      pn[p] = f4(g.polygons[p].normal);
      pobj[p] = g.polygons[p].object;
    }
    std::vector<ClsTriangle> tris(triangles);
    for (size_t t = 0; t < triangles; ++t) {
      const DrawTriangle& d = g.triangles[t];
      tris[t] = ClsTriangle{d.v[0], d.v[1], d.v[2], d.object, d.polygon, 0, 0, 0};
    }
    std::vector<ClsObject> objs;
    for (const auto& o : scene.objects) {
      objs.push_back(make_object(o));
      objs.back().flags |= opaque_stream_flags(scene.materials[size_t(o.material)]);  // SPEC §8
    }
    std::vector<ClsMaterial> mats;
    for (const auto& mt : scene.materials) mats.push_back(make_material(mt));
    DeviceArrays arrays{pos, nrm, vobj, cen, pn, pobj, tris, objs};
    DetailCopies details = append_detail_copies(scene, g, arrays);
    has_details = !details.faces.empty();
    vertices = uint32_t(pos.size());
    triangles = uint32_t(tris.size());
    polygons = uint32_t(cen.size());
    copy_base = std::move(details.copy_base);
    copy_vertex_source = std::move(details.vertex_source);
    copy_object_source = std::move(details.object_source);
    copy_material = std::move(details.copy_material);
    polygon_detail_face = upload(ctx, details.polygon_face);
    detail_faces = upload(ctx, details.faces);
    detail_triangles = upload(ctx, details.triangles);
    std::vector<ClsLight> lts;
    for (size_t i = 0; i < scene.lights.size(); ++i)
      lts.push_back(make_light(scene.lights[i], features.uses.light_flags[i]));
    positions = upload(ctx, pos);
    normals = upload(ctx, nrm);
    triangles_buffer = upload(ctx, tris);
    objects = upload(ctx, objs);
    materials = upload(ctx, mats);
    lights = upload(ctx, lts);
    vertex_object = upload(ctx, vobj);
    polygon_object = upload(ctx, pobj);
    centroids = upload(ctx, cen);
    poly_normals = upload(ctx, pn);
    frame_host = make_frame(scene, features.options.tile);
    frame = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(ClsFrame), &frame_host);
  } catch (const cl::Error& e) {
    throw RenderError("uploading the scene to the OpenCL device: " + describe(e));
  }
}

}  // namespace clshade::cl_runtime
