#pragma once
// An upper bound of mu(M(j w)) valid at EVERY w of a band [w_min, w_max], for
// M(s) = C (sI - A)^-1 B + D, from the scalings a grid sweep found (MuSweepResult).
//
// Method: Fan-Tits-Doyle bound at FIXED scalings (UpperBoundAt) made Lipschitz in M (Weyl), and
// ||M(jw) - M(jw0)|| bounded by the resolvent identity (Kato 1966, Perturbation Theory, I-5.2).
// For scalings (T, Gh) (D = T^* T, G = T^* Gh T), H(M) = Mh^* Mh + j (Gh Mh - Mh^* Gh),
// Mh = T M T^-1, beta(M)^2 = max(lambda_max(H(M)), 0) = UpperBoundAt(M)^2. With E = Mh - Mh0,
//   H(M) - H(M0) = E^* X + X^* E + E^* E,  X = Mh0 - j Gh,
//   |beta(M)^2 - beta(M0)^2| <= 2 ||X^* E|| + ||E||^2
//                            <= 2 eps (k ||M0|| + ||D^-1|| ||G||) + eps^2,  eps = k ||M - M0||,
//   k = sqrt(||D|| ||D^-1||)  (||T|| = ||D||^1/2, ||T^-1|| = ||D^-1||^1/2, ||Gh|| <= ||D^-1|| ||G||).
// On an interval around an anchor w0 (d = w - w0, R(w) = (jwI - A)^-1):
//   M(jw) - M(jw0) = C (R(w) - R(w0)) B = -j d C R(w) R(w0) B,
//   ||R(w)|| <= 1 / (sigma_min(j w0 I - A) - |d|)  (Weyl, when positive),
// so with P = T C, Q = B T^-1, R0 = R(w0), rho = |d| / (sigma_min - |d|):
//   ||X^* E|| <= rho min(||X^* P|| ||R0 Q||, ||X^* P R0|| ||Q||),
//   ||E||     <= rho min(||P|| ||R0 Q||, ||P R0|| ||Q||)
// (the factored form of the same bound; each factor is at most the general one). Every grid
// interval is split between its two end anchors where their bounds balance; where the bound
// exceeds the target, or sigma_min - |d| <= 0, the interval is bisected (new anchor at the
// midpoint, scalings the better of the ends', re-optimised (warm, then cold) only when both are
// too loose), up to a bounded depth; an interval still uncovered makes the certificate +inf.

#include <vector>

#include <Eigen/Dense>

#include "clearance/lti/state_space.h"
#include "clearance/mu/block_structure.h"
#include "clearance/mu/mu_bounds.h"
#include "clearance/mu/sweep.h"

namespace clearance::mu {

/// Settings of the band certificate. Plain config struct.
struct BandCertificateOptions {
  /// Intervals are bisected until their bound is <= (1 + relative_target) * target, target the
  /// sweep's peak (raised to an anchor's own value where that is larger).
  double relative_target = 1e-3;
  int max_depth = 30;                ///< bisection levels per grid interval
  int max_anchors = 50000;           ///< total anchors (grid + added); beyond: stop refining (bound kept)
  int max_reoptimised = 60;          ///< anchors whose scalings may be re-optimised (MuUpperBound, warm)
  /// Relative allowance added for rounding in M(j w0) and the eigenvalue problem.
  double rounding_allowance = 1e-9;
  MuOptions mu;                      ///< options of the re-optimisations
};

/// The certificate. Plain value type.
struct BandCertificate {
  double value = 0.0;         ///< mu(M(j w)) <= value for every w in [w_min, w_max] (+inf: not certified)
  double w_rad_s = 0.0;       ///< an anchor of the interval holding the maximum (any within the target)
  /// Largest bound at an anchor (UpperBoundAt at its scalings): an upper bound at that frequency
  /// only, >= the sweep's peak; above it when the sweep missed a higher peak between grid points.
  double anchor_peak = 0.0;
  double anchor_peak_w_rad_s = 0.0;  ///< where anchor_peak is, rad/s
  int intervals = 0;          ///< grid intervals covered
  int splits = 0;             ///< bisections (anchors added)
  int reoptimised = 0;        ///< anchors whose scalings were re-optimised
  int uncovered = 0;          ///< sub-intervals left uncovered at max_depth (value +inf if > 0)
};

/// Certifies mu over [sweep.w_rad_s.front(), sweep.w_rad_s.back()] from the sweep's per-grid
/// scalings (and its peak's, as an extra anchor). `g` is the system the sweep evaluated
/// (M(jw) = C (jwI - A)^-1 B + D). Throws std::invalid_argument when the sweep has no
/// scalings, g does not match the structure, or a grid frequency is a pole.
BandCertificate CertifyMuOnBand(const StateSpace& g, const BlockStructure& s, const MuSweepResult& sweep,
                                const BandCertificateOptions& opt = {});

}  // namespace clearance::mu
