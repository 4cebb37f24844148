#include "rig/scas_node.h"

#include <unistd.h>

#include <thread>

namespace clearrig::rig {

ScasNode::ScasNode(const NodeSettings& settings, ScasPort& port, const std::atomic<bool>& stop)
    : opt_(settings), bus_(port), stop_(stop) {
  status_.node_id = static_cast<uint32_t>(::getpid());
  status_.kind = NodeKind::kScas;
  CopyName(opt_.name, status_.name);
}

int ScasNode::Run() {
  last_activity_ = Clock::now();
  Announce("started");
  return RunNodeLoop(*this, opt_, stop_, [this] { bus_.WaitSensors(std::chrono::milliseconds(20)); });
}

bool ScasNode::Poll() {
  if (life_.state() != NodeState::kRunning && discovery_.RenewIfUnheard(bus_, opt_.name, NameOf(status_.message), status_.run_id)) {
    answer_matched_ = false;  // new endpoints: the plant's actuator reader is matched afresh
    PublishStatus();
  }
  const auto now = Clock::now();
  if (now - last_liveliness_ > std::chrono::milliseconds(100)) {
    bus_.AssertLiveliness();
    last_liveliness_ = now;
  }
  RunConfig c;
  try {
    while (bus_.Take(c)) {
      last_activity_ = now;
      scas_.Configure(c);
      config_ = c;
      pilots_.fill(PilotSample{});
      pilot_valid_.fill(false);
      status_.run_id = c.run_id;
      // Real time: offer the actuator deadline at the frame period before READY (the plant
      // requests it from START on; DDS matches only while offered <= requested). Lockstep
      // has no period: infinite, so no deadline timer runs per frame.
      bus_.SetActuatorDeadline(std::chrono::nanoseconds(c.mode == StepMode::kRealtime ? c.frame_period_ns() : 0));
      // READY only once the frame topics are matched both ways (bounded wait): frames
      // written before a volatile reader matched would be lost.
      bus_.WaitMatched(opt_.step_timeout, &stop_);
      life_.Configure(c.run_id);
      Announce("configured");
    }
  } catch (const std::exception& e) {
    life_.Refuse(kFaultBadConfig);
    status_.run_id = 0;  // ICD M3: a refused configuration is no run
    Announce(e.what());
  }
  ControlMsg m;
  while (bus_.Take(m)) {
    last_activity_ = now;
    switch (life_.OnControl(m)) {  // the shared lifecycle (rig/node_lifecycle.h)
      case NodeLifecycle::Action::kShutdown: shutdown_ = true; break;
      case NodeLifecycle::Action::kReset: Announce("reset"); break;
      case NodeLifecycle::Action::kStopRun:
        scas_.Configure(config_);
        Announce("ready");
        break;
      case NodeLifecycle::Action::kStart:
        // The first frame of the run may already have started it; otherwise start now.
        status_.run_id = config_.run_id;
        life_.Start();
        Announce("running");
        break;
      case NodeLifecycle::Action::kNone: break;
    }
  }
  Pump();
  if (Clock::now() - last_status_ >= opt_.status_period) PublishStatus();
  return !shutdown_;
}

void ScasNode::Exit() {
  life_.Exit();
  Announce("exiting");
  // Reliable, but a node that leaves at once takes its retransmissions with it: the driver (or a
  // third-party one) would miss the "exiting" a lost datagram carried (ICD M8: gone within 1 s).
  bus_.FlushStatus(std::chrono::milliseconds(500));
}

// Answers every sensor frame of the configured run. Real-time path: no allocation.
void ScasNode::Pump() {
  TakePilots();
  SensorSample s;
  while (life_.configured() && bus_.Take(s)) {
    if (s.run_id != config_.run_id) continue;
    if (life_.FrameStarts(s.run_id, s.step)) {
      status_.run_id = config_.run_id;
      life_.Start();
      Announce("running");
    }
    if (life_.state() != NodeState::kRunning) continue;  // stopped, done or faulted: no answer (ICD A1, M6)
    const PilotSample* pilot = FindPilot(s.pilot_step);
    const auto deadline = Clock::now() + opt_.step_timeout;
    while (pilot == nullptr && Clock::now() < deadline && !stop_) {
      bus_.WaitPilot(std::chrono::milliseconds(10));
      TakePilots();
      pilot = FindPilot(s.pilot_step);
    }
    if (pilot == nullptr) {
      life_.Fault(kFaultPilotMissing);
      Announce("pilot command missing");
      continue;
    }
    if (!answer_matched_) {  // once per process: the plant's actuator reader (bounded wait)
      bus_.WaitMatched(opt_.step_timeout, &stop_);
      answer_matched_ = true;
    }
    ActuatorSample a = scas_.Step(s, *pilot);
    a.timestamp_ns = MonotonicNs();
    bus_.Publish(a);
    ++steps_;
    status_.step = s.step;
    if (s.step + static_cast<uint64_t>(config_.frame_divider) >= config_.num_steps) {
      scas_.Configure(config_);  // fresh law state for the next run (end of run: may allocate)
      life_.End(false, kFaultNone);
      Announce("done");
    }
    const auto now = Clock::now();
    if (now - last_liveliness_ > std::chrono::milliseconds(100)) {
      bus_.AssertLiveliness();
      last_liveliness_ = now;
    }
  }
}

void ScasNode::TakePilots() {
  PilotSample p;
  while (bus_.Take(p)) {
    if (p.run_id != config_.run_id) continue;
    const size_t slot = static_cast<size_t>(p.step % kPilotSlots);
    pilots_[slot] = p;
    pilot_valid_[slot] = true;
  }
}

const PilotSample* ScasNode::FindPilot(uint64_t step) const {
  const size_t slot = static_cast<size_t>(step % kPilotSlots);
  return pilot_valid_[slot] && pilots_[slot].step == step ? &pilots_[slot] : nullptr;
}

// Publishes the lifecycle's state and fault code with `msg`.
void ScasNode::Announce(const std::string& msg) {
  status_.state = life_.state();
  status_.fault_code = life_.fault_code();
  CopyName(msg, status_.message);
  PublishStatus();
}

void ScasNode::PublishStatus() {
  status_.timestamp_ns = MonotonicNs();
  status_.loops = steps_;
  bus_.Publish(status_);
  last_status_ = Clock::now();
}

}  // namespace clearrig::rig
