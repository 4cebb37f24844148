// `clearance merge OUT.db SHARD.db...`: joins the databases of a sharded campaign (`clearance run
// --shard I/N`, docs/cluster.md) into the database a single run of the campaign writes: the same
// samples, boxes, estimates and mu points, and every summary recomputed by the stage's own
// Method::Summarize (the code a resumed single run uses).
#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <tuple>

#include <nlohmann/json.hpp>

#include "clearance/campaign/campaign.h"
#include "clearance/cli/command.h"
#include "clearance/runner/runner.h"
#include "clearance/util/error.h"
#include "clearance/util/log.h"
#include "db/rows.h"
#include "db/schema.h"
#include "db/sqlite_store.h"

namespace clearance::cli {
namespace {

namespace fs = std::filesystem;
using clearrig::db::Connection;
using clearrig::db::Statement;

// One stage row of a shard database.
struct ShardStage {
  std::int64_t id = 0;
  std::string name, status, shard_part;
};

// One shard database, opened read-only.
struct Shard {
  std::string path;
  std::unique_ptr<Connection> conn;
  std::int64_t campaign_id = 0;
  std::string text_hash, text, source_path;
  int index = 0, count = 0;
  std::map<int, ShardStage> stages;  // by stage index
};

InputError FileError(const std::string& path, const std::string& message) {
  return InputError(path, 0, 0, "", message);
}

Shard OpenShard(const std::string& path) {
  if (!fs::is_regular_file(path)) throw FileError(path, "no such shard database");
  Shard s;
  s.path = path;
  try {
    s.conn = std::make_unique<Connection>(path, /*read_only=*/true);
    clearrig::db::RequireCurrentSchema(*s.conn);
  } catch (const std::exception& e) {
    throw FileError(path, std::string("not a readable ClearRig shard database: ") + e.what());
  }
  Statement& c = s.conn->Use(
      "SELECT id, text_hash, text, source_path, shard_index, shard_count FROM campaigns "
      "WHERE shard_count > 0 ORDER BY id DESC LIMIT 1");
  if (!c.Step()) {
    c.Reset();
    throw FileError(path, "holds no shard run (write shards with clearance run FILE --shard I/N --db FILE)");
  }
  s.campaign_id = c.Int(0);
  s.text_hash = c.Text(1);
  s.text = c.Text(2);
  s.source_path = c.Text(3);
  s.index = static_cast<int>(c.Int(4));
  s.count = static_cast<int>(c.Int(5));
  c.Reset();
  Statement& st = s.conn->Use(
      "SELECT idx, id, name, status, shard_part FROM stages WHERE campaign_id = ?1");
  st.Bind(1, s.campaign_id);
  while (st.Step()) {
    ShardStage g;
    g.id = st.Int(1);
    g.name = st.Text(2);
    g.status = st.Text(3);
    g.shard_part = st.Text(4);
    s.stages[static_cast<int>(st.Int(0))] = g;
  }
  st.Reset();
  return s;
}

// Refuses shards that do not make one whole campaign (exit 2, naming the file).
void CheckShards(const std::vector<Shard>& shards, const CampaignSpec& spec, const std::vector<StageShardPlan>& plan) {
  const Shard& first = shards.front();
  std::map<int, const Shard*> by_index;
  for (const Shard& s : shards) {
    if (s.text_hash != first.text_hash)
      throw FileError(s.path, "is a shard of another campaign text (hash " + s.text_hash.substr(0, 12) + ") than " +
                                  first.path + " (hash " + first.text_hash.substr(0, 12) + ")");
    if (s.count != first.count)
      throw FileError(s.path, "is shard " + std::to_string(s.index) + "/" + std::to_string(s.count) + ", but " +
                                  first.path + " is one of " + std::to_string(first.count) + " shards");
    if (auto [it, fresh] = by_index.emplace(s.index, &s); !fresh)
      throw FileError(s.path, "duplicates shard " + std::to_string(s.index) + "/" + std::to_string(s.count) + " of " +
                                  it->second->path);
  }
  for (int i = 0; i < first.count; ++i)
    if (!by_index.count(i))
      throw FileError(first.path, "shard " + std::to_string(i) + "/" + std::to_string(first.count) +
                                      " is missing (give all " + std::to_string(first.count) + " shard databases)");
  for (const Shard& s : shards) {
    const std::string resume = "; finish it: clearance run FILE --shard " + std::to_string(s.index) + "/" +
                               std::to_string(s.count) + " --db " + s.path + " --resume";
    for (std::size_t k = 0; k < plan.size(); ++k) {
      const bool expected = plan[k].RunsIn(ShardSpec{s.index, s.count});
      const auto it = s.stages.find(static_cast<int>(k));
      if (!expected) {
        if (it != s.stages.end())
          throw FileError(s.path, "holds stage '" + it->second.name + "', which is not this shard's work");
        continue;
      }
      if (it == s.stages.end())
        throw FileError(s.path, "is incomplete: stage '" + spec.stages[k].name + "' was not run" + resume);
      if (it->second.status != "completed")
        throw FileError(s.path, "is incomplete: stage '" + spec.stages[k].name + "' is " + it->second.status + resume);
      const std::string part = plan[k].role == ShardRole::kSplit ? "split" : "whole";
      if (it->second.shard_part != part)
        throw FileError(s.path, "stage '" + spec.stages[k].name + "' is stored as part '" + it->second.shard_part +
                                    "', expected '" + part + "' (written by another ClearRig version?)");
    }
  }
}

// Copies the shards' results of stage `k` into stored stage `stage_id` of the merged store.
class Importer {
 public:
  Importer(std::vector<Shard>& shards, const std::vector<MethodPtr>& methods, const std::vector<StageShardPlan>& plan,
           clearrig::db::SqliteStore& out)
      : shards_(shards), methods_(methods), plan_(plan), out_(out) {}

