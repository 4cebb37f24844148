#pragma once
// The interface the runner writes results through. Implementations: clearrig::db::SqliteStore
// (db/sqlite_store.h, the real store) and clearance::MemorySink (clearance/results/memory_sink.h,
// for unit tests). Every Write* call is one batch: an implementation stores it whole or not at
// all, so a crash loses at most the batch in flight. Implementations are thread-safe (calls are
// serialized internally). Every method throws std::runtime_error on a storage failure and
// std::invalid_argument on an unknown id or a record that does not fit its stage.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "clearance/results/records.h"

namespace clearance {

/// Abstract result store. Not copyable; owned by whoever opened it.
class ResultSink {
 public:
  ResultSink() = default;
  ResultSink(const ResultSink&) = delete;
  ResultSink& operator=(const ResultSink&) = delete;
  virtual ~ResultSink() = default;

  // ---- campaign lifecycle ----
  /// Stores a new campaign (status running, created now); returns its id (> 0).
  virtual std::int64_t BeginCampaign(const CampaignRecord& campaign) = 0;
  /// Resume: the newest campaign whose text_hash equals `text_hash`, or std::nullopt.
  virtual std::optional<CampaignRecord> FindCampaign(const std::string& text_hash) = 0;
  /// Resume: marks a stored campaign running again (clears finished_utc).
  virtual void ReopenCampaign(std::int64_t campaign_id) = 0;
  /// Stores overall progress (evaluations done / expected; total 0 = unknown).
  virtual void UpdateProgress(std::int64_t campaign_id, std::int64_t done, std::int64_t total) = 0;
  /// Sets the final status and finished_utc.
  virtual void FinishCampaign(std::int64_t campaign_id, CampaignStatus status) = 0;

  // ---- stages ----
  /// Stores the stage (campaign_id and index taken from the record) and returns its id. If the
  /// campaign already has a stage with that index (resume), returns the existing id, sets it
  /// running and keeps its stored results; the stored names must match or it throws
  /// std::invalid_argument.
  virtual std::int64_t BeginStage(const StageRecord& stage) = 0;
  /// The stages of a campaign ordered by index (empty if none or unknown campaign).
  virtual std::vector<StageRecord> Stages(std::int64_t campaign_id) = 0;
  /// Sets a stage's final status, summary (JSON object text), evaluation count and
  /// per-criterion flags (read back by Stages(): a resumed run takes a completed stage's
  /// outcome from the store instead of running it again).
  virtual void FinishStage(std::int64_t stage_id, StageStatus status,
                           const std::string& summary_json, std::int64_t evaluation_count,
                           const CriteriaPass& criteria_pass) = 0;
  /// The same without per-criterion flags.
  void FinishStage(std::int64_t stage_id, StageStatus status, const std::string& summary_json,
                   std::int64_t evaluation_count) {
    FinishStage(stage_id, status, summary_json, evaluation_count, {});
  }

  // ---- batches (each call is one transaction) ----
  /// Stores a batch of samples. A sample index already stored for the stage is ignored
  /// (results are deterministic), so re-writing after a resume never duplicates.
  virtual void WriteSamples(std::int64_t stage_id, const std::vector<SampleRecord>& samples) = 0;
  /// Stores a batch of map boxes (an index already stored is ignored).
  virtual void WriteBoxes(std::int64_t stage_id, const std::vector<BoxRecord>& boxes) = 0;
  /// Stores probability estimates; a record with the same (criterion, candidate, rho) replaces
  /// the stored one.
  virtual void WriteProbabilities(std::int64_t stage_id,
                                  const std::vector<ProbabilityRecord>& estimates) = 0;
  /// Stores mu curve points; the same (design_point, curve, frequency) replaces the stored one.
  virtual void WriteMu(std::int64_t stage_id, const std::vector<MuPointRecord>& points) = 0;
  /// Stores one HIL run with its trace; returns the run id. A point_index already stored for
  /// the stage replaces the stored run (a retried point keeps only its last attempt).
  virtual std::int64_t WriteHilRun(std::int64_t stage_id, const HilRunRecord& run) = 0;

  // ---- resume queries ----
  /// Sample indices stored for the stage, ascending.
  virtual std::vector<std::int64_t> StoredSampleIndices(std::int64_t stage_id) = 0;
  /// The probability estimates stored for the stage (ordered by candidate, criterion, rho).
  virtual std::vector<ProbabilityRecord> StoredProbabilities(std::int64_t stage_id) = 0;
  /// The HIL runs stored for the stage, by point index ascending: what a resumed stage counts
  /// into its summary besides the points it flies (point_index, point_label, verdict, margin,
  /// model_pass, model_margin, fault, station; no params, verdicts, details or trace).
  virtual std::vector<HilRunRecord> StoredHilRuns(std::int64_t stage_id) = 0;
  /// Up to `limit` failing samples of the stage, lowest min_margin first (ties by index):
  /// the worst cases a later stage flies, also after a resume.
  virtual std::vector<SampleRecord> WorstSamples(std::int64_t stage_id, std::int64_t limit) = 0;
};

}  // namespace clearance
