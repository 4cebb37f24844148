#pragma once
// The results vocabulary, the bottom layer every other target may use (docs/architecture.md):
// statuses, method kinds, map labels, verdicts and the plain records the runner and the methods
// hand to a ResultSink, that db/ stores and web/ serves. Pure C++ value types: no storage
// library is needed to build, copy or compare them. Units are SI unless a name says
// otherwise; parameter vectors are in the order of StageRecord::parameter_names and criterion
// vectors in the order of StageRecord::criterion_names.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace clearance {

/// Lifecycle of a campaign as stored.
enum class CampaignStatus { kRunning, kCompleted, kInterrupted, kFailed };
/// Lifecycle of one method stage as stored.
enum class StageStatus { kPending, kRunning, kCompleted, kInterrupted, kFailed };
/// The method family that produced a stage's results.
enum class MethodKind { kNominal, kGrid, kProbabilistic, kPolynomial, kMu, kHil };
/// Classification of a map box (polynomial method) or cell.
enum class BoxLabel { kCleared, kNotCleared, kUndetermined };
/// Verdict of one flown HIL point; kRigFault is a rig failure, not a control-law failure.
enum class HilVerdict { kPass, kFail, kRigFault };

/// Returns "running" | "completed" | "interrupted" | "failed".
inline const char* ToString(CampaignStatus s) {
  switch (s) {
    case CampaignStatus::kRunning: return "running";
    case CampaignStatus::kCompleted: return "completed";
    case CampaignStatus::kInterrupted: return "interrupted";
    case CampaignStatus::kFailed: return "failed";
  }
  return "failed";
}
/// Returns "pending" | "running" | "completed" | "interrupted" | "failed".
inline const char* ToString(StageStatus s) {
  switch (s) {
    case StageStatus::kPending: return "pending";
    case StageStatus::kRunning: return "running";
    case StageStatus::kCompleted: return "completed";
    case StageStatus::kInterrupted: return "interrupted";
    case StageStatus::kFailed: return "failed";
  }
  return "failed";
}
/// Returns "nominal" | "grid" | "probabilistic" | "polynomial" | "mu" | "hil".
inline const char* ToString(MethodKind m) {
  switch (m) {
    case MethodKind::kNominal: return "nominal";
    case MethodKind::kGrid: return "grid";
    case MethodKind::kProbabilistic: return "probabilistic";
    case MethodKind::kPolynomial: return "polynomial";
    case MethodKind::kMu: return "mu";
    case MethodKind::kHil: return "hil";
  }
  return "nominal";
}
/// Returns "cleared" | "not_cleared" | "undetermined".
inline const char* ToString(BoxLabel l) {
  switch (l) {
    case BoxLabel::kCleared: return "cleared";
    case BoxLabel::kNotCleared: return "not_cleared";
    case BoxLabel::kUndetermined: return "undetermined";
  }
  return "undetermined";
}
/// Returns "pass" | "fail" | "rig_fault".
inline const char* ToString(HilVerdict v) {
  switch (v) {
    case HilVerdict::kPass: return "pass";
    case HilVerdict::kFail: return "fail";
    case HilVerdict::kRigFault: return "rig_fault";
  }
  return "rig_fault";
}

