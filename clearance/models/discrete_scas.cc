#include "clearance/models/discrete_scas.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace clearance::models {
namespace {

int Find(const std::vector<std::string>& names, const std::string& n, const std::string& who) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == n) return static_cast<int>(i);
  }
  throw std::invalid_argument(who + ": plant has no input named '" + n + "'");
}

void Limits(const std::vector<double>& lo, const std::vector<double>& hi, std::size_t n, double def,
            const std::string& who, std::array<double, kMaxActuators>* min, std::array<double, kMaxActuators>* max) {
  if (!lo.empty() && lo.size() != n) throw std::invalid_argument(who + ": output_min must have one entry per plant input");
  if (!hi.empty() && hi.size() != n) throw std::invalid_argument(who + ": output_max must have one entry per plant input");
  for (std::size_t k = 0; k < n; ++k) {
    (*min)[k] = lo.empty() ? -def : lo[k];
    (*max)[k] = hi.empty() ? def : hi[k];
    if (std::isnan((*min)[k]) || std::isnan((*max)[k]) || !((*min)[k] < (*max)[k])) {
      throw std::invalid_argument(who + ": output_min[" + std::to_string(k) + "] must be < output_max[" + std::to_string(k) + "]");
    }
  }
}

double Clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace

const char* ScasStatusName(ScasStatus status) {
  switch (status) {
    case ScasStatus::kOk: return "ok";
    case ScasStatus::kSaturated: return "saturated";
    case ScasStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

DiscreteScas::DiscreteScas(Kind kind, double rate_hz, PiRateSchedule schedule)
    : kind_(kind), rate_hz_(rate_hz), dt_s_(1.0 / rate_hz), schedule_(std::move(schedule)) {}

DiscreteScas DiscreteScas::PiRate(const PiRateScasConfig& c, const std::vector<std::string>& plant_inputs,
                                  double rate_hz) {
  const std::string who = "discrete PI+rate law '" + c.name + "'";
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) throw std::invalid_argument(who + ": rate_hz must be > 0");
  if (plant_inputs.size() > static_cast<std::size_t>(kMaxActuators)) throw std::invalid_argument(who + ": too many plant inputs");
  DiscreteScas s(Kind::kPiRate, rate_hz, PiRateSchedule(c));
  s.integrator_limit_ = c.integrator_limit;
  s.num_actuators_ = static_cast<int>(plant_inputs.size());
  s.actuator_names_ = plant_inputs;
  s.sensor_names_ = {c.attitude_output, c.rate_output};
  s.num_sensors_ = 2;
  s.pilot_names_ = {c.command_input};
  s.effector_of_.fill(-1);
  s.pilot_of_.fill(-1);
  for (std::size_t j = 0; j < c.effectors.size(); ++j) s.effector_of_[static_cast<std::size_t>(Find(plant_inputs, c.effectors[j], who))] = static_cast<int>(j);
  for (int k = 0; k < s.num_actuators_; ++k) {
    if (s.effector_of_[static_cast<std::size_t>(k)] >= 0) continue;
    if (s.pilot_names_.size() >= static_cast<std::size_t>(kMaxPilotInputs)) throw std::invalid_argument(who + ": too many pilot inputs");
    s.pilot_of_[static_cast<std::size_t>(k)] = static_cast<int>(s.pilot_names_.size());
    s.pilot_names_.push_back(plant_inputs[static_cast<std::size_t>(k)]);
  }
  s.num_pilot_ = static_cast<int>(s.pilot_names_.size());
  Limits(c.output_min, c.output_max, plant_inputs.size(), 100.0, who, &s.min_, &s.max_);
  return s;
}

DiscreteScas DiscreteScas::StaticFeedback(const StaticFeedbackConfig& c, const std::vector<std::string>& plant_inputs,
                                          double rate_hz) {
  const std::string who = "discrete static feedback law '" + c.name + "'";
  ValidateStaticFeedbackConfig(c);
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) throw std::invalid_argument(who + ": rate_hz must be > 0");
  if (plant_inputs.size() > static_cast<std::size_t>(kMaxActuators) ||
      c.measured_outputs.size() > static_cast<std::size_t>(kMaxSensors)) {
    throw std::invalid_argument(who + ": too many plant inputs or measured outputs");
  }
  PiRateScasConfig dummy;
  dummy.effectors = {"-"};
  dummy.gains.resize(1);
  DiscreteScas s(Kind::kStatic, rate_hz, PiRateSchedule(dummy));
  s.num_actuators_ = static_cast<int>(plant_inputs.size());
  s.actuator_names_ = plant_inputs;
  s.sensor_names_ = c.measured_outputs;
  s.num_sensors_ = static_cast<int>(c.measured_outputs.size());
  s.effector_of_.fill(-1);
  s.pilot_of_.fill(-1);
  for (std::size_t i = 0; i < c.controlled_inputs.size(); ++i) {
    const int k = Find(plant_inputs, c.controlled_inputs[i], who);
    s.effector_of_[static_cast<std::size_t>(k)] = static_cast<int>(i);
    s.pilot_of_[static_cast<std::size_t>(k)] = static_cast<int>(s.pilot_names_.size());
    s.pilot_names_.push_back(c.controlled_inputs[i] + "_cmd");
    for (int j = 0; j < s.num_sensors_; ++j) {
      s.gain_[static_cast<std::size_t>(k * kMaxSensors + j)] = c.gain(static_cast<Eigen::Index>(i), j);
    }
  }
  for (int k = 0; k < s.num_actuators_; ++k) {
    if (s.effector_of_[static_cast<std::size_t>(k)] >= 0) continue;
    s.pilot_of_[static_cast<std::size_t>(k)] = static_cast<int>(s.pilot_names_.size());
    s.pilot_names_.push_back(plant_inputs[static_cast<std::size_t>(k)]);
  }
  if (s.pilot_names_.size() > static_cast<std::size_t>(kMaxPilotInputs)) throw std::invalid_argument(who + ": too many pilot inputs");
  s.num_pilot_ = static_cast<int>(s.pilot_names_.size());
  Limits(c.output_min, c.output_max, plant_inputs.size(), std::numeric_limits<double>::infinity(), who, &s.min_, &s.max_);
  return s;
}

