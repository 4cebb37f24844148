#include "clearance/cli/command.h"

namespace clearance::cli {

void RegisterModelCommands(CLI::App& /*app*/) {}

}  // namespace clearance::cli
