#include "opencl/texel_store.h"

#include <algorithm>
#include <cstring>

#include "base/errors.h"
#include "opencl/device_scene.h"
#include "opencl/device_textures.h"
#include "opencl/runtime.h"

namespace clshade::cl_runtime {

namespace {

// A height map's level 0: its first channel as stored, one float per texel.
void append_height_level(const TextureImage& image, std::vector<uint8_t>& bytes, std::vector<ClsTexLevel>& levels) {
  bytes.resize((bytes.size() + 15) / 16 * 16, 0);
  if (bytes.size() > 0xFFFFFFFFull) throw RenderError("the textures need more than 4 GiB of device memory");
  levels.push_back(ClsTexLevel{image.width, image.height, uint32_t(bytes.size()), 0});
  const size_t at = bytes.size();
  bytes.resize(at + image.texels.size() * sizeof(float));
  for (size_t k = 0; k < image.texels.size(); ++k) std::memcpy(bytes.data() + at + 4 * k, &image.texels[k].x, 4);
}

}  // namespace

std::shared_ptr<const TexelStore> build_texel_store(cl::Context& ctx, const std::vector<TexelImageUse>& uses,
                                                    TexelFormat format) {
  auto store = std::make_shared<TexelStore>();
  const std::vector<float> table = srgb8_decode_table();  // bytes [0, 1024): srgb8's decode
  std::vector<uint8_t> bytes(table.size() * sizeof(float));
  std::memcpy(bytes.data(), table.data(), bytes.size());
  std::vector<ClsTexLevel> levels;
  for (const TexelImageUse& u : uses) {
    const TextureImage& im = *u.image;
    const size_t before = bytes.size();
    store->first_level.push_back(int(levels.size()));
    if (u.use == TexelUse::Colour) {
      append_levels(build_mip_pyramid(im), format, bytes, levels);
    } else {
      append_height_level(im, bytes, levels);
    }
    store->level_count.push_back(int(levels.size()) - store->first_level.back());
    store->reports.push_back(TextureReport{im.path, im.width, im.height, store->level_count.back(),
                                           u.use == TexelUse::Colour ? texel_format_name(format) : "float1",
                                           bytes.size() - before});
  }
  store->bytes = bytes.size() + levels.size() * sizeof(ClsTexLevel);
  try {
    store->levels = upload(ctx, std::move(levels));
    store->texels = upload(ctx, std::move(bytes));
  } catch (const cl::Error& e) {
    throw RenderError("uploading the textures to the OpenCL device: " + describe(e));
  }
  return store;
}

std::shared_ptr<const TexelStore> TexelStoreCache::get(cl::Context& ctx, const std::vector<TexelImageUse>& uses,
                                                       TexelFormat format) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Entries whose images are gone can never match again (a new image may
  // reuse an address): dropped, with their device buffers once no renderer holds them.
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [](const Entry& e) {
                                  return std::any_of(e.images.begin(), e.images.end(),
                                                     [](const auto& w) { return w.expired(); });
                                }),
                 entries_.end());
  for (const Entry& e : entries_) {
    if (e.format != format || e.uses.size() != uses.size()) continue;
    bool same = true;
    for (size_t k = 0; k < uses.size() && same; ++k)
      same = e.identity[k] == uses[k].image.get() && e.uses[k] == uses[k].use;
    if (same) {
      ++counts_.reuses;
      counts_.bytes_reused += e.store->bytes;
      return e.store;
    }
  }
  Entry e;
  for (const TexelImageUse& u : uses) {
    e.images.push_back(u.image);
    e.identity.push_back(u.image.get());
    e.uses.push_back(u.use);
  }
  e.format = format;
  e.store = build_texel_store(ctx, uses, format);
  ++counts_.builds;
  counts_.bytes_built += e.store->bytes;
  entries_.push_back(e);
  return e.store;
}

TextureSharing TexelStoreCache::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

std::size_t TexelStoreCache::stores_held() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

}  // namespace clshade::cl_runtime
