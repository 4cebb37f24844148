#pragma once
// The HTTP API's documents, encoded from the typed read side of the result store (db/rows.h):
// every method returns JSON ready to serve. A JsonReader holds one db::Reader (one read-only
// connection); each call runs in one read transaction, so it sees a consistent snapshot while a
// campaign writes (WAL). Unknown ids give std::nullopt (HTTP 404);
// bad names or out-of-range limits throw BadQuery (HTTP 400). Values reach SQL only as bound
// parameters. Every list is paginated with limit <= kMaxLimit.

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "db/queries.h"

namespace clearrig::web {

/// Hard upper limit on the number of items any list returns.
inline constexpr std::int64_t kMaxLimit = 10000;

/// A request the store cannot answer as asked (unknown parameter name, bad limit, bad filter).
/// The message says which argument and why; the HTTP layer maps it to 400.
class BadQuery : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Verdict filter of Reader::Samples.
enum class VerdictFilter { kFail, kPass, kAll };

/// Parses "fail" | "pass" | "all"; throws BadQuery otherwise.
VerdictFilter ParseVerdictFilter(const std::string& s);

/// The API documents of a results database. Thread-safe (calls serialized); open one JsonReader
/// per server worker thread for parallel reads. Not copyable.
class JsonReader {
 public:
  /// Opens `path` read-only (file path or file: URI). Throws SchemaError when the file is not at
  /// the current schema version (an older one must be upgraded by the store first), DbError when
  /// it cannot be opened; both name the file.
  explicit JsonReader(const std::string& path, int busy_timeout_ms = 5000);

  /// {"items":[campaign summaries, newest first], "total", "limit", "offset"}. Each item: id,
  /// name, status, seed, source_path, text_hash, created_utc, finished_utc,
  /// progress{done,total,fraction}, stage_count. Throws BadQuery for a bad limit/offset.
  nlohmann::json ListCampaigns(std::int64_t limit, std::int64_t offset);

  /// One campaign with its full text and its stages (settings, parameters with nominal and
  /// range, criteria, status, summary, evaluation count, stored-row counts); nullopt if unknown.
  std::optional<nlohmann::json> Campaign(std::int64_t campaign_id);

  /// The clearance map of a stage on parameters x and y: "kind" is "boxes" (stored map boxes),
  /// "cells" (grid samples, cell bounds halfway to the neighbouring grid values) or "points"
  /// (other samples, projected). For more parameters, boxes are those containing the slice value
  /// of every other parameter, and grid cells those at the grid value nearest to it; the slice
  /// value is `at[name]`, else the stored nominal. nullopt if the campaign or stage is unknown or
  /// they do not belong together. Throws BadQuery for unknown or repeated names, an `at` on x/y,
  /// a non-finite value, a missing nominal with no `at`, or a bad limit/offset.
  /// `criterion` non-empty: samples are labelled and coloured by that criterion's verdict and
  /// margin instead of all criteria together (BadQuery when the stage has no such criterion);
  /// boxes keep the stage's verdict. The document names it in "criterion" (null = all).
  std::optional<nlohmann::json> MapSlice(std::int64_t campaign_id, std::int64_t stage_id,
                                         const std::string& x, const std::string& y,
                                         const std::map<std::string, double>& at,
                                         std::int64_t limit, std::int64_t offset,
                                         const std::string& criterion = "");

  /// The same map document as MapSlice, as JSON text streamed from the rows (no document is
  /// built; numbers are shortest round-trip, keys sorted as nlohmann::json::dump sorts them).
  /// This is what the HTTP server sends. Same nullopt and BadQuery cases as MapSlice.
  std::optional<std::string> MapSliceText(std::int64_t campaign_id, std::int64_t stage_id,
                                          const std::string& x, const std::string& y,
                                          const std::map<std::string, double>& at,
                                          std::int64_t limit, std::int64_t offset,
                                          const std::string& criterion = "");

  /// A token naming the final contents of a stage that can no longer change: the stage and its
  /// campaign are both completed (the token covers the campaign's identity and the stored row
  /// counts). nullopt while either may still be written, or when the stage is unknown.
  std::optional<std::string> CompletedStageTag(std::int64_t campaign_id, std::int64_t stage_id);

  /// Probability estimates of a stage: {"items":[...], "curves":[{candidate, criterion,
  /// points:[{rho,n,passes,p_hat,ci_lo,ci_hi}]}]} (a curve per (candidate, criterion) ordered by
  /// rho); nullopt if unknown.
  std::optional<nlohmann::json> Probabilities(std::int64_t campaign_id, std::int64_t stage_id);

  /// Samples of a stage filtered by verdict, lowest min_margin first (ties by index; a null
  /// margin sorts first), with parameter values and per-criterion verdicts by name:
  /// {"items","total","limit","offset","verdict"}; nullopt if unknown. Throws BadQuery.
  std::optional<nlohmann::json> Samples(std::int64_t campaign_id, std::int64_t stage_id,
                                        VerdictFilter verdict, std::int64_t limit,
                                        std::int64_t offset);

  /// Mu curves of a stage per design point (in storage order): {"design_points":[{name,
  /// curves:{curve:{frequency_rad_s:[...],upper:[...],lower:[...]}}, peaks:{curve:{upper,
  /// lower,frequency_rad_s}}}]}; curves ordered by frequency; nullopt if unknown.
  std::optional<nlohmann::json> Mu(std::int64_t campaign_id, std::int64_t stage_id);

  /// HIL runs of a stage (no traces), by point index: {"items","total","limit","offset"};
  /// nullopt if unknown. Throws BadQuery for a bad limit/offset.
  std::optional<nlohmann::json> HilRuns(std::int64_t campaign_id, std::int64_t stage_id,
                                        std::int64_t limit, std::int64_t offset);

  /// One HIL run with its trace in columns: trace{channels:[...], step:[...], time_s:[...],
  /// values:{channel:[...]}}, model verdict and agreement; nullopt if unknown.
  std::optional<nlohmann::json> HilRun(std::int64_t run_id);

  /// A typed read (db/rows.h) in one transaction on this reader's connection.
  template <typename F>
  auto Snapshot(F&& f) -> decltype(f(std::declval<db::Connection&>())) {
    return reader_.Snapshot(std::forward<F>(f));
  }

 private:
  db::Reader reader_;
};

}  // namespace clearrig::web
