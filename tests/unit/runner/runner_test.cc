// Runner: stages run in order into the sink, results do not depend on --jobs, a stopped run
// resumes without redoing or duplicating work.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include <nlohmann/json.hpp>

#include "clearance/lti/modal.h"
#include "clearance/results/memory_sink.h"
#include "clearance/runner/hil.h"
#include "clearance/runner/model_evaluator.h"
#include "clearance/runner/runner.h"

namespace clearance {
namespace {

const char* kGrid = R"(campaign: qtw-grid
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - {name: damped, type: d_region, region: [{sector: {zeta_min: 0.3}}]}
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [tilt_deg, M_w_scale], points: 21, batch: 50}
)";

RunResult RunIt(const CampaignSpec& spec, MemorySink& sink, int jobs, const std::atomic<bool>* stop = nullptr,
              bool resume = false, ProgressFn progress = nullptr, std::vector<RigStation> stations = {}) {
  const auto methods = BuildMethods(spec);
  RunOptions o;
  o.jobs = jobs;
  o.stop = stop;
  o.resume = resume;
  o.progress = std::move(progress);
  o.stations = std::move(stations);
  return RunCampaign(spec, methods, sink, o);
}

TEST(Runner, GridStoresEveryNodeWithIndependentlyCheckedVerdicts) {
  const CampaignSpec spec = ParseCampaign(kGrid, "grid.yaml");
  MemorySink sink;
  const RunResult r = RunIt(spec, sink, 2);
  ASSERT_EQ(r.status, CampaignStatus::kCompleted);
  ASSERT_EQ(r.stages.size(), 2u);
  const auto samples = sink.samples(r.stages[1].stage_id);
  ASSERT_EQ(samples.size(), 21u * 21u);
  // Check each node against the spectral abscissa and damping of the closed loop built
  // directly from the model (not through the criteria library).
  int checked_fail = 0;
  for (const auto& [index, s] : samples) {
    const int i = static_cast<int>(index % 21), j = static_cast<int>(index / 21);
    EXPECT_DOUBLE_EQ(s.params[0], 90.0 * i / 20);
    EXPECT_DOUBLE_EQ(s.params[1], 3.0 * j / 20);
    Eigen::VectorXd u(2);
    u << s.params[0], s.params[1];
    const auto loop = models::Close(*spec.model, *spec.scas, spec.ToModel(u));
    const Eigen::VectorXcd poles = Eigenvalues(loop.system.a);
    double abscissa = -1e300, min_zeta = 1.0;
    for (Eigen::Index k = 0; k < poles.size(); ++k) {
      abscissa = std::max(abscissa, poles(k).real());
      if (std::abs(poles(k)) > 0) min_zeta = std::min(min_zeta, -poles(k).real() / std::abs(poles(k)));
    }
    EXPECT_EQ(s.verdicts[0].pass, abscissa < 0) << "node " << index;
    EXPECT_NEAR(s.verdicts[0].margin, -abscissa, 1e-9) << "node " << index;
    EXPECT_EQ(s.verdicts[1].pass, min_zeta > 0.3) << "node " << index;
    EXPECT_EQ(s.pass, s.verdicts[0].pass && s.verdicts[1].pass);
    checked_fail += s.pass ? 0 : 1;
  }
  EXPECT_GT(checked_fail, 0) << "the grid must contain failing nodes for the test to mean anything";
  EXPECT_LT(checked_fail, 21 * 21);
  // Worst cases are failing nodes, lowest margin first.
  const auto& worst = r.stages[1].worst_cases;
  ASSERT_FALSE(worst.empty());
  for (std::size_t k = 1; k < worst.size(); ++k) EXPECT_LE(worst[k - 1].min_margin, worst[k].min_margin);
  for (const auto& w : worst) EXPECT_FALSE(w.pass);
}

TEST(Runner, ResultsAreIdenticalForAnyJobs) {
  const CampaignSpec spec = ParseCampaign(kGrid, "grid.yaml");
  MemorySink a, b;
  const RunResult ra = RunIt(spec, a, 1);
  const RunResult rb = RunIt(spec, b, 2);
  const auto sa = a.samples(ra.stages[1].stage_id);
  const auto sb = b.samples(rb.stages[1].stage_id);
  ASSERT_EQ(sa.size(), sb.size());
  for (const auto& [idx, s] : sa) {
    const auto& t = sb.at(idx);
    ASSERT_EQ(s.params, t.params);
    for (std::size_t k = 0; k < s.verdicts.size(); ++k) {
      EXPECT_EQ(s.verdicts[k].pass, t.verdicts[k].pass);
      EXPECT_EQ(s.verdicts[k].margin, t.verdicts[k].margin);  // bit-identical
    }
  }
  EXPECT_EQ(ra.stages[1].summary_json, rb.stages[1].summary_json);
}

