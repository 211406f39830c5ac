// Shared by the kernel tests: one OpenCL runtime per test process and the
// probe program (the render kernels plus kernels/probes.cl) built for a scene.
#pragma once
#include <gtest/gtest.h>

#include <CL/opencl.hpp>
#include <random>
#include <string>
#include <vector>

#include "opencl/kernel_source.h"
#include "opencl/program_cache.h"
#include "opencl/runtime.h"
#include "opencl/specialisation.h"
#include "scene/scene.h"

namespace clshade::testing {

inline cl_runtime::Runtime& runtime() {
  static cl_runtime::Runtime rt = cl_runtime::open_runtime();
  return rt;
}

// A scene without objects gets one Phong object, so the program holds what
// a render's would (shade_pixels_x8 included). The probes of both widths
// (probe_*_w1, probe_*_w8: kernels/probes.cl) are always in it.
inline cl::Program probe_program(const Scene& in, const cl_runtime::KernelOptions& options = {},
                                 const std::string& extra_defines = "") {
  Scene scene = in;
  if (scene.objects.empty()) {
    scene.materials.push_back(Material{});
    scene.objects.push_back(Object{});
  }
  auto files = cl_runtime::render_program_files();
  files.push_back("probes.cl");
  const std::string src = cl_runtime::assemble_program(
      extra_defines + cl_runtime::program_defines(cl_runtime::scene_features(scene), options, false), files);
  return cl_runtime::get_program(runtime(), src, cl_runtime::build_options(options));
}

template <class T>
cl::Buffer buffer_of(const std::vector<T>& v, cl_mem_flags flags = CL_MEM_READ_ONLY) {
  std::vector<T> data = v.empty() ? std::vector<T>(1) : v;
  return cl::Buffer(runtime().context, flags | CL_MEM_COPY_HOST_PTR, sizeof(T) * data.size(), data.data());
}

template <class T>
cl::Buffer output_buffer(size_t n) {
  return cl::Buffer(runtime().context, CL_MEM_WRITE_ONLY, sizeof(T) * std::max<size_t>(1, n));
}

template <class T>
std::vector<T> read_back(const cl::Buffer& b, size_t n) {
  std::vector<T> v(n);
  if (n) runtime().queue.enqueueReadBuffer(b, CL_TRUE, 0, sizeof(T) * n, v.data());
  return v;
}

inline void run_1d(cl::Kernel& k, size_t n) {
  const size_t local = 64, global = (n + local - 1) / local * local;
  runtime().queue.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(std::max(global, local)), cl::NDRange(local));
  runtime().queue.finish();
}

}  // namespace clshade::testing
