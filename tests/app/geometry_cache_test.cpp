// The batch's geometry cache (app/batch/geometry_cache.h) and textures: a
// material's texture files are part of the geometry's key (the images and
// the mapping checks depend on them, its constants do not), and every render
// naming a file shares one image while a cached geometry holds it.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "app/batch/geometry_cache.h"
#include "base/errors.h"
#include "scene/loader.h"

using namespace clshade;
using json = nlohmann::json;

namespace {

const std::string kTextures = std::string(CLSHADE_SOURCE_DIR) + "/scenes/textures/";

// One textured object on `mesh`, its material's texture `file`.
Scene textured(const char* mesh, const char* file, double kd = 1) {
  const json j = {{"camera", {{"eye", {0, 0, 5}}, {"target", {0, 0, 0}}}},
                  {"materials", {{"m", {{"kd", kd}, {"texture", {{"file", file}}}}}}},
                  {"objects", {{{"mesh", {{"primitive", mesh}}}, {"material", "m"}}}}};
  return parse_scene(j.dump(), "scene.json", kTextures);
}

}  // namespace

TEST(GeometryCacheTextures, KeyFollowsTextureFilesNotConstants) {
  EXPECT_EQ(geometry_key(textured("plane", "checker.png", 1)), geometry_key(textured("plane", "checker.png", 0.5)));
  EXPECT_NE(geometry_key(textured("plane", "checker.png")), geometry_key(textured("plane", "world.png")));
  Scene a = textured("plane", "checker.png"), b = a;
  b.materials[0].textures[0].colorspace = ColorSpace::Linear;
  EXPECT_NE(geometry_key(a), geometry_key(b));
  b = a;
  b.materials[0].textures[0].coordinates.mapping = UvMapping::Planar;
  EXPECT_NE(geometry_key(a), geometry_key(b));  // the mapping checks depend on it
  b = a;
  b.materials[0].bump = BumpMap{kTextures + "bricks.png"};
  EXPECT_NE(geometry_key(a), geometry_key(b));
}

TEST(GeometryCacheTextures, RendersShareImages) {
  GeometryCache cache;
  const auto plane = cache.get(textured("plane", "checker.png"));
  const auto plane_again = cache.get(textured("plane", "checker.png", 0.25));  // a material sweep
  EXPECT_EQ(plane.get(), plane_again.get());
  EXPECT_EQ(cache.builds(), 1u);
  // Another mesh, the same file: a new geometry, the same image.
  const auto cube = cache.get(textured("cube", "checker.png"));
  EXPECT_EQ(cache.builds(), 2u);
  ASSERT_EQ(plane->images.size(), 1u);
  ASSERT_EQ(cube->images.size(), 1u);
  EXPECT_EQ(plane->images[0].get(), cube->images[0].get());
  EXPECT_EQ(cache.image_reads(), 1u);
  // Another file: read once more.
  const auto world = cache.get(textured("cube", "world.png"));
  EXPECT_EQ(cache.image_reads(), 2u);
  EXPECT_NE(world->images[0].get(), cube->images[0].get());
  EXPECT_EQ(world->images[0]->width, 256);
  EXPECT_EQ(world->images[0]->height, 128);
}

TEST(GeometryCacheTextures, ImagesLiveWhileAGeometryHoldsThem) {
  GeometryCache cache(1);  // keeps one geometry
  std::weak_ptr<const TextureImage> first;
  {
    const auto g = cache.get(textured("plane", "checker.png"));
    first = g->images[0];
  }
  cache.get(textured("cube", "world.png"));  // evicts the plane's geometry, and with it its image
  EXPECT_TRUE(first.expired());
  cache.get(textured("plane", "checker.png"));
  EXPECT_EQ(cache.image_reads(), 3u);
}

TEST(GeometryCacheTextures, AMissingTextureFailsEveryRenderThatNamesIt) {
  GeometryCache cache;
  for (int i = 0; i < 2; ++i) {
    try {
      cache.get(textured("plane", "missing.png", 1 + i));
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("missing.png: no such file"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(cache.builds(), 1u);
}
