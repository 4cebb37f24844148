// Every fault injection changes the rig trace the way it should (real processes, lockstep
// unless stated).
#include <gtest/gtest.h>

#include <cmath>

#include "rig/recording.h"
#include "tests/rig/rig_fixture.h"

using namespace clearrig;

namespace {

constexpr uint64_t kSteps = 1000;
constexpr uint64_t kStart = 400;
constexpr uint64_t kEnd = 600;

rig::Recording FlyWith(const rig::FaultSpec& f) {
  auto& env = test::RigEnv::Get();
  env.Heal();
  rig::RunConfig c = test::QtwPoint("15", kSteps);
  c.faults = {f};
  rig::Recording r = env.client().Fly(c);
  EXPECT_EQ(r.outcome, rig::RunOutcome::kCompleted) << r.message;
  return r;
}

const rig::SensorSample* At(const rig::Recording& r, uint64_t step) {
  for (const auto& s : r.sensors) {
    if (s.step == step) return &s;
  }
  return nullptr;
}

int Theta() { return test::QtwPoint().theta_output; }
int Effector() { return test::QtwPoint().law.effector_inputs.back(); }

TEST(RigFaultInjection, sensor_freeze_holds_the_channel) {
  const auto r = FlyWith({rig::FaultKind::kSensorFreeze, Theta(), kStart, kEnd, 0.0});
  ASSERT_EQ(r.sensors.size(), kSteps);
  const auto th = static_cast<size_t>(Theta());
  const double held = r.sensors[kStart - 1].y[th];
  for (uint64_t k = kStart; k < kEnd; ++k) EXPECT_EQ(r.sensors[k].y[th], held) << k;
  EXPECT_NE(r.sensors[kStart + 50].x[th], held);  // the true attitude kept moving
  EXPECT_NE(r.sensors[kEnd + 10].y[th], held);    // and the sensor follows again afterwards
}

TEST(RigFaultInjection, sensor_dropout_reads_zero_and_clears_valid) {
  const auto r = FlyWith({rig::FaultKind::kSensorDropout, Theta(), kStart, kEnd, 0.0});
  ASSERT_EQ(r.sensors.size(), kSteps);  // a faulted run has fewer frames: stop before indexing
  const auto th = static_cast<size_t>(Theta());
  for (uint64_t k = kStart; k < kEnd; ++k) {
    EXPECT_EQ(r.sensors[k].y[th], 0.0);
    EXPECT_EQ(r.sensors[k].valid_mask & (1u << th), 0u);
  }
  EXPECT_NE(r.sensors[kEnd].valid_mask & (1u << th), 0u);
}

TEST(RigFaultInjection, sensor_bias_step_offsets_the_measurement) {
  const auto r = FlyWith({rig::FaultKind::kSensorBiasStep, Theta(), kStart, 0, 0.01});
  ASSERT_EQ(r.sensors.size(), kSteps);  // a faulted run has fewer frames: stop before indexing
  const auto th = static_cast<size_t>(Theta());
  for (uint64_t k = 0; k < kSteps; ++k) {
    const double bias = r.sensors[k].y[th] - r.sensors[k].x[th];
    EXPECT_NEAR(bias, k >= kStart ? 0.01 : 0.0, 1e-12) << k;
  }
}

TEST(RigFaultInjection, actuator_stuck_holds_the_position) {
  const auto r = FlyWith({rig::FaultKind::kActuatorStuck, Effector(), kStart, 0, 0.0});
  ASSERT_EQ(r.sensors.size(), kSteps);  // a faulted run has fewer frames: stop before indexing
  const auto e = static_cast<size_t>(Effector());
  // u_applied of frame k is the position over step k-1.
  const double held = r.sensors[kStart].u_applied[e];
  for (uint64_t k = kStart + 1; k < kSteps; ++k) EXPECT_EQ(r.sensors[k].u_applied[e], held) << k;
  EXPECT_NE(r.actuators[kStart + 100].u_cmd[e], held);  // the law keeps commanding
}

TEST(RigFaultInjection, loss_of_effectiveness_changes_the_response_only_after_onset) {
  const auto r = FlyWith({rig::FaultKind::kActuatorLoss, Effector(), kStart, 0, 0.3});
  ASSERT_EQ(r.sensors.size(), kSteps);  // a faulted run has fewer frames: stop before indexing
  const auto nominal = rig::SimulateOffline(test::QtwPoint("15", kSteps));
  const auto th = static_cast<size_t>(Theta());
  for (uint64_t k = 0; k <= kStart; ++k) EXPECT_EQ(r.sensors[k].x[th], nominal.sensors[k].x[th]) << k;
  EXPECT_GT(std::abs(r.sensors[kSteps - 1].x[th] - nominal.sensors[kSteps - 1].x[th]), 1e-6);
}

TEST(RigFaultInjection, dropped_frames_are_not_published_and_the_run_continues) {
  const auto r = FlyWith({rig::FaultKind::kFrameDrop, 0, kStart, kEnd, 0.0});
  EXPECT_EQ(r.sensors.size(), kSteps - (kEnd - kStart));
  EXPECT_EQ(At(r, kStart + 10), nullptr);
  EXPECT_NE(At(r, kEnd), nullptr);
  EXPECT_NE(At(r, kSteps - 1), nullptr);
}

TEST(RigFaultInjection, a_real_time_frame_dropout_longer_than_the_silence_bound_is_not_a_rig_fault) {
  // GIVEN a 500 Hz real-time run whose frames 400..599 are dropped (0.4 s without a sensor
  // frame, and so without an answer: ten times the 40 ms silent-SCAS bound)
  auto& env = test::RigEnv::Get();
  env.Heal();
  rig::RunConfig c = test::QtwPoint("15", kSteps);
  c.mode = rig::StepMode::kRealtime;
  c.plant_rate_hz = 500.0;
  c.faults = {{rig::FaultKind::kFrameDrop, 0, kStart, kEnd, 0.0}};
  const rig::Recording r = env.client().Fly(c);
  // THEN the plant does not blame the SCAS for the frames it dropped itself
  EXPECT_EQ(r.outcome, rig::RunOutcome::kCompleted) << r.message;
  EXPECT_EQ(r.sensors.size(), kSteps - (kEnd - kStart));
  EXPECT_EQ(At(r, kStart + 10), nullptr);
  EXPECT_NE(At(r, kSteps - 1), nullptr);
}

TEST(RigFaultInjection, delayed_frames_apply_commands_late) {
  const auto r = FlyWith({rig::FaultKind::kFrameDelay, 0, 0, 0, 5.0});
  ASSERT_EQ(r.sensors.size(), kSteps);  // a faulted run has fewer frames: stop before indexing
  const auto e = static_cast<size_t>(Effector());
  // Position over step k (reported in frame k+1) is the command answering frame k-5.
  for (uint64_t k = 10; k + 1 < kSteps; ++k) {
    EXPECT_EQ(r.sensors[k + 1].u_applied[e], r.actuators[k - 5].u_cmd[e]) << k;
  }
}

}  // namespace
