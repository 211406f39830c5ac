// The bench's per-pass floors (host/app/bench/floors.h): bytes at the
// measured bandwidth, shade's FLOPs at the FMA peak when longer.
#include <gtest/gtest.h>

#include "app/bench/floors.h"
#include "kernels/clshade_types.h"

using namespace clshade;

namespace {

double floor_of(const std::vector<std::pair<std::string, double>>& f, const std::string& name) {
  for (const auto& [n, ms] : f)
    if (n == name) return ms;
  return -1;
}

}  // namespace

TEST(BenchFloors, BytesAtTheBandwidthAndShadeAtTheSlowerOfBytesAndFlops) {
  FrameWork w;
  w.vertices = 1000;
  w.triangles = 2000;
  w.polygons = 1500;
  w.pixels = 1e6;
  w.covered = 1e5;
  w.shade_flops_per_pixel = 100;
  cl_runtime::MachineCeiling c;
  c.copy_gbs = 10;  // 10 bytes per ns: a byte is 1e-7 ms
  c.fma_w8_gflops = 1;
  const auto f = pass_floors({"transform", "light_polygons", "raster", "shade", "readback", "shadow_count"}, w, c);
  EXPECT_DOUBLE_EQ(floor_of(f, "transform"), 1000 * 32 * 1e-7);
  EXPECT_DOUBLE_EQ(floor_of(f, "light_polygons"), 1500 * 64 * 1e-7);
  EXPECT_DOUBLE_EQ(floor_of(f, "raster"), (2000.0 * sizeof(ClsSetup) + 1e5 * 8) * 1e-7);
  EXPECT_DOUBLE_EQ(floor_of(f, "shade"), 1e5 * 100 / 1e9 * 1e3);  // 10 ms of FLOPs > 0.56 ms of bytes
  EXPECT_EQ(floor_of(f, "readback"), 0);
  EXPECT_EQ(floor_of(f, "shadow_count"), -1) << "no floor is stated for it";
  c.fma_w8_gflops = 1000;  // now the bytes are the longer
  EXPECT_DOUBLE_EQ(floor_of(pass_floors({"shade"}, w, c), "shade"), (1e5 * 16 + 1e6 * 4) * 1e-7);
  EXPECT_TRUE(pass_floors({"shade"}, w, cl_runtime::MachineCeiling{}).empty()) << "no ceiling, no floors";
}

TEST(BenchFloors, ShadingFlopsGrowWithTheModelAndTheLights) {
  EXPECT_LT(shade_flops_per_pixel("flat", 4), shade_flops_per_pixel("gouraud", 4));
  EXPECT_LT(shade_flops_per_pixel("gouraud", 1), shade_flops_per_pixel("phong", 1));
  EXPECT_DOUBLE_EQ(shade_flops_per_pixel("phong", 4) - shade_flops_per_pixel("phong", 1), 3 * 62.0);
  EXPECT_EQ(shade_flops_per_pixel("flat", 1), shade_flops_per_pixel("flat", 16));
}
