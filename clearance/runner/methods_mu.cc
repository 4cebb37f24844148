// The `mu` method stage: seed 002 robustness study of the QTW SCAS (J_RS, J_NP, J_RP, S_WC per
// design point) or seed 004 parametric study of the MH1000 (mu-sensitivities, skewed mu).
#include <algorithm>
#include <cmath>

#include "clearance/models/model_registry.h"
#include "clearance/mu/model_studies.h"
#include "clearance/mu/parametric_lft.h"
#include "clearance/runner/method.h"
#include "clearance/runner/methods.h"
#include "clearance/util/json_writer.h"

namespace clearance {
namespace {

void AddCurve(std::vector<MuPointRecord>* out, const std::string& point, const std::string& name,
              const std::vector<double>& w, const std::vector<double>& v) {
  for (std::size_t i = 0; i < w.size() && i < v.size(); ++i) out->push_back({point, name, w[i], v[i], NAN});
}

class MuStage final : public Method {
 public:
  MuStage(const StageSpec& s, const CampaignSpec& c) {
    const YamlView& n = s.node;
    study_ = n.Get("study").AsEnum({"qtw_robustness", "parametric"});
    if (study_ == "qtw_robustness") {
      if (!models::ModelOffers(c.model_name, "mu.qtw_robustness"))
        throw n.Get("study").Error("study qtw_robustness needs model " + models::ModelsOffering("mu.qtw_robustness"));
      schedules_ = n.Has("schedules") ? n.Get("schedules").AsStrings() : std::vector<std::string>{c.scas_name};
      std::vector<std::string> laws, sets;
      for (const auto& m : models::BuiltinModels())
        if (m.name == c.model_name) laws = m.scas, sets = m.weights;
      for (std::size_t i = 0; i < schedules_.size(); ++i)
        if (std::find(laws.begin(), laws.end(), schedules_[i]) == laws.end())
          (n.Get("schedules").IsSequence() ? n.Get("schedules").At(i) : n.Get("schedules")).AsEnum(laws);
      weights_ = n.Has("weights") ? n.Get("weights").AsStrings() : std::vector<std::string>{"WP0"};
      for (std::size_t i = 0; i < weights_.size(); ++i)
        if (std::find(sets.begin(), sets.end(), weights_[i]) == sets.end())
          (n.Get("weights").IsSequence() ? n.Get("weights").At(i) : n.Get("weights")).AsEnum(sets);
    } else {
      if (!models::ModelOffers(c.model_name, "mu.parametric"))
        throw n.Get("study").Error("study parametric is available for model " + models::ModelsOffering("mu.parametric"));
      gain_ = n.String("gain", c.scas_name);
      names_ = n.Has("parameters") ? n.Get("parameters").AsStrings() : mu::Mh1000AeroParameters();
      free_ = n.Has("free") ? n.Get("free").AsStrings() : std::vector<std::string>{};
      for (const auto& f : free_)
        if (std::find(names_.begin(), names_.end(), f) == names_.end())
          throw n.Get("free").Error("free parameter '" + f + "' is not among the uncertain parameters");
    }
    sweep_.points = static_cast<int>(n.Int("frequencies", 300, 10, 100000));
    sweep_.w_min_rad_s = n.Double("w_min_rad_s", sweep_.w_min_rad_s);
    sweep_.w_max_rad_s = n.Double("w_max_rad_s", sweep_.w_max_rad_s);
    if (!(sweep_.w_min_rad_s > 0 && sweep_.w_max_rad_s > sweep_.w_min_rad_s)) throw n.Error("expected 0 < w_min_rad_s < w_max_rad_s");
    n.Finish();
    JsonWriter w;
    w.BeginObject().Key("study").String(study_).Key("schedules").Strings(schedules_).Key("weights").Strings(weights_);
    w.Key("gain").String(gain_).Key("parameters").Strings(names_).Key("free").Strings(free_);
    w.Key("frequencies").Int(sweep_.points).Key("w_min_rad_s").Number(sweep_.w_min_rad_s).Key("w_max_rad_s").Number(sweep_.w_max_rad_s);
    w.EndObject();
    settings_ = w.str();
  }
  std::int64_t PlannedEvaluations() const override { return 0; }
  std::string SettingsJson() const override { return settings_; }
  std::vector<std::string> StageCriteria(const CampaignSpec&) const override {
    return study_ == "qtw_robustness" ? std::vector<std::string>{"j_rs", "j_np", "j_rp"} : std::vector<std::string>{"mu"};
  }
  StageOutcome Run(StageContext& ctx) override { return study_ == "qtw_robustness" ? RunQtw(ctx) : RunParametric(ctx); }
  // qtw_robustness: by design point (schedule x weight set x point, the summary's order); the
  // parametric study is one LFT analysis over one frequency grid: whole.
  ShardRole shard_role() const override { return study_ == "qtw_robustness" ? ShardRole::kSplit : ShardRole::kWhole; }
  // The shards' "points" arrays joined in shard order, as the text the single run writes.
  std::string MergeSplitSummaries(const std::vector<std::string>& parts) const override {
    const std::string head = "{\"points\":[", tail = "]}";
    std::string joined;
    for (const auto& p : parts) {
      if (p.size() < head.size() + tail.size() || p.compare(0, head.size(), head) != 0 ||
          p.compare(p.size() - tail.size(), tail.size(), tail) != 0)
        throw std::invalid_argument("mu stage: a shard summary is not a points list: " + p.substr(0, 60));
      const std::string inner = p.substr(head.size(), p.size() - head.size() - tail.size());
      if (!inner.empty()) joined += (joined.empty() ? "" : ",") + inner;
    }
    return head + joined + tail;
  }

