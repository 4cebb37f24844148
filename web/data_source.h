#pragma once
// What the JSON API reads. The real implementation is ReaderPool (web/reader_pool.h) over
// JsonReader (web/json_reader.h); tests may substitute a fake to exercise error paths. Every method returns
// the JSON document of one endpoint; std::nullopt means "unknown id" (404). Methods may throw
// HttpError (400/404), std::invalid_argument (bad name -> 400) or anything else (-> 500).
// Implementations must be safe to call from several server threads at once.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace clearrig::web {

/// Settings of GET /api/v1/compare (those of `clearance compare`).
struct CompareSettings {
  double tolerance_area = 0.0;         ///< lost cleared fraction of a stage box tolerated (0..1)
  double tolerance_probability = 0.0;  ///< significant probability drop tolerated (0..1)
  bool allow_different = false;        ///< compare matching stages of different campaigns
  int max_listed = 10;                 ///< changed points/boxes listed per criterion
};

/// Read-only access to stored clearance results, one call per endpoint.
class DataSource {
 public:
  DataSource() = default;
  DataSource(const DataSource&) = delete;
  DataSource& operator=(const DataSource&) = delete;
  virtual ~DataSource() = default;

  /// Health document (database reachable, schema version, ...).
  virtual nlohmann::json Health() = 0;
  /// Page of campaigns, newest first.
  virtual nlohmann::json ListCampaigns(std::int64_t limit, std::int64_t offset) = 0;
  /// One campaign with its stages and their summaries.
  virtual std::optional<nlohmann::json> Campaign(std::int64_t id) = 0;
  /// Map of stage `stage` of `campaign` in parameters x, y; the others fixed at `at` values
  /// (nominal when absent); labels and margins of `criterion` ("" = all criteria together).
  virtual std::optional<nlohmann::json> MapSlice(std::int64_t campaign, std::int64_t stage,
                                                 const std::string& x, const std::string& y,
                                                 const std::map<std::string, double>& at,
                                                 std::int64_t limit, std::int64_t offset,
                                                 const std::string& criterion) = 0;
  /// The MapSlice document as JSON text, which is what the API sends. The default dumps
  /// MapSlice(); the database implementation streams the text from the rows instead.
  virtual std::optional<std::string> MapSliceText(std::int64_t campaign, std::int64_t stage,
                                                  const std::string& x, const std::string& y,
                                                  const std::map<std::string, double>& at,
                                                  std::int64_t limit, std::int64_t offset,
                                                  const std::string& criterion) {
    std::optional<nlohmann::json> doc = MapSlice(campaign, stage, x, y, at, limit, offset, criterion);
    if (!doc) return std::nullopt;
    return doc->dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  /// A token naming the final contents of a stage that can no longer change (stage and
  /// campaign completed), used to derive HTTP validators; nullopt (the default) when the stage
  /// may still change or is unknown, and its responses must not be cached.
  virtual std::optional<std::string> CompletedStageTag(std::int64_t /*campaign*/,
                                                       std::int64_t /*stage*/) {
    return std::nullopt;
  }
  /// Probabilities with intervals and degradation curves of a stage.
  virtual std::optional<nlohmann::json> Probabilities(std::int64_t campaign,
                                                      std::int64_t stage) = 0;
  /// Samples of a stage with verdict "fail" | "pass" | "all", ordered by margin.
  virtual std::optional<nlohmann::json> Samples(std::int64_t campaign, std::int64_t stage,
                                                const std::string& verdict, std::int64_t limit,
                                                std::int64_t offset) = 0;
  /// mu curves of a stage.
  virtual std::optional<nlohmann::json> Mu(std::int64_t campaign, std::int64_t stage) = 0;
  /// HIL runs of a stage (without traces), by point index.
  virtual std::optional<nlohmann::json> HilRuns(std::int64_t campaign, std::int64_t stage,
                                                std::int64_t limit, std::int64_t offset) = 0;
  /// One HIL run with its trace.
  virtual std::optional<nlohmann::json> HilRun(std::int64_t id) = 0;
  /// The comparison report of campaign `candidate` against campaign `baseline` (the document
  /// of `clearance compare DB:BASE DB:CAND --json`). Throws HttpError 404 naming an unknown
  /// id. The default (a source without stored runs) answers 404.
  virtual nlohmann::json Compare(std::int64_t baseline, std::int64_t candidate,
                                 const CompareSettings& settings);
};

}  // namespace clearrig::web
