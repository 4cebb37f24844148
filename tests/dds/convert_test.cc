// The IDL <-> rig-type conversion layer: exact round trips, non-finite values rejected.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include <cmath>
#include <limits>

#include "rig/convert.h"
#include "tests/dds/small_config.h"

using namespace clearrig;

namespace {

using test::SmallConfig;

TEST(Convert, run_config_round_trips_exactly) {
  const rig::RunConfig c = SmallConfig();
  const rig::RunConfig r = rig::FromIdl(rig::ToIdl(c));
  EXPECT_EQ(r.run_id, c.run_id);
  EXPECT_EQ(r.model_name, c.model_name);
  EXPECT_EQ(r.point_name, c.point_name);
  EXPECT_EQ(r.schedule_name, c.schedule_name);
  EXPECT_EQ(r.tilt_deg, c.tilt_deg);
  EXPECT_EQ(r.params, c.params);
  EXPECT_EQ(r.model.a, c.model.a);
  EXPECT_EQ(r.model.b, c.model.b);
  EXPECT_EQ(r.model.c, c.model.c);
  EXPECT_EQ(r.model.d, c.model.d);
  EXPECT_EQ(r.model.state_names, c.model.state_names);
  EXPECT_EQ(r.model.input_names, c.model.input_names);
  EXPECT_EQ(r.model.output_names, c.model.output_names);
  EXPECT_EQ(r.x0, c.x0);
  EXPECT_EQ(r.plant_rate_hz, c.plant_rate_hz);
  EXPECT_EQ(r.frame_divider, c.frame_divider);
  EXPECT_EQ(r.num_steps, c.num_steps);
  EXPECT_EQ(r.noise_seed, c.noise_seed);
  ASSERT_EQ(r.sensors.size(), 2u);
  EXPECT_EQ(r.sensors[0].noise_std, 0.001);
  EXPECT_EQ(r.sensors[0].bias, 0.002);
  EXPECT_EQ(r.sensors[0].quantum, 0.0001);
  EXPECT_EQ(r.sensors[0].delay_steps, 3);
  ASSERT_EQ(r.actuators.size(), 1u);
  EXPECT_EQ(r.actuators[0].min_pct, -30.0);
  EXPECT_EQ(r.actuators[0].max_pct, 40.0);
  EXPECT_EQ(r.actuators[0].rate_limit, 200.0);
  ASSERT_EQ(r.faults.size(), 2u);
  EXPECT_EQ(r.faults[0].kind, rig::FaultKind::kSensorBiasStep);
  EXPECT_EQ(r.faults[0].channel, 1);
  EXPECT_EQ(r.faults[0].start_step, 100u);
  EXPECT_EQ(r.faults[0].end_step, 200u);
  EXPECT_EQ(r.faults[0].value, 0.05);
  EXPECT_EQ(r.faults[1].kind, rig::FaultKind::kActuatorLoss);
  EXPECT_EQ(r.manoeuvre.kind, rig::ManoeuvreKind::kDoublet);
  EXPECT_EQ(r.manoeuvre.amplitude_rad, 0.04);
  EXPECT_EQ(r.manoeuvre.duration_s, 0.7);
  EXPECT_EQ(r.manoeuvre.f1_hz, 3.0);
  EXPECT_EQ(r.manoeuvre.throttle_pct, 12.0);
  EXPECT_EQ(r.law.k_p, -150.0);
  EXPECT_EQ(r.law.k_i, -100.0);
  EXPECT_EQ(r.law.k_rate, c.law.k_rate);
  EXPECT_EQ(r.law.effector_inputs, c.law.effector_inputs);
  EXPECT_EQ(r.law.gain_names, c.law.gain_names);
  EXPECT_EQ(r.law.throttle_input, -1);
  EXPECT_EQ(r.law.integrator_limit, 2.5);
  EXPECT_EQ(r.law.out_min, std::vector<double>{-100.0});
  EXPECT_EQ(r.theta_output, 1);
  EXPECT_EQ(r.q_output, 0);
}

TEST(Convert, non_finite_model_entry_is_rejected_on_both_sides) {
  rig::RunConfig c = SmallConfig();
  c.model.a(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(rig::ToIdl(c), std::invalid_argument);
  idl::PlantConfig m = rig::ToIdl(SmallConfig());
  m.b()[1][0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(rig::FromIdl(m), std::invalid_argument);
}

// Found by tests/fuzz/fuzz_dds_messages: a PlantConfig with finite but absurd entries
// (|A| ~ 1e173 at 500 Hz) was accepted, and the plant then integrated a discretized model full of
// infinities and NaN. Such a config is refused at the edge like a non-finite one.
TEST(Convert, a_config_whose_plant_does_not_discretize_to_finite_matrices_is_refused) {
  idl::PlantConfig m = rig::ToIdl(SmallConfig());
  m.a()[0][0] = 5e173;
  try {
    (void)rig::FromIdl(m);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("PlantConfig.a"), std::string::npos) << e.what();
  }
  m = rig::ToIdl(SmallConfig());
  m.a()[1][1] = 1e200;
  EXPECT_THROW((void)rig::FromIdl(m), std::invalid_argument);
  // A stiff but representable plant still passes.
  m = rig::ToIdl(SmallConfig());
  m.a()[0][0] = -1e4;
  EXPECT_NO_THROW((void)rig::FromIdl(m));
}

TEST(Convert, out_of_bounds_counts_are_rejected) {
  idl::PlantConfig m = rig::ToIdl(SmallConfig());
  m.num_states(17);
  EXPECT_THROW(rig::FromIdl(m), std::invalid_argument);
  m = rig::ToIdl(SmallConfig());
  m.theta_output(5);
  EXPECT_THROW(rig::FromIdl(m), std::invalid_argument);
  rig::RunConfig big = SmallConfig();
  big.faults.assign(9, {rig::FaultKind::kSensorFreeze, 0, 1, 0, 0.0});
  EXPECT_THROW(rig::ToIdl(big), std::invalid_argument);
}

TEST(Convert, nan_in_a_sensor_frames_truth_is_rejected_without_throwing_and_a_nan_measurement_passes) {
  rig::SensorSample s;
  s.num_outputs = 2;
  s.y[0] = 1.5;
  idl::SensorFrame m;
  ASSERT_TRUE(rig::ToIdl(s, m));
  rig::SensorSample back;
  ASSERT_TRUE(rig::FromIdl(m, back));
  EXPECT_EQ(back.y[0], 1.5);
  m.y()[3] = std::nan("");  // a failed sensor (ICD rule L8): carried, the SCAS holds
  ASSERT_TRUE(rig::FromIdl(m, back));
  EXPECT_TRUE(std::isnan(back.y[3]));
  m.x()[1] = std::nan("");  // the plant's state must be finite
  EXPECT_FALSE(rig::FromIdl(m, back));
  s.x[2] = -std::numeric_limits<double>::infinity();
  EXPECT_FALSE(rig::ToIdl(s, m));
}

TEST(Convert, a_trace_block_drops_invalid_frames_and_refuses_counts_beyond_its_bounds) {
  auto b = std::make_unique<idl::TraceBlock>();
  b->run_id(7);
  b->seq(2);
  b->last(true);
  b->num_sensors(3);
  b->num_actuators(2);
  for (uint32_t i = 0; i < 3; ++i) {
    b->sensors()[i].step(10 + i);
    b->sensors()[i].num_outputs(1);
  }
  b->sensors()[1].x()[0] = std::nan("");  // dropped and counted
  b->actuators()[0].step(10);
  b->actuators()[1].step(11);
  b->actuators()[1].u_cmd()[2] = 4.5;
  b->actuators()[2].step(99);  // beyond num_actuators: not read
  rig::TraceChunk t;
  ASSERT_TRUE(rig::FromIdl(*b, t));
  EXPECT_EQ(t.run_id, 7u);
  EXPECT_EQ(t.seq, 2u);
  EXPECT_TRUE(t.last);
  ASSERT_EQ(t.sensors.size(), 2u);
  EXPECT_EQ(t.sensors[0].step, 10u);
  EXPECT_EQ(t.sensors[1].step, 12u);
  ASSERT_EQ(t.actuators.size(), 2u);
  EXPECT_EQ(t.actuators[1].u_cmd[2], 4.5);
  EXPECT_EQ(t.invalid_frames, 1);
  b->num_sensors(idl::kTraceBlockFrames + 1);
  EXPECT_FALSE(rig::FromIdl(*b, t));
}

TEST(Convert, frames_round_trip_every_field) {
  rig::ActuatorSample a;
  a.run_id = 3;
  a.step = 99;
  a.timestamp_ns = 5;
  a.timestamp_sample_ns = 4;
  a.num_inputs = 3;
  a.u_cmd = {1, 2, 3, 4, 5, 6, 7, 8};
  a.e_theta = 0.1;
  a.integrator = -0.2;
  idl::ActuatorFrame am;
  ASSERT_TRUE(rig::ToIdl(a, am));
  rig::ActuatorSample a2;
  ASSERT_TRUE(rig::FromIdl(am, a2));
  EXPECT_EQ(a2.run_id, 3u);
  EXPECT_EQ(a2.step, 99u);
  EXPECT_EQ(a2.timestamp_ns, 5u);
  EXPECT_EQ(a2.timestamp_sample_ns, 4u);
  EXPECT_EQ(a2.num_inputs, 3);
  EXPECT_EQ(a2.u_cmd, a.u_cmd);
  EXPECT_EQ(a2.e_theta, 0.1);
  EXPECT_EQ(a2.integrator, -0.2);
  am.e_theta(std::nan(""));
  EXPECT_FALSE(rig::FromIdl(am, a2));

  rig::StatusSample st;
  st.node_id = 12;
  st.kind = rig::NodeKind::kScas;
  rig::CopyName("rig-scas", st.name);
  st.state = rig::NodeState::kRunning;
  st.lateness_hist = {1, 2, 3, 4, 5, 6, 7, 8};
  st.jitter_p99_ns = 1234.5;
  rig::CopyName("ok", st.message);
  idl::NodeStatus sm;
  ASSERT_TRUE(rig::ToIdl(st, sm));
  rig::StatusSample st2;
  ASSERT_TRUE(rig::FromIdl(sm, st2));
  EXPECT_EQ(rig::NameOf(st2.name), "rig-scas");
  EXPECT_EQ(st2.kind, rig::NodeKind::kScas);
  EXPECT_EQ(st2.state, rig::NodeState::kRunning);
  EXPECT_EQ(st2.lateness_hist, st.lateness_hist);
  EXPECT_EQ(st2.jitter_p99_ns, 1234.5);
  sm.state(9);
  EXPECT_FALSE(rig::FromIdl(sm, st2));
}

}  // namespace
