#pragma once
// The in-process rig (campaign `rig: {mode: inprocess}`, software in the loop): the plant and
// SCAS node loops rig-plant and rig-scas run (rig/plant_node.h, rig/scas_node.h), on the
// in-process transport (rig/inprocess_bus.h) instead of Fast DDS, driven in lockstep by this
// port in one thread. The run is judged by the driver's rule (JudgeRunEnd) from the plant's
// trace, as over DDS; both give bit-identical frames (tests/rig/rig_inprocess_lockstep_test.cc).

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "rig/inprocess_bus.h"
#include "rig/plant_node.h"
#include "rig/run_port.h"
#include "rig/scas_node.h"

namespace clearrig::rig {

/// A RunPort without middleware. Lockstep runs only. Not copyable; one run at a time.
class InProcessRunPort final : public RunPort {
 public:
  /// `stop` (optional): once set, runs end as rig faults (as a DDS rig stopping).
  explicit InProcessRunPort(const std::atomic<bool>* stop = nullptr);
  ~InProcessRunPort() override;

  /// Flies `config` (run_id = a counter from 1) through both node loops. A diverged plant ends
  /// the run with outcome kDiverged; a stop, a refused configuration or an incomplete trace
  /// gives kRigFault. Throws std::invalid_argument for an invalid configuration or a real-time
  /// one (the in-process rig has no real-time clock).
  Recording Fly(RunConfig config) override;
  /// Nothing to heal: the nodes' next configuration resets them.
  void Heal() override {}
  bool WaitUp(std::chrono::milliseconds) override { return !stop_->load(); }
  /// True once the stop flag is set.
  bool stopped() const override { return stop_->load(); }
  /// Each node's last status of run `run_id` (plant, SCAS), as a DDS rig reports them.
  std::vector<StatusSample> NodeStatuses(uint64_t run_id) const override;

 private:
  std::atomic<bool> never_{false};
  const std::atomic<bool>* stop_;
  InProcessBus bus_;
  std::unique_ptr<PlantNode> plant_;
  std::unique_ptr<ScasNode> scas_;
  uint64_t next_run_ = 0;
  std::vector<StatusSample> statuses_;  // of the last run
};

}  // namespace clearrig::rig
