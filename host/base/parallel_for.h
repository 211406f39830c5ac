// One loop over [0, n) split into contiguous blocks, one per host thread
// (the host's few loops over millions of independent elements: the mesh
// tool's normals). Each index is visited exactly once, by one thread, so a
// body that writes only its own elements gives the same result on any
// number of threads (tested with CLSHADE_HOST_THREADS=1 and 2). The body
// must not throw.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace clshade {

// Below this many elements a thread costs more than it saves.
inline constexpr size_t kParallelMinimum = 1 << 15;

// CLSHADE_HOST_THREADS (1 to 64) if set, else the hardware's threads.
inline size_t host_threads() {
  if (const char* v = std::getenv("CLSHADE_HOST_THREADS")) {
    const long n = std::strtol(v, nullptr, 10);
    if (n >= 1 && n <= 64) return size_t(n);
  }
  return std::max<size_t>(1, std::min<size_t>(std::thread::hardware_concurrency(), 64));
}

template <class Body>
void parallel_for(size_t n, const Body& body) {
  const size_t threads = n < kParallelMinimum ? 1 : host_threads();
  if (threads == 1) {
    for (size_t i = 0; i < n; ++i) body(i);
    return;
  }
  std::vector<std::thread> pool;
  const size_t block = (n + threads - 1) / threads;
  for (size_t t = 1; t < threads; ++t)
    pool.emplace_back([&body, t, block, n] {
      for (size_t i = t * block, end = std::min(n, (t + 1) * block); i < end; ++i) body(i);
    });
  for (size_t i = 0, end = std::min(n, block); i < end; ++i) body(i);
  for (std::thread& th : pool) th.join();
}

}  // namespace clshade
