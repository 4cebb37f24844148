// A trace block lost on its way to the driver (rig-plant's fault injection, issue 25): the run
// ends as a rig fault naming the block, never as a recording a verdict could be judged on; the
// next run of the same nodes is complete and bit-identical to the offline simulation.
#include <gtest/gtest.h>

#include <cstdlib>

#include "rig/recording.h"
#include "tests/rig/rig_fixture.h"

using namespace clearrig;

namespace {

TEST(RigTraceDrop, a_dropped_block_is_a_rig_fault_and_the_retry_is_complete) {
  // The nodes inherit the variable: block 2 (frames 64..95 of a 1 kHz, 300-step run) of the
  // plant's first run is never sent.
  ASSERT_EQ(::setenv("CLEARRIG_INJECT_TRACE_DROP", "2:1", 1), 0);
  rig::LocalRigOptions o;
  o.plant_exe = CLEARRIG_RIG_PLANT;
  o.scas_exe = CLEARRIG_RIG_SCAS;
  o.dds.domain = test::ExtraTestDomain();
  rig::LocalRig local(o);
  ::unsetenv("CLEARRIG_INJECT_TRACE_DROP");
  rig::RigClientOptions co;
  co.dds.domain = o.dds.domain;
  rig::RigClient client(co);
  ASSERT_TRUE(client.WaitForNodes(std::chrono::seconds(15)));

  const rig::RunConfig c = test::QtwPoint("15", 300);
  const rig::Recording first = client.Fly(c);
  EXPECT_EQ(first.outcome, rig::RunOutcome::kRigFault);
  EXPECT_NE(first.message.find("block 2 missing"), std::string::npos) << first.message;

  const rig::Recording second = client.Fly(c);
  ASSERT_EQ(second.outcome, rig::RunOutcome::kCompleted) << second.message;
  const rig::Recording offline = rig::SimulateOffline(c);
  EXPECT_EQ(second.sensors.size(), 300u);
  EXPECT_TRUE(rig::BitIdentical(second, offline)) << rig::MaxTraceDifference(second, offline);
  // One host, one clock: the causal interval of the clock offset holds 0, within a round trip.
  const rig::ClockOffsetBounds off = rig::ClockOffset(second);
  ASSERT_TRUE(off.valid && off.has_lower);
  EXPECT_LE(off.lo_ns, 0);
  EXPECT_GE(off.hi_ns, 0);
  EXPECT_LT(off.hi_ns - off.lo_ns, 20000000) << off.lo_ns << " .. " << off.hi_ns;
}

TEST(RigTraceDrop, the_injection_spec_is_checked) {
  EXPECT_EQ(rig::ParseTraceDrop("3", "x").block, 3);
  EXPECT_EQ(rig::ParseTraceDrop("3", "x").runs, 0);
  EXPECT_EQ(rig::ParseTraceDrop("0:2", "x").runs, 2);
  EXPECT_TRUE(rig::ParseTraceDrop("0:2", "x").Drops(0, 2));
  EXPECT_FALSE(rig::ParseTraceDrop("0:2", "x").Drops(0, 3));
  EXPECT_FALSE(rig::ParseTraceDrop("0:2", "x").Drops(1, 1));
  EXPECT_TRUE(rig::ParseTraceDrop("5", "x").Drops(5, 1000));
  for (const char* bad : {"", "-1", "a", "1:", ":1", "1:x", "1:2:3", "99999999999"}) {
    try {
      rig::ParseTraceDrop(bad, "--inject-trace-drop");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--inject-trace-drop"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