TEST(Runner, StoppedRunResumesWithoutGapsOrDuplicates) {
  const CampaignSpec spec = ParseCampaign(kGrid, "grid.yaml");
  MemorySink sink;
  std::atomic<bool> stop{false};
  // Stop as soon as the grid stage reported its first batch.
  const RunResult first = RunIt(spec, sink, 1, &stop, false, [&](const std::string& stage, std::int64_t done, std::int64_t) {
    if (stage == "grid" && done > 0) stop = true;
  });
  EXPECT_EQ(first.status, CampaignStatus::kInterrupted);
  const auto stages = sink.Stages(first.campaign_id);
  ASSERT_EQ(stages.size(), 2u);
  const std::size_t stored_after_stop = sink.samples(stages[1].id).size();
  EXPECT_GT(stored_after_stop, 0u);
  EXPECT_LT(stored_after_stop, 441u);

  std::atomic<bool> never{false};
  const RunResult second = RunIt(spec, sink, 2, &never, true);
  EXPECT_TRUE(second.resumed);
  EXPECT_EQ(second.campaign_id, first.campaign_id);
  EXPECT_EQ(second.status, CampaignStatus::kCompleted);
  const auto samples = sink.samples(stages[1].id);
  ASSERT_EQ(samples.size(), 441u);
  std::int64_t expect = 0;
  for (const auto& [idx, s] : samples) EXPECT_EQ(idx, expect++);
  // The resumed summary equals that of an uninterrupted run.
  MemorySink fresh;
  const RunResult clean = RunIt(spec, fresh, 1);
  EXPECT_EQ(second.stages[1].summary_json, clean.stages[1].summary_json);
}

// A rig station whose verdict is a function of the point: pass when tilt_deg < 45, margin
// (45 - tilt) / 45; as a lockstep rig's, the record does not depend on when the point is flown.
class TiltFlier final : public PointFlier {
 public:
  HilRunRecord Fly(const Eigen::VectorXd& u, const HilPlan&) override {
    HilRunRecord r;
    r.margin = (45.0 - u(0)) / 45.0;
    r.verdict = r.margin > 0 ? HilVerdict::kPass : HilVerdict::kFail;
    return r;
  }
};

const char* kHil = R"(campaign: hil-resume
seed: 5
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - {name: pitch_step, type: step_response, amplitude_rad: 0.05, duration_s: 10, dt_s: 0.05, overshoot_pct: 70, settling_time_s: 30}
stages:
  - {name: hil, method: hil, points: random, count: 12}
rig:
  mode: inprocess
)";

