#include "clearance/lti/charpoly.h"

#include <cmath>

#include <gtest/gtest.h>

#include "clearance/lti/modal.h"

namespace clearance {
namespace {

using cd = std::complex<double>;

Eigen::MatrixXd Conjugate(const Eigen::MatrixXd& a, unsigned seed) {
  std::srand(seed);
  const Eigen::MatrixXd t = Eigen::MatrixXd::Random(a.rows(), a.cols()) + 3.0 * Eigen::MatrixXd::Identity(a.rows(), a.cols());
  return t * a * t.inverse();
}

TEST(CharPoly, RealRootsOfSimilarMatrix) {
  const Eigen::MatrixXd a = Conjugate(Eigen::Vector3d(-1, -2, -3).asDiagonal(), 1);
  const Eigen::VectorXd c = CharPoly(a);
  ASSERT_EQ(c.size(), 4);
  const double expected[] = {1, 6, 11, 6};  // (s+1)(s+2)(s+3)
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(c(i), expected[i], 1e-12 * expected[i]);
}

TEST(CharPoly, ComplexRootsMatchHandExpansion) {
  // Roots -0.5 +- 2j, -4, 0: (s^2 + s + 4.25)(s + 4) s = s^4 + 5 s^3 + 8.25 s^2 + 17 s.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 4);
  a(0, 0) = -0.5; a(0, 1) = 2.0; a(1, 0) = -2.0; a(1, 1) = -0.5; a(2, 2) = -4.0;
  const Eigen::VectorXd c = CharPoly(Conjugate(a, 2));
  const double expected[] = {1, 5, 8.25, 17, 0};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(c(i), expected[i], 1e-12 * std::max(1.0, expected[i]));
}

TEST(CharPoly, AgreesWithProductOfRootFactorsOnRandomMatrix) {
  std::srand(17);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(8, 8) * 3.0;
  const Eigen::VectorXd c = CharPoly(a);
  const Eigen::VectorXd from_roots = PolyFromRoots(Eigenvalues(a));
  ASSERT_EQ(c.size(), 9);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(c(i), from_roots(i), 1e-10 * std::max(1.0, std::abs(c(i)))) << i;
  // Every eigenvalue is a root of the polynomial (relative to the size of the terms).
  const Eigen::VectorXcd l = Eigenvalues(a);
  for (Eigen::Index i = 0; i < l.size(); ++i) {
    double scale = 0.0;
    for (int k = 0; k < 9; ++k) scale += std::abs(c(k)) * std::pow(std::abs(l(i)), 8 - k);
    EXPECT_LT(std::abs(PolyEval(c, l(i))), 1e-12 * scale);
  }
}

TEST(CharPoly, TenDistinctIntegersKeepLargeCoefficientsAccurate) {
  Eigen::VectorXd d(10);
  for (int k = 0; k < 10; ++k) d(k) = k + 1;
  const Eigen::VectorXd c = CharPoly(Conjugate(d.asDiagonal(), 3));
  // prod (s - k), k = 1..10, multiplied out exactly in integers.
  std::vector<long long> p = {1};
  for (int k = 1; k <= 10; ++k) {
    std::vector<long long> q(p.size() + 1, 0);
    for (size_t i = 0; i < p.size(); ++i) {
      q[i] += p[i];
      q[i + 1] -= k * p[i];
    }
    p = q;
  }
  for (int i = 0; i <= 10; ++i) EXPECT_NEAR(c(i), static_cast<double>(p[static_cast<size_t>(i)]), 1e-9 * std::abs(static_cast<double>(p[static_cast<size_t>(i)]))) << i;
}

TEST(CharPoly, EmptyAndScalar) {
  EXPECT_EQ(CharPoly(Eigen::MatrixXd(0, 0)).size(), 1);
  const Eigen::VectorXd c = CharPoly(Eigen::MatrixXd::Constant(1, 1, -2.5));
  EXPECT_EQ(c(1), 2.5);
  EXPECT_THROW(CharPoly(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
}

TEST(PolyRoots, RootsOfKnownPolynomialWithLeadingAndTrailingZeros) {
  // 0 s^5 + 2 (s+1)(s+2)(s^2+2s+5) s = 2 s^5 + 10 s^4 + 26 s^3 + 38 s^2 + 20 s (coefficients written out).
  Eigen::VectorXd c(7);
  c << 0, 2, 10, 26, 38, 20, 0;
  const Eigen::VectorXcd r = PolyRoots(c);
  ASSERT_EQ(r.size(), 5);
  EXPECT_EQ(r(0), cd(0, 0));
  EXPECT_NEAR(std::abs(r(1) - cd(-1, 0)), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(r(2) - cd(-2, 0)), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(r(3) - cd(-1, 2)), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(r(4) - cd(-1, -2)), 0.0, 1e-12);
  EXPECT_THROW(PolyRoots(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(PolyRoots, BadlyScaledPolynomialBenefitsFromBalancing) {
  // (s + 1e-3)(s + 1)(s + 1e3) = s^3 + 1001.001 s^2 + 1001.001 s + 1.
  Eigen::VectorXd c(4);
  c << 1, 1001.001, 1001.001, 1;
  const Eigen::VectorXcd r = PolyRoots(c);
  EXPECT_NEAR(r(0).real(), -1e-3, 1e-15);
  EXPECT_NEAR(r(1).real(), -1.0, 1e-12);
  EXPECT_NEAR(r(2).real(), -1e3, 1e-9);
}

TEST(PolyEval, HornerMatchesDirectSum) {
  Eigen::VectorXd c(3);
  c << 2, -3, 5;  // 2 s^2 - 3 s + 5
  EXPECT_DOUBLE_EQ(PolyEval(c, 2.0), 7.0);
  const cd s(1, 1);
  EXPECT_NEAR(std::abs(PolyEval(c, s) - (2.0 * s * s - 3.0 * s + 5.0)), 0.0, 1e-15);
  EXPECT_EQ(PolyMul(c, (Eigen::VectorXd(2) << 1, 1).finished()), (Eigen::VectorXd(4) << 2, -1, 2, 5).finished());
}

}  // namespace
}  // namespace clearance
