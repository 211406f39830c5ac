// Shadow words of more than 32 lights (SPEC §7; docs/shadows.md): a buffer of
// n per-pixel (or per-layer-slot) shadow words holds, with 33-64 shadowed
// lights, a second plane of n words for bits 32-63, CLS_SHADOW_PLANE(n) words
// after the first (kernels/clshade_types.h). Shade and layer_composite read
// both planes from the one buffer; the writers (shadow_count, shadow_raycast
// and their layer twins, unchanged kernels) are handed the second plane as a
// sub-buffer of its own, with the bit's plane-local number.
#pragma once
#include <CL/opencl.hpp>

#include <cstddef>
#include <cstdint>

#include "base/errors.h"
#include "kernels/clshade_types.h"

namespace clshade::cl_runtime {

// Words in a buffer of n shadow words per plane with `words` planes (1 or 2).
inline size_t shadow_buffer_words(size_t n, int words) { return words > 1 ? CLS_SHADOW_PLANE(n) + n : n; }

// The second plane of such a buffer, as a buffer of its own.
inline cl::Buffer shadow_high_plane(cl::Buffer buffer, size_t n) {  // a handle: createSubBuffer is not const
  const cl_buffer_region region{sizeof(cl_uint) * CLS_SHADOW_PLANE(n), sizeof(cl_uint) * n};
  const cl::Device device = cl::Context(buffer.getInfo<CL_MEM_CONTEXT>()).getInfo<CL_CONTEXT_DEVICES>().front();
  const cl_uint align_bits = device.getInfo<CL_DEVICE_MEM_BASE_ADDR_ALIGN>();
  if (region.origin % (align_bits / 8) != 0)  // 4096 bytes per 1024 words: every known device aligns less
    throw RenderError("the device's sub-buffer alignment (" + std::to_string(align_bits / 8) +
                      " bytes) does not divide the second shadow plane's offset; at most 32 shadowed lights here");
  cl_int err = CL_SUCCESS;
  cl::Buffer plane = buffer.createSubBuffer(CL_MEM_READ_WRITE, CL_BUFFER_CREATE_TYPE_REGION, &region, &err);
  if (err != CL_SUCCESS) throw RenderError("could not create the second shadow plane (OpenCL error " + std::to_string(err) + ")");
  return plane;
}

}  // namespace clshade::cl_runtime
