#include "app/bench/floors.h"

#include <algorithm>

#include "kernels/clshade_types.h"

namespace clshade {

double shade_flops_per_pixel(const std::string& model, int lights) {
  // Every visible pixel: the pixel's ray against its triangle's plane and
  // the barycentrics (~30), the 8-bit mapping and encoding (~10).
  const double common = 40;
  if (model == "flat") return common;  // the polygon's colour is looked up
  if (model == "gouraud") return common + 45;  // D and Sp blended (30), combined with the material (15)
  // Phong: normal blended and normalised (25), view vector (12), then per
  // light: L and its length (15), N·L (5), R·V or N·H and the power (22),
  // attenuation (8), the sum (12).
  return common + 37 + 62.0 * lights;
}

std::vector<std::pair<std::string, double>> pass_floors(const std::vector<std::string>& passes, const FrameWork& w,
                                                        const cl_runtime::MachineCeiling& c) {
  std::vector<std::pair<std::string, double>> out;
  if (c.copy_gbs <= 0 || c.fma_w8_gflops <= 0) return out;
  const double setup_record = sizeof(ClsSetup), triangle = sizeof(ClsTriangle), f4 = 16;
  auto ms_for_bytes = [&](double bytes) { return bytes / (c.copy_gbs * 1e9) * 1e3; };
  for (const std::string& p : passes) {
    double ms = -1;
    if (p == "transform") ms = ms_for_bytes(w.vertices * 2 * f4);  // position in, clip out
    else if (p == "light_vertices") ms = ms_for_bytes(w.vertices * (2 * f4 + 4 * f4));  // P, N in; D, Sp both sides out
    else if (p == "light_polygons") ms = ms_for_bytes(w.polygons * (2 * f4 + 2 * f4));  // centroid, N in; 2 colours out
    else if (p == "setup")  // triangles and each clip vertex once in; records and tile counts out
      ms = ms_for_bytes(w.triangles * (triangle + setup_record + 4) + w.vertices * f4);
    else if (p == "tile_offsets") ms = ms_for_bytes(w.triangles * 8);  // counts in, offsets out
    else if (p == "raster") ms = ms_for_bytes(w.triangles * setup_record + w.covered * 8);  // records in, each key once
    else if (p == "shade") {
      // the covered pixels' keys read and reset, every pixel's RGBA8 written once
      const double bytes_ms = ms_for_bytes(w.covered * 16 + w.pixels * 4);
      const double flops_ms = w.covered * w.shade_flops_per_pixel / (c.fma_w8_gflops * 1e9) * 1e3;
      ms = std::max(bytes_ms, flops_ms);
    } else if (p == "readback") ms = 0;  // lent, not copied
    else if (p == "image_max") ms = ms_for_bytes(w.pixels * f4);
    else if (p == "map_encode") ms = ms_for_bytes(w.pixels * (f4 + 4));
    if (ms >= 0) out.emplace_back(p, ms);
  }
  return out;
}

}  // namespace clshade
