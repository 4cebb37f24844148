#include "clearance/cli/command.h"

namespace clearance::cli {

void RegisterSelfCheckCommand(CLI::App& /*app*/) {}

}  // namespace clearance::cli
