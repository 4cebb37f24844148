#include "clearance/poly/affine_fit.h"

#include <gtest/gtest.h>

namespace clearance::poly {
namespace {

TEST(AffineFit, RecoversAnAffineMapExactly) {
  std::vector<Eigen::VectorXd> xs, ys;
  for (double x0 : {0.0, 1.0}) {
    for (double x1 : {0.0, 1.0}) xs.push_back(Eigen::Vector2d(x0, x1));
  }
  xs.push_back(Eigen::Vector2d(0.5, 0.5));
  for (const auto& x : xs) ys.push_back(Eigen::Vector2d(1.0 + 2.0 * x[0] - x[1], 3.0 * x[1]));
  const AffineFit f = FitAffine(xs, ys, Eigen::Vector2d(0.5, 0.5), 0.5);
  EXPECT_NEAR(f.error, 0.0, 1e-14);
  const Eigen::VectorXd at = f.At(Eigen::Vector2d(0.2, 0.9));
  EXPECT_NEAR(at[0], 1.0 + 0.4 - 0.9, 1e-14);
  EXPECT_NEAR(at[1], 2.7, 1e-14);
}

TEST(AffineFit, QuadraticResidualMatchesHandComputation) {
  // y = x^2 at 0, 1/2, 1: least-squares line y = x - 1/12, residuals -1/12, 1/6, -1/12.
  std::vector<Eigen::VectorXd> xs, ys;
  for (double x : {0.0, 1.0, 0.5}) {
    xs.push_back(Eigen::VectorXd::Constant(1, x));
    ys.push_back(Eigen::VectorXd::Constant(1, x * x));
  }
  const AffineFit f = FitAffine(xs, ys, Eigen::VectorXd::Constant(1, 0.5), 0.5);
  EXPECT_NEAR(f.error, 1.0 / 6.0, 1e-14);
  EXPECT_NEAR(f.At(Eigen::VectorXd::Constant(1, 0.0))[0], -1.0 / 12.0, 1e-14);
}

TEST(AffineFit, RejectsTooFewPoints) {
  std::vector<Eigen::VectorXd> xs{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)};
  std::vector<Eigen::VectorXd> ys{Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1)};
  EXPECT_THROW(FitAffine(xs, ys, Eigen::Vector2d(0.5, 0.5), 0.5), std::invalid_argument);
  xs.push_back(Eigen::Vector2d(0.5, 0.5));  // collinear: rank deficient
  ys.push_back(Eigen::VectorXd::Ones(1));
  EXPECT_THROW(FitAffine(xs, ys, Eigen::Vector2d(0.5, 0.5), 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace clearance::poly
