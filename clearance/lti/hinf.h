#pragma once
// H-infinity norm of a stable continuous-time system, ||G||_inf = sup_w sigma_max(G(jw)).
// Method: Bruinsma & Steinbuch, "A fast algorithm to compute the H-infinity norm of a transfer
// function matrix", Systems & Control Letters 14, 1990 (the quadratically convergent refinement
// of Boyd, Balakrishnan & Kabamba, Math. Control Signals Systems 2, 1989): gamma is a singular
// value of G(jw) iff jw is an eigenvalue of the Hamiltonian H(gamma); the lower bound is raised
// to the largest sigma_max at the midpoints of the imaginary-axis eigenvalue intervals until
// H((1 + 2 tol) gamma_lb) has no imaginary-axis eigenvalue.

#include <Eigen/Dense>

#include "clearance/lti/state_space.h"

namespace clearance {

/// Options of HinfNorm.
struct HinfOptions {
  double rel_tol = 1e-7;   ///< relative accuracy of the norm: result in [true/(1+2 rel_tol), true]
  /// An eigenvalue lambda of H(gamma) counts as on the imaginary axis when
  /// |Re lambda| <= imag_tol * max(1, |lambda|).
  double imag_tol = 1e-8;
  int max_iterations = 60;  ///< cap on gamma updates (typically 3..8 are needed)
};

/// Result of HinfNorm.
struct HinfResult {
  /// ||G||_inf (a lower bound within rel_tol of the true value, attained at peak_rad_s);
  /// +infinity when A is not stable (see `stable`).
  double value = 0.0;
  /// Frequency (rad/s) where value is attained; +infinity when the supremum is at w -> inf
  /// (value = sigma_max(D)); NaN when not stable.
  double peak_rad_s = 0.0;
  bool stable = true;  ///< false when some Re(lambda(A)) >= -1e-12 * max(1, ||A||_1)
  int iterations = 0;  ///< number of Hamiltonian eigenvalue problems solved
};

/// H-infinity norm and peak frequency of g (any D, MIMO). An unstable (or marginally stable)
/// g returns value = +infinity, stable = false rather than throwing, so clearance criteria can
/// treat it as a failed performance check. Throws std::invalid_argument on bad dimensions or
/// options.
HinfResult HinfNorm(const StateSpace& g, const HinfOptions& options = {});

}  // namespace clearance
