// rig-scas: the reference SCAS node running the core's discrete law (see docs/icd.md).
#include "rig/node_main.h"

int main(int argc, char** argv) {
  return clearrig::rig::NodeMain(argc, argv, "rig-scas",
                                 "ClearRig reference SCAS: the core's discrete PI + rate law on sensor frames",
                                 clearrig::rig::RunScasNode);
}
