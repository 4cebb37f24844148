#include <unistd.h>

#include <array>
#include <thread>

#include "rig/node_lifecycle.h"
#include "rig/rig_nodes.h"

namespace clearrig::rig {
namespace {

using Clock = std::chrono::steady_clock;

class ScasNode {
 public:
  ScasNode(const NodeOptions& o, const std::atomic<bool>& stop)
      : opt_(o), stop_(stop), bus_(o.dds, BusRole::kScas) {
    status_.node_id = static_cast<uint32_t>(::getpid());
    status_.kind = NodeKind::kScas;
    CopyName(o.name, status_.name);
  }

  int Run() {
    auto last_activity = Clock::now();
    Announce("started");
    while (!stop_ && !shutdown_) {
      bus_.WaitSensors(std::chrono::milliseconds(20));
      const auto now = Clock::now();
      if (now - last_liveliness_ > std::chrono::milliseconds(100)) {
        bus_.AssertLiveliness();
        last_liveliness_ = now;
      }
      RunConfig c;
      try {
        while (bus_.Take(c)) {
          last_activity = now;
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
        Announce(e.what());
      }
      ControlMsg m;
      while (bus_.Take(m)) {
        last_activity = now;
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
      if (opt_.idle_exit_s > 0 && Clock::now() - last_activity > std::chrono::duration<double>(opt_.idle_exit_s)) break;
    }
    life_.Exit();
    Announce("exiting");
    return 0;
  }

 private:
  // Answers every sensor frame of the configured run. Real-time path: no allocation.
  void Pump() {
    TakePilots();
    SensorSample s;
    while (life_.configured() && bus_.Take(s)) {
      if (s.run_id != config_.run_id) continue;
      if (life_.FrameStarts(s.run_id)) {
        status_.run_id = config_.run_id;
        life_.Start();
        Announce("running");
      }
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

  void TakePilots() {
    PilotSample p;
    while (bus_.Take(p)) {
      if (p.run_id != config_.run_id) continue;
      const size_t slot = static_cast<size_t>(p.step % kPilotSlots);
      pilots_[slot] = p;
      pilot_valid_[slot] = true;
    }
  }
  const PilotSample* FindPilot(uint64_t step) const {
    const size_t slot = static_cast<size_t>(step % kPilotSlots);
    return pilot_valid_[slot] && pilots_[slot].step == step ? &pilots_[slot] : nullptr;
  }

  // Publishes the lifecycle's state and fault code with `msg`.
  void Announce(const std::string& msg) {
    status_.state = life_.state();
    status_.fault_code = life_.fault_code();
    CopyName(msg, status_.message);
    PublishStatus();
  }
  void PublishStatus() {
    status_.timestamp_ns = MonotonicNs();
    status_.loops = steps_;
    bus_.Publish(status_);
    last_status_ = Clock::now();
  }

  static constexpr uint64_t kPilotSlots = 4096;
  NodeOptions opt_;
  const std::atomic<bool>& stop_;
  RigBus bus_;
  ScasStepper scas_;
  RunConfig config_;
  NodeLifecycle life_;
  bool shutdown_ = false;
  bool answer_matched_ = false;
  uint64_t steps_ = 0;
  std::array<PilotSample, kPilotSlots> pilots_{};
  std::array<bool, kPilotSlots> pilot_valid_{};
  StatusSample status_;
  Clock::time_point last_status_{}, last_liveliness_{};
};

}  // namespace

int RunScasNode(const NodeOptions& options, const std::atomic<bool>& stop) {
  if (options.realtime_priority) TryRealtimePriority();
  auto node = std::make_unique<ScasNode>(options, stop);
  return node->Run();
}

}  // namespace clearrig::rig
