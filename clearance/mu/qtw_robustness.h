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
  int weight_order = 4;                   ///< order of W_U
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
};

/// Result of one design point. Plain value type.
struct QtwRobustnessResult {
  std::string point;              ///< design point name
  double j_rs = 0.0;              ///< ||N11||_inf (eq. 59)
  double j_np = 0.0;              ///< ||N22||_inf (eq. 60)
  double j_rp = 0.0;              ///< max_w mu upper bound of N (eq. 61)
  double j_rp_lower = 0.0;        ///< mu lower bound at the J_RP peak frequency
  double j_rs_peak_rad_s = 0.0;   ///< frequency of the J_RS peak, rad/s
  double j_np_peak_rad_s = 0.0;   ///< frequency of the J_NP peak, rad/s
  double j_rp_peak_rad_s = 0.0;   ///< frequency of the J_RP peak, rad/s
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

/// Runs the whole workflow at one design point. Throws std::invalid_argument on bad input and
/// std::domain_error when the closed loop is not well posed.
QtwRobustnessResult EvaluateQtwDesignPoint(const QtwPointInput& in);

}  // namespace clearance::mu