  void operator()(int k, std::int64_t stage_id) {
    const bool split = plan_[static_cast<std::size_t>(k)].role == ShardRole::kSplit;
    std::map<std::tuple<std::string, std::string, double>, ProbabilityRecord> sums;  // split: summed counts
    std::vector<std::string> summaries;
    std::int64_t evaluations = 0;
    CriteriaPass flags;
    for (Shard& s : shards_) {  // in shard order: a split stage's mu points and summaries concatenate
      const auto it = s.stages.find(k);
      if (it == s.stages.end()) continue;
      const ShardStage& g = it->second;
      Connection& c = *s.conn;
      clearrig::db::ReadTransaction tx(c);
      out_.ImportSampleChunks(stage_id, c, g.id);  // the chunk rows as stored, no decoding
      out_.WriteBoxes(stage_id, clearrig::db::ReadBoxes(c, g.id));
      std::vector<MuPointRecord> mu;
      for (const auto& m : clearrig::db::ReadMuPoints(c, g.id)) mu.push_back({m.design_point, m.curve, m.frequency_rad_s, m.upper, m.lower});
      if (!mu.empty()) out_.WriteMu(stage_id, mu);
      if (split) {
        for (const ProbabilityRecord& p : clearrig::db::ReadProbabilities(c, g.id)) {
          auto [pos, fresh] = sums.emplace(std::make_tuple(p.candidate, p.criterion, p.rho), p);
          if (!fresh) {
            pos->second.n += p.n;
            pos->second.passes += p.passes;
          }
        }
      } else {
        out_.WriteProbabilities(stage_id, clearrig::db::ReadProbabilities(c, g.id));
      }
      Statement& st = c.Use("SELECT summary, evaluations, criteria_pass FROM stages WHERE id = ?1");
      st.Bind(1, g.id);
      st.Step();
      summaries.push_back(st.Text(0));
      evaluations += st.Int(1);
      const auto stored = nlohmann::json::parse(st.Text(2));
      st.Reset();
      for (std::size_t i = 0; i < stored.size(); ++i) {  // a criterion is met when every part met it
        const std::string name = stored[i][0].get<std::string>();
        const bool met = stored[i][1].get<bool>();
        if (i < flags.size() && flags[i].first == name) flags[i].second = flags[i].second && met;
        else if (flags.size() == i) flags.emplace_back(name, met);
      }
    }
    if (!sums.empty()) {
      std::vector<ProbabilityRecord> probs;
      for (auto& kv : sums) probs.push_back(kv.second);  // Summarize recomputes p, interval, accuracy
      out_.WriteProbabilities(stage_id, probs);
    }
    // The final state Summarize starts from: a whole stage's as its shard stored it; a split
    // stage's joined by its method (grid and RSRA recompute theirs from the store).
    const std::string summary = split ? methods_[static_cast<std::size_t>(k)]->MergeSplitSummaries(summaries)
                                      : (summaries.empty() ? std::string("{}") : summaries.front());
    out_.FinishStage(stage_id, StageStatus::kCompleted, summary, evaluations, flags);
  }

