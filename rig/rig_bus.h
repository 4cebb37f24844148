#pragma once
// The rig's DDS bus: the clearrig/ topics a node needs, carrying rig types (conversion at the
// edge, rig/convert.h). One per node process.

#include <chrono>
#include <memory>
#include <string>

#include "rig/convert.h"
#include "rig/dds_node.h"
#include "rig/role_ports.h"

namespace clearrig::rig {

/// Which node a bus serves: decides the readers and writers it creates.
enum class BusRole { kPlant, kScas, kDriver };

/// Typed publish/take on the rig topics for one role; the Fast DDS implementation of the plant
/// and SCAS role ports (rig/role_ports.h) and the driver's bus. Not copyable. Publish/Take of frames are
/// real-time safe apart from the middleware itself (no allocation in the conversion); Take of a
/// configuration may allocate and throws std::invalid_argument for an invalid one.
class RigBus final : public PlantPort, public ScasPort {
 public:
  /// Creates the participant and the role's readers/writers. Throws std::runtime_error.
  RigBus(const DdsNodeOptions& options, BusRole role);
  ~RigBus() override;
  RigBus(const RigBus&) = delete;
  RigBus& operator=(const RigBus&) = delete;

  bool Publish(const RunConfig& c);      ///< driver; throws std::invalid_argument on a bad config
  bool Publish(const ControlMsg& c);     ///< driver
  bool Publish(const SensorSample& s) override;   ///< plant; false when refused or non-finite
  bool Publish(const ActuatorSample& a) override; ///< scas
  bool Publish(const PilotSample& p) override;    ///< plant
  bool Publish(const StatusSample& s) override;   ///< plant, scas
  bool FlushStatus(std::chrono::milliseconds timeout) override;  ///< plant, scas

  bool Take(RunConfig& c) override;       ///< plant, scas; throws std::invalid_argument on an invalid config
  bool Take(ControlMsg& c) override;      ///< plant, scas
  bool Take(SensorSample& s) override;    ///< scas, driver (invalid frames are skipped)
  bool Take(ActuatorSample& a) override;  ///< plant, driver
  bool Take(PilotSample& p) override;     ///< scas
  bool Take(StatusSample& s);    ///< driver
  bool Take(TraceChunk& t);      ///< driver: the next trace block (invalid frames are skipped)

  /// Plant: starts the trace of run `run_id` (block seq 0, empty). Real-time safe.
  void BeginTrace(uint64_t run_id) override;
  /// Plant: the steps measured in the run so far, carried by the next block written. Real-time safe.
  void TraceSteps(uint64_t steps) override;
  /// Plant: appends a published sensor frame / a taken actuator frame / a published pilot
  /// command to the trace and writes the block when one of its arrays is full
  /// (kTraceBlockFrames). False when the frame is non-finite (not appended) or the full block
  /// was not accepted yet: then trace_pending() holds and nothing may be appended until
  /// RetryTrace() succeeds. Real-time safe (no allocation, never blocks).
  bool Trace(const SensorSample& s) override;
  bool Trace(const ActuatorSample& a) override;
  bool Trace(const PilotSample& p) override;
  /// Plant: true while a written block waits for room in the writer's keep-all history (the
  /// driver has not acknowledged enough earlier blocks).
  bool trace_pending() const override { return trace_pending_; }
  /// Plant: writes the pending block again; true when it was accepted or none was pending.
  /// Real-time safe.
  bool RetryTrace() override;
  /// Plant: writes the run's final block (`last` set); false when it was not accepted yet (then
  /// it is pending: RetryTrace()).
  bool EndTrace() override;
  /// Plant: driver readers matched on clearrig/trace now.
  int TraceReaders() const override;
  /// Plant: the current block's index in the run.
  uint64_t trace_seq() const override;

  /// Waits up to `timeout` for an unread sensor / actuator / pilot / config-or-control sample.
  bool WaitSensors(std::chrono::nanoseconds timeout) override;
  bool WaitActuators(std::chrono::nanoseconds timeout) override;
  bool WaitPilot(std::chrono::nanoseconds timeout) override;
  bool WaitCommands(std::chrono::nanoseconds timeout) override;
  bool WaitStatus(std::chrono::nanoseconds timeout);

