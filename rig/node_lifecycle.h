#pragma once
// The lifecycle both rig nodes follow (rig-plant and rig-scas; ros2_control style), written
// once: unconfigured -> ready (a configuration accepted) -> running (START of the configured
// run; the SCAS also on the run's first sensor frame) -> ready (run done, STOP/ABORT of the
// configured run) | fault (a refused configuration, a rig fault); RESET -> unconfigured from
// any state. Pure state, no transport: the node publishes the status after each transition.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "rig/rig_types.h"

namespace clearrig::rig {

/// Fault codes carried in NodeStatus.fault_code.
enum FaultCode : uint32_t {
  kFaultNone = 0,
  kFaultScasSilent = 1,  ///< no actuator answer within the step timeout / SCAS liveliness lost
  kFaultDiverged = 2,    ///< plant state diverged (a control-law failure, not a rig fault)
  kFaultBadConfig = 3,   ///< configuration rejected
  kFaultAborted = 4,     ///< run aborted by the driver
  kFaultPilotMissing = 5,///< SCAS: pilot command of a frame never arrived
  kFaultTraceLost = 6,   ///< plant: a trace block found no room (driver too slow or gone)
  kFaultLoopStall = 7,   ///< plant, real time: the loop woke more than 100 ms late
};

/// What both node loops are told, whatever their transport. Plain struct.
struct NodeSettings {
  std::string name;                       ///< node name in status ("rig-plant", "rig-scas")
  std::chrono::milliseconds step_timeout{3000};  ///< lockstep: longest wait for an answer
  std::chrono::milliseconds status_period{200};  ///< status publication period
  double idle_exit_s = 0.0;               ///< exit after this long without a config (0 = never)
};

/// One node's lifecycle state. Every method is real-time safe (no allocation, no exception).
/// Copyable value type.
class NodeLifecycle {
 public:
  /// What a control message asks of the node once the lifecycle has applied it.
  enum class Action {
    kNone,      ///< nothing (not for this node's configured run, or not allowed in this state)
    kStart,     ///< fly the configured run (the node calls Start())
    kStopRun,   ///< the configured run was stopped: now ready (the node resets its run state)
    kReset,     ///< unconfigured now
    kShutdown,  ///< exit
  };

  /// Current state.
  NodeState state() const { return state_; }
  /// Fault code of the last transition (0 unless it went to fault or ended a run with one).
  uint32_t fault_code() const { return fault_code_; }
  /// True while a configuration is held (from Configure to Reset / Refuse).
  bool configured() const { return configured_; }
  /// Run id of the configuration held.
  uint64_t run_id() const { return run_id_; }

  /// A configuration for run `run_id` was accepted: ready.
  void Configure(uint64_t run_id) {
    configured_ = true;
    run_id_ = run_id;
    Set(NodeState::kReady, 0);
  }
  /// A configuration was refused: fault with `code`, nothing configured.
  void Refuse(uint32_t code) {
    configured_ = false;
    Set(NodeState::kFault, code);
  }
  /// Applies control message `m`: SHUTDOWN; RESET (-> unconfigured); STOP / ABORT of the
  /// configured run or of run 0 (-> ready; an ABORT of an older run must not touch a new one);
  /// START of the configured run while ready (the node then flies it and calls Start()).
  Action OnControl(const ControlMsg& m) {
    switch (m.command) {
      case RunCommand::kShutdown:
        return Action::kShutdown;
      case RunCommand::kReset:
        configured_ = false;
        Set(NodeState::kUnconfigured, 0);
        return Action::kReset;
      case RunCommand::kAbort:
      case RunCommand::kStop:
        if (!configured_ || (m.run_id != 0 && m.run_id != run_id_)) return Action::kNone;
        Set(NodeState::kReady, 0);
        return Action::kStopRun;
      case RunCommand::kStart:
        return configured_ && state_ == NodeState::kReady && m.run_id == run_id_ ? Action::kStart : Action::kNone;
      case RunCommand::kNone:
        break;
    }
    return Action::kNone;
  }
  /// True when a sensor frame of run `run_id` at plant step `step` starts the run: the run's
  /// first frame (step 0) while configured and ready for that run. A later frame of a stopped
  /// run (in flight when CMD_STOP came) does not start it again (ICD rule M6).
  bool FrameStarts(uint64_t run_id, uint64_t step) const {
    return configured_ && state_ == NodeState::kReady && run_id == run_id_ && step == 0;
  }
  /// The configured run starts: running.
  void Start() { Set(NodeState::kRunning, 0); }
  /// The run ended: ready with `code` (0: done; a diverged or aborted run keeps its code), or
  /// fault with `code` when `rig_fault`.
  void End(bool rig_fault, uint32_t code) { Set(rig_fault ? NodeState::kFault : NodeState::kReady, code); }
  /// A rig fault outside a run's end (the SCAS: a frame's pilot command never arrived).
  void Fault(uint32_t code) { Set(NodeState::kFault, code); }
  /// The node exits: unconfigured.
  void Exit() { Set(NodeState::kUnconfigured, 0); }

