// The lifecycle both rig nodes follow (rig/node_lifecycle.h), one behaviour per test.
#include <gtest/gtest.h>

#include "rig/node_lifecycle.h"

namespace clearrig::rig {
namespace {

using Action = NodeLifecycle::Action;

ControlMsg Cmd(RunCommand c, uint64_t run) {
  ControlMsg m;
  m.command = c;
  m.run_id = run;
  return m;
}

TEST(NodeLifecycle, starts_unconfigured_and_ignores_start_until_configured) {
  NodeLifecycle l;
  EXPECT_EQ(l.state(), NodeState::kUnconfigured);
  EXPECT_FALSE(l.configured());
  EXPECT_EQ(l.OnControl(Cmd(RunCommand::kStart, 0)), Action::kNone);
  EXPECT_EQ(l.OnControl(Cmd(RunCommand::kStop, 0)), Action::kNone);
  EXPECT_FALSE(l.FrameStarts(0, 0));
}

TEST(NodeLifecycle, start_flies_only_the_configured_run_while_ready) {
  NodeLifecycle l;
  l.Configure(7);
  EXPECT_EQ(l.state(), NodeState::kReady);
  EXPECT_EQ(l.OnControl(Cmd(RunCommand::kStart, 6)), Action::kNone);  // an older run
  EXPECT_EQ(l.OnControl(Cmd(RunCommand::kStart, 7)), Action::kStart);
  l.Start();
  EXPECT_EQ(l.state(), NodeState::kRunning);
  EXPECT_EQ(l.OnControl(Cmd(RunCommand::kStart, 7)), Action::kNone);  // already running
}

TEST(NodeLifecycle, stop_or_abort_of_another_run_leaves_the_run_alone_and_run_0_means_any) {
  NodeLifecycle l;
  l.Configure(7);
  l.Start();
  EXPECT_EQ(l.OnControl(Cmd(RunCommand::kAbort, 6)), Action::kNone);
  EXPECT_EQ(l.state(), NodeState::kRunning);
  EXPECT_EQ(l.OnControl(Cmd(RunCommand::kAbort, 0)), Action::kStopRun);
  EXPECT_EQ(l.state(), NodeState::kReady);
  l.Start();
  EXPECT_EQ(l.OnControl(Cmd(RunCommand::kStop, 7)), Action::kStopRun);
  EXPECT_EQ(l.state(), NodeState::kReady);
}

TEST(NodeLifecycle, a_rig_fault_at_the_end_of_a_run_is_fault_and_abort_returns_to_ready) {
  NodeLifecycle l;
  l.Configure(3);
  l.Start();
  l.End(true, 6);
  EXPECT_EQ(l.state(), NodeState::kFault);
  EXPECT_EQ(l.fault_code(), 6u);
  EXPECT_EQ(l.OnControl(Cmd(RunCommand::kStart, 3)), Action::kNone);  // no START from fault
  EXPECT_EQ(l.OnControl(Cmd(RunCommand::kAbort, 3)), Action::kStopRun);
  EXPECT_EQ(l.state(), NodeState::kReady);
  EXPECT_EQ(l.fault_code(), 0u);
}

TEST(NodeLifecycle, a_diverged_run_ends_ready_keeping_its_code) {
  NodeLifecycle l;
  l.Configure(3);
  l.Start();
  l.End(false, 2);
  EXPECT_EQ(l.state(), NodeState::kReady);
  EXPECT_EQ(l.fault_code(), 2u);
}

TEST(NodeLifecycle, a_refused_configuration_drops_the_previous_one) {
  NodeLifecycle l;
  l.Configure(3);
  l.Refuse(3);
  EXPECT_EQ(l.state(), NodeState::kFault);
  EXPECT_FALSE(l.configured());
  EXPECT_EQ(l.OnControl(Cmd(RunCommand::kStart, 3)), Action::kNone);
}

TEST(NodeLifecycle, reset_unconfigures_from_any_state_and_shutdown_changes_nothing) {
  NodeLifecycle l;
  l.Configure(3);
  l.Start();
  EXPECT_EQ(l.OnControl(Cmd(RunCommand::kShutdown, 0)), Action::kShutdown);
  EXPECT_EQ(l.state(), NodeState::kRunning);
  EXPECT_EQ(l.OnControl(Cmd(RunCommand::kReset, 99)), Action::kReset);
  EXPECT_EQ(l.state(), NodeState::kUnconfigured);
  EXPECT_FALSE(l.configured());
}

TEST(NodeLifecycle, the_scas_first_frame_starts_the_configured_run_only_while_ready) {
  NodeLifecycle l;
  l.Configure(5);
  EXPECT_FALSE(l.FrameStarts(4, 0));
  EXPECT_TRUE(l.FrameStarts(5, 0));
  l.Start();
  EXPECT_FALSE(l.FrameStarts(5, 0));
  l.Fault(5);  // pilot command missing
  EXPECT_EQ(l.state(), NodeState::kFault);
  EXPECT_FALSE(l.FrameStarts(5, 0));
  EXPECT_TRUE(l.configured());
}

TEST(NodeLifecycle, a_late_frame_of_a_stopped_run_does_not_start_it_again) {
  NodeLifecycle l;
  l.Configure(5);
  l.Start();
  ControlMsg stop;
  stop.command = RunCommand::kStop;
  stop.run_id = 5;
  EXPECT_EQ(l.OnControl(stop), NodeLifecycle::Action::kStopRun);
  EXPECT_FALSE(l.FrameStarts(5, 1234));  // in flight when the stop came
  EXPECT_TRUE(l.FrameStarts(5, 0));      // a restart of the run begins at step 0
}

}  // namespace
}  // namespace clearrig::rig
