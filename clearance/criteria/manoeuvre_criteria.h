#pragma once
// Criteria judging a hil stage's doublets and frequency sweeps (docs/hil.md), on the rig's true
// attitude and on the linear model flying the same manoeuvre.
//
//   type: doublet_response     return_band_pct, return_time_s, peak_pct, dt_s
//   type: frequency_response   frequencies_hz | points, gain_error_db, phase_error_deg, peak_db, dt_s

#include <cmath>
#include <string>
#include <vector>

#include "clearance/criteria/criterion.h"
#include "clearance/util/yaml_view.h"

namespace clearance {

/// Doublet requirements (NaN = not required); fractions of the doublet amplitude A.
struct DoubletSpec {
  double return_band_pct = 10.0;  ///< the attitude has returned when |theta| <= band (% of A) for good
  double return_time_s = NAN;     ///< maximum return time after the doublet ends (s)
  double peak_pct = NAN;          ///< maximum attitude excursion max|theta| (% of A)
  double dt_s = 0.01;             ///< model simulation sample period (s)
};
/// Metrics of one doublet response.
struct DoubletMetrics {
  double return_time_s = NAN;  ///< time after the doublet ends until |theta| stays in the band (NaN: never)
  double peak_pct = NAN;       ///< max |theta| over the record (% of A)
};
/// Doublet metrics of `trace` (times from the onset) for manoeuvre `m`; the crossing into the
/// band is interpolated linearly between samples.
DoubletMetrics ComputeDoubletMetrics(const ResponseTrace& trace, const ManoeuvreSpec& m, const DoubletSpec& spec);
/// Criterion: doublet requirements. Margin: the smallest (limit - value) / limit.
CriterionPtr MakeDoubletCriterion(std::string name, DoubletSpec spec);

/// Frequency-response requirements on theta/theta_cmd from a sweep (NaN = not required).
struct FrequencyResponseSpec {
  std::vector<double> frequencies_hz;  ///< analysis frequencies; empty = `points` inside each sweep's band
  int points = 6;                      ///< default analysis frequencies (SweepAnalysisFrequencies)
  double gain_error_db = NAN;    ///< max |gain - model gain| (dB) over the frequencies
  double phase_error_deg = NAN;  ///< max |phase - model phase| (deg, wrapped to +-180)
  double peak_db = NAN;          ///< max estimated |T| (dB): the resonance peak bound
  double dt_s = 0.01;            ///< model simulation sample period (s)
};
/// One analysis frequency.
struct FrequencyPoint {
  double frequency_hz = 0.0;
  double gain_db = NAN, phase_deg = NAN;              ///< estimated from the record
  double model_gain_db = NAN, model_phase_deg = NAN;  ///< the linear model's analytic T(j w)
};
/// Metrics of one sweep: the points, their worst errors and the estimated peak.
struct FrequencyResponseMetrics {
  std::vector<FrequencyPoint> points;
  double gain_error_db = NAN;    ///< max over the points (NaN without a model)
  double phase_error_deg = NAN;  ///< max over the points (NaN without a model)
  double peak_db = NAN;          ///< max estimated gain (dB)
};
/// Frequency-response metrics of `trace` for sweep `m`; `model` (may be null) gives the
/// analytic response compared with.
FrequencyResponseMetrics ComputeFrequencyResponseMetrics(const ResponseTrace& trace, const ManoeuvreSpec& m,
                                                         const FrequencyResponseSpec& spec, const StateSpace* model);
/// Criterion: sweep requirements. Margin: the smallest (limit - value) / limit.
CriterionPtr MakeFrequencyResponseCriterion(std::string name, FrequencyResponseSpec spec);

/// Builds a doublet_response / frequency_response criterion from its entry (keys after name and
/// type). Throws InputError at the offending field.
CriterionPtr ParseManoeuvreCriterion(const std::string& name, const std::string& type, const YamlView& entry);

/// Analysis frequencies of `spec` for sweep `m`.
std::vector<double> AnalysisFrequencies(const FrequencyResponseSpec& spec, const ManoeuvreSpec& m);

}  // namespace clearance
