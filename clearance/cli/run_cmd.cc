// `clearance run`: parse and validate a campaign, run its stages into the SQLite store.
#include <atomic>
#include <cstdlib>
#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "clearance/campaign/campaign.h"
#include "clearance/cli/command.h"
#include "clearance/cli/junit.h"
#include "clearance/cli/progress.h"
#include "clearance/cli/run_support.h"
#include "clearance/runner/runner.h"
#include "clearance/util/log.h"
#include "clearance/util/parallel.h"
#include "db/sqlite_store.h"
#include "web/server.h"

namespace clearance::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

}  // namespace

nlohmann::json RunSummaryJson(const CampaignSpec& spec, const RunResult& r, const std::string& db_path) {
  nlohmann::json j;
  j["campaign"] = spec.name;
  j["campaign_id"] = r.campaign_id;
  j["hash"] = spec.hash;
  j["db"] = db_path;
  j["status"] = ToString(r.status);
  j["resumed"] = r.resumed;
  j["skipped"] = r.skipped;  // shard runs: stages another shard or the merge runs
  j["stages"] = nlohmann::json::array();
  for (const auto& s : r.stages) {
    nlohmann::json st;
    st["name"] = s.name;
    st["method"] = ToString(s.kind);
    st["stage_id"] = s.stage_id;
    st["status"] = ToString(s.status);
    st["evaluations"] = s.evaluations;
    st["summary"] = nlohmann::json::parse(s.summary_json);
    st["worst_cases"] = s.worst_cases.size();
    j["stages"].push_back(st);
  }
  return j;
}

int RunCampaignCommand(const RunArgs& a) {
  const ShardSpec shard = a.shard.empty() ? ShardSpec{} : ParseShard(a.shard, [](const char* n) { return std::getenv(n); });
  const CampaignSpec spec = LoadCampaign(a.campaign);
  const std::vector<MethodPtr> methods = BuildMethods(spec);  // validates every stage first
  g_stop = false;
  std::signal(SIGINT, OnSignal);  // before the rig starts: SIGTERM interrupts its waits too
  std::signal(SIGTERM, OnSignal);
  // A shard never flies: hil stages run after the merge (docs/cluster.md).
  RigSession rig = shard.active() ? RigSession{} : StartRigIfNeeded(spec, methods, a, &g_stop);
  clearrig::db::SqliteStore store(a.db);
  ProgressPrinter printer(a.quiet || log::Threshold().load() > log::Level::kInfo);
  RunOptions opt;
  opt.jobs = a.jobs > 0 ? a.jobs : HardwareJobs();
  opt.resume = a.resume;
  opt.shard = shard;
  opt.stop = &g_stop;
  StageClock clock;
  opt.progress = clock.Wrap([&](const std::string& st, std::int64_t d, std::int64_t t) { printer.Update(st, d, t); });
  std::unique_ptr<clearrig::web::Server> server;
  if (a.serve) {  // the dashboard shows the campaign live (WAL readers) while it runs
    clearrig::web::ServerOptions so;
    so.listen = a.listen;
    so.db_path = a.db;
    server = std::make_unique<clearrig::web::Server>(so);
    server->Start();
    log::Info("serving " + server->url() + " while the campaign runs");
  }
  opt.stations = rig.stations;
  const RunResult r = RunCampaign(spec, methods, store, opt);
  printer.Finish();
  if (!a.junit.empty()) {
    WriteJUnit(a.junit, spec, r, clock.Finish(r), a.db);
    log::Info("JUnit report written to " + a.junit);
  }
  if (a.json) std::cout << RunSummaryJson(spec, r, a.db).dump(2) << std::endl;
  log::Info("campaign '" + spec.name + "' " + ToString(r.status) + ": id " + std::to_string(r.campaign_id) + " in " + a.db);
  if (server && !g_stop.load()) {  // the dashboard keeps showing the final results until Ctrl-C
    log::Info("campaign finished; still serving " + server->url() + " (Ctrl-C to stop)");
    while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    server->Stop();
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (r.status == CampaignStatus::kInterrupted) return kExitFailure;
  return kExitOk;
}

void RegisterRunCommands(CLI::App& app) {
  AddCommand(app, "run", "Run a campaign file and store every verdict in SQLite", [](CLI::App* cmd) {
    auto a = std::make_shared<RunArgs>();
    cmd->add_option("campaign", a->campaign, "Campaign file (YAML, see docs/campaign.md)")->required();
    AddCommonRunOptions(cmd, a.get());
    cmd->add_flag("--serve", a->serve, "Serve the dashboard while the campaign runs, then until Ctrl-C");
    cmd->add_option("--listen", a->listen, "HOST:PORT for --serve")->capture_default_str();
    cmd->add_option("--shard", a->shard,
                    "Run shard I of N of the campaign (I/N, 0 <= I < N), or 'slurm' for the task of a Slurm job "
                    "array; merge the shard databases with clearance merge (docs/cluster.md)");
    return [a] { return RunCampaignCommand(*a); };
  });
}

}  // namespace clearance::cli