  /// SCAS: asserts liveliness of the actuator writer (MANUAL_BY_TOPIC).
  void AssertLiveliness() override;
  /// Plant: number of live actuator writers (SCAS nodes) seen by its actuator reader.
  int AliveActuatorWriters() const override;
  /// Plant: requested-deadline misses of the deadline monitor of this run so far.
  int ActuatorDeadlineMisses() const override;
  /// The actuator endpoint of this role (plant: reader, SCAS: writer), for fault messages:
  /// "actuators matched M alive A incompatible-QoS I; deadline D us (monitor matched ...)".
  std::string ActuatorLinkSummary() const override;
  /// Deadline of the actuator topic (`period` <= 0: infinite). SCAS: the offered deadline of
  /// its actuator writer, set when a run is configured (before READY). Plant: a monitoring
  /// reader requesting `period`, created for a real-time run (START) and removed at its end;
  /// the data reader always requests infinity, so no QoS change can unmatch the SCAS's answers.
  /// Not real-time safe (the SCAS going from finite back to infinite sleeps two old periods +
  /// 20 ms to work around a Fast DDS 2.9 timer race); false when refused.
  bool SetActuatorDeadline(std::chrono::nanoseconds period) override;
  /// Plant: waits until the deadline monitor matched a SCAS writer (its offer may still be in
  /// flight right after START); false on timeout or without a monitor.
  bool WaitDeadlineMonitor(std::chrono::milliseconds timeout) override;
  /// Waits until the role's peers are matched (frames written before a volatile reader matched
  /// are lost). Plant: the SCAS on sensors and pilot, the driver on trace, a SCAS writer on
  /// actuators. SCAS: the plant on actuators, plant writers on sensors and pilot.
  /// Returns false on timeout or as soon as `*stop` is set.
  bool WaitMatched(std::chrono::milliseconds timeout, const std::atomic<bool>* stop = nullptr) override;
  /// Plant, SCAS: a participant with a clearrig/config writer matched has no clearrig/status
  /// reader matched (PlantPort).
  bool StatusUnheard() const override;
  /// A new participant with the role's endpoints (same options); between runs only.
  void Renew() override;
  /// The participant node.
  DdsNode& node() { return *node_; }
  /// Plant, fault injection (rig-plant --inject-trace-drop): trace block `block` of each of the
  /// next `runs` runs (0: every run) is dropped as if the network had lost it past reliability:
  /// counted as written, never sent. The driver must end such a run as a rig fault.
  void InjectTraceDrop(const TraceDropInjection& drop) { trace_drop_ = drop; }

 private:
  void Open();   // the participant and the role's endpoints
  void Close();  // every endpoint, then the participant
  bool WriteTrace();  // writes the block being filled; starts the next when it was accepted
  bool TraceFull() const;

  DdsNodeOptions options_;
  BusRole role_;
  MatchedParticipants config_writers_;  // plant, SCAS: the participants writing configurations to it
  MatchedParticipants status_readers_;  // plant, SCAS: the participants reading its status
  std::unique_ptr<DdsNode> node_;
  std::unique_ptr<Writer<idl::PlantConfig>> config_w_;
  std::unique_ptr<Writer<idl::RunControl>> control_w_;
  std::unique_ptr<Writer<idl::SensorFrame>> sensors_w_;
  std::unique_ptr<Writer<idl::ActuatorFrame>> actuators_w_;
  std::unique_ptr<Writer<idl::PilotCommand>> pilot_w_;
  std::unique_ptr<Writer<idl::TraceBlock>> trace_w_;
  std::unique_ptr<Writer<idl::NodeStatus>> status_w_;
  std::unique_ptr<Reader<idl::PlantConfig>> config_r_;
  std::unique_ptr<Reader<idl::RunControl>> control_r_;
  std::unique_ptr<Reader<idl::SensorFrame>> sensors_r_;
  std::unique_ptr<Reader<idl::ActuatorFrame>> actuators_r_;
  std::unique_ptr<Reader<idl::ActuatorFrame>> deadline_r_;  // plant, real-time runs: deadline monitor
  std::unique_ptr<Reader<idl::PilotCommand>> pilot_r_;
  std::unique_ptr<Reader<idl::TraceBlock>> trace_r_;
  std::unique_ptr<Reader<idl::NodeStatus>> status_r_;
  // Reused message buffers (PlantConfig is ~12 kB; frames are small).
  std::unique_ptr<idl::PlantConfig> config_msg_;
  std::unique_ptr<idl::TraceBlock> trace_msg_;  // ~16 kB: the block being filled / taken
  bool trace_pending_ = false;                  // the block is full (or last) and not yet accepted
  TraceDropInjection trace_drop_;               // fault injection: a block never sent
  int traces_begun_ = 0;                        // runs traced by this bus
  std::chrono::nanoseconds actuator_deadline_{0};  // current actuator deadline (0 = infinite)
  idl::SensorFrame sensor_msg_;
  idl::ActuatorFrame actuator_msg_;
  idl::PilotCommand pilot_msg_;
  idl::NodeStatus status_msg_;
  idl::RunControl control_msg_;
};


}  // namespace clearrig::rig
