#pragma once
// `clearance compare`: the clearance regression gate. Loads two stored runs and compares them
// stage by stage (matched by name and method) and criterion by criterion:
//   - grid / nominal stages: the cleared fraction of the nodes, and the nodes (same index, same
//     parameter values) whose verdict changed;
//   - polynomial stages: the box volume by label as a fraction of the stage box, and the
//     baseline boxes whose cleared volume is no longer cleared (matched by geometric overlap, so
//     two different partitions compare);
//   - probabilistic stages: every empirical probability, significant only when the two
//     Clopper-Pearson intervals are disjoint; sample verdict changes are listed, not gated;
//   - mu stages: the peak of every curve; a robustness peak (j_rs, j_np, j_rp, mu_peak) that was
//     below 1 and is not now is a regression;
//   - hil stages: the verdict of every point flown at the same parameter values.
// The report is JSON (one source for --json and the text form). See docs/ci.md.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clearance/results/records.h"

namespace clearance::cli {

/// A stored run named on the command line: "DB[:CAMPAIGN]".
struct RunRef {
  std::string db;        ///< database path
  std::string campaign;  ///< campaign id or name; "" = the newest campaign in the file
};

/// Splits "DB[:CAMPAIGN]" at the last ':' unless the whole text names an existing file. Throws
/// std::invalid_argument for an empty database path.
RunRef ParseRunRef(const std::string& text);

/// Peak (largest upper value) of one stored mu curve.
struct StoredMuPeak {
  std::string design_point;      ///< design point name
  std::string curve;             ///< curve name (j_rs, j_np, j_rp, mu_peak, s_wc, ...)
  double upper = 0.0;            ///< peak of the upper bound / magnitude (absolute)
  double lower = 0.0;            ///< lower bound at the peak (NaN when none)
  double frequency_rad_s = 0.0;  ///< frequency of the peak (rad/s)
};

/// One stored HIL run without its trace.
struct StoredHilRun {
  std::int64_t id = 0;           ///< run id in the database
  std::int64_t point_index = 0;  ///< point index within the stage
  std::string label;             ///< point label, e.g. "worst:grid#17"
  std::vector<double> params;    ///< parameter values, stage parameter order
  std::string verdict;           ///< "pass" | "fail" | "rig_fault"
  double margin = 0.0;           ///< smallest rig margin (NaN on a rig fault)
  bool model_pass = false;       ///< linear-model verdict at the same point
  double model_margin = 0.0;     ///< linear-model margin
  std::string fault;             ///< rig fault text ("" when none)
};

/// Everything stored for one stage that the comparison and the JUnit report read.
struct StoredStage {
  std::int64_t id = 0;                    ///< stage id in the database
  int index = 0;                          ///< position in the campaign
  std::string name;                       ///< stage name
  std::string method;                     ///< method family (records.h spelling)
  std::string status;                     ///< stage status (records.h spelling)
  nlohmann::json settings;                ///< method settings as stored
  nlohmann::json summary;                 ///< method summary as stored
  std::vector<std::string> parameters;    ///< parameter names, in vector order
  std::vector<double> nominal, lo, hi;    ///< stage parameter box
  std::vector<std::string> criteria;      ///< criterion names, in verdict order
  std::vector<SampleRecord> samples;      ///< every stored sample, ascending index
  std::vector<BoxRecord> boxes;           ///< every stored map box, ascending index
  std::vector<ProbabilityRecord> probabilities;  ///< probability estimates
  std::vector<StoredMuPeak> mu_peaks;     ///< one per (design point, curve), storage order
  std::vector<StoredHilRun> hil_runs;     ///< ascending point index
};

/// One stored campaign run with its stages.
struct StoredRun {
  std::string db;           ///< database path it was read from
  std::int64_t id = 0;      ///< campaign id
  std::string name;         ///< campaign name
  std::string text_hash;    ///< hash of the campaign text (campaign/campaign_hash.h)
  std::string text;         ///< full campaign text
  std::string status;       ///< campaign status
  std::string created_utc;  ///< when it was started
  std::vector<StoredStage> stages;  ///< ordered by index
};

/// Loads the campaign `ref` names with every stage's results. A database at an older schema
/// version is read through an upgraded temporary copy (the file itself is never written).
/// Throws std::invalid_argument when the file does not exist or holds no such campaign (the
/// message names the file and the campaigns it holds), clearrig::db::DbError when it cannot
/// be read.
StoredRun LoadRun(const RunRef& ref);

/// Loads one stage of campaign `campaign_id` from `db` (as LoadRun does); throws
/// std::invalid_argument when the stage is not part of that campaign.
StoredStage LoadStage(const std::string& db, std::int64_t campaign_id, std::int64_t stage_id);

/// Settings of a comparison.
struct CompareOptions {
  double tolerance_area = 0.0;         ///< lost cleared fraction of a stage box tolerated (0..1)
  double tolerance_probability = 0.0;  ///< significant probability drop tolerated (0..1)
  bool allow_different = false;        ///< compare matching stages of different campaigns
  int max_listed = 10;                 ///< changed points/boxes listed per criterion
};

/// How two campaign texts relate.
struct CampaignRelation {
  bool same_text = false;    ///< identical hashes
  bool comparable = false;   ///< same text, or only the law under clearance differs
  nlohmann::json differences = nlohmann::json::array();  ///< [{key, baseline, candidate}]
};

/// Top-level keys whose values differ between two campaign texts (YAML compared by value,
/// numbers numerically). Only `scas` and `description` may differ for the runs to count as
/// the same campaign with a different control law; any other key makes them not comparable.
CampaignRelation RelateCampaigns(const StoredRun& baseline, const StoredRun& candidate);

/// The full comparison report (see docs/ci.md for its fields). "comparable" false means the
/// campaigns differ beyond the control law and allow_different was not set (no stage compared).
nlohmann::json CompareRuns(const StoredRun& baseline, const StoredRun& candidate,
                           const CompareOptions& options);

/// The report as human-readable text (one line per criterion, changed points indented).
std::string FormatCompareReport(const nlohmann::json& report);

/// Exit code for a report: 2 when not comparable, 3 when `fail_on_regression` and the report
/// has a regression, else 0.
int CompareExitCode(const nlohmann::json& report, bool fail_on_regression);

}  // namespace clearance::cli
