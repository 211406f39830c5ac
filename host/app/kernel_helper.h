// A cold start's helper process. PoCL compiles each kernel at its first
// launch, one after another behind one compiler lock per process, and a cold
// first frame spends most of its time there (docs/performance.md, "Cold
// start"). A second process — this executable again, with the same render
// arguments and --kernel-helper — builds the same program and launches the
// frame's last kernels on a clear frame (SceneRenderer::compile_ahead), so
// PoCL's disk cache holds them when the first process gets there: the two
// cores compile at once.
#pragma once
#include <string>
#include <sys/types.h>
#include <vector>

namespace clshade {

// This process's CPU time so far (user + system, all its threads), in ms.
double process_cpu_ms();

class KernelHelper {
 public:
  // Starts /proc/self/exe with `arguments` (argv without argv[0]) and
  // --kernel-helper, its output discarded. A helper that cannot start is
  // only a slower first frame: running() is then false.
  explicit KernelHelper(const std::vector<std::string>& arguments);
  // Stops the helper if it is still running: its work only helps this
  // process's first frame.
  ~KernelHelper();
  KernelHelper(const KernelHelper&) = delete;
  KernelHelper& operator=(const KernelHelper&) = delete;
  bool running() const { return pid_ > 0; }
  // Only with a core to spare: two or more, and tasks waiting for a CPU
  // less than a quarter of the last 10 s (/proc/pressure/cpu; without it,
  // the load average at most cores - 1). CLSHADE_KERNEL_HELPER=0 never
  // starts one, =1 whatever the load.
  static bool worth_starting();

 private:
  pid_t pid_ = -1;
};

}  // namespace clshade
