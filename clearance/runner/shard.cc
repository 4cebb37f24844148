#include "clearance/runner/shard.h"

#include <cerrno>
#include <cstdlib>

#include "clearance/util/error.h"

namespace clearance {

std::pair<std::int64_t, std::int64_t> ShardSpec::Range(std::int64_t total) const {
  if (!active()) return {0, total};
  // floor(total * i / N) without overflow: total = q N + r, so it is q i + floor(r i / N).
  const std::int64_t q = total / count, r = total % count;
  const auto cut = [&](int i) { return q * i + r * i / count; };
  return {cut(index), cut(index + 1)};
}

std::string ShardSpec::Describe() const {
  return active() ? std::to_string(index) + "/" + std::to_string(count) : std::string();
}

namespace {

// A whole decimal integer, or nullopt-like failure via ok=false.
long long ParseInteger(const std::string& s, bool* ok) {
  *ok = false;
  if (s.empty()) return 0;
  std::size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0;
  if (i == s.size()) return 0;
  for (std::size_t k = i; k < s.size(); ++k)
    if (s[k] < '0' || s[k] > '9') return 0;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), nullptr, 10);
  if (errno == ERANGE) return 0;
  *ok = true;
  return v;
}

constexpr long long kMaxShards = 1000000;

}  // namespace

ShardSpec ParseShard(const std::string& text, const std::function<const char*(const char*)>& env) {
  const auto fail = [&](const std::string& why) {
    return InputError("", 0, 0, "--shard", "'" + text + "': " + why);
  };
  long long i = 0, n = 0;
  if (text == "slurm") {
    const auto var = [&](const char* name) {
      const char* v = env(name);
      if (v == nullptr) throw fail(std::string(name) + " is not set (run it as a task of a Slurm job array)");
      bool ok = false;
      const long long x = ParseInteger(v, &ok);
      if (!ok) throw fail(std::string(name) + "='" + v + "' is not an integer");
      return x;
    };
    const long long id = var("SLURM_ARRAY_TASK_ID"), lo = var("SLURM_ARRAY_TASK_MIN");
    const long long hi = var("SLURM_ARRAY_TASK_MAX"), count = var("SLURM_ARRAY_TASK_COUNT");
    if (hi - lo + 1 != count)
      throw fail("the job array " + std::to_string(lo) + "-" + std::to_string(hi) + " has " + std::to_string(count) +
                 " tasks; shards need a contiguous array without a step (e.g. --array=0-" + std::to_string(count - 1) + ")");
    i = id - lo;
    n = count;
  } else {
    const auto slash = text.find('/');
    bool ok_i = false, ok_n = false;
    if (slash != std::string::npos) {
      i = ParseInteger(text.substr(0, slash), &ok_i);
      n = ParseInteger(text.substr(slash + 1), &ok_n);
    }
    if (!ok_i || !ok_n) throw fail("expected I/N (shard I of N, 0 <= I < N) or 'slurm'");
  }
  if (n < 1) throw fail("the shard count N must be at least 1");
  if (n > kMaxShards) throw fail("the shard count N must be at most " + std::to_string(kMaxShards));
  if (i < 0 || i >= n) throw fail("the shard index must satisfy 0 <= I < N = " + std::to_string(n));
  return ShardSpec{static_cast<int>(i), static_cast<int>(n)};
}

}  // namespace clearance
