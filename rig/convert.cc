#include "rig/convert.h"

#include <cmath>
#include <stdexcept>

#include "clearance/lti/discretize.h"

namespace clearrig::rig {

static_assert(idl::kMaxStates == kMaxStates && idl::kMaxInputs == kMaxInputs &&
                  idl::kMaxOutputs == kMaxOutputs && idl::kMaxParams == kMaxParams &&
                  idl::kMaxFaults == kMaxFaults && idl::kNameLen == kNameLen &&
                  idl::kHistBins == kHistBins && idl::kMaxGains == kMaxGains,
              "rig_types.h bounds must equal idl/clearrig.idl bounds");
static_assert(idl::FAULT_FRAME_DELAY == static_cast<uint32_t>(FaultKind::kFrameDelay) &&
                  idl::FAULT_SENSOR_NONFINITE == static_cast<uint32_t>(FaultKind::kSensorNonfinite) &&
                  idl::CMD_SHUTDOWN == static_cast<uint32_t>(RunCommand::kShutdown) &&
                  idl::NODE_FAULT == static_cast<uint32_t>(NodeState::kFault) &&
                  idl::NODE_KIND_DRIVER == static_cast<uint32_t>(NodeKind::kDriver) &&
                  idl::STEP_REALTIME == static_cast<uint32_t>(StepMode::kRealtime),
              "rig_types.h enums must equal idl/clearrig.idl constants");

namespace {

template <std::size_t N>
std::string ToString(const std::array<char, N>& a) { return NameOf(a); }

void Need(bool ok, const std::string& field, const std::string& why) {
  if (!ok) throw std::invalid_argument("PlantConfig." + field + ": " + why);
}

}  // namespace

idl::PlantConfig ToIdl(const RunConfig& in) {
  RunConfig c = in;
  ValidateRunConfig(c);
  idl::PlantConfig m;
  m.run_id(c.run_id);
  CopyName(c.model_name, m.model_name());
  CopyName(c.point_name, m.point_name());
  CopyName(c.schedule_name, m.schedule_name());
  m.tilt_deg(c.tilt_deg);
  m.num_params(static_cast<uint32_t>(c.params.size()));
  for (size_t i = 0; i < c.params.size(); ++i) {
    CopyName(c.params[i].first, m.param_names()[i]);
    m.param_values()[i] = c.params[i].second;
  }
  const auto& ss = c.model;
  const int n = ss.num_states(), nu = ss.num_inputs(), p = ss.num_outputs();
  m.num_states(static_cast<uint32_t>(n));
  m.num_inputs(static_cast<uint32_t>(nu));
  m.num_outputs(static_cast<uint32_t>(p));
  for (int i = 0; i < n; ++i) CopyName(ss.state_names[static_cast<size_t>(i)], m.state_names()[static_cast<size_t>(i)]);
  for (int i = 0; i < nu; ++i) CopyName(ss.input_names[static_cast<size_t>(i)], m.input_names()[static_cast<size_t>(i)]);
  for (int i = 0; i < p; ++i) CopyName(ss.output_names[static_cast<size_t>(i)], m.output_names()[static_cast<size_t>(i)]);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) m.a()[static_cast<size_t>(i)][static_cast<size_t>(j)] = ss.a(i, j);
    for (int j = 0; j < nu; ++j) m.b()[static_cast<size_t>(i)][static_cast<size_t>(j)] = ss.b(i, j);
    m.x0()[static_cast<size_t>(i)] = c.x0(i);
  }
  for (int i = 0; i < p; ++i) {
    for (int j = 0; j < n; ++j) m.c()[static_cast<size_t>(i)][static_cast<size_t>(j)] = ss.c(i, j);
    for (int j = 0; j < nu; ++j) m.d()[static_cast<size_t>(i)][static_cast<size_t>(j)] = ss.d(i, j);
  }
  m.mode(static_cast<uint32_t>(c.mode));
  m.plant_rate_hz(c.plant_rate_hz);
  m.frame_divider(static_cast<uint32_t>(c.frame_divider));
  m.num_steps(c.num_steps);
  m.noise_seed(c.noise_seed);
  for (int i = 0; i < p; ++i) {
    const auto& s = c.sensors[static_cast<size_t>(i)];
    m.sensor_noise_std()[static_cast<size_t>(i)] = s.noise_std;
    m.sensor_bias()[static_cast<size_t>(i)] = s.bias;
    m.sensor_quantum()[static_cast<size_t>(i)] = s.quantum;
    m.sensor_delay_steps()[static_cast<size_t>(i)] = static_cast<uint32_t>(s.delay_steps);
  }
  for (int i = 0; i < nu; ++i) {
    const auto& a = c.actuators[static_cast<size_t>(i)];
    m.actuator_min()[static_cast<size_t>(i)] = a.min_pct;
    m.actuator_max()[static_cast<size_t>(i)] = a.max_pct;
    m.actuator_rate_limit()[static_cast<size_t>(i)] = a.rate_limit;
  }
  m.num_faults(static_cast<uint32_t>(c.faults.size()));
  for (size_t i = 0; i < c.faults.size(); ++i) {
    auto& f = m.faults()[i];
    f.kind(static_cast<uint32_t>(c.faults[i].kind));
    f.channel(static_cast<uint32_t>(c.faults[i].channel));
    f.start_step(c.faults[i].start_step);
    f.end_step(c.faults[i].end_step);
    f.value(c.faults[i].value);
  }
  const auto& mv = c.manoeuvre;
  m.manoeuvre(static_cast<uint32_t>(mv.kind));
  m.man_amplitude(mv.amplitude_rad);
  m.man_start_s(mv.start_s);
  m.man_duration_s(mv.duration_s);
  m.man_f0_hz(mv.f0_hz);
  m.man_f1_hz(mv.f1_hz);
  m.throttle_pct(mv.throttle_pct);
  const auto& law = c.law;
  m.law_kind(0);
  m.num_gains(static_cast<uint32_t>(2 + law.k_rate.size()));
  m.gains()[0] = law.k_p;
  m.gains()[1] = law.k_i;
  for (size_t j = 0; j < law.k_rate.size(); ++j) m.gains()[2 + j] = law.k_rate[j];
  for (size_t i = 0; i < law.gain_names.size(); ++i) CopyName(law.gain_names[i], m.gain_names()[i]);
  m.num_effectors(static_cast<uint32_t>(law.effector_inputs.size()));
  for (size_t j = 0; j < law.effector_inputs.size(); ++j) {
    m.effector_inputs()[j] = static_cast<uint32_t>(law.effector_inputs[j]);
  }
  m.throttle_input(law.throttle_input);
  m.integrator_limit(law.integrator_limit);
  for (int i = 0; i < nu; ++i) {
    m.scas_out_min()[static_cast<size_t>(i)] = law.out_min[static_cast<size_t>(i)];
    m.scas_out_max()[static_cast<size_t>(i)] = law.out_max[static_cast<size_t>(i)];
  }
  m.theta_output(static_cast<uint32_t>(c.theta_output));
  m.q_output(static_cast<uint32_t>(c.q_output));
  return m;
}

