#pragma once
// The SCAS node's loop, on any transport (rig/role_ports.h): the shared lifecycle
// (rig/node_lifecycle.h) around ScasStepper; answers each sensor frame of the configured run
// with an actuator frame computed from it and the pilot command it names. No middleware type
// appears here.

#include <array>
#include <atomic>
#include <chrono>
#include <string>

#include "rig/node_lifecycle.h"
#include "rig/role_ports.h"
#include "rig/scas_stepper.h"

namespace clearrig::rig {

/// One SCAS node. Not copyable; single-threaded.
class ScasNode {
 public:
  /// The node on `port`; `stop` ends every wait within ~10 ms.
  ScasNode(const NodeSettings& settings, ScasPort& port, const std::atomic<bool>& stop);
  ScasNode(const ScasNode&) = delete;
  ScasNode& operator=(const ScasNode&) = delete;

  /// Until SHUTDOWN, `stop` or the idle timeout (RunNodeLoop): waits for frames and commands
  /// and handles them. Returns the exit code (0).
  int Run();
  /// Handles every command and frame queued now, without waiting for new ones, and publishes
  /// the periodic status. False once SHUTDOWN arrived.
  bool Poll();
  /// Announces the exit (unconfigured, "exiting").
  void Exit();
  /// When the last configuration or control message arrived.
  std::chrono::steady_clock::time_point last_activity() const { return last_activity_; }

 private:
  void Pump();
  void TakePilots();
  const PilotSample* FindPilot(uint64_t step) const;
  void Announce(const std::string& msg);
  void PublishStatus();

  using Clock = std::chrono::steady_clock;
  static constexpr uint64_t kPilotSlots = 4096;
  NodeSettings opt_;
  ScasPort& bus_;
  const std::atomic<bool>& stop_;
  ScasStepper scas_;
  RunConfig config_;
  NodeLifecycle life_;
  NodeDiscoveryWatch discovery_;  // renews the participant when a driver cannot hear this node
  bool shutdown_ = false;
  bool answer_matched_ = false;
  uint64_t steps_ = 0;
  std::array<PilotSample, kPilotSlots> pilots_{};
  std::array<bool, kPilotSlots> pilot_valid_{};
  StatusSample status_;
  Clock::time_point last_status_{}, last_liveliness_{}, last_activity_{};
};

}  // namespace clearrig::rig
