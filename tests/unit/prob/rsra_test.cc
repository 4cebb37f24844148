#include "clearance/prob/rsra.h"

#include <atomic>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace clearance::prob {
namespace {

// Two uniform parameters on [0, 1]^2 and the half-plane x + 2 y <= 1.2: the true probability
// is the area under y = 0.6 - x/2 over [0, 1], i.e. 0.6 - 0.25 = 0.35 (closed form).
constexpr double kTrueP = 0.35;

ParameterSpace UnitSquare() {
  return ParameterSpace({{"x", Distribution::Uniform(0.0, 1.0, 0.5)}, {"y", Distribution::Uniform(0.0, 1.0, 0.5)}});
}

void HalfPlane(const Eigen::VectorXd& pi, std::vector<CriterionVerdict>& out) {
  const double m = (1.2 - pi[0] - 2.0 * pi[1]) / std::sqrt(5.0);
  out[0] = {m >= 0.0, m};
  const double m2 = 0.9 - pi[0];  // second criterion: x <= 0.9, true probability 0.9
  out[1] = {m2 >= 0.0, m2};
}

RsraOptions Options(std::int64_t n, std::uint64_t seed, int jobs) {
  RsraOptions o;
  o.samples.fixed_n = n;
  o.seed = seed;
  o.jobs = jobs;
  o.keep_worst = 5;
  o.criteria = {"half_plane", "x_le_0.9"};
  return o;
}

TEST(Rsra, EmpiricalProbabilityOfAHalfPlaneIsInsideItsIntervalAtTheStatedRate) {
  // GIVEN 400 independent sample sets of N = 600 at 95 % confidence
  const int kSeeds = 400;
  int covered = 0;
  int within_chernoff = 0;
  for (int s = 0; s < kSeeds; ++s) {
    RsraOptions o = Options(600, 1000 + static_cast<std::uint64_t>(s), 1);
    o.chernoff_delta = 0.05;
    const RsraResult r = RunRsra(UnitSquare(), o, SampleEvaluator(HalfPlane));
    const CriterionEstimate& e = r.criteria[0];
    if (e.interval.lo <= kTrueP && kTrueP <= e.interval.hi) ++covered;
    if (std::abs(e.probability - kTrueP) <= e.chernoff_accuracy) ++within_chernoff;
  }
  // THEN Clopper-Pearson covers at least ~95 % (it is conservative; binomial sd of the rate is 1.1 %)
  const double rate = static_cast<double>(covered) / kSeeds;
  EXPECT_GE(rate, 0.92);
  EXPECT_LE(rate, 0.995);  // but not trivially always (the interval is not absurdly wide)
  // AND the Chernoff accuracy holds at least at rate 1 - delta
  EXPECT_GE(static_cast<double>(within_chernoff) / kSeeds, 0.95);
}

TEST(Rsra, LargeSampleConvergesToTheClosedFormProbability) {
  const RsraResult r = RunRsra(UnitSquare(), Options(200000, 5, 2), SampleEvaluator(HalfPlane));
  EXPECT_NEAR(r.criteria[0].probability, kTrueP, 0.004);
  EXPECT_NEAR(r.criteria[1].probability, 0.9, 0.003);
  EXPECT_LE(r.all.passes, std::min(r.criteria[0].passes, r.criteria[1].passes));
  EXPECT_EQ(r.num_samples, 200000);
}

TEST(Rsra, ResultsAreIdenticalForAnyJobsCount) {
  const RsraResult a = RunRsra(UnitSquare(), Options(20000, 77, 1), SampleEvaluator(HalfPlane));
  for (int jobs : {2, 3, 7}) {
    const RsraResult b = RunRsra(UnitSquare(), Options(20000, 77, jobs), SampleEvaluator(HalfPlane));
    ASSERT_EQ(a.criteria.size(), b.criteria.size());
    for (std::size_t c = 0; c < a.criteria.size(); ++c) {
      EXPECT_EQ(a.criteria[c].passes, b.criteria[c].passes);
      EXPECT_EQ(a.criteria[c].min_margin, b.criteria[c].min_margin);
      ASSERT_EQ(a.criteria[c].worst.size(), b.criteria[c].worst.size());
      for (std::size_t w = 0; w < a.criteria[c].worst.size(); ++w) {
        EXPECT_EQ(a.criteria[c].worst[w].index, b.criteria[c].worst[w].index);
        EXPECT_EQ(a.criteria[c].worst[w].pi, b.criteria[c].worst[w].pi);
      }
    }
    EXPECT_EQ(a.all.passes, b.all.passes);
  }
}

TEST(Rsra, KeepsTheLowestMarginFailingSamplesInOrder) {
  const RsraResult r = RunRsra(UnitSquare(), Options(5000, 3, 2), SampleEvaluator(HalfPlane));
  const auto& worst = r.criteria[0].worst;
  ASSERT_EQ(worst.size(), 5u);
  for (std::size_t i = 0; i < worst.size(); ++i) {
    EXPECT_LT(worst[i].margin, 0.0);
    // The margin is recomputed from the stored parameter vector.
    EXPECT_NEAR(worst[i].margin, (1.2 - worst[i].pi[0] - 2.0 * worst[i].pi[1]) / std::sqrt(5.0), 1e-15);
    if (i > 0) {
      EXPECT_LE(worst[i - 1].margin, worst[i].margin);
    }
  }
  // The most violating point of the square is (1, 1) with margin -1.8/sqrt 5 = -0.805.
  EXPECT_NEAR(worst[0].margin, -1.8 / std::sqrt(5.0), 0.03);
  EXPECT_EQ(worst[0].margin, r.criteria[0].min_margin);
}

TEST(Rsra, ChernoffSampleSizeAndAccuracyAreReported) {
  RsraOptions o = Options(0, 1, 1);
  o.samples.epsilon = 0.0145;
  o.samples.delta = 0.0145;
  const RsraResult r = RunRsra(UnitSquare(), o, SampleEvaluator(HalfPlane));
  EXPECT_EQ(r.num_samples, 11717);
  EXPECT_NEAR(r.criteria[0].chernoff_accuracy, 0.0145, 1e-6);
}

TEST(Rsra, EvaluatorExceptionsPropagateAndBadOptionsThrow) {
  SampleEvaluator bad = [](const Eigen::VectorXd&, std::vector<CriterionVerdict>&) {
    throw std::runtime_error("model failed");
  };
  EXPECT_THROW(RunRsra(UnitSquare(), Options(5000, 1, 2), bad), std::runtime_error);
  RsraOptions o = Options(10, 1, 0);
  EXPECT_THROW(RunRsra(UnitSquare(), o, SampleEvaluator(HalfPlane)), std::invalid_argument);
  o = Options(10, 1, 1);
  o.criteria.clear();
  EXPECT_THROW(RunRsra(UnitSquare(), o, SampleEvaluator(HalfPlane)), std::invalid_argument);
}

TEST(Rsra, FactoryIsCalledOncePerWorker) {
  std::atomic<int> made{0};
  EvaluatorFactory f = [&made]() {
    ++made;
    return SampleEvaluator(HalfPlane);
  };
  RunRsra(UnitSquare(), Options(10000, 1, 2), f);
  EXPECT_EQ(made.load(), 2);
}

}  // namespace
}  // namespace clearance::prob
