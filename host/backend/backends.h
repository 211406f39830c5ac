// The two implementations of backend/backend.h, opened by open_backend.
#pragma once
#include <memory>
#include <string>

#include "backend/backend.h"

namespace clshade {

std::unique_ptr<Backend> open_opencl_backend(const std::string& device);
std::unique_ptr<Backend> open_host_backend();
bool opencl_kernels_likely_compiled(const std::string& device, const Scene& scene, const KernelOptions& options,
                                    FrameOutput output);
void note_opencl_kernels_compiled(const std::string& device, const Scene& scene, const KernelOptions& options,
                                  FrameOutput output);

}  // namespace clshade
