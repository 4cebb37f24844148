#pragma once
// The in-process transport of the rig: the plant and SCAS role ports (rig/role_ports.h) and
// the driver's side, as queues in one process, no middleware. Single-threaded and
// deterministic: a frame published to the SCAS calls the SCAS's hook (InProcessRunPort polls
// the SCAS node there), so a lockstep plant finds each answer queued when it takes it. Waits
// never block for long: nothing can arrive while the only thread waits (a wait on an empty
// queue sleeps its timeout, so the nodes' timeouts keep their wall-clock meaning).

#include <deque>
#include <functional>

#include "rig/role_ports.h"

namespace clearrig::rig {

/// Both nodes' ports and the driver's queues. Not copyable. The trace of a run is one block
/// (seq 0, last), delivered at EndTrace.
class InProcessBus {
 public:
  InProcessBus();
  ~InProcessBus();
  InProcessBus(const InProcessBus&) = delete;
  InProcessBus& operator=(const InProcessBus&) = delete;

  PlantPort& plant() { return plant_; }  ///< the plant node's port
  ScasPort& scas() { return scas_; }     ///< the SCAS node's port
  /// Called after each frame or command queued for the SCAS (the SCAS node's Poll).
  void SetScasHook(std::function<void()> hook) { scas_hook_ = std::move(hook); }

  /// Driver: a configuration / control message to both nodes.
  void Publish(const RunConfig& c);
  void Publish(const ControlMsg& m);
  /// Driver: the next node status.
  bool Take(StatusSample& s);
  /// Driver: the next trace block.
  bool Take(TraceChunk& t);

 private:
  struct Queues {
    std::deque<RunConfig> configs;
    std::deque<ControlMsg> controls;
  };
  class Plant final : public PlantPort {
   public:
    explicit Plant(InProcessBus& bus) : bus_(bus) {}
    bool WaitCommands(std::chrono::nanoseconds timeout) override;
    bool Take(RunConfig& c) override;
    bool Take(ControlMsg& c) override;
    bool WaitMatched(std::chrono::milliseconds, const std::atomic<bool>*) override { return true; }
    bool Publish(const PilotSample& p) override;
    bool Publish(const SensorSample& s) override;
    bool Publish(const StatusSample& s) override;
    bool FlushStatus(std::chrono::milliseconds) override { return true; }  // delivered when published
    bool Take(ActuatorSample& a) override;
    bool WaitActuators(std::chrono::nanoseconds timeout) override;
    int AliveActuatorWriters() const override { return 1; }
    bool SetActuatorDeadline(std::chrono::nanoseconds) override { return false; }
    bool WaitDeadlineMonitor(std::chrono::milliseconds) override { return false; }
    int ActuatorDeadlineMisses() const override { return 0; }
    std::string ActuatorLinkSummary() const override { return "in-process"; }
    void BeginTrace(uint64_t run_id) override;
    void TraceSteps(uint64_t steps) override { trace_.steps = steps; }
    bool Trace(const SensorSample& s) override;
    bool Trace(const ActuatorSample& a) override;
    bool Trace(const PilotSample& p) override;
    bool trace_pending() const override { return false; }
    bool RetryTrace() override { return true; }
    bool EndTrace() override;
    int TraceReaders() const override { return 1; }
    uint64_t trace_seq() const override { return 0; }

   private:
    InProcessBus& bus_;
    TraceChunk trace_;
  };
  class Scas final : public ScasPort {
   public:
    explicit Scas(InProcessBus& bus) : bus_(bus) {}
    bool Take(RunConfig& c) override;
    bool Take(ControlMsg& c) override;
    bool WaitMatched(std::chrono::milliseconds, const std::atomic<bool>*) override { return true; }
    bool SetActuatorDeadline(std::chrono::nanoseconds) override { return true; }
    void AssertLiveliness() override {}
    bool WaitSensors(std::chrono::nanoseconds timeout) override;
    bool WaitPilot(std::chrono::nanoseconds timeout) override;
    bool Take(SensorSample& s) override;
    bool Take(PilotSample& p) override;
    bool Publish(const ActuatorSample& a) override;
    bool Publish(const StatusSample& s) override;
    bool FlushStatus(std::chrono::milliseconds) override { return true; }  // delivered when published

   private:
    InProcessBus& bus_;
  };
  void ToScas();  // a frame or command was queued for the SCAS: its hook, not re-entered

  Plant plant_{*this};
  Scas scas_{*this};
  Queues to_plant_, to_scas_;
  std::deque<SensorSample> sensors_;      // plant -> SCAS
  std::deque<PilotSample> pilots_;        // plant -> SCAS
  std::deque<ActuatorSample> actuators_;  // SCAS -> plant
  std::deque<StatusSample> statuses_;     // nodes -> driver
  std::deque<TraceChunk> traces_;         // plant -> driver
  std::function<void()> scas_hook_;
  bool in_hook_ = false;
};

}  // namespace clearrig::rig
