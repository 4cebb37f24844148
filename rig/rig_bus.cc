#include "rig/rig_bus.h"

#include <time.h>

#include <cstdio>

#include <thread>

namespace clearrig::rig {

namespace {
// The DDS-Security role of a bus (its identity and permissions, deploy/security/make-pki.sh).
DdsNodeOptions WithSecurityRole(DdsNodeOptions o, BusRole role) {
  if (o.security_role.empty())
    o.security_role = role == BusRole::kPlant ? "plant" : role == BusRole::kScas ? "scas" : "driver";
  return o;
}
}  // namespace

RigBus::RigBus(const DdsNodeOptions& options, BusRole role)
    : options_(WithSecurityRole(options, role)), role_(role), config_msg_(std::make_unique<idl::PlantConfig>()) {
  Open();
}

void RigBus::Open() {
  node_ = std::make_unique<DdsNode>(options_);
  auto& n = *node_;
  switch (role_) {
    case BusRole::kPlant:
      config_r_ = n.MakeReader<idl::PlantConfig>(TopicTraits<idl::PlantConfig>::kTopic, &config_writers_);
      control_r_ = n.MakeReader<idl::RunControl>();
      actuators_r_ = n.MakeReader<idl::ActuatorFrame>();
      sensors_w_ = n.MakeWriter<idl::SensorFrame>();
      pilot_w_ = n.MakeWriter<idl::PilotCommand>();
      trace_w_ = n.MakeWriter<idl::TraceBlock>();
      trace_msg_ = std::make_unique<idl::TraceBlock>();
      status_w_ = n.MakeWriter<idl::NodeStatus>(TopicTraits<idl::NodeStatus>::kTopic, &status_readers_);
      break;
    case BusRole::kScas:
      config_r_ = n.MakeReader<idl::PlantConfig>(TopicTraits<idl::PlantConfig>::kTopic, &config_writers_);
      control_r_ = n.MakeReader<idl::RunControl>();
      sensors_r_ = n.MakeReader<idl::SensorFrame>();
      pilot_r_ = n.MakeReader<idl::PilotCommand>();
      actuators_w_ = n.MakeWriter<idl::ActuatorFrame>();
      status_w_ = n.MakeWriter<idl::NodeStatus>(TopicTraits<idl::NodeStatus>::kTopic, &status_readers_);
      break;
    case BusRole::kDriver:
      config_w_ = n.MakeWriter<idl::PlantConfig>();
      control_w_ = n.MakeWriter<idl::RunControl>();
      // No reader on the frame topics: the plant's trace blocks carry the run's frames (a third
      // reader of every frame cost ~25 % of the lockstep rate on 2 cores, docs/benchmarks.md).
      trace_r_ = n.MakeReader<idl::TraceBlock>();
      // Nor on pilot: the trace blocks carry the pilot commands too, under the same lossless
      // delivery (a slow driver's keep-last pilot reader lost commands of sweeps).
      trace_msg_ = std::make_unique<idl::TraceBlock>();
      status_r_ = n.MakeReader<idl::NodeStatus>();
      break;
  }
}

RigBus::~RigBus() { Close(); }

void RigBus::Renew() {
  Close();
  actuator_deadline_ = std::chrono::nanoseconds(0);
  Open();
}

// Per participant: a driver that vanished while this node could not hear it (a cut link) can
// stay matched for good, readers included, when no one tells the node it left (seen on the
// namespace lab: the stale driver's status reader kept the count at 1 while the new driver
// had none), so a count of matched status readers cannot tell.
bool RigBus::StatusUnheard() const {
  if (!config_r_ || !status_w_) return false;
  const auto heard_by = status_readers_.participants();
  for (const auto& p : config_writers_.participants())
    if (heard_by.count(p) == 0) return true;
  return false;
}

void RigBus::Close() {
  config_w_.reset();
  control_w_.reset();
  sensors_w_.reset();
  actuators_w_.reset();
  pilot_w_.reset();
  trace_w_.reset();
  status_w_.reset();
  config_r_.reset();
  control_r_.reset();
  sensors_r_.reset();
  deadline_r_.reset();
  actuators_r_.reset();
  pilot_r_.reset();
  trace_r_.reset();
  status_r_.reset();
  node_.reset();
  config_writers_.Clear();
  status_readers_.Clear();
}

bool RigBus::Publish(const RunConfig& c) {
  if (!config_w_) return false;
  *config_msg_ = ToIdl(c);
  config_msg_->timestamp_ns(MonotonicNs());
  return config_w_->Write(*config_msg_);
}
bool RigBus::Publish(const ControlMsg& c) {
  if (!control_w_ || !ToIdl(c, control_msg_)) return false;
  return control_w_->Write(control_msg_);
}
bool RigBus::Publish(const SensorSample& s) {
  if (!sensors_w_ || !ToIdl(s, sensor_msg_)) return false;
  return sensors_w_->Write(sensor_msg_);
}
bool RigBus::Publish(const ActuatorSample& a) {
  if (!actuators_w_ || !ToIdl(a, actuator_msg_)) return false;
  return actuators_w_->Write(actuator_msg_);
}
bool RigBus::Publish(const PilotSample& p) {
  if (!pilot_w_ || !ToIdl(p, pilot_msg_)) return false;
  return pilot_w_->Write(pilot_msg_);
}
bool RigBus::Publish(const StatusSample& s) {
  if (!status_w_ || !ToIdl(s, status_msg_)) return false;
  return status_w_->Write(status_msg_);
}

bool RigBus::FlushStatus(std::chrono::milliseconds timeout) {
  return status_w_ && status_w_->WaitAcknowledged(timeout);
}

void RigBus::BeginTrace(uint64_t run_id) {
  if (!trace_msg_) return;
  trace_msg_->run_id(run_id);
  trace_msg_->seq(0);
  trace_msg_->steps(0);
  trace_msg_->num_sensors(0);
  trace_msg_->num_actuators(0);
  trace_msg_->num_pilots(0);
  trace_msg_->last(false);
  trace_pending_ = false;
  ++traces_begun_;
}

void RigBus::TraceSteps(uint64_t steps) {
  if (trace_msg_) trace_msg_->steps(steps);
}

bool RigBus::TraceFull() const {
  const auto& b = *trace_msg_;
  return b.num_sensors() == idl::kTraceBlockFrames || b.num_actuators() == idl::kTraceBlockFrames ||
         b.num_pilots() == idl::kTraceBlockFrames;
}

bool RigBus::Trace(const SensorSample& s) {
  if (!trace_w_ || trace_pending_) return false;
  const uint32_t n = trace_msg_->num_sensors();
  if (!ToIdl(s, trace_msg_->sensors()[n])) return false;
  trace_msg_->num_sensors(n + 1);
  return TraceFull() ? WriteTrace() : true;
}

bool RigBus::Trace(const ActuatorSample& a) {
  if (!trace_w_ || trace_pending_) return false;
  const uint32_t n = trace_msg_->num_actuators();
  if (!ToIdl(a, trace_msg_->actuators()[n])) return false;
  trace_msg_->num_actuators(n + 1);
  return TraceFull() ? WriteTrace() : true;
}

bool RigBus::Trace(const PilotSample& p) {
  if (!trace_w_ || trace_pending_) return false;
  const uint32_t n = trace_msg_->num_pilots();
  if (!ToIdl(p, trace_msg_->pilots()[n])) return false;
  trace_msg_->num_pilots(n + 1);
  return TraceFull() ? WriteTrace() : true;
}

bool RigBus::RetryTrace() { return !trace_pending_ || WriteTrace(); }

bool RigBus::EndTrace() {
  if (!trace_w_) return false;
  if (trace_pending_ && !WriteTrace()) return false;  // a full block first, then the last one
  trace_msg_->last(true);
  return WriteTrace();
}

int RigBus::TraceReaders() const { return trace_w_ ? trace_w_->matched() : 0; }
uint64_t RigBus::trace_seq() const { return trace_msg_ ? trace_msg_->seq() : 0; }

bool RigBus::WriteTrace() {
  auto& b = *trace_msg_;
  b.timestamp_ns(MonotonicNs());
  if (trace_drop_.Drops(b.seq(), traces_begun_)) {
    std::fprintf(stderr, "rig-plant: fault injection: trace block %llu of run %llu dropped\n",
                 static_cast<unsigned long long>(b.seq()), static_cast<unsigned long long>(b.run_id()));
  } else if (!trace_w_->Write(b)) {
    // Keep-all history with max_blocking_time 0 (profile): a write that finds no room returns at
    // once; the block stays pending and is written again (the plant decides how long to wait).
    trace_pending_ = true;
    return false;
  }
  trace_pending_ = false;
  b.seq(b.seq() + 1);
  b.num_sensors(0);
  b.num_actuators(0);
  b.num_pilots(0);
  return true;
}

bool RigBus::Take(TraceChunk& t) {
  while (trace_r_ && trace_r_->Take(*trace_msg_)) {
    if (FromIdl(*trace_msg_, t)) return true;
  }
  return false;
}

bool RigBus::Take(RunConfig& c) {
  if (!config_r_ || !config_r_->Take(*config_msg_)) return false;
  c = FromIdl(*config_msg_);
  return true;
}
bool RigBus::Take(ControlMsg& c) {
  while (control_r_ && control_r_->Take(control_msg_)) {
    if (FromIdl(control_msg_, c)) return true;
  }
  return false;
}
bool RigBus::Take(SensorSample& s) {
  while (sensors_r_ && sensors_r_->Take(sensor_msg_)) {
    if (FromIdl(sensor_msg_, s)) return true;
  }
  return false;
}
bool RigBus::Take(ActuatorSample& a) {
  while (actuators_r_ && actuators_r_->Take(actuator_msg_)) {
    if (FromIdl(actuator_msg_, a)) return true;
  }
  return false;
}
bool RigBus::Take(PilotSample& p) {
  while (pilot_r_ && pilot_r_->Take(pilot_msg_)) {
    if (FromIdl(pilot_msg_, p)) return true;
  }
  return false;
}
bool RigBus::Take(StatusSample& s) {
  while (status_r_ && status_r_->Take(status_msg_)) {
    if (FromIdl(status_msg_, s)) return true;
  }
  return false;
}

bool RigBus::WaitSensors(std::chrono::nanoseconds t) { return sensors_r_ && sensors_r_->Wait(t); }
bool RigBus::WaitActuators(std::chrono::nanoseconds t) { return actuators_r_ && actuators_r_->Wait(t); }
bool RigBus::WaitPilot(std::chrono::nanoseconds t) { return pilot_r_ && pilot_r_->Wait(t); }
bool RigBus::WaitStatus(std::chrono::nanoseconds t) { return status_r_ && status_r_->Wait(t); }
bool RigBus::WaitCommands(std::chrono::nanoseconds t) {
  // Config and control are rare: poll both with half the timeout each.
  if (config_r_ && config_r_->Wait(t / 2)) return true;
  return control_r_ && control_r_->Wait(t / 2);
}

bool RigBus::WaitMatched(std::chrono::milliseconds timeout, const std::atomic<bool>* stop) {
  bool ok = true;
  if (sensors_w_) {  // plant: SCAS on sensors and pilot, driver on trace, a SCAS writer
    ok = ok && sensors_w_->WaitForMatched(1, timeout, stop);
    ok = ok && pilot_w_->WaitForMatched(1, timeout, stop);
    ok = ok && trace_w_->WaitForMatched(1, timeout, stop);
    ok = ok && actuators_r_->WaitForMatched(1, timeout, stop);
  }
  if (actuators_w_) {  // SCAS: the plant on actuators, a plant writer on sensors and pilot
    ok = ok && actuators_w_->WaitForMatched(1, timeout, stop);
    ok = ok && sensors_r_->WaitForMatched(1, timeout, stop);
    ok = ok && pilot_r_->WaitForMatched(1, timeout, stop);
  }
  return ok;
}

void RigBus::AssertLiveliness() {
  if (actuators_w_) actuators_w_->AssertLiveliness();
}
int RigBus::AliveActuatorWriters() const { return actuators_r_ ? actuators_r_->alive_writers() : 0; }
bool RigBus::SetActuatorDeadline(std::chrono::nanoseconds period) {
  if (actuators_r_) {
    // Plant: the requested deadline lives on a monitoring reader created for the run, never
    // on the data reader. A reader's QoS change is re-matched against its stale copy of the
    // writer's offer: at START the copy could still say "infinite" (the SCAS's new offer in
    // flight), the data reader unmatched the SCAS, and a real-time run lost its answers or
    // its liveliness (1 in ~40 alternating runs under load). The data reader requests
    // infinity, compatible with any offer; a monitor that is briefly incompatible only delays
    // the deadline count until the offer arrives (WaitDeadlineMonitor).
    deadline_r_.reset();
    actuator_deadline_ = std::chrono::nanoseconds(0);
    if (period.count() <= 0) return true;
    try {
      deadline_r_ = node_->MakeReader<idl::ActuatorFrame>([period](eprosima::fastdds::dds::DataReaderQos& q) {
        q.deadline().period = DdsDuration(period);
        q.reliability().kind = eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS;  // counts, never asks
        q.history().kind = eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS;            // never taken:
        q.history().depth = 1;                                                        // one sample held
        q.resource_limits().max_samples = 1;
        q.resource_limits().max_instances = 1;
        q.resource_limits().max_samples_per_instance = 1;
        q.resource_limits().allocated_samples = 1;
      });
    } catch (const std::exception&) {
      return false;
    }
    actuator_deadline_ = period;
    return true;
  }
  if (!actuators_w_) return false;
  // SCAS: the offered deadline on the actuator writer. DDS matches while offered <= requested:
  // the plant's data reader requests infinity, its monitor the run's deadline (>= the offer).
  if (period.count() <= 0 && actuator_deadline_.count() > 0) {
    // Fast DDS 2.9 aborts (assert in DataWriterImpl::deadline_missed: period != infinite) when
    // a finite deadline is set back to infinite while its timer is due: set_qos stores the new
    // QoS before it cancels the timer (seen in a fresh-clone CI run: rig-scas died when a
    // lockstep configuration followed a real-time run). So park the deadline far away first
    // (finite to finite is safe), let the old timer fire once and reschedule itself at the
    // parked value, then cancel it.
    actuators_w_->SetDeadline(std::chrono::seconds(1000000));
    std::this_thread::sleep_for(2 * actuator_deadline_ + std::chrono::milliseconds(20));
  }
  const bool ok = actuators_w_->SetDeadline(period);
  if (ok) actuator_deadline_ = period;
  return ok;
}
bool RigBus::WaitDeadlineMonitor(std::chrono::milliseconds timeout) {
  return deadline_r_ && deadline_r_->WaitForMatched(1, timeout);
}
int RigBus::ActuatorDeadlineMisses() const { return deadline_r_ ? deadline_r_->deadline_misses() : 0; }
std::string RigBus::ActuatorLinkSummary() const {
  std::string s;
  if (actuators_r_) {
    s = "actuators matched " + std::to_string(actuators_r_->matched()) + " alive " +
        std::to_string(actuators_r_->alive_writers()) + " incompatible-QoS " +
        std::to_string(actuators_r_->incompatible_qos());
  } else if (actuators_w_) {
    s = "actuators matched " + std::to_string(actuators_w_->matched()) + " incompatible-QoS " +
        std::to_string(actuators_w_->incompatible_qos());
  }
  s += "; deadline " + (actuator_deadline_.count() > 0 ? std::to_string(actuator_deadline_.count() / 1000) + " us"
                                                       : std::string("infinite"));
  if (deadline_r_) {
    s += " (monitor matched " + std::to_string(deadline_r_->matched()) + " incompatible-QoS " +
         std::to_string(deadline_r_->incompatible_qos()) + ")";
  }
  return s;
}

}  // namespace clearrig::rig
