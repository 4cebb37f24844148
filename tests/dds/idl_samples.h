#pragma once
// Test samples of every IDL type with every field set to a distinct, seed-dependent value.

#include <cstdint>
#include <string>

#include "idl_gen/clearrig.h"

namespace clearrig::test {

/// Deterministic value source: each call returns the next distinct value.
class Values {
 public:
  explicit Values(uint64_t seed) : state_(seed * 1000003ULL + 17) {}
  /// Next unsigned value.
  uint64_t U() { return state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL; }
  /// Next 32-bit value.
  uint32_t U32() { return static_cast<uint32_t>(U() >> 33); }
  /// Next double in about [-1000, 1000) with a non-trivial mantissa.
  double D() { return static_cast<double>(static_cast<int64_t>(U() >> 11) % 2000000000LL) * 1e-6 - 1000.0 + 1e-13; }
  /// Next printable char.
  char C() { return static_cast<char>('a' + static_cast<char>(U() >> 60)); }

 private:
  uint64_t state_;
};

template <std::size_t N>
void FillName(Values& v, std::array<char, N>& a) {
  for (std::size_t i = 0; i + 1 < N; ++i) a[i] = v.C();
  a[N - 1] = '\0';
}
template <std::size_t N>
void FillD(Values& v, std::array<double, N>& a) {
  for (auto& x : a) x = v.D();
}

inline idl::PlantConfig SamplePlantConfig(uint64_t seed) {
  Values v(seed);
  idl::PlantConfig m;
  m.run_id(v.U());
  m.timestamp_ns(v.U());
  FillName(v, m.model_name());
  FillName(v, m.point_name());
  FillName(v, m.schedule_name());
  m.tilt_deg(v.D());
  m.num_params(v.U32());
  for (auto& n : m.param_names()) FillName(v, n);
  FillD(v, m.param_values());
  m.num_states(v.U32());
  m.num_inputs(v.U32());
  m.num_outputs(v.U32());
  for (auto& n : m.state_names()) FillName(v, n);
  for (auto& n : m.input_names()) FillName(v, n);
  for (auto& n : m.output_names()) FillName(v, n);
  for (auto& r : m.a()) FillD(v, r);
  for (auto& r : m.b()) FillD(v, r);
  for (auto& r : m.c()) FillD(v, r);
  for (auto& r : m.d()) FillD(v, r);
  FillD(v, m.x0());
  m.mode(v.U32());
  m.plant_rate_hz(v.D());
  m.frame_divider(v.U32());
  m.num_steps(v.U());
  m.noise_seed(v.U());
  FillD(v, m.sensor_noise_std());
  FillD(v, m.sensor_bias());
  FillD(v, m.sensor_quantum());
  for (auto& x : m.sensor_delay_steps()) x = v.U32();
  FillD(v, m.actuator_min());
  FillD(v, m.actuator_max());
  FillD(v, m.actuator_rate_limit());
  m.num_faults(v.U32());
  for (auto& f : m.faults()) {
    f.kind(v.U32());
    f.channel(v.U32());
    f.start_step(v.U());
    f.end_step(v.U());
    f.value(v.D());
  }
  m.manoeuvre(v.U32());
  m.man_amplitude(v.D());
  m.man_start_s(v.D());
  m.man_duration_s(v.D());
  m.man_f0_hz(v.D());
  m.man_f1_hz(v.D());
  m.throttle_pct(v.D());
  m.law_kind(v.U32());
  m.num_gains(v.U32());
  for (auto& n : m.gain_names()) FillName(v, n);
  FillD(v, m.gains());
  m.num_effectors(v.U32());
  for (auto& e : m.effector_inputs()) e = v.U32();
  m.throttle_input(static_cast<int32_t>(v.U32()));
  m.integrator_limit(v.D());
  FillD(v, m.scas_out_min());
  FillD(v, m.scas_out_max());
  m.theta_output(v.U32());
  m.q_output(v.U32());
  return m;
}

inline idl::RunControl SampleRunControl(uint64_t seed) {
  Values v(seed);
  idl::RunControl m;
  m.run_id(v.U());
  m.timestamp_ns(v.U());
  m.command_seq(v.U());
  m.command(v.U32());
  return m;
}

inline idl::SensorFrame SampleSensorFrame(uint64_t seed) {
  Values v(seed);
  idl::SensorFrame m;
  m.run_id(v.U());
  m.step(v.U());
  m.timestamp_ns(v.U());
  m.timestamp_sample_ns(v.U());
  m.pilot_step(v.U());
  m.num_outputs(v.U32());
  FillD(v, m.y());
  m.valid_mask(v.U32());
  FillD(v, m.x());
  FillD(v, m.u_applied());
  return m;
}

inline idl::ActuatorFrame SampleActuatorFrame(uint64_t seed) {
  Values v(seed);
  idl::ActuatorFrame m;
  m.run_id(v.U());
  m.step(v.U());
  m.timestamp_ns(v.U());
  m.timestamp_sample_ns(v.U());
  m.num_inputs(v.U32());
  FillD(v, m.u_cmd());
  m.e_theta(v.D());
  m.integrator(v.D());
  return m;
}

inline idl::PilotCommand SamplePilotCommand(uint64_t seed) {
  Values v(seed);
  idl::PilotCommand m;
  m.run_id(v.U());
  m.step(v.U());
  m.timestamp_ns(v.U());
  m.theta_cmd_rad(v.D());
  m.throttle_pct(v.D());
  return m;
}

inline idl::NodeStatus SampleNodeStatus(uint64_t seed) {
  Values v(seed);
  idl::NodeStatus m;
  m.node_id(v.U32());
  m.kind(v.U32());
  FillName(v, m.name());
  m.state(v.U32());
  m.run_id(v.U());
  m.step(v.U());
  m.timestamp_ns(v.U());
  m.loops(v.U());
  m.late_loops(v.U());
  m.overruns(v.U());
  for (auto& h : m.lateness_hist()) h = v.U();
  m.jitter_p50_ns(v.D());
  m.jitter_p99_ns(v.D());
  m.fault_code(v.U32());
  FillName(v, m.message());
  return m;
}

inline idl::CampaignProgress SampleCampaignProgress(uint64_t seed) {
  Values v(seed);
  idl::CampaignProgress m;
  m.campaign_id(v.U());
  m.timestamp_ns(v.U());
  FillName(v, m.method_id());
  m.points_done(v.U32());
  m.points_total(v.U32());
  m.points_failed(v.U32());
  m.rig_faults(v.U32());
  m.elapsed_s(v.D());
  return m;
}

}  // namespace clearrig::test