 private:
  // One task per (schedule, weight set, design point), in the order the summary lists them: the
  // unit a shard run splits (every design point is analysed on its own).
  struct QtwTask {
    std::string schedule, weights, point;
  };
  std::vector<QtwTask> QtwTasks() const {
    std::vector<QtwTask> out;
    for (const auto& sched : schedules_)
      for (const auto& wset : weights_)
        for (const auto& p : mu::QtwDesignPoints())
          if (p.nominal != "90") out.push_back({sched, wset, p.nominal});  // no weight (and no A/B/C gains) at tilt 90
    return out;
  }

  StageOutcome RunQtw(StageContext& ctx) {
    StageOutcome out = NewOutcome(ctx, MethodKind::kMu);
    JsonWriter w;
    w.BeginObject().Key("points").BeginArray();
    bool all_rs = true, all_np = true, all_rp = true;
    const std::vector<QtwTask> tasks = QtwTasks();
    const auto [first, end] = ctx.shard.Range(static_cast<std::int64_t>(tasks.size()));
    for (std::int64_t k = first; k < end; ++k) {
      if (ctx.stop.load()) break;
      const QtwTask& t = tasks[static_cast<std::size_t>(k)];
      std::vector<MuPointRecord> recs;
      const mu::QtwRobustnessResult r = mu::QtwRobustnessAt(t.schedule, t.weights, t.point, sweep_);
      const std::string id = r.point + "/" + t.schedule + "/" + t.weights;
      const auto& cv = r.curves;
      AddCurve(&recs, id, "l", cv.w_rad_s, cv.l);
      AddCurve(&recs, id, "w_u", cv.w_rad_s, cv.w_u_mag);
      AddCurve(&recs, id, "j_rs", cv.w_rad_s, cv.n11_mag);
      AddCurve(&recs, id, "j_np", cv.w_rad_s, cv.n22_mag);
      AddCurve(&recs, id, "j_rp", cv.w_rad_s, cv.mu_rp);
      AddCurve(&recs, id, "s_nominal", cv.w_rad_s, cv.s_nominal);
      AddCurve(&recs, id, "s_wc", cv.w_rad_s, cv.s_wc);
      AddCurve(&recs, id, "inv_ws", cv.w_rad_s, cv.w_s_inv);
      AddCurve(&recs, id, "j_rs_exact_l", cv.w_rad_s, cv.n11_exact_l);
      AddCurve(&recs, id, "j_rp_exact_l", cv.w_rad_s, cv.mu_rp_exact_l);
      AddCurve(&recs, id, "w_u_band", cv.w_rad_s, cv.w_u_band);
      recs.push_back({id, "j_rp_peak", r.j_rp_peak_rad_s, r.j_rp, r.j_rp_lower});
      w.BeginObject().Key("point").String(r.point).Key("schedule").String(t.schedule).Key("weights").String(t.weights);
      w.Key("j_rs").Number(r.j_rs).Key("j_np").Number(r.j_np).Key("j_rp").Number(r.j_rp).Key("j_rp_lower").Number(r.j_rp_lower);
      w.Key("j_rp_certified").Number(r.j_rp_certified).Key("j_rs_grid").Number(r.j_rs_grid).Key("j_np_grid").Number(r.j_np_grid);
      w.Key("j_rs_exact_l").Number(r.j_rs_exact_l).Key("j_rp_exact_l").Number(r.j_rp_exact_l);
      w.Key("j_rs_peak_rad_s").Number(r.j_rs_peak_rad_s).Key("j_np_peak_rad_s").Number(r.j_np_peak_rad_s);
      w.Key("j_rp_peak_rad_s").Number(r.j_rp_peak_rad_s).Key("j_rs_exact_l_peak_rad_s").Number(r.j_rs_exact_l_peak_rad_s);
      w.Key("j_rp_exact_l_peak_rad_s").Number(r.j_rp_exact_l_peak_rad_s);
      w.Key("w_u_band_position").Number(r.w_u_band_position).Key("w_u_coverage").Number(r.w_u_coverage);
      w.Key("nominally_stable").Bool(r.nominally_stable).EndObject();
      // Verdicts on certified figures only: an unstable N fails every criterion, J_RP passes
      // on its certificate over the band (>= the attained j_rp).
      all_rs = all_rs && r.nominally_stable && r.j_rs < 1;
      all_np = all_np && r.nominally_stable && r.j_np < 1;
      all_rp = all_rp && r.nominally_stable && r.j_rp_certified < 1;
      ++out.evaluations;
      ctx.sink.WriteMu(ctx.stage_id, recs);
      if (ctx.progress) ctx.progress(ctx.stage.name, k + 1 - first, end - first);
    }
    w.EndArray().EndObject();
    out.summary_json = w.str();
    out.criteria_pass = {{"j_rs", all_rs}, {"j_np", all_np}, {"j_rp", all_rp}};
    out.status = ctx.stop.load() ? StageStatus::kInterrupted : StageStatus::kCompleted;
    return out;
  }

