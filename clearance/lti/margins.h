#pragma once
// Classical stability margins of a SISO loop and the MIL-HDBK-1797 pitch-attitude bandwidth
// criterion. Method: the continuous (unwrapped) phase and the gain in dB are sampled on a dense
// logarithmic grid; every sign change of |L| - 1 and of phase - (-180 + k 360) is refined by
// bisection in log w (to ~1e-13 relative), evaluating L(jw) exactly there (Hessenberg solve).

#include <complex>
#include <functional>
#include <limits>
#include <vector>

#include "clearance/lti/state_space.h"

namespace clearance {

/// A SISO frequency response w (rad/s) -> L(jw). May throw; exceptions propagate.
using FrequencyFunction = std::function<std::complex<double>(double w_rad_s)>;

/// Frequency grid of the margin and bandwidth searches.
struct MarginOptions {
  double w_min_rad_s = 0.0;     ///< lowest grid frequency (rad/s); 0 = automatic from the poles
  double w_max_rad_s = 0.0;     ///< highest grid frequency (rad/s); 0 = automatic from the poles
  int points_per_decade = 200;  ///< grid density; more resolves lightly damped modes better
};

/// One crossover: frequency and the margin read there.
struct Crossover {
  double w_rad_s = 0.0;  ///< crossover frequency (rad/s)
  double margin = 0.0;   ///< gain margin (dB) or phase margin (deg), signed
};

/// Gain and phase margins of a loop L (negative feedback u = -L y is assumed).
struct Margins {
  /// Worst gain margin (dB): the phase crossover whose |margin| is smallest, 20 log10(1/|L|).
  /// +infinity when the phase never crosses -180 + k 360 deg (no phase crossover).
  double gain_margin_db = std::numeric_limits<double>::infinity();
  /// Phase-crossover frequency of the worst gain margin (rad/s); NaN when there is none.
  double phase_crossover_rad_s = std::numeric_limits<double>::quiet_NaN();
  /// Worst phase margin (deg): the gain crossover whose |margin| is smallest, 180 + arg L wrapped
  /// to (-180, 180]. +infinity when |L| never crosses 1 (no gain crossover).
  double phase_margin_deg = std::numeric_limits<double>::infinity();
  /// Gain-crossover frequency of the worst phase margin (rad/s); NaN when there is none.
  double gain_crossover_rad_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<Crossover> phase_crossovers;  ///< every phase crossover, ascending w, margin in dB
  std::vector<Crossover> gain_crossovers;   ///< every gain crossover, ascending w, margin in deg

  /// True when there is no phase crossover (gain margin infinite).
  bool gain_margin_infinite() const { return phase_crossovers.empty(); }
  /// True when there is no gain crossover (phase margin infinite).
  bool phase_margin_infinite() const { return gain_crossovers.empty(); }
};

/// Margins of the loop given by its frequency response on [w_min, w_max] (both required > 0).
/// The continuous phase starts in (-270, 90] deg at w_min (a lag reads as negative).
/// Throws std::invalid_argument on a bad grid.
Margins ComputeMargins(const FrequencyFunction& loop, const MarginOptions& options);

/// Margins of a SISO loop transfer L(s) given as a state-space system. The automatic grid spans
/// two decades beyond the poles and is widened until |L| < 1 at its top end.
/// Throws std::invalid_argument unless loop is 1x1; std::domain_error if a grid point is a pole.
Margins ComputeMargins(const StateSpace& loop, const MarginOptions& options = {});

/// MIL-HDBK-1797 pitch-attitude bandwidth and phase delay (seed 000, sec. 4.2.2 and footnote 3):
/// the bandwidth is "the highest frequency at which the phase margin is at least 45 deg and the
/// gain margin is at least 6 dB" of the attitude response theta/theta_cmd (or theta/stick), read
/// as if the pilot closed a pure-gain loop around it:
///   w_bw_phase = the frequency where the phase is -135 deg (45 deg phase margin),
///   w_bw_gain  = the frequency below w180 where the gain is 6 dB above |G(j w180)|
///                (6 dB gain margin), w180 = the frequency where the phase is -180 deg,
///   w_bw       = min(w_bw_gain, w_bw_phase),
///   tau_p      = -(phi(2 w180) + 180 deg) / (57.3 * 2 w180)  (s), phi in deg, continuous phase.
/// 57.3 is the degree-per-radian factor; the code uses 180/pi exactly.
struct PitchBandwidth {
  double bandwidth_rad_s = 0.0;  ///< w_bw = min(gain, phase) (rad/s)
  /// w_bw_phase (rad/s); +infinity when the phase never reaches -135 deg on the grid, 0 when it
  /// starts at or below -135 deg.
  double phase_bandwidth_rad_s = std::numeric_limits<double>::infinity();
  /// w_bw_gain (rad/s); +infinity when w180 does not exist, 0 when the gain is below
  /// |G(j w180)| + 6 dB at every frequency below w180.
  double gain_bandwidth_rad_s = std::numeric_limits<double>::infinity();
  /// w180 (rad/s); NaN when the phase never reaches -180 deg on the grid.
  double w180_rad_s = std::numeric_limits<double>::quiet_NaN();
  /// tau_p (s); NaN when w180 does not exist (the criterion is then undefined).
  double phase_delay_s = std::numeric_limits<double>::quiet_NaN();
  bool gain_limited = false;  ///< true when w_bw_gain < w_bw_phase
};

/// Pitch bandwidth and phase delay of an attitude frequency response. The phase is unwrapped
/// continuously from w_min, starting in (-270, 90] deg. The grid must reach 2 w180 for tau_p.
/// Throws std::invalid_argument on a bad grid.
PitchBandwidth ComputePitchBandwidth(const FrequencyFunction& attitude, const MarginOptions& options);

/// As above for a SISO state-space attitude response (theta/theta_cmd or theta/stick); the
/// automatic grid is widened until it reaches 2 w180 (up to 1e6 rad/s).
/// Throws std::invalid_argument unless 1x1; std::domain_error if a grid point is a pole.
PitchBandwidth ComputePitchBandwidth(const StateSpace& attitude, const MarginOptions& options = {});

}  // namespace clearance
