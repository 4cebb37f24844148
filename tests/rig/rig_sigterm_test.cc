// Every node stops within 1 s of SIGTERM in every state (issue 24): rig-plant and rig-scas idle,
// mid-run (lockstep and real time), waiting for a lost peer, after a rig fault, and the plant
// waiting for room in the trace history; the driver (`clearance run`) waiting for the rig,
// mid-run and after a rig fault. Bound: 1 s from the signal to the exit seen by waitpid.
#include <gtest/gtest.h>

#include <signal.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/rig/slow_rig_fixture.h"

using namespace clearrig;
using namespace std::chrono_literals;

namespace {

/// Seconds from SIGTERM to the exit of `p` (waits at most 5 s; 99 when it did not exit).
double SecondsToExit(rig::ChildProcess& p) {
  const auto t0 = std::chrono::steady_clock::now();
  p.Signal(SIGTERM);
  if (!p.Wait(5000ms)) {
    p.Signal(SIGKILL);
    p.Wait(2000ms);
    return 99.0;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

constexpr double kBoundS = 1.0;
// "The run is on": more SCAS wake-ups per 100 ms than an idle SCAS has (a few); 30 holds on a
// loaded host, where lockstep's ~1000 did not always reach 100 beside a three-station campaign.
constexpr long kBusy = 30;

TEST(Sigterm, idle_and_configured_nodes_stop_within_a_second) {
  test::SlowRig rig;  // both nodes up, unconfigured
  EXPECT_LT(SecondsToExit(rig.local().scas()), kBoundS);
  EXPECT_LT(SecondsToExit(rig.local().plant()), kBoundS);
  rig.Restart();
  // Configured (READY) by a short run
  ASSERT_EQ(rig.client().Fly(test::QtwPoint("15", 200)).outcome, rig::RunOutcome::kCompleted);
  EXPECT_LT(SecondsToExit(rig.local().plant()), kBoundS);
  EXPECT_LT(SecondsToExit(rig.local().scas()), kBoundS);
}

// Flies `c` in a thread; SIGTERMs the node `plant ? plant : scas` once the SCAS is busy.
void TermMidRun(bool plant, rig::RunConfig c, const char* what) {
  test::SlowRig rig;
  rig::Recording rec;
  std::thread fly([&] { rec = rig.client().Fly(c); });
  // Not busy: the failure is reported and the node still stopped, so that the flying thread
  // ends (an ASSERT here would leave it joinable: std::terminate).
  EXPECT_TRUE(test::WaitUntilBusy(rig.local().scas().pid(), c.mode == rig::StepMode::kLockstep ? kBusy : 5, 10s)) << what;
  std::this_thread::sleep_for(200ms);
  const double s = SecondsToExit(plant ? rig.local().plant() : rig.local().scas());
  fly.join();
  std::printf("%s: %s exited %.3f s after SIGTERM; run: %s\n", what, plant ? "plant" : "scas", s, rec.message.c_str());
  EXPECT_LT(s, kBoundS) << what;
  EXPECT_EQ(rec.outcome, rig::RunOutcome::kRigFault) << what;
}

TEST(Sigterm, nodes_mid_lockstep_run_stop_within_a_second) {
  TermMidRun(true, test::QtwPoint("15", 2000000), "lockstep");
  TermMidRun(false, test::QtwPoint("15", 2000000), "lockstep");
}

TEST(Sigterm, a_plant_mid_real_time_run_at_100_hz_stops_within_a_second) {
  rig::RunConfig c = test::QtwPoint("15", 3000);  // 30 s at 100 Hz
  c.mode = rig::StepMode::kRealtime;
  c.plant_rate_hz = 100.0;
  TermMidRun(true, c, "real time 100 Hz");
}

TEST(Sigterm, a_plant_waiting_for_a_stopped_scas_and_after_the_rig_fault_stops_within_a_second) {
  test::SlowRig rig;
  // GIVEN a lockstep run whose SCAS is stopped mid-run: the plant waits for its answer
  rig::Recording rec;
  std::thread fly([&] { rec = rig.client().Fly(test::QtwPoint("15", 2000000)); });
  EXPECT_TRUE(test::WaitUntilBusy(rig.local().scas().pid(), kBusy, 10s));  // a thread flies: no ASSERT
  rig.local().scas().Signal(SIGSTOP);
  std::this_thread::sleep_for(300ms);
  // WHEN the plant gets SIGTERM while waiting THEN it is gone within 1 s
  EXPECT_LT(SecondsToExit(rig.local().plant()), kBoundS);
  fly.join();
  EXPECT_EQ(rec.outcome, rig::RunOutcome::kRigFault);
  rig.local().scas().Signal(SIGCONT);
  // GIVEN a SCAS that lost its plant mid-run WHEN SIGTERM THEN gone within 1 s
  EXPECT_LT(SecondsToExit(rig.local().scas()), kBoundS);

  // GIVEN a rig fault (the SCAS killed mid-run, the plant in FAULT)
  rig.Restart();
  std::thread fly2([&] { rec = rig.client().Fly(test::QtwPoint("15", 2000000)); });
  EXPECT_TRUE(test::WaitUntilBusy(rig.local().scas().pid(), kBusy, 10s));  // a thread flies: no ASSERT
  rig.local().scas().Signal(SIGKILL);
  fly2.join();
  ASSERT_EQ(rec.outcome, rig::RunOutcome::kRigFault);
  // WHEN the plant gets SIGTERM after the fault THEN gone within 1 s
  EXPECT_LT(SecondsToExit(rig.local().plant()), kBoundS);
}

TEST(Sigterm, a_plant_waiting_for_room_in_the_trace_history_stops_within_a_second) {
  // GIVEN a driver that takes a block a second: the plant waits for room from ~16 blocks on
  test::SlowRig rig(1000000us);
  rig::Recording rec;
  std::thread fly([&] { rec = rig.client().Fly(test::QtwPoint("15", 20000)); });
  EXPECT_TRUE(test::WaitUntilBusy(rig.local().scas().pid(), kBusy, 10s));  // a thread flies: no ASSERT
  std::this_thread::sleep_for(500ms);  // 16 blocks in 50 ms of lockstep: now it waits
  EXPECT_LT(SecondsToExit(rig.local().plant()), kBoundS);
  fly.join();
  EXPECT_EQ(rec.outcome, rig::RunOutcome::kRigFault) << rec.message;
}

// The driver: `clearance run` of a campaign whose hil stage attaches to this test's rig.
std::string AttachCampaign(int domain, const std::string& name) {
  const std::string path = "/tmp/clearrig-sigterm-" + std::to_string(::getpid()) + "-" + name + ".yaml";
  std::ofstream(path) << "campaign: sigterm-" << name << R"(
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
criteria:
  - name: pitch_step
    type: step_response
    amplitude_rad: 0.05
    duration_s: 600
    dt_s: 0.02
    overshoot_pct: 95
stages:
  - name: fly
    method: hil
    points: named
    named: [{tilt_deg: 10}, {tilt_deg: 20}]
rig:
  mode: attach
  plant_rate_hz: 1000
  start_s: 0.5
  domain: )" << domain << "\n";
  return path;
}

rig::ChildProcess StartDriver(const std::string& yaml, const std::string& db) {
  std::filesystem::remove(db);
  return rig::ChildProcess::Spawn({CLEARANCE_EXE, "run", yaml, "--db", db, "--quiet", "--dds-profile", test::SmallTraceProfile()});
}

TEST(Sigterm, the_driver_stops_within_a_second_waiting_for_the_rig_mid_run_and_after_a_rig_fault) {
  const std::string db = "/tmp/clearrig-sigterm-" + std::to_string(::getpid()) + ".db";
  {
    // GIVEN no rig on the domain: the driver waits for the nodes (15 s node timeout)
    rig::ChildProcess d = StartDriver(AttachCampaign(test::ExtraTestDomain(), "norig"), db);
    std::this_thread::sleep_for(1500ms);
    ASSERT_TRUE(d.running());
    const double s = SecondsToExit(d);
    EXPECT_LT(s, kBoundS) << "waiting for the rig";
    std::printf("driver waiting for the rig: exited %.3f s after SIGTERM\n", s);
  }
  test::SlowRig rig;
  {
    // GIVEN a driver mid-run (600 s of lockstep flight per point), the only one on the domain
    rig.DropDriver();
    rig::ChildProcess d = StartDriver(AttachCampaign(rig.domain(), "midrun"), db);
    ASSERT_TRUE(test::WaitUntilBusy(rig.local().scas().pid(), kBusy, 20s));
    std::this_thread::sleep_for(300ms);
    const double s = SecondsToExit(d);
    EXPECT_LT(s, kBoundS) << "mid-run";
    std::printf("driver mid-run: exited %.3f s after SIGTERM\n", s);
  }
  {
    // GIVEN a driver after a rig fault: the SCAS stopped mid-run (the plant reports the fault,
    // the driver retries the point and waits for a SCAS that does not answer)
    rig.Restart();
    rig.DropDriver();
    rig::ChildProcess d = StartDriver(AttachCampaign(rig.domain(), "fault"), db);
    ASSERT_TRUE(test::WaitUntilBusy(rig.local().scas().pid(), kBusy, 20s));
    rig.local().scas().Signal(SIGSTOP);
    std::this_thread::sleep_for(2500ms);  // lease 0.5 s + 0.6 s: the rig fault is in
    const double s = SecondsToExit(d);
    EXPECT_LT(s, kBoundS) << "after a rig fault";
    std::printf("driver after a rig fault: exited %.3f s after SIGTERM\n", s);
    rig.local().scas().Signal(SIGCONT);
  }
  std::filesystem::remove(db);
}

}  // namespace
