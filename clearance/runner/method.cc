#include "clearance/runner/method.h"

#include <algorithm>
#include <future>

#include "clearance/runner/methods.h"
#include "clearance/util/parallel.h"

namespace clearance {
std::vector<MethodPtr> BuildMethods(const CampaignSpec& campaign) {
  std::vector<MethodPtr> out;
  for (const StageSpec& s : campaign.stages) {
    switch (s.kind) {
      case MethodKind::kNominal: out.push_back(MakeNominalMethod(s, campaign)); break;
      case MethodKind::kGrid: out.push_back(MakeGridMethod(s, campaign)); break;
      case MethodKind::kProbabilistic: out.push_back(MakeProbabilisticMethod(s, campaign)); break;
      case MethodKind::kPolynomial: out.push_back(MakePolynomialMethod(s, campaign)); break;
      case MethodKind::kMu: out.push_back(MakeMuMethod(s, campaign)); break;
      case MethodKind::kHil: out.push_back(MakeHilMethod(s, campaign)); break;
    }
  }
  return out;
}

StageOutcome Method::Summarize(StageContext& ctx) {
  StageOutcome out;
  out.name = ctx.stage.name;
  out.kind = ctx.stage.kind;
  out.stage_id = ctx.stage_id;
  for (const StageRecord& r : ctx.sink.Stages(ctx.campaign_id)) {
    if (r.id != ctx.stage_id) continue;
    out.summary_json = r.summary_json;
    out.evaluations = r.evaluation_count;
    out.criteria_pass = r.criteria_pass;
  }
  out.status = StageStatus::kCompleted;  // only a completed stage is summarized (it is set running again now)
  if (worst_kept() > 0) out.worst_cases = ctx.sink.WorstSamples(ctx.stage_id, worst_kept());
  return out;
}

std::vector<std::string> ParseAxes(const YamlView& stage, const CampaignSpec& campaign) {
  const auto a = stage.Find("axes");
  if (!a) return campaign.ParameterNames();
  const std::vector<std::string> axes = a->AsStrings();
  if (axes.empty()) throw a->Error("expected at least one axis");
  for (std::size_t i = 0; i < axes.size(); ++i) {
    try {
      (void)campaign.space.Index(axes[i]);
    } catch (const std::out_of_range&) {
      (a->IsSequence() ? a->At(i) : *a).AsEnum(campaign.ParameterNames());  // throws, with a suggestion
    }
  }
  return axes;
}

bool EvaluateIndexed(StageContext& ctx, const Evaluator& evaluator, std::int64_t total,
                     const std::function<Eigen::VectorXd(std::int64_t)>& point,
                     const std::function<void(const std::vector<SampleRecord>&)>& on_batch,
                     std::int64_t batch) {
  const int jobs = evaluator.thread_safe() ? std::max(1, ctx.jobs) : 1;
  const auto [first, end] = ctx.shard.Range(total);
  total = end - first;  // progress counts this run's share
  std::int64_t done = 0;
  // Storing overlaps evaluation: batch k is written on its own thread while batch k+1 is
  // evaluated. One write at a time, in index order, so the store sees the same sequence of
  // whole batches as with synchronous writes (and a crash still loses only unwritten batches).
  std::vector<SampleRecord> written;
  std::future<void> writing;
  const auto finish_write = [&] {
    if (!writing.valid()) return;
    writing.get();  // rethrows a storage error
    if (on_batch) on_batch(written);
    done += static_cast<std::int64_t>(written.size());
    if (ctx.progress) ctx.progress(ctx.stage.name, done, total);
  };
  for (std::int64_t lo = first; lo < end; lo += batch) {
    if (ctx.stop.load()) {
      finish_write();
      return false;
    }
    const std::int64_t hi = std::min(end, lo + batch);
    bool all_stored = true;
    for (std::int64_t i = lo; i < hi && all_stored; ++i) all_stored = ctx.stored_samples.count(i) > 0;
    if (all_stored) {
      finish_write();
      done += hi - lo;
      if (ctx.progress) ctx.progress(ctx.stage.name, done, total);
      continue;
    }
    std::vector<SampleRecord> records(static_cast<std::size_t>(hi - lo));
    ParallelFor(lo, hi, jobs, [&](std::int64_t i) {
      const Eigen::VectorXd u = point(i);
      records[static_cast<std::size_t>(i - lo)] = ToSample(i, u, evaluator.Evaluate(u));
    }, 16);
    finish_write();
    written = std::move(records);
    writing = std::async(std::launch::async, [&ctx, &written] { ctx.sink.WriteSamples(ctx.stage_id, written); });
  }
  finish_write();
  return true;
}

}  // namespace clearance