RunConfig FromIdl(const idl::PlantConfig& m) {
  RunConfig c;
  const uint32_t n = m.num_states(), nu = m.num_inputs(), p = m.num_outputs();
  Need(n >= 1 && n <= kMaxStates, "num_states", "out of bounds");
  Need(nu >= 1 && nu <= kMaxInputs, "num_inputs", "out of bounds");
  Need(p >= 1 && p <= kMaxOutputs, "num_outputs", "out of bounds");
  Need(m.num_params() <= kMaxParams, "num_params", "out of bounds");
  Need(m.num_faults() <= kMaxFaults, "num_faults", "out of bounds");
  Need(m.num_gains() <= kMaxGains, "num_gains", "out of bounds");
  c.run_id = m.run_id();
  c.model_name = ToString(m.model_name());
  c.point_name = ToString(m.point_name());
  c.schedule_name = ToString(m.schedule_name());
  c.tilt_deg = m.tilt_deg();
  for (uint32_t i = 0; i < m.num_params(); ++i) {
    c.params.emplace_back(ToString(m.param_names()[i]), m.param_values()[i]);
  }
  auto& ss = c.model;
  ss.a.resize(n, n);
  ss.b.resize(n, nu);
  ss.c.resize(p, n);
  ss.d.resize(p, nu);
  c.x0.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    ss.state_names.push_back(ToString(m.state_names()[i]));
    for (uint32_t j = 0; j < n; ++j) ss.a(i, j) = m.a()[i][j];
    for (uint32_t j = 0; j < nu; ++j) ss.b(i, j) = m.b()[i][j];
    c.x0(i) = m.x0()[i];
  }
  for (uint32_t i = 0; i < nu; ++i) ss.input_names.push_back(ToString(m.input_names()[i]));
  for (uint32_t i = 0; i < p; ++i) {
    ss.output_names.push_back(ToString(m.output_names()[i]));
    for (uint32_t j = 0; j < n; ++j) ss.c(i, j) = m.c()[i][j];
    for (uint32_t j = 0; j < nu; ++j) ss.d(i, j) = m.d()[i][j];
  }
  Need(m.mode() <= idl::STEP_REALTIME, "mode", "unknown step mode");
  c.mode = static_cast<StepMode>(m.mode());
  c.plant_rate_hz = m.plant_rate_hz();
  c.frame_divider = static_cast<int>(m.frame_divider());
  c.num_steps = m.num_steps();
  c.noise_seed = m.noise_seed();
  for (uint32_t i = 0; i < p; ++i) {
    Need(m.sensor_delay_steps()[i] <= kMaxSensorDelay, "sensor_delay_steps", "out of bounds");
    c.sensors.push_back(SensorModel{m.sensor_noise_std()[i], m.sensor_bias()[i],
                                    m.sensor_quantum()[i],
                                    static_cast<int>(m.sensor_delay_steps()[i])});
  }
  for (uint32_t i = 0; i < nu; ++i) {
    c.actuators.push_back(ActuatorModel{m.actuator_min()[i], m.actuator_max()[i],
                                        m.actuator_rate_limit()[i]});
  }
  for (uint32_t i = 0; i < m.num_faults(); ++i) {
    const auto& f = m.faults()[i];
    Need(f.kind() <= idl::FAULT_SENSOR_NONFINITE, "faults.kind", "unknown fault kind");
    Need(f.channel() < 64, "faults.channel", "out of bounds");
    c.faults.push_back(FaultSpec{static_cast<FaultKind>(f.kind()), static_cast<int>(f.channel()),
                                 f.start_step(), f.end_step(), f.value()});
  }
  Need(m.manoeuvre() <= 3, "manoeuvre", "unknown manoeuvre");
  c.manoeuvre.kind = static_cast<ManoeuvreKind>(m.manoeuvre());
  c.manoeuvre.amplitude_rad = m.man_amplitude();
  c.manoeuvre.start_s = m.man_start_s();
  c.manoeuvre.duration_s = m.man_duration_s();
  c.manoeuvre.f0_hz = m.man_f0_hz();
  c.manoeuvre.f1_hz = m.man_f1_hz();
  c.manoeuvre.throttle_pct = m.throttle_pct();
  Need(m.law_kind() == 0, "law_kind", "only 0 (PI + rate) is known");
  Need(m.num_effectors() >= 1 && m.num_effectors() <= kMaxEffectors, "num_effectors", "out of bounds");
  Need(m.num_gains() == 2 + m.num_effectors(), "num_gains", "must be 2 + num_effectors");
  auto& law = c.law;
  law.k_p = m.gains()[0];
  law.k_i = m.gains()[1];
  for (uint32_t j = 0; j < m.num_effectors(); ++j) {
    law.k_rate.push_back(m.gains()[2 + j]);
    Need(m.effector_inputs()[j] < nu, "effector_inputs", "no such plant input");
    law.effector_inputs.push_back(static_cast<int>(m.effector_inputs()[j]));
  }
  for (uint32_t i = 0; i < m.num_gains(); ++i) {
    const std::string g = ToString(m.gain_names()[i]);
    if (g.empty()) break;
    law.gain_names.push_back(g);
  }
  law.throttle_input = m.throttle_input();
  law.integrator_limit = m.integrator_limit();
  for (uint32_t i = 0; i < nu; ++i) {
    law.out_min.push_back(m.scas_out_min()[i]);
    law.out_max.push_back(m.scas_out_max()[i]);
  }
  Need(m.theta_output() < p, "theta_output", "no such sensor");
  Need(m.q_output() < p, "q_output", "no such sensor");
  c.theta_output = static_cast<int>(m.theta_output());
  c.q_output = static_cast<int>(m.q_output());
  ValidateRunConfig(c);  // finiteness and consistency; throws std::invalid_argument
  // Finite entries can still overflow once discretized at the plant rate (|A| dt ~ 1e170): the
  // plant would integrate infinities and NaN. Refused here, at the edge, as non-finite ones are.
  const clearance::DiscreteStateSpace plant = clearance::DiscretizeZoh(c.model, c.dt_s());
  Need(plant.a.allFinite() && plant.b.allFinite(), "a",
       "the model does not discretize to finite matrices at plant_rate_hz");
  return c;
}

