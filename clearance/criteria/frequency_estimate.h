#pragma once
// Frequency response estimated from a flown or simulated record (a frequency sweep).

#include <complex>
#include <vector>

#include "clearance/criteria/criterion.h"

namespace clearance {

/// Empirical transfer-function estimate response/command at each frequency (Hz): the ratio of
/// the Fourier transforms of the two signals over the record (ETFE, Ljung, "System
/// Identification: Theory for the User", 2nd ed., 1999, sec. 6.3). The command is integrated
/// exactly as held between samples (the rig's and the model's zero-order hold), the response by
/// the trapezoidal rule. Exact, up to quadrature, for a linear system that starts at rest and
/// whose response has decayed by the end of the record; a frequency where the command has no
/// energy gives a meaningless ratio (use frequencies inside the sweep band). Returns NaN for a
/// record of fewer than 2 samples.
std::vector<std::complex<double>> EstimateFrequencyResponse(const ResponseTrace& trace,
                                                            const std::vector<double>& frequencies_hz);

/// Default analysis frequencies of a sweep from f0_hz to f1_hz: `points` log-spaced between
/// f0 + 10 % and f1 - 10 % of the band (the chirp's spectrum is flat there, it rolls off at the
/// edges).
std::vector<double> SweepAnalysisFrequencies(double f0_hz, double f1_hz, int points);

}  // namespace clearance
