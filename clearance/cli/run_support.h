#pragma once
// Shared pieces of `clearance run`, `clearance demo` and `clearance serve`.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "clearance/campaign/campaign.h"
#include "clearance/runner/hil.h"
#include "clearance/runner/method.h"
#include "clearance/runner/runner.h"

namespace clearance::cli {

/// Default database path (documented in docs/cli.md).
inline constexpr const char* kDefaultDb = "clearance.db";

/// Options of `clearance run`.
struct RunArgs {
  std::string campaign;          ///< campaign file
  std::string db = kDefaultDb;   ///< SQLite database path
  int jobs = 0;                  ///< worker threads, 0 = all cores
  bool resume = false;           ///< continue an interrupted run of the same campaign
  bool json = false;             ///< print a JSON summary on stdout
  bool quiet = false;            ///< no progress output
  bool serve = false;            ///< serve the dashboard while running
  std::string listen = "127.0.0.1:8080";  ///< --serve address
  std::string junit;             ///< JUnit XML report path ("" = none)
  std::string dds_profile;       ///< DDS profile file for the rig ("" = default loopback)
  int domain = -1;               ///< DDS domain for the rig (-1 = campaign/default)
  std::string shard;             ///< --shard I/N or slurm ("" = the whole campaign)
  std::string security;          ///< DDS-Security directory of the rig ("" = $CLEARRIG_SECURITY_DIR)
};

/// Adds --db, --jobs, --resume, --json, --quiet, --serve, --listen, --junit, --dds-profile, --domain.
void AddCommonRunOptions(CLI::App* cmd, RunArgs* a);

/// A rig started (or attached) for the campaign's hil stages; stops it when destroyed.
struct RigSession {
  std::vector<RigStation> stations;  ///< the rig stations (rig.stations, or the one rig); empty when no stage flies
  std::shared_ptr<void> handle;      ///< owns the rig processes / participants
};

/// Starts the local rig (or attaches to one) when a method needs_rig(); empty otherwise.
/// `stop` (SIGTERM) interrupts the wait for the nodes and every run.
RigSession StartRigIfNeeded(const CampaignSpec& spec, const std::vector<MethodPtr>& methods, const RunArgs& a,
                            const std::atomic<bool>* stop = nullptr);

/// The machine-readable run summary printed by --json.
nlohmann::json RunSummaryJson(const CampaignSpec& spec, const RunResult& r, const std::string& db_path);

/// Runs a campaign as `clearance run` does; returns the exit code.
int RunCampaignCommand(const RunArgs& a);

}  // namespace clearance::cli
