#pragma once
// The clearance report and the dashboard's views: HTML built from a DataSource's documents with
// the figures of web/render.h. `clearance report` prints ReportDocument (one self-contained
// file, docs/report.md); the API serves CampaignView, StageView, MuCurvesView, HilRunView and
// CompareView as text/html fragments that the dashboard inserts (docs/api.md "Views"), so both
// show the same tables and figures from the same code.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "web/data_source.h"

namespace clearrig::web {

/// What one stage view shows.
struct StageViewOptions {
  std::string x, y;           ///< map axes; "" = the stage's first two parameters
  std::map<std::string, double> at;  ///< slice values of the other parameters (nominal if absent)
  std::vector<std::string> criteria; ///< maps drawn, one per criterion ("" = all together);
                                     ///< empty = all together, and in the report also each
  bool report = false;        ///< the report: every HIL trace inline, mu curves as figures
  std::size_t max_hil_traces = 8;  ///< report: HIL runs whose traces are drawn (worst first)
};

/// One verdict line of a stage: what a reviewer signs per criterion.
struct VerdictLine {
  std::string stage;          ///< stage name
  std::int64_t stage_id = 0;  ///< stage id (the figures' anchor)
  std::string method;         ///< method family
  std::string criterion;      ///< criterion (or robustness figure) name
  std::string result;         ///< cleared fraction / probability / peak, as text
  std::string interval;       ///< confidence interval or bound, as text ("" when none)
  std::optional<double> worst_margin;  ///< lowest margin found (highest peak - 1 for mu)
  std::string where;          ///< where the worst margin is (parameter values or design point)
  std::string status;         ///< "cleared", "not cleared", "undetermined" or "incomplete"
};

/// The verdict lines of one stage (campaign and stage documents of GET /campaigns/{id}); reads
/// the stage's samples, map, runs through `data` as needed.
std::vector<VerdictLine> StageVerdicts(DataSource& data, const nlohmann::json& campaign,
                                       const nlohmann::json& stage);

/// The not-cleared regions of one stage in words, one sentence per connected region of
/// not-cleared cells or boxes of each criterion's map on the stage's first two parameters.
std::vector<std::string> NotClearedRegions(DataSource& data, const nlohmann::json& campaign,
                                           const nlohmann::json& stage);

/// Campaign header (provenance) and the verdict table with the not-cleared regions.
std::string CampaignView(DataSource& data, const nlohmann::json& campaign);

/// One stage: summary table, per-criterion maps, probabilities, mu table (and curves in the
/// report), HIL runs. The nominal stage is drawn as its point, not as the box.
std::string StageView(DataSource& data, const nlohmann::json& campaign, const nlohmann::json& stage,
                      const StageViewOptions& options);

/// The curves of one mu design point (the document of GET .../mu), log-log.
std::string MuCurvesView(const nlohmann::json& mu, const std::string& design_point);

/// One HIL run (the document of GET /hil-runs/{id}): rig traces per unit with the criteria
/// judged on them (rig and model), faults, details of what was flown.
std::string HilRunView(const nlohmann::json& run);

/// The comparison report (document of GET /compare) as tables.
std::string CompareView(const nlohmann::json& report);

/// Everything the report's first page says about where it came from.
struct ReportProvenance {
  std::string database;       ///< database path as given
  std::string version;        ///< ClearRig version
  std::string build;          ///< compiler and build type
  std::string host;           ///< host that generated the report
  std::string generated_utc;  ///< when
};

/// The whole report: one self-contained HTML document (inline CSS and SVG, no script, no
/// external fetch) for the given campaigns, in the order given. `baseline`, when set, is a
/// comparison report (CompareView) per campaign id. `css` is inlined as is.
std::string ReportDocument(DataSource& data, const std::vector<std::int64_t>& campaigns,
                           const ReportProvenance& provenance,
                           const std::map<std::int64_t, nlohmann::json>& baseline,
                           const std::string& css);

}  // namespace clearrig::web
