#include "sweep/shard.h"

#include <cstdlib>
#include <string>

namespace vs {

namespace {
bool to_int(const char* s, long* out) {
  if (!s || !*s) return false;
  char* end = nullptr;
  *out = std::strtol(s, &end, 10);
  return end && *end == '\0';
}
}  // namespace

bool parse_shard(const std::string& text, Shard* out, std::string* error) {
  long k = 0, n = 0;
  if (text == "slurm") {
    long id, lo, hi, count;
    if (!to_int(std::getenv("SLURM_ARRAY_TASK_ID"), &id)) {
      *error = "--shard slurm: SLURM_ARRAY_TASK_ID is not set (not inside a Slurm job array?)";
      return false;
    }
    if (to_int(std::getenv("SLURM_ARRAY_TASK_MIN"), &lo) &&
        to_int(std::getenv("SLURM_ARRAY_TASK_MAX"), &hi)) {
      k = id - lo + 1;
      n = hi - lo + 1;
    } else if (to_int(std::getenv("SLURM_ARRAY_TASK_COUNT"), &count)) {
      k = id + 1;  // arrays given as 0-(count-1)
      n = count;
    } else {
      *error = "--shard slurm: need SLURM_ARRAY_TASK_MIN/MAX or SLURM_ARRAY_TASK_COUNT";
      return false;
    }
  } else {
    const auto slash = text.find('/');
    if (slash == std::string::npos || !to_int(text.substr(0, slash).c_str(), &k) ||
        !to_int(text.substr(slash + 1).c_str(), &n)) {
      *error = "--shard '" + text + "': expected K/N (e.g. 2/8) or 'slurm'";
      return false;
    }
  }
  if (n < 1 || k < 1 || k > n || n > 1000000) {
    *error = "--shard: need 1 <= K <= N (got K=" + std::to_string(k) + ", N=" + std::to_string(n) + ")";
    return false;
  }
  out->index = static_cast<int>(k);
  out->count = static_cast<int>(n);
  return true;
}

}  // namespace vs
