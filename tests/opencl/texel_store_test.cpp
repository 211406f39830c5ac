// The device textures shared between renderers (opencl/texel_store.h): one
// backend's renderers of scenes naming the same images in the same texel
// format build their pyramids once; another format or another image builds
// a store of its own; and every frame equals, bit for bit, the frame of a
// renderer that built everything itself (a backend of its own).
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "backend/backend.h"
#include "geometry/scene_geometry.h"
#include "image/texture_image_cache.h"
#include "opencl/runtime.h"
#include "opencl/texel_store.h"
#include "scene/loader.h"

using namespace clshade;
using json = nlohmann::json;

namespace {

const std::string kTextures = std::string(CLSHADE_SOURCE_DIR) + "/scenes/textures/";

// Two spheres: `file` on the left (trilinear), bricks.png's bump map on the
// right, lit from x = light_x.
Scene scene_with(const std::string& file, double light_x) {
  const json j = {
      {"image", {{"width", 64}, {"height", 40}}},
      {"camera", {{"eye", {0, 0, 5}}, {"target", {0, 0, 0}}}},
      {"lights", {{{"type", "point"}, {"position", {light_x, 2, 4}}}}},
      {"materials",
       {{"tex", {{"kd", 0.8}, {"ks", 0.2}, {"texture", {{"file", file}, {"filter", "trilinear"}}}}},
        {"bumpy", {{"kd", 0.8}, {"ks", 0.4}, {"n", 30}, {"bump", {{"file", "bricks.png"}, {"scale", 0.02}}}}}}},
      {"objects",
       {{{"mesh", {{"primitive", "uv_sphere"}, {"segments", 32}, {"rings", 16}}},
         {"material", "tex"},
         {"transform", {{"translate", {-1.1, 0, 0}}}}},
        {{"mesh", {{"primitive", "uv_sphere"}, {"segments", 32}, {"rings", 16}}},
         {"material", "bumpy"},
         {"transform", {{"translate", {1.1, 0, 0}}}}}}}};
  return parse_scene(j.dump(), "scene.json", kTextures);
}

const TextureImage* bricks_of(const SceneGeometry& g) {
  for (const auto& im : g.images)
    if (im->path.find("bricks.png") != std::string::npos) return im.get();
  return nullptr;
}

KernelOptions with_texels(TexelFormat f) {
  KernelOptions o;
  o.texels = f;
  return o;
}

Frame render_on(Backend& backend, const Scene& scene, const SceneGeometry& g, TexelFormat f) {
  return backend.load(scene, g, with_texels(f))->render(FrameOutput::Linear);
}

// The frame of a renderer that shares nothing: a backend of its own.
Frame render_alone(const Scene& scene, TexelFormat f) {
  const SceneGeometry g = build_scene_geometry(scene);
  return render_on(*open_backend("opencl"), scene, g, f);
}

void expect_same_pixels(const Frame& a, const Frame& b, const std::string& what) {
  ASSERT_EQ(a.linear.rgb.size(), b.linear.rgb.size()) << what;
  ASSERT_FALSE(a.linear.rgb.empty()) << what;
  size_t differing = 0;  // bit for bit
  for (size_t k = 0; k < a.linear.rgb.size(); ++k)
    differing += std::memcmp(&a.linear.rgb[k], &b.linear.rgb[k], sizeof(float)) != 0;
  EXPECT_EQ(differing, 0u) << what << ": pixels differ from the unshared render";
}

bool same_pixels(const Frame& a, const Frame& b) {
  return a.linear.rgb.size() == b.linear.rgb.size() &&
         std::memcmp(a.linear.rgb.data(), b.linear.rgb.data(), sizeof(float) * a.linear.rgb.size()) == 0;
}

}  // namespace

