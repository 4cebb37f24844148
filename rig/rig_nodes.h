#pragma once
// The rig-plant and rig-scas node programs over Fast DDS: the node loops (rig/plant_node.h,
// rig/scas_node.h) on a RigBus, one per process.

#include <atomic>

#include "rig/node_lifecycle.h"
#include "rig/rig_bus.h"

namespace clearrig::rig {

/// Options of a node process: its loop's settings, its DDS participant, its scheduling.
struct NodeOptions : NodeSettings {
  DdsNodeOptions dds;                     ///< domain, profile
  bool realtime_priority = false;         ///< try SCHED_FIFO + mlockall (when permitted)
  TraceDropInjection trace_drop;          ///< plant: fault injection (--inject-trace-drop)
};

/// Runs the plant node until SHUTDOWN, `stop` or the idle timeout. Returns the process exit code.
int RunPlantNode(const NodeOptions& options, const std::atomic<bool>& stop);
/// Runs the SCAS node until SHUTDOWN, `stop` or the idle timeout. Returns the process exit code.
int RunScasNode(const NodeOptions& options, const std::atomic<bool>& stop);

/// Tries SCHED_FIFO (priority 50) and mlockall; writes what it got to stderr. Returns true
/// when both succeeded.
bool TryRealtimePriority();

}  // namespace clearrig::rig
