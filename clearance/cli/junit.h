#pragma once
// JUnit XML report of a campaign run (`clearance run --junit FILE`), for CI servers: one
// <testsuite> per stage, one <testcase> per criterion of the stage and, for HIL stages, one per
// flown point. A failing case says which points (or boxes, or design points) failed, by what
// margin and where (the worst few, with parameter values and units). Stages the run did not
// reach are <skipped>; an interrupted or failed stage gives <error> cases. The format follows
// the Ant/Jenkins JUnit schema (tests/cli/junit.xsd checks it).

#include <chrono>
#include <map>
#include <mutex>
#include <string>

#include "clearance/campaign/campaign.h"
#include "clearance/runner/method.h"
#include "clearance/runner/runner.h"

namespace clearance::cli {

/// Wall-clock times of one run, for the report. Plain data.
struct JUnitTimings {
  std::map<std::string, double> stage_seconds;  ///< seconds per stage, by stage name (missing: 0)
  double total_seconds = 0.0;                   ///< whole run (s)
  std::string started_utc;                      ///< ISO 8601 UTC start ("" = now)
};

/// Measures stage times from the runner's progress reports: a stage lasts from the end of the
/// previous one (its last report) to its own last report; the last stage ends at Finish().
/// Thread-safe. Not copyable (the wrapped callback refers to it).
class StageClock {
 public:
  /// Starts the clock now.
  StageClock();
  StageClock(const StageClock&) = delete;
  StageClock& operator=(const StageClock&) = delete;

  /// A progress callback that records the time and then calls `inner` (may be empty).
  ProgressFn Wrap(ProgressFn inner);
  /// The timings of `result`'s stages, ending now.
  JUnitTimings Finish(const RunResult& result) const;

 private:
  using Clock = std::chrono::steady_clock;
  mutable std::mutex mu_;
  Clock::time_point start_;
  std::string started_utc_;
  std::map<std::string, Clock::time_point> last_report_;
};

/// The JUnit XML text of a run whose results are stored in `db_path` (read back for the failing
/// points, boxes, mu peaks and HIL runs). Throws what the store's readers throw.
std::string JUnitXml(const CampaignSpec& spec, const RunResult& result,
                     const JUnitTimings& timings, const std::string& db_path);

/// Writes JUnitXml(...) to `path` (replaced atomically: written beside it, then renamed).
/// Throws std::runtime_error when the file cannot be written.
void WriteJUnit(const std::string& path, const CampaignSpec& spec, const RunResult& result,
                const JUnitTimings& timings, const std::string& db_path);

/// `text` escaped for XML character data and attribute values (&, <, >, ", ', and characters
/// XML 1.0 forbids replaced by '?').
std::string XmlEscape(const std::string& text);

}  // namespace clearance::cli
