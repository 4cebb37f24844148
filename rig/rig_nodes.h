#pragma once
// The rig-plant and rig-scas node programs: lifecycle state machine
// (unconfigured -> ready -> running -> ready | fault) around PlantEmulator / ScasStepper on a RigBus.

#include <atomic>
#include <chrono>
#include <string>

#include "rig/loop_stats.h"
#include "rig/plant_emulator.h"
#include "rig/rig_bus.h"
#include "rig/scas_stepper.h"

namespace clearrig::rig {

/// Fault codes carried in NodeStatus.fault_code.
enum FaultCode : uint32_t {
  kFaultNone = 0,
  kFaultScasSilent = 1,  ///< no actuator answer within the step timeout / SCAS liveliness lost
  kFaultDiverged = 2,    ///< plant state diverged (a control-law failure, not a rig fault)
  kFaultBadConfig = 3,   ///< configuration rejected
  kFaultAborted = 4,     ///< run aborted by the driver
  kFaultPilotMissing = 5,///< SCAS: pilot command of a frame never arrived
  kFaultTraceLost = 6,   ///< plant: a trace block found no room (driver too slow or gone)
  kFaultLoopStall = 7,   ///< plant, real time: the loop woke more than 100 ms late
};

/// Options shared by both nodes. Plain struct.
struct NodeOptions {
  DdsNodeOptions dds;                     ///< domain, profile
  std::string name;                       ///< node name in status ("rig-plant", "rig-scas")
  bool realtime_priority = false;         ///< try SCHED_FIFO + mlockall (when permitted)
  std::chrono::milliseconds step_timeout{3000};  ///< lockstep: longest wait for an answer
  std::chrono::milliseconds status_period{200};  ///< status publication period
  double idle_exit_s = 0.0;               ///< exit after this long without a config (0 = never)
};

/// Runs the plant node until SHUTDOWN, `stop` or the idle timeout. Returns the process exit code.
int RunPlantNode(const NodeOptions& options, const std::atomic<bool>& stop);
/// Runs the SCAS node until SHUTDOWN, `stop` or the idle timeout. Returns the process exit code.
int RunScasNode(const NodeOptions& options, const std::atomic<bool>& stop);

/// Tries SCHED_FIFO (priority 50) and mlockall; writes what it got to stderr. Returns true
/// when both succeeded.
bool TryRealtimePriority();

}  // namespace clearrig::rig
