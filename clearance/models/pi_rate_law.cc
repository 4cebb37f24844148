#include "clearance/models/pi_rate_law.h"

#include <cmath>
#include <stdexcept>

namespace clearance::models {
namespace {

void CheckGains(const std::string& where, const PiRateGains& g) {
  bool ok = std::isfinite(g.k_p) && std::isfinite(g.k_i);
  for (double k : g.k_rate) ok = ok && std::isfinite(k);
  if (!ok) throw std::invalid_argument(where + ": gains must be finite");
}

}  // namespace

void ValidatePiRateConfig(const PiRateScasConfig& c) {
  const std::string who = "PI+rate law '" + c.name + "'";
  if (c.effectors.empty() || c.effectors.size() > static_cast<std::size_t>(kMaxEffectors)) {
    throw std::invalid_argument(who + ": effectors: need 1.." + std::to_string(kMaxEffectors) + " plant inputs");
  }
  if (c.attitude_output.empty()) throw std::invalid_argument(who + ": attitude_output is empty");
  if (c.rate_output.empty()) throw std::invalid_argument(who + ": rate_output is empty");
  if (c.command_input.empty()) throw std::invalid_argument(who + ": command_input is empty");
  if (c.gains.empty()) throw std::invalid_argument(who + ": gains: at least one gain set is needed");
  if (!c.schedule_parameter.empty() && c.breakpoints.size() != c.gains.size()) {
    throw std::invalid_argument(who + ": breakpoints has " + std::to_string(c.breakpoints.size()) +
                                " entries but gains has " + std::to_string(c.gains.size()));
  }
  for (std::size_t i = 0; i < c.breakpoints.size(); ++i) {
    if (!std::isfinite(c.breakpoints[i])) throw std::invalid_argument(who + ": breakpoints[" + std::to_string(i) + "] is not finite");
    if (i > 0 && !(c.breakpoints[i] > c.breakpoints[i - 1])) {
      throw std::invalid_argument(who + ": breakpoints must be strictly increasing (index " + std::to_string(i) + ")");
    }
  }
  for (std::size_t i = 0; i < c.gains.size(); ++i) CheckGains(who + ": gains[" + std::to_string(i) + "]", c.gains[i]);
  CheckGains(who + ": flag_gains", c.flag_gains);
  if (!(c.integrator_limit > 0.0)) throw std::invalid_argument(who + ": integrator_limit must be > 0");
}

PiRateSchedule::PiRateSchedule(const PiRateScasConfig& config)
    : breakpoints_(config.breakpoints),
      gains_(config.gains),
      flag_gains_(config.flag_gains),
      num_effectors_(static_cast<int>(config.effectors.size())) {
  ValidatePiRateConfig(config);
  if (config.schedule_parameter.empty()) {
    breakpoints_.assign(1, 0.0);
    gains_.resize(1);
  }
}

PiRateGains PiRateSchedule::At(double s, bool flag) const noexcept {
  if (flag) return flag_gains_;
  const std::size_t n = breakpoints_.size();
  if (n == 1 || !(s > breakpoints_.front())) return gains_.front();  // also catches NaN
  if (s >= breakpoints_.back()) return gains_.back();
  std::size_t i = 1;
  while (breakpoints_[i] < s) ++i;  // breakpoints_[i-1] < s <= breakpoints_[i]
  const double t = (s - breakpoints_[i - 1]) / (breakpoints_[i] - breakpoints_[i - 1]);
  const PiRateGains& a = gains_[i - 1];
  const PiRateGains& b = gains_[i];
  PiRateGains g;
  g.k_p = (1.0 - t) * a.k_p + t * b.k_p;
  g.k_i = (1.0 - t) * a.k_i + t * b.k_i;
  for (std::size_t j = 0; j < g.k_rate.size(); ++j) g.k_rate[j] = (1.0 - t) * a.k_rate[j] + t * b.k_rate[j];
  return g;
}

}  // namespace clearance::models