  StageOutcome RunParametric(StageContext& ctx) {
    StageOutcome out = NewOutcome(ctx, MethodKind::kMu);
    const mu::ParametricLft lft = mu::Mh1000Lft(gain_, names_);
    const mu::ParametricMuReport rep = mu::AnalyseParametricLft(lft, sweep_);
    JsonWriter w;
    w.BeginObject().Key("gain").String(gain_).Key("parameters").Strings(rep.names);
    w.Key("sensitivity").Numbers(rep.sensitivity).Key("mu_upper").Number(rep.mu_upper).Key("mu_lower").Number(rep.mu_lower);
    w.Key("peak_rad_s").Number(rep.peak_w_rad_s).Key("stability_margin").Number(rep.stability_margin);
    // Valid at every frequency of [w_min, w_max], not only on the grid (band_certificate.h).
    w.Key("mu_upper_certified").Number(rep.mu_upper_certified);
    w.Key("mu_certified_gap").Number(rep.mu_lower > 0 ? rep.mu_upper_certified / rep.mu_lower - 1.0 : NAN);
    w.Key("certificate_splits").Int(rep.certificate_splits);
    w.Key("worst_delta").Numbers(rep.worst_delta);
    w.Key("affinity_error").Numbers(lft.affinity_error);
    std::vector<MuPointRecord> recs;
    recs.push_back({"mh1000/" + gain_, "mu_peak", rep.peak_w_rad_s, rep.mu_upper, rep.mu_lower});
    for (std::size_t i = 0; i < rep.names.size(); ++i) recs.push_back({"mh1000/" + gain_, "sensitivity/" + rep.names[i], 0.0, rep.sensitivity[i], NAN});
    if (!free_.empty()) {
      const mu::SkewedMuReport sk = mu::SkewedParametricLft(lft, free_, sweep_);
      w.Key("skewed").BeginObject().Key("fixed").Strings(sk.fixed).Key("free").Strings(sk.free);
      w.Key("nu_upper").Number(sk.nu_upper).Key("nu_lower").Number(sk.nu_lower).Key("w_rad_s").Number(sk.w_rad_s);
      w.Key("allowable_scaling").Number(sk.allowable_scaling).Key("destabilising_scaling").Number(sk.destabilising_scaling);
      w.Key("worst_delta").Numbers(sk.worst_delta).EndObject();
      recs.push_back({"mh1000/" + gain_, "skewed_nu", sk.w_rad_s, sk.nu_upper, sk.nu_lower});
    }
    w.EndObject();
    ctx.sink.WriteMu(ctx.stage_id, recs);
    out.summary_json = w.str();
    out.evaluations = 1;
    // Robust stability over the whole box needs mu < 1 at every frequency: the certificate.
    out.criteria_pass = {{"mu", rep.mu_upper_certified < 1.0}};
    return out;
  }

  std::string study_;
  std::vector<std::string> schedules_, weights_;
  std::string gain_;
  std::vector<std::string> names_, free_;
  mu::SweepOptions sweep_;
  std::string settings_;
};

}  // namespace

MethodPtr MakeMuMethod(const StageSpec& s, const CampaignSpec& c) {
  return std::make_unique<MuStage>(s, c);
}

}  // namespace clearance
