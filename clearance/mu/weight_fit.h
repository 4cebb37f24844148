#pragma once
// Magnitude fit of a stable, minimum-phase uncertainty weight W_U(s) that covers a sampled bound
// l(w): |W_U(j w_k)| >= l_k at every grid frequency (seed 002 sec. III, after eq. 4).

#include <vector>

#include "clearance/lti/state_space.h"

namespace clearance::mu {

/// W(s) = gain * prod_i (s + zeros_i) / (s + poles_i), all zeros and poles real and > 0 (stable,
/// minimum phase, biproper). Plain value type.
struct ZpkWeight {
  double gain = 1.0;            ///< high-frequency gain, -
  std::vector<double> zeros;    ///< z_i > 0, rad/s (zeros at s = -z_i)
  std::vector<double> poles;    ///< p_i > 0, rad/s (poles at s = -p_i)

  /// |W(j w)| at w rad/s.
  double Magnitude(double w_rad_s) const;
  /// A minimal cascade realisation (states in section order). Input "y", output "w_u".
  StateSpace ToStateSpace() const;
};

/// Fits W of `order` first-order sections to log l(w) by Levenberg-Marquardt on log gain, log
/// zeros, log poles (under-coverage weighted 10x), then raises the gain so that |W| >= l on the
/// whole grid. Throws std::invalid_argument when sizes differ, order < 1, or no l is positive.
ZpkWeight FitCoveringWeight(const std::vector<double>& w_rad_s, const std::vector<double>& l, int order = 4);

}  // namespace clearance::mu