bool FromIdl(const idl::SensorFrame& m, SensorSample& o) noexcept {
  if (m.num_outputs() > kMaxOutputs) return false;
  // y is a measurement and may be non-finite (a failed sensor: ICD rule L8); the plant's truth may not.
  if (!AllFinite(m.x(), kMaxStates) || !AllFinite(m.u_applied(), kMaxInputs)) {
    return false;
  }
  o.run_id = m.run_id();
  o.step = m.step();
  o.timestamp_ns = m.timestamp_ns();
  o.timestamp_sample_ns = m.timestamp_sample_ns();
  o.pilot_step = m.pilot_step();
  o.num_outputs = static_cast<int>(m.num_outputs());
  o.y = m.y();
  o.valid_mask = m.valid_mask();
  o.x = m.x();
  o.u_applied = m.u_applied();
  return true;
}

bool ToIdl(const SensorSample& s, idl::SensorFrame& m) noexcept {
  if (!WellFormed(s)) return false;
  m.run_id(s.run_id);
  m.step(s.step);
  m.timestamp_ns(s.timestamp_ns);
  m.timestamp_sample_ns(s.timestamp_sample_ns);
  m.pilot_step(s.pilot_step);
  m.num_outputs(static_cast<uint32_t>(s.num_outputs));
  m.y(s.y);
  m.valid_mask(s.valid_mask);
  m.x(s.x);
  m.u_applied(s.u_applied);
  return true;
}

