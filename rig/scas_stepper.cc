#include "rig/scas_stepper.h"

#include <stdexcept>

namespace clearrig::rig {

namespace cm = clearance::models;

cm::PiRateScasConfig CoreLawConfig(const ScasLaw& law, const std::vector<std::string>& input_names,
                                   const std::string& attitude_output,
                                   const std::string& rate_output) {
  cm::PiRateScasConfig c;
  c.name = "rig";
  c.attitude_output = attitude_output;
  c.rate_output = rate_output;
  if (law.k_rate.size() != law.effector_inputs.size() || law.k_rate.empty() ||
      law.k_rate.size() > static_cast<size_t>(cm::kMaxEffectors)) {
    throw std::invalid_argument("law.k_rate: one gain per effector, 1..4 effectors");
  }
  cm::PiRateGains g;
  g.k_p = law.k_p;
  g.k_i = law.k_i;
  for (size_t j = 0; j < law.effector_inputs.size(); ++j) {
    const int e = law.effector_inputs[j];
    if (e < 0 || e >= static_cast<int>(input_names.size())) {
      throw std::invalid_argument("law.effector_inputs: no such plant input");
    }
    c.effectors.push_back(input_names[static_cast<size_t>(e)]);
    g.k_rate[j] = law.k_rate[j];
  }
  c.gains = {g};
  c.breakpoints = {0.0};
  c.flag_gains = g;
  c.output_min = law.out_min;
  c.output_max = law.out_max;
  c.integrator_limit = law.integrator_limit > 0.0 ? law.integrator_limit
                                                  : std::numeric_limits<double>::infinity();
  return c;
}

ScasLaw LawFromCore(const cm::PiRateScas& scas, const cm::AircraftModel& model,
                    const cm::ParamVector& p, const std::vector<std::string>& input_names) {
  const cm::PiRateGains g = scas.GainsAt(model, p);
  const auto& cfg = scas.config();
  ScasLaw law;
  law.k_p = g.k_p;
  law.k_i = g.k_i;
  law.gain_names = {"k_p", "k_i"};
  for (size_t j = 0; j < cfg.effectors.size(); ++j) {
    int idx = -1;
    for (size_t i = 0; i < input_names.size(); ++i) {
      if (input_names[i] == cfg.effectors[j]) idx = static_cast<int>(i);
    }
    if (idx < 0) throw std::invalid_argument("law effector '" + cfg.effectors[j] + "' is not a plant input");
    law.effector_inputs.push_back(idx);
    law.k_rate.push_back(g.k_rate[j]);
    law.gain_names.push_back("k_rate/" + cfg.effectors[j]);
  }
  for (size_t i = 0; i < input_names.size() && law.throttle_input < 0; ++i) {
    bool effector = false;
    for (int e : law.effector_inputs) effector = effector || e == static_cast<int>(i);
    if (!effector) law.throttle_input = static_cast<int>(i);
  }
  law.out_min = cfg.output_min;
  law.out_max = cfg.output_max;
  law.integrator_limit = std::isfinite(cfg.integrator_limit) ? cfg.integrator_limit : 0.0;
  return law;
}

cm::PiRateScasConfig ScasStepper::DefaultConfig() {
  cm::PiRateScasConfig c;
  c.effectors = {"u"};
  c.gains = {cm::PiRateGains{}};
  return c;
}

void ScasStepper::Configure(const RunConfig& in) {
  RunConfig config = in;
  ValidateRunConfig(config);
  const auto& ss = config.model;
  const auto core = CoreLawConfig(config.law, ss.input_names,
                                  ss.output_names[static_cast<size_t>(config.theta_output)],
                                  ss.output_names[static_cast<size_t>(config.q_output)]);
  law_ = cm::DiscreteScas::PiRate(core, ss.input_names,
                                  config.plant_rate_hz / config.frame_divider);
  run_id_ = config.run_id;
  m_ = ss.num_inputs();
  theta_ = config.theta_output;
  q_ = config.q_output;
  throttle_pilot_ = -1;
  if (config.law.throttle_input >= 0) {
    const auto& name = ss.input_names[static_cast<size_t>(config.law.throttle_input)];
    for (size_t i = 0; i < law_.pilot_names().size(); ++i) {
      if (law_.pilot_names()[i] == name) throttle_pilot_ = static_cast<int>(i);
    }
  }
}

ActuatorSample ScasStepper::Step(const SensorSample& s, const PilotSample& pilot) noexcept {
  // ICD rule L8: a cleared valid bit of a channel the law reads makes the frame's inputs
  // invalid, as a non-finite value does: the law holds its commands and its integrator.
  const auto valid = [&s](int ch) { return (s.valid_mask >> ch) & 1u; };
  cm::SensorInputs in;
  constexpr double kInvalid = std::numeric_limits<double>::quiet_NaN();
  in.value[0] = valid(theta_) ? s.y[static_cast<size_t>(theta_)] : kInvalid;
  in.value[1] = valid(q_) ? s.y[static_cast<size_t>(q_)] : kInvalid;
  cm::PilotInputs pi;
  pi.value[0] = pilot.theta_cmd_rad;
  if (throttle_pilot_ > 0) pi.value[static_cast<size_t>(throttle_pilot_)] = pilot.throttle_pct;
  const double xi_before = law_.integrator();
  const cm::ActuatorOutputs u = law_.Step(in, pi);
  ActuatorSample a;
  a.run_id = run_id_;
  a.step = s.step;
  a.timestamp_sample_ns = s.timestamp_sample_ns;
  a.num_inputs = m_;
  for (int i = 0; i < m_ && i < u.count; ++i) a.u_cmd[static_cast<size_t>(i)] = u.command[static_cast<size_t>(i)];
  a.e_theta = u.status == cm::ScasStatus::kInvalidInput ? 0.0 : pilot.theta_cmd_rad - in.value[0];  // L9
  a.integrator = xi_before;
  return a;
}

}  // namespace clearrig::rig
