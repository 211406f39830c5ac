#include "app/meshtool/shading.h"

#include <algorithm>
#include <cmath>

#include "base/errors.h"
#include "image/image.h"

namespace clshade {

namespace {

// The vertices as a one-row image, for image/image.cpp's mapping and encoding.
// scale_image needs the peak over all vertices, not one chunk's: it is
// taken once here and handed to the mapping of every chunk.
class VertexMapper {
 public:
  VertexMapper(const std::vector<glm::vec3>& linear, Mapping mapping) : linear_(linear), mapping_(mapping) {
    static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "vertex colours are packed floats");
    if (mapping == Mapping::ScaleImage && !linear.empty()) peak_ = scale_image_peak(&linear.front().x, 3 * linear.size());
  }
  Image mapped(size_t first, size_t count) const {
    Image img(int(count), 1);
    for (size_t i = 0; i < count; ++i)
      for (int k = 0; k < 3; ++k) img.rgb[3 * i + k] = linear_[first + i][k];
    return apply_mapping(img, mapping_, peak_);
  }

 private:
  const std::vector<glm::vec3>& linear_;
  Mapping mapping_;
  float peak_ = 0;
};

}  // namespace

std::vector<glm::vec3> shade_vertices(Backend& backend, const ShadingSetup& setup, const PolyMesh& mesh,
                                      const VertexLayout& layout, VertexShadingInfo* info,
                                      const std::vector<uint64_t>& shadows) {
  return backend.shade_vertices(setup, LayoutVertices(mesh, layout, &shadows), info);
}

std::vector<glm::vec3> shade_vertices_reference(const ShadingSetup& setup, const PolyMesh& mesh,
                                                const VertexLayout& layout, const std::vector<uint64_t>& shadows) {
  return shade_vertices(*open_backend("host"), setup, mesh, layout, nullptr, shadows);
}

std::vector<uint8_t> encode_vertex_colours(const std::vector<glm::vec3>& linear, const ImageSettings& image) {
  const VertexMapper mapper(linear, image.mapping);
  std::vector<uint8_t> rgb(3 * linear.size());
  for (size_t first = 0; first < linear.size(); first += kChunkVertices) {
    const size_t count = std::min(kChunkVertices, linear.size() - first);
    const std::vector<uint8_t> bytes = encode_8bit(mapper.mapped(first, count), image.encoding);
    std::copy(bytes.begin(), bytes.end(), rgb.begin() + 3 * first);
  }
  return rgb;
}

VertexComparison compare_vertex_colours(const std::vector<glm::vec3>& device, const std::vector<glm::vec3>& reference,
                                        const ImageSettings& image) {
  if (device.size() != reference.size()) throw RenderError("compare_vertex_colours: different vertex counts");
  const VertexMapper a(device, image.mapping), b(reference, image.mapping);
  VertexComparison c;
  c.channels = 3 * device.size();
  for (size_t first = 0; first < device.size(); first += kChunkVertices) {
    const size_t count = std::min(kChunkVertices, device.size() - first);
    const Image ma = a.mapped(first, count), mb = b.mapped(first, count);
    const std::vector<uint8_t> ea = encode_8bit(ma, image.encoding), eb = encode_8bit(mb, image.encoding);
    for (size_t k = 0; k < ma.rgb.size(); ++k) {
      const double d = std::abs(double(ma.rgb[k]) - double(mb.rgb[k]));
      if (d > c.max_abs) c.max_abs = d, c.worst_vertex = first + k / 3;
      const int d8 = std::abs(int(ea[k]) - int(eb[k]));
      c.worst_8bit = std::max(c.worst_8bit, d8);
      c.off_by_more_than_1 += d8 > 1;
    }
  }
  return c;
}

}  // namespace clshade
