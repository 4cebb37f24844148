#pragma once
// A DDS self-check the `clearance` CLI can run: is the loopback profile usable here?

#include <ostream>

#include "rig/dds_node.h"

namespace clearrig::rig {

/// Creates a participant from the project's profile, writes one sample on the loopback topic
/// clearrig/selfcheck and reads it back, and prints the profile path and every locator the
/// writer sends to and the reader listens on to `log`. Returns true when the sample came back
/// within 5 s and every locator is shared memory or 127.0.0.1. Never throws (errors are logged).
bool DdsSelfCheck(std::ostream& log, const DdsNodeOptions& options = {});

}  // namespace clearrig::rig
