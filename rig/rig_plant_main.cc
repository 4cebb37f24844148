// rig-plant: the plant emulator node (see docs/icd.md).
#include "rig/node_main.h"

int main(int argc, char** argv) {
  return clearrig::rig::NodeMain(argc, argv, "rig-plant",
                                 "ClearRig plant emulator: integrates the configured plant in lockstep or real time",
                                 clearrig::rig::RunPlantNode);
}