 private:
  std::vector<Shard>& shards_;
  const std::vector<MethodPtr>& methods_;
  const std::vector<StageShardPlan>& plan_;
  clearrig::db::SqliteStore& out_;
};

int MergeCommand(const std::string& out_path, const std::vector<std::string>& paths) {
  if (fs::exists(out_path))
    throw FileError(out_path, "exists; clearance merge writes a new database (remove it or choose another OUT)");
  std::vector<Shard> shards;
  for (const auto& p : paths) shards.push_back(OpenShard(p));
  const Shard& first = shards.front();
  CampaignSpec spec = [&] {
    try {
      CampaignSpec s = ParseCampaign(first.text, first.source_path);
      return s;
    } catch (const std::exception& e) {
      throw FileError(first.path, std::string("the stored campaign text does not parse with this ClearRig: ") + e.what());
    }
  }();
  const std::vector<MethodPtr> methods = BuildMethods(spec);
  const std::vector<StageShardPlan> plan = PlanShards(methods, first.count);
  CheckShards(shards, spec, plan);
  std::sort(shards.begin(), shards.end(), [](const Shard& a, const Shard& b) { return a.index < b.index; });

  // Written under a temporary name and renamed when complete: OUT exists only whole.
  const std::string partial = out_path + ".partial";
  const auto remove_partial = [&] {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(partial + suffix, ec);
  };
  remove_partial();  // left by a merge that was killed
  RunResult r;
  try {
    clearrig::db::StoreOptions so;
    so.bulk_load = true;  // a new file, renamed into place when whole
    clearrig::db::SqliteStore store(partial, so);
    Importer import(shards, methods, plan, store);
    RunOptions opt;
    opt.import = [&](int k, std::int64_t stage_id) { import(k, stage_id); };
    r = RunCampaign(spec, methods, store, opt);
  } catch (...) {
    remove_partial();  // nothing half-merged is left behind
    throw;
  }
  fs::rename(partial, out_path);
  log::Info("merged " + std::to_string(shards.size()) + " shards of campaign '" + spec.name + "' into " + out_path +
            " (campaign id " + std::to_string(r.campaign_id) + ")");
  if (!r.skipped.empty()) {
    std::string names;
    for (const auto& n : r.skipped) names += (names.empty() ? "" : ", ") + n;
    log::Info("stages that run after the merge: " + names + "; run them with: clearance run " +
              (spec.file.empty() ? std::string("FILE") : spec.file) + " --db " + out_path + " --resume");
  }
  return kExitOk;
}

}  // namespace

void RegisterMergeCommand(CLI::App& app) {
  AddCommand(app, "merge",
             "Join the shard databases of a sharded campaign (run --shard I/N) into the database of "
             "a single run",
             [](CLI::App* cmd) {
               auto out = std::make_shared<std::string>();
               auto shards = std::make_shared<std::vector<std::string>>();
               cmd->add_option("out", *out, "Merged database to write (must not exist)")->required();
               cmd->add_option("shards", *shards, "Every shard database of the campaign, in any order")->required();
               return [out, shards] { return MergeCommand(*out, *shards); };
             });
}

}  // namespace clearance::cli
