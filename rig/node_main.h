#pragma once
// Shared command line of rig-plant and rig-scas.

#include <atomic>

#include "rig/rig_nodes.h"

namespace clearrig::rig {

/// Parses the node command line (CLI11) and runs `run` with SIGINT/SIGTERM stopping it.
/// Exit codes: 0 success, 2 bad input, 1 failure.
int NodeMain(int argc, char** argv, const char* name, const char* description,
             int (*run)(const NodeOptions&, const std::atomic<bool>&));

}  // namespace clearrig::rig
