#include "clearance/runner/hil.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "clearance/lti/interconnect.h"
#include "clearance/lti/modal.h"
#include "clearance/util/json_writer.h"

namespace clearance {
namespace {
// The model trace stored beside each HIL run: sample period of the simulation and the most
// samples kept (decimated evenly).
constexpr double kModelTraceDt_s = 0.01;
constexpr std::size_t kModelTracePoints = 400;
}  // namespace

HilPlan MakeHilPlan(const CampaignSpec& campaign, const std::vector<ManoeuvreSpec>& manoeuvres,
                    const std::vector<YamlView>& nodes) {
  HilPlan plan;
  auto index_of = [&](const CriterionPtr& c) {
    auto it = std::find(plan.criteria.begin(), plan.criteria.end(), c);
    if (it != plan.criteria.end()) return static_cast<std::size_t>(it - plan.criteria.begin());
    plan.criteria.push_back(c);
    return plan.criteria.size() - 1;
  };
  for (std::size_t i = 0; i < manoeuvres.size(); ++i) {
    const ManoeuvreSpec& m = manoeuvres[i];
    const YamlView& node = nodes.at(i);
    std::vector<CriterionPtr> judging;
    for (const auto& c : campaign.criteria)
      if (c->judges(m.kind)) judging.push_back(c);
    if (judging.empty()) {
      const char* type = m.kind == ManoeuvreKind::kPitchStep ? "step_response"
                         : m.kind == ManoeuvreKind::kDoublet ? "doublet_response" : "frequency_response";
      throw node.Error(std::string("no criterion judges a ") + ToString(m.kind) + " (add a criterion of type " + type + ")");
    }
    if (m.kind == ManoeuvreKind::kPitchStep) {
      for (std::size_t j = 0; j < i; ++j)
        if (manoeuvres[j].kind == ManoeuvreKind::kPitchStep) throw node.Error("pitch_step is listed twice");
      const std::size_t first_run = plan.runs.size();
      for (const auto& c : judging) {
        auto run = std::find_if(plan.runs.begin() + static_cast<std::ptrdiff_t>(first_run), plan.runs.end(), [&](const HilPlanRun& r) {
          return r.manoeuvre.amplitude_rad == c->step_amplitude_rad();
        });
        if (run == plan.runs.end()) {
          HilPlanRun r;
          r.manoeuvre.kind = ManoeuvreKind::kPitchStep;
          r.manoeuvre.amplitude_rad = c->step_amplitude_rad();
          plan.runs.push_back(r);
          run = plan.runs.end() - 1;
        }
        run->manoeuvre.tail_s = std::max(run->manoeuvre.tail_s, c->duration_s());
        run->criteria.push_back(index_of(c));
      }
      continue;
    }
    HilPlanRun r;
    r.manoeuvre = m;
    for (const auto& c : judging) {
      const std::string why = c->CheckManoeuvre(m);
      if (!why.empty()) throw node.Error(why);
      r.criteria.push_back(index_of(c));
    }
    plan.runs.push_back(r);
  }
  return plan;
}

HilPlan DefaultHilPlan(const CampaignSpec& campaign) {
  HilPlan plan;
  bool any = false;
  for (const auto& c : campaign.criteria) any = any || c->judges(ManoeuvreKind::kPitchStep);
  if (!any) return plan;
  const YamlView none(YAML::Node(), campaign.file, "manoeuvres");
  return MakeHilPlan(campaign, {ManoeuvreSpec{}}, {none});
}

StateSpace ModelCommandResponse(const CampaignSpec& campaign, const Eigen::VectorXd& u) {
  const Eigen::VectorXd p = campaign.ToModel(u);
  const models::ClosedLoop loop = models::Close(*campaign.model, *campaign.scas, p);
  return CommandResponse(loop, campaign.command_input, campaign.response_output);
}

std::vector<CriterionVerdict> JudgeFlownRun(const HilPlan& plan, std::size_t run, const ResponseTrace& trace,
                                            const StateSpace& model, std::string* metrics_json) {
  const HilPlanRun& r = plan.runs.at(run);
  std::vector<CriterionVerdict> out;
  JsonWriter w;
  w.BeginObject();
  for (std::size_t ci : r.criteria) {
    const Criterion& c = *plan.criteria.at(ci);
    std::string metrics;
    CriterionVerdict v = c.EvaluateManoeuvre(trace, r.manoeuvre, &model, &metrics);
    if (std::isnan(v.margin)) v = {false, -1.0};
    out.push_back(v);
    w.Key(c.name()).Raw(metrics);
  }
  w.EndObject();
  if (metrics_json != nullptr) *metrics_json = w.str();
  return out;
}

Evaluation EvaluatePlanOnModel(const HilPlan& plan, const CampaignSpec& campaign, const Eigen::VectorXd& u,
                               std::string* runs_json) {
  const Eigen::VectorXd p = campaign.ToModel(u);
  const models::ClosedLoop loop = models::Close(*campaign.model, *campaign.scas, p);
  LoopPoint point;
  point.poles = Eigenvalues(loop.system.a);
  point.loop = &loop;
  point.params = &p;
  point.command_input = campaign.command_input;
  point.response_output = campaign.response_output;
  point.error_output = campaign.error_output;
  Evaluation e;
  WorstOverRuns worst(plan.criteria.size());
  JsonWriter w;
  w.BeginArray();
  for (const HilPlanRun& r : plan.runs) {
    w.BeginObject().Key("manoeuvre").Raw(ManoeuvreJson(r.manoeuvre)).Key("verdicts").BeginObject();
    for (std::size_t ci : r.criteria) {
      const Criterion& c = *plan.criteria[ci];
      std::string metrics;
      CriterionVerdict v = c.EvaluateManoeuvreOnModel(point, r.manoeuvre, &metrics);
      if (std::isnan(v.margin)) v = {false, -1e300};
      worst.Add(ci, v);  // the worst over the runs judging this criterion
      w.Key(c.name()).BeginObject().Key("pass").Bool(v.pass).Key("margin").Number(v.margin);
      w.Key("metrics").Raw(metrics).EndObject();
    }
    w.EndObject();
    // The model's own time history of the run (command and response from the onset, exact ZOH
    // simulation of the closed loop, SimulateManoeuvre), at most kModelTracePoints samples: the
    // report and the dashboard draw it over the rig's trace. None when the loop is unstable.
    const StateSpace g = CommandResponse(loop, campaign.command_input, campaign.response_output);
    if (IsStable(g.a)) {
      const ResponseTrace tr = SimulateManoeuvre(g, r.manoeuvre, r.manoeuvre.record_s(), kModelTraceDt_s);
      const std::size_t stride = std::max<std::size_t>(1, (tr.time_s.size() + kModelTracePoints - 1) / kModelTracePoints);
      std::vector<double> t, c, y;
      for (std::size_t i = 0; i < tr.time_s.size(); i += stride) {
        t.push_back(tr.time_s[i]);
        c.push_back(tr.command[i]);
        y.push_back(tr.response[i]);
      }
      w.Key("trace").BeginObject().Key("command").String(campaign.command_input).Key("response").String(campaign.response_output);
      w.Key("time_s").Numbers(t).Key("command_values").Numbers(c).Key("response_values").Numbers(y);
      // The effector commands the law sends to the plant (the closed loop's outputs named after
      // the plant's inputs; pass-through inputs such as the throttle left out), same samples.
      w.Key("effectors").BeginObject();
      const auto& outs = loop.system.output_names;
      const auto& ins = loop.system.input_names;
      for (const std::string& name : loop.plant.input_names) {
        if (std::find(outs.begin(), outs.end(), name) == outs.end() || std::find(ins.begin(), ins.end(), name) != ins.end())
          continue;
        const StateSpace effector = SelectChannels(loop.system, std::vector<int>{loop.system.InputIndex(campaign.command_input)},
                                            std::vector<int>{loop.system.OutputIndex(name)});
        const ResponseTrace et = SimulateManoeuvre(effector, r.manoeuvre, r.manoeuvre.record_s(), kModelTraceDt_s);
        std::vector<double> v;
        for (std::size_t i = 0; i < et.time_s.size(); i += stride) v.push_back(et.response[i]);
        w.Key(name).Numbers(v);
      }
      w.EndObject().EndObject();
    }
    w.EndObject();
  }
  w.EndArray();
  if (runs_json != nullptr) *runs_json = w.str();
  e.verdicts = worst.verdicts();
  Summarize(&e);
  return e;
}

}  // namespace clearance
