#include "clearance/prob/random.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "clearance/prob/parameter_space.h"

namespace clearance::prob {
namespace {

TEST(NormalQuantile, InvertsTheErfcCdfToNearMachinePrecision) {
  for (double p : {1e-300, 1e-12, 1e-6, 0.001, 0.02425, 0.1, 0.3, 0.5, 0.7, 0.97575, 0.999, 1 - 1e-9}) {
    const double x = NormalQuantile(p);
    const double back = 0.5 * std::erfc(-x / std::sqrt(2.0));
    // The CDF's condition number grows like x^2 in the tails: allow for it.
    EXPECT_NEAR(back / p, 1.0, 1e-14 * (1.0 + x * x)) << "p=" << p;
  }
  // Tabulated quantiles.
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-16);
  EXPECT_NEAR(NormalQuantile(0.84134474606854293), 1.0, 1e-13);
}

TEST(CounterUniform, IsInOpenUnitIntervalAndDependsOnEveryCounter) {
  std::set<double> seen;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    const double u = CounterUniform(7, i, 3);
    EXPECT_GT(u, 0.0);
    EXPECT_LT(u, 1.0);
    seen.insert(u);
  }
  EXPECT_EQ(seen.size(), 1000u);
  EXPECT_NE(CounterUniform(7, 5, 3), CounterUniform(8, 5, 3));
  EXPECT_NE(CounterUniform(7, 5, 3), CounterUniform(7, 5, 4));
  EXPECT_EQ(CounterUniform(7, 5, 3), CounterUniform(7, 5, 3));
}

TEST(Sampling, MomentsMatchTheDistributions) {
  ParameterSpace space({{"u", Distribution::Uniform(2.0, 4.0, 3.0)},
                        {"g", Distribution::Gaussian(-1.0, 0.5)},
                        {"t", Distribution::TruncatedGaussian(0.0, 1.0, -1.0, 2.0)},
                        {"f", Distribution::Fixed(9.0)}});
  const int n = 200000;
  Eigen::VectorXd pi;
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  Eigen::Vector4d sum2 = Eigen::Vector4d::Zero();
  double tmin = 1e9, tmax = -1e9;
  for (int j = 0; j < n; ++j) {
    space.Draw(42, static_cast<std::uint64_t>(j), &pi);
    sum += pi;
    sum2 += pi.cwiseProduct(pi);
    tmin = std::min(tmin, pi[2]);
    tmax = std::max(tmax, pi[2]);
  }
  const Eigen::Vector4d mean = sum / n;
  const Eigen::Vector4d var = sum2 / n - mean.cwiseProduct(mean);
  EXPECT_NEAR(mean[0], 3.0, 0.01);
  EXPECT_NEAR(var[0], 4.0 / 12.0, 0.005);
  EXPECT_NEAR(mean[1], -1.0, 0.005);
  EXPECT_NEAR(var[1], 0.25, 0.004);
  // Truncated standard normal on [-1, 2]: mean = (phi(a) - phi(b)) / Z.
  const double phi_a = std::exp(-0.5) / std::sqrt(2 * M_PI), phi_b = std::exp(-2.0) / std::sqrt(2 * M_PI);
  const double z = NormalCdf(2.0) - NormalCdf(-1.0);
  EXPECT_NEAR(mean[2], (phi_a - phi_b) / z, 0.01);
  EXPECT_GE(tmin, -1.0);
  EXPECT_LE(tmax, 2.0);
  EXPECT_EQ(mean[3], 9.0);
}

TEST(Sampling, AmplificationScalesIntervalsAboutNominalAndFreezesAtZero) {
  ParameterSpace space({{"a", Distribution::Uniform(1.67, 1.85, 1.75)}, {"g", Distribution::Gaussian(0.0, 1.0)}});
  const ParameterSpace wide = space.Amplified({0}, 1.5);
  EXPECT_NEAR(wide.parameter(0).distribution.lo, 1.75 - 1.5 * 0.08, 1e-12);
  EXPECT_NEAR(wide.parameter(0).distribution.hi, 1.75 + 1.5 * 0.10, 1e-12);
  const ParameterSpace zero = space.Amplified({0}, 0.0).FrozenAtNominal({1});
  Eigen::VectorXd pi;
  zero.Draw(1, 99, &pi);
  EXPECT_EQ(pi[0], 1.75);
  EXPECT_EQ(pi[1], 0.0);
  EXPECT_THROW(space.Amplified({0}, -1.0), std::invalid_argument);
  EXPECT_THROW(ParameterSpace({{"a", Distribution::Uniform(2.0, 1.0, 1.5)}}), std::invalid_argument);
  EXPECT_THROW(ParameterSpace({{"a", Distribution::Gaussian(0.0, 0.0)}}), std::invalid_argument);
}

TEST(Sampling, BoxCornersAndSubspacesFollowTheDistributions) {
  // The box the polynomial method maps: [lo, hi] for bounded kinds, mean -+ 3 sigma for Gaussians.
  const ParameterSpace space({{"u", Distribution::Uniform(2.0, 4.0, 3.0)},
                              {"g", Distribution::Gaussian(-1.0, 0.5)},
                              {"t", Distribution::TruncatedGaussian(0.0, 1.0, -1.0, 2.0)}});
  EXPECT_EQ(space.BoxLower(), Eigen::Vector3d(2.0, -2.5, -1.0));
  EXPECT_EQ(space.BoxUpper(), Eigen::Vector3d(4.0, 0.5, 2.0));
  EXPECT_EQ(space.BoxUpper(1.0)[1], -0.5);
  const ParameterSpace sub = space.Subspace({2, 0});
  ASSERT_EQ(sub.size(), 2);
  EXPECT_EQ(sub.parameter(0).name, "t");
  EXPECT_EQ(sub.parameter(1).name, "u");
  EXPECT_EQ(sub.BoxLower(), Eigen::Vector2d(-1.0, 2.0));
  EXPECT_EQ(sub.Nominal(), Eigen::Vector2d(0.0, 3.0));
  EXPECT_THROW(space.Subspace({3}), std::out_of_range);
  EXPECT_THROW(space.Subspace({0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace clearance::prob
