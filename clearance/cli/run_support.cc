#include "clearance/cli/run_support.h"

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
  if (spec.rig.security_required && clearrig::rig::SecurityDirFromEnvironment().empty() && spec.rig.node)
    throw spec.rig.node->Get("security").Error(
        "security: required, but no DDS-Security directory was given (--security DIR or CLEARRIG_SECURITY_DIR; "
        "deploy/security/make-pki.sh makes one)");
  clearrig::rig::RigStartOptions o;
  o.profile_path = a.dds_profile;
  o.domain = a.domain;
  o.stop = stop;
  auto rig = std::make_shared<clearrig::rig::CampaignRig>(spec, spec.rig, o);
  RigSession s;
  s.flier = std::shared_ptr<PointFlier>(rig, &rig->flier());
  s.handle = rig;
  return s;
}

}  // namespace clearance::cli