void DiscreteScas::Reset() noexcept {
  integrator_ = 0.0;
  held_.fill(0.0);
}

ActuatorOutputs DiscreteScas::Step(const SensorInputs& sensors, const PilotInputs& pilot) noexcept {
  ActuatorOutputs out;
  out.count = num_actuators_;
  bool finite = true;
  for (int j = 0; j < num_sensors_; ++j) finite = finite && std::isfinite(sensors.value[static_cast<std::size_t>(j)]);
  for (int j = 0; j < num_pilot_; ++j) finite = finite && std::isfinite(pilot.value[static_cast<std::size_t>(j)]);
  if (kind_ == Kind::kPiRate) finite = finite && !std::isnan(pilot.schedule);
  if (!finite) {
    out.command = held_;
    out.status = ScasStatus::kInvalidInput;
    return out;
  }
  bool saturated = false;
  if (kind_ == Kind::kPiRate) {
    const PiRateGains g = schedule_.At(pilot.schedule, pilot.flag);
    const double e = pilot.value[0] - sensors.value[0];
    const double rate = sensors.value[1];
    const double u_cas = PiRateUcas(g, e, integrator_, 0.0);
    out.u_cas = u_cas;
    const double push = g.k_i * e;  // sign of the integrator's effect on every effector
    bool windup = false;
    for (int k = 0; k < num_actuators_; ++k) {
      const std::size_t kk = static_cast<std::size_t>(k);
      const int j = effector_of_[kk];
      const double raw = j >= 0 ? PiRateEffector(g, j, u_cas, rate) : pilot.value[static_cast<std::size_t>(pilot_of_[kk])];
      const double v = Clamp(raw, min_[kk], max_[kk]);
      if (v != raw) {
        saturated = true;
        if (j >= 0 && ((raw > max_[kk] && push > 0.0) || (raw < min_[kk] && push < 0.0))) windup = true;
      }
      out.command[kk] = v;
    }
    if (windup) {
      out.integrator_held = true;
    } else {
      integrator_ = Clamp(integrator_ + e * dt_s_, -integrator_limit_, integrator_limit_);
    }
  } else {
    for (int k = 0; k < num_actuators_; ++k) {
      const std::size_t kk = static_cast<std::size_t>(k);
      double raw = pilot.value[static_cast<std::size_t>(pilot_of_[kk])];
      if (effector_of_[kk] >= 0) {
        for (int j = 0; j < num_sensors_; ++j) raw -= gain_[kk * kMaxSensors + static_cast<std::size_t>(j)] * sensors.value[static_cast<std::size_t>(j)];
      }
      const double v = Clamp(raw, min_[kk], max_[kk]);
      saturated = saturated || v != raw;
      out.command[kk] = v;
    }
  }
  held_ = out.command;
  out.status = saturated ? ScasStatus::kSaturated : ScasStatus::kOk;
  return out;
}

}  // namespace clearance::models
