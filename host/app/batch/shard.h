// Which share of a batch one process renders, so that an array job of an
// existing scheduler (Slurm job arrays, Kubernetes Indexed Jobs) divides a
// manifest without any coordination: shard K of N renders the jobs whose index
// i (in the manifest's job order) has i mod N == K. Round robin keeps the
// shards' loads even when costs drift along the list (an orbit, a sweep of n).
#pragma once
#include <cstddef>
#include <functional>
#include <string>

namespace clshade {

struct Shard {
  int index = 0, count = 1;
  std::string source = "none";  // "--shard", "slurm", "kubernetes" or "none"
  bool owns(std::size_t job) const { return job % std::size_t(count) == std::size_t(index); }
  bool sharded() const { return count > 1; }
};

using EnvLookup = std::function<const char*(const char*)>;

// In order: `--shard K/N` (0 ≤ K < N); SLURM_ARRAY_TASK_ID minus
// SLURM_ARRAY_TASK_MIN (default 0) of SLURM_ARRAY_TASK_COUNT;
// JOB_COMPLETION_INDEX of --shard-count or CLSHADE_SHARD_COUNT; else 0 of 1.
// count_flag: --shard-count (0: not given). Throws InputError when the values
// are malformed, inconsistent or incomplete.
Shard resolve_shard(const std::string& shard_flag, int count_flag, const EnvLookup& env);
Shard resolve_shard(const std::string& shard_flag, int count_flag);  // the process environment

}  // namespace clshade
