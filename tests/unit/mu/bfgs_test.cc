// The generic BFGS of mu/bfgs.h on objectives with a known minimum.
#include "clearance/mu/bfgs.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace clearance::mu {
namespace {

using Eigen::VectorXd;

// Rosenbrock's function, minimum 0 at (1, 1); the score is the function itself.
double Rosenbrock(const VectorXd& x, double* score, VectorXd* grad) {
  const double a = 1.0 - x(0), b = x(1) - x(0) * x(0);
  const double f = a * a + 100.0 * b * b;
  *score = f;
  (*grad)(0) = -2.0 * a - 400.0 * x(0) * b;
  (*grad)(1) = 200.0 * b;
  return f;
}

TEST(Bfgs, FindsTheMinimumOfRosenbrocksFunction) {
  BfgsOptions o;
  o.iterations = 500;
  o.tolerance = 1e-12;
  o.max_step = 1.0;
  VectorXd x(2), best(2);
  x << -1.2, 1.0;
  double best_score = std::numeric_limits<double>::infinity();
  MinimiseBfgs(Rosenbrock, o, &x, &best_score, &best);
  EXPECT_NEAR(best(0), 1.0, 1e-5);
  EXPECT_NEAR(best(1), 1.0, 1e-5);
  EXPECT_LT(best_score, 1e-10);
}

TEST(Bfgs, KeepsTheIterateWithTheBestScoreNotTheLastOne) {
  // GIVEN a quadratic with minimum at 3 whose score prefers x near 1
  auto objective = [](const VectorXd& x, double* score, VectorXd* grad) {
    *score = std::abs(x(0) - 1.0);
    (*grad)(0) = 2.0 * (x(0) - 3.0);
    return (x(0) - 3.0) * (x(0) - 3.0);
  };
  VectorXd x = VectorXd::Zero(1), best = x;
  double best_score = std::numeric_limits<double>::infinity();
  // WHEN minimised from 0
  MinimiseBfgs(objective, BfgsOptions{}, &x, &best_score, &best);
  // THEN x ends at the minimum of f while best is the visited point with the lowest score
  EXPECT_NEAR(x(0), 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(best(0), 0.0);  // score 1 at the start, 2 at the minimum of f
  EXPECT_DOUBLE_EQ(best_score, 1.0);
}

TEST(Bfgs, StopsOnceTheScoreIsBelowStopScore) {
  int evaluations = 0;
  auto objective = [&](const VectorXd& x, double* score, VectorXd* grad) {
    ++evaluations;
    *score = x.squaredNorm();
    *grad = 2.0 * x;
    return x.squaredNorm();
  };
  BfgsOptions o;
  o.stop_score = 1e6;  // the start already qualifies
  VectorXd x = VectorXd::Constant(3, 10.0), best = x;
  double best_score = std::numeric_limits<double>::infinity();
  MinimiseBfgs(objective, o, &x, &best_score, &best);
  EXPECT_EQ(evaluations, 1);
  EXPECT_DOUBLE_EQ(best_score, 300.0);
}

TEST(Bfgs, LimitsEachStepToMaxStep) {
  std::vector<double> xs;
  auto objective = [&](const VectorXd& x, double* score, VectorXd* grad) {
    xs.push_back(x(0));
    *score = (x(0) - 100.0) * (x(0) - 100.0);
    (*grad)(0) = 2.0 * (x(0) - 100.0);
    return *score;
  };
  BfgsOptions o;
  o.iterations = 1;
  o.max_step = 3.0;
  VectorXd x = VectorXd::Zero(1), best = x;
  double best_score = std::numeric_limits<double>::infinity();
  MinimiseBfgs(objective, o, &x, &best_score, &best);
  ASSERT_GE(xs.size(), 2u);
  EXPECT_NEAR(xs[1], 3.0, 1e-12);  // the first trial step is clipped to max_step
}

}  // namespace
}  // namespace clearance::mu
