#pragma once
// H-infinity norm of a stable continuous-time system, ||G||_inf = sup_w sigma_max(G(jw)).
// Method: Bruinsma & Steinbuch, "A fast algorithm to compute the H-infinity norm of a transfer
// function matrix", Systems & Control Letters 14, 1990 (the quadratically convergent refinement
// of Boyd, Balakrishnan & Kabamba, Math. Control Signals Systems 2, 1989): gamma is a singular
// value of G(jw) iff jw is an eigenvalue of the Hamiltonian H(gamma); the lower bound is raised
// to the largest sigma_max at the midpoints of the imaginary-axis eigenvalue intervals until
// H((1 + 2 tol) gamma_lb) has no imaginary-axis eigenvalue.

#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "clearance/lti/state_space.h"

namespace clearance {

/// Options of HinfNorm.
struct HinfOptions {
  double rel_tol = 1e-7;   ///< relative accuracy of the norm: result in [true/(1+2 rel_tol), true]
  /// An eigenvalue lambda of H(gamma) counts as on the imaginary axis when
  /// |Re lambda| <= imag_tol * max(1, |lambda|) and some singular value of G(j Im lambda) is
  /// within verify_tol * gamma of gamma. The eigenvalues of H(gamma) are ill-conditioned when
  /// gamma is close to sigma_max(D) (R = D^T D - gamma^2 I nearly singular): real crossings were
  /// seen with |Re lambda| / |lambda| ~ 1e-6 .. 1e-5 (a QTW N11 with |D| 0.3 % below the norm),
  /// so the axis test is loose and the singular-value check rejects what is far from a crossing.
  /// A spurious crossing only costs an iteration; a missed one would return a low norm.
  double imag_tol = 1e-4;
  double verify_tol = 1e-2;  ///< relative, see imag_tol
  int max_iterations = 60;  ///< cap on gamma updates (typically 3..8 are needed)
};

/// Result of HinfNorm.
struct HinfResult {
  /// ||G||_inf (a lower bound within rel_tol of the true value, attained at peak_rad_s);
  /// +infinity when A is not stable (see `stable`).
  double value = 0.0;
  /// The level at which the Hamiltonian test found no crossing (inside the band for
  /// HinfNormOnBand): sigma_max < checked_level on the whole range, the certified bound
  /// (>= value, ~(1 + 2 rel_tol) value). +infinity when the iteration stopped without such a
  /// test (stagnation on crossings left, max_iterations, unstable, or a zero start level): then
  /// value is attained but nothing above it is proven.
  double checked_level = std::numeric_limits<double>::infinity();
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

/// sup of sigma_max(G(jw)) over the band w_lo <= w <= w_hi (rad/s), by the same iteration with
/// the imaginary-axis eigenvalues of H(gamma) restricted to the band and the band's ends among
/// the test frequencies: value is attained at peak_rad_s and sigma_max <= (1 + 2 rel_tol) value
/// on the whole band (no crossing of that level inside it). G need not be stable, only free of
/// poles on the band; `stable` reports A's stability. The level may be below sigma_max(D) (H is
/// defined unless gamma is a singular value of D, then it is nudged up by 4 rel_tol). Throws
/// std::invalid_argument on bad dimensions, options or band (need 0 <= w_lo <= w_hi, finite),
/// std::domain_error when a band frequency is a pole.
HinfResult HinfNormOnBand(const StateSpace& g, double w_lo, double w_hi, const HinfOptions& options = {});

/// True when gamma is (to 1e-9 relative) a singular value of g.d: there R = D^T D - gamma^2 I
/// or S = D D^T - gamma^2 I is singular and H(gamma) is undefined (below sigma_max(D) they are
/// indefinite, which is fine).
bool IsSingularValueOfFeedthrough(const StateSpace& g, double gamma);

/// The frequencies w >= 0 (ascending, rad/s) at which gamma is a singular value of G(jw): the
/// imaginary-axis eigenvalues j w of the Hamiltonian H(gamma). Requires gamma > 0 and not a
/// singular value of D (throws std::invalid_argument otherwise, and on bad dimensions).
std::vector<double> SingularValueCrossings(const StateSpace& g, double gamma, const HinfOptions& options = {});

}  // namespace clearance