 private:
  void Set(NodeState s, uint32_t code) {
    state_ = s;
    fault_code_ = code;
  }
  NodeState state_ = NodeState::kUnconfigured;
  uint32_t fault_code_ = 0;
  bool configured_ = false;
  uint64_t run_id_ = 0;
};

/// Renews a node's participant when discovery stays one-sided (port.StatusUnheard() for
/// kHold): a participant writes configurations to the node, so the node hears that driver,
/// but reads none of its status, so the driver does not hear the node. Seen on the namespace
/// lab (tests/lab, case linkdown, a cut between two runs, 2026-12-25): after the flight
/// computer's link was down ~4 s, the Fast DDS 2.9 discovery server (lease 20 s) had dropped
/// rig-scas (lease 2 s) and, when the link came back, relearned its readers but not its
/// writers; rig-scas, which never dropped the server, did not announce them again, and it
/// kept the driver participant that had left during the cut (nobody told it), readers
/// included. No new driver participant ever got its status. A new participant is
/// discovered afresh. Checked only between runs; at most once per kBackoff.
class NodeDiscoveryWatch {
 public:
  static constexpr std::chrono::seconds kHold{3};
  static constexpr std::chrono::seconds kBackoff{10};
  static constexpr std::chrono::seconds kStartWait{10};
  /// True when the node should renew at `now` (`unheard` held for kHold, last renewal kBackoff ago).
  bool Due(bool unheard, std::chrono::steady_clock::time_point now) {
    if (!unheard) {
      unheard_since_.reset();
      return false;
    }
    if (!unheard_since_) unheard_since_ = now;
    if (now - *unheard_since_ < kHold || (renewed_ && now - *renewed_ < kBackoff)) return false;
    renewed_ = now;
    unheard_since_.reset();
    return true;
  }
  /// Renews `port` (a PlantPort or ScasPort) when Due, saying so on stderr; true when it did.
  /// Due on either sign: port.StatusUnheard(), or the node's status has been "configured" for
  /// the same run `run_id` (ready for it, waiting for START) for kStartWait: a driver that hears the
  /// node starts the run within milliseconds; one the node does not hear at all (a node deaf
  /// to every new driver participant, also seen on the lab after a cut right as a run was
  /// configured: the station came back only ~45 s later) cannot.
  template <class Port>
  bool RenewIfUnheard(Port& port, const std::string& node_name, const std::string& message, uint64_t run_id) {
    const auto now = std::chrono::steady_clock::now();
    // Keyed by the run: the node is not asked during a run, so "configured" for one run and
    // then for the next (each started at once) would otherwise add up (a real-time scenario's
    // run after run, each faulted by the plant: false renewals, 2026-12-25).
    if (message != "configured") {
      configured_since_.reset();
    } else if (!configured_since_ || configured_run_ != run_id) {
      configured_since_ = now;
      configured_run_ = run_id;
    }
    const bool stranded = configured_since_ && now - *configured_since_ > kStartWait;
    const bool unheard = port.StatusUnheard();
    if (!Due(unheard || stranded, now)) return false;
    if (unheard) {
      std::fprintf(stderr, "%s: a participant writes configurations to this node but has not read its status for %lld s: "
                   "renewing the DDS participant (one-sided discovery after a link outage)\n",
                   node_name.c_str(), static_cast<long long>(kHold.count()));
    } else {
      std::fprintf(stderr, "%s: configured for a run %lld s ago and no START since: renewing the DDS participant "
                   "(a driver that cannot hear this node, after a link outage)\n",
                   node_name.c_str(), static_cast<long long>((kStartWait + kHold).count()));
    }
    port.Renew();
    configured_since_.reset();
    return true;
  }

 private:
  std::optional<std::chrono::steady_clock::time_point> unheard_since_, renewed_, configured_since_;
  uint64_t configured_run_ = 0;
};

/// The outer loop both node programs run, written once: until `stop`, SHUTDOWN (`Poll()`
/// false) or `settings.idle_exit_s` without a command (0: never), wait for input (`wait()`,
/// bounded) and `Poll()`; then `Exit()`. Returns the exit code, 0.
template <class Node, class Wait>
int RunNodeLoop(Node& node, const NodeSettings& settings, const std::atomic<bool>& stop, Wait&& wait) {
  const std::chrono::duration<double> idle(settings.idle_exit_s);
  while (!stop) {
    wait();
    if (!node.Poll()) break;
    if (settings.idle_exit_s > 0 && std::chrono::steady_clock::now() - node.last_activity() > idle) break;
  }
  node.Exit();
  return 0;
}

}  // namespace clearrig::rig
