// The `probabilistic` method stage: RSRA/RPRA over the campaign criteria (seed 000 Algorithms 3
// and 4) with Clopper-Pearson intervals and optional degradation curves, or the whole MH1000
// workflow of seed 000 (RGS, PP, RSRA/RPRA per candidate, degradation, Eq. 25 selection).
#include <cmath>
#include <mutex>

#include "clearance/models/mh1000_model.h"
#include "clearance/models/model_registry.h"
#include "clearance/prob/degradation.h"
#include "clearance/prob/mh1000_workflow.h"
#include "clearance/prob/rsra.h"
#include "clearance/runner/method.h"
#include "clearance/runner/methods.h"
#include "clearance/util/json_writer.h"

namespace clearance {
namespace {

// The same fields from a stored estimate (n is the trial count).
void WriteEstimate(JsonWriter& w, const ProbabilityRecord& e) {
  w.BeginObject().Key("passes").Int(e.n > 0 ? e.passes : 0).Key("trials").Int(e.n).Key("probability").Number(e.p_hat);
  w.Key("ci_lo").Number(e.ci_lo).Key("ci_hi").Number(e.ci_hi).Key("chernoff_accuracy").Number(e.chernoff_eps);
  w.EndObject();
}

void WriteEstimate(JsonWriter& w, const prob::CriterionEstimate& e) {
  w.BeginObject().Key("passes").Int(e.passes).Key("trials").Int(e.trials).Key("probability").Number(e.probability);
  w.Key("ci_lo").Number(e.interval.lo).Key("ci_hi").Number(e.interval.hi).Key("chernoff_accuracy").Number(e.chernoff_accuracy);
  w.EndObject();
}

class ProbabilisticStage final : public Method {
 public:
  ProbabilisticStage(const StageSpec& s, const CampaignSpec& c) {
    const YamlView& n = s.node;
    workflow_ = n.Has("workflow") ? n.Get("workflow").AsEnum({"rsra", prob::kMh1000Workflow}) : "rsra";
    if (workflow_ == prob::kMh1000Workflow && !models::ModelOffers(c.model_name, "probabilistic.mh1000"))
      throw n.Get("workflow").Error(std::string("workflow ") + prob::kMh1000Workflow + " needs model " +
                                    models::ModelsOffering("probabilistic.mh1000"));
    if (n.Has("samples")) {
      samples_.fixed_n = n.Int("samples", 0, 1, 100000000);
    } else {
      samples_.epsilon = n.Double("epsilon", 0.0145);
      samples_.delta = n.Double("delta", 0.0145);
      if (!(samples_.epsilon > 0 && samples_.epsilon < 1)) throw n.Get("epsilon").Error("expected 0 < epsilon < 1");
      if (!(samples_.delta > 0 && samples_.delta < 1)) throw n.Get("delta").Error("expected 0 < delta < 1");
    }
    keep_worst_ = static_cast<int>(n.Int("keep_worst", 20, 0, 10000));
    if (auto d = n.Find("degradation")) {
      auto indices = [&](const char* key, std::vector<int>* out) {
        if (!d->Has(key)) return;
        for (const std::string& p : d->Get(key).AsStrings()) {
          try {
            out->push_back(c.space.Index(p));
          } catch (const std::out_of_range&) {
            throw d->Get(key).Error("unknown parameter '" + p + "'");
          }
        }
      };
      indices("parameters", &amplified_);
      indices("frozen", &frozen_);
      if (amplified_.empty()) throw d->Error("degradation needs 'parameters' (the amplified ones)");
      rhos_ = d->Get("rho").AsDoubles();
      for (double r : rhos_)
        if (r < 0 || r > 10) throw d->Get("rho").Error("every rho must be in [0, 10]");
      if (rhos_.empty()) throw d->Get("rho").Error("expected at least one rho");
      d->Finish();
    }
    if (workflow_ == prob::kMh1000Workflow) {
      wf_.seed = c.seed;
      wf_.samples = samples_;
      wf_.confidence = c.confidence;
      wf_.keep_worst = keep_worst_;
      if (!rhos_.empty()) wf_.rhos = rhos_;
      wf_.max_rgs_candidates = static_cast<int>(n.Int("rgs_candidates", wf_.max_rgs_candidates, 0, 50));
      wf_.rgs.epsilon = n.Double("rgs_epsilon", wf_.rgs.epsilon);
      wf_.rgs.delta = n.Double("rgs_delta", wf_.rgs.delta);
      if (!(wf_.rgs.epsilon > 0 && wf_.rgs.epsilon < 1 && wf_.rgs.delta > 0 && wf_.rgs.delta < 1))
        throw n.Error("expected 0 < rgs_epsilon, rgs_delta < 1");
    }
    n.Finish();
    n_ = samples_.Resolve();
    JsonWriter w;
    w.BeginObject().Key("workflow").String(workflow_).Key("samples").Int(n_);
    w.Key("epsilon").Number(samples_.epsilon).Key("delta").Number(samples_.delta).Key("keep_worst").Int(keep_worst_);
    w.Key("rho").Numbers(rhos_).EndObject();
    settings_ = w.str();
  }
  std::int64_t PlannedEvaluations() const override { return workflow_ == "rsra" ? n_ * static_cast<std::int64_t>(1 + rhos_.size()) : 0; }
  std::string SettingsJson() const override { return settings_; }
  std::vector<std::string> StageCriteria(const CampaignSpec& c) const override {
    return workflow_ == prob::kMh1000Workflow ? prob::Mh1000CriterionNames() : c.ModelCriterionNames();
  }
  // rsra: by sample index (the counter-based sampler draws sample j from (seed, j) in any
  // shard); the MH1000 workflow is one pipeline (RGS, pole placement, candidates): whole.
  ShardRole shard_role() const override { return workflow_ == "rsra" ? ShardRole::kSplit : ShardRole::kWhole; }
  std::int64_t worst_kept() const override { return workflow_ == "rsra" ? keep_worst_ : 0; }
  StageOutcome Summarize(StageContext& ctx) override {
    if (workflow_ != "rsra") return Method::Summarize(ctx);
    // The stored counts (summed over the shards by `clearance merge`) are the estimate: the
    // probability, interval and Chernoff accuracy are recomputed from them.
    const prob::RsraOptions o = Options(ctx);
    std::vector<ProbabilityRecord> probs = ctx.sink.StoredProbabilities(ctx.stage_id);
    for (ProbabilityRecord& r : probs) {
      if (r.n <= 0) continue;
      prob::CriterionEstimate e;
      e.name = r.criterion;
      prob::FinishEstimate(r.passes, r.n, r.confidence, o.chernoff_delta, &e);
      r = prob::ToProbabilityRecord(e, r.candidate, r.rho, r.confidence);
    }
    ctx.sink.WriteProbabilities(ctx.stage_id, probs);
    return Outcome(ctx, probs);
  }

