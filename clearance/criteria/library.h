#pragma once
// The criteria library: building criteria from campaign entries.
//
//   type: d_region             region: [ {half_plane: {sigma: 0.1}}, {sector: {zeta_min: 0.3}},
//                                        {disk: {radius: 50}}, {band: {wn: [0.5, 20]}} ]
//   type: modal                short_period: {wn: [4, 6], zeta: [0.5, 0.9]}, phugoid: {...}
//   type: margins              gain_margin_db: 6, phase_margin_deg: 45
//   type: bandwidth            bandwidth_rad_s: [2.5, 5], phase_delay_s: [0, 0.05]
//   type: weighted_sensitivity weights: WP0  |  weight: {k_hf: 0.3, z: 1.2, p: 0.005}
//   type: step_response        amplitude_rad, duration_s, dt_s, overshoot_pct, rise_time_s,
//                              settling_time_s, settling_band_pct, steady_state_error, envelope
//   type: doublet_response     return_band_pct, return_time_s, peak_pct, dt_s  (hil doublets)
//   type: frequency_response   frequencies_hz | points, gain_error_db, phase_error_deg, peak_db,
//                              dt_s  (hil sweeps; clearance/criteria/manoeuvre_criteria.h)

#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "clearance/criteria/criterion.h"
#include "clearance/geometry/d_region.h"
#include "clearance/util/yaml_view.h"

namespace clearance {

/// The criterion type keywords accepted in campaign files.
const std::vector<std::string>& CriterionTypes();

/// Builds one criterion from its campaign entry (a map with `name`, `type` and the type's keys).
/// Throws InputError at the offending node for unknown types/keys or bad values.
CriterionPtr ParseCriterion(const YamlView& entry);

/// Parses a D region: a list of primitives (intersection) or a single primitive map.
/// Throws InputError at the offending node.
geometry::DRegion ParseDRegion(const YamlView& node);

/// Criterion: every closed-loop eigenvalue in the D region. Margin: worst pole's margin (1/s).
CriterionPtr MakeDRegionCriterion(std::string name, geometry::DRegion region);

/// Window on one mode's natural frequency and damping (NaN bounds = unbounded).
struct ModeWindow {
  std::string mode;             ///< "short_period" | "phugoid"
  double wn_min_rad_s = 0.0, wn_max_rad_s = 0.0;  ///< natural frequency window (rad/s)
  double zeta_min = 0.0, zeta_max = 0.0;          ///< damping window
  bool has_wn = false, has_zeta = false;          ///< which windows apply
};
/// Criterion: modal specification (seed 000 S_RGS). Margin: the smallest distance to a window
/// edge as a fraction of that window's width (-1 when the mode is absent).
CriterionPtr MakeModalCriterion(std::string name, std::vector<ModeWindow> windows);

/// Criterion: classical margins at the loop-break point. Margin: min((GM-GMmin)/GMmin,
/// (PM-PMmin)/PMmin) (fractions of the requirement).
CriterionPtr MakeMarginsCriterion(std::string name, double gain_margin_db, double phase_margin_deg);

/// Criterion: MIL-HDBK-1797 pitch-attitude bandwidth and phase delay windows (seed 000 S_RPRA).
/// Margin: smallest distance to a window edge as a fraction of that window's width.
CriterionPtr MakeBandwidthCriterion(std::string name, double bw_min_rad_s, double bw_max_rad_s,
                                    double tau_min_s, double tau_max_s);

/// Criterion: || W_S S ||_inf <= 1 (seed 002 nominal performance). `weight_set` names a model
/// weight set (looked up through LoopPoint::weight); otherwise `explicit_weight` is used.
/// Margin: 1 - || W_S S ||_inf (-).
CriterionPtr MakeWeightedSensitivityCriterion(std::string name, std::string weight_set,
                                              StateSpace explicit_weight);

/// Step-response requirements on the command -> attitude channel (NaN = not required).
struct StepSpec {
  double amplitude_rad = 0.1;      ///< step size (rad)
  double duration_s = 10.0;        ///< simulated/flown duration (s)
  double dt_s = 0.01;              ///< simulation sample period (s)
  double overshoot_pct = NAN;      ///< maximum overshoot (% of the step)
  double rise_time_s = NAN;        ///< maximum 10-90 % rise time (s)
  double settling_time_s = NAN;    ///< maximum settling time into the band (s)
  double settling_band_pct = 5.0;  ///< settling band (% of the step)
  double steady_state_error = NAN; ///< maximum |1 - y_final/step| (fraction)
  /// Envelope points (t_s, lo, hi) as fractions of the step, linearly interpolated; empty = none.
  std::vector<std::array<double, 3>> envelope;
};
/// Metrics of one step response (as fractions/percent of the step amplitude).
struct StepMetrics {
  double overshoot_pct = 0.0;       ///< (max - final)/step * 100, >= 0
  double rise_time_s = NAN;         ///< 10 % to 90 % of the final value (NaN: never reached)
  double settling_time_s = NAN;     ///< last time outside the band (NaN: never settles)
  double steady_state_error = 0.0;  ///< |1 - final/step|
  double envelope_margin = INFINITY;  ///< min distance to the envelope (fraction of step)
};
/// Computes the step metrics of a trace for `spec`. The final value is the mean of the last 5 %.
StepMetrics ComputeStepMetrics(const ResponseTrace& trace, const StepSpec& spec);
/// Criterion: step-response requirements. Margin: the smallest normalised distance over the
/// required metrics (fraction of each requirement).
CriterionPtr MakeStepResponseCriterion(std::string name, StepSpec spec);

}  // namespace clearance
