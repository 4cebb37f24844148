// hil plans: which runs a stage flies and which criteria judge them; the plan on the linear model.
#include <gtest/gtest.h>

#include <stdexcept>

#include "clearance/runner/hil.h"
#include "clearance/runner/method.h"
#include "clearance/runner/methods.h"
#include "clearance/runner/model_evaluator.h"
#include "clearance/util/error.h"

namespace clearance {
namespace {

const char* kCampaign = R"(campaign: hil-plan
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 0}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - {name: big_step, type: step_response, amplitude_rad: 0.05, duration_s: 20, overshoot_pct: 95}
  - {name: small_step, type: step_response, amplitude_rad: 0.01, duration_s: 8, overshoot_pct: 95}
  - {name: big_step_settles, type: step_response, amplitude_rad: 0.05, duration_s: 30, settling_time_s: 25}
  - {name: doublet, type: doublet_response, return_time_s: 8, peak_pct: 150}
  - {name: sweep, type: frequency_response, gain_error_db: 1, peak_db: 6}
stages:
  - {name: grid, method: grid, axes: [tilt_deg], points: 3}
)";

std::vector<YamlView> Nodes(const YamlView& list) {
  std::vector<YamlView> out;
  for (std::size_t i = 0; i < list.Size(); ++i) out.push_back(list.At(i));
  return out;
}

TEST(HilPlan, default_plan_flies_one_step_per_amplitude_for_its_longest_criterion) {
  const CampaignSpec c = ParseCampaign(kCampaign, "p.yaml");
  const HilPlan p = DefaultHilPlan(c);
  ASSERT_EQ(p.runs.size(), 2u);
  ASSERT_EQ(p.criteria.size(), 3u);  // the step_response criteria, in campaign order
  EXPECT_EQ(p.criteria[0]->name(), "big_step");
  EXPECT_EQ(p.runs[0].manoeuvre.amplitude_rad, 0.05);
  EXPECT_EQ(p.runs[0].manoeuvre.record_s(), 30.0);
  EXPECT_EQ(p.runs[0].criteria, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(p.runs[1].manoeuvre.record_s(), 8.0);
}

TEST(HilPlan, doublets_and_sweeps_are_judged_by_the_criteria_of_their_kind) {
  const CampaignSpec c = ParseCampaign(kCampaign, "p.yaml");
  const YamlView m = YamlView::Parse(
      "m: [{sweep: {amplitude_deg: 2, f0_hz: 0.05, f1_hz: 1, duration_s: 20}}, {doublet: {amplitude_deg: 3, half_period_s: 1}},"
      " {doublet: {amplitude_deg: -2, half_period_s: 2}}]", "m.yaml").Get("m");
  std::vector<ManoeuvreSpec> ms;
  for (const auto& n : Nodes(m)) ms.push_back(ParseManoeuvre(n));
  const HilPlan p = MakeHilPlan(c, ms, Nodes(m));
  ASSERT_EQ(p.runs.size(), 3u);
  ASSERT_EQ(p.criteria.size(), 2u);  // sweep, doublet: no step criteria in this stage
  EXPECT_EQ(p.criteria[0]->name(), "sweep");
  EXPECT_EQ(p.runs[1].criteria, p.runs[2].criteria);
  // The model flies the same plan: a criterion judged twice keeps its worst verdict.
  std::string runs;
  const Evaluation e = EvaluatePlanOnModel(p, c, c.space.Nominal(), &runs);
  ASSERT_EQ(e.verdicts.size(), 2u);
  EXPECT_NE(runs.find("\"kind\":\"doublet\""), std::string::npos) << runs;
  EXPECT_TRUE(e.verdicts[0].pass) << runs;  // tilt 0: 3.8 dB peak, the estimate matches the model
}

TEST(HilPlan, unjudged_or_repeated_manoeuvres_are_located_errors) {
  const CampaignSpec c = ParseCampaign(kCampaign, "p.yaml");
  auto plan = [&](const std::string& yaml) {
    const YamlView m = YamlView::Parse("m:\n" + yaml, "m.yaml").Get("m");
    std::vector<ManoeuvreSpec> ms;
    for (const auto& n : Nodes(m)) ms.push_back(ParseManoeuvre(n));
    return MakeHilPlan(c, ms, Nodes(m));
  };
  try {
    (void)plan("  - pitch_step\n  - pitch_step\n");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("listed twice"), std::string::npos) << e.what();
  }
  try {
    (void)plan("  - {doublet: {amplitude_deg: 3, half_period_s: 1, tail_s: 4}}\n");  // return_time_s 8 > tail
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_NE(std::string(e.what()).find("tail_s"), std::string::npos) << e.what();
  }
  std::string text(kCampaign);
  const auto at = text.find("  - {name: sweep");
  text.erase(at, text.find('\n', at) + 1 - at);
  const CampaignSpec no_sweep = ParseCampaign(text, "p.yaml");
  ASSERT_EQ(no_sweep.criteria.size(), 5u);
  const YamlView m = YamlView::Parse("m: [{sweep: {amplitude_deg: 2, f0_hz: 0.05, f1_hz: 1, duration_s: 20}}]", "m.yaml").Get("m");
  EXPECT_THROW(MakeHilPlan(no_sweep, {ParseManoeuvre(m.At(0))}, Nodes(m)), InputError);
}