bool FromIdl(const idl::ActuatorFrame& m, ActuatorSample& o) noexcept {
  if (m.num_inputs() > kMaxInputs) return false;
  if (!AllFinite(m.u_cmd(), kMaxInputs) || !std::isfinite(m.e_theta()) ||
      !std::isfinite(m.integrator())) {
    return false;
  }
  o.run_id = m.run_id();
  o.step = m.step();
  o.timestamp_ns = m.timestamp_ns();
  o.timestamp_sample_ns = m.timestamp_sample_ns();
  o.num_inputs = static_cast<int>(m.num_inputs());
  o.u_cmd = m.u_cmd();
  o.e_theta = m.e_theta();
  o.integrator = m.integrator();
  return true;
}

bool ToIdl(const ActuatorSample& s, idl::ActuatorFrame& m) noexcept {
  if (!WellFormed(s)) return false;
  m.run_id(s.run_id);
  m.step(s.step);
  m.timestamp_ns(s.timestamp_ns);
  m.timestamp_sample_ns(s.timestamp_sample_ns);
  m.num_inputs(static_cast<uint32_t>(s.num_inputs));
  m.u_cmd(s.u_cmd);
  m.e_theta(s.e_theta);
  m.integrator(s.integrator);
  return true;
}

bool FromIdl(const idl::TraceBlock& m, TraceChunk& o) {
  if (m.num_sensors() > idl::kTraceBlockFrames || m.num_actuators() > idl::kTraceBlockFrames ||
      m.num_pilots() > idl::kTraceBlockFrames) {
    return false;
  }
  o.run_id = m.run_id();
  o.seq = m.seq();
  o.steps = m.steps();
  o.last = m.last();
  o.sensors.clear();
  o.actuators.clear();
  o.pilots.clear();
  o.invalid_frames = 0;
  for (uint32_t i = 0; i < m.num_pilots(); ++i) {
    PilotSample p;
    if (FromIdl(m.pilots()[i], p)) o.pilots.push_back(p); else ++o.invalid_frames;
  }
  for (uint32_t i = 0; i < m.num_sensors(); ++i) {
    SensorSample s;
    if (FromIdl(m.sensors()[i], s)) o.sensors.push_back(s); else ++o.invalid_frames;
  }
  for (uint32_t i = 0; i < m.num_actuators(); ++i) {
    ActuatorSample a;
    if (FromIdl(m.actuators()[i], a)) o.actuators.push_back(a); else ++o.invalid_frames;
  }
  return true;
}

bool FromIdl(const idl::PilotCommand& m, PilotSample& o) noexcept {
  if (!std::isfinite(m.theta_cmd_rad()) || !std::isfinite(m.throttle_pct())) return false;
  o.run_id = m.run_id();
  o.step = m.step();
  o.timestamp_ns = m.timestamp_ns();
  o.theta_cmd_rad = m.theta_cmd_rad();
  o.throttle_pct = m.throttle_pct();
  return true;
}

