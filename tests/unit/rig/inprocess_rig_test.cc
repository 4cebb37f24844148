// The node loops on the in-process transport (no DDS participant): InProcessRunPort flies runs
// through PlantNode and ScasNode, the code rig-plant and rig-scas run, and must give the frames
// of the offline sampled-data loop (SimulateOffline: PlantEmulator and ScasStepper called
// directly, no node, no port) bit for bit; faults the nodes detect end runs as rig faults by
// the driver's rule (JudgeRunEnd). Bit-identity with Fast DDS: tests/rig/rig_inprocess_lockstep_test.cc.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <limits>
#include <memory>

#include "clearance/models/model_registry.h"
#include "clearance/models/pi_rate_scas.h"
#include "rig/inprocess_bus.h"
#include "rig/inprocess_rig.h"
#include "rig/plant_node.h"
#include "rig/recording.h"
#include "rig/scas_node.h"
#include "rig/test_point.h"

namespace clearrig::rig {
namespace {

RunConfig QtwPoint(uint64_t steps) {
  auto model = clearance::models::MakeBuiltinModel("qtw");
  auto scas = clearance::models::MakeBuiltinScas("qtw", "baseline");
  const auto& pi = dynamic_cast<const clearance::models::PiRateScas&>(*scas);
  RunConfig c = PointConfig(*model, pi, model->OperatingPoint("15"), "15");
  c.mode = StepMode::kLockstep;
  c.plant_rate_hz = 1000.0;
  c.num_steps = steps;
  c.manoeuvre.kind = ManoeuvreKind::kDoublet;
  c.manoeuvre.amplitude_rad = 0.05;
  c.manoeuvre.start_s = 0.1;
  c.manoeuvre.duration_s = 0.5;
  return c;
}

// Noise, sensor and actuator models and one fault of each frame kind: every branch of the
// loops that a campaign can switch on.
RunConfig NoisyFaultyDoublet() {
  RunConfig c = QtwPoint(3000);
  c.frame_divider = 2;
  c.noise_seed = 2026;
  c.sensors.assign(static_cast<std::size_t>(c.model.num_outputs()), SensorModel{1e-3, 1e-4, 1e-5, 2});
  c.actuators.assign(static_cast<std::size_t>(c.model.num_inputs()), ActuatorModel{-80.0, 80.0, 400.0});
  c.faults.push_back(FaultSpec{FaultKind::kSensorFreeze, c.q_output, 300, 400, 0.0});
  c.faults.push_back(FaultSpec{FaultKind::kActuatorLoss, 0, 600, 900, 0.5});
  c.faults.push_back(FaultSpec{FaultKind::kFrameDrop, 0, 1000, 1010, 0.0});
  c.faults.push_back(FaultSpec{FaultKind::kFrameDelay, 0, 1200, 1400, 3.0});
  return c;
}

bool SamePilots(const Recording& a, const Recording& b) {
  if (a.pilots.size() != b.pilots.size()) return false;
  for (std::size_t k = 0; k < a.pilots.size(); ++k) {
    if (a.pilots[k].step != b.pilots[k].step ||
        std::memcmp(&a.pilots[k].theta_cmd_rad, &b.pilots[k].theta_cmd_rad, sizeof(double)) != 0) {
      return false;
    }
  }
  return true;
}

TEST(InProcessRig, the_node_loops_give_the_offline_loops_frames_bit_for_bit) {
  const RunConfig c = NoisyFaultyDoublet();
  InProcessRunPort port;
  const Recording in = port.Fly(c);
  ASSERT_EQ(in.outcome, RunOutcome::kCompleted) << in.message;
  RunConfig offline_config = c;
  offline_config.run_id = in.config.run_id;  // the port numbers its runs; the offline loop takes it as given
  const Recording off = SimulateOffline(offline_config);
  ASSERT_EQ(off.outcome, RunOutcome::kCompleted);
  EXPECT_EQ(in.sensors.size(), 1500u - 5u);  // every 2nd step, frames 1000..1009 dropped
  EXPECT_TRUE(BitIdentical(in, off));
  EXPECT_TRUE(SamePilots(in, off));
  EXPECT_EQ(TraceGaps(in, c.num_steps), "");
  // A second run on the same nodes starts from a fresh state: the same frames again.
  const Recording again = port.Fly(c);
  EXPECT_EQ(again.config.run_id, in.config.run_id + 1);
  EXPECT_TRUE(BitIdentical(again, off));
  // The comparison can fail: another noise seed changes the frames.
  RunConfig other = c;
  other.noise_seed = 2027;
  EXPECT_FALSE(BitIdentical(port.Fly(other), off));
}

TEST(InProcessRig, reports_both_nodes_last_status_of_the_run) {
  InProcessRunPort port;
  const Recording r = port.Fly(QtwPoint(400));
  ASSERT_EQ(r.outcome, RunOutcome::kCompleted) << r.message;
  const std::vector<StatusSample> st = port.NodeStatuses(r.config.run_id);
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[0].kind, NodeKind::kPlant);
  EXPECT_EQ(st[0].state, NodeState::kReady);
  EXPECT_EQ(NameOf(st[0].message), "done");
  EXPECT_EQ(st[0].step, 400u);
  EXPECT_EQ(st[1].kind, NodeKind::kScas);
  EXPECT_EQ(NameOf(st[1].message), "done");
  EXPECT_EQ(st[1].loops, 400u);  // one answer per frame
  EXPECT_TRUE(port.NodeStatuses(r.config.run_id + 1).empty());
}

TEST(InProcessRig, a_diverging_law_ends_diverged_at_the_offline_loops_step) {
  RunConfig c = QtwPoint(20000);
  for (double& k : c.law.k_rate) k = -20.0 * k;  // rate feedback of the wrong sign
  RunConfig offline_config = c;
  offline_config.run_id = 1;
  const Recording off = SimulateOffline(offline_config);
  ASSERT_EQ(off.outcome, RunOutcome::kDiverged) << "precondition: this law diverges offline";
  InProcessRunPort port;
  const Recording in = port.Fly(c);
  EXPECT_EQ(in.outcome, RunOutcome::kDiverged) << in.message;
  EXPECT_EQ(in.sensors.size(), off.sensors.size());
  EXPECT_TRUE(BitIdentical(in, off));
  EXPECT_NE(in.message.find("diverged"), std::string::npos) << in.message;
}

TEST(InProcessRig, refuses_a_real_time_run_and_an_invalid_one) {
  InProcessRunPort port;
  RunConfig c = QtwPoint(100);
  c.mode = StepMode::kRealtime;
  EXPECT_THROW(port.Fly(c), std::invalid_argument);
  c = QtwPoint(100);
  c.x0 = Eigen::VectorXd::Zero(c.model.num_states() + 1);
  EXPECT_THROW(port.Fly(c), std::invalid_argument);
}

TEST(InProcessRig, a_stop_before_or_during_a_run_is_a_rig_fault) {
  std::atomic<bool> stop{true};
  InProcessRunPort stopped(&stop);
  const Recording before = stopped.Fly(QtwPoint(100));
  EXPECT_EQ(before.outcome, RunOutcome::kRigFault);
  EXPECT_TRUE(before.sensors.empty());

  // During: the SCAS hook raises the stop on its 200th call (each pilot command and each sensor
  // frame published calls it); the plant aborts at its next step.
  std::atomic<bool> stop_during{false};
  InProcessBus bus;
  NodeSettings settings;
  PlantNode plant(settings, bus.plant(), stop_during);
  auto scas = std::make_unique<ScasNode>(settings, bus.scas(), stop_during);
  int frames = 0;
  bus.SetScasHook([&] {
    scas->Poll();
    if (++frames == 200) stop_during = true;  // pilot and sensor publishes both call the hook
  });
  RunConfig c = QtwPoint(1000);
  c.run_id = 7;
  bus.Publish(c);
  plant.Poll();
  scas->Poll();
  ControlMsg start;
  start.command = RunCommand::kStart;
  start.run_id = 7;
  bus.Publish(start);
  scas->Poll();
  plant.Poll();
  StatusSample st, last;
  while (bus.Take(st)) {
    if (st.kind == NodeKind::kPlant) last = st;
  }
  EXPECT_EQ(last.fault_code, kFaultAborted);
  EXPECT_EQ(NameOf(last.message), "aborted");
  EXPECT_LT(last.step, 1000u);
  TraceChunk t;
  ASSERT_TRUE(bus.Take(t));
  EXPECT_TRUE(t.last);
  Recording rec;
  rec.config = c;
  rec.sensors = t.sensors;
  rec.actuators = t.actuators;
  rec.pilots = t.pilots;
  EXPECT_EQ(JudgeRunEnd(rec, last.fault_code, NameOf(last.message), t.steps), "aborted");  // no verdict
}

TEST(InProcessRig, a_silent_scas_is_a_rig_fault_of_the_plants_lockstep_timeout) {
  // No SCAS on the bus: the plant's first frame finds no answer within its step timeout.
  std::atomic<bool> stop{false};
  InProcessBus bus;
  NodeSettings settings;
  settings.step_timeout = std::chrono::milliseconds(60);
  PlantNode plant(settings, bus.plant(), stop);
  RunConfig c = QtwPoint(100);
  c.run_id = 3;
  bus.Publish(c);
  plant.Poll();
  ControlMsg start;
  start.command = RunCommand::kStart;
  start.run_id = 3;
  bus.Publish(start);
  plant.Poll();
  StatusSample st, last;
  while (bus.Take(st)) last = st;
  EXPECT_EQ(last.state, NodeState::kFault);
  EXPECT_EQ(last.fault_code, kFaultScasSilent);
  EXPECT_EQ(NameOf(last.message), "rig fault: no actuator frame for step 0");
  // The lifecycle the nodes share: an ABORT of the run returns the plant to ready.
  ControlMsg abort;
  abort.command = RunCommand::kAbort;
  abort.run_id = 3;
  bus.Publish(abort);
  plant.Poll();
  ASSERT_TRUE(bus.Take(st));
  EXPECT_EQ(st.state, NodeState::kReady);
  EXPECT_EQ(NameOf(st.message), "ready");
}

TEST(InProcessRig, a_refused_configuration_faults_the_node_with_bad_config) {
  std::atomic<bool> stop{false};
  InProcessBus bus;
  ScasNode scas(NodeSettings{}, bus.scas(), stop);
  RunConfig c = QtwPoint(100);
  c.law.k_p = std::numeric_limits<double>::quiet_NaN();
  bus.Publish(c);
  scas.Poll();
  StatusSample st;
  ASSERT_TRUE(bus.Take(st));
  EXPECT_EQ(st.kind, NodeKind::kScas);
  EXPECT_EQ(st.state, NodeState::kFault);
  EXPECT_EQ(st.fault_code, kFaultBadConfig);
  EXPECT_NE(NameOf(st.message).find("law.k_p"), std::string::npos) << NameOf(st.message);
}

TEST(JudgeRunEnd, only_a_complete_trace_or_a_divergence_gives_a_verdict) {
  RunConfig c = QtwPoint(200);
  c.run_id = 1;
  const Recording full = SimulateOffline(c);
  Recording r = full;
  EXPECT_EQ(JudgeRunEnd(r, kFaultNone, "done", 200), "");
  EXPECT_EQ(r.outcome, RunOutcome::kCompleted);
  r = full;
  EXPECT_EQ(JudgeRunEnd(r, kFaultNone, "done", 150), "trace incomplete: the plant's last block covers 150 of 200 steps");
  r = full;
  r.sensors.erase(r.sensors.begin() + 50, r.sensors.begin() + 60);
  r.actuators.erase(r.actuators.begin() + 50, r.actuators.begin() + 60);
  EXPECT_EQ(JudgeRunEnd(r, kFaultNone, "done", 200).rfind("trace incomplete: sensor frames of steps 50..59 missing", 0), 0u);
  r = full;
  EXPECT_EQ(JudgeRunEnd(r, kFaultScasSilent, "rig fault: SCAS liveliness lost", 200), "rig fault: SCAS liveliness lost");
  r = full;
  r.actuators.pop_back();  // a diverged run may end without the last frame's answer
  EXPECT_EQ(JudgeRunEnd(r, kFaultDiverged, "plant diverged at step 199", 200), "");
  EXPECT_EQ(r.outcome, RunOutcome::kDiverged);
  EXPECT_EQ(r.message, "plant diverged at step 199");
}

}  // namespace
}  // namespace clearrig::rig
