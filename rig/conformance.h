#pragma once
// The SCAS conformance kit (`clearance conformance`, docs/conformance.md): flies a standard set
// of runs against whatever SCAS is attached to a rig domain and checks every answer against the
// numbered rules of docs/icd.md "SCAS implementation rules" (W, L, A, M, T), and the closed loop
// and the criteria verdicts against the reference SCAS on the same plant (the in-process rig:
// PlantEmulator + ScasStepper, bit-identical to rig-plant + rig-scas in lockstep).

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "clearance/campaign/campaign.h"
#include "rig/recording.h"
#include "rig/rig_client.h"

namespace clearrig::rig {

/// A broken rule: its id (docs/icd.md), the first step where it broke (-1: not tied to a
/// step) and what was seen. Plain struct.
struct RuleFinding {
  std::string rule;   ///< "L7", "M6", "C1", ...
  int64_t step = -1;  ///< plant step of the first frame that breaks it
  std::string what;   ///< e.g. "integrator 0.0123 but held 0.0120 (effector 0 saturated high, pushed further)"
};

/// What the law check saw in one run. Plain struct.
struct LawCheck {
  std::vector<RuleFinding> broken;  ///< one per rule, its first occurrence, in order of step
  int frames = 0;                   ///< frames answered and checked
  int held_frames = 0;              ///< frames with invalid inputs (L8)
  int windup_frames = 0;            ///< frames where L7 holds the integrator
};

/// Checks every answer of `rec` against rules A1 and L1-L9 on the frames the plant published
/// and the pilot commands they name, using the SCAS's own reported integrator (so each broken
/// rule is named where it first breaks, not where its effect shows). `tolerance` bounds
/// |command - rule| (%), `integrator_tolerance` the integrator (rad s) and the recorded error
/// (rad); 0 means bit-identical. Expects a complete recording (TraceGaps empty).
LawCheck CheckLawRules(const Recording& rec, double tolerance, double integrator_tolerance);

/// Rule C1: the first step at which the closed loop of `rec` differs from `reference`: plant
/// state, sensor values, integrator and recorded error beyond `tolerance` (relative:
/// |a - b| <= t max(1, |a|, |b|), the states have every unit and scale), commands beyond
/// `command_tolerance` (absolute, %); 0 means bit-identical. "" when none; `step`
/// receives that step.
std::string FirstDivergence(const Recording& rec, const Recording& reference, double tolerance, double command_tolerance,
                            int64_t* step);

/// One case of the kit and its outcome. Plain struct.
struct CaseResult {
  std::string name;                 ///< "nominal/named#0 (tilt_deg=15)", "saturation", ...
  std::string description;          ///< what it exercises
  std::vector<std::string> rules;   ///< the rules it checks
  std::vector<RuleFinding> broken;  ///< empty: passed
  std::string note;                 ///< what was measured (frames, held frames, deadline, ...)
  double seconds = 0.0;             ///< wall time
  bool passed() const { return broken.empty(); }
  /// No verdict: every finding is "RIG" (a run failed twice on the rig's side: the plant's
  /// real-time loop stalled, a trace block was lost), which is no rule of the SCAS.
  bool undetermined() const;
};

/// The kit's outcome.
struct ConformanceReport {
  std::string scas;                 ///< name of the SCAS node flown (its status name)
  std::vector<CaseResult> cases;
  bool passed() const;
  int failed_cases() const;      ///< cases not passed (undetermined ones included)
  int undetermined_cases() const;  ///< cases without a verdict (CaseResult::undetermined)
  /// The first finding of the first failing case (findings are in order of step within a case:
  /// the cause, before the findings that follow from it); null when all passed.
  const RuleFinding* first_broken(std::string* case_name = nullptr) const;
  /// The distinct rules broken, in order of first appearance.
  std::vector<std::string> broken_rules() const;
};

/// Options of a kit run. Plain struct.
struct ConformanceOptions {
  DdsNodeOptions dds;          ///< the rig's domain and profile (the driver's and the peer check's)
  double tolerance = 0.0;      ///< law rules' and closed-loop commands: |a - b| in % of authority; 0 = bit-identical
  double integrator_tolerance = 0.0;  ///< law rules' integrator (rad s) and recorded error (rad); 0 = bit-identical
  double trace_tolerance = 0.0;  ///< C1 closed loop (plant state, sensors) and C2 margins: |a - b| <= t max(1, |a|, |b|); 0 = bit-identical
  std::function<void(const CaseResult&)> on_case;  ///< called after each case (progress), may be empty
  const std::atomic<bool>* stop = nullptr;  ///< SIGTERM: stop after the case in flight
};

/// Flies the kit on the rig of `options.dds` (a plant and the SCAS under test must be up) for
/// the campaign's first hil stage (named points, its manoeuvres) and the behaviour cases
/// (saturation, dropout, non-finite sensor, frame drop and delay, frame divider, real time,
/// deadline offers, STOP/ABORT/RESET, status and liveliness). Throws clearance::InputError when
/// the campaign has no hil stage with named points, std::runtime_error when no SCAS is up.
ConformanceReport RunConformance(const clearance::CampaignSpec& spec, const ConformanceOptions& options);

/// The report as text (one line per case, each broken rule with its step) and as JUnit XML
/// (one testcase per case; a failure names the broken rules).
void PrintConformanceReport(const ConformanceReport& report, std::ostream& out);
std::string ConformanceJUnit(const ConformanceReport& report);

}  // namespace clearrig::rig
