#pragma once
// The clearance regression gate as a library: compares two stored runs stage by stage (matched
// by name and method) and criterion by criterion:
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
// The report is one JSON document: `clearance compare --json` prints it, FormatCompareReport
// renders it as text, and GET /api/v1/compare serves it (docs/ci.md, docs/api.md).

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "clearance/compare/campaign_relation.h"
#include "clearance/compare/stored_run.h"

namespace clearance::compare {

/// Settings of a comparison.
struct CompareOptions {
  double tolerance_area = 0.0;         ///< lost cleared fraction of a stage box tolerated (0..1)
  double tolerance_probability = 0.0;  ///< significant probability drop tolerated (0..1)
  bool allow_different = false;        ///< compare matching stages of different campaigns
  int max_listed = 10;                 ///< changed points/boxes listed per criterion
};

/// The full comparison report (see docs/ci.md for its fields). "comparable" false means the
/// campaigns differ beyond the control law and allow_different was not set (no stage compared).
nlohmann::json CompareRuns(const StoredRun& baseline, const StoredRun& candidate,
                           const CompareOptions& options);

/// The report as human-readable text (one line per criterion, changed points indented).
std::string FormatCompareReport(const nlohmann::json& report);

/// Exit status of `clearance compare` for a report.
inline constexpr int kCompareOk = 0;             ///< compared, no regression (or not gated)
inline constexpr int kCompareNotComparable = 2;  ///< the campaigns are not comparable
inline constexpr int kCompareRegression = 3;     ///< a regression, and the gate is on

/// kCompareNotComparable when not comparable, kCompareRegression when `fail_on_regression`
/// and the report has a regression, else kCompareOk.
int CompareExitCode(const nlohmann::json& report, bool fail_on_regression);

}  // namespace clearance::compare
