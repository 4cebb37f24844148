#pragma once
// The driver's port of a rig: what the HIL flier (RigFlier) needs to fly one run and to recover
// from a rig fault. Two implementations: DdsRunPort (rig-plant and rig-scas over Fast DDS,
// rig/rig_flier.h) and InProcessRunPort (the same PlantEmulator and ScasStepper stepped in
// lockstep inside this process, no DDS: rig/inprocess_rig.h, campaign `rig: {mode: inprocess}`).

#include <chrono>
#include <cstdint>
#include <vector>

#include "rig/recording.h"
#include "rig/rig_types.h"

namespace clearrig::rig {

/// Flies rig runs. Not copyable; one run at a time.
class RunPort {
 public:
  RunPort() = default;
  RunPort(const RunPort&) = delete;
  RunPort& operator=(const RunPort&) = delete;
  virtual ~RunPort() = default;

  /// Flies one run of `config` (run_id replaced by a fresh one) and returns its recording: every
  /// frame of every step, or the outcome kRigFault with the reason (a rig fault is a value,
  /// never an exception). Throws std::invalid_argument for a configuration the rig cannot fly.
  virtual Recording Fly(RunConfig config) = 0;
  /// After a rig fault: makes the rig fit to fly the retry (restarts nodes, renews links).
  /// Never throws.
  virtual void Heal() = 0;
  /// True when the rig's nodes are up (waits at most `wait`); after a failed heal it may try
  /// again (a local rig restarts its nodes, at most once per node timeout). Never throws.
  virtual bool WaitUp(std::chrono::milliseconds wait) = 0;
  /// True once a stop was requested (SIGTERM): runs end at once as rig faults.
  virtual bool stopped() const = 0;
  /// The status and loop statistics the rig's nodes reported for run `run_id` (empty for a rig
  /// without nodes).
  virtual std::vector<StatusSample> NodeStatuses(uint64_t run_id) const = 0;
};

}  // namespace clearrig::rig
