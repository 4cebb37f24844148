// `clearance self-check`: is the loopback DDS profile usable on this machine?
#include <iostream>

#include "clearance/cli/command.h"
#include "rig/dds_self_check.h"

namespace clearance::cli {

void RegisterSelfCheckCommand(CLI::App& app) {
  AddCommand(app, "self-check", "DDS self-check: one participant on the loopback profile writes and reads a sample",
             [](CLI::App* cmd) {
               auto opt = std::make_shared<clearrig::rig::DdsNodeOptions>();
               cmd->add_option("--domain", opt->domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
               cmd->add_option("--dds-profile", opt->profile_path, "Fast DDS XML profile (default: the loopback profile)");
               return [opt] {
                 const bool ok = clearrig::rig::DdsSelfCheck(std::cout, *opt);
                 std::cout << (ok ? "dds self-check: ok" : "dds self-check: FAILED") << std::endl;
                 return ok ? kExitOk : kExitFailure;
               };
             });
}

}  // namespace clearance::cli