  StageOutcome Run(StageContext& ctx) override {
    return workflow_ == prob::kMh1000Workflow ? RunWorkflow(ctx) : RunRsraStage(ctx);
  }

 private:
  prob::RsraOptions Options(StageContext& ctx) const {
    prob::RsraOptions o;
    o.samples = samples_;
    o.seed = ctx.campaign.seed;
    o.jobs = ctx.evaluator.thread_safe() ? std::max(1, ctx.jobs) : 1;
    o.keep_worst = keep_worst_;
    o.confidence = ctx.campaign.confidence;
    o.criteria = ctx.evaluator.criterion_names();
    o.chernoff_delta = prob::EffectiveChernoffDelta(o);  // of the whole stage, also in a shard
    const auto [lo, hi] = ctx.shard.Range(n_);
    o.first_index = static_cast<std::uint64_t>(lo);
    o.samples.fixed_n = hi - lo;
    return o;
  }

  // The outcome from the stage's estimates (this run's, or the stored ones): one code path for
  // a single run, a resumed one and a merged one.
  StageOutcome Outcome(StageContext& ctx, const std::vector<ProbabilityRecord>& probs) const {
    StageOutcome out = NewOutcome(ctx, MethodKind::kProbabilistic);
    const auto find = [&](const std::string& criterion, double rho) {
      ProbabilityRecord none;
      none.criterion = criterion;
      none.rho = rho;
      none.p_hat = NAN;
      none.chernoff_eps = NAN;
      for (const auto& r : probs)
        if (r.criterion == criterion && r.candidate.empty() && r.rho == rho) return r;
      return none;
    };
    const ProbabilityRecord all = find("all", 1.0);
    JsonWriter w;
    w.BeginObject().Key("samples").Int(all.n).Key("confidence").Number(ctx.campaign.confidence);
    w.Key("all");
    WriteEstimate(w, all);
    w.Key("criteria").BeginObject();
    for (const auto& name : ctx.evaluator.criterion_names()) {
      const ProbabilityRecord e = find(name, 1.0);
      w.Key(name);
      WriteEstimate(w, e);
      out.criteria_pass.emplace_back(name, e.passes == e.n);
    }
    w.EndObject();
    if (!rhos_.empty()) {
      w.Key("degradation").BeginArray();
      for (double rho : rhos_) w.BeginObject().Key("rho").Number(rho).Key("all").Number(find("all", rho).p_hat).EndObject();
      w.EndArray();
    }
    w.EndObject();
    out.summary_json = w.str();
    out.evaluations = all.n * static_cast<std::int64_t>(1 + rhos_.size());
    out.worst_cases = ctx.sink.WorstSamples(ctx.stage_id, keep_worst_);
    return out;
  }

