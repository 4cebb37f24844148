#pragma once
// Seed 002 robustness workflow at one QTW design point: inverse multiplicative uncertainty on the
// u_CAS -> q channel (eqs. 2-12), fitted weight W_U, augmented plant (eq. 42) closed with the
// PI + rate SCAS by a lower LFT, J_RS / J_NP / J_RP (eqs. 59-61) and S_WC (eq. 38).
//
// Deviation from eq. 42 as printed: the SCAS measures e_theta = w - theta (not theta), so that
// N22 = W_S S_theta with S_theta the transfer theta_cmd -> e_theta (docs/methods/mu.md).

#include <string>
#include <vector>

#include "clearance/lti/state_space.h"
#include "clearance/mu/sweep.h"
#include "clearance/mu/weight_fit.h"

namespace clearance::mu {

/// Gains of the PI + rate SCAS at the design point (seed 002 Fig. 2), in % of authority.
struct QtwScasGains {
  double k_p = 0.0;      ///< k_ptheta, %/rad
  double k_i = 0.0;      ///< k_itheta, %/(rad s)
  double k_flelv = 0.0;  ///< rate gain into d_flelv_CP, %/(rad/s)
  double k_pwelv = 0.0;  ///< rate gain into d_pwelv_CP, %/(rad/s)
};

/// Everything one design point needs. Plain value type.
struct QtwPointInput {
  std::string point;                      ///< design point name ("70", "CLEAN", ...)
  StateSpace g_q_nominal;                 ///< q from [d_flelv_CP, d_pwelv_CP] (1 x 2), nominal
  std::vector<StateSpace> g_q_perturbed;  ///< the same channel at the perturbed operating points
  QtwScasGains gains;                     ///< SCAS gains at the nominal point
  double ws_k_hf = 1.0;                   ///< W_S(s) = k_hf (s + z) / (s + p)
  double ws_z = 1.0;                      ///< rad/s
  double ws_p = 0.01;                     ///< rad/s
  int weight_order = 4;                   ///< order of W_U (even for the band fit)
  /// kBand: W_U placed in the band where J_RS and J_RP stay within fit_target_ratio of their
  /// exact-l values (FitBandWeight); kLeastSquares: the seed-style least-squares fit lifted to
  /// cover l (FitCoveringWeight), kept for comparison.
  enum class WeightFit { kBand, kLeastSquares } fit = WeightFit::kBand;
  double fit_target_ratio = 1.04;         ///< band of the band fit: J(W_U) <= ratio * J(exact l)
  /// |W_U| >= l is enforced (gain raised) on a grid this many times denser than the sweep's.
  int coverage_density = 10;
  SweepOptions sweep;                     ///< frequency grid and refinement
};

/// Frequency curves of one design point (all on `w_rad_s`). Plain value type.
struct QtwCurves {
  std::vector<double> w_rad_s;      ///< grid, rad/s
  std::vector<double> l;            ///< relative error l(w), eq. 8
  std::vector<double> w_u_mag;      ///< |W_U(j w)| (>= l)
  std::vector<double> n11_mag;      ///< |N11(j w)| (robust stability)
  std::vector<double> n22_mag;      ///< |N22(j w)| = |W_S S_theta| (nominal performance)
  std::vector<double> mu_rp;        ///< mu upper bound of N (robust performance)
  std::vector<double> s_nominal;    ///< |S_theta(j w)| nominal
  std::vector<double> s_wc;         ///< worst-case sensitivity bound S_WC(w), eq. 38
  std::vector<double> w_s_inv;      ///< 1 / |W_S(j w)|
  std::vector<double> n11_exact_l;  ///< l(w) |N11(j w)| / |W_U(j w)|: the J_RS curve with the exact l(w)
  std::vector<double> mu_rp_exact_l;  ///< mu of N with its uncertainty row scaled by l(w) / |W_U(j w)|
  std::vector<double> w_u_band;     ///< upper edge of the band fit's band (NaN for kLeastSquares)
};

/// Result of one design point. Plain value type.
///
/// What is certified: j_rs and j_np are H-infinity norms of N11 and N22 over all frequencies
/// (HinfNorm, Bruinsma-Steinbuch; within 1e-7 relative, and never below the grid value); j_rp is
/// the largest mu upper bound found on the grid and by refinement (attained), j_rp_certified an
/// upper bound of mu(N(jw)) at every w of [w_min, w_max] (constant D-scalings per frequency
/// interval, each checked by the Hamiltonian crossings of sigma_max(D N D^-1)); j_rp_lower a mu
/// lower bound at the peak. The exact-l figures are frequency-wise on the grid and refinement:
/// lower bounds of J_RS and J_RP for any admissible W_U (|W_U| >= l).
struct QtwRobustnessResult {
  std::string point;              ///< design point name
  double j_rs = 0.0;              ///< ||N11||_inf (eq. 59), certified (grid value when not stable)
  double j_np = 0.0;              ///< ||N22||_inf (eq. 60), certified (grid value when not stable)
  double j_rp = 0.0;              ///< max_w mu upper bound of N (eq. 61), grid + refinement
  double j_rp_lower = 0.0;        ///< mu lower bound at the J_RP peak frequency
  double j_rp_certified = 0.0;    ///< upper bound of mu over the whole sweep band (inf if unstable)
  double j_rs_grid = 0.0;         ///< max |N11| on the grid and refinement (<= j_rs)
  double j_np_grid = 0.0;         ///< max |N22| on the grid and refinement (<= j_np)
  double j_rs_peak_rad_s = 0.0;   ///< frequency of the J_RS peak, rad/s (inf: at w -> inf)
  double j_np_peak_rad_s = 0.0;   ///< frequency of the J_NP peak, rad/s
  double j_rp_peak_rad_s = 0.0;   ///< frequency of the J_RP peak, rad/s
  double j_rs_exact_l = 0.0;      ///< max_w l(w) |N11| / |W_U|: J_RS with the exact l(w)
  double j_rp_exact_l = 0.0;      ///< max_w mu(diag(l / |W_U|, 1) N): J_RP with the exact l(w)
  double j_rs_exact_l_peak_rad_s = 0.0;  ///< rad/s
  double j_rp_exact_l_peak_rad_s = 0.0;  ///< rad/s
  double w_u_band_position = 0.0; ///< the band fit's max band position (0 for kLeastSquares)
  double w_u_coverage = 0.0;      ///< min |W_U| / l on the dense coverage grid (>= 1)
  int j_rp_certificate_checks = 0;  ///< Hamiltonian eigenvalue problems the J_RP certificate solved
  bool nominally_stable = false;  ///< all poles of N in the open left half plane
  ZpkWeight w_u;                  ///< fitted uncertainty weight
  QtwCurves curves;               ///< frequency curves
};

/// Relative error l(w) = max_p |(G_nom - G_p) / G_p| of the SISO u_CAS -> q transfers G = G_q [1 1]^T
/// (eq. 8) on the grid. Throws std::invalid_argument when a system is not 1 x 2.
std::vector<double> QtwRelativeError(const StateSpace& g_q_nominal, const std::vector<StateSpace>& perturbed,
                                     const std::vector<double>& w_rad_s);

/// The augmented plant P (eq. 42 with measured e_theta): inputs [u_delta, w, d_flelv_CP, d_pwelv_CP],
/// outputs [y_delta, z, e_theta, q]. Throws std::invalid_argument on bad sizes.
StateSpace QtwAugmentedPlant(const StateSpace& g_q_nominal, const StateSpace& w_u, const StateSpace& w_s);

/// The PI + rate controller: inputs [e_theta, q], outputs [d_flelv_CP, d_pwelv_CP], state int(e_theta).
StateSpace QtwController(const QtwScasGains& g);

/// The nominal closed loop N = F_l(P, K) (inputs [u_delta, w], outputs [y_delta, z]) with weight
/// W_U, without the hidden mode at s = 0 that theta = q / s adds next to the plant's own theta
/// (unobservable from [y_delta, z]; transfer matrix unchanged). Its poles are those of
/// models::Close(...).system plus the poles of W_U and W_S. Throws std::invalid_argument on bad
/// sizes, std::domain_error when not well posed.
StateSpace QtwClosedLoop(const QtwPointInput& in, const ZpkWeight& w_u);

/// An upper bound of mu(N(jw)) for two 1x1 complex blocks at every w in [grid.front(),
/// grid.back()]: over each grid interval a constant D = diag(d, 1) (balanced at the interval's
/// geometric centre) makes sigma_max(D N(jw) D^-1) >= mu(N(jw)) a rational function of w, whose
/// supremum on the interval is bounded by Hamiltonian crossings (HinfNormOnBand); consecutive
/// intervals are certified at once at the level target (no crossing before the next uncertified
/// one). Returns the largest level used; *checks (may be null) counts eigenvalue problems.
/// n must have 2 inputs and 2 outputs. Throws std::invalid_argument on bad sizes.
double CertifiedMuUpperOnBand(const StateSpace& n, const std::vector<double>& grid, double target, int* checks = nullptr);

/// Runs the whole workflow at one design point. Throws std::invalid_argument on bad input and
/// std::domain_error when the closed loop is not well posed.
QtwRobustnessResult EvaluateQtwDesignPoint(const QtwPointInput& in);

}  // namespace clearance::mu