// GIVEN a random-point hil stage stopped after some points WHEN it is resumed THEN its summary
// (passed, failed, the probability and its interval, the runs, the criteria verdict) counts
// every point, the earlier run's too, and equals an uninterrupted run's.
TEST(Runner, AResumedHilStageCountsThePointsStoredBeforeTheStop) {
  const CampaignSpec spec = ParseCampaign(kHil, "hil.yaml");
  TiltFlier flier;
  auto run = [&](MemorySink& sink, const std::atomic<bool>* stop, bool resume, ProgressFn progress) {
    return RunIt(spec, sink, 1, stop, resume, std::move(progress), {RigStation{"rig", &flier}});
  };
  MemorySink clean_sink;
  const RunResult clean = run(clean_sink, nullptr, false, nullptr);
  ASSERT_EQ(clean.status, CampaignStatus::kCompleted);
  const auto counted = nlohmann::json::parse(clean.stages[0].summary_json);
  ASSERT_EQ(counted["flown"], 12);
  ASSERT_GT(counted["failed"].get<int>(), 0) << "the points must include failing ones for the test to mean anything";
  ASSERT_GT(counted["passed"].get<int>(), 0);

  MemorySink sink;
  std::atomic<bool> stop{false};
  const RunResult first = run(sink, &stop, false, [&](const std::string& stage, std::int64_t done, std::int64_t) {
    if (stage == "hil" && done >= 5) stop = true;
  });
  ASSERT_EQ(first.status, CampaignStatus::kInterrupted);
  const auto stages = sink.Stages(first.campaign_id);
  ASSERT_EQ(stages.size(), 1u);
  const std::size_t before = sink.StoredHilRuns(stages[0].id).size();
  ASSERT_GE(before, 5u);
  ASSERT_LT(before, 12u);
  int failed_before = 0;
  for (const auto& r : sink.StoredHilRuns(stages[0].id)) failed_before += r.verdict == HilVerdict::kFail ? 1 : 0;
  ASSERT_GT(failed_before, 0) << "a failing point must be among those stored before the stop";
  const RunResult second = run(sink, nullptr, true, nullptr);
  ASSERT_EQ(second.status, CampaignStatus::kCompleted);
  EXPECT_EQ(sink.StoredHilRuns(stages[0].id).size(), 12u);
  EXPECT_EQ(second.stages[0].evaluations, 12);
  EXPECT_EQ(nlohmann::json::parse(second.stages[0].summary_json), counted);
  EXPECT_EQ(second.stages[0].criteria_pass, clean.stages[0].criteria_pass);
}

}  // namespace
TEST(Runner, PolynomialStageSettingsAreCheckedWhereTheyAreWritten) {
  const std::string map = "  - {name: map, method: polynomial, axes: [tilt_deg, M_w_scale], criterion: stable";
  auto with = [&](const std::string& extra) {
    std::string text = kGrid;
    text += map + extra + "}\n";
    return ParseCampaign(text, "poly.yaml");
  };
  // The conservative setting is accepted and echoed in the stage settings.
  const auto ok = BuildMethods(with(", min_cleared_side: 0, rouche_ratio: 0"));
  EXPECT_NE(ok.back()->SettingsJson().find("\"min_cleared_side\":0"), std::string::npos) << ok.back()->SettingsJson();
  EXPECT_NE(ok.back()->SettingsJson().find("\"rouche_ratio\":0"), std::string::npos) << ok.back()->SettingsJson();
  // Out-of-range values name the file, line and key.
  for (const auto& [extra, key] : {std::pair<std::string, std::string>{", min_cleared_side: -1", "min_cleared_side"},
                                   {", rouche_ratio: 1.5", "rouche_ratio"}}) {
    try {
      BuildMethods(with(extra));
      ADD_FAILURE() << extra << " accepted";
    } catch (const std::exception& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("poly.yaml:13:"), std::string::npos) << what;
      EXPECT_NE(what.find(key), std::string::npos) << what;
    }
  }
  // An axis given twice is refused where the axes are written (the map's box is a subspace).
  try {
    BuildMethods(ParseCampaign(std::string(kGrid) + "  - {name: map, method: polynomial, axes: [tilt_deg, tilt_deg], criterion: stable}\n", "poly.yaml"));
    ADD_FAILURE() << "repeated axis accepted";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("poly.yaml:13:"), std::string::npos) << what;
    EXPECT_NE(what.find("axis 'tilt_deg' is given twice"), std::string::npos) << what;
  }
}

TEST(Runner, StudiesThatNeedAModelsOwnDataAreRefusedForAnotherModelWithTheOfferingModel) {
  auto with = [](const std::string& stage) { return ParseCampaign(std::string(kGrid) + "  - " + stage + "\n", "studies.yaml"); };
  // GIVEN the QTW campaign: its own study is accepted
  EXPECT_NO_THROW(BuildMethods(with("{name: rob, method: mu, study: qtw_robustness}")));
  // WHEN an MH1000 study or workflow is asked for THEN the error names the line and the model that offers it
  for (const auto& [stage, message] :
       {std::pair<std::string, std::string>{"{name: lft, method: mu, study: parametric}", "study parametric is available for model mh1000"},
        {"{name: mc, method: probabilistic, workflow: mh1000, samples: 10}", "workflow mh1000 needs model mh1000"}}) {
    try {
      BuildMethods(with(stage));
      ADD_FAILURE() << stage << " accepted";
    } catch (const std::exception& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("studies.yaml:13:"), std::string::npos) << what;
      EXPECT_NE(what.find(message), std::string::npos) << what;
    }
  }
}

}  // namespace clearance
