#include "clearance/cli/command.h"

namespace clearance::cli {

void RegisterRunCommands(CLI::App& /*app*/) {}

}  // namespace clearance::cli
