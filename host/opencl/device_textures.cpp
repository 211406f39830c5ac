#include "opencl/device_textures.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/gtc/matrix_access.hpp>

#define IMATH_HALF_NO_LOOKUP_TABLE
#include <Imath/half.h>

#include "base/errors.h"
#include "geometry/uv_mapping.h"
#include "opencl/device_records.h"
#include "opencl/device_scene.h"
#include "opencl/runtime.h"
#include "opencl/texel_store.h"

namespace clshade::cl_runtime {

// --- the pyramid -----------------------------------------------------------

namespace {

// Source index range and weights of each output cell along one axis: cell i
// covers [i·n/m, (i+1)·n/m) of the n source cells, each weighted by its overlap.
struct AxisWeights {
  std::vector<int> first;                  // first source cell of output cell i
  std::vector<std::vector<double>> weight; // overlaps, from `first` on
};

AxisWeights axis_weights(int n, int m) {
  AxisWeights a;
  a.first.resize(size_t(m));
  a.weight.resize(size_t(m));
  for (int i = 0; i < m; ++i) {
    // exact rational bounds i·n/m as doubles (n, m < 2^31: the products are exact)
    const double lo = double(i) * n / m, hi = double(i + 1) * n / m;
    const int c0 = int(std::floor(lo)), c1 = std::min(n - 1, int(std::ceil(hi)) - 1);
    a.first[size_t(i)] = c0;
    for (int c = c0; c <= c1; ++c) a.weight[size_t(i)].push_back(std::min(hi, c + 1.0) - std::max(lo, double(c)));
  }
  return a;
}

}  // namespace

MipLevel downsample(const MipLevel& f) {
  MipLevel out;
  out.width = std::max(1, f.width / 2);
  out.height = std::max(1, f.height / 2);
  const AxisWeights ax = axis_weights(f.width, out.width), ay = axis_weights(f.height, out.height);
  // rows first: each source row reduced to out.width columns (double)
  std::vector<glm::dvec3> rows(size_t(f.height) * size_t(out.width));
  for (int r = 0; r < f.height; ++r)
    for (int i = 0; i < out.width; ++i) {
      glm::dvec3 sum(0);
      const auto& w = ax.weight[size_t(i)];
      for (size_t k = 0; k < w.size(); ++k)
        sum += w[k] * glm::dvec3(f.texels[size_t(r) * size_t(f.width) + size_t(ax.first[size_t(i)]) + k]);
      rows[size_t(r) * size_t(out.width) + size_t(i)] = sum;
    }
  const double area = (double(f.width) / out.width) * (double(f.height) / out.height);
  out.texels.resize(size_t(out.width) * size_t(out.height));
  for (int r = 0; r < out.height; ++r)
    for (int i = 0; i < out.width; ++i) {
      glm::dvec3 sum(0);
      const auto& w = ay.weight[size_t(r)];
      for (size_t k = 0; k < w.size(); ++k)
        sum += w[k] * rows[(size_t(ay.first[size_t(r)]) + k) * size_t(out.width) + size_t(i)];
      out.texels[size_t(r) * size_t(out.width) + size_t(i)] = glm::vec3(sum / area);
    }
  return out;
}

std::vector<MipLevel> build_mip_pyramid(const TextureImage& image) {
  std::vector<MipLevel> levels;
  levels.push_back(MipLevel{image.width, image.height, image.texels});
  while (levels.back().width > 1 || levels.back().height > 1) levels.push_back(downsample(levels.back()));
  return levels;
}

// --- texel formats ---------------------------------------------------------

double srgb_encode_exact(double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055; }
double srgb_decode_exact(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

uint8_t srgb8_code(float v) {
  const double c = std::clamp(double(v), 0.0, 1.0);  // NaN is refused by the reader
  return uint8_t(std::lround(255.0 * srgb_encode_exact(c)));
}

float half_round_trip(float v) { return float(Imath::half(v)); }

std::vector<float> srgb8_decode_table() {
  std::vector<float> t(256);
  for (int c = 0; c < 256; ++c) t[size_t(c)] = float(srgb_decode_exact(c / 255.0));
  return t;
}

static void align16(std::vector<uint8_t>& bytes) { bytes.resize((bytes.size() + 15) / 16 * 16, 0); }

template <class T>
static void append_raw(std::vector<uint8_t>& bytes, const T& value) {
  const size_t at = bytes.size();
  bytes.resize(at + sizeof(T));
  std::memcpy(bytes.data() + at, &value, sizeof(T));
}

void append_levels(const std::vector<MipLevel>& pyramid, TexelFormat f, std::vector<uint8_t>& bytes,
                   std::vector<ClsTexLevel>& levels) {
  for (const MipLevel& lv : pyramid) {
    align16(bytes);
    if (bytes.size() > 0xFFFFFFFFull) throw RenderError("the textures need more than 4 GiB of device memory");
    levels.push_back(ClsTexLevel{lv.width, lv.height, uint32_t(bytes.size()), 0});
    bytes.reserve(bytes.size() + lv.texels.size() * 16);
    for (const glm::vec3& t : lv.texels) switch (f) {
        case TexelFormat::Float:
          append_raw(bytes, cls_float4{t.x, t.y, t.z, 0.0f});
          break;
        case TexelFormat::Half: {
          const Imath::half h[4] = {Imath::half(t.x), Imath::half(t.y), Imath::half(t.z), Imath::half(0.0f)};
          append_raw(bytes, h);
          break;
        }
        case TexelFormat::Srgb8: {
          const uint8_t c[4] = {srgb8_code(t.x), srgb8_code(t.y), srgb8_code(t.z), 255};
          append_raw(bytes, c);
          break;
        }
      }
  }
}

// --- records ----------------------------------------------------------------

static cls_int cls_axis(PlanarAxis a) {
  switch (a) {
    case PlanarAxis::X: return CLS_AXIS_X;
    case PlanarAxis::Y: return CLS_AXIS_Y;
    case PlanarAxis::Z: return CLS_AXIS_Z;
    default: return -1;  // the object's own
  }
}

ClsObjectSpace make_object_space(const Object& object, const ObjectRange& range) {
  const glm::dmat4 M = object.transform.matrix(), inv = glm::inverse(M);
  ClsObjectSpace s{};
  for (int r = 0; r < 3; ++r) {
    s.to_object[r] = f4(glm::row(inv, r));
    s.to_object_lo[r] = f4_error(glm::row(inv, r));
    s.normal_to_object[r] = f4(glm::dvec3(glm::column(M, r)));   // rows of Mᵀ: M's columns
    s.normal_to_world[r] = f4(glm::dvec3(glm::column(inv, r)));  // rows of inverse(M)ᵀ
  }
  const MappingBox box{range.box_lo, range.box_hi};
  s.box_lo = f4(range.box_lo, double(cls_axis(resolve_planar_axis(PlanarAxis::Auto, box))));
  s.box_hi = f4(range.box_hi);
  return s;
}

ClsTexture make_texture_record(const TextureCoordinates& c, Wrap wrap, TextureFilter filter, TextureTarget target) {
  ClsTexture t{};
  t.scale_offset = cls_float4{float(c.scale_uv.x), float(c.scale_uv.y), float(c.offset.x), float(c.offset.y)};
  t.mapping = c.mapping == UvMapping::Uv            ? CLS_UVMAP_UV
              : c.mapping == UvMapping::Planar      ? CLS_UVMAP_PLANAR
              : c.mapping == UvMapping::Cylindrical ? CLS_UVMAP_CYLINDRICAL
                                                    : CLS_UVMAP_SPHERICAL;
  t.axis = c.mapping == UvMapping::Planar ? cls_axis(c.axis) : CLS_AXIS_Z;
  t.wrap = wrap == Wrap::Repeat ? CLS_WRAP_REPEAT : wrap == Wrap::Clamp ? CLS_WRAP_CLAMP : CLS_WRAP_MIRROR;
  t.filter = uint32_t(filter);  // Nearest, Bilinear, Trilinear, Area: CLS_FILTER_*'s order
  t.target = uint32_t(target);  // Od, Os, kd, ks, kt: CLS_TARGET_*'s order
  t.bump_scale = 1.0f;
  return t;
}

ClsSolid make_solid(const SolidTexture& s) {
  ClsSolid c{};
  c.c0 = f4(s.colors[0]);
  c.c1 = f4(s.colors[1]);
  c.frequency = float(s.frequency);
  c.turbulence = float(s.turbulence);
  c.octaves = s.octaves;
  c.pattern = uint32_t(s.pattern);  // Marble, Wood, Noise, Turbulence: CLS_PATTERN_*'s order
  return c;
}

namespace {

// Pu, Pv of drawn triangle t of `object` under material m's bump map (m
// need not be the object's: a detail's), into frame[0], frame[1].
void bump_frame(const Scene& scene, const SceneGeometry& g, size_t object, const Material& m, size_t t,
                cls_float4* frame) {
  const ObjectRange& r = g.objects[object];
  const glm::dmat4 inv = glm::inverse(scene.objects[object].transform.matrix());
  const UvMapper mapper(m.bump->coordinates, MappingBox{r.box_lo, r.box_hi});
  const bool periodic_u = m.bump->coordinates.mapping == UvMapping::Cylindrical ||
                          m.bump->coordinates.mapping == UvMapping::Spherical;
  const double u_period = m.bump->coordinates.scale_uv.x;  // the seam's jump in the final u
  glm::dvec3 p[3];
  glm::dvec2 uv[3];
  for (int c = 0; c < 3; ++c) {
    const DrawVertex& v = g.vertices[g.triangles[t].v[size_t(c)]];
    p[c] = glm::dvec3(inv * glm::dvec4(v.position, 1.0));
    uv[c] = mapper.at(p[c], v.uv);
    if (periodic_u && c > 0 && u_period != 0) {  // within ½ (of the scaled period) of the first u
      uv[c].x -= u_period * std::round((uv[c].x - uv[0].x) / u_period);
    }
  }
  const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
  const glm::dvec2 d1 = uv[1] - uv[0], d2 = uv[2] - uv[0];
  const double det = d1.x * d2.y - d2.x * d1.y;
  if (!(det != 0) || !std::isfinite(det)) return;  // singular: w = 0 keeps n̂
  const glm::dvec3 Pu = (d2.y * e1 - d1.y * e2) / det, Pv = (d1.x * e2 - d2.x * e1) / det;
  frame[0] = f4(Pu, 1.0);
  frame[1] = f4(Pv, 1.0);
}

}  // namespace

std::vector<cls_float4> bump_frames(const Scene& scene, const SceneGeometry& g) {
  std::vector<cls_float4> frames(2 * g.triangles.size(), cls_float4{0, 0, 0, 0});
  for (size_t o = 0; o < scene.objects.size() && o < g.objects.size(); ++o) {
    const Material& m = scene.materials[size_t(scene.objects[o].material)];
    if (!m.bump) continue;
    const ObjectRange& r = g.objects[o];
    for (uint32_t k = 0; k < r.triangle_count; ++k)
      bump_frame(scene, g, o, m, r.first_triangle + k, &frames[2 * (size_t(r.first_triangle) + k)]);
  }
  return frames;
}

bool scene_has_texturing(const Scene& scene) {
  auto textured = [&](int material) {
    const Material& m = scene.materials[size_t(material)];
    return !m.textures.empty() || m.bump || m.solid;
  };
  for (const Object& o : scene.objects) {
    if (textured(o.material)) return true;
    for (const Detail& d : o.details)  // a detail's material, drawn on its base's copies (detail_copies.h)
      if (textured(d.material)) return true;
  }
  return false;
}

// --- upload -----------------------------------------------------------------

namespace {

// Each image once per use, in the order the materials first use it: the
// store's entries, and per material texture and bump map its entry.
struct ImageUses {
  std::vector<TexelImageUse> uses;
  std::vector<int> colour_entry, height_entry;  // per SceneGeometry::images index, -1 until used

  explicit ImageUses(const SceneGeometry& g) : colour_entry(g.images.size(), -1), height_entry(g.images.size(), -1) {}
  int entry(const SceneGeometry& g, int image, TexelUse use) {
    int& e = (use == TexelUse::Colour ? colour_entry : height_entry)[size_t(image)];
    if (e < 0) {
      e = int(uses.size());
      uses.push_back(TexelImageUse{g.images[size_t(image)], use});
    }
    return e;
  }
};

const MaterialImages* images_of(const SceneGeometry& g, size_t material) {
  return material < g.material_images.size() ? &g.material_images[material] : nullptr;
}

// The entries of every texture and bump map the materials name, checking that the loader read them.
ImageUses image_uses(const Scene& scene, const SceneGeometry& g) {
  ImageUses u(g);
  for (size_t mi = 0; mi < scene.materials.size(); ++mi) {
    const Material& m = scene.materials[mi];
    const MaterialImages* images = images_of(g, mi);
    for (size_t k = 0; k < m.textures.size(); ++k) {
      if (!images || k >= images->textures.size() || images->textures[k] < 0)
        throw RenderError("texture " + m.textures[k].file + " of material " + m.name + " was not read by the loader");
      u.entry(g, images->textures[k], TexelUse::Colour);
    }
    if (m.bump) {
      if (!images || images->bump < 0)
        throw RenderError("bump map " + m.bump->file + " of material " + m.name + " was not read by the loader");
      u.entry(g, images->bump, TexelUse::Height);
    }
  }
  return u;
}

}  // namespace

DeviceTextures::DeviceTextures(cl::Context& ctx, const Scene& scene, const SceneGeometry& g, const DeviceScene& ds,
                               TexelFormat format, TexelStoreCache* cache) {
  any = scene_has_texturing(scene);
  std::vector<ClsTexture> records;
  std::vector<ClsMaterialTextures> per_material;
  std::vector<ClsSolid> solids_host;
  std::vector<ClsObjectSpace> spaces;
  std::vector<cls_float4> frames;
  std::vector<float> uv_host;
  if (any) {
    ImageUses u = image_uses(scene, g);
    store = cache ? cache->get(ctx, u.uses, format) : build_texel_store(ctx, u.uses, format);
    reports = store->reports;
    for (size_t mi = 0; mi < scene.materials.size(); ++mi) {
      const Material& m = scene.materials[mi];
      ClsMaterialTextures mt{};
      for (int& k : mt.texture) k = -1;
      mt.bump = mt.solid = -1;
      const MaterialImages* images = images_of(g, mi);
      for (size_t k = 0; k < m.textures.size(); ++k) {
        const Texture& tex = m.textures[k];
        const int e = u.entry(g, images->textures[k], TexelUse::Colour);
        ClsTexture rec = make_texture_record(tex.coordinates, tex.wrap, tex.filter, tex.target);
        rec.first_level = uint32_t(store->first_level[size_t(e)]);
        rec.levels = uint32_t(store->level_count[size_t(e)]);
        mt.texture[int(tex.target)] = int(records.size());
        records.push_back(rec);
      }
      if (m.bump) {
        const int e = u.entry(g, images->bump, TexelUse::Height);
        ClsTexture rec = make_texture_record(m.bump->coordinates, m.bump->wrap, TextureFilter::Bilinear,
                                             TextureTarget::Od);
        rec.first_level = uint32_t(store->first_level[size_t(e)]);
        rec.levels = 1;
        rec.bump_scale = float(m.bump->scale);
        mt.bump = int(records.size());
        records.push_back(rec);
      }
      if (m.solid) {
        mt.solid = int(solids_host.size());
        solids_host.push_back(make_solid(*m.solid));
      }
      mt.any = (!m.textures.empty() || m.bump || m.solid) ? 1u : 0u;
      per_material.push_back(mt);
    }
    for (size_t o = 0; o < scene.objects.size(); ++o) spaces.push_back(make_object_space(scene.objects[o], g.objects[o]));
    frames = cl_runtime::bump_frames(scene, g);
    uv_host.reserve(2 * (g.vertices.size() + ds.copy_vertex_source.size()));
    for (const DrawVertex& v : g.vertices) {
      uv_host.push_back(float(v.uv.x));
      uv_host.push_back(float(v.uv.y));
    }
    // Detail polygons' copies (detail_copies.h): the base's frame, box and
    // uv; a copy triangle's Pu, Pv under its detail material's bump map.
    for (uint32_t base : ds.copy_object_source) spaces.push_back(spaces[base]);
    for (uint32_t v : ds.copy_vertex_source) {
      uv_host.push_back(float(g.vertices[v].uv.x));
      uv_host.push_back(float(g.vertices[v].uv.y));
    }
    frames.resize(2 * (size_t(ds.drawn_triangles) + ds.copy_base.size()), cls_float4{0, 0, 0, 0});
    for (size_t c = 0; c < ds.copy_base.size(); ++c) {
      const uint32_t base = ds.copy_base[c];
      const uint32_t object = g.triangles[base].object;
      const Material& m = scene.materials[ds.copy_material[c]];
      if (m.bump) bump_frame(scene, g, object, m, base, &frames[2 * (size_t(ds.drawn_triangles) + c)]);
    }
  }
  try {
    object_space = upload(ctx, spaces);
    material_textures = upload(ctx, per_material);
    textures = upload(ctx, records);
    if (store) {
      levels = store->levels;
      texels = store->texels;
    } else {  // nothing textured: one element each, which shade never reads
      levels = upload(ctx, std::vector<ClsTexLevel>{});
      texels = upload(ctx, std::vector<uint8_t>{});
    }
    solids = upload(ctx, solids_host);
    bump_frames = upload(ctx, frames);
    uvs = upload(ctx, uv_host);
  } catch (const cl::Error& e) {
    throw RenderError("uploading the textures to the OpenCL device: " + describe(e));
  }
}

}  // namespace clshade::cl_runtime
