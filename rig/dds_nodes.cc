// rig-plant and rig-scas over Fast DDS: each node loop on its process's RigBus.
#include <sys/mman.h>
#include <sched.h>

#include <cstdio>
#include <memory>

#include "rig/plant_node.h"
#include "rig/rig_nodes.h"
#include "rig/scas_node.h"

namespace clearrig::rig {

bool TryRealtimePriority() {
  sched_param sp{};
  sp.sched_priority = 50;
  const bool fifo = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
  const bool locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  std::fprintf(stderr, "realtime: SCHED_FIFO %s, mlockall %s\n", fifo ? "on" : "not permitted",
               locked ? "on" : "not permitted");
  return fifo && locked;
}

int RunPlantNode(const NodeOptions& options, const std::atomic<bool>& stop) {
  if (options.realtime_priority) TryRealtimePriority();
  RigBus bus(options.dds, BusRole::kPlant);
  bus.InjectTraceDrop(options.trace_drop);
  PlantNode node(options, bus, stop);
  return node.Run();
}

int RunScasNode(const NodeOptions& options, const std::atomic<bool>& stop) {
  if (options.realtime_priority) TryRealtimePriority();
  RigBus bus(options.dds, BusRole::kScas);
  auto node = std::make_unique<ScasNode>(options, bus, stop);  // ~100 kB of pilot slots: not on the stack
  return node->Run();
}

}  // namespace clearrig::rig
