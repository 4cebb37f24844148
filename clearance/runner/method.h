#pragma once
// A clearance method stage and what it sees while it runs.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "clearance/campaign/campaign.h"
#include "clearance/runner/evaluator.h"
#include "clearance/runner/hil.h"
#include "clearance/runner/shard.h"
#include "clearance/results/result_sink.h"

namespace clearance {

/// What a finished stage hands to later stages and to the campaign summary.
struct StageOutcome {
  std::string name;                      ///< stage name
  MethodKind kind = MethodKind::kNominal;  ///< method family
  std::int64_t stage_id = 0;             ///< stored stage id
  std::vector<SampleRecord> worst_cases; ///< failing points, lowest margin first (may be empty)
  std::string summary_json = "{}";       ///< the stage summary (JSON object text)
  std::int64_t evaluations = 0;          ///< model/rig evaluations made (this run + resumed)
  StageStatus status = StageStatus::kCompleted;  ///< final status
  /// Per-criterion regression view: name -> pass flag of the stage (all points judged pass).
  CriteriaPass criteria_pass;
};

/// Receives progress: evaluations done and expected in the current stage.
using ProgressFn = std::function<void(const std::string& stage, std::int64_t done, std::int64_t total)>;

/// Everything a running stage may use.
struct StageContext {
  const CampaignSpec& campaign;           ///< the campaign
  const StageSpec& stage;                 ///< this stage's spec
  int stage_index = 0;                    ///< position in the campaign
  ResultSink& sink;                       ///< where results go (batched)
  std::int64_t campaign_id = 0;           ///< stored campaign id
  std::int64_t stage_id = 0;              ///< stored stage id
  const Evaluator& evaluator;             ///< the model evaluator
  std::vector<RigStation> stations;       ///< the rig stations (hil stages); empty: no rig
  int jobs = 1;                           ///< worker threads
  const std::atomic<bool>& stop;          ///< set on Ctrl-C: finish the batch in flight and return
  ProgressFn progress;                    ///< may be empty
  std::set<std::int64_t> stored_samples;  ///< resume: sample indices already stored
  const std::vector<StageOutcome>& previous;  ///< outcomes of the earlier stages, in order
  /// A kSplit stage of a shard run: the shard whose index range the stage evaluates (inactive:
  /// everything). Inactive for every other stage.
  ShardSpec shard = {};
};

/// The stage's `axes` setting: uncertain parameter names (default: all of them). Throws
/// InputError at the offending entry for an unknown name or an empty list.
std::vector<std::string> ParseAxes(const YamlView& stage, const CampaignSpec& campaign);

/// An empty outcome of the running stage (name, kind and stored id filled in).
inline StageOutcome NewOutcome(const StageContext& ctx, MethodKind kind) {
  StageOutcome out;
  out.name = ctx.stage.name;
  out.kind = kind;
  out.stage_id = ctx.stage_id;
  return out;
}

/// One method stage, built from its settings before anything runs (so a campaign with a bad
/// stage fails before the first evaluation).
class Method {
 public:
  Method() = default;
  Method(const Method&) = delete;
  Method& operator=(const Method&) = delete;
  virtual ~Method() = default;

  /// Evaluations the stage will make (0 = unknown), for progress and ETA.
  virtual std::int64_t PlannedEvaluations() const = 0;
  /// The settings as a JSON object text (stored with the stage).
  virtual std::string SettingsJson() const = 0;
  /// The criteria the stage's samples carry verdicts for (default: the campaign's model criteria).
  virtual std::vector<std::string> StageCriteria(const CampaignSpec& campaign) const {
    return campaign.ModelCriterionNames();
  }
  /// True when the stage flies points on the rig.
  virtual bool needs_rig() const { return false; }
  /// How the stage divides over cluster shards (docs/cluster.md). Default: one shard runs it
  /// whole; a stage that flies the rig runs after the merge.
  virtual ShardRole shard_role() const { return needs_rig() ? ShardRole::kAfterMerge : ShardRole::kWhole; }
  /// The outcome of the stage from what is stored for it, evaluating nothing: used for a
  /// completed stage of a resumed campaign and for a split stage after `clearance merge`.
  /// Default: the stored summary, evaluation count and flags, and the worst_kept() lowest
  /// failing samples. A kSplit method recomputes its summary from the stored samples and
  /// estimates, through the same code its Run ends with.
  virtual StageOutcome Summarize(StageContext& ctx);
  /// kSplit stages whose summary is not recomputed from the store: the whole stage's summary
  /// from its shards' summaries, in shard order (`clearance merge` stores it before Summarize).
  /// Default "{}" (grid and RSRA recompute theirs in Summarize).
  virtual std::string MergeSplitSummaries(const std::vector<std::string>& shard_summaries) const {
    (void)shard_summaries;
    return "{}";
  }
  /// Failing samples the stage hands to later stages (Summarize's default).
  virtual std::int64_t worst_kept() const { return 0; }
  /// Runs the stage, writing results through ctx.sink as they are produced. Returns its
  /// outcome; status kInterrupted when ctx.stop was set.
  virtual StageOutcome Run(StageContext& ctx) = 0;
};

using MethodPtr = std::unique_ptr<Method>;

/// Builds every stage's method in order (the factory of methods.h its MethodKind names),
/// validating all settings. Throws InputError at the offending stage's node.
std::vector<MethodPtr> BuildMethods(const CampaignSpec& campaign);

/// Evaluates sample indices [0, total) (only ctx.shard's share of them in a shard run) through `point(index)` -> uncertain vector, in batches
/// of `batch` on ctx.jobs threads (1 when the evaluator is not thread-safe), skipping batches
/// fully stored already, writing each batch to the sink and reporting progress (a batch is
/// written on a second thread while the next one is evaluated; writes stay in index order, one
/// at a time, and progress counts written batches). Returns the
/// evaluated records of this run (also those of partially stored batches) through `on_batch`.
/// Returns false when stopped early.
bool EvaluateIndexed(StageContext& ctx, const Evaluator& evaluator, std::int64_t total,
                     const std::function<Eigen::VectorXd(std::int64_t)>& point,
                     const std::function<void(const std::vector<SampleRecord>&)>& on_batch,
                     std::int64_t batch = 2048);

}  // namespace clearance
