#pragma once
// The campaign runner: stores the campaign, runs its stages in order (each may use the
// outcomes of the earlier ones) and writes every verdict through the ResultSink as it goes.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "clearance/campaign/campaign.h"
#include "clearance/runner/method.h"

namespace clearance {

/// Options of one run. Plain data.
struct RunOptions {
  int jobs = 1;                   ///< worker threads (>= 1); results do not depend on it
  bool resume = false;            ///< continue the newest stored run of the same campaign text
  const std::atomic<bool>* stop = nullptr;  ///< set asynchronously (Ctrl-C) to stop cleanly
  ProgressFn progress;            ///< progress callback (may be empty)
  std::vector<RigStation> stations;  ///< the rig stations that fly hil points (empty: no rig)
  ShardSpec shard;                ///< run only this shard's share (docs/cluster.md); inactive = all
  /// `clearance merge`: instead of running a kSplit or kWhole stage, import(stage index, stored
  /// stage id) copies the shards' results into the sink (a whole stage's final status, summary
  /// and flags included), then the stage's outcome is Method::Summarize. kAfterMerge stages are
  /// skipped (a later --resume runs them) and the campaign is stored interrupted if there are any.
  std::function<void(int, std::int64_t)> import;
};

/// Outcome of a run.
struct RunResult {
  std::int64_t campaign_id = 0;            ///< stored campaign id
  CampaignStatus status = CampaignStatus::kCompleted;  ///< final status
  bool resumed = false;                    ///< an earlier run was continued
  std::vector<StageOutcome> stages;        ///< one per stage run (fewer when stopped)
  /// Shard runs: the stages that are not this shard's work (another shard's whole stage, or one
  /// that runs after the merge), by name.
  std::vector<std::string> skipped;
};

/// Which shards work on a stage: every one (kSplit), `owner` only (kWhole) or none before the
/// merge (kAfterMerge).
struct StageShardPlan {
  ShardRole role = ShardRole::kWhole;
  int owner = 0;  ///< kWhole: the shard that runs it
  bool RunsIn(const ShardSpec& s) const { return role == ShardRole::kSplit || (role == ShardRole::kWhole && owner == s.index); }
};
/// The plan of every stage for `count` shards (WholeStageOwner round robin over kWhole stages).
std::vector<StageShardPlan> PlanShards(const std::vector<MethodPtr>& methods, int count);

/// Runs `campaign` with its built `methods` (BuildMethods) into `sink`. A resumed campaign takes
/// the outcome of a stage stored completed from the store (Method::Summarize) and runs the
/// others. A shard run (options.shard) runs the kSplit stages on its index share, the kWhole
/// stages WholeStageOwner gives it, and skips the rest. Throws what the sink throws; a method's
/// exception marks the stage and campaign failed in the store, then rethrows. Throws InputError
/// when --resume finds the campaign stored as another shard than options.shard.
RunResult RunCampaign(const CampaignSpec& campaign, const std::vector<MethodPtr>& methods,
                      ResultSink& sink, const RunOptions& options);

}  // namespace clearance
