#include "clearance/runner/runner.h"

#include <set>

#include "clearance/runner/model_evaluator.h"
#include "clearance/util/log.h"

namespace clearance {

RunResult RunCampaign(const CampaignSpec& campaign, const std::vector<MethodPtr>& methods,
                      ResultSink& sink, const RunOptions& options) {
  static const std::atomic<bool> kNever{false};
  const std::atomic<bool>& stop = options.stop ? *options.stop : kNever;
  RunResult result;
  std::int64_t total = 0;
  for (const auto& m : methods) total += m->PlannedEvaluations();

  if (options.resume) {
    if (auto found = sink.FindCampaign(campaign.hash)) {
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
    result.campaign_id = sink.BeginCampaign(rec);
  }

  const ModelEvaluator model(campaign);
  std::int64_t done_before = 0;
  for (std::size_t i = 0; i < campaign.stages.size(); ++i) {
    const StageSpec& spec = campaign.stages[i];
    const Method& method = *methods[i];
    if (stop.load()) break;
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
    const std::int64_t stage_id = sink.BeginStage(st);
    const auto stored = sink.StoredSampleIndices(stage_id);
    StageContext ctx{campaign, spec, static_cast<int>(i), sink, result.campaign_id, stage_id, model,
                     options.flier, options.jobs, stop, nullptr,
                     std::set<std::int64_t>(stored.begin(), stored.end()), result.stages};
    const std::int64_t planned = method.PlannedEvaluations();
    ctx.progress = [&](const std::string& stage, std::int64_t done, std::int64_t stage_total) {
      sink.UpdateProgress(result.campaign_id, done_before + done, total);
      if (options.progress) options.progress(stage, done, stage_total);
    };
    log::Info("stage " + std::to_string(i + 1) + "/" + std::to_string(campaign.stages.size()) + " '" +
              spec.name + "' (" + ToString(spec.kind) + ")");
    StageOutcome outcome;
    try {
      outcome = methods[i]->Run(ctx);
    } catch (...) {
      sink.FinishStage(stage_id, StageStatus::kFailed, "{}", 0);
      sink.FinishCampaign(result.campaign_id, CampaignStatus::kFailed);
      throw;
    }
    outcome.stage_id = stage_id;
    sink.FinishStage(stage_id, outcome.status, outcome.summary_json, outcome.evaluations);
    done_before += planned;
    result.stages.push_back(std::move(outcome));
    if (result.stages.back().status == StageStatus::kInterrupted) break;
  }
  const bool interrupted = stop.load() || (!result.stages.empty() && result.stages.back().status == StageStatus::kInterrupted) ||
                           result.stages.size() < campaign.stages.size();
  result.status = interrupted ? CampaignStatus::kInterrupted : CampaignStatus::kCompleted;
  sink.FinishCampaign(result.campaign_id, result.status);
  return result;
}

}  // namespace clearance
