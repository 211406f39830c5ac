// One OpenCL backend per test process (backend/backend.h), opened on first use.
#pragma once
#include <memory>
#include "backend/backend.h"

namespace clshade::testing {

inline Backend& opencl_backend() {
  static const std::unique_ptr<Backend> backend = open_backend("opencl");
  return *backend;
}

}  // namespace clshade::testing
