#pragma once
// `clearance run --junit FILE`: stage times from the runner's progress and the run handed to the
// JUnit report of the comparison library (clearance/compare/junit.h, which says what it holds).

#include <chrono>
#include <map>
#include <mutex>
#include <string>

#include "clearance/campaign/campaign.h"
#include "clearance/compare/junit.h"
#include "clearance/runner/method.h"
#include "clearance/runner/runner.h"

namespace clearance::cli {

using compare::JUnitTimings;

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

/// What the JUnit report needs of a campaign and the runner's result (compare/junit.h).
compare::JUnitRun JUnitRunOf(const CampaignSpec& spec, const RunResult& result);

/// Writes the JUnit XML of the run (compare::JUnitXml, results read back from `db_path`) to
/// `path`, replaced atomically: written beside it, then renamed. Throws std::runtime_error when
/// the file cannot be written.
void WriteJUnit(const std::string& path, const CampaignSpec& spec, const RunResult& result,
                const JUnitTimings& timings, const std::string& db_path);

}  // namespace clearance::cli