/// Parses the ToString() spelling; std::nullopt for anything else.
inline std::optional<CampaignStatus> ParseCampaignStatus(const std::string& s) {
  for (auto v : {CampaignStatus::kRunning, CampaignStatus::kCompleted,
                 CampaignStatus::kInterrupted, CampaignStatus::kFailed})
    if (s == ToString(v)) return v;
  return std::nullopt;
}
/// Parses the ToString() spelling; std::nullopt for anything else.
inline std::optional<StageStatus> ParseStageStatus(const std::string& s) {
  for (auto v : {StageStatus::kPending, StageStatus::kRunning, StageStatus::kCompleted,
                 StageStatus::kInterrupted, StageStatus::kFailed})
    if (s == ToString(v)) return v;
  return std::nullopt;
}
/// Parses the ToString() spelling; std::nullopt for anything else.
inline std::optional<MethodKind> ParseMethodKind(const std::string& s) {
  for (auto v : {MethodKind::kNominal, MethodKind::kGrid, MethodKind::kProbabilistic,
                 MethodKind::kPolynomial, MethodKind::kMu, MethodKind::kHil})
    if (s == ToString(v)) return v;
  return std::nullopt;
}
/// Parses the ToString() spelling; std::nullopt for anything else.
inline std::optional<BoxLabel> ParseBoxLabel(const std::string& s) {
  for (auto v : {BoxLabel::kCleared, BoxLabel::kNotCleared, BoxLabel::kUndetermined})
    if (s == ToString(v)) return v;
  return std::nullopt;
}
/// Parses the ToString() spelling; std::nullopt for anything else.
inline std::optional<HilVerdict> ParseHilVerdict(const std::string& s) {
  for (auto v : {HilVerdict::kPass, HilVerdict::kFail, HilVerdict::kRigFault})
    if (s == ToString(v)) return v;
  return std::nullopt;
}

/// One campaign run. id, created_utc and finished_utc are filled by the sink.
struct CampaignRecord {
  std::int64_t id = 0;          ///< assigned by the sink (> 0 once stored)
  std::string name;             ///< campaign name from the file
  std::string text_hash;        ///< HashCampaignText(text) (campaign/campaign_hash.h): the resume key
  std::string text;             ///< full campaign text as read
  std::string source_path;      ///< path the campaign was read from ("" for stdin/tests)
  std::uint64_t seed = 0;       ///< campaign random seed
  CampaignStatus status = CampaignStatus::kRunning;  ///< lifecycle state
  std::string created_utc;      ///< ISO 8601 UTC, set by the sink at BeginCampaign
  std::string finished_utc;     ///< ISO 8601 UTC, set by the sink at FinishCampaign ("" before)
  std::int64_t progress_done = 0;   ///< evaluations done so far over all stages
  std::int64_t progress_total = 0;  ///< evaluations expected over all stages (0 = unknown)
  int shard_index = 0;  ///< this run's shard I of a `--shard I/N` run (docs/cluster.md)
  int shard_count = 0;  ///< N of a shard run; 0 = a whole campaign (not a shard)
};

/// Per-criterion "the stage met it" flags, in the stage's criterion order (the regression view).
using CriteriaPass = std::vector<std::pair<std::string, bool>>;

/// One method stage of a campaign. id is filled by the sink.
struct StageRecord {
  std::int64_t id = 0;           ///< assigned by the sink (> 0 once stored)
  std::int64_t campaign_id = 0;  ///< owning campaign
  int index = 0;                 ///< 0-based position in the campaign's stage list
  std::string name;              ///< stage name from the campaign
  MethodKind method = MethodKind::kNominal;       ///< method family
  std::string settings_json = "{}";               ///< method settings as a JSON object text
  std::vector<std::string> parameter_names;       ///< uncertain parameters of this stage, in order
  std::vector<double> parameter_nominal;          ///< nominal value per parameter (map slices default here)
  std::vector<double> parameter_lo;               ///< lower range bound per parameter
  std::vector<double> parameter_hi;               ///< upper range bound per parameter
  std::vector<std::string> criterion_names;       ///< criteria evaluated, in order
  StageStatus status = StageStatus::kRunning;     ///< lifecycle state
  std::string summary_json = "{}";                ///< method summary as a JSON object text
  std::int64_t evaluation_count = 0;              ///< model/rig evaluations the stage made
  CriteriaPass criteria_pass;                     ///< set by FinishStage (empty before)
  /// Shard runs only: "split" (this shard's index range of the stage) or "whole" (this shard
  /// ran the whole stage); "" in a whole campaign.
  std::string shard_part;
};

/// Verdict of one criterion at one point. margin > 0 inside the requirement, < 0 outside,
/// in the criterion's own units.
struct CriterionVerdict {
  bool pass = false;    ///< requirement met
  double margin = 0.0;  ///< signed margin (criterion units)
};

