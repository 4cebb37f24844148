#include "rig/inprocess_bus.h"

#include <thread>

namespace clearrig::rig {
namespace {

template <class T>
bool Pop(std::deque<T>& q, T& out) {
  if (q.empty()) return false;
  out = std::move(q.front());
  q.pop_front();
  return true;
}

// A wait on an empty queue: nothing can arrive meanwhile (one thread), so sleep the timeout.
template <class Q>
bool WaitOn(const Q& q, std::chrono::nanoseconds timeout) {
  if (!q.empty()) return true;
  std::this_thread::sleep_for(timeout);
  return false;
}

}  // namespace

InProcessBus::InProcessBus() = default;
InProcessBus::~InProcessBus() = default;

void InProcessBus::ToScas() {
  if (!scas_hook_ || in_hook_) return;
  in_hook_ = true;
  scas_hook_();
  in_hook_ = false;
}

void InProcessBus::Publish(const RunConfig& c) {
  to_plant_.configs.push_back(c);
  to_scas_.configs.push_back(c);
}
void InProcessBus::Publish(const ControlMsg& m) {
  to_plant_.controls.push_back(m);
  to_scas_.controls.push_back(m);
}
bool InProcessBus::Take(StatusSample& s) { return Pop(statuses_, s); }
bool InProcessBus::Take(TraceChunk& t) { return Pop(traces_, t); }

// The plant's port.
bool InProcessBus::Plant::WaitCommands(std::chrono::nanoseconds timeout) {
  if (!bus_.to_plant_.controls.empty()) return true;
  return WaitOn(bus_.to_plant_.configs, timeout);
}
bool InProcessBus::Plant::Take(RunConfig& c) {
  if (!Pop(bus_.to_plant_.configs, c)) return false;
  ValidateRunConfig(c);  // as the DDS bus: an invalid configuration throws std::invalid_argument
  return true;
}
bool InProcessBus::Plant::Take(ControlMsg& c) { return Pop(bus_.to_plant_.controls, c); }
bool InProcessBus::Plant::Publish(const PilotSample& p) {
  if (!WellFormed(p)) return false;  // as the DDS bus
  bus_.pilots_.push_back(p);
  bus_.ToScas();
  return true;
}
bool InProcessBus::Plant::Publish(const SensorSample& s) {
  if (!WellFormed(s)) return false;
  bus_.sensors_.push_back(s);
  bus_.ToScas();
  return true;
}
bool InProcessBus::Plant::Publish(const StatusSample& s) {
  bus_.statuses_.push_back(s);
  return true;
}
bool InProcessBus::Plant::Take(ActuatorSample& a) { return Pop(bus_.actuators_, a); }
bool InProcessBus::Plant::WaitActuators(std::chrono::nanoseconds timeout) { return WaitOn(bus_.actuators_, timeout); }
void InProcessBus::Plant::BeginTrace(uint64_t run_id) {
  trace_ = TraceChunk{};
  trace_.run_id = run_id;
}
bool InProcessBus::Plant::Trace(const SensorSample& s) {
  if (!WellFormed(s)) return false;  // as the DDS trace: a non-finite frame is not appended
  trace_.sensors.push_back(s);
  return true;
}
bool InProcessBus::Plant::Trace(const ActuatorSample& a) {
  if (!WellFormed(a)) return false;
  trace_.actuators.push_back(a);
  return true;
}
bool InProcessBus::Plant::Trace(const PilotSample& p) {
  if (!WellFormed(p)) return false;
  trace_.pilots.push_back(p);
  return true;
}
bool InProcessBus::Plant::EndTrace() {
  trace_.last = true;
  bus_.traces_.push_back(std::move(trace_));
  trace_ = TraceChunk{};
  return true;
}

// The SCAS's port.
bool InProcessBus::Scas::Take(RunConfig& c) {
  if (!Pop(bus_.to_scas_.configs, c)) return false;
  ValidateRunConfig(c);
  return true;
}
bool InProcessBus::Scas::Take(ControlMsg& c) { return Pop(bus_.to_scas_.controls, c); }
bool InProcessBus::Scas::WaitSensors(std::chrono::nanoseconds timeout) { return WaitOn(bus_.sensors_, timeout); }
bool InProcessBus::Scas::WaitPilot(std::chrono::nanoseconds timeout) { return WaitOn(bus_.pilots_, timeout); }
bool InProcessBus::Scas::Take(SensorSample& s) { return Pop(bus_.sensors_, s); }
bool InProcessBus::Scas::Take(PilotSample& p) { return Pop(bus_.pilots_, p); }
bool InProcessBus::Scas::Publish(const ActuatorSample& a) {
  if (!WellFormed(a)) return false;
  bus_.actuators_.push_back(a);
  return true;
}
bool InProcessBus::Scas::Publish(const StatusSample& s) {
  bus_.statuses_.push_back(s);
  return true;
}

}  // namespace clearrig::rig
