#pragma once
// Typed read side of the result store: the rows a stored campaign consists of, read with one SQL
// query each, as plain values. No JSON is built here: web/ encodes rows for the HTTP API, and
// the comparison library (clearance/compare/) reads whole stored runs through LoadStoredRun.
// Every function runs inside the caller's transaction (ReadTransaction for a consistent
// snapshot); stored JSON text columns (stage settings, summaries) are returned as text.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "clearance/results/records.h"
#include "db/sqlite_util.h"

namespace clearrig::db {

/// One row of `campaigns`. `text` is filled only by ReadCampaign (lists leave it empty).
struct CampaignRow {
  std::int64_t id = 0;
  std::string name;
  std::string status;
  std::uint64_t seed = 0;
  std::string source_path;
  std::string text_hash;
  std::string text;
  std::string created_utc;
  std::optional<std::string> finished_utc;  ///< nullopt while the campaign has not finished
  std::int64_t progress_done = 0;
  std::int64_t progress_total = 0;
  std::int64_t stage_count = 0;
};

/// How many rows of each kind a stage holds.
struct StageCounts {
  std::int64_t samples = 0;
  std::int64_t failing_samples = 0;
  std::int64_t boxes = 0;
  std::int64_t probabilities = 0;
  std::int64_t mu_points = 0;
  std::int64_t hil_runs = 0;
};

/// One row of `stages` with its row counts. Vectors in the stage's parameter/criterion order;
/// a nominal or bound not stored is NaN.
struct StageRow {
  std::int64_t id = 0;
  std::int64_t campaign_id = 0;
  int index = 0;
  std::string name;
  std::string method;        ///< records.h spelling of MethodKind
  std::string settings;      ///< method settings, stored JSON text
  std::vector<std::string> parameters;
  std::vector<double> nominal, lo, hi;
  std::vector<std::string> criteria;
  std::string status;        ///< records.h spelling of StageStatus
  std::string summary;       ///< method summary, stored JSON text
  std::int64_t evaluations = 0;
  StageCounts counts;
};

/// One stored mu frequency point.
struct MuPointRow {
  std::string design_point;
  std::string curve;
  double frequency_rad_s = 0.0;
  double upper = 0.0;
  double lower = 0.0;
};

/// Peak (largest finite upper value) of one stored mu curve.
struct MuPeak {
  std::string design_point;      ///< design point name
  std::string curve;             ///< curve name (j_rs, j_np, j_rp, mu_peak, s_wc, ...)
  double upper = 0.0;            ///< peak of the upper bound / magnitude (absolute)
  double lower = 0.0;            ///< lower bound at the peak (NaN when none)
  double frequency_rad_s = 0.0;  ///< frequency of the peak (rad/s)
};

/// One stored HIL run without its trace.
struct HilRunRow {
  std::int64_t id = 0;           ///< run id in the database
  std::int64_t point_index = 0;  ///< point index within the stage
  std::string label;             ///< point label, e.g. "worst:grid#17"
  std::vector<double> params;    ///< parameter values, stage parameter order
  std::string verdict;           ///< "pass" | "fail" | "rig_fault"
  double margin = 0.0;           ///< smallest rig margin (NaN on a rig fault)
  bool model_pass = false;       ///< linear-model verdict at the same point
  double model_margin = 0.0;     ///< linear-model margin
  std::string fault;             ///< rig fault text ("" when none)
  std::string station;           ///< rig station that flew it ("" for runs stored before stations)
};

/// A stored JSON array of names (stage parameters, criteria, trace channels) as strings; a
/// non-string element as its JSON text; text that is not an array gives an empty vector.
std::vector<std::string> StoredNames(const std::string& json_text);
/// A stored JSON array of numbers as doubles (a non-number element is NaN).
std::vector<double> StoredDoubles(const std::string& json_text);
/// A stored JSON text column (stage settings, summaries, HIL details) as JSON; text that does
/// not parse is returned as a JSON string.
nlohmann::json StoredJson(const std::string& json_text);

/// The stage fields every per-stage read needs (no counts: cheap).
struct StageKey {
  std::int64_t id = 0;
  std::int64_t campaign_id = 0;
  std::string method;
  std::vector<std::string> parameters;
  std::vector<double> nominal, lo, hi;
  std::vector<std::string> criteria;
};

/// One stored map box, read in place from its row (valid only inside the ForEachBoxView
/// callback): bounds are np little-endian float64 each.
struct BoxView {
  std::int64_t index = 0;
  std::string_view label;
  double margin = 0.0;
  double fit_error = 0.0;
  std::int64_t depth = 0;
  const unsigned char* lo = nullptr;
  const unsigned char* hi = nullptr;
  std::size_t np = 0;  ///< bound count of this row (0 when lo and hi differ in size)
  double Lo(std::size_t k) const;
  double Hi(std::size_t k) const;
};

/// One HIL run with what its document shows besides the trace.
struct HilRunDetail {
  HilRunRow run;
  std::int64_t stage_id = 0;
  std::int64_t campaign_id = 0;
  std::vector<clearance::CriterionVerdict> verdicts;  ///< per criterion, stage criterion order
  std::string details;                                ///< the rig's JSON object, stored text
  std::vector<std::string> channels;                  ///< trace channel names
  std::vector<std::string> parameters;                ///< stage parameter names
  std::vector<std::string> criteria;                  ///< stage criterion names
};

/// Number of campaigns stored.
std::int64_t CountCampaigns(Connection& c);
/// A page of campaigns, newest first (without their texts).
std::vector<CampaignRow> ReadCampaigns(Connection& c, std::int64_t limit, std::int64_t offset);
/// One campaign with its text; nullopt if unknown.
std::optional<CampaignRow> ReadCampaign(Connection& c, std::int64_t campaign_id);
/// Every stage of a campaign, by index.
std::vector<StageRow> ReadStages(Connection& c, std::int64_t campaign_id);
/// Every map box of a stage, ascending index.
std::vector<clearance::BoxRecord> ReadBoxes(Connection& c, std::int64_t stage_id);
/// Every probability estimate of a stage, ordered by candidate, criterion, rho.
std::vector<clearance::ProbabilityRecord> ReadProbabilities(Connection& c, std::int64_t stage_id);
/// Every mu frequency point of a stage, in storage order.
std::vector<MuPointRow> ReadMuPoints(Connection& c, std::int64_t stage_id);
/// The peak of every (design point, curve) of `points`: design points in first-stored order,
/// curves by name; a curve with no finite upper value has no peak.
std::vector<MuPeak> MuPeaks(const std::vector<MuPointRow>& points);
/// The key of stage `stage_id` if it belongs to campaign `campaign_id`, else nullopt.
std::optional<StageKey> ReadStageKey(Connection& c, std::int64_t campaign_id, std::int64_t stage_id);
/// Number of map boxes of a stage.
std::int64_t CountBoxes(Connection& c, std::int64_t stage_id);
/// Calls f(const BoxView&) for every map box of a stage, ascending index. Throws DbError on a
/// bounds blob that is not a whole number of float64.
template <typename F>
void ForEachBoxView(Connection& c, std::int64_t stage_id, F&& f);

/// Number of HIL runs of a stage.
std::int64_t CountHilRuns(Connection& c, std::int64_t stage_id);
/// A page of a stage's HIL runs, ascending point index.
std::vector<HilRunRow> ReadHilRuns(Connection& c, std::int64_t stage_id, std::int64_t limit,
                                   std::int64_t offset);

/// One HIL run without its trace; nullopt if unknown.
std::optional<HilRunDetail> ReadHilRunDetail(Connection& c, std::int64_t run_id);
/// Calls f(step, time_s, values) for every stored trace sample of a run, ascending step.
template <typename F>
void ForEachTraceSample(Connection& c, std::int64_t run_id, F&& f) {
  Statement& t = c.Use("SELECT step, time_s, vals FROM hil_trace WHERE run_id = ?1 ORDER BY step");
  t.Bind(1, run_id);
  while (t.Step()) f(t.Int(0), t.Real(1), t.Doubles(2));
}

/// A token naming the final contents of a stage that can no longer change (stage and campaign
/// completed; it covers the campaign's identity and the stored row counts); nullopt while
/// either may still be written, or when the stage is unknown.
std::optional<std::string> CompletedStageTag(Connection& c, std::int64_t campaign_id,
                                             std::int64_t stage_id);

template <typename F>
void ForEachBoxView(Connection& c, std::int64_t stage_id, F&& f) {
  Statement& s = c.Use(
      "SELECT idx, label, margin, fit_error, depth, lo, hi FROM boxes WHERE stage_id = ?1 "
      "ORDER BY idx");
  s.Bind(1, stage_id);
  while (s.Step()) {
    BoxView b;
    std::size_t lo_bytes = 0, hi_bytes = 0;
    b.lo = s.Blob(5, &lo_bytes);
    b.hi = s.Blob(6, &hi_bytes);
    if (lo_bytes % 8 != 0 || hi_bytes % 8 != 0)
      throw DbError("corrupt float64 blob of " +
                    std::to_string(lo_bytes % 8 != 0 ? lo_bytes : hi_bytes) + " bytes");
    b.np = lo_bytes == hi_bytes ? lo_bytes / 8 : 0;
    b.index = s.Int(0);
    b.label = s.TextView(1);
    b.margin = s.Real(2);
    b.fit_error = s.Real(3);
    b.depth = s.Int(4);
    f(static_cast<const BoxView&>(b));
  }
}

}  // namespace clearrig::db
