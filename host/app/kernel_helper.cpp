#include "app/kernel_helper.h"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sched.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

extern char** environ;

namespace clshade {

double process_cpu_ms() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

bool KernelHelper::worth_starting() {
  const char* env = std::getenv("CLSHADE_KERNEL_HELPER");
  if (env && std::strcmp(env, "0") == 0) return false;
  cpu_set_t cpus;
  if (sched_getaffinity(0, sizeof cpus, &cpus) != 0) return false;
  const int cores = CPU_COUNT(&cpus);
  if (env && std::strcmp(env, "1") == 0) return cores >= 2;
  // A core to spare: on a busy machine the helper only takes time from this
  // process (measured: the armadillo's cold first frame 9.2 s instead of 6.9
  // at load 10 on two cores). Busy means tasks waited for a CPU in more than
  // a quarter of the last 10 s (Linux's pressure stall information: unlike
  // the load average, it stays low while this process and its helper keep
  // two cores busy, so a series of cold renders keeps its helpers), else a
  // load average above cores - 1 where the kernel has no PSI.
  if (cores < 2) return false;
  if (std::FILE* f = std::fopen("/proc/pressure/cpu", "r")) {
    double some_avg10 = 100;
    const int got = std::fscanf(f, "some avg10=%lf", &some_avg10);
    std::fclose(f);
    if (got == 1) return some_avg10 < 25;
  }
  double load = 0;
  return getloadavg(&load, 1) == 1 && load <= cores - 1;
}

KernelHelper::KernelHelper(const std::vector<std::string>& arguments) {
  std::vector<std::string> args{"/proc/self/exe"};
  args.insert(args.end(), arguments.begin(), arguments.end());
  args.push_back("--kernel-helper");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  if (posix_spawn_file_actions_init(&files) != 0) return;
  for (int fd = 0; fd <= 2; ++fd) posix_spawn_file_actions_addopen(&files, fd, "/dev/null", fd == 0 ? O_RDONLY : O_WRONLY, 0);
  pid_t pid = -1;
  if (posix_spawn(&pid, "/proc/self/exe", &files, nullptr, argv.data(), environ) == 0) pid_ = pid;
  posix_spawn_file_actions_destroy(&files);
}

KernelHelper::~KernelHelper() {
  if (pid_ <= 0) return;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == 0) {
    kill(pid_, SIGTERM);
    waitpid(pid_, &status, 0);
  }
}

}  // namespace clshade
