// `clearance self-check`: is the DDS profile usable on this machine (loopback write/read), and
// with --peers: which rig nodes does this host discover, where, and do their endpoints match?
#include <iostream>
#include <sstream>

#include "clearance/cli/command.h"
#include "rig/dds_peers.h"
#include "rig/dds_security.h"
#include "rig/dds_self_check.h"
#include "rig/lab_network.h"

namespace clearance::cli {

namespace {
struct SelfCheckArgs {
  clearrig::rig::DdsNodeOptions dds;
  bool peers = false;
  double wait_s = 3.0;
  bool json = false;
  std::string expect;  // roles that must be found, "plant,scas"
  std::string discovery_server, lab_peers, lab_interface;
  std::string security_dir;
};

int RunPeers(const SelfCheckArgs& a) {
  std::vector<std::string> roles;
  std::stringstream ss(a.expect);
  for (std::string r; std::getline(ss, r, ',');) {
    if (r.empty()) continue;
    if (r != "plant" && r != "scas" && r != "driver") {
      std::cerr << "clearance self-check: --expect: unknown role '" << r << "' (plant, scas, driver)\n";
      return kExitBadInput;
    }
    roles.push_back(r);
  }
  const auto report = clearrig::rig::DiscoverPeers(a.dds, std::chrono::milliseconds(static_cast<long>(a.wait_s * 1000)));
  if (a.json) {
    std::cout << clearrig::rig::PeerReportJson(report) << std::endl;
  } else {
    clearrig::rig::PrintPeerReport(report, std::cout);
  }
  bool ok = report.Mismatches() == 0;
  for (const auto& r : roles) {
    if (!report.Has(r)) {
      std::cerr << "clearance self-check: no " << r << " node discovered within " << a.wait_s << " s\n";
      ok = false;
    }
  }
  if (report.Mismatches() > 0) std::cerr << "clearance self-check: " << report.Mismatches() << " endpoint(s) cannot match this profile\n";
  return ok ? kExitOk : kExitFailure;
}
}  // namespace

void RegisterSelfCheckCommand(CLI::App& app) {
  AddCommand(app, "self-check",
             "DDS self-check: one participant writes and reads a sample; --peers: list the rig nodes discovered",
             [](CLI::App* cmd) {
               auto a = std::make_shared<SelfCheckArgs>();
               cmd->add_option("--domain", a->dds.domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
               cmd->add_option("--dds-profile", a->dds.profile_path, "Fast DDS XML profile (default: the loopback profile)");
               cmd->add_flag("--peers", a->peers,
                             "listen on the domain and list every participant discovered: role, host, locators, and "
                             "whether each clearrig/ endpoint matches this profile's QoS and type");
               cmd->add_option("--wait", a->wait_s, "--peers: seconds to listen")->check(CLI::Range(0.2, 120.0))->capture_default_str();
               cmd->add_flag("--json", a->json, "--peers: one JSON document on stdout");
               cmd->add_option("--expect", a->expect, "--peers: roles that must be discovered, e.g. plant,scas (else exit 1)");
               cmd->add_option("--discovery-server", a->discovery_server,
                               "lab: Fast DDS discovery servers IP:PORT[;IP:PORT] (else $CLEARRIG_DISCOVERY_SERVER)");
               cmd->add_option("--lab-peers", a->lab_peers, "lab: static discovery, the other hosts' IP[,IP] (else $CLEARRIG_LAB_PEERS)");
               cmd->add_option("--lab-interface", a->lab_interface, "lab: this host's lab address (else $CLEARRIG_LAB_INTERFACE)");
               cmd->add_option("--security", a->security_dir,
                               "DDS-Security directory (deploy/security/make-pki.sh; else $CLEARRIG_SECURITY_DIR)");
               return [a] {
                 try {
                   clearrig::rig::ExportLabNetwork(a->discovery_server, a->lab_peers, a->lab_interface);
                   clearrig::rig::ExportSecurityDir(a->security_dir);
                   (void)clearrig::rig::LabNetworkFromEnvironment();  // a bad value: exit 2 naming it
                 } catch (const std::invalid_argument& e) {
                   std::cerr << "clearance self-check: " << e.what() << "\n";
                   return kExitBadInput;
                 }
                 a->dds.name = "clearance-self-check";
                 if (a->peers) return RunPeers(*a);
                 const bool ok = clearrig::rig::DdsSelfCheck(std::cout, a->dds);
                 std::cout << (ok ? "dds self-check: ok" : "dds self-check: FAILED") << std::endl;
                 return ok ? kExitOk : kExitFailure;
               };
             });
}

}  // namespace clearance::cli
