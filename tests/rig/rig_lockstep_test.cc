// Lockstep runs through real rig-plant / rig-scas processes on the loopback profile.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>

#include "clearance/lti/discretize.h"
#include "clearance/models/discrete_scas.h"
#include "rig/recording_file.h"
#include "rig/scas_stepper.h"
#include "tests/rig/rig_fixture.h"

using namespace clearrig;
using namespace std::chrono_literals;

namespace {

// Independent reference of the sampled-data loop: exact ZOH plant (clearance::DiscretizeZoh)
// and the core discrete law, actuator frame k applied over [k, k+1). Returns theta(k).
std::vector<double> ReferenceTheta(const rig::RunConfig& c) {
  const auto g = clearance::DiscretizeZoh(c.model, 1.0 / c.plant_rate_hz);
  auto law = clearance::models::DiscreteScas::PiRate(
      rig::CoreLawConfig(c.law, c.model.input_names, "theta", "q"), c.model.input_names, c.plant_rate_hz);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(g.num_states());
  std::vector<double> theta;
  const int th = c.model.StateIndex("theta"), q = c.model.StateIndex("q");
  for (uint64_t k = 0; k < c.num_steps; ++k) {
    theta.push_back(x(th));
    clearance::models::SensorInputs s;
    s.value[0] = x(th);
    s.value[1] = x(q);
    clearance::models::PilotInputs p;
    p.value[0] = static_cast<double>(k) / c.plant_rate_hz >= c.manoeuvre.start_s ? c.manoeuvre.amplitude_rad : 0.0;
    const auto u = law.Step(s, p);
    Eigen::VectorXd uv(g.num_inputs());
    for (int i = 0; i < g.num_inputs(); ++i) uv(i) = u.command[static_cast<size_t>(i)];
    x = g.a * x + g.b * uv;
  }
  return theta;
}

TEST(RigLockstep, qtw_tilt15_pitch_step_equals_offline_simulation_to_1e9) {
  auto& env = test::RigEnv::Get();
  env.Heal();
  const rig::RunConfig c = test::QtwPoint("15", 2000);
  const rig::Recording rec = env.client().Fly(c);
  ASSERT_EQ(rec.outcome, rig::RunOutcome::kCompleted) << rec.message;
  ASSERT_EQ(rec.sensors.size(), 2000u);
  ASSERT_EQ(rec.actuators.size(), 2000u);
  const rig::Recording off = rig::SimulateOffline(rec.config);
  EXPECT_LE(rig::MaxTraceDifference(rec, off), 1e-9);
  // And against the independent reference loop.
  const auto theta = ReferenceTheta(rec.config);
  const int th = c.theta_output;
  double worst = 0.0;
  for (size_t k = 0; k < theta.size(); ++k) worst = std::max(worst, std::abs(rec.sensors[k].y[static_cast<size_t>(th)] - theta[k]));
  EXPECT_LE(worst, 1e-9);
  // The step was actually flown: theta moves towards the 0.05 rad command.
  EXPECT_GT(std::abs(rec.sensors.back().y[static_cast<size_t>(th)]), 0.005);
}

TEST(RigLockstep, two_noisy_runs_from_the_same_seed_are_bit_identical_under_load) {
  auto& env = test::RigEnv::Get();
  env.Heal();
  rig::RunConfig c = test::QtwPoint("15", 1500);
  for (auto& s : c.sensors) s.noise_std = 0.0;
  c.sensors.assign(static_cast<size_t>(c.model.num_outputs()), rig::SensorModel{1e-3, 0.0, 1e-5, 2});
  c.noise_seed = 1234;
  const rig::Recording a = env.client().Fly(c);
  ASSERT_EQ(a.outcome, rig::RunOutcome::kCompleted) << a.message;
  // Second run while two threads burn CPU (bounded: they stop with the run).
  std::atomic<bool> stop{false};
  std::vector<std::thread> burners;
  for (int i = 0; i < 2; ++i) {
    burners.emplace_back([&stop] {
      volatile double z = 1.0;
      while (!stop) z = z * 1.0000001 + 1e-9;
    });
  }
  const rig::Recording b = env.client().Fly(c);
  stop = true;
  for (auto& t : burners) t.join();
  ASSERT_EQ(b.outcome, rig::RunOutcome::kCompleted) << b.message;
  EXPECT_TRUE(rig::BitIdentical(a, b));
  // The noise is really there: the run differs from a noiseless one.
  rig::RunConfig quiet = c;
  quiet.sensors.assign(quiet.sensors.size(), rig::SensorModel{});
  EXPECT_GT(rig::MaxTraceDifference(a, rig::SimulateOffline(quiet)), 1e-5);
}

TEST(RigLockstep, recorded_run_replays_through_the_law_exactly) {
  auto& env = test::RigEnv::Get();
  env.Heal();
  rig::RunConfig c = test::QtwPoint("30", 800);
  c.manoeuvre.kind = rig::ManoeuvreKind::kDoublet;
  c.manoeuvre.duration_s = 0.2;
  const rig::Recording rec = env.client().Fly(c);
  ASSERT_EQ(rec.outcome, rig::RunOutcome::kCompleted) << rec.message;
  const std::string path = ::testing::TempDir() + "/clearrig_replay_test.rec";
  rig::SaveRecording(rec, path);
  const rig::Recording loaded = rig::LoadRecording(path);
  std::remove(path.c_str());
  const auto replayed = rig::ReplayScas(loaded);
  ASSERT_EQ(replayed.size(), rec.actuators.size());
  for (size_t k = 0; k < replayed.size(); ++k) {
    ASSERT_EQ(replayed[k].step, rec.actuators[k].step);
    for (int i = 0; i < rig::kMaxInputs; ++i) {
      ASSERT_EQ(replayed[k].u_cmd[static_cast<size_t>(i)], rec.actuators[k].u_cmd[static_cast<size_t>(i)]) << "step " << k;
    }
  }
}

TEST(RigLockstep, every_frame_of_a_divided_run_arrives_once_in_order_across_trace_blocks) {
  auto& env = test::RigEnv::Get();
  env.Heal();
  // 1001 plant steps, a frame every 3: 334 frames = 10 full trace blocks of 32 and a part.
  rig::RunConfig c = test::QtwPoint("15", 1001);
  c.frame_divider = 3;
  const rig::Recording rec = env.client().Fly(c);
  ASSERT_EQ(rec.outcome, rig::RunOutcome::kCompleted) << rec.message;
  ASSERT_EQ(rec.sensors.size(), 334u);
  ASSERT_EQ(rec.actuators.size(), 334u);
  for (size_t i = 0; i < rec.sensors.size(); ++i) {
    ASSERT_EQ(rec.sensors[i].step, 3 * i);
    ASSERT_EQ(rec.actuators[i].step, 3 * i);
  }
  EXPECT_LE(rig::MaxTraceDifference(rec, rig::SimulateOffline(rec.config)), 1e-9);
}

TEST(RigRealTime, a_500_hz_run_records_every_frame_and_replays_through_the_law_exactly) {
  auto& env = test::RigEnv::Get();
  env.Heal();
  // GIVEN a real-time run at 500 Hz for 0.7 s (350 frames: not a multiple of the 32-frame block)
  rig::RunConfig c = test::QtwPoint("15", 350);
  c.mode = rig::StepMode::kRealtime;
  c.plant_rate_hz = 500.0;
  const auto t0 = std::chrono::steady_clock::now();
  const rig::Recording rec = env.client().Fly(c);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(rec.outcome, rig::RunOutcome::kCompleted) << rec.message;
  // THEN it took real time (0.7 s of simulated time, not lockstep speed)
  EXPECT_GT(s, 0.65);
  // AND every sensor frame is recorded once, in order, paced at the period on the plant's clock
  ASSERT_EQ(rec.sensors.size(), 350u);
  for (size_t i = 0; i < rec.sensors.size(); ++i) ASSERT_EQ(rec.sensors[i].step, i);
  const double span_s = static_cast<double>(rec.sensors.back().timestamp_ns - rec.sensors.front().timestamp_ns) * 1e-9;
  EXPECT_NEAR(span_s, 349.0 / 500.0, 0.05);
  // AND the SCAS answered every frame (the answer to the last one is recorded too)
  ASSERT_EQ(rec.actuators.size(), 350u);
  for (size_t i = 0; i < rec.actuators.size(); ++i) ASSERT_EQ(rec.actuators[i].step, i);
  // AND the plant reports its loop and deadline statistics: a healthy SCAS misses (almost) no
  // actuator deadline (requested at 2 frame periods; 0 of 350 on a quiet machine)
  bool plant_seen = false;
  for (const auto& [id, v] : env.client().nodes()) {
    if (v.status.kind != rig::NodeKind::kPlant || v.status.run_id != rec.config.run_id) continue;
    plant_seen = true;
    EXPECT_EQ(v.status.loops, 350u);
    EXPECT_LT(v.status.deadline_misses, 35u);
  }
  EXPECT_TRUE(plant_seen);
  // AND replaying the recorded frames through the law reproduces the SCAS's answers exactly
  const auto replayed = rig::ReplayScas(rec);
  ASSERT_EQ(replayed.size(), rec.actuators.size());
  for (size_t k = 0; k < replayed.size(); ++k) {
    for (int i = 0; i < rig::kMaxInputs; ++i) {
      ASSERT_EQ(replayed[k].u_cmd[static_cast<size_t>(i)], rec.actuators[k].u_cmd[static_cast<size_t>(i)]) << "step " << k;
    }
  }
}

TEST(RigRealTime, real_time_and_lockstep_runs_alternate_on_the_same_nodes) {
  // A real-time run leaves finite deadlines on the actuator topic; the next lockstep
  // configuration takes them back to infinite. Fast DDS 2.9 aborts a node whose deadline goes
  // back to infinite while its timer is due (seen: rig-scas died on the lockstep run after a
  // real-time one), so alternate a few times on the same processes.
  auto& env = test::RigEnv::Get();
  env.Heal();
  const pid_t plant = env.local().plant().pid(), scas = env.local().scas().pid();
  for (int i = 0; i < 4; ++i) {
    rig::RunConfig rt = test::QtwPoint("15", 100);
    rt.mode = rig::StepMode::kRealtime;
    rt.plant_rate_hz = 500.0;
    const rig::Recording a = env.client().Fly(rt);
    ASSERT_EQ(a.outcome, rig::RunOutcome::kCompleted) << "real-time run " << i << ": " << a.message << "\n" << env.NodeDump();
    const rig::Recording b = env.client().Fly(test::QtwPoint("15", 200));
    ASSERT_EQ(b.outcome, rig::RunOutcome::kCompleted) << "lockstep run " << i << ": " << b.message;
    ASSERT_EQ(b.actuators.size(), 200u);
  }
  EXPECT_TRUE(env.local().plant().running());
  EXPECT_TRUE(env.local().scas().running());
  EXPECT_EQ(env.local().plant().pid(), plant);  // the same processes throughout
  EXPECT_EQ(env.local().scas().pid(), scas);
}

TEST(RigFault, a_scas_killed_mid_real_time_run_is_caught_by_the_frame_deadline_before_its_lease) {
  auto& env = test::RigEnv::Get();
  env.Heal();
  // GIVEN a healthy real-time run at 500 Hz: deadline requested at the 2 ms frame period
  rig::RunConfig c = test::QtwPoint("15", 5000);  // 10 s if nothing happens
  c.mode = rig::StepMode::kRealtime;
  c.plant_rate_hz = 500.0;
  std::atomic<int64_t> killed_ns{0};
  std::thread killer([&env, &killed_ns] {
    // Mid-run whatever the set-up took under load: once the SCAS answers frames, + 0.5 s
    test::WaitUntilBusy(env.local().scas().pid(), 25, 10s);
    std::this_thread::sleep_for(500ms);
    env.local().scas().Signal(SIGKILL);
    killed_ns = std::chrono::steady_clock::now().time_since_epoch().count();
  });
  // WHEN rig-scas is killed ~0.6 s into it
  const rig::Recording rec = env.client().Fly(c);
  const int64_t back_ns = std::chrono::steady_clock::now().time_since_epoch().count();
  killer.join();
  // THEN the run is a rig fault
  ASSERT_EQ(rec.outcome, rig::RunOutcome::kRigFault) << rec.message << "\n" << env.NodeDump();
  ASSERT_GT(rec.sensors.size(), 200u) << rec.message;  // it ran in real time until the kill
  ASSERT_FALSE(rec.actuators.empty()) << rec.message;
  // Where the time went, all on CLOCK_MONOTONIC (the plant stamps frames and statuses with it):
  // kill -> last answer -> last frame -> plant's fault status -> status received -> Fly returned
  const auto since_kill = [&](int64_t t) { return static_cast<double>(t - killed_ns.load()) * 1e-9; };
  int64_t status_ns = 0, seen_ns = 0;
  for (const auto& [id, v] : env.client().nodes()) {
    if (v.status.kind == rig::NodeKind::kPlant && v.status.run_id == rec.config.run_id &&
        v.status.state == rig::NodeState::kFault) {
      status_ns = static_cast<int64_t>(v.status.timestamp_ns);
      seen_ns = v.seen.time_since_epoch().count();
    }
  }
  // On the plant's clock: from the last answer to the fault (nominal 25 x 4 ms = 100 ms)
  const double silence = static_cast<double>(rec.sensors.back().timestamp_ns - rec.actuators.back().timestamp_ns) * 1e-9;
  double max_gap = 0.0;  // longest pause of the plant's 2 ms frame loop
  for (size_t i = 1; i < rec.sensors.size(); ++i) {
    max_gap = std::max(max_gap, static_cast<double>(rec.sensors[i].timestamp_ns - rec.sensors[i - 1].timestamp_ns) * 1e-9);
  }
  char timeline[320];
  std::snprintf(timeline, sizeof(timeline),
                "after the kill: last answer %+.3f s, last frame %+.3f s, fault status %+.3f s, received %+.3f s, "
                "returned %+.3f s; longest frame gap %.3f s; %s",
                since_kill(static_cast<int64_t>(rec.actuators.back().timestamp_ns)),
                since_kill(static_cast<int64_t>(rec.sensors.back().timestamp_ns)), since_kill(status_ns),
                since_kill(seen_ns), since_kill(back_ns), max_gap, rec.message.c_str());
  std::printf("%s\n", timeline);
  // A transport stall: Fast DDS 2.9's shared-memory transport blocks every writer to the port
  // of a process killed while it held that port's lock (about 1 s per attempt, several
  // attempts; seen in 1 of 40 kills under load, docs/hil.md). The plant's frame loop then stops
  // before 25 deadlines are counted, and the liveliness lease or the driver's progress timeout
  // ends the run: still a rig fault (checked above), but no deadline timing to check.
  // The stall can also fall after the last frame: the plant's next write (a frame or the fault
  // status) blocks, so the fault status is stamped long after the last frame (nominal: one
  // frame period, the loop counts the 25th miss and reports at once; seen: 0.815 s in CI).
  const double tail_gap = status_ns == 0 ? 0.0 : static_cast<double>(status_ns - static_cast<int64_t>(rec.sensors.back().timestamp_ns)) * 1e-9;
  const bool transport_stall = max_gap > 0.2 || tail_gap > 0.2 ||
                               (rec.message.find("frame deadlines") == std::string::npos && silence < 0.05);
  if (transport_stall) {
    std::printf("transport stall after the kill (verdict checked, deadline timing not): %s\n", timeline);
    env.Heal();
    return;
  }
  // AND it was found by the deadline (25 missed 4 ms deadlines = 100 ms), not by the 0.5 s
  // liveliness lease, and the driver has it well within the lease
  EXPECT_NE(rec.message.find("frame deadlines"), std::string::npos) << timeline << "\n" << env.NodeDump();
  EXPECT_GT(silence, 0.05) << timeline;
  EXPECT_LT(silence, 0.3) << timeline;
  EXPECT_LT(since_kill(back_ns), 0.45) << timeline;
  env.Heal();
}

TEST(RigFault, killing_rig_scas_mid_run_gives_a_rig_fault_and_a_restarted_scas_is_picked_up) {
  auto& env = test::RigEnv::Get();
  env.Heal();
  rig::RunConfig c = test::QtwPoint("15", 2000000);  // long enough to be killed mid-run
  std::atomic<int64_t> killed_ns{0};
  std::thread killer([&env, &killed_ns] {
    test::WaitUntilBusy(env.local().scas().pid(), 100, 10s);  // mid-run (lockstep: ~1000 per 100 ms)
    std::this_thread::sleep_for(300ms);
    env.local().scas().Signal(SIGKILL);
    killed_ns = std::chrono::steady_clock::now().time_since_epoch().count();
  });
  const rig::Recording rec = env.client().Fly(c);
  const int64_t back_ns = std::chrono::steady_clock::now().time_since_epoch().count();
  killer.join();
  EXPECT_EQ(rec.outcome, rig::RunOutcome::kRigFault) << rec.message;
  EXPECT_FALSE(rec.sensors.empty()) << rec.message;  // killed mid-run, not during set-up
  // Deadline: liveliness lease 0.5 s (+0.6 s grace), at worst the 3 s step timeout (measured
  // ~0.6 s after the kill). A SCAS killed while it held its shared-memory port lock blocks the
  // plant's next write for 1-5 s (docs/icd.md): then the driver's 5 s progress timeout is the
  // bound, so that is what is asserted, + margin.
  const double s = static_cast<double>(back_ns - killed_ns.load()) * 1e-9;
  EXPECT_LT(s, 5.0 + 1.5) << "rig fault not detected within the driver's progress timeout";
  std::printf("lockstep kill: rig fault %.3f s after the kill: %s\n", s, rec.message.c_str());
  // GIVEN a restarted rig-scas (stale SHM segments of the killed one on disk)
  // WHEN the next point is flown THEN it completes normally.
  env.Heal();
  // The evaluator's policy: a rig fault is retried once (the first run after a crash may still
  // see the dead node's endpoints until its 2 s participant lease expires).
  rig::Recording next = env.client().Fly(test::QtwPoint("15", 500));
  if (next.outcome == rig::RunOutcome::kRigFault) {
    std::printf("retrying once after: %s\n", next.message.c_str());
    env.Heal();
    next = env.client().Fly(test::QtwPoint("15", 500));
  }
  EXPECT_EQ(next.outcome, rig::RunOutcome::kCompleted) << next.message << " first: " << rec.message;
  EXPECT_EQ(next.actuators.size(), 500u);
  std::printf("%s", env.NodeDump().c_str());
}

}  // namespace
