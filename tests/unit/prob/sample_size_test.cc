#include "clearance/prob/sample_size.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace clearance::prob {
namespace {

// Hand-computed: ln(2/0.0145) = 4.926750..., / (2 * 0.0145^2 = 4.205e-4) = 11716.41 -> 11717,
// the figure the reference JSON note gives (the paper's 5000 used log10: 2.1397/4.205e-4 = 5088).
TEST(SampleSize, ChernoffMatchesHandComputedMh1000Value) {
  EXPECT_EQ(ChernoffSampleSize(0.0145, 0.0145), 11717);
}

// ln(2/0.05)/(2*0.01^2) = 3.68888/2e-4 = 18444.4 -> 18445; ln(2/0.001)/(2*0.02^2) = 7.6009/8e-4 = 9501.1 -> 9502.
TEST(SampleSize, ChernoffOtherHandValues) {
  EXPECT_EQ(ChernoffSampleSize(0.01, 0.05), 18445);
  EXPECT_EQ(ChernoffSampleSize(0.02, 0.001), 9502);
  // Halving epsilon quadruples N (up to the ceiling).
  EXPECT_NEAR(static_cast<double>(ChernoffSampleSize(0.005, 0.05)), 4.0 * 18444.4, 4.0);
}

// ln(1/3e-4) = 8.111728; -ln(1 - 4e-5) = 4.0000800e-5; ratio 202789.2 -> 202790 (paper: "200,000").
TEST(SampleSize, LogOverLogMatchesPaperRgsSettings) {
  const auto n = LogOverLogSampleSize(4e-5, 3e-4);
  EXPECT_EQ(n, 202790);
  // ln(1/0.01)/ln(1/0.99) = 4.60517/0.0100503 = 458.2 -> 459.
  EXPECT_EQ(LogOverLogSampleSize(0.01, 0.01), 459);
}

TEST(SampleSize, ChernoffAccuracyInvertsTheBound) {
  const double eps = ChernoffAccuracy(11717, 0.0145);
  EXPECT_LE(eps, 0.0145);
  EXPECT_NEAR(eps, 0.0145, 1e-6);
  EXPECT_NEAR(ChernoffAccuracy(5000, 0.0145), std::sqrt(std::log(2.0 / 0.0145) / 10000.0), 1e-15);
}

TEST(SampleSize, RejectsOutOfRangeArguments) {
  EXPECT_THROW(ChernoffSampleSize(0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(ChernoffSampleSize(0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(LogOverLogSampleSize(-1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(ChernoffAccuracy(0, 0.1), std::invalid_argument);
  EXPECT_THROW(ClopperPearson(5, 4, 0.95), std::invalid_argument);
  EXPECT_THROW(ClopperPearson(1, 4, 1.0), std::invalid_argument);
}

// Exact binomial tail sums by direct summation (independent of the beta function code).
double BinomUpperTail(int k, int n, double p) {  // P(X >= k)
  double s = 0.0;
  for (int i = k; i <= n; ++i) {
    s += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) + i * std::log(p) +
                  (n - i) * std::log1p(-p));
  }
  return s;
}
double BinomLowerTail(int k, int n, double p) {  // P(X <= k)
  return 1.0 - BinomUpperTail(k + 1, n, p);
}

TEST(ClopperPearson, EndsSolveTheExactBinomialTailEquations) {
  for (int n : {5, 20, 57, 200}) {
    for (int k = 1; k < n; k += std::max(1, n / 7)) {
      const ProbabilityInterval ci = ClopperPearson(k, n, 0.95);
      // lo: P(X >= k | lo) = 0.025;  hi: P(X <= k | hi) = 0.025.
      EXPECT_NEAR(BinomUpperTail(k, n, ci.lo), 0.025, 1e-10) << "n=" << n << " k=" << k;
      EXPECT_NEAR(BinomLowerTail(k, n, ci.hi), 0.025, 1e-10) << "n=" << n << " k=" << k;
      EXPECT_LT(ci.lo, static_cast<double>(k) / n);
      EXPECT_GT(ci.hi, static_cast<double>(k) / n);
    }
  }
}

TEST(ClopperPearson, ZeroAndAllSuccessesHaveClosedForms) {
  // k = 0: hi = 1 - (alpha/2)^(1/n); k = n: lo = (alpha/2)^(1/n).  n = 10: 0.308497...
  const ProbabilityInterval z = ClopperPearson(0, 10, 0.95);
  EXPECT_EQ(z.lo, 0.0);
  EXPECT_NEAR(z.hi, 0.30849710781876083, 1e-12);
  const ProbabilityInterval a = ClopperPearson(10, 10, 0.95);
  EXPECT_NEAR(a.lo, 0.69150289218123917, 1e-12);
  EXPECT_EQ(a.hi, 1.0);
}

TEST(ClopperPearson, LargeSampleIsCloseToTheNormalApproximation) {
  // n = 11717, k = 10000: p = 0.85346; Wald half-width 1.96 sqrt(p(1-p)/n) = 0.006402.
  const ProbabilityInterval ci = ClopperPearson(10000, 11717, 0.95);
  const double p = 10000.0 / 11717.0;
  const double half = 1.959963984540054 * std::sqrt(p * (1 - p) / 11717.0);
  EXPECT_NEAR(ci.hi - ci.lo, 2.0 * half, 2e-4);
  EXPECT_NEAR(BinomUpperTail(10000, 11717, ci.lo), 0.025, 1e-9);
}

TEST(IncompleteBeta, MatchesClosedForms) {
  // I_x(1, b) = 1 - (1-x)^b; I_x(a, 1) = x^a; I_x(2, 2) = 3x^2 - 2x^3.
  for (double x : {0.01, 0.3, 0.5, 0.77, 0.999}) {
    EXPECT_NEAR(RegularizedIncompleteBeta(1.0, 3.5, x), 1.0 - std::pow(1.0 - x, 3.5), 1e-14);
    EXPECT_NEAR(RegularizedIncompleteBeta(2.5, 1.0, x), std::pow(x, 2.5), 1e-14);
    EXPECT_NEAR(RegularizedIncompleteBeta(2.0, 2.0, x), 3 * x * x - 2 * x * x * x, 1e-14);
  }
  for (double x : {0.01, 0.3, 0.5, 0.77, 0.9}) {
    const double p = RegularizedIncompleteBeta(3.0, 7.0, x);
    EXPECT_NEAR(InverseRegularizedIncompleteBeta(3.0, 7.0, p), x, 1e-12);
  }
}

}  // namespace
}  // namespace clearance::prob
