#include "rig/inprocess_rig.h"

#include <stdexcept>

namespace clearrig::rig {
namespace {
NodeSettings Settings(const char* name) {
  NodeSettings s;
  s.name = name;
  return s;
}
}  // namespace

InProcessRunPort::InProcessRunPort(const std::atomic<bool>* stop) : stop_(stop != nullptr ? stop : &never_) {
  plant_ = std::make_unique<PlantNode>(Settings("inprocess-plant"), bus_.plant(), *stop_);
  scas_ = std::make_unique<ScasNode>(Settings("inprocess-scas"), bus_.scas(), *stop_);
  bus_.SetScasHook([this] { scas_->Poll(); });
}

InProcessRunPort::~InProcessRunPort() = default;

Recording InProcessRunPort::Fly(RunConfig config) {
  config.run_id = ++next_run_;
  if (config.mode != StepMode::kLockstep) throw std::invalid_argument("mode: the in-process rig flies lockstep runs only");
  ValidateRunConfig(config);
  Recording rec;
  rec.config = config;
  const uint64_t run = config.run_id;
  statuses_.clear();
  uint32_t plant_code = kFaultNone;
  std::string plant_msg;
  bool plant_ready = false, scas_ready = false, plant_done = false;
  const auto take_statuses = [&] {
    StatusSample st;
    while (bus_.Take(st)) {
      if (st.run_id != run) continue;
      statuses_.push_back(st);
      const std::string msg = NameOf(st.message);
      if (st.state == NodeState::kReady && msg == "configured") (st.kind == NodeKind::kPlant ? plant_ready : scas_ready) = true;
      if (st.kind == NodeKind::kPlant && st.state != NodeState::kRunning && msg != "configured" && msg != "ready") {
        plant_done = true;
        plant_code = st.fault_code;
        plant_msg = msg;
      }
    }
  };
  const auto fault = [&](const std::string& why) {
    rec.outcome = RunOutcome::kRigFault;
    rec.message = why.rfind("rig fault", 0) == 0 ? why : "rig fault: " + why;
    ControlMsg abort;
    abort.command = RunCommand::kAbort;
    abort.run_id = run;
    bus_.Publish(abort);
    plant_->Poll();
    scas_->Poll();
    return rec;
  };
  if (stopped()) return fault("stopped before the run");
  bus_.Publish(config);
  plant_->Poll();
  scas_->Poll();
  take_statuses();
  if (!plant_ready || !scas_ready) {
    return fault(std::string(plant_ready ? "" : "plant ") + (scas_ready ? "" : "scas ") + "not ready");
  }
  ControlMsg start;
  start.command = RunCommand::kStart;
  start.run_id = run;
  bus_.Publish(start);
  scas_->Poll();   // running
  plant_->Poll();  // flies the whole run; each frame it publishes polls the SCAS (the bus's hook)
  scas_->Poll();
  take_statuses();
  if (!plant_done) return fault("the plant did not end the run");
  TraceChunk trace;
  uint64_t traced_steps = 0;
  bool last = false;
  while (bus_.Take(trace)) {
    if (trace.run_id != run) continue;
    rec.sensors = std::move(trace.sensors);
    rec.actuators = std::move(trace.actuators);
    rec.pilots = std::move(trace.pilots);
    traced_steps = trace.steps;
    last = trace.last;
  }
  if (!last && (plant_code == kFaultNone || plant_code == kFaultDiverged)) return fault("trace incomplete: no final block");
  // The driver's rule for a run's end (rig/recording.h), the same as over Fast DDS.
  if (const std::string why = JudgeRunEnd(rec, plant_code, plant_msg, traced_steps); !why.empty()) return fault(why);
  return rec;
}

std::vector<StatusSample> InProcessRunPort::NodeStatuses(uint64_t run_id) const {
  // As the DDS driver: each node's last status (here: per kind; both nodes share the pid).
  std::vector<StatusSample> out;
  for (const NodeKind kind : {NodeKind::kPlant, NodeKind::kScas}) {
    for (auto it = statuses_.rbegin(); it != statuses_.rend(); ++it) {
      if (it->run_id == run_id && it->kind == kind) {
        out.push_back(*it);
        break;
      }
    }
  }
  return out;
}

}  // namespace clearrig::rig
