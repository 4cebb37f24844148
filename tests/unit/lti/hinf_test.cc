#include "clearance/lti/hinf.h"

#include <cmath>
#include <complex>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "clearance/lti/freq_response.h"
#include "clearance/lti/interconnect.h"
#include "tests/unit/lti/lti_test_util.h"

namespace clearance {
namespace {

using testing::Lag;
using testing::RandomSystem;
using testing::SecondOrder;
using testing::Ss;

TEST(HinfNorm, FirstOrderLagPeaksAtZero) {
  const HinfResult r = HinfNorm(Lag(1, 0.25));
  EXPECT_NEAR(r.value, 4.0, 1e-6 * 4.0);
  EXPECT_NEAR(r.peak_rad_s, 0.0, 1e-9);
  EXPECT_TRUE(r.stable);
}

class Resonance : public ::testing::TestWithParam<double> {};

TEST_P(Resonance, SecondOrderPeakMatchesFormula) {
  // 1/(s^2 + 2 zeta wn s + wn^2): peak 1/(2 zeta sqrt(1-zeta^2) wn^2) at wn sqrt(1 - 2 zeta^2).
  const double zeta = GetParam(), wn = 2.0;
  const HinfResult r = HinfNorm(SecondOrder(wn, zeta, 1.0 / (wn * wn)));
  const double expected = 1.0 / (2.0 * zeta * std::sqrt(1 - zeta * zeta) * wn * wn);
  EXPECT_NEAR(r.value, expected, 1e-6 * expected);
  EXPECT_LE(r.value, expected * (1 + 1e-12));  // a lower bound attained at peak_rad_s
  EXPECT_NEAR(r.peak_rad_s, wn * std::sqrt(1 - 2 * zeta * zeta), 1e-3 * wn);
  EXPECT_LT(r.iterations, 15);
}

INSTANTIATE_TEST_SUITE_P(Dampings, Resonance, ::testing::Values(0.001, 0.01, 0.05, 0.2, 0.5, 0.7));

TEST(HinfNorm, MimoDiagonalTakesLargestChannel) {
  const StateSpace g = Append(SecondOrder(1.0, 0.1), Lag(3, 1));  // peaks 1/(0.2 sqrt(0.99)) and 3
  const HinfResult r = HinfNorm(g);
  const double expected = 1.0 / (0.2 * std::sqrt(0.99));
  EXPECT_NEAR(r.value, expected, 1e-6 * expected);
}

TEST(HinfNorm, FeedthroughPeaksAtZeroOrInfinity) {
  // (s+2)/(s+1) = 1 + 1/(s+1): 2 at w = 0.
  const StateSpace lead = Ss(Eigen::MatrixXd::Constant(1, 1, -1), Eigen::MatrixXd::Ones(1, 1),
                             Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1));
  EXPECT_NEAR(HinfNorm(lead).value, 2.0, 2e-6);
  // (s+1)/(s+2) = 1 - 1/(s+2): supremum 1 as w -> inf.
  const StateSpace lag = Ss(Eigen::MatrixXd::Constant(1, 1, -2), Eigen::MatrixXd::Ones(1, 1),
                            Eigen::MatrixXd::Constant(1, 1, -1), Eigen::MatrixXd::Ones(1, 1));
  const HinfResult r = HinfNorm(lag);
  EXPECT_NEAR(r.value, 1.0, 1e-6);
  EXPECT_TRUE(std::isinf(r.peak_rad_s));
  // A resonance on top of a feedthrough: 0.5 + 1/(s^2 + 0.1 s + 1); peak near w = 1.
  StateSpace res = SecondOrder(1.0, 0.05);
  res.d(0, 0) = 0.5;
  const HinfResult rr = HinfNorm(res);
  double grid_max = 0.0;
  for (double w = 0.9; w < 1.1; w += 1e-6) grid_max = std::max(grid_max, MaxSingularValue(res, w));
  EXPECT_NEAR(rr.value, grid_max, 1e-6 * grid_max);
}

TEST(HinfNorm, UnstableSystemReturnsInfinity) {
  const HinfResult r = HinfNorm(Lag(1, -0.1));
  EXPECT_TRUE(std::isinf(r.value));
  EXPECT_FALSE(r.stable);
  EXPECT_TRUE(std::isnan(r.peak_rad_s));
  EXPECT_FALSE(HinfNorm(SecondOrder(1.0, 0.0)).stable);  // poles on the imaginary axis
}

TEST(HinfNorm, RandomMimoSystemMatchesRefinedGrid) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const StateSpace g = RandomSystem(8, 2, 3, seed);
    const HinfResult r = HinfNorm(g);
    // Dense grid then golden-section refinement around the best grid point.
    std::vector<double> w = LogSpace(1e-3, 1e3, 3000);
    w.insert(w.begin(), 0.0);  // the peak of a random system is often at w = 0
    size_t best = 0;
    double best_v = 0.0;
    for (size_t i = 0; i < w.size(); ++i) {
      const double v = MaxSingularValue(g, w[i]);
      if (v > best_v) { best_v = v; best = i; }
    }
    double lo = w[best > 0 ? best - 1 : 0], hi = w[std::min(best + 1, w.size() - 1)];
    for (int it = 0; it < 100; ++it) {
      const double m1 = lo + 0.382 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
      if (MaxSingularValue(g, m1) > MaxSingularValue(g, m2)) hi = m2; else lo = m1;
    }
    const double refined = std::max(best_v, MaxSingularValue(g, 0.5 * (lo + hi)));
    EXPECT_GE(r.value * (1 + 1e-6), refined) << seed;
    EXPECT_LE(r.value, refined * (1 + 1e-6)) << seed << " peak " << r.peak_rad_s;
    EXPECT_NEAR(MaxSingularValue(g, r.peak_rad_s), r.value, 1e-12 * r.value);
  }
}