TEST(TexelStoreSharing, OneBuildPerImagesAndFormat) {
  const std::unique_ptr<Backend> backend = open_backend("opencl");
  TextureImageCache images;  // as a batch's geometry cache reads them: one image per file
  const Scene checker_a = scene_with("checker.png", -3), checker_b = scene_with("checker.png", 3);
  const Scene world = scene_with("world.png", -3);
  const SceneGeometry g_checker = build_scene_geometry(checker_a, images);
  const SceneGeometry g_world = build_scene_geometry(world, images);
  ASSERT_EQ(bricks_of(g_checker), bricks_of(g_world));  // one image

  const Frame half_a = render_on(*backend, checker_a, g_checker, TexelFormat::Half);
  EXPECT_EQ(backend->texture_sharing().builds, 1u);
  const Frame half_b = render_on(*backend, checker_b, g_checker, TexelFormat::Half);  // another light
  TextureSharing s = backend->texture_sharing();
  EXPECT_EQ(s.builds, 1u);
  EXPECT_EQ(s.reuses, 1u);
  EXPECT_EQ(s.bytes_reused, s.bytes_built);
  // checker.png's 256×256 pyramid in half, bricks.png's level 0 in float, srgb8's table
  EXPECT_GT(s.bytes_built, 256 * 256 * 8 + 128 * 128 * 4 + 1024u);

  const Frame srgb8_a = render_on(*backend, checker_a, g_checker, TexelFormat::Srgb8);
  const Frame float_a = render_on(*backend, checker_a, g_checker, TexelFormat::Float);
  const Frame world_half = render_on(*backend, world, g_world, TexelFormat::Half);  // bricks.png shared, not the store
  const Frame half_again = render_on(*backend, checker_a, g_checker, TexelFormat::Half);
  s = backend->texture_sharing();
  EXPECT_EQ(s.builds, 4u);
  EXPECT_EQ(s.reuses, 2u);

  // What each renderer says it uploaded: the format asked for, the file of its scene.
  // (in the materials' order: "bumpy" before "tex")
  ASSERT_EQ(srgb8_a.textures.size(), 2u);
  EXPECT_EQ(srgb8_a.textures[0].format, "float1");
  EXPECT_EQ(srgb8_a.textures[1].format, "srgb8");
  EXPECT_EQ(float_a.textures[1].format, "float");
  EXPECT_EQ(half_a.textures[1].format, "half");
  ASSERT_EQ(world_half.textures.size(), 2u);
  EXPECT_NE(world_half.textures[1].file.find("world.png"), std::string::npos);
  EXPECT_EQ(world_half.textures[1].height, 128);
  EXPECT_NE(half_again.textures[1].file.find("checker.png"), std::string::npos);

  // Every frame as a renderer that shares nothing draws it.
  expect_same_pixels(half_a, render_alone(checker_a, TexelFormat::Half), "checker, half");
  expect_same_pixels(half_b, render_alone(checker_b, TexelFormat::Half), "checker, half, the other light");
  expect_same_pixels(srgb8_a, render_alone(checker_a, TexelFormat::Srgb8), "checker, srgb8");
  expect_same_pixels(float_a, render_alone(checker_a, TexelFormat::Float), "checker, float");
  expect_same_pixels(world_half, render_alone(world, TexelFormat::Half), "world, half");
  expect_same_pixels(half_again, half_a, "checker, half, reused after other stores");
  // ...and the comparisons could fail: the images, formats and lights do show.
  EXPECT_FALSE(same_pixels(half_a, world_half));
  EXPECT_FALSE(same_pixels(half_a, srgb8_a));
  EXPECT_FALSE(same_pixels(half_a, half_b));
}

// The cache holds its images weakly: a store whose image is gone is dropped
// (and a new image, even read from the same file, gets a store of its own).
TEST(TexelStoreSharing, StoreLivesWhileItsImagesDo) {
  cl_runtime::Runtime rt = cl_runtime::open_runtime();
  cl_runtime::TexelStoreCache cache;
  TextureImageCache images;
  std::weak_ptr<const cl_runtime::TexelStore> first;
  {
    const auto checker = images.get(kTextures + "checker.png", std::nullopt);
    const auto bricks = images.get(kTextures + "bricks.png", std::nullopt);
    const auto a = cache.get(rt.context, {{checker, cl_runtime::TexelUse::Colour}}, TexelFormat::Half);
    // the same image as a height map, or with a second image, is another store
    const auto b = cache.get(rt.context, {{checker, cl_runtime::TexelUse::Height}}, TexelFormat::Half);
    const auto c = cache.get(rt.context,
                             {{checker, cl_runtime::TexelUse::Colour}, {bricks, cl_runtime::TexelUse::Colour}},
                             TexelFormat::Half);
    EXPECT_NE(a.get(), b.get());
    EXPECT_NE(a.get(), c.get());
    EXPECT_EQ(a->level_count[0], 9);  // 256×256 down to 1×1
    EXPECT_EQ(b->level_count[0], 1);
    EXPECT_EQ(c->first_level[1], 9);
    EXPECT_EQ(cache.get(rt.context, {{checker, cl_runtime::TexelUse::Colour}}, TexelFormat::Half).get(), a.get());
    EXPECT_EQ(cache.counts().builds, 3u);
    EXPECT_EQ(cache.counts().reuses, 1u);
    first = a;
  }
  // checker.png and bricks.png are no longer held: read again, they are new images
  const auto checker = images.get(kTextures + "checker.png", std::nullopt);
  EXPECT_EQ(images.reads(), 3u);
  cache.get(rt.context, {{checker, cl_runtime::TexelUse::Colour}}, TexelFormat::Half);
  EXPECT_EQ(cache.counts().builds, 4u);
  EXPECT_EQ(cache.stores_held(), 1u);
  EXPECT_TRUE(first.expired());
}
