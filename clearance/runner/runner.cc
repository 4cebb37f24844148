#include "clearance/runner/runner.h"

#include <set>

#include "clearance/runner/model_evaluator.h"
#include "clearance/util/error.h"
#include "clearance/util/log.h"

namespace clearance {

std::vector<StageShardPlan> PlanShards(const std::vector<MethodPtr>& methods, int count) {
  std::vector<StageShardPlan> out;
  int whole = 0;
  for (const auto& m : methods) {
    StageShardPlan p;
    p.role = m->shard_role();
    if (p.role == ShardRole::kWhole) p.owner = WholeStageOwner(whole++, count);
    out.push_back(p);
  }
  return out;
}

RunResult RunCampaign(const CampaignSpec& campaign, const std::vector<MethodPtr>& methods,
                      ResultSink& sink, const RunOptions& options) {
  static const std::atomic<bool> kNever{false};
  const std::atomic<bool>& stop = options.stop ? *options.stop : kNever;
  RunResult result;
  std::int64_t total = 0;
  for (const auto& m : methods) total += m->PlannedEvaluations();

  if (options.resume) {
    if (auto found = sink.FindCampaign(campaign.hash)) {
      if (found->shard_count != options.shard.count || found->shard_index != options.shard.index) {
        const auto name = [](int i, int n) { return n > 0 ? "shard " + std::to_string(i) + "/" + std::to_string(n) : std::string("the whole campaign"); };
        throw InputError("", 0, 0, "--resume", "the database holds " + name(found->shard_index, found->shard_count) +
                         " of campaign '" + campaign.name + "', not " + name(options.shard.index, options.shard.count) +
                         "; resume with the same --shard or use another --db");
      }
      result.campaign_id = found->id;
      result.resumed = true;
      sink.ReopenCampaign(found->id);
      log::Info("resuming campaign " + std::to_string(found->id) + " (" + campaign.name + ")");
    }
  }
  if (result.campaign_id == 0) {
    CampaignRecord rec;
    rec.name = campaign.name;
    rec.text_hash = campaign.hash;
    rec.text = campaign.text;
    rec.source_path = campaign.file;
    rec.seed = campaign.seed;
    rec.progress_total = total;
    rec.shard_index = options.shard.index;
    rec.shard_count = options.shard.count;
    result.campaign_id = sink.BeginCampaign(rec);
  }
  std::set<int> completed;  // resume: stage indices stored completed
  if (result.resumed)
    for (const StageRecord& r : sink.Stages(result.campaign_id))
      if (r.status == StageStatus::kCompleted) completed.insert(r.index);

  const ModelEvaluator model(campaign);
  std::int64_t done_before = 0;
  const std::vector<StageShardPlan> plan = PlanShards(methods, options.shard.count);
  for (std::size_t i = 0; i < campaign.stages.size(); ++i) {
    const StageSpec& spec = campaign.stages[i];
    const Method& method = *methods[i];
    if (stop.load()) break;
    const ShardRole role = plan[i].role;
    if (options.import && role == ShardRole::kAfterMerge) {
      log::Info("stage " + std::to_string(i + 1) + "/" + std::to_string(campaign.stages.size()) + " '" + spec.name +
                "': runs after the merge (clearance run --resume on the merged database)");
      result.skipped.push_back(spec.name);
      continue;
    }
    if (options.shard.active()) {
      if (!plan[i].RunsIn(options.shard)) {
        log::Info("stage " + std::to_string(i + 1) + "/" + std::to_string(campaign.stages.size()) + " '" + spec.name + "': " +
                  (role == ShardRole::kAfterMerge ? "runs after the merge" : "another shard runs it") + " (shard " +
                  options.shard.Describe() + ")");
        done_before += method.PlannedEvaluations();
        result.skipped.push_back(spec.name);
        continue;
      }
    }
    StageRecord st;
    st.campaign_id = result.campaign_id;
    st.index = static_cast<int>(i);
    st.name = spec.name;
    st.method = spec.kind;
    st.settings_json = method.SettingsJson();
    st.parameter_names = campaign.ParameterNames();
    for (const auto& p : campaign.space.parameters()) {
      st.parameter_nominal.push_back(p.distribution.nominal);
      st.parameter_lo.push_back(p.distribution.BoxLo());
      st.parameter_hi.push_back(p.distribution.BoxHi());
    }
    st.criterion_names = method.StageCriteria(campaign);
    if (options.shard.active()) st.shard_part = role == ShardRole::kSplit ? "split" : "whole";
    const std::int64_t stage_id = sink.BeginStage(st);
    const auto stored = sink.StoredSampleIndices(stage_id);
    StageContext ctx{campaign, spec, static_cast<int>(i), sink, result.campaign_id, stage_id, model,
                     options.stations, options.jobs, stop, nullptr,
                     std::set<std::int64_t>(stored.begin(), stored.end()), result.stages,
                     role == ShardRole::kSplit ? options.shard : ShardSpec{}};
    const std::int64_t planned = method.PlannedEvaluations();
    ctx.progress = [&](const std::string& stage, std::int64_t done, std::int64_t stage_total) {
      sink.UpdateProgress(result.campaign_id, done_before + done, total);
      if (options.progress) options.progress(stage, done, stage_total);
    };
    const bool summarize = completed.count(static_cast<int>(i)) > 0;
    log::Info("stage " + std::to_string(i + 1) + "/" + std::to_string(campaign.stages.size()) + " '" +
              spec.name + "' (" + ToString(spec.kind) + ")" +
              (summarize ? ": completed before, outcome from the store" : "") +
              (ctx.shard.active() ? ": shard " + ctx.shard.Describe() : ""));
    StageOutcome outcome;
    try {
      if (options.import && !summarize) options.import(static_cast<int>(i), stage_id);
      outcome = summarize || options.import ? methods[i]->Summarize(ctx) : methods[i]->Run(ctx);
    } catch (...) {
      sink.FinishStage(stage_id, StageStatus::kFailed, "{}", 0);
      sink.FinishCampaign(result.campaign_id, CampaignStatus::kFailed);
      throw;
    }
    outcome.stage_id = stage_id;
    sink.FinishStage(stage_id, outcome.status, outcome.summary_json, outcome.evaluations, outcome.criteria_pass);
    done_before += planned;
    // A stage taken from the store (resumed, merged) reported no progress of its own.
    if (outcome.status == StageStatus::kCompleted) sink.UpdateProgress(result.campaign_id, done_before, total);
    result.stages.push_back(std::move(outcome));
    if (result.stages.back().status == StageStatus::kInterrupted) break;
  }
  const bool interrupted = stop.load() || (!result.stages.empty() && result.stages.back().status == StageStatus::kInterrupted) ||
                           result.stages.size() + result.skipped.size() < campaign.stages.size();
  result.status = interrupted || (options.import && !result.skipped.empty()) ? CampaignStatus::kInterrupted
                                                                             : CampaignStatus::kCompleted;
  sink.FinishCampaign(result.campaign_id, result.status);
  return result;
}

}  // namespace clearance
