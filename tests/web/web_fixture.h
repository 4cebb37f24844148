#pragma once
// Test data for the web tests: a real SQLite file filled through clearrig::db::SqliteStore (the
// same ResultSink the runner writes through), with one stage per method and values chosen so the
// expected JSON can be written down by hand.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "clearance/campaign/campaign_hash.h"
#include "clearance/results/records.h"
#include "db/sqlite_store.h"
#include "tests/support/temp_dir.h"

namespace clearrig::web::testing {

using TempDir = clearrig::test_support::TempDir;

/// Ids of what FillDemo() stored.
struct DemoIds {
  std::int64_t campaign = 0;  ///< the "demo" campaign (newest)
  std::int64_t older = 0;     ///< an older, completed campaign with no stages
  std::int64_t poly = 0;      ///< polynomial stage: 9 boxes over a, b, c
  std::int64_t grid = 0;      ///< grid stage: 5 x 4 cells over a, b
  std::int64_t prob = 0;      ///< probabilistic stage: 40 samples, 3 probability points
  std::int64_t mu = 0;        ///< mu stage: curves s_wc and inv_ws at 20 frequencies
  std::int64_t hil = 0;       ///< HIL stage with two runs
  std::int64_t hil_run = 0;   ///< the first HIL run (trace of 50 steps)
};

inline clearance::StageRecord DemoStage(std::int64_t campaign, int index, const std::string& name,
                                        clearance::MethodKind method,
                                        std::vector<std::string> params) {
  clearance::StageRecord s;
  s.campaign_id = campaign;
  s.index = index;
  s.name = name;
  s.method = method;
  s.parameter_names = params;
  const std::vector<double> lo = {0.0, 0.0, -1.0}, hi = {4.0, 4.0, 1.0}, nom = {2.0, 2.0, 0.0};
  for (std::size_t k = 0; k < params.size(); ++k) {
    s.parameter_lo.push_back(lo[k]);
    s.parameter_hi.push_back(hi[k]);
    s.parameter_nominal.push_back(nom[k]);
  }
  s.criterion_names = {"stab"};
  return s;
}

/// Label of full-height polynomial box i (0..6): cleared, not_cleared, undetermined in turn.
inline clearance::BoxLabel DemoBoxLabel(int i) {
  return static_cast<clearance::BoxLabel>(i % 3);
}

/// Fills `store` with the demo data and returns the ids.
inline DemoIds FillDemo(clearance::ResultSink& store) {
  using namespace clearance;
  DemoIds ids;
  CampaignRecord older;
  older.name = "older";
  older.text = "name: older\n";
  older.text_hash = HashCampaignText(older.text);
  ids.older = store.BeginCampaign(older);
  store.FinishCampaign(ids.older, CampaignStatus::kCompleted);

  CampaignRecord c;
  c.name = "demo";
  c.text = "name: demo\nseed: 7\n";
  c.text_hash = HashCampaignText(c.text);
  c.seed = 7;
  ids.campaign = store.BeginCampaign(c);
  store.UpdateProgress(ids.campaign, 25, 100);

  // Polynomial: a 4 x 2 layout of unit boxes in (a, b) with b in [0, 2] ... [2, 4] steps of 2;
  // boxes 0..6 span all of c; the eighth cell (a in [3,4], b in [2,4]) is split along c at -0.5.
  ids.poly = store.BeginStage(DemoStage(ids.campaign, 0, "poly", MethodKind::kPolynomial,
                                        {"a", "b", "c"}));
  std::vector<BoxRecord> boxes;
  for (int i = 0; i < 7; ++i) {
    BoxRecord b;
    b.index = i;
    b.lo = {double(i % 4), 2.0 * (i / 4), -1.0};
    b.hi = {double(i % 4) + 1.0, 2.0 * (i / 4) + 2.0, 1.0};
    b.label = DemoBoxLabel(i);
    b.margin = 0.1 * i;
    b.fit_error = 0.01;
    b.depth = 2;
    boxes.push_back(b);
  }
  BoxRecord low{7, {3.0, 2.0, -1.0}, {4.0, 4.0, -0.5}, BoxLabel::kNotCleared, -0.3, 0.02, 3};
  BoxRecord high{8, {3.0, 2.0, -0.5}, {4.0, 4.0, 1.0}, BoxLabel::kCleared, 0.4, 0.02, 3};
  boxes.push_back(low);
  boxes.push_back(high);
  store.WriteBoxes(ids.poly, boxes);
  store.FinishStage(ids.poly, StageStatus::kCompleted, R"({"cleared_fraction":0.5})", 9);

  // Grid: a in {0..4}, b in {0..3}; margin 4.5 - a - b, pass iff margin > 0.
  ids.grid = store.BeginStage(DemoStage(ids.campaign, 1, "grid", MethodKind::kGrid, {"a", "b"}));
  std::vector<SampleRecord> cells;
  for (int a = 0; a <= 4; ++a)
    for (int b = 0; b <= 3; ++b) {
      SampleRecord s;
      s.index = a * 4 + b;
      s.params = {double(a), double(b)};
      s.min_margin = 4.5 - a - b;
      s.pass = s.min_margin > 0;
      s.verdicts = {{s.pass, s.min_margin}};
      cells.push_back(s);
    }
  store.WriteSamples(ids.grid, cells);
  store.FinishStage(ids.grid, StageStatus::kCompleted, "{}", 20);

  // Probabilistic: 40 samples on a diagonal, margin 1 - 0.05 * i (fails from i = 21 on);
  // probability of "all" at rho 1, 1.5, 2.
  ids.prob = store.BeginStage(DemoStage(ids.campaign, 2, "prob", MethodKind::kProbabilistic,
                                        {"a", "b"}));
  std::vector<SampleRecord> samples;
  for (int i = 0; i < 40; ++i) {
    SampleRecord s;
    s.index = i;
    s.params = {0.1 * i, 4.0 - 0.1 * i};
    s.min_margin = 1.0 - 0.05 * i;
    s.pass = s.min_margin > 0;
    s.verdicts = {{s.pass, s.min_margin}};
    samples.push_back(s);
  }
  store.WriteSamples(ids.prob, samples);
  std::vector<ProbabilityRecord> probs;
  const double rhos[] = {1.0, 1.5, 2.0};
  const std::int64_t passes[] = {1000, 950, 800};
  for (int k = 0; k < 3; ++k) {
    ProbabilityRecord p;
    p.criterion = "all";
    p.rho = rhos[k];
    p.n = 1000;
    p.passes = passes[k];
    p.p_hat = passes[k] / 1000.0;
    p.ci_lo = p.p_hat - 0.02;
    p.ci_hi = std::min(1.0, p.p_hat + 0.02);
    p.confidence = 0.95;
    p.chernoff_eps = 0.043;
    probs.push_back(p);
  }
  store.WriteProbabilities(ids.prob, probs);
  store.FinishStage(ids.prob, StageStatus::kCompleted, "{}", 40);

  // mu: |S_wc| = w / sqrt(1 + w^2) and 1/|W_S| = 2 w / sqrt(0.25 + w^2) on 20 log-spaced points.
  ids.mu = store.BeginStage(DemoStage(ids.campaign, 3, "mu", MethodKind::kMu, {"a"}));
  std::vector<MuPointRecord> mu;
  for (int i = 0; i < 20; ++i) {
    const double w = std::pow(10.0, -2.0 + 4.0 * i / 19.0);
    mu.push_back({"tilt_15/baseline/WP0", "s_wc", w, w / std::sqrt(1 + w * w), std::nan("")});
    mu.push_back({"tilt_15/baseline/WP0", "inv_ws", w, 2 * w / std::sqrt(0.25 + w * w),
                  std::nan("")});
  }
  store.WriteMu(ids.mu, mu);
  store.FinishStage(ids.mu, StageStatus::kCompleted, "{}", 20);

  // HIL: two runs; run 0 has a 50-step trace theta = 0.01 * step.
  ids.hil = store.BeginStage(DemoStage(ids.campaign, 4, "hil", MethodKind::kHil, {"a", "b"}));
  for (int k = 0; k < 2; ++k) {
    HilRunRecord r;
    r.point_index = k;
    r.point_label = k == 0 ? "worst:grid#19" : "nominal";
    r.params = {4.0, 3.0 - k};
    r.verdict = k == 0 ? HilVerdict::kFail : HilVerdict::kPass;
    r.margin = k == 0 ? -2.5 : 0.5;
    r.verdicts = {{k != 0, r.margin}};
    r.model_pass = k != 0;
    r.model_margin = k == 0 ? -2.4 : 0.6;
    r.station = k == 0 ? "bench-a" : "bench-b";
    r.channel_names = {"theta_rad", "q_rad_s"};
    for (int step = 0; step < 50; ++step)
      r.trace.push_back({step, 0.01 * step, {0.01 * step, 0.5}});
    const std::int64_t id = store.WriteHilRun(ids.hil, r);
    if (k == 0) ids.hil_run = id;
  }
  store.FinishStage(ids.hil, StageStatus::kCompleted, "{}", 2);
  return ids;
}

}  // namespace clearrig::web::testing
