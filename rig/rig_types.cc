#include "rig/rig_types.h"

#include <time.h>

#include <cmath>
#include <stdexcept>

namespace clearrig::rig {
namespace {

void Require(bool ok, const std::string& field, const std::string& why) {
  if (!ok) throw std::invalid_argument("run config: " + field + ": " + why);
}
void Finite(double v, const std::string& field) { Require(std::isfinite(v), field, "not finite"); }

}  // namespace

uint64_t MonotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1000000000ULL + static_cast<uint64_t>(ts.tv_nsec);
}

bool WellFormed(const SensorSample& s) noexcept {
  return s.num_outputs >= 0 && s.num_outputs <= kMaxOutputs &&  // y may be non-finite (a failed sensor)
         AllFinite(s.x, kMaxStates) && AllFinite(s.u_applied, kMaxInputs);
}
bool WellFormed(const ActuatorSample& a) noexcept {
  return a.num_inputs >= 0 && a.num_inputs <= kMaxInputs && AllFinite(a.u_cmd, kMaxInputs) &&
         std::isfinite(a.e_theta) && std::isfinite(a.integrator);
}
bool WellFormed(const PilotSample& p) noexcept { return std::isfinite(p.theta_cmd_rad) && std::isfinite(p.throttle_pct); }

const char* NodeStateName(NodeState s) {
  switch (s) {
    case NodeState::kUnconfigured: return "unconfigured";
    case NodeState::kReady: return "ready";
    case NodeState::kRunning: return "running";
    case NodeState::kFault: return "fault";
  }
  return "?";
}

