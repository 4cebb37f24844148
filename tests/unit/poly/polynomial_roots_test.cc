#include "clearance/poly/polynomial_roots.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace clearance::poly {
namespace {

std::vector<double> SortedReal(const Eigen::VectorXcd& r) {
  std::vector<double> out;
  for (Eigen::Index i = 0; i < r.size(); ++i) out.push_back(r[i].real());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(PolynomialRoots, FactoredCubic) {
  Eigen::VectorXd p(4);
  p << 1.0, 6.0, 11.0, 6.0;  // (s+1)(s+2)(s+3)
  const auto r = SortedReal(PolynomialRoots(p));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_NEAR(r[0], -3.0, 1e-12);
  EXPECT_NEAR(r[1], -2.0, 1e-12);
  EXPECT_NEAR(r[2], -1.0, 1e-12);
}

TEST(PolynomialRoots, WidelySeparatedRootsNeedBalancing) {
  Eigen::VectorXd p(3);
  p << 1.0, 1000.001, 1.0;  // (s + 1e-3)(s + 1e3)
  const auto r = SortedReal(PolynomialRoots(p));
  EXPECT_NEAR(r[0] / -1000.0, 1.0, 1e-12);
  EXPECT_NEAR(r[1] / -1e-3, 1.0, 1e-9);
}

TEST(PolynomialRoots, LeadingAndTrailingZeros) {
  Eigen::VectorXd p(5);
  p << 0.0, 2.0, 2.0, 0.0, 0.0;  // 2 s^2 (s + 1)
  const Eigen::VectorXcd r = PolynomialRoots(p);
  ASSERT_EQ(r.size(), 3);
  const auto s = SortedReal(r);
  EXPECT_NEAR(s[0], -1.0, 1e-14);
  EXPECT_EQ(s[1], 0.0);
  EXPECT_EQ(s[2], 0.0);
}

TEST(PolynomialRoots, RealRootsSkipComplexPairs) {
  Eigen::VectorXd p(4);
  p << 1.0, -1.0, 1.0, -1.0;  // (x - 1)(x^2 + 1)
  const auto r = RealRoots(p);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0], 1.0, 1e-14);
}

TEST(PolynomialRoots, RealRootsKeepDoubleRoot) {
  Eigen::VectorXd p(4);
  p << 1.0, -4.0, 5.0, -2.0;  // (x - 1)^2 (x - 2)
  const auto r = RealRoots(p);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_NEAR(r[0], 1.0, 1e-6);
  EXPECT_NEAR(r[2], 2.0, 1e-12);
}

TEST(PolynomialRoots, NonFiniteThrows) {
  Eigen::VectorXd p(2);
  p << 1.0, std::nan("");
  EXPECT_THROW(PolynomialRoots(p), std::invalid_argument);
}

}  // namespace
}  // namespace clearance::poly