bool ToIdl(const PilotSample& s, idl::PilotCommand& m) noexcept {
  if (!WellFormed(s)) return false;
  m.run_id(s.run_id);
  m.step(s.step);
  m.timestamp_ns(s.timestamp_ns);
  m.theta_cmd_rad(s.theta_cmd_rad);
  m.throttle_pct(s.throttle_pct);
  return true;
}

bool FromIdl(const idl::RunControl& m, ControlMsg& o) noexcept {
  if (m.command() > idl::CMD_SHUTDOWN) return false;
  o.run_id = m.run_id();
  o.timestamp_ns = m.timestamp_ns();
  o.command_seq = m.command_seq();
  o.command = static_cast<RunCommand>(m.command());
  return true;
}

bool ToIdl(const ControlMsg& s, idl::RunControl& m) noexcept {
  if (static_cast<uint32_t>(s.command) > idl::CMD_SHUTDOWN) return false;
  m.run_id(s.run_id);
  m.timestamp_ns(s.timestamp_ns);
  m.command_seq(s.command_seq);
  m.command(static_cast<uint32_t>(s.command));
  return true;
}

bool FromIdl(const idl::NodeStatus& m, StatusSample& o) noexcept {
  if (m.kind() > idl::NODE_KIND_DRIVER || m.state() > idl::NODE_FAULT) return false;
  if (!std::isfinite(m.jitter_p50_ns()) || !std::isfinite(m.jitter_p99_ns())) return false;
  o.node_id = m.node_id();
  o.kind = static_cast<NodeKind>(m.kind());
  o.name = m.name();
  o.state = static_cast<NodeState>(m.state());
  o.run_id = m.run_id();
  o.step = m.step();
  o.timestamp_ns = m.timestamp_ns();
  o.loops = m.loops();
  o.late_loops = m.late_loops();
  o.overruns = m.overruns();
  o.lateness_hist = m.lateness_hist();
  o.jitter_p50_ns = m.jitter_p50_ns();
  o.jitter_p99_ns = m.jitter_p99_ns();
  o.deadline_misses = m.deadline_misses();
  o.fault_code = m.fault_code();
  o.message = m.message();
  o.name.back() = '\0';
  o.message.back() = '\0';
  return true;
}

bool ToIdl(const StatusSample& s, idl::NodeStatus& m) noexcept {
  if (!std::isfinite(s.jitter_p50_ns) || !std::isfinite(s.jitter_p99_ns)) return false;
  m.node_id(s.node_id);
  m.kind(static_cast<uint32_t>(s.kind));
  m.name(s.name);
  m.state(static_cast<uint32_t>(s.state));
  m.run_id(s.run_id);
  m.step(s.step);
  m.timestamp_ns(s.timestamp_ns);
  m.loops(s.loops);
  m.late_loops(s.late_loops);
  m.overruns(s.overruns);
  m.lateness_hist(s.lateness_hist);
  m.jitter_p50_ns(s.jitter_p50_ns);
  m.jitter_p99_ns(s.jitter_p99_ns);
  m.deadline_misses(s.deadline_misses);
  m.fault_code(s.fault_code);
  m.message(s.message);
  return true;
}

bool FromIdl(const idl::CampaignProgress& m, ProgressSample& o) noexcept {
  if (!std::isfinite(m.elapsed_s())) return false;
  o.campaign_id = m.campaign_id();
  o.timestamp_ns = m.timestamp_ns();
  o.method_id = m.method_id();
  o.method_id.back() = '\0';
  o.points_done = m.points_done();
  o.points_total = m.points_total();
  o.points_failed = m.points_failed();
  o.rig_faults = m.rig_faults();
  o.elapsed_s = m.elapsed_s();
  return true;
}

bool ToIdl(const ProgressSample& s, idl::CampaignProgress& m) noexcept {
  if (!std::isfinite(s.elapsed_s)) return false;
  m.campaign_id(s.campaign_id);
  m.timestamp_ns(s.timestamp_ns);
  m.method_id(s.method_id);
  m.points_done(s.points_done);
  m.points_total(s.points_total);
  m.points_failed(s.points_failed);
  m.rig_faults(s.rig_faults);
  m.elapsed_s(s.elapsed_s);
  return true;
}

}  // namespace clearrig::rig