TEST(HinfNorm, LightlyDampedMimoSystemMatchesLocalMaximum) {
  // Four pairs (wn 0.5, 1.3, 3, 7; zeta 0.02 .. 0.08) hidden by a similarity transform.
  std::srand(5);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(8, 8);
  const double wn[] = {0.5, 1.3, 3.0, 7.0}, zeta[] = {0.05, 0.02, 0.08, 0.03};
  for (int i = 0; i < 4; ++i) {
    a(2 * i, 2 * i + 1) = 1.0;
    a(2 * i + 1, 2 * i) = -wn[i] * wn[i];
    a(2 * i + 1, 2 * i + 1) = -2 * zeta[i] * wn[i];
  }
  const Eigen::MatrixXd t = Eigen::MatrixXd::Random(8, 8) + 3.0 * Eigen::MatrixXd::Identity(8, 8);
  const StateSpace g = Ss(t * a * t.inverse(), Eigen::MatrixXd::Random(8, 2), Eigen::MatrixXd::Random(2, 8),
                          Eigen::MatrixXd::Random(2, 2) * 0.1);
  const HinfResult r = HinfNorm(g);
  // Independent check: fine grid around each resonance, then golden section at the best point.
  double best_w = 0.0, best_v = 0.0;
  for (int i = 0; i < 4; ++i)
    for (double w = 0.8 * wn[i]; w < 1.2 * wn[i]; w += 1e-4 * wn[i]) {
      const double v = MaxSingularValue(g, w);
      if (v > best_v) { best_v = v; best_w = w; }
    }
  double lo = best_w - 2e-4, hi = best_w + 2e-4;
  for (int it = 0; it < 100; ++it) {
    const double m1 = lo + 0.382 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
    if (MaxSingularValue(g, m1) > MaxSingularValue(g, m2)) hi = m2; else lo = m1;
  }
  const double refined = MaxSingularValue(g, 0.5 * (lo + hi));
  EXPECT_NEAR(r.value, refined, 1e-6 * refined);
  EXPECT_NEAR(r.peak_rad_s, 0.5 * (lo + hi), 1e-3 * r.peak_rad_s);
}

TEST(HinfNorm, StaticGainAndBadOptions) {
  const HinfResult r = HinfNorm(StaticGain((Eigen::MatrixXd(2, 2) << 3, 0, 0, 4).finished()));
  EXPECT_DOUBLE_EQ(r.value, 4.0);
  HinfOptions bad;
  bad.rel_tol = 0.0;
  EXPECT_THROW(HinfNorm(Lag(1, 1), bad), std::invalid_argument);
}


