// The `hil` method stage: fly named points, the worst cases of an earlier stage, or N random
// samples on the rig; at each point fly the stage's manoeuvres (pitch steps, doublets, sweeps),
// judge their criteria on each trace; fly the same plan on the linear model and report
// model-rig agreement. The points fly on the campaign's rig stations, one per station at a
// time (hil_stations.h); a rig fault is retried once, on another station when one is up.
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "clearance/prob/sample_size.h"
#include "clearance/runner/hil.h"
#include "clearance/runner/hil_stations.h"
#include "clearance/runner/method.h"
#include "clearance/runner/methods.h"
#include "clearance/runner/model_evaluator.h"
#include "clearance/util/json_writer.h"
#include "clearance/util/log.h"

namespace clearance {
// The plan of a hil stage, shared with the SCAS conformance kit (rig/conformance.h).
HilPlan HilStagePlan(const CampaignSpec& c, const YamlView& n) {
  if (auto list = n.Find("manoeuvres")) {
    if (!list->IsSequence() || list->Size() == 0)
      throw list->Error("expected a non-empty list of manoeuvres: pitch_step, {doublet: {...}}, {sweep: {...}}");
    std::vector<ManoeuvreSpec> ms;
    std::vector<YamlView> nodes;
    for (std::size_t i = 0; i < list->Size(); ++i) {
      ms.push_back(ParseManoeuvre(list->At(i)));
      nodes.push_back(list->At(i));
    }
    return MakeHilPlan(c, ms, nodes);
  }
  HilPlan plan = DefaultHilPlan(c);
  if (plan.runs.empty())
    throw n.Error("a hil stage needs a time-domain criterion (type step_response), or 'manoeuvres' with criteria judging them");
  return plan;
}

// The named points of a hil stage, shared with the SCAS conformance kit.
void HilNamedPoints(const CampaignSpec& c, const YamlView& list, std::vector<Eigen::VectorXd>* points,
                    std::vector<std::string>* labels) {
  for (std::size_t i = 0; i < list.Size(); ++i) {
    Eigen::VectorXd u = c.space.Nominal();
    const YamlView p = list.At(i);
    std::string label;
    for (const std::string& key : p.Keys()) {
      int idx = -1;
      try {
        idx = c.space.Index(key);
      } catch (const std::out_of_range&) {
        throw p.Get(key).Error("unknown parameter '" + key + "'");
      }
      u(idx) = p.Get(key).AsDouble();
      label += (label.empty() ? "" : ", ") + key + "=" + p.Get(key).AsString();
    }
    points->push_back(u);
    labels->push_back("named#" + std::to_string(i) + (label.empty() ? "" : " (" + label + ")"));
  }
}

namespace {

class HilStage final : public Method {
 public:
  HilStage(const StageSpec& s, const CampaignSpec& c) {
    const YamlView& n = s.node;
    plan_ = HilStagePlan(c, n);
    criteria_ = plan_.criteria;
    source_ = n.Get("points").AsEnum({"worst", "random", "named"});
    count_ = n.Int("count", 3, 1, 100000);
    if (source_ == "worst") {
      from_ = n.String("from");
      bool found = false;
      for (const auto& st : c.stages) {
        if (st.name == s.name) break;
        found = found || st.name == from_;
      }
      if (!found) throw n.Get("from").Error("'" + from_ + "' is not an earlier stage");
    } else if (source_ == "named") {
      const YamlView list = n.Get("named");
      HilNamedPoints(c, list, &named_, &named_labels_);
      if (named_.empty()) throw list.Error("expected at least one point");
    }
    n.Finish();
    JsonWriter w;
    w.BeginObject().Key("points").String(source_).Key("from").String(from_).Key("count").Int(count_);
    if (n.Has("manoeuvres")) {  // absent: the settings stay as before manoeuvres existed
      w.Key("manoeuvres").BeginArray();
      for (const auto& r : plan_.runs) w.Raw(ManoeuvreJson(r.manoeuvre));
      w.EndArray();
    }
    w.EndObject();
    settings_ = w.str();
  }
  std::int64_t PlannedEvaluations() const override { return source_ == "named" ? static_cast<std::int64_t>(named_.size()) : count_; }
  std::string SettingsJson() const override { return settings_; }
  bool needs_rig() const override { return true; }
  std::vector<std::string> StageCriteria(const CampaignSpec&) const override {
    std::vector<std::string> out;
    for (const auto& c : criteria_) out.push_back(c->name());
    return out;
  }

