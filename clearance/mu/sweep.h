#pragma once
// Frequency sweeps of mu bounds and scalar gains on a log grid, with a golden-section refinement
// around every local maximum so that a peak between grid points is not missed.

#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "clearance/mu/mu_bounds.h"

namespace clearance::mu {

/// Grid and refinement settings. Plain config struct.
struct SweepOptions {
  double w_min_rad_s = 1e-2;     ///< first grid frequency, rad/s
  double w_max_rad_s = 1e2;      ///< last grid frequency, rad/s
  int points = 300;              ///< log-spaced grid points
  int max_peaks = 3;             ///< local maxima refined (largest first)
  int refine_iterations = 30;    ///< maximum golden-section steps per peak (on log w)
  /// MuSweep's refinement stops once the bracket on log w is narrower than this (2e-5: the peak
  /// frequency to 1e-5 relative, ~17 steps from a 2-grid-spacing bracket of the default grid).
  double refine_tolerance_log_w = 2e-5;
  bool lower_at_peak = true;     ///< compute the lower bound (and worst Delta) at the peak
  /// Peak search only: at a grid frequency the upper-bound optimisation stops once it certifies a
  /// value below the largest grid value so far (MuSweepResult::upper then holds valid but not
  /// tightest bounds away from the peak; the peak itself is unaffected). false: exact curves.
  bool peak_only = false;
  MuOptions mu;                  ///< options of each bound computation
};

/// The maximum of a function of frequency. Plain value type.
struct Peak {
  double value = 0.0;   ///< maximum found (grid and refinement)
  double w_rad_s = 0.0; ///< frequency of the maximum, rad/s
};

/// Result of a mu sweep. Plain value type.
struct MuSweepResult {
  std::vector<double> w_rad_s;  ///< the grid, rad/s
  std::vector<double> upper;    ///< upper bound at each grid frequency
  /// The scalings certifying upper[i] (UpperBound::scalings layout; UpperBoundAt(m(w_i), s,
  /// scalings[i]) == upper[i]). With peak_only only the polished points' are optimised: the
  /// others are Osborne's or a polished neighbour's (see polished).
  std::vector<Eigen::VectorXd> scalings;
  std::vector<bool> polished;   ///< grid points whose upper bound was optimised (all without peak_only)
  Peak peak;                    ///< refined peak of the upper bound
  Eigen::VectorXd peak_scalings;  ///< scalings certifying peak.value at peak.w_rad_s
  MuResult at_peak;             ///< both bounds at the peak frequency (lower only if requested)
  int skipped = 0;              ///< peak_only: grid points certified by a cheap bound, not optimised
  int peak_rechecks = 0;        ///< peak_only: refinement points re-optimised cold after the peak's
                                ///< cold re-check (so the peak is >= mu at every evaluated frequency)
};

/// A matrix-valued function of frequency (rad/s), e.g. M(j w) of an LFT.
using MatrixOfFrequency = std::function<Eigen::MatrixXcd(double w_rad_s)>;

/// n log-spaced frequencies from opt.w_min_rad_s to opt.w_max_rad_s. Throws std::invalid_argument
/// unless 0 < w_min < w_max and points >= 2.
std::vector<double> LogGrid(const SweepOptions& opt);

/// Refines the maxima of f given its values on `grid`: golden-section search on log w between the
/// neighbours of each of the `max_peaks` largest local maxima. Returns the best point found.
Peak RefinePeak(const std::function<double(double)>& f, const std::vector<double>& grid,
                const std::vector<double>& values, int max_peaks, int iterations);

/// RefinePeak with a floor: f(w, floor) may return any value below `floor` when its true value
/// is below it (an early-stopped certified bound); floor is at least the retained golden-section
/// point's value, 0 at the first evaluation of the largest maximum and the best value so far for
/// the others. `candidates` (may be null) marks the grid points that may be refined as local
/// maxima (e.g. only fully optimised ones). Each search stops after `iterations` steps or when
/// its bracket on log w is narrower than `tolerance_log_w` (0: always `iterations` steps).
Peak RefinePeaks(const std::function<double(double w_rad_s, double floor)>& f, const std::vector<double>& grid,
                 const std::vector<double>& values, int max_peaks, int iterations,
                 const std::vector<bool>* candidates, double tolerance_log_w = 0.0);

/// Upper bound of mu on the grid (warm-started from the previous frequency and re-checked cold
/// where the warm value stalls; lazy when opt.peak_only), refined peak, and both bounds at the
/// peak. Throws what m or MuUpperBound throw.
MuSweepResult MuSweep(const MatrixOfFrequency& m, const BlockStructure& s, const SweepOptions& opt);

}  // namespace clearance::mu
