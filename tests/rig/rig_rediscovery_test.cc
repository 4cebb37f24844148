// Late and one-sided discovery on a running rig.
//
// Late: a SCAS whose pilot reader the plant's writer matched only after the run's first
// command still gets it (ICD A2: the lockstep plant writes it again every 100 ms while the
// answer is late).
//
// One-sided (rig/node_lifecycle.h NodeDiscoveryWatch): a node that hears a driver's
// configuration writer while no reader of its status is matched renews its DDS participant;
// the renewed node is discovered afresh. The lab case it mends (a discovery server that
// relearned a node's readers but not its writers after a link outage) needs the namespace lab
// (tests/lab, case linkdown); here a participant with a configuration writer and no status
// reader gives the node the same view, with a real rig-scas process.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "rig/child_process.h"
#include "rig/dds_node.h"
#include "rig/node_lifecycle.h"
#include "rig/rig_bus.h"
#include "tests/dds/test_domain.h"
#include "tests/rig/rig_fixture.h"
#include "tests/support/temp_dir.h"

namespace {

using namespace clearrig;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

int Count(const std::string& path, const std::string& what) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  const std::string text = s.str();
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(NodeDiscoveryWatch, renews_after_the_hold_and_not_again_within_the_backoff) {
  rig::NodeDiscoveryWatch w;
  const auto t0 = Clock::now();
  EXPECT_FALSE(w.Due(true, t0));
  EXPECT_FALSE(w.Due(true, t0 + 2900ms));
  EXPECT_TRUE(w.Due(true, t0 + 3100ms));    // unheard for 3.1 s: renew
  EXPECT_FALSE(w.Due(true, t0 + 3200ms));   // a new hold starts after a renewal
  EXPECT_FALSE(w.Due(true, t0 + 6300ms));   // held 3.1 s again, but renewed 3.2 s ago (backoff 10 s)
  EXPECT_TRUE(w.Due(true, t0 + 13200ms));
  EXPECT_FALSE(w.Due(false, t0 + 30s));     // heard: the hold restarts
  EXPECT_FALSE(w.Due(true, t0 + 31s));
  EXPECT_FALSE(w.Due(true, t0 + 33s));      // 2 s of a new hold
  EXPECT_TRUE(w.Due(true, t0 + 34100ms));
}

TEST(NodeDiscoveryWatch, a_scas_no_driver_hears_renews_its_participant_and_is_then_heard) {
  test_support::TempDir dir("renew");
  const std::string err = dir.path() + "/scas.err";
  const int domain = test::ExtraTestDomain();  // none of the other tests' rig nodes or drivers on it
  auto scas = rig::ChildProcess::Spawn(
      {"/bin/sh", "-c", std::string("exec ") + CLEARRIG_RIG_SCAS + " --domain " + std::to_string(domain) + " 2>" + err});
  // A configuration writer and no status reader: the SCAS hears a "driver" that cannot hear it.
  rig::DdsNodeOptions o;
  o.domain = domain;
  o.name = "config-writer-only";
  auto stranger = std::make_unique<rig::DdsNode>(o);
  auto config = stranger->MakeWriter<idl::PlantConfig>();
  ASSERT_TRUE(config->WaitForMatched(1, 10s)) << "the SCAS's configuration reader never matched";
  const auto matched = Clock::now();
  const std::string said = "renewing the DDS participant";
  while (Count(err, said) == 0 && Clock::now() - matched < 15s) std::this_thread::sleep_for(50ms);
  const double after_s = std::chrono::duration<double>(Clock::now() - matched).count();
  ASSERT_EQ(Count(err, said), 1) << "no renewal within 15 s of the match";
  // Not before its hold (3 s from the SCAS's own match, which comes about with the test's).
  EXPECT_GT(after_s, 2.5);
  // The renewed participant is discovered afresh: a driver hears its status, and a driver that
  // hears it (its status reader matched) is no reason for another renewal. (The stranger would
  // be: it goes first.)
  config.reset();
  stranger.reset();
  rig::RigBus driver(o, rig::BusRole::kDriver);
  bool heard = false;
  for (const auto end = Clock::now() + 10s; !heard && Clock::now() < end;) {
    rig::StatusSample s;
    while (driver.Take(s)) heard = heard || (s.kind == rig::NodeKind::kScas && s.node_id == static_cast<uint32_t>(scas.pid()));
    driver.WaitStatus(20ms);
  }
  EXPECT_TRUE(heard) << "the renewed SCAS was not heard by a driver";
  std::this_thread::sleep_for(5s);  // > the 3 s hold: a heard node does not renew
  EXPECT_EQ(Count(err, said), 1);
  EXPECT_EQ(scas.Stop(), 0);
}

TEST(NodeDiscoveryWatch, a_scas_configured_and_never_started_renews_its_participant) {
  test_support::TempDir dir("stranded");
  const std::string err = dir.path() + "/scas.err";
  const int domain = test::ExtraTestDomain();
  auto scas = rig::ChildProcess::Spawn(
      {"/bin/sh", "-c", std::string("exec ") + CLEARRIG_RIG_SCAS + " --domain " + std::to_string(domain) + " 2>" + err});
  rig::DdsNodeOptions o;
  o.domain = domain;
  o.name = "driver-without-start";
  rig::RigBus driver(o, rig::BusRole::kDriver);  // hears the SCAS both ways, configures, never starts
  rig::RunConfig c = test::QtwPoint("15", 400);
  c.run_id = 4343;
  ASSERT_TRUE(driver.Publish(c));
  Clock::time_point configured{};
  const std::string said = "configured for a run";
  for (const auto end = Clock::now() + 30s; Count(err, said) == 0 && Clock::now() < end;) {
    rig::StatusSample s;
    while (driver.Take(s))
      if (configured == Clock::time_point{} && s.kind == rig::NodeKind::kScas && s.run_id == c.run_id &&
          rig::NameOf(s.message) == "configured")
        configured = Clock::now();
    driver.WaitStatus(20ms);
  }
  ASSERT_NE(configured, Clock::time_point{}) << "the SCAS never said configured";
  ASSERT_EQ(Count(err, said), 1) << "no renewal 30 s after the configuration";
  const double after_s = std::chrono::duration<double>(Clock::now() - configured).count();
  EXPECT_GT(after_s, 12.0);  // 10 s waiting for START + the 3 s hold
  EXPECT_LT(after_s, 16.0);
  EXPECT_EQ(Count(err, "has not read its status"), 0);  // the other sign: it was heard
  EXPECT_EQ(scas.Stop(), 0);
}

// The count of matched status readers cannot tell: on the lab the SCAS kept the driver that
// left during the cut (its readers included) beside the new one that did not hear it.
TEST(NodeDiscoveryWatch, a_driver_that_hears_the_node_does_not_hide_one_that_does_not) {
  rig::DdsNodeOptions o;
  o.domain = test::ExtraTestDomain();
  o.name = "scas-bus";
  rig::RigBus scas(o, rig::BusRole::kScas);
  o.name = "driver-that-hears";
  rig::RigBus heard(o, rig::BusRole::kDriver);
  auto wait_for = [&](bool want) {
    for (const auto end = Clock::now() + 10s; Clock::now() < end; std::this_thread::sleep_for(10ms))
      if (scas.StatusUnheard() == want) return true;
    return false;
  };
  // Matched both ways: heard (the two matches come in either order, so wait for it).
  ASSERT_TRUE(wait_for(false));
  std::this_thread::sleep_for(1s);
  EXPECT_FALSE(scas.StatusUnheard());
  o.name = "driver-that-does-not";
  auto deaf = std::make_unique<rig::DdsNode>(o);
  auto config = deaf->MakeWriter<idl::PlantConfig>();
  EXPECT_TRUE(wait_for(true)) << "a configuration writer whose participant reads no status was not noticed";
  config.reset();
  deaf.reset();
  EXPECT_TRUE(wait_for(false)) << "still unheard after the deaf participant left";
}

TEST(PilotRepeat, a_pilot_reader_matched_after_the_first_command_still_gets_it) {
  const int domain = test::ExtraTestDomain();  // none of the other tests' rig nodes or drivers on it
  auto plant = rig::ChildProcess::Spawn({CLEARRIG_RIG_PLANT, "--domain", std::to_string(domain)});
  rig::DdsNodeOptions o;
  o.domain = domain;
  // A SCAS killed a moment ago: its readers still count as matched at the plant, so the
  // plant's matched wait at START lets the run go at once.
  o.name = "dead-scas";
  rig::DdsNode dead(o);
  auto dead_pilot = dead.MakeReader<idl::PilotCommand>();
  auto dead_sensors = dead.MakeReader<idl::SensorFrame>();
  // Its successor: sensor reader and actuator writer matched before START, the pilot reader
  // only once the run's first frame has arrived (after the step-0 command went out).
  o.name = "late-scas";
  rig::DdsNode late(o);
  auto sensors = late.MakeReader<idl::SensorFrame>();
  auto actuators = late.MakeWriter<idl::ActuatorFrame>();
  o.name = "driver";
  rig::RigBus driver(o, rig::BusRole::kDriver);
  rig::RunConfig c = test::QtwPoint("15", 400);
  c.run_id = 4242;
  ASSERT_TRUE(driver.Publish(c));
  bool ready = false;
  for (const auto end = Clock::now() + 15s; !ready && Clock::now() < end;) {
    rig::StatusSample s;
    while (driver.Take(s)) ready = ready || (s.kind == rig::NodeKind::kPlant && s.run_id == c.run_id && s.state == rig::NodeState::kReady);
    driver.WaitStatus(20ms);
  }
  ASSERT_TRUE(ready) << "the plant never said READY for the run";
  ASSERT_TRUE(dead_pilot->WaitForMatched(1, 10s) && sensors->WaitForMatched(1, 10s) && actuators->WaitForMatched(1, 10s));
  actuators->AssertLiveliness();
  rig::ControlMsg start;
  start.run_id = c.run_id;
  start.command = rig::RunCommand::kStart;
  start.command_seq = 1;
  ASSERT_TRUE(driver.Publish(start));
  idl::SensorFrame frame;
  bool got_frame = false;
  for (const auto end = Clock::now() + 10s; !got_frame && Clock::now() < end;) {
    while (!got_frame && sensors->Take(frame)) got_frame = frame.run_id() == c.run_id && frame.step() == 0;
    actuators->AssertLiveliness();  // alive: the plant keeps waiting for the answer
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(got_frame) << "frame 0 never arrived";
  auto pilot = late.MakeReader<idl::PilotCommand>();
  const auto t_reader = Clock::now();
  bool got_pilot = false;
  while (!got_pilot && Clock::now() - t_reader < 2s) {
    idl::PilotCommand p;
    while (!got_pilot && pilot->Take(p)) got_pilot = p.run_id() == c.run_id && p.step() == frame.pilot_step();
    actuators->AssertLiveliness();
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_TRUE(got_pilot) << "the command frame 0 names never reached a pilot reader matched after it was first written";
  rig::ControlMsg abort = start;
  abort.command = rig::RunCommand::kAbort;
  abort.command_seq = 2;
  driver.Publish(abort);
  EXPECT_EQ(plant.Stop(), 0);
}

}  // namespace
