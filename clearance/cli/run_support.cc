#include "clearance/cli/run_support.h"

#include <exception>
#include <future>

#include "rig/dds_security.h"
#include "rig/rig_flier.h"

namespace clearance::cli {

void AddCommonRunOptions(CLI::App* cmd, RunArgs* a) {
  cmd->add_option("--db", a->db, "SQLite database path")->capture_default_str();
  cmd->add_option("--jobs,-j", a->jobs, "Worker threads (0 = all cores); results do not depend on it")
      ->check(CLI::Range(0, 1024))->capture_default_str();
  cmd->add_flag("--resume", a->resume, "Continue the newest interrupted run of the same campaign text");
  cmd->add_flag("--json", a->json, "Print a machine-readable summary on stdout at the end");
  cmd->add_flag("--quiet,-q", a->quiet, "No progress output");
  cmd->add_option("--junit", a->junit, "Write a JUnit XML report to this file");
  cmd->add_option("--dds-profile", a->dds_profile, "Fast DDS XML profile for the rig (default: loopback profile)");
  cmd->add_option("--domain", a->domain, "DDS domain of the rig")->check(CLI::Range(0, 232));
  cmd->add_option("--security", a->security,
                  "DDS-Security for the rig: the directory of deploy/security/make-pki.sh (else $CLEARRIG_SECURITY_DIR)");
}

RigSession StartRigIfNeeded(const CampaignSpec& spec, const std::vector<MethodPtr>& methods, const RunArgs& a,
                            const std::atomic<bool>* stop) {
  // The rig section was validated with the campaign, whether or not a stage flies.
  bool needed = false;
  for (const auto& m : methods) needed = needed || m->needs_rig();
  if (!needed) return {};
  clearrig::rig::ExportSecurityDir(a.security);  // the driver and the nodes it starts inherit it
  const RigSection& rig = spec.rig;
  const bool several = !rig.stations.empty();
  if (several && a.domain >= 0)
    throw InputError("--domain: the campaign's rig has stations, each with its own domain (" + rig.node->file() +
                     ", rig.stations); drop --domain");
  const std::size_t n = several ? rig.stations.size() : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const bool secured = (several && !rig.stations[i].security.empty()) || !clearrig::rig::SecurityDirFromEnvironment().empty();
    const RigMode mode = several ? rig.ForStation(i).mode : rig.mode;
    if (rig.security_required && !secured && mode != RigMode::kInProcess && rig.node)
      throw rig.node->Get("security").Error(
          std::string("security: required, but no DDS-Security directory was given") +
          (several ? " for station '" + rig.stations[i].name + "'" : "") +
          " (--security DIR, CLEARRIG_SECURITY_DIR" + (several ? " or the station's security:" : "") +
          "; deploy/security/make-pki.sh makes one)");
  }
  // Every station starts at once (each waits for its own nodes); one that does not come up is
  // down, not an error, when there are several (the stage waits for it).
  std::vector<std::future<std::shared_ptr<clearrig::rig::CampaignRig>>> starting;
  for (std::size_t i = 0; i < n; ++i) {
    clearrig::rig::RigStartOptions o;
    o.profile_path = several && !rig.stations[i].profile.empty() ? rig.stations[i].profile : a.dds_profile;
    o.domain = several ? -1 : a.domain;
    o.stop = stop;
    if (several) o.security_dir = rig.stations[i].security;
    o.may_start_down = several;
    RigSection settings = several ? rig.ForStation(i) : rig;
    starting.push_back(std::async(std::launch::async, [&spec, settings, o] {
      return std::make_shared<clearrig::rig::CampaignRig>(spec, settings, o);
    }));
  }
  auto rigs = std::make_shared<std::vector<std::shared_ptr<clearrig::rig::CampaignRig>>>();
  std::exception_ptr error;
  for (auto& f : starting) {  // every start is awaited, also after one failed
    try {
      rigs->push_back(f.get());
    } catch (...) {
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
  RigSession s;
  for (std::size_t i = 0; i < n; ++i)
    s.stations.push_back(RigStation{several ? rig.stations[i].name : kSingleStationName, &(*rigs)[i]->flier()});
  s.handle = rigs;
  return s;
}

}  // namespace clearance::cli
