#include "clearance/prob/degradation.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace clearance::prob {
namespace {

TEST(Selection, ReproducesThePapersTable5Arithmetic) {
  // Table 5, K1: P_RSRA 88.56 %, P_RPRA 93.58 % -> P_W = 90.07 %; P_TOT = P_W + Delta P_W.
  CandidateProbabilities k1;
  k1.name = "K1";
  k1.p_stability = 0.8856;
  k1.p_performance = 0.9358;
  // Choose curve end points giving Delta P_RSRA = 100 and Delta P_RPRA = 50 (0.5 / 0.005, 0.5 / 0.01).
  k1.p_stability_rho1 = 0.990;
  k1.p_stability_rho2 = 0.985;
  k1.p_performance_rho1 = 0.99;
  k1.p_performance_rho2 = 0.98;
  const Selection s = SelectBestGain({k1}, SelectionWeights{});
  ASSERT_EQ(s.scores.size(), 1u);
  EXPECT_NEAR(s.scores[0].p_w, 0.9007, 5e-5);
  EXPECT_NEAR(s.scores[0].dp_stability, 100.0, 1e-9);
  EXPECT_NEAR(s.scores[0].dp_performance, 50.0, 1e-9);
  EXPECT_NEAR(s.scores[0].dp_w, 0.07 * 100 + 0.03 * 50, 1e-9);
  EXPECT_NEAR(s.scores[0].p_tot, s.scores[0].p_w + s.scores[0].dp_w, 1e-12);
  // Table 5 rows satisfy P_TOT = P_W / 100 + Delta P_W: K4 0.9114 + 10.8689 = 11.7803.
  EXPECT_NEAR(0.9114 + 10.8689, 11.7802, 2e-4);
}

TEST(Selection, PicksTheFlatterCurveWhenProbabilitiesTie) {
  CandidateProbabilities a, b;
  a.name = "steep";
  b.name = "flat";
  a.p_stability = b.p_stability = 0.9;
  a.p_performance = b.p_performance = 0.9;
  a.p_stability_rho1 = 0.99;
  a.p_stability_rho2 = 0.80;
  b.p_stability_rho1 = 0.99;
  b.p_stability_rho2 = 0.95;
  a.p_performance_rho1 = b.p_performance_rho1 = 0.99;
  a.p_performance_rho2 = b.p_performance_rho2 = 0.97;
  const Selection s = SelectBestGain({a, b}, SelectionWeights{});
  EXPECT_EQ(s.best, 1);
}

TEST(Selection, FlatCurveIsCappedAtTheSampleResolution) {
  EXPECT_NEAR(DegradationMeasure(0.75, 0.9, 1.25, 0.9, 1.0 / 5000), 0.5 * 5000, 1e-9);
  EXPECT_THROW(DegradationMeasure(0.75, 0.9, 1.25, 0.9, 0.0), std::invalid_argument);
  EXPECT_THROW(SelectBestGain({}, SelectionWeights{}), std::invalid_argument);
}

// Uniform x on [nom - rho (nom - lo), nom + rho (hi - nom)] with lo = 0, nom = 0.5, hi = 1 and the
// criterion |x - 0.5| <= 0.25: P(rho) = min(1, 0.5 / rho) in closed form.
TEST(Degradation, CurveFollowsTheClosedFormAndUsesCommonSamples) {
  ParameterSpace space({{"x", Distribution::Uniform(0.0, 1.0, 0.5)}, {"aero", Distribution::Gaussian(0.0, 1.0)}});
  SampleEvaluator eval = [](const Eigen::VectorXd& pi, std::vector<CriterionVerdict>& out) {
    const double m = 0.25 - std::abs(pi[0] - 0.5);
    out[0] = {m >= 0.0, m};
    out[1] = {pi[1] == 0.0, pi[1] == 0.0 ? 1.0 : -1.0};  // passes only when "aero" is frozen
  };
  DegradationOptions o;
  o.rhos = {1.5, 0.0, 0.5, 0.75, 1.0, 1.25};
  o.amplified = {0};
  o.frozen = {1};
  o.rsra.samples.fixed_n = 40000;
  o.rsra.criteria = {"band", "frozen"};
  o.rsra.jobs = 2;
  const DegradationCurve c = ComputeDegradation(space, o, EvaluatorFactory([&eval] { return eval; }));
  ASSERT_EQ(c.points.size(), 6u);
  EXPECT_EQ(c.points.front().rho, 0.0);
  for (const auto& p : c.points) {
    const double want = p.rho == 0.0 ? 1.0 : std::min(1.0, 0.5 / p.rho);
    EXPECT_NEAR(p.result.criteria[0].probability, want, 0.01) << "rho " << p.rho;
    EXPECT_EQ(p.result.criteria[1].probability, 1.0);
  }
  // Common random numbers: the curve is monotone non-increasing in rho without noise.
  for (std::size_t i = 1; i < c.points.size(); ++i) {
    EXPECT_LE(c.points[i].result.criteria[0].passes, c.points[i - 1].result.criteria[0].passes);
  }
  EXPECT_NEAR(c.ProbabilityAt(0, 1.125), 0.5 * (c.ProbabilityAt(0, 1.0) + c.ProbabilityAt(0, 1.25)), 1e-12);
  EXPECT_THROW(c.ProbabilityAt(0, 2.0), std::out_of_range);
}

}  // namespace
}  // namespace clearance::prob
