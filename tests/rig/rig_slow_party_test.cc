// Slow parties on the rig (issue 24): a slow trace reader in the driver, SIGSTOP/SIGCONT of the
// SCAS, the plant and the driver for 1-3 s mid-run, CPU load. Each scenario flies 20 lockstep
// runs; every outcome must be the quiet run (complete, equal to the offline simulation to 1e-9,
// hence the quiet verdict) or a rig fault, never a run judged on what happened to arrive. The
// small trace history (8 blocks, tests/rig/slow_rig_fixture.h) makes the plant wait for room
// in every repetition.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>

#include <atomic>
#include <cstdio>
#include <thread>
#include <vector>

#include "rig/recording_file.h"
#include "tests/rig/slow_rig_fixture.h"

using namespace clearrig;
using namespace std::chrono_literals;

namespace {

constexpr int kRepetitions = 20;
constexpr uint64_t kSteps = 6000;  // 6 s of flight at 1 kHz, ~0.6-1.5 s of lockstep wall time

// The stop lengths cycle through 1, 2 and 3 s.
std::chrono::milliseconds StopFor(int i) { return std::chrono::milliseconds(1000 * (1 + i % 3)); }

TEST(SlowDriver, a_slow_trace_reader_slows_lockstep_down_and_every_run_is_the_quiet_one) {
  // GIVEN a driver that sleeps 2 ms after every trace block it takes (the plant writes one per
  // ~3 ms of lockstep: the 8-block histories fill within the first 50 ms of every run)
  test::SlowRig rig(2000us);
  test::Tally t;
  for (int i = 0; i < kRepetitions; ++i) {
    // WHEN a lockstep run is flown
    const rig::Recording rec = rig.client().Fly(test::QtwPoint("15", kSteps));
    // THEN it is complete and equal to the quiet run (a rig fault is allowed, counted)
    test::ExpectQuietOrFault(rec, t, "slow reader #" + std::to_string(i));
    if (rec.outcome == rig::RunOutcome::kRigFault) rig.Restart();
  }
  std::printf("slow trace reader: %s\n", t.Summary().c_str());
  // A slow reader is no fault: lockstep waits for it.
  EXPECT_EQ(t.faults, 0) << t.Summary();
}

TEST(SlowDriver, a_real_time_run_whose_driver_falls_behind_ends_as_a_rig_fault_not_a_verdict) {
  // GIVEN a driver that takes one trace block per 150 ms (7 blocks/s) while a 1 kHz real-time
  // run writes 31 blocks/s: the 8 + 8 blocks of history overflow ~0.7 s into the run
  test::SlowRig rig(150000us);
  test::Tally t;
  int trace_faults = 0;
  for (int i = 0; i < kRepetitions; ++i) {
    rig::RunConfig c = test::QtwPoint("15", 1500);
    c.mode = rig::StepMode::kRealtime;
    // WHEN the run is flown
    const rig::Recording rec = rig.client().Fly(c);
    // THEN the plant kept its deadline and ended the run as a rig fault (trace not delivered),
    // or, when the driver did keep up after all, the run is complete (seen once in 20 under
    // the load of a full ctest -j2): never a run judged on part of its trace
    if (rec.outcome == rig::RunOutcome::kRigFault) {
      // Under load another rig fault can come first (seen: "SCAS liveliness lost" in a
      // fresh-clone CI run); the trace overflow must be the usual one.
      trace_faults += rec.message.find("trace") != std::string::npos ? 1 : 0;
      ++t.faults;
    } else {
      ASSERT_EQ(rec.outcome, rig::RunOutcome::kCompleted) << "run #" << i << ": " << rec.message;
      EXPECT_EQ(rig::TraceGaps(rec, c.num_steps), "") << "run #" << i;
      ASSERT_EQ(rec.sensors.size(), c.num_steps) << "run #" << i;
      ++t.exact;
    }
  }
  std::printf("real time, driver behind: %s (complete runs are checked complete)\n", t.Summary().c_str());
  EXPECT_GE(trace_faults, kRepetitions * 3 / 4) << t.Summary() << ", " << trace_faults << " of them the trace";
}

// Its own ctest entry, run alone (tests/rig/CMakeLists.txt): its fault bound is for the load
// it makes, not for that plus another rig test's (seen in a fresh-clone ctest -j2 next to
// SlowNode: a first fault at step 47, then every run after the restart "no actuator frame for
// step 0"; the rig-fault message now carries the SCAS's last status for that case).
TEST(CpuLoad, runs_under_cpu_load_are_the_quiet_ones) {
  // GIVEN three busy processes on two cores for the whole scenario (bounded: 120 s at most, and
  // killed at the end: timeout(1) passes the SIGTERM on to its loop; a shell around timeout did
  // not, and its loops outlived the test by up to 90 s, loading the tests after it)
  std::vector<rig::ChildProcess> hogs;
  for (int k = 0; k < 3; ++k) {
    hogs.push_back(rig::ChildProcess::Spawn({"/usr/bin/timeout", "120", "/bin/sh", "-c", "while :; do :; done"}));
  }
  test::SlowRig rig;
  test::Tally t;
  for (int i = 0; i < kRepetitions; ++i) {
    const rig::Recording rec = rig.client().Fly(test::QtwPoint("15", 3000));
    test::ExpectQuietOrFault(rec, t, "cpu load #" + std::to_string(i));
    if (rec.outcome == rig::RunOutcome::kRigFault) rig.Restart();
  }
  for (auto& h : hogs) h.Stop(100ms);
  std::printf("cpu load: %s\n", t.Summary().c_str());
  EXPECT_LE(t.faults, kRepetitions / 4) << t.Summary();
}

// SIGSTOP of `pid` for StopFor(i), once the SCAS answers frames (the run is on).
void StopMidRun(pid_t scas, pid_t victim, int i) {
  test::WaitUntilBusy(scas, 100, 10s);
  std::this_thread::sleep_for(std::chrono::milliseconds(50 * (i % 4)));
  ::kill(victim, SIGSTOP);
  std::this_thread::sleep_for(StopFor(i));
  ::kill(victim, SIGCONT);
}

void StopANodeTwentyTimes(bool plant) {
  test::SlowRig rig;
  test::Tally t;
  for (int i = 0; i < kRepetitions; ++i) {
    const pid_t scas = rig.local().scas().pid();
    const pid_t victim = plant ? rig.local().plant().pid() : scas;
    std::thread stopper([=] { StopMidRun(scas, victim, i); });
    const rig::Recording rec = rig.client().Fly(test::QtwPoint("15", kSteps));
    stopper.join();
    test::ExpectQuietOrFault(rec, t, std::string(plant ? "plant" : "scas") + " stopped " +
                                         std::to_string(StopFor(i).count()) + " ms #" + std::to_string(i));
    if (rec.outcome == rig::RunOutcome::kRigFault) rig.Restart();
  }
  std::printf("%s SIGSTOP/SIGCONT: %s\n", plant ? "plant" : "scas", t.Summary().c_str());
}

TEST(SlowNode, sigstop_of_the_scas_mid_run_gives_the_quiet_run_or_a_rig_fault) { StopANodeTwentyTimes(false); }

TEST(SlowNode, sigstop_of_the_plant_mid_run_gives_the_quiet_run_or_a_rig_fault) { StopANodeTwentyTimes(true); }

TEST(SlowDriver, sigstop_of_the_driver_process_mid_run_gives_the_quiet_run_or_a_rig_fault) {
  // GIVEN the nodes of this process and a driver in a process of its own (tests/rig/rig_test_driver.cc)
  test::SlowRig rig;
  const std::string dir = "/tmp/clearrig-slow-driver-" + std::to_string(::getpid());
  ::mkdir(dir.c_str(), 0755);
  const pid_t scas = rig.local().scas().pid();
  rig.DropDriver();  // the driver process is the only one on the domain
  rig::ChildProcess driver = rig::ChildProcess::Spawn(
      {CLEARRIG_TEST_DRIVER, std::to_string(rig.domain()), test::SmallTraceProfile(), std::to_string(kRepetitions),
       std::to_string(kSteps), dir, "5000"});
  test::Tally t;
  for (int i = 0; i < kRepetitions; ++i) {
    // WHEN the driver is stopped for 1-3 s while run i is flown
    StopMidRun(scas, driver.pid(), i);
    const std::string file = dir + "/run-" + std::to_string(i) + ".rec";
    struct stat st {};
    const auto end = std::chrono::steady_clock::now() + 60s;
    while (::stat(file.c_str(), &st) != 0 && std::chrono::steady_clock::now() < end && driver.running()) {
      std::this_thread::sleep_for(20ms);
    }
    ASSERT_EQ(::stat(file.c_str(), &st), 0) << "the driver wrote no recording of run " << i;
    // THEN what it recorded is the quiet run or a rig fault
    test::ExpectQuietOrFault(rig::LoadRecording(file), t,
                             "driver stopped " + std::to_string(StopFor(i).count()) + " ms #" + std::to_string(i));
    std::remove(file.c_str());
  }
  EXPECT_EQ(driver.Wait(30s).value_or(-1), 0);
  ::rmdir(dir.c_str());
  // Measured (docs/icd.md): 1 exact of 20 on the shared-memory transport; a stop of 2-3 s
  // outlives the plant's 2 s lease of the driver (blocks written meanwhile are gone: "block N
  // missing"), and after a 1 s stop the blocks buffered for the stopped process do not all
  // arrive ("blocks from N on did not arrive"). Every one is a rig fault, none a verdict.
  std::printf("driver SIGSTOP/SIGCONT: %s\n", t.Summary().c_str());
}

}  // namespace