  StageOutcome RunRsraStage(StageContext& ctx) {
    const Evaluator& ev = ctx.evaluator;
    const prob::EvaluatorFactory factory = [&ev]() -> prob::SampleEvaluator {
      return [&ev](const Eigen::VectorXd& pi, std::vector<CriterionVerdict>& v) { v = ev.Evaluate(pi).verdicts; };
    };
    prob::RsraOptions o = Options(ctx);
    const std::int64_t planned = o.samples.fixed_n * static_cast<std::int64_t>(1 + rhos_.size());
    std::mutex m;
    std::int64_t done = 0;
    std::vector<ProbabilityRecord> probs;
    if (o.samples.fixed_n > 0) {  // a shard's share may be empty
      o.on_samples = [&](std::vector<SampleRecord>&& chunk) {
        std::lock_guard<std::mutex> lock(m);
        ctx.sink.WriteSamples(ctx.stage_id, chunk);
        done += static_cast<std::int64_t>(chunk.size());
        if (ctx.progress) ctx.progress(ctx.stage.name, done, planned);
      };
      const prob::RsraResult r = prob::RunRsra(ctx.campaign.space, o, factory);
      for (const auto& e : r.criteria) probs.push_back(prob::ToProbabilityRecord(e, "", 1.0, r.confidence));
      probs.push_back(prob::ToProbabilityRecord(r.all, "", 1.0, r.confidence));
      if (!rhos_.empty()) {
        prob::DegradationOptions d;
        d.rhos = rhos_;
        d.amplified = amplified_;
        d.frozen = frozen_;
        d.rsra = Options(ctx);
        d.rsra.on_samples = [&](std::vector<SampleRecord>&& chunk) {
          std::lock_guard<std::mutex> lock(m);
          done += static_cast<std::int64_t>(chunk.size());
          if (ctx.progress) ctx.progress(ctx.stage.name, done, planned);
        };
        const prob::DegradationCurve curve = prob::ComputeDegradation(ctx.campaign.space, d, factory);
        for (const auto& pt : curve.points) {
          for (const auto& e : pt.result.criteria) probs.push_back(prob::ToProbabilityRecord(e, "", pt.rho, pt.result.confidence));
          probs.push_back(prob::ToProbabilityRecord(pt.result.all, "", pt.rho, pt.result.confidence));
        }
      }
      ctx.sink.WriteProbabilities(ctx.stage_id, probs);
    }
    return Outcome(ctx, probs);
  }