void ValidateRunConfig(RunConfig& c) {
  c.model.Validate();  // dimensions, names, finiteness
  const int n = c.model.num_states(), m = c.model.num_inputs(), p = c.model.num_outputs();
  Require(n >= 1 && n <= kMaxStates, "model.num_states", "must be 1.." + std::to_string(kMaxStates));
  Require(m >= 1 && m <= kMaxInputs, "model.num_inputs", "must be 1.." + std::to_string(kMaxInputs));
  Require(p >= 1 && p <= kMaxOutputs, "model.num_outputs", "must be 1.." + std::to_string(kMaxOutputs));
  for (const auto* names : {&c.model.state_names, &c.model.input_names, &c.model.output_names}) {
    for (const auto& s : *names) Require(s.size() < kNameLen, "model names", "'" + s + "' too long");
  }
  for (const auto* s : {&c.model_name, &c.point_name, &c.schedule_name}) {
    Require(s->size() < kNameLen, "name", "'" + *s + "' too long");
  }
  if (c.x0.size() == 0) c.x0 = Eigen::VectorXd::Zero(n);
  Require(c.x0.size() == n, "x0", "size must equal num_states");
  Require(c.x0.allFinite(), "x0", "not finite");
  Finite(c.tilt_deg, "tilt_deg");
  Require(c.params.size() <= static_cast<size_t>(kMaxParams), "params", "too many");
  for (const auto& [k, v] : c.params) {
    Require(k.size() < kNameLen, "params", "name '" + k + "' too long");
    Finite(v, "params." + k);
  }
  auto& law = c.law;
  Require(!law.k_rate.empty() && law.k_rate.size() <= static_cast<size_t>(kMaxEffectors),
          "law.k_rate", "1..4 effectors");
  Require(law.effector_inputs.size() == law.k_rate.size(), "law.effector_inputs",
          "one per k_rate entry");
  Finite(law.k_p, "law.k_p");
  Finite(law.k_i, "law.k_i");
  for (double k : law.k_rate) Finite(k, "law.k_rate");
  for (int e : law.effector_inputs) {
    Require(e >= 0 && e < m, "law.effector_inputs", "no such plant input");
  }
  Require(law.throttle_input >= -1 && law.throttle_input < m, "law.throttle_input",
          "no such plant input");
  Require(law.gain_names.size() <= 2 + law.k_rate.size(), "law.gain_names", "too many");
  for (const auto& g : law.gain_names) Require(g.size() < kNameLen, "law.gain_names", "too long");
  Require(std::isfinite(law.integrator_limit) && law.integrator_limit >= 0.0,
          "law.integrator_limit", "must be finite and >= 0");
  if (law.out_min.empty()) law.out_min.assign(static_cast<size_t>(m), -100.0);
  if (law.out_max.empty()) law.out_max.assign(static_cast<size_t>(m), 100.0);
  Require(law.out_min.size() == static_cast<size_t>(m) && law.out_max.size() == static_cast<size_t>(m),
          "law.out_min/out_max", "one per plant input");
  for (size_t i = 0; i < law.out_min.size(); ++i) {
    Finite(law.out_min[i], "law.out_min");
    Finite(law.out_max[i], "law.out_max");
    Require(law.out_min[i] < law.out_max[i], "law.out_min", "must be < out_max");
  }
  Require(std::isfinite(c.plant_rate_hz) && c.plant_rate_hz > 0.0 && c.plant_rate_hz <= 1e6,
          "plant_rate_hz", "must be in (0, 1e6]");
  Require(c.frame_divider >= 1 && c.frame_divider <= 1000, "frame_divider", "must be 1..1000");
  Require(c.num_steps >= 1, "num_steps", "must be >= 1");
  if (c.sensors.empty()) c.sensors.assign(static_cast<size_t>(p), SensorModel{});
  Require(c.sensors.size() == static_cast<size_t>(p), "sensors", "one per output");
  for (size_t i = 0; i < c.sensors.size(); ++i) {
    const auto& s = c.sensors[i];
    const std::string f = "sensors[" + std::to_string(i) + "]";
    Finite(s.noise_std, f + ".noise_std");
    Finite(s.bias, f + ".bias");
    Finite(s.quantum, f + ".quantum");
    Require(s.noise_std >= 0.0 && s.quantum >= 0.0, f, "noise_std and quantum must be >= 0");
    Require(s.delay_steps >= 0 && s.delay_steps <= kMaxSensorDelay, f + ".delay_steps",
            "must be 0.." + std::to_string(kMaxSensorDelay));
  }
  if (c.actuators.empty()) c.actuators.assign(static_cast<size_t>(m), ActuatorModel{});
  Require(c.actuators.size() == static_cast<size_t>(m), "actuators", "one per input");
  for (size_t i = 0; i < c.actuators.size(); ++i) {
    const auto& a = c.actuators[i];
    const std::string f = "actuators[" + std::to_string(i) + "]";
    Finite(a.min_pct, f + ".min_pct");
    Finite(a.max_pct, f + ".max_pct");
    Finite(a.rate_limit, f + ".rate_limit");
    Require(a.min_pct < a.max_pct, f, "min_pct must be < max_pct");
    Require(a.rate_limit >= 0.0, f + ".rate_limit", "must be >= 0");
  }
  Require(c.faults.size() <= static_cast<size_t>(kMaxFaults), "faults", "too many");
  for (size_t i = 0; i < c.faults.size(); ++i) {
    const auto& fs = c.faults[i];
    const std::string f = "faults[" + std::to_string(i) + "]";
    Finite(fs.value, f + ".value");
    Require(static_cast<uint32_t>(fs.kind) <= static_cast<uint32_t>(FaultKind::kSensorNonfinite), f + ".kind", "unknown");
    const bool sensor = fs.kind == FaultKind::kSensorFreeze || fs.kind == FaultKind::kSensorDropout ||
                        fs.kind == FaultKind::kSensorBiasStep || fs.kind == FaultKind::kSensorNonfinite;
    const bool actuator = fs.kind == FaultKind::kActuatorStuck || fs.kind == FaultKind::kActuatorLoss;
    if (sensor) Require(fs.channel >= 0 && fs.channel < p, f + ".channel", "no such sensor");
    if (actuator) Require(fs.channel >= 0 && fs.channel < m, f + ".channel", "no such actuator");
    if (fs.kind == FaultKind::kFrameDelay) {
      Require(fs.value >= 0 && fs.value <= kMaxSensorDelay && std::floor(fs.value) == fs.value,
              f + ".value", "delay must be an integer 0..64 steps");
    }
    if (fs.kind == FaultKind::kActuatorLoss) {
      Require(fs.value >= 0.0 && fs.value <= 1.0, f + ".value", "loss factor must be in [0, 1]");
    }
    Require(fs.end_step == 0 || fs.end_step > fs.start_step, f + ".end_step", "must be > start_step");
  }
  const auto& mv = c.manoeuvre;
  Require(static_cast<uint32_t>(mv.kind) <= 3, "manoeuvre.kind", "unknown");
  for (auto [v, f] : {std::pair{mv.amplitude_rad, "amplitude_rad"}, {mv.start_s, "start_s"},
                      {mv.duration_s, "duration_s"}, {mv.f0_hz, "f0_hz"}, {mv.f1_hz, "f1_hz"},
                      {mv.throttle_pct, "throttle_pct"}}) {
    Finite(v, std::string("manoeuvre.") + f);
  }
  Require(mv.start_s >= 0.0 && mv.duration_s > 0.0, "manoeuvre", "start_s >= 0, duration_s > 0");
  Require(c.theta_output >= 0 && c.theta_output < p, "theta_output", "no such sensor");
  Require(c.q_output >= 0 && c.q_output < p, "q_output", "no such sensor");
}

TraceDropInjection ParseTraceDrop(const std::string& text, const std::string& what) {
  const auto bad = [&] {
    return std::invalid_argument(what + ": '" + text + "' is not BLOCK[:RUNS] (block index >= 0, runs >= 0)");
  };
  const auto number = [&](const std::string& part, long long limit) {
    if (part.empty() || part.size() > 9 || part.find_first_not_of("0123456789") != std::string::npos) throw bad();
    const long long v = std::stoll(part);
    if (v > limit) throw bad();
    return v;
  };
  TraceDropInjection d;
  const auto colon = text.find(':');
  d.block = number(text.substr(0, colon), 100000000);
  if (colon != std::string::npos) d.runs = static_cast<int>(number(text.substr(colon + 1), 1000000));
  return d;
}

}  // namespace clearrig::rig
