// The per-frame fixed costs (docs/performance.md, "Fixed costs per frame"):
// raster's tile record (kernels/raster.cl) and the skips it allows in shade
// and the clear, the 8-bit output lent to the frame instead of copied
// (passes/readback.h), and the machine ceiling the bench's floors divide by
// (opencl/machine_probe.h).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "geometry/scene_geometry.h"
#include "kernels/clshade_types.h"
#include "opencl/machine_probe.h"
#include "opencl/renderer.h"
#include "scene/loader.h"
#include "support/kernel_harness.h"

using namespace clshade;

namespace {

Scene small_scene(const std::string& name, int width = 200, int height = 120) {
  Scene s = load_scene_file(std::string(CLSHADE_SOURCE_DIR) + "/scenes/" + name);
  s.image.width = width;
  s.image.height = height;
  return s;
}

size_t tile_of(const Scene& s, int tile, size_t p) {
  const int i = int(p % size_t(s.image.width)), j = int(p / size_t(s.image.width));
  return size_t(CLS_TILE_INDEX(s.image.width, tile, i / tile, j / tile));
}

}  // namespace

TEST(TileRecord, EveryTileThatShowsSomethingIsMarkedAndEmptyOnesAreNot) {
  for (const char* file : {"default.json", "shading_models.json", "camera_orthographic.json"})
    for (int tile : {8, 16, 32}) {
      const Scene scene = small_scene(file, 203, 117);  // not a multiple of any tile
      const SceneGeometry geometry = build_scene_geometry(scene);
      KernelOptions o;
      o.keep_visibility = true;
      o.tile = tile;
      OpenCLRenderer r(clshade::testing::runtime(), scene, geometry, o);
      r.render(FrameOutput::Rgba8);
      const std::vector<uint64_t> vis = r.visibility();
      const std::vector<bool> drawn = r.drawn_tiles();
      ASSERT_EQ(drawn.size(), size_t(CLS_TILES_X(203, tile) * CLS_TILES_X(117, tile)));
      std::vector<bool> shows(drawn.size(), false);
      for (size_t p = 0; p < vis.size(); ++p)
        if (vis[p] != CLS_BACKGROUND_KEY) shows[tile_of(scene, tile, p)] = true;
      size_t marked = 0, showing = 0;
      for (size_t t = 0; t < drawn.size(); ++t) {
        EXPECT_TRUE(drawn[t] || !shows[t]) << file << " tile " << tile << ": tile " << t << " shows a surface, unmarked";
        marked += drawn[t];
        showing += shows[t];
      }
      // marked per triangle-tile pair: a few tiles a bounding box reaches show only background
      EXPECT_GE(marked, showing) << file;
      if (tile <= 16) EXPECT_LT(marked, drawn.size()) << file << " tile " << tile << ": tiles without a pair";
    }
}

TEST(TileRecord, SkippingUnmarkedTilesChangesNoByteInAnyFrame) {
  for (const char* file : {"default.json", "shading_models.json", "mapping_scale_image.json", "shadows_chapter.json"}) {
    const Scene scene = small_scene(file);
    const SceneGeometry geometry = build_scene_geometry(scene);
    KernelOptions skipping, shading_all;
    shading_all.skip_background = false;  // every group of 8 shaded, no tile skipped
    OpenCLRenderer a(clshade::testing::runtime(), scene, geometry, skipping);
    OpenCLRenderer b(clshade::testing::runtime(), scene, geometry, shading_all);
    const Frame expected = b.render(FrameOutput::Rgba8);
    const Frame expected_linear = b.render(FrameOutput::Linear);
    for (int frame = 0; frame < 3; ++frame) {  // the stamps advance; the keys shade reset stay background
      EXPECT_TRUE(a.render(FrameOutput::Rgba8).rgba8 == expected.rgba8) << file << " frame " << frame;
      EXPECT_EQ(a.render(FrameOutput::Linear).linear.rgb, expected_linear.linear.rgb) << file << " frame " << frame;
    }
  }
}

