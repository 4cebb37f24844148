#include "clearance/lti/discretize.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/unit/lti/lti_test_util.h"

namespace clearance {
namespace {

using testing::Lag;
using testing::SecondOrder;
using testing::Ss;

TEST(DiscretizeZoh, FirstOrderMatchesClosedForm) {
  const double a = 2.5, dt = 0.01;
  const DiscreteStateSpace d = DiscretizeZoh(Lag(1, a), dt);
  EXPECT_NEAR(d.a(0, 0), std::exp(-a * dt), 4e-16);
  EXPECT_NEAR(d.b(0, 0), -std::expm1(-a * dt) / a, 1e-17 * 4);
  EXPECT_EQ(d.dt_s, dt);
}

TEST(DiscretizeZoh, DoubleIntegratorMatchesClosedForm) {
  const double dt = 0.3;
  const StateSpace g = Ss((Eigen::MatrixXd(2, 2) << 0, 1, 0, 0).finished(), (Eigen::MatrixXd(2, 1) << 0, 1).finished(),
                          (Eigen::MatrixXd(1, 2) << 1, 0).finished(), Eigen::MatrixXd::Zero(1, 1));
  const DiscreteStateSpace d = DiscretizeZoh(g, dt);
  EXPECT_NEAR(d.a(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(d.a(0, 1), dt, 1e-15);
  EXPECT_NEAR(d.a(1, 0), 0.0, 1e-15);
  EXPECT_NEAR(d.a(1, 1), 1.0, 1e-15);
  EXPECT_NEAR(d.b(0, 0), dt * dt / 2.0, 1e-15);
  EXPECT_NEAR(d.b(1, 0), dt, 1e-15);
}

TEST(Step, FirstOrderStepIsExactAtSamples) {
  const double a = 3.0, dt = 0.05;
  const Trajectory tr = Step(Lag(1, a), dt, 101);
  ASSERT_EQ(tr.y.rows(), 101);
  for (Eigen::Index k = 0; k < 101; ++k) {
    const double t = static_cast<double>(k) * dt;
    EXPECT_NEAR(tr.t_s(k), t, 1e-15);
    EXPECT_NEAR(tr.y(k, 0), (1.0 - std::exp(-a * t)) / a, 1e-14);
  }
}

TEST(Step, UnderdampedSecondOrderMatchesClosedForm) {
  const double wn = 4.0, zeta = 0.3, dt = 0.02;
  const Trajectory tr = Step(SecondOrder(wn, zeta), dt, 300);
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  for (Eigen::Index k = 0; k < 300; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double y = 1 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
    EXPECT_NEAR(tr.y(k, 0), y, 1e-12);
  }
}

TEST(Simulate, ArbitraryInputOnFirstOrderMatchesRecursion) {
  // x' = -a x + u with u held over each sample: x[k+1] = e^{-a dt} x[k] + (1 - e^{-a dt})/a u[k].
  const double a = 1.5, dt = 0.1;
  Eigen::MatrixXd u(50, 1);
  for (int k = 0; k < 50; ++k) u(k, 0) = std::sin(0.7 * k) + 0.2 * k;
  Eigen::VectorXd x0(1);
  x0 << 0.8;
  const Trajectory tr = Simulate(Lag(1, a), dt, u, x0);
  double x = 0.8;
  for (int k = 0; k < 50; ++k) {
    EXPECT_NEAR(tr.x(k, 0), x, 1e-13);
    EXPECT_NEAR(tr.y(k, 0), x, 1e-13);
    x = std::exp(-a * dt) * x + (1 - std::exp(-a * dt)) / a * u(k, 0);
  }
}

TEST(Simulate, DiscreteSystemWithFeedthrough) {
  DiscreteStateSpace d;
  d.a = Eigen::MatrixXd::Constant(1, 1, 0.5);
  d.b = Eigen::MatrixXd::Ones(1, 1);
  d.c = Eigen::MatrixXd::Ones(1, 1);
  d.d = Eigen::MatrixXd::Constant(1, 1, 2.0);
  d.dt_s = 1.0;
  const Trajectory tr = Step(d, 4);
  // x = 0, 1, 1.5, 1.75; y = x + 2.
  EXPECT_DOUBLE_EQ(tr.y(0, 0), 2.0);
  EXPECT_DOUBLE_EQ(tr.y(1, 0), 3.0);
  EXPECT_DOUBLE_EQ(tr.y(2, 0), 3.5);
  EXPECT_DOUBLE_EQ(tr.y(3, 0), 3.75);
}

TEST(DiscretizeZoh, RejectsBadArguments) {
  EXPECT_THROW(DiscretizeZoh(Lag(1, 1), 0.0), std::invalid_argument);
  EXPECT_THROW(DiscretizeZoh(Lag(1, 1), std::nan("")), std::invalid_argument);
  EXPECT_THROW(Simulate(Lag(1, 1), 0.1, Eigen::MatrixXd::Zero(5, 2)), std::invalid_argument);
  EXPECT_THROW(Step(Lag(1, 1), 0.1, 5, 1), std::invalid_argument);
}

}  // namespace
}  // namespace clearance
