#include "app/batch/shard.h"

#include <cstdlib>
#include <fmt/format.h>

#include "base/errors.h"

namespace clshade {
namespace {

// A whole non-negative decimal number, or -1.
long parse_count(const std::string& s) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stol(s);
}

long env_number(const EnvLookup& env, const char* name, bool required) {
  const char* v = env(name);
  if (!v) {
    if (required) throw InputError(name, "", "not set");
    return -1;
  }
  const long n = parse_count(v);
  if (n < 0) throw InputError(name, "", fmt::format("\"{}\" is not a non-negative integer", v));
  return n;
}

Shard checked(long index, long count, const std::string& source, const std::string& what) {
  if (count < 1) throw InputError(what, "", "the shard count must be at least 1");
  if (index >= count)
    throw InputError(what, "", fmt::format("shard index {} is not below the shard count {} (indices are 0 … {})",
                                           index, count, count - 1));
  return Shard{int(index), int(count), source};
}

Shard from_flag(const std::string& flag) {
  const auto slash = flag.find('/');
  const long k = slash == std::string::npos ? -1 : parse_count(flag.substr(0, slash));
  const long n = slash == std::string::npos ? -1 : parse_count(flag.substr(slash + 1));
  if (k < 0 || n < 0) throw InputError("--shard", "", fmt::format("\"{}\" is not K/N (e.g. 0/4)", flag));
  return checked(k, n, "--shard", "--shard");
}

Shard from_slurm(const EnvLookup& env, int count_flag) {
  if (const char* step = env("SLURM_ARRAY_TASK_STEP"); step && std::string(step) != "1")
    throw InputError("SLURM_ARRAY_TASK_STEP", "", "the array must have step 1 (e.g. --array=0-7)");
  const long id = env_number(env, "SLURM_ARRAY_TASK_ID", true);
  const long min = std::max(0L, env_number(env, "SLURM_ARRAY_TASK_MIN", false));
  const long count = count_flag ? count_flag : env_number(env, "SLURM_ARRAY_TASK_COUNT", true);
  if (id < min) throw InputError("SLURM_ARRAY_TASK_ID", "", "below SLURM_ARRAY_TASK_MIN");
  return checked(id - min, count, "slurm", "SLURM_ARRAY_TASK_ID");
}

Shard from_kubernetes(const EnvLookup& env, int count_flag) {
  const long index = env_number(env, "JOB_COMPLETION_INDEX", true);
  long count = count_flag;
  if (!count) {
    if (!env("CLSHADE_SHARD_COUNT"))
      throw InputError("JOB_COMPLETION_INDEX", "",
                       "set, but the number of shards is not: give --shard-count N or CLSHADE_SHARD_COUNT=N "
                       "(the Job's completions)");
    count = env_number(env, "CLSHADE_SHARD_COUNT", true);
  }
  return checked(index, count, "kubernetes", "JOB_COMPLETION_INDEX");
}

}  // namespace

Shard resolve_shard(const std::string& shard_flag, int count_flag, const EnvLookup& env) {
  if (!shard_flag.empty()) {
    if (count_flag) throw InputError("--shard-count", "", "--shard K/N already gives the count");
    return from_flag(shard_flag);
  }
  if (env("SLURM_ARRAY_TASK_ID")) return from_slurm(env, count_flag);
  if (env("JOB_COMPLETION_INDEX")) return from_kubernetes(env, count_flag);
  if (count_flag) throw InputError("--shard-count", "", "given, but no shard index (--shard, SLURM_ARRAY_TASK_ID "
                                   "or JOB_COMPLETION_INDEX)");
  return Shard{};
}

Shard resolve_shard(const std::string& shard_flag, int count_flag) {
  return resolve_shard(shard_flag, count_flag, [](const char* name) { return std::getenv(name); });
}

}  // namespace clshade
