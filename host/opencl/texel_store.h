// The texel buffer of a renderer's textures (SPEC §5–§6 on the device): the
// pyramids of the images its materials use, in the --texels format, and
// their level records, and the cache that lets the renderers of one context
// (a batch's jobs, the bench's cases) share them instead of building each
// pyramid again and uploading it again per renderer.
//
// A store is keyed by its images themselves (the TextureImage objects, which
// image/texture_image_cache.h makes one per (file, colorspace)), the use of
// each (a colour pyramid or a height map's level 0) in the order the
// materials first use them, and the texel format. The filters, wraps and
// mappings are not in it: they live in the per-renderer texture records.
// The cache holds its images weakly, so a store lives as long as the images
// it was built from (a batch's geometry cache holds those) or a renderer
// that uses it, whichever is longer.
#pragma once
#include <CL/opencl.hpp>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "backend/frame.h"
#include "backend/options.h"
#include "image/texture_image.h"

namespace clshade::cl_runtime {

enum class TexelUse { Colour, Height };

struct TexelImageUse {
  std::shared_ptr<const TextureImage> image;
  TexelUse use = TexelUse::Colour;
};

struct TexelStore {
  cl::Buffer levels, texels;           // ClsTexLevel records; srgb8's table, then every level
  std::vector<int> first_level, level_count;  // per entry of the uses, into `levels`
  std::vector<TextureReport> reports;  // per entry of the uses
  std::size_t bytes = 0;               // of both buffers
};

// Builds every pyramid (or height level) of `uses` and uploads them.
// Throws RenderError (over 4 GiB, an OpenCL failure).
std::shared_ptr<const TexelStore> build_texel_store(cl::Context& context, const std::vector<TexelImageUse>& uses,
                                                    TexelFormat format);

class TexelStoreCache {
 public:
  // The store of these uses in this format on `context` (one context per
  // cache), built now unless one built from the same live images is held.
  std::shared_ptr<const TexelStore> get(cl::Context& context, const std::vector<TexelImageUse>& uses,
                                        TexelFormat format);
  TextureSharing counts() const;  // for the batch summary and tests
  std::size_t stores_held() const;

 private:
  struct Entry {
    std::vector<std::weak_ptr<const TextureImage>> images;
    std::vector<const TextureImage*> identity;  // compared only while `images` are all alive
    std::vector<TexelUse> uses;
    TexelFormat format;
    std::shared_ptr<const TexelStore> store;
  };
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
  TextureSharing counts_;
};

}  // namespace clshade::cl_runtime
