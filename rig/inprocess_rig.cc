#include "rig/inprocess_rig.h"

#include <stdexcept>

namespace clearrig::rig {

Recording InProcessRunPort::Fly(RunConfig config) {
  config.run_id = ++next_run_;
  if (config.mode != StepMode::kLockstep) throw std::invalid_argument("mode: the in-process rig flies lockstep runs only");
  if (stopped()) {
    Recording rec;
    rec.config = std::move(config);
    rec.outcome = RunOutcome::kRigFault;
    rec.message = "rig fault: stopped before the run";
    return rec;
  }
  return SimulateOffline(config);  // PlantEmulator + ScasStepper in lockstep (rig/recording.h)
}

}  // namespace clearrig::rig
