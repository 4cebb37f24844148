#pragma once
// The SQLite result store: clearance::ResultSink on one read-write connection in WAL mode.
// Every batch is one transaction written as it arrives, so a SIGKILL loses at most the batch in
// flight and never corrupts the file (synchronous=NORMAL: durable across process crashes;
// StoreOptions::synchronous_full also across power loss).

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "clearance/results/result_sink.h"
#include "db/sqlite_util.h"

namespace clearrig::db {

/// Default database path used by the CLI when --db is not given.
inline constexpr const char* kDefaultDbPath = "clearrig.db";

/// Connection settings of the store.
struct StoreOptions {
  int busy_timeout_ms = 5000;     ///< how long a write waits for another writer's lock (ms)
  bool synchronous_full = false;  ///< fsync every commit (power-loss durability; slower)
  /// No journal and no fsync: only for a new file that is written whole and then renamed into
  /// place (`clearance merge` writes OUT.partial this way); a crash leaves a file to delete.
  bool bulk_load = false;
};

/// SQLite-backed ResultSink. Thread-safe (calls serialized by a mutex); not copyable. One
/// store (one process) writes a given campaign at a time: it caches the stored sample indices.
class SqliteStore final : public clearance::ResultSink {
 public:
  /// Opens or creates `path` (file path, ":memory:" or file: URI) and migrates its schema.
  /// Throws SchemaError for a newer or foreign file, DbError for any other failure; both
  /// messages name the file.
  explicit SqliteStore(const std::string& path, StoreOptions options = {});
  ~SqliteStore() override;

  std::int64_t BeginCampaign(const clearance::CampaignRecord& campaign) override;
  std::optional<clearance::CampaignRecord> FindCampaign(const std::string& text_hash) override;
  void ReopenCampaign(std::int64_t campaign_id) override;
  void UpdateProgress(std::int64_t campaign_id, std::int64_t done, std::int64_t total) override;
  void FinishCampaign(std::int64_t campaign_id, clearance::CampaignStatus status) override;

  std::int64_t BeginStage(const clearance::StageRecord& stage) override;
  std::vector<clearance::StageRecord> Stages(std::int64_t campaign_id) override;
  using clearance::ResultSink::FinishStage;
  void FinishStage(std::int64_t stage_id, clearance::StageStatus status,
                   const std::string& summary_json, std::int64_t evaluation_count,
                   const clearance::CriteriaPass& criteria_pass) override;

  void WriteSamples(std::int64_t stage_id,
                    const std::vector<clearance::SampleRecord>& samples) override;
  void WriteBoxes(std::int64_t stage_id, const std::vector<clearance::BoxRecord>& boxes) override;
  void WriteProbabilities(std::int64_t stage_id,
                          const std::vector<clearance::ProbabilityRecord>& estimates) override;
  void WriteMu(std::int64_t stage_id, const std::vector<clearance::MuPointRecord>& points) override;
  std::int64_t WriteHilRun(std::int64_t stage_id, const clearance::HilRunRecord& run) override;

  std::vector<std::int64_t> StoredSampleIndices(std::int64_t stage_id) override;
  std::vector<clearance::ProbabilityRecord> StoredProbabilities(std::int64_t stage_id) override;
  std::vector<clearance::HilRunRecord> StoredHilRuns(std::int64_t stage_id) override;
  std::vector<clearance::SampleRecord> WorstSamples(std::int64_t stage_id,
                                                    std::int64_t limit) override;

  /// Copies every stored sample chunk of stage `from_stage` of the database `from` into stage
  /// `stage_id` as it is (no decoding): the merge of shard databases. Throws
  /// std::invalid_argument when a chunk does not fit the stage's shape or holds an index
  /// already stored; the copy is one transaction. Returns the number of samples copied.
  std::int64_t ImportSampleChunks(std::int64_t stage_id, Connection& from, std::int64_t from_stage);
  /// Runs PRAGMA integrity_check; returns "ok" or SQLite's first problem report.
  std::string IntegrityCheck();
  /// The file path given at open.
  const std::string& path() const { return conn_.path(); }

 private:
  struct StageShape {
    std::size_t parameters = 0;
    std::size_t criteria = 0;
  };
  // Half-open index intervals [first, last) already stored for a stage (duplicate filter).
  using IntervalSet = std::map<std::int64_t, std::int64_t>;
  const StageShape& Shape(std::int64_t stage_id);  // throws std::invalid_argument if unknown
  IntervalSet& Stored(std::int64_t stage_id, const StageShape& shape);
  void RequireCampaign(std::int64_t campaign_id);

  std::mutex mu_;
  Connection conn_;
  std::unordered_map<std::int64_t, StageShape> shapes_;
  std::unordered_map<std::int64_t, IntervalSet> stored_;
  std::vector<unsigned char> buf_;  // reused blob buffer
};

}  // namespace clearrig::db