/// One evaluated parameter point of a stage (grid cell, random sample, polynomial-method point).
struct SampleRecord {
  std::int64_t index = 0;                  ///< sample index within the stage (unique; the resume key)
  std::vector<double> params;              ///< parameter values, StageRecord::parameter_names order
  std::vector<CriterionVerdict> verdicts;  ///< per criterion, StageRecord::criterion_names order
  bool pass = false;                       ///< all criteria passed
  double min_margin = 0.0;                 ///< smallest margin over the criteria
};

/// One box of a parameter-space map (polynomial method), bounds in physical parameter units.
struct BoxRecord {
  std::int64_t index = 0;   ///< box index within the stage (unique)
  std::vector<double> lo;   ///< lower bound per parameter
  std::vector<double> hi;   ///< upper bound per parameter
  BoxLabel label = BoxLabel::kUndetermined;  ///< classification
  double margin = 0.0;      ///< margin at the box centre (NaN if unknown; stored as null)
  double fit_error = 0.0;   ///< affine-fit error of the box (NaN if not applicable)
  int depth = 0;            ///< partition depth (0 = the whole box)
};

/// One empirical probability (with its Clopper-Pearson interval) of a stage. A degradation
/// curve is the set of records with the same (criterion, candidate) over several rho.
struct ProbabilityRecord {
  std::string criterion;    ///< criterion name, or "all" for the conjunction
  std::string candidate;    ///< candidate gain set name ("" when there is only one)
  double rho = 1.0;         ///< interval amplification factor (seed 000 Eq. 21); 1 = nominal box
  std::int64_t n = 0;       ///< number of samples
  std::int64_t passes = 0;  ///< number of passing samples
  double p_hat = 0.0;       ///< passes / n
  double ci_lo = 0.0;       ///< Clopper-Pearson lower bound
  double ci_hi = 1.0;       ///< Clopper-Pearson upper bound
  double confidence = 0.0;  ///< interval confidence level, e.g. 0.95
  double chernoff_eps = 0.0;  ///< accuracy guaranteed by the Chernoff bound at this n (NaN if none)
};

/// One point of a frequency curve of the mu method.
struct MuPointRecord {
  std::string design_point;  ///< design point name, e.g. "tilt_15/baseline/WP0"
  std::string curve;         ///< curve name: j_rs, j_np, j_rp, s_wc, w_u, inv_ws, ...
  double frequency_rad_s = 0.0;  ///< frequency (rad/s)
  double upper = 0.0;        ///< upper bound or magnitude (absolute, not dB)
  double lower = 0.0;        ///< lower bound (NaN when the curve has none; stored as null)
};

/// One downsampled step of a HIL trace.
struct HilTraceSample {
  std::int64_t step = 0;       ///< rig step index
  double time_s = 0.0;         ///< rig time (s)
  std::vector<double> values;  ///< per channel, HilRunRecord::channel_names order
};

/// One point flown on the rig, with its model verdict and downsampled trace.
struct HilRunRecord {
  std::int64_t id = 0;           ///< assigned by the sink
  std::int64_t point_index = 0;  ///< point index within the stage (unique; the resume key)
  std::string point_label;       ///< e.g. "worst:grid#17" or a named point
  std::vector<double> params;    ///< parameter values, StageRecord::parameter_names order
  HilVerdict verdict = HilVerdict::kRigFault;  ///< rig verdict
  double margin = 0.0;           ///< smallest rig margin (NaN on rig fault)
  std::vector<CriterionVerdict> verdicts;  ///< per criterion on the rig (may be empty on fault)
  bool model_pass = false;       ///< verdict of the linear model at the same point
  double model_margin = 0.0;     ///< smallest model margin
  std::string fault;             ///< rig fault text ("" when none)
  std::string station;           ///< the rig station that flew the stored attempt (provenance)
  std::string details_json = "{}";  ///< manoeuvre, faults injected, loop statistics (JSON object)
  std::vector<std::string> channel_names;  ///< trace channel names with units, e.g. "theta_rad"
  std::vector<HilTraceSample> trace;       ///< downsampled trace
};

}  // namespace clearance
