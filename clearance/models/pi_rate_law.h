#pragma once
// The gain-scheduled PI + rate law of seed 002 (Fig. 2), shared by the continuous form
// (PiRateScas, for analysis) and the discrete form (DiscreteScas, flown by rig-scas).
//
//   e        = cmd - attitude                         [rad]
//   u_CAS    = k_p * e + k_i * integral(e) + u_dist   [% of authority]
//   effector_j = u_CAS + k_rate[j] * rate             [% of authority]
// Gains: k_p in %/rad, k_i in %/(rad s), k_rate in %/(rad/s) (seed 002 tables, in % of authority).

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace clearance::models {

/// Maximum number of effectors one PI+rate law drives (fixed so the discrete law never allocates).
inline constexpr int kMaxEffectors = 4;

/// Gains of the PI+rate law at one schedule point. Plain value type.
struct PiRateGains {
  double k_p = 0.0;  ///< proportional gain on the attitude error, %/rad (QTW k_ptheta)
  double k_i = 0.0;  ///< integral gain on the attitude error, %/(rad s) (QTW k_itheta)
  std::array<double, kMaxEffectors> k_rate{};  ///< rate feedback per effector, %/(rad/s) (QTW k_flelv, k_pwelv)
};

/// Plain configuration of a PI+rate law (filled by code for built-ins, by the campaign parser for
/// user laws). Field names are the campaign-file keys.
struct PiRateScasConfig {
  std::string name = "pi_rate";           ///< law name
  std::string description;                ///< one line
  std::string attitude_output = "theta";  ///< plant output whose error drives the PI (rad)
  std::string rate_output = "q";          ///< plant output fed back through k_rate (rad/s)
  std::string command_input = "theta_cmd";  ///< closed-loop input name of the attitude command (rad)
  std::vector<std::string> effectors;     ///< plant inputs driven by u_CAS + k_rate[j]*rate (1..kMaxEffectors)
  std::string schedule_parameter;         ///< model parameter the gains are scheduled on; empty: constant gains[0]
  std::vector<double> breakpoints;        ///< strictly increasing schedule values (e.g. tilt_deg)
  std::vector<PiRateGains> gains;         ///< gains at each breakpoint (same length as breakpoints)
  std::string flag_parameter;             ///< optional 0/1 model parameter; when 1, flag_gains are used (QTW "clean")
  PiRateGains flag_gains;                 ///< gains used when flag_parameter is 1
  // Discrete form only (the rig):
  std::vector<double> output_min;  ///< per plant input lower command limit (%); empty: -100 for all
  std::vector<double> output_max;  ///< per plant input upper command limit (%); empty: +100 for all
  double integrator_limit = std::numeric_limits<double>::infinity();  ///< |integral(e)| bound, rad s
};

/// Throws std::invalid_argument naming the field when the configuration is inconsistent.
void ValidatePiRateConfig(const PiRateScasConfig& config);

/// Piecewise-linear gain schedule. Immutable after construction; At() is real-time safe.
class PiRateSchedule {
 public:
  /// Copies the schedule from config; throws std::invalid_argument as ValidatePiRateConfig.
  explicit PiRateSchedule(const PiRateScasConfig& config);
  /// Gains at schedule value s: piecewise-linear between breakpoints, held constant beyond the
  /// first and last breakpoint; flag_gains when `flag` is true. Real-time safe (no allocation).
  PiRateGains At(double s, bool flag) const noexcept;
  /// Number of effectors.
  int num_effectors() const { return num_effectors_; }

 private:
  std::vector<double> breakpoints_;
  std::vector<PiRateGains> gains_;
  PiRateGains flag_gains_;
  int num_effectors_ = 0;
};

/// u_CAS = k_p e + k_i xi + u_dist  (%). The one definition used by both forms.
inline double PiRateUcas(const PiRateGains& g, double e, double xi, double u_dist) noexcept {
  return g.k_p * e + g.k_i * xi + u_dist;
}
/// effector_j = u_CAS + k_rate[j] * rate  (%). The one definition used by both forms.
inline double PiRateEffector(const PiRateGains& g, int j, double u_cas, double rate) noexcept {
  return u_cas + g.k_rate[static_cast<std::size_t>(j)] * rate;
}

}  // namespace clearance::models