TEST(HilPlan, model_only_stages_skip_the_manoeuvre_criteria) {
  const CampaignSpec c = ParseCampaign(kCampaign, "p.yaml");
  EXPECT_EQ(c.ModelCriterionNames(), (std::vector<std::string>{"stable", "big_step", "small_step", "big_step_settles"}));
  const ModelEvaluator model(c);
  EXPECT_EQ(model.criterion_names().size(), 4u);
  const auto methods = BuildMethods(c);
  EXPECT_EQ(methods[0]->StageCriteria(c).size(), 4u);
}

TEST(HilPlan, pitch_steps_on_the_model_give_the_model_evaluator_verdicts) {
  const CampaignSpec c = ParseCampaign(kCampaign, "p.yaml");
  const HilPlan p = DefaultHilPlan(c);
  Eigen::VectorXd u = c.space.Nominal();
  u(0) = 45.0;
  const Evaluation plan = EvaluatePlanOnModel(p, c, u, nullptr);
  const Evaluation direct = ModelEvaluator(c, p.criteria).Evaluate(u);
  ASSERT_EQ(plan.verdicts.size(), direct.verdicts.size());
  for (std::size_t i = 0; i < plan.verdicts.size(); ++i) {
    EXPECT_EQ(plan.verdicts[i].pass, direct.verdicts[i].pass);
    EXPECT_EQ(plan.verdicts[i].margin, direct.verdicts[i].margin);
  }
  EXPECT_EQ(plan.min_margin, direct.min_margin);
}

TEST(WorstOverRuns, a_criterion_keeps_its_worst_verdict_over_the_runs_that_judge_it) {
  // GIVEN three criteria, WHEN two runs judge criterion 0 and one run criterion 1,
  // THEN 0 fails with the smaller margin, 1 keeps its run's verdict, 2 (never judged) is {fail, -1}.
  WorstOverRuns w(3);
  w.Add(0, CriterionVerdict{true, 0.4});
  w.Add(1, CriterionVerdict{true, 0.7});
  w.Add(0, CriterionVerdict{false, -0.2});
  w.Add(0, CriterionVerdict{true, 0.9});
  ASSERT_EQ(w.verdicts().size(), 3u);
  EXPECT_FALSE(w.verdicts()[0].pass);
  EXPECT_EQ(w.verdicts()[0].margin, -0.2);
  EXPECT_TRUE(w.verdicts()[1].pass);
  EXPECT_EQ(w.verdicts()[1].margin, 0.7);
  EXPECT_FALSE(w.verdicts()[2].pass);
  EXPECT_EQ(w.verdicts()[2].margin, -1.0);
  EXPECT_THROW(w.Add(3, CriterionVerdict{true, 1.0}), std::out_of_range);
}

TEST(WorstOverRuns, the_first_run_is_taken_as_is_even_when_it_passes_with_a_margin_below_minus_one) {
  // The initial {fail, -1} is a placeholder, not a run: it must not cap the first verdict.
  WorstOverRuns w(1);
  w.Add(0, CriterionVerdict{true, 2.5});
  EXPECT_TRUE(w.verdicts()[0].pass);
  EXPECT_EQ(w.verdicts()[0].margin, 2.5);
  WorstOverRuns v(1);
  v.Add(0, CriterionVerdict{false, -1e300});
  EXPECT_EQ(v.verdicts()[0].margin, -1e300);
}

}  // namespace
}  // namespace clearance