  StageOutcome RunWorkflow(StageContext& ctx) {
    StageOutcome out = NewOutcome(ctx, MethodKind::kProbabilistic);
    const auto* model = dynamic_cast<const models::Mh1000Model*>(ctx.campaign.model.get());
    if (model == nullptr) throw std::invalid_argument("workflow mh1000 needs the built-in MH1000 model");
    prob::Mh1000WorkflowOptions o = wf_;
    o.jobs = std::max(1, ctx.jobs);
    const prob::Mh1000WorkflowResult r = prob::RunMh1000Workflow(*model, o);
    std::vector<ProbabilityRecord> probs;
    JsonWriter w;
    w.BeginObject();
    w.Key("rgs").BeginObject().Key("samples").Int(static_cast<long long>(r.rgs.num_samples)).Key("successes").Int(static_cast<long long>(r.rgs.successes.size()));
    w.Key("seconds").Number(r.seconds_rgs).EndObject();
    w.Key("k_pp").Numbers({r.k_pp(0), r.k_pp(1), r.k_pp(2), r.k_pp(3)});
    w.Key("candidates").BeginArray();
    for (std::size_t i = 0; i < r.candidates.size(); ++i) {
      const auto& c = r.candidates[i];
      for (const auto& e : c.full.criteria) probs.push_back(prob::ToProbabilityRecord(e, c.name, 1.0, c.full.confidence));
      probs.push_back(prob::ToProbabilityRecord(c.full.all, c.name, 1.0, c.full.confidence));
      for (const auto& pt : c.curve.points) {
        for (const auto& e : pt.result.criteria) probs.push_back(prob::ToProbabilityRecord(e, c.name + "/degradation", pt.rho, pt.result.confidence));
      }
      w.BeginObject().Key("name").String(c.name).Key("origin").String(c.origin);
      w.Key("gain").Numbers({c.gain(0), c.gain(1), c.gain(2), c.gain(3)});
      w.Key("s_rgs_margin").Number(c.s_rgs.margin);
      w.Key("criteria").BeginObject();
      for (const auto& e : c.full.criteria) {
        w.Key(e.name);
        WriteEstimate(w, e);
      }
      w.EndObject();
      if (i < r.selection.scores.size()) {
        const auto& s = r.selection.scores[i];
        w.Key("p_w").Number(s.p_w).Key("dp_w").Number(s.dp_w).Key("p_tot").Number(s.p_tot);
      }
      w.EndObject();
    }
    w.EndArray();
    w.Key("best").String(r.selection.best >= 0 ? r.candidates[static_cast<std::size_t>(r.selection.best)].name : "");
    w.Key("evaluations").Int(r.evaluations).Key("seconds_analysis").Number(r.seconds_analysis);
    w.EndObject();
    ctx.sink.WriteProbabilities(ctx.stage_id, probs);
    out.summary_json = w.str();
    out.evaluations = r.evaluations;
    return out;
  }

  std::string workflow_;
  prob::SampleSizeSpec samples_;
  std::int64_t n_ = 0;
  int keep_worst_ = 20;
  std::vector<int> amplified_;
  std::vector<int> frozen_;
  std::vector<double> rhos_;
  prob::Mh1000WorkflowOptions wf_;
  std::string settings_;
};

}  // namespace

MethodPtr MakeProbabilisticMethod(const StageSpec& s, const CampaignSpec& c) {
  return std::make_unique<ProbabilisticStage>(s, c);
}

}  // namespace clearance
