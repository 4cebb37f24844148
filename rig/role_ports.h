#pragma once
// The rig's role ports: what the plant node and the SCAS node need of a transport, in rig types
// (rig/rig_types.h) only. Two implementations: RigBus (Fast DDS, one per node process,
// rig/rig_bus.h) and InProcessBus (both nodes in one process, no middleware,
// rig/inprocess_bus.h). The driver's port is RunPort (rig/run_port.h). The node loops
// (rig/plant_node.h, rig/scas_node.h) see only these interfaces.

#include <atomic>
#include <chrono>
#include <string>

#include "rig/rig_types.h"

namespace clearrig::rig {

/// The plant node's transport: commands in, frames and the trace out, answers in. Publish,
/// Take and Trace of frames are real-time safe in both implementations' contracts (the
/// in-process one may allocate: it has no real-time loop).
class PlantPort {
 public:
  PlantPort() = default;
  PlantPort(const PlantPort&) = delete;
  PlantPort& operator=(const PlantPort&) = delete;
  virtual ~PlantPort() = default;

  /// Waits up to `timeout` for an unread configuration or control message.
  virtual bool WaitCommands(std::chrono::nanoseconds timeout) = 0;
  /// The next configuration; throws std::invalid_argument for an invalid one.
  virtual bool Take(RunConfig& c) = 0;
  /// The next control message.
  virtual bool Take(ControlMsg& c) = 0;
  /// Waits until the SCAS and the driver are matched (frames written earlier would be lost);
  /// false on timeout or once `*stop` is set.
  virtual bool WaitMatched(std::chrono::milliseconds timeout, const std::atomic<bool>* stop) = 0;
  /// True while a participant with a writer of clearrig/config matched has no reader of this
  /// node's clearrig/status matched: that driver cannot hear this node (one-sided discovery, as a
  /// discovery server leaves it after a link outage: docs/lab.md). In-process: never.
  virtual bool StatusUnheard() const { return false; }
  /// Replaces the DDS participant and every endpoint by new ones, so that discovery starts
  /// afresh (NodeDiscoveryWatch). Not real-time safe; never during a run. In-process: nothing.
  virtual void Renew() {}

  /// Publishes a pilot command / a sensor frame; false when refused or non-finite.
  virtual bool Publish(const PilotSample& p) = 0;
  virtual bool Publish(const SensorSample& s) = 0;
  /// Publishes the node's status.
  virtual bool Publish(const StatusSample& s) = 0;
  /// Waits up to `timeout` until the statuses published so far reached every matched reader
  /// (a node calls it after its "exiting" status, before it leaves: ICD M8); false on timeout.
  virtual bool FlushStatus(std::chrono::milliseconds timeout) = 0;
  /// The next actuator frame (of any run).
  virtual bool Take(ActuatorSample& a) = 0;
  /// Waits up to `timeout` for an unread actuator frame.
  virtual bool WaitActuators(std::chrono::nanoseconds timeout) = 0;
  /// Live SCAS writers on the actuator topic.
  virtual int AliveActuatorWriters() const = 0;

  /// Real time: requests the actuator deadline `period` for the run (<= 0 removes it); false
  /// when refused. Not real-time safe.
  virtual bool SetActuatorDeadline(std::chrono::nanoseconds period) = 0;
  /// Real time: waits until the deadline monitor matched the SCAS's offer.
  virtual bool WaitDeadlineMonitor(std::chrono::milliseconds timeout) = 0;
  /// Real time: requested-deadline misses so far.
  virtual int ActuatorDeadlineMisses() const = 0;
  /// The actuator link, for fault messages.
  virtual std::string ActuatorLinkSummary() const = 0;

  /// The run's trace (the driver judges the run from it; rig/rig_bus.h states the block
  /// protocol): starts run `run_id`'s trace.
  virtual void BeginTrace(uint64_t run_id) = 0;
  /// The steps measured so far, carried by the next block.
  virtual void TraceSteps(uint64_t steps) = 0;
  /// Appends a published sensor frame / taken actuator frame / published pilot command; false
  /// when not appended or a full block was not accepted yet (then trace_pending()).
  virtual bool Trace(const SensorSample& s) = 0;
  virtual bool Trace(const ActuatorSample& a) = 0;
  virtual bool Trace(const PilotSample& p) = 0;
  /// True while a written block waits for room.
  virtual bool trace_pending() const = 0;
  /// Writes the pending block again; true when accepted or none was pending.
  virtual bool RetryTrace() = 0;
  /// Writes the run's final block; false when not accepted yet (then pending).
  virtual bool EndTrace() = 0;
  /// Drivers reading the trace now.
  virtual int TraceReaders() const = 0;
  /// The current block's index in the run.
  virtual uint64_t trace_seq() const = 0;
};

/// The SCAS node's transport: commands and frames in, answers out.
class ScasPort {
 public:
  ScasPort() = default;
  ScasPort(const ScasPort&) = delete;
  ScasPort& operator=(const ScasPort&) = delete;
  virtual ~ScasPort() = default;

  /// The next configuration; throws std::invalid_argument for an invalid one.
  virtual bool Take(RunConfig& c) = 0;
  /// The next control message.
  virtual bool Take(ControlMsg& c) = 0;
  /// Waits until the plant is matched both ways; false on timeout or once `*stop` is set.
  virtual bool WaitMatched(std::chrono::milliseconds timeout, const std::atomic<bool>* stop) = 0;
  /// As PlantPort::StatusUnheard and PlantPort::Renew.
  virtual bool StatusUnheard() const { return false; }
  virtual void Renew() {}
  /// Offers the actuator deadline `period` (<= 0: infinite); false when refused.
  virtual bool SetActuatorDeadline(std::chrono::nanoseconds period) = 0;
  /// Asserts the liveliness of the actuator writer.
  virtual void AssertLiveliness() = 0;

  /// Waits up to `timeout` for an unread sensor frame.
  virtual bool WaitSensors(std::chrono::nanoseconds timeout) = 0;
  /// Waits up to `timeout` for an unread pilot command.
  virtual bool WaitPilot(std::chrono::nanoseconds timeout) = 0;
  /// The next sensor frame / pilot command (of any run).
  virtual bool Take(SensorSample& s) = 0;
  virtual bool Take(PilotSample& p) = 0;
  /// Publishes an actuator frame; false when refused or non-finite.
  virtual bool Publish(const ActuatorSample& a) = 0;
  /// Publishes the node's status.
  virtual bool Publish(const StatusSample& s) = 0;
  /// Waits up to `timeout` until the statuses published so far reached every matched reader
  /// (a node calls it after its "exiting" status, before it leaves: ICD M8); false on timeout.
  virtual bool FlushStatus(std::chrono::milliseconds timeout) = 0;
};

}  // namespace clearrig::rig