TEST(TileRecord, OnePixelPerWorkItemSkipsTheSameTiles) {
  const Scene scene = small_scene("default.json", 203, 117);
  const SceneGeometry geometry = build_scene_geometry(scene);
  KernelOptions o;
  o.simd = false;
  o.keep_visibility = true;
  OpenCLRenderer r(clshade::testing::runtime(), scene, geometry, o);
  const Frame first = r.render(FrameOutput::Rgba8);
  const std::vector<bool> drawn = r.drawn_tiles();
  const std::vector<uint64_t> vis = r.visibility();
  const uint8_t* bg = nullptr;  // every background pixel has the same bytes
  for (size_t p = 0; p < vis.size(); ++p) {
    if (vis[p] != CLS_BACKGROUND_KEY) continue;
    if (!bg) bg = first.rgba8.data() + 4 * p;
    for (int c = 0; c < 4; ++c) ASSERT_EQ(first.rgba8[4 * p + c], bg[c]) << "pixel " << p;
  }
  ASSERT_TRUE(bg);
  size_t unmarked = 0;
  for (bool d : drawn) unmarked += !d;
  EXPECT_GT(unmarked, 0u);
  for (int frame = 0; frame < 2; ++frame) EXPECT_TRUE(r.render(FrameOutput::Rgba8).rgba8 == first.rgba8);
}

TEST(TileRecord, KeptKeysAndCoverageCountsAreTheSameEveryFrame) {
  const Scene scene = small_scene("shading_models.json");
  const SceneGeometry geometry = build_scene_geometry(scene);
  for (bool counting : {false, true}) {
    KernelOptions o;
    o.keep_visibility = !counting;
    o.coverage_count = counting;  // counts would add up where the clear missed a tile
    OpenCLRenderer r(clshade::testing::runtime(), scene, geometry, o);
    r.render(FrameOutput::Linear);
    const std::vector<uint64_t> first = r.visibility();
    size_t drawn = 0;
    for (uint64_t k : first) drawn += counting ? k != 0 : k != CLS_BACKGROUND_KEY;
    EXPECT_GT(drawn, first.size() / 20);
    for (int frame = 0; frame < 3; ++frame) {
      r.render(FrameOutput::Linear);
      EXPECT_EQ(r.visibility(), first) << (counting ? "coverage" : "keys") << ", frame " << frame + 2;
    }
  }
}

TEST(Readback, EightBitFramesLendTheBufferShadeWroteAndGiveItBack) {
  const Scene scene = small_scene("default.json");
  const SceneGeometry geometry = build_scene_geometry(scene);
  auto r = std::make_unique<OpenCLRenderer>(clshade::testing::runtime(), scene, geometry);
  Frame a = r->render(FrameOutput::Rgba8);
  Frame b = r->render(FrameOutput::Rgba8);
  ASSERT_EQ(a.rgba8.size(), size_t(4 * 200 * 120));
  EXPECT_NE(a.rgba8.data(), b.rgba8.data()) << "a frame still held is not drawn over";
  EXPECT_TRUE(a.rgba8 == b.rgba8);
  const std::vector<uint8_t> copy(a.rgba8.begin(), a.rgba8.end());
  const uint8_t* a_bytes = a.rgba8.data();
  a = Frame{};  // given back: the frame after next draws into it (the next one into the buffer made ready)
  Frame c = r->render(FrameOutput::Rgba8);
  EXPECT_NE(c.rgba8.data(), b.rgba8.data());
  const Frame d = r->render(FrameOutput::Rgba8);
  EXPECT_EQ(d.rgba8.data(), a_bytes) << "the returned buffer is drawn into again, not a new one";
  EXPECT_TRUE(std::equal(copy.begin(), copy.end(), d.rgba8.begin()));
  EXPECT_TRUE(std::equal(copy.begin(), copy.end(), c.rgba8.begin()));
  const Frame shared = c;  // copies share the bytes
  EXPECT_EQ(shared.rgba8.data(), c.rgba8.data());
  r.reset();  // the frames outlive their renderer
  EXPECT_TRUE(std::equal(copy.begin(), copy.end(), shared.rgba8.begin()));
  EXPECT_TRUE(std::equal(copy.begin(), copy.end(), b.rgba8.begin()));
}

TEST(MachineCeiling, MeasuresFiniteFiguresWithinWhatTwoCoresCanDo) {
  const cl_runtime::MachineCeiling m = cl_runtime::measure_machine_ceiling(clshade::testing::runtime(), 1);
  for (double v : {m.fma_w8_gflops, m.fma_w16_gflops, m.copy_gbs, m.fill_gbs}) EXPECT_TRUE(std::isfinite(v));
  // above what a broken timer or a folded loop would give, below any CPU's
  EXPECT_GT(m.fma_w8_gflops, 1.0);
  EXPECT_LT(m.fma_w16_gflops, 1e5);
  EXPECT_GT(m.copy_gbs, 0.2);
  EXPECT_LT(m.copy_gbs, 1e4);
  EXPECT_GT(m.fill_gbs, 0.2);
  EXPECT_NE(m.method.find("machine_probe.cl"), std::string::npos);
}
