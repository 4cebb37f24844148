// `clearance conformance`: the SCAS conformance kit (rig/conformance.h, docs/conformance.md).
// Flies the standard conformance campaign against the SCAS attached to a rig domain -- with a
// plant this command starts, or one already there -- and reports every broken ICD rule.
#include <atomic>
#include <csignal>
#include <fstream>
#include <iostream>
#include <memory>

#include "clearance/cli/command.h"
#include "clearance/util/error.h"
#include "rig/conformance.h"

#ifndef CLEARRIG_SOURCE_DIR
#define CLEARRIG_SOURCE_DIR "."
#endif

namespace clearance::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnConformanceSignal(int) { g_stop.store(true); }

struct ConformanceArgs {
  std::string campaign = std::string(CLEARRIG_SOURCE_DIR) + "/deploy/campaigns/scas-conformance.yaml";
  clearrig::rig::DdsNodeOptions dds;
  std::string junit;
  double tolerance = 0.0;
  double trace_tolerance = 0.0;
  double integrator_tolerance = 0.0;
  std::string plant = "local";
  std::string scas = "attached";
};

int Run(ConformanceArgs a) {
  if (a.scas == "reference" && a.plant != "local") throw InputError("--scas reference needs --plant local (the kit starts both)");
  const CampaignSpec spec = LoadCampaign(a.campaign);
  g_stop = false;
  std::signal(SIGINT, OnConformanceSignal);
  std::signal(SIGTERM, OnConformanceSignal);
  std::unique_ptr<clearrig::rig::LocalRig> local;  // the kit's plant (and the reference SCAS, for the self-test)
  if (a.plant == "local") {
    clearrig::rig::LocalRigOptions lo;
    lo.plant_exe = clearrig::rig::DefaultNodeExe("rig-plant");
    lo.scas_exe = clearrig::rig::DefaultNodeExe("rig-scas");
    lo.dds = a.dds;
    lo.start_scas = a.scas == "reference";
    local = std::make_unique<clearrig::rig::LocalRig>(lo);
  }
  clearrig::rig::ConformanceOptions o;
  o.dds = a.dds;
  o.tolerance = a.tolerance;
  o.trace_tolerance = a.trace_tolerance;
  o.integrator_tolerance = a.integrator_tolerance;
  o.stop = &g_stop;
  o.on_case = [](const clearrig::rig::CaseResult& c) {
    std::cerr << "conformance: " << (c.passed() ? "pass " : (c.undetermined() ? "UNDET " : "FAIL ")) << c.name << " (" << c.seconds << " s)\n";
  };
  const clearrig::rig::ConformanceReport report = clearrig::rig::RunConformance(spec, o);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  clearrig::rig::PrintConformanceReport(report, std::cout);
  if (!a.junit.empty()) {
    std::ofstream f(a.junit);
    f << clearrig::rig::ConformanceJUnit(report);
    if (!f) {
      std::cerr << "clearance conformance: cannot write --junit " << a.junit << "\n";
      return kExitFailure;
    }
  }
  if (g_stop) {
    std::cerr << "clearance conformance: interrupted\n";
    return kExitFailure;
  }
  return report.passed() ? kExitOk : kExitFailure;
}

}  // namespace

void RegisterConformanceCommand(CLI::App& app) {
  AddCommand(app, "conformance",
             "SCAS conformance kit: fly the standard conformance campaign against the SCAS on a rig domain and "
             "check every answer against the ICD's numbered rules (docs/conformance.md)",
             [](CLI::App* cmd) {
               auto a = std::make_shared<ConformanceArgs>();
               cmd->add_option("--domain", a->dds.domain, "DDS domain of the SCAS under test")->check(CLI::Range(0, 232))->capture_default_str();
               cmd->add_option("--dds-profile", a->dds.profile_path, "Fast DDS XML profile (default: the loopback profile)");
               cmd->add_option("--campaign", a->campaign, "conformance campaign")->capture_default_str();
               cmd->add_option("--junit", a->junit, "write a JUnit XML report (one testcase per case)");
               cmd->add_option("--tolerance", a->tolerance,
                               "law rules and closed-loop commands: the largest |command - rule| accepted, % of authority; 0: bit-identical to the reference law")
                   ->check(CLI::Range(0.0, 1e6))->capture_default_str();
               cmd->add_option("--integrator-tolerance", a->integrator_tolerance,
                               "law rules: the largest |integrator - rule| (rad s) and |e_theta - rule| (rad) accepted; 0: bit-identical "
                               "(own gain tables do not change the integration: keep it small)")
                   ->check(CLI::Range(0.0, 1e6))->capture_default_str();
               cmd->add_option("--trace-tolerance", a->trace_tolerance,
                               "closed loop (plant state, sensors, integrator) and criterion margins against the reference SCAS: |a - b| <= T max(1, |a|, |b|); 0: bit-identical")
                   ->check(CLI::Range(0.0, 1e6))->capture_default_str();
               cmd->add_option("--plant", a->plant, "local: start rig-plant on the domain; attached: a plant is already there")
                   ->check(CLI::IsMember({"local", "attached"}))->capture_default_str();
               cmd->add_option("--scas", a->scas, "attached: the SCAS under test is already on the domain; reference: start rig-scas (the kit's self-test)")
                   ->check(CLI::IsMember({"attached", "reference"}))->capture_default_str();
               return [a] {
                 try {
                   return Run(*a);
                 } catch (const InputError& e) {
                   std::cerr << "clearance conformance: " << e.what() << "\n";
                   return kExitBadInput;
                 } catch (const std::exception& e) {
                   std::cerr << "clearance conformance: " << e.what() << "\n";
                   return kExitFailure;
                 }
               };
             });
}

}  // namespace clearance::cli