TEST(SingularValueCrossings, SecondOrderCrossesTheLevelWhereTheFormulaSays) {
  // |1/(s^2 + 2 zeta wn s + wn^2)|^2 = 1/gamma^2 <=> x^2 + (4 zeta^2 - 2) wn^2 x + wn^4 - 1/gamma^2 = 0
  // with x = w^2 (wn^2 * gain = 1: gain 1/wn^2).
  const double wn = 2.0, zeta = 0.1, gamma = 0.8;
  const StateSpace g = SecondOrder(wn, zeta, 1.0 / (wn * wn));
  const double b = (4 * zeta * zeta - 2) * wn * wn, c = std::pow(wn, 4) - 1.0 / (gamma * gamma);
  const double disc = std::sqrt(b * b - 4 * c);
  const std::vector<double> want = {std::sqrt(0.5 * (-b - disc)), std::sqrt(0.5 * (-b + disc))};
  const std::vector<double> got = SingularValueCrossings(g, gamma);
  ASSERT_EQ(got.size(), 2u);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(got[i], want[i], 1e-8 * want[i]);
  EXPECT_TRUE(SingularValueCrossings(g, 2.0).empty());  // above the peak 1/(0.2 sqrt(0.99) 4) = 1.256
  EXPECT_THROW(SingularValueCrossings(Lag(1, 1), -1.0), std::invalid_argument);
}

TEST(HinfNormOnBand, EqualsTheSupremumOfADenseGridOnTheBand) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const StateSpace g = RandomSystem(6, 2, 2, seed);
    const FrequencyResponder fr(g);
    for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{{0.1, 0.5}, {0.5, 3.0}, {2.0, 40.0}}) {
      double dense = 0.0;
      for (int k = 0; k <= 20000; ++k) {
        const double w = lo * std::pow(hi / lo, k / 20000.0);
        dense = std::max(dense, Eigen::JacobiSVD<Eigen::MatrixXcd>(fr.EvalJw(w)).singularValues()(0));
      }
      const HinfResult r = HinfNormOnBand(g, lo, hi);
      EXPECT_GE(r.value * (1 + 2e-7), dense * (1 - 1e-9)) << seed << " [" << lo << ", " << hi << "]";
      EXPECT_LE(r.value, dense * (1 + 1e-6)) << seed;  // attained inside the band
      EXPECT_GE(r.peak_rad_s, lo);
      EXPECT_LE(r.peak_rad_s, hi);
      EXPECT_LE(r.value, HinfNorm(g).value * (1 + 1e-9));
    }
  }
  EXPECT_THROW(HinfNormOnBand(Lag(1, 1), 2.0, 1.0), std::invalid_argument);
}

TEST(HinfNorm, ANormJustAboveTheFeedthroughIsFoundAwayFromThePoles) {
  // d + c (a + b) s / ((s + a)(s + b)): the fraction is 1 at w = sqrt(a b) = 28.98 rad/s, so the
  // norm is d + c (0.4 % above d = sigma_max(D)) there, far from the poles' frequencies 2 and 420
  // that Bruinsma-Steinbuch's start tries: from gamma ~ d, H((1 + 2 tol) gamma) is nearly
  // singular. (This 2-state case the pre-issue-16 iteration also solved; the 13-state QTW N11 it
  // returned 0.7 % low is checked in test_mu_qtw_fidelity against a 40 000-point scan.)
  const double d = 0.5755, c = 0.0023, a = 2.0, b = 420.0;
  Eigen::MatrixXd am(2, 2), bm(2, 1), cm(1, 2);
  am << 0, 1, -a * b, -(a + b);
  bm << 0, 1;
  cm << 0, c * (a + b);
  const StateSpace g = Ss(am, bm, cm, Eigen::MatrixXd::Constant(1, 1, d));
  const HinfResult r = HinfNorm(g);
  EXPECT_NEAR(r.value, d + c, 1e-6 * (d + c));
  EXPECT_NEAR(r.peak_rad_s, std::sqrt(a * b), 1e-2 * std::sqrt(a * b));
  EXPECT_GE(r.checked_level, d + c);  // the level the Hamiltonian test cleared bounds the norm
  EXPECT_LE(r.checked_level, (d + c) * (1 + 1e-6));
  // On a band around the peak, and on one that excludes it (sup at its upper end, 10 rad/s).
  const HinfResult on = HinfNormOnBand(g, 5.0, 100.0);
  EXPECT_NEAR(on.value, d + c, 1e-6 * (d + c));
  EXPECT_GE(on.checked_level, d + c);
  const HinfResult off = HinfNormOnBand(g, 0.1, 10.0);
  const double at10 = std::abs(d + c * (a + b) * std::complex<double>(0, 10) /
                                        ((std::complex<double>(a, 10)) * std::complex<double>(b, 10)));
  EXPECT_NEAR(off.value, at10, 1e-6 * at10);
  EXPECT_NEAR(off.peak_rad_s, 10.0, 1e-9);
  EXPECT_GE(off.checked_level, at10);
}

}  // namespace
}  // namespace clearance
