#pragma once
// The campaign runner: stores the campaign, runs its stages in order (each may use the
// outcomes of the earlier ones) and writes every verdict through the ResultSink as it goes.

#include <atomic>
#include <cstdint>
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
  PointFlier* flier = nullptr;    ///< flies hil points on the rig (may be null)
};

/// Outcome of a run.
struct RunResult {
  std::int64_t campaign_id = 0;            ///< stored campaign id
  CampaignStatus status = CampaignStatus::kCompleted;  ///< final status
  bool resumed = false;                    ///< an earlier run was continued
  std::vector<StageOutcome> stages;        ///< one per stage run (fewer when stopped)
};

/// Runs `campaign` with its built `methods` (BuildMethods) into `sink`. Throws what the sink
/// throws; a method's exception marks the stage and campaign failed in the store, then rethrows.
RunResult RunCampaign(const CampaignSpec& campaign, const std::vector<MethodPtr>& methods,
                      ResultSink& sink, const RunOptions& options);

}  // namespace clearance
