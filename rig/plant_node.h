#pragma once
// The plant node's loop, on any transport (rig/role_ports.h): the shared lifecycle
// (rig/node_lifecycle.h) around PlantEmulator; a START flies the run, lockstep (each frame's
// answer awaited) or real time (absolute-deadline clock, the SCAS's deadline and liveliness
// watched), writing every frame to the run's trace. No middleware type appears here.

#include <atomic>
#include <chrono>
#include <string>

#include "rig/loop_stats.h"
#include "rig/node_lifecycle.h"
#include "rig/plant_emulator.h"
#include "rig/role_ports.h"

namespace clearrig::rig {

/// One plant node. Not copyable; single-threaded.
class PlantNode {
 public:
  /// The node on `port`; `stop` ends every wait and loop within a step.
  PlantNode(const NodeSettings& settings, PlantPort& port, const std::atomic<bool>& stop);
  PlantNode(const PlantNode&) = delete;
  PlantNode& operator=(const PlantNode&) = delete;

  /// Until SHUTDOWN, `stop` or the idle timeout (RunNodeLoop): waits for commands and handles
  /// them. Returns the exit code (0).
  int Run();
  /// Handles every command queued now, without waiting (a START flies the whole run before it
  /// returns), and publishes the periodic status. False once SHUTDOWN arrived.
  bool Poll();
  /// Announces the exit (unconfigured, "exiting").
  void Exit();
  /// When the last configuration or control message arrived.
  std::chrono::steady_clock::time_point last_activity() const { return last_activity_; }

 private:
  void Handle(const ControlMsg& m);
  void Fly();
  bool DeliverTrace(bool wait, uint32_t& code, std::string& msg);
  bool AwaitAnswer(uint64_t run, uint64_t step, ActuatorSample& answer, bool& interrupted);
  bool Interrupted(uint64_t run, bool every_step = false);
  void Announce(const std::string& msg);
  void MaybeStatus();
  void PublishStatus(const char* msg);
  int64_t RequestedDeadlineNs() const;
  int SilentDeadlines() const;

  using Clock = std::chrono::steady_clock;
  NodeSettings opt_;
  PlantPort& bus_;
  const std::atomic<bool>& stop_;
  PlantEmulator plant_;
  LoopStats stats_;
  StatusSample status_;
  NodeLifecycle life_;
  NodeDiscoveryWatch discovery_;  // renews the participant when a driver cannot hear this node
  bool shutdown_ = false;
  Clock::time_point last_status_{}, last_activity_{};
  PilotSample last_pilot_{};  // the run's last pilot command written (lockstep: repeated while an answer is late)
};

}  // namespace clearrig::rig
