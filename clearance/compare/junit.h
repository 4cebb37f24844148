#pragma once
// JUnit XML report of a campaign run, for CI servers: one <testsuite> per stage, one
// <testcase> per criterion of the stage and, for HIL stages, one per flown point. A failing case
// says which points (or boxes, or design points) failed, by what margin and where (the worst
// few, with parameter values and units), from the stage findings (findings.h). Stages the run
// did not reach are <skipped>; an interrupted or failed stage gives <error> cases. The format
// follows the Ant/Jenkins JUnit schema (tests/cli/junit.xsd checks it).

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "clearance/results/records.h"

namespace clearance::compare {

/// Wall-clock times of one run, for the report. Plain data.
struct JUnitTimings {
  std::map<std::string, double> stage_seconds;  ///< seconds per stage, by stage name (missing: 0)
  double total_seconds = 0.0;                   ///< whole run (s)
  std::string started_utc;                      ///< ISO 8601 UTC start ("" = now)
};

/// One stage the run reached, as the runner reported it.
struct JUnitStage {
  std::string name;
  std::int64_t stage_id = 0;
  MethodKind kind = MethodKind::kNominal;
  StageStatus status = StageStatus::kPending;
  std::int64_t evaluations = 0;
  std::string summary_json;                                ///< the stage summary, JSON text
  std::vector<std::pair<std::string, bool>> criteria_pass;  ///< criterion -> met
};

/// What the report says about one run, besides what is stored for its stages.
struct JUnitRun {
  std::string name;                          ///< campaign name
  std::string hash;                          ///< campaign text hash
  std::int64_t campaign_id = 0;
  CampaignStatus status = CampaignStatus::kRunning;
  std::vector<std::string> parameter_names;  ///< the campaign's uncertain parameters ...
  std::vector<std::string> units;            ///< ... and their units ("" or "-" = none)
  std::vector<JUnitStage> stages;            ///< stages reached, in order
  std::vector<std::pair<std::string, MethodKind>> unreached;  ///< stages not run
};

/// The JUnit XML text of a run whose results are stored in `db_path` (read back for the failing
/// points, boxes, mu peaks and HIL runs). Throws what LoadStage throws.
std::string JUnitXml(const JUnitRun& run, const JUnitTimings& timings, const std::string& db_path);

/// `text` escaped for XML character data and attribute values (&, <, >, ", ', and characters
/// XML 1.0 forbids replaced by '?').
std::string XmlEscape(const std::string& text);

/// The current UTC time as ISO 8601 ("2026-12-18T16:00:00").
std::string UtcNow();

}  // namespace clearance::compare
