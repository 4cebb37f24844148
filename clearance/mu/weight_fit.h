#pragma once
// Magnitude fits of a stable, minimum-phase uncertainty weight W_U(s) that covers a sampled bound
// l(w): |W_U(j w_k)| >= l_k at every grid frequency (seed 002 sec. III, after eq. 4).
//   FitCoveringWeight: least squares on log |W| (the seed's "satisfactory fitting"), then the gain
//     raised until it covers; loose where l has a shape the weight cannot follow.
//   FitBandWeight: minimax placement of log |W| inside a band l_k <= |W_k| <= u_k (log-magnitude
//     Chebyshev with a one-sided constraint), by the least-pth / log-sum-exp smoothing of the
//     minimax objective with continuation (Bandler & Charalambous, "Practical least pth
//     optimization of networks", IEEE Trans. MTT 20(12), 1972) and BFGS, from several starts.

#include <vector>

#include "clearance/lti/state_space.h"

namespace clearance::mu {

/// A second-order section (s^2 + 2 zeta_z wn_z s + wn_z^2) / (s^2 + 2 zeta_p wn_p s + wn_p^2):
/// all parameters > 0, so its zeros and poles are in the open left half plane (minimum phase,
/// stable); zeta >= 1 gives two real roots. Plain value type.
struct SecondOrderSection {
  double wn_zero = 1.0;    ///< rad/s
  double zeta_zero = 1.0;  ///< -
  double wn_pole = 1.0;    ///< rad/s
  double zeta_pole = 1.0;  ///< -
};

/// W(s) = gain * prod_i (s + zeros_i) / (s + poles_i) * prod_k section_k(s), all zeros and poles
/// real and > 0, every section's parameters > 0 (stable, minimum phase, biproper; high-frequency
/// gain = gain). Plain value type.
struct ZpkWeight {
  double gain = 1.0;            ///< high-frequency gain, -
  std::vector<double> zeros;    ///< z_i > 0, rad/s (zeros at s = -z_i)
  std::vector<double> poles;    ///< p_i > 0, rad/s (poles at s = -p_i)
  std::vector<SecondOrderSection> sections;  ///< second-order sections after the first-order ones

  /// Number of states (poles): zeros.size() + 2 sections.size().
  int order() const { return static_cast<int>(poles.size() + 2 * sections.size()); }

  /// |W(j w)| at w rad/s.
  double Magnitude(double w_rad_s) const;
  /// A minimal cascade realisation (states in section order). Input "y", output "w_u".
  StateSpace ToStateSpace() const;
};

/// Fits W of `order` first-order sections to log l(w) by Levenberg-Marquardt on log gain, log
/// zeros, log poles (under-coverage weighted 10x), then raises the gain so that |W| >= l on the
/// whole grid. Throws std::invalid_argument when sizes differ, order < 1, or no l is positive.
ZpkWeight FitCoveringWeight(const std::vector<double>& w_rad_s, const std::vector<double>& l, int order = 4);

/// Result of FitBandWeight. Plain value type.
struct BandFit {
  ZpkWeight weight;            ///< |W(j w_k)| >= l_k at every given frequency
  /// max_k log(|W_k| / l_k) / log(u_k / l_k): 0 = on l everywhere it matters, <= 1 inside the band.
  double band_position = 0.0;
  int evaluations = 0;         ///< objective evaluations spent
};

/// Fits W of order 2 * sections (second-order sections, real or complex roots) so that
/// l_k <= |W(j w_k)| everywhere and max_k log(|W_k| / l_k) / log(u_k / l_k) is as small as the
/// search finds. The gain is the smallest that covers l on the given grid (so coverage is exact
/// there); the shape minimises the smoothed maximum band position (log-sum-exp, continuation
/// alpha = 10 .. 640), BFGS from a spread of starts, the most promising continued. Every zero
/// and pole magnitude lies in [corner_lo, corner_hi] (<= 0: the grid's first / last frequency),
/// so beyond that range |W| is flat to within the corners' asymptotes (a factor sqrt(1 + (c/w)^2)
/// per corner). Requires u_k > l_k > 0 (a band 1e-6 wide in log is used where u_k is not).
/// Throws std::invalid_argument when sizes differ or are empty, sections < 1, some l_k <= 0, or
/// the corner range is empty.
BandFit FitBandWeight(const std::vector<double>& w_rad_s, const std::vector<double>& l, const std::vector<double>& u,
                      int sections = 2, double corner_lo_rad_s = 0.0, double corner_hi_rad_s = 0.0);

}  // namespace clearance::mu
