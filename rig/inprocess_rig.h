#pragma once
// The in-process rig (campaign `rig: {mode: inprocess}`, software in the loop): PlantEmulator
// and ScasStepper, the code rig-plant and rig-scas run, stepped in lockstep in this process
// without DDS. A lockstep DDS run applies the actuator frame answering step k from step k on;
// so does this, so both give bit-identical frames (tests/rig/rig_inprocess_test.cc).

#include <atomic>
#include <cstdint>
#include <vector>

#include "rig/run_port.h"

namespace clearrig::rig {

/// A RunPort without transport. Lockstep runs only. Not copyable; one run at a time.
class InProcessRunPort final : public RunPort {
 public:
  /// `stop` (optional): once set, runs return as rig faults (as a DDS rig stopping).
  explicit InProcessRunPort(const std::atomic<bool>* stop = nullptr) : stop_(stop) {}

  /// Flies `config` (run_id = a counter from 1). A diverged plant ends the run with outcome
  /// kDiverged; a stop before the run gives kRigFault. Throws std::invalid_argument for an
  /// invalid configuration or a real-time one (the in-process rig has no real-time clock).
  Recording Fly(RunConfig config) override;
  /// Nothing to heal: the in-process rig has no nodes or links.
  void Heal() override {}
  /// True once the stop flag is set.
  bool stopped() const override { return stop_ != nullptr && stop_->load(); }
  /// Empty: no nodes.
  std::vector<StatusSample> NodeStatuses(uint64_t) const override { return {}; }

 private:
  const std::atomic<bool>* stop_;
  uint64_t next_run_ = 0;
};

}  // namespace clearrig::rig