  StageOutcome Run(StageContext& ctx) override {
    StageOutcome out = NewOutcome(ctx, MethodKind::kHil);
    if (ctx.stations.empty()) throw std::runtime_error("stage '" + ctx.stage.name + "' needs a rig, and none is attached");
    std::vector<std::pair<std::string, Eigen::VectorXd>> points;
    if (source_ == "named") {
      for (std::size_t i = 0; i < named_.size(); ++i) points.emplace_back(named_labels_[i], named_[i]);
    } else if (source_ == "worst") {
      for (const auto& prev : ctx.previous) {
        if (prev.name != from_) continue;
        for (const auto& w : prev.worst_cases) {
          if (static_cast<std::int64_t>(points.size()) >= count_) break;
          points.emplace_back("worst:" + from_ + "#" + std::to_string(w.index),
                              Eigen::Map<const Eigen::VectorXd>(w.params.data(), static_cast<Eigen::Index>(w.params.size())));
        }
      }
    } else {
      Eigen::VectorXd u;
      for (std::int64_t i = 0; i < count_; ++i) {
        ctx.campaign.space.Draw(ctx.campaign.seed ^ 0x48494cull, static_cast<std::uint64_t>(i), &u);  // "HIL" stream
        points.emplace_back("random#" + std::to_string(i), u);
      }
    }
    std::int64_t pass = 0, fail = 0, faults = 0, agree = 0, judged = 0;
    std::map<std::size_t, std::string> run_rows;  // the summary's runs, in point order
    // Counts one stored run into the summary: those of an earlier, interrupted run of the stage
    // (--resume) as well as those flown now, so the verdicts, the probability and the criteria
    // are those of every point, not only of the points left when it resumed.
    auto count = [&](std::size_t i, const HilRunRecord& run) {
      if (run.verdict == HilVerdict::kRigFault) {
        ++faults;
      } else {
        ++judged;
        (run.verdict == HilVerdict::kPass ? pass : fail) += 1;
        agree += (run.verdict == HilVerdict::kPass) == run.model_pass ? 1 : 0;
      }
      JsonWriter row;
      row.BeginObject().Key("point").String(run.point_label).Key("verdict").String(ToString(run.verdict));
      row.Key("margin").Number(run.margin).Key("model_pass").Bool(run.model_pass).Key("model_margin").Number(run.model_margin);
      row.Key("station").String(run.station).EndObject();
      run_rows[i] = row.str();
    };
    std::vector<bool> stored(points.size(), false);
    std::vector<HilRunRecord> earlier = ctx.sink.StoredHilRuns(ctx.stage_id);
    earlier.erase(std::remove_if(earlier.begin(), earlier.end(), [&](const HilRunRecord& r) {
                    return r.point_index < 0 || static_cast<std::size_t>(r.point_index) >= points.size();
                  }), earlier.end());
    for (const HilRunRecord& r : earlier) {
      stored[static_cast<std::size_t>(r.point_index)] = true;
      count(static_cast<std::size_t>(r.point_index), r);
    }
    std::vector<std::pair<std::size_t, Eigen::VectorXd>> todo;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (!stored[i]) todo.emplace_back(i, points[i].second);
    std::int64_t done = static_cast<std::int64_t>(points.size() - todo.size());
    // One record per point, stored as its station hands it over (under the queue's lock).
    auto store = [&](std::size_t i, HilRunRecord& run) {
      const Eigen::VectorXd& u = points[i].second;
      run.point_index = static_cast<std::int64_t>(i);
      run.point_label = points[i].first;
      run.params.assign(u.data(), u.data() + u.size());
      std::string model_runs;
      const Evaluation m = EvaluatePlanOnModel(plan_, ctx.campaign, u, &model_runs);
      // The model's verdict of each run, next to the rig's: a key appended to the flier's
      // details object (the flier knows nothing of the model evaluation).
      if (!run.details_json.empty() && run.details_json.back() == '}')
        run.details_json.insert(run.details_json.size() - 1, std::string(run.details_json.size() > 2 ? "," : "") + "\"model_runs\":" + model_runs);
      run.model_pass = m.pass;
      run.model_margin = m.min_margin;
      ctx.sink.WriteHilRun(ctx.stage_id, run);
      count(i, run);
      ++done;
      if (ctx.progress) ctx.progress(ctx.stage.name, done, static_cast<std::int64_t>(points.size()));
    };
    const auto timeout = std::chrono::milliseconds(static_cast<long long>(ctx.campaign.rig.stations_down_timeout_s * 1000.0));
    const StationsOutcome flown = FlyOnStations(ctx.stations, todo, plan_, timeout, ctx.stop, store);
    JsonWriter runs;
    runs.BeginArray();
    for (const auto& [i, row] : run_rows) runs.Raw(row);
    runs.EndArray();
    JsonWriter w;
    w.BeginObject().Key("flown").Int(pass + fail + faults).Key("passed").Int(pass).Key("failed").Int(fail);
    w.Key("rig_faults").Int(faults).Key("model_agreement").Int(agree).Key("judged").Int(judged);
    if (source_ == "random" && judged > 0) {
      const auto ci = prob::ClopperPearson(pass, judged, ctx.campaign.confidence);
      w.Key("probability").Number(static_cast<double>(pass) / static_cast<double>(judged));
      w.Key("ci_lo").Number(ci.lo).Key("ci_hi").Number(ci.hi);
      w.Key("chernoff_accuracy").Number(prob::ChernoffAccuracy(judged, 1.0 - ctx.campaign.confidence));
    }
    w.Key("runs").Raw(runs.str());
    // Each station's points: those stored by an earlier run of the stage added to this run's.
    std::vector<StationTally> stations = flown.stations;
    for (const HilRunRecord& r : earlier) {
      auto it = std::find_if(stations.begin(), stations.end(), [&](const StationTally& t) { return t.name == r.station; });
      if (it == stations.end()) it = stations.insert(stations.end(), StationTally{r.station});
      ++it->points;
      if (r.verdict == HilVerdict::kRigFault) ++it->rig_faults;
    }
    w.Key("stations").BeginArray();
    for (const StationTally& t : stations) {
      // No wall times here: a stage's summary is the same for the same results (the runs'
      // wall_s are in their details).
      w.BeginObject().Key("name").String(t.name).Key("points").Int(t.points).Key("rig_faults").Int(t.rig_faults).EndObject();
    }
    w.EndArray();
    w.EndObject();
    out.summary_json = w.str();
    out.evaluations = pass + fail + faults;
    for (const auto& c : criteria_) out.criteria_pass.emplace_back(c->name(), fail == 0 && faults == 0);
    out.status = ctx.stop.load() ? StageStatus::kInterrupted : StageStatus::kCompleted;
    // Every station down for the timeout: the points left are stored as rig faults, and the run
    // ends as a failure naming the stations (the stage is stored failed, its points kept).
    if (!flown.all_down.empty() && !ctx.stop.load())
      throw std::runtime_error("hil stage '" + ctx.stage.name + "': " + flown.all_down + "; the points not flown are stored as rig faults");
    return out;
  }

 private:
  HilPlan plan_;
  std::vector<CriterionPtr> criteria_;  // plan_.criteria
  std::string source_, from_;
  std::int64_t count_ = 3;
  std::vector<Eigen::VectorXd> named_;
  std::vector<std::string> named_labels_;  // "named#i (tilt_deg=45)"
  std::string settings_;
};

}  // namespace

MethodPtr MakeHilMethod(const StageSpec& s, const CampaignSpec& c) {
  return std::make_unique<HilStage>(s, c);
}

}  // namespace clearance
