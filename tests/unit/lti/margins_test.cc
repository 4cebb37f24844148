#include "clearance/lti/margins.h"

#include <cmath>

#include <gtest/gtest.h>

#include "clearance/lti/interconnect.h"
#include "tests/unit/lti/lti_test_util.h"

namespace clearance {
namespace {

using cd = std::complex<double>;
using testing::Lag;
using testing::Ss;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

// K / (s (s+1) (s+2)) as a series of an integrator and two lags.
StateSpace ThirdOrderLoop(double k) {
  const StateSpace integ = Ss(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Constant(1, 1, k),
                              Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1));
  return Series(Series(integ, Lag(1, 1)), Lag(1, 2));
}

// Root of a monotone increasing f on [lo, hi] by bisection (independent of the library).
template <typename F>
double Root(F f, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    (f(m) < 0 ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

TEST(Margins, ThirdOrderLoopGainMarginIsSixOverK) {
  const double k = 2.0;
  const Margins m = ComputeMargins(ThirdOrderLoop(k));
  EXPECT_NEAR(m.gain_margin_db, 20 * std::log10(6.0 / k), 1e-9);
  EXPECT_NEAR(m.phase_crossover_rad_s, std::sqrt(2.0), 1e-9);
  ASSERT_EQ(m.phase_crossovers.size(), 1u);
  // Gain crossover: w^2 (w^2+1)(w^2+4) = k^2; PM = 180 - 90 - atan(w) - atan(w/2).
  const double wc = Root([&](double w) { return w * w * (w * w + 1) * (w * w + 4) - k * k; }, 0.1, 2.0);
  EXPECT_NEAR(m.gain_crossover_rad_s, wc, 1e-9);
  EXPECT_NEAR(m.phase_margin_deg, 90.0 - (std::atan(wc) + std::atan(wc / 2)) * kDeg, 1e-7);
  EXPECT_FALSE(m.gain_margin_infinite());
}

TEST(Margins, UnstableThirdOrderLoopHasNegativeMargins) {
  const Margins m = ComputeMargins(ThirdOrderLoop(12.0));
  EXPECT_NEAR(m.gain_margin_db, 20 * std::log10(0.5), 1e-9);
  EXPECT_LT(m.phase_margin_deg, 0.0);
}

TEST(Margins, FirstOrderLoopHasInfiniteGainMargin) {
  const Margins m = ComputeMargins(Lag(2, 1));
  EXPECT_TRUE(m.gain_margin_infinite());
  EXPECT_TRUE(std::isinf(m.gain_margin_db));
  EXPECT_TRUE(std::isnan(m.phase_crossover_rad_s));
  EXPECT_NEAR(m.gain_crossover_rad_s, std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(m.phase_margin_deg, 120.0, 1e-7);
  const Margins small = ComputeMargins(Lag(0.5, 1));
  EXPECT_TRUE(small.phase_margin_infinite());
  EXPECT_TRUE(std::isinf(small.phase_margin_deg));
}

TEST(Margins, ResonantLoopReportsEveryGainCrossover) {
  // L = 2 / (s^2 + 0.2 s + 4): |L| = 1 where x = w^2 solves x^2 - 7.96 x + 12 = 0.
  Eigen::MatrixXd a(2, 2), b(2, 1), c(1, 2);
  a << 0, 1, -4, -0.2;
  b << 0, 1;
  c << 2, 0;
  const Margins m = ComputeMargins(Ss(a, b, c, Eigen::MatrixXd::Zero(1, 1)));
  ASSERT_EQ(m.gain_crossovers.size(), 2u);
  const double disc = std::sqrt(7.96 * 7.96 - 48.0);
  const double w1 = std::sqrt((7.96 - disc) / 2), w2 = std::sqrt((7.96 + disc) / 2);
  EXPECT_NEAR(m.gain_crossovers[0].w_rad_s, w1, 1e-9);
  EXPECT_NEAR(m.gain_crossovers[1].w_rad_s, w2, 1e-9);
  for (const Crossover& x : m.gain_crossovers) {
    const double pm = 180.0 - std::atan2(0.2 * x.w_rad_s, 4 - x.w_rad_s * x.w_rad_s) * kDeg;
    EXPECT_NEAR(x.margin, pm, 1e-7);
  }
  EXPECT_NEAR(m.phase_margin_deg, m.gain_crossovers[1].margin, 1e-12);  // the smaller one
}

TEST(Margins, RejectsNonSiso) {
  EXPECT_THROW(ComputeMargins(testing::RandomSystem(2, 2, 1, 1)), std::invalid_argument);
  EXPECT_THROW(ComputeMargins([](double) { return cd(1, 0); }, MarginOptions{}), std::invalid_argument);
}

TEST(PitchBandwidth, PureDelayPlusIntegratorHasClosedForm) {
  // G = e^{-tau s} / s: phase = -90 - w tau (deg: * 180/pi), |G| = 1/w.
  // w180 = pi/(2 tau), w_bw_phase = pi/(4 tau), w_bw_gain = w180 / 10^(6/20),
  // phi(2 w180) = -270 deg so tau_p = 90 / (57.3 * pi / tau) = tau / 2.
  const double tau = 0.08;
  const FrequencyFunction g = [&](double w) { return std::exp(cd(0, -w * tau)) / cd(0, w); };
  MarginOptions o;
  o.w_min_rad_s = 0.01;
  o.w_max_rad_s = 1000.0;
  const PitchBandwidth bw = ComputePitchBandwidth(g, o);
  EXPECT_NEAR(bw.w180_rad_s, kPi / (2 * tau), 1e-9);
  EXPECT_NEAR(bw.phase_bandwidth_rad_s, kPi / (4 * tau), 1e-9);
  EXPECT_NEAR(bw.gain_bandwidth_rad_s, kPi / (2 * tau) / std::pow(10.0, 6.0 / 20.0), 1e-9);
  EXPECT_NEAR(bw.bandwidth_rad_s, kPi / (4 * tau), 1e-9);
  EXPECT_FALSE(bw.gain_limited);
  EXPECT_NEAR(bw.phase_delay_s, tau / 2, 1e-10);
}

TEST(PitchBandwidth, StateSpaceThirdOrderAttitudeResponse) {
  // G = 1/(s(s+1)(s+2)): w180 = sqrt 2, |G(j w180)| = 1/6;
  // phase -135 where w^2 + 3 w - 2 = 0; gain bandwidth where |G| = 10^(6/20)/6.
  const PitchBandwidth bw = ComputePitchBandwidth(ThirdOrderLoop(1.0));
  EXPECT_NEAR(bw.w180_rad_s, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(bw.phase_bandwidth_rad_s, (-3 + std::sqrt(17.0)) / 2, 1e-9);
  const double level = std::pow(10.0, 6.0 / 20.0) / 6.0;
  const double wg = Root([&](double w) { return level * w * std::sqrt((w * w + 1) * (w * w + 4)) - 1.0; }, 0.1, 1.4);
  EXPECT_NEAR(bw.gain_bandwidth_rad_s, wg, 1e-9);
  EXPECT_NEAR(bw.bandwidth_rad_s, std::min(wg, (-3 + std::sqrt(17.0)) / 2), 1e-9);
  const double w2 = 2 * std::sqrt(2.0);
  const double phi2 = -90.0 - (std::atan(w2) + std::atan(w2 / 2)) * kDeg;
  EXPECT_NEAR(bw.phase_delay_s, -(phi2 + 180.0) / (kDeg * w2), 1e-10);
}

TEST(PitchBandwidth, NoPhaseCrossoverLeavesPhaseDelayUndefined) {
  // G = 1/(s(s+1)): phase -90 - atan(w) > -180; w_bw = w_bw_phase = 1.
  const StateSpace g = Series(Ss(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1),
                                 Eigen::MatrixXd::Zero(1, 1)),
                              Lag(1, 1));
  const PitchBandwidth bw = ComputePitchBandwidth(g);
  EXPECT_NEAR(bw.bandwidth_rad_s, 1.0, 1e-9);
  EXPECT_TRUE(std::isnan(bw.w180_rad_s));
  EXPECT_TRUE(std::isnan(bw.phase_delay_s));
  EXPECT_TRUE(std::isinf(bw.gain_bandwidth_rad_s));
}

}  // namespace
}  // namespace clearance

namespace clearance {
namespace {

TEST(PitchBandwidth, DoubleIntegratorHasNoPhaseBandwidth) {
  // G = 1/(s^2 (s+1)): the phase starts at -180 and only falls, so no frequency has 45 deg margin.
  const StateSpace dbl = testing::Ss((Eigen::MatrixXd(2, 2) << 0, 1, 0, 0).finished(),
                                     (Eigen::MatrixXd(2, 1) << 0, 1).finished(),
                                     (Eigen::MatrixXd(1, 2) << 1, 0).finished(), Eigen::MatrixXd::Zero(1, 1));
  const PitchBandwidth bw = ComputePitchBandwidth(Series(dbl, testing::Lag(1, 1)));
  EXPECT_EQ(bw.phase_bandwidth_rad_s, 0.0);
  EXPECT_EQ(bw.bandwidth_rad_s, 0.0);
}

}  // namespace
}  // namespace clearance
