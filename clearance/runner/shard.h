#pragma once
// Cluster shards of a campaign (docs/cluster.md): `clearance run --shard I/N` runs share I of N,
// each shard into its own database, and `clearance merge` joins the shards into the database a
// single run would have written.

#include <cstdint>
#include <functional>
#include <string>
#include <utility>

namespace clearance {

/// Which shard this run is. count == 0: not sharded (the whole campaign).
struct ShardSpec {
  int index = 0;  ///< I, 0 <= I < count
  int count = 0;  ///< N (0 = whole campaign)
  bool active() const { return count > 0; }
  /// This shard's half-open share [lo, hi) of `total` indexed items: contiguous blocks,
  /// floor(total*I/N) .. floor(total*(I+1)/N), so the N shares tile [0, total) exactly.
  std::pair<std::int64_t, std::int64_t> Range(std::int64_t total) const;
  /// "I/N", or "" when not sharded.
  std::string Describe() const;
};

/// How a stage's work divides over shards (Method::shard_role).
enum class ShardRole {
  kSplit,       ///< by index range: every shard evaluates its share (grid nodes, random samples)
  kWhole,       ///< one shard runs the whole stage (WholeStageOwner); the others skip it
  kAfterMerge,  ///< runs after the merge, in one process (it reads earlier stages or flies the rig)
};

/// Parses `--shard`: "I/N" with 0 <= I < N, or "slurm" (SLURM_ARRAY_TASK_ID minus
/// SLURM_ARRAY_TASK_MIN, of SLURM_ARRAY_TASK_COUNT tasks; the array must be a contiguous range
/// without a step). `env` looks up an environment variable (nullptr when unset). Throws
/// InputError naming --shard and what was expected.
ShardSpec ParseShard(const std::string& text, const std::function<const char*(const char*)>& env);

/// The shard that runs whole-stage number `whole_ordinal` (0 for the campaign's first kWhole
/// stage, 1 for the second, ...): round robin, so unsplittable stages run side by side.
inline int WholeStageOwner(int whole_ordinal, int count) { return count > 0 ? whole_ordinal % count : 0; }

}  // namespace clearance
