// The in-process transport against Fast DDS: the same lockstep run flown through rig-plant and
// rig-scas over DDS (the reference) and through InProcessRunPort gives bit-identical frames.
#include <gtest/gtest.h>

#include <cstring>

#include "rig/inprocess_rig.h"
#include "rig/recording.h"
#include "tests/rig/rig_fixture.h"

using namespace clearrig;

namespace {

bool SamePilots(const rig::Recording& a, const rig::Recording& b) {
  if (a.pilots.size() != b.pilots.size()) return false;
  for (std::size_t k = 0; k < a.pilots.size(); ++k) {
    const rig::PilotSample &p = a.pilots[k], &q = b.pilots[k];
    if (p.step != q.step || std::memcmp(&p.theta_cmd_rad, &q.theta_cmd_rad, sizeof(double)) != 0 ||
        std::memcmp(&p.throttle_pct, &q.throttle_pct, sizeof(double)) != 0)
      return false;
  }
  return true;
}

rig::RunConfig NoisyFaultyDoublet() {
  rig::RunConfig c = test::QtwPoint("15", 3000);
  c.frame_divider = 2;
  c.noise_seed = 2026;
  c.manoeuvre.kind = rig::ManoeuvreKind::kDoublet;
  c.manoeuvre.duration_s = 0.5;
  c.sensors.assign(static_cast<std::size_t>(c.model.num_outputs()), rig::SensorModel{1e-3, 1e-4, 1e-5, 2});
  c.actuators.assign(static_cast<std::size_t>(c.model.num_inputs()), rig::ActuatorModel{-80.0, 80.0, 400.0});
  c.faults.push_back(rig::FaultSpec{rig::FaultKind::kSensorFreeze, c.q_output, 300, 400, 0.0});
  c.faults.push_back(rig::FaultSpec{rig::FaultKind::kActuatorLoss, 0, 600, 900, 0.5});
  c.faults.push_back(rig::FaultSpec{rig::FaultKind::kFrameDrop, 0, 1000, 1010, 0.0});
  c.faults.push_back(rig::FaultSpec{rig::FaultKind::kFrameDelay, 0, 1200, 1400, 3.0});
  return c;
}

TEST(RigInProcess, a_lockstep_run_is_bit_identical_to_the_same_run_over_fast_dds) {
  auto& env = test::RigEnv::Get();
  env.Heal();
  const rig::RunConfig c = NoisyFaultyDoublet();
  const rig::Recording dds = env.client().Fly(c);
  ASSERT_EQ(dds.outcome, rig::RunOutcome::kCompleted) << dds.message << "\n" << env.NodeDump();
  rig::InProcessRunPort port;
  const rig::Recording in = port.Fly(c);
  ASSERT_EQ(in.outcome, rig::RunOutcome::kCompleted) << in.message;
  ASSERT_EQ(in.sensors.size(), dds.sensors.size());
  EXPECT_EQ(in.sensors.size(), 1500u - 5u);  // every 2nd step, 5 frames dropped
  EXPECT_TRUE(rig::BitIdentical(in, dds));
  EXPECT_TRUE(SamePilots(in, dds));
  // The comparison can fail: another noise seed changes the frames.
  rig::RunConfig other = c;
  other.noise_seed = 2027;
  EXPECT_FALSE(rig::BitIdentical(port.Fly(other), dds));
}

TEST(RigInProcess, refuses_a_real_time_run) {
  rig::RunConfig c = test::QtwPoint("15", 100);
  c.mode = rig::StepMode::kRealtime;
  rig::InProcessRunPort port;
  EXPECT_THROW(port.Fly(c), std::invalid_argument);
}

TEST(RigInProcess, a_stop_ends_the_run_as_a_rig_fault) {
  std::atomic<bool> stop{true};
  rig::InProcessRunPort port(&stop);
  const rig::Recording r = port.Fly(test::QtwPoint("15", 100));
  EXPECT_EQ(r.outcome, rig::RunOutcome::kRigFault);
  EXPECT_TRUE(r.sensors.empty());
}

}  // namespace
