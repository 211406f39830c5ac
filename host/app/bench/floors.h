// Each pass's floor: the least time the machine could take for the pass's
// work — the bytes it must move at the measured bandwidth, or for shade the
// FLOPs of the equation at the measured FMA peak when that is longer. How
// the bytes and FLOPs are counted: docs/performance.md, "Fixed costs per
// frame".
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "opencl/machine_probe.h"

namespace clshade {

// What one frame of a bench case must do, counted from its scene.
struct FrameWork {
  double vertices = 0, triangles = 0, polygons = 0;
  double pixels = 0, covered = 0;   // all pixels; those some triangle covers (the bench's overdraw count)
  double shade_flops_per_pixel = 0;  // per covered pixel, for the scene's models and lights (shade_flops_per_pixel)
};

// FLOPs of one covered pixel's shading by `model` ("flat", "gouraud",
// "phong") with `lights` lights, from counting the equation's operations.
double shade_flops_per_pixel(const std::string& model, int lights);

// (pass, floor ms) for every pass of `passes` that has a stated floor; the
// others (shadow passes, layers, texture work) are left out.
std::vector<std::pair<std::string, double>> pass_floors(const std::vector<std::string>& passes, const FrameWork& work,
                                                        const cl_runtime::MachineCeiling& ceiling);

}  // namespace clshade
