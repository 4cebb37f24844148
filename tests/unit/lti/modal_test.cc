#include "clearance/lti/modal.h"

#include <cmath>

#include <gtest/gtest.h>

namespace clearance {
namespace {

Eigen::MatrixXd Pair(double wn, double zeta) {
  Eigen::MatrixXd a(2, 2);
  a << 0, 1, -wn * wn, -2 * zeta * wn;
  return a;
}

Eigen::MatrixXd BlockDiag(const std::vector<Eigen::MatrixXd>& blocks) {
  Eigen::Index n = 0;
  for (const auto& b : blocks) n += b.rows();
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, n);
  Eigen::Index at = 0;
  for (const auto& b : blocks) {
    out.block(at, at, b.rows(), b.cols()) = b;
    at += b.rows();
  }
  return out;
}

TEST(Modal, SecondOrderGivesNaturalFrequencyAndDamping) {
  const auto modes = Modes(Pair(3.0, 0.4));
  ASSERT_EQ(modes.size(), 2u);
  for (const Mode& m : modes) {
    EXPECT_NEAR(m.wn_rad_s, 3.0, 1e-14);
    EXPECT_NEAR(m.zeta, 0.4, 1e-14);
    EXPECT_EQ(m.kind, ModeKind::kShortPeriod);
    EXPECT_FALSE(m.unstable);
  }
  EXPECT_GT(modes[0].eigenvalue.imag(), 0.0);
  EXPECT_EQ(modes[0].eigenvalue, std::conj(modes[1].eigenvalue));
  EXPECT_NEAR(modes[0].eigenvalue.imag(), 3.0 * std::sqrt(1 - 0.16), 1e-14);
}

TEST(Modal, LongitudinalModesAreClassifiedByFrequency) {
  // Phugoid (0.2 rad/s, 0.08), short period (4 rad/s, 0.6), a real pole at -7 and an integrator.
  Eigen::MatrixXd a = BlockDiag({Pair(0.2, 0.08), Eigen::MatrixXd::Constant(1, 1, -7.0), Pair(4.0, 0.6),
                                 Eigen::MatrixXd::Zero(1, 1)});
  // A similarity transform so the blocks are not visible to the solver.
  Eigen::MatrixXd t = Eigen::MatrixXd::Identity(6, 6);
  t(0, 3) = 0.5;
  t(2, 5) = -1.2;
  t(4, 1) = 0.3;
  a = t * a * t.inverse();
  const auto modes = Modes(a);
  const Mode* sp = FindMode(modes, ModeKind::kShortPeriod);
  const Mode* ph = FindMode(modes, ModeKind::kPhugoid);
  const Mode* ap = FindMode(modes, ModeKind::kAperiodic);
  const Mode* in = FindMode(modes, ModeKind::kIntegrator);
  ASSERT_TRUE(sp && ph && ap && in);
  EXPECT_NEAR(sp->wn_rad_s, 4.0, 1e-12);
  EXPECT_NEAR(sp->zeta, 0.6, 1e-12);
  EXPECT_NEAR(ph->wn_rad_s, 0.2, 1e-12);
  EXPECT_NEAR(ph->zeta, 0.08, 1e-11);
  EXPECT_NEAR(ap->eigenvalue.real(), -7.0, 1e-12);
  EXPECT_NEAR(in->wn_rad_s, 0.0, 1e-9);
  int sp_count = 0;
  for (const Mode& m : modes) sp_count += m.kind == ModeKind::kShortPeriod;
  EXPECT_EQ(sp_count, 2);
}

TEST(Modal, ThreePairsRankMiddleAsOscillatory) {
  const auto modes = Modes(BlockDiag({Pair(1.0, 0.3), Pair(10.0, 0.3), Pair(0.1, 0.3)}));
  EXPECT_NEAR(FindMode(modes, ModeKind::kOscillatory)->wn_rad_s, 1.0, 1e-12);
  EXPECT_NEAR(FindMode(modes, ModeKind::kShortPeriod)->wn_rad_s, 10.0, 1e-12);
  EXPECT_NEAR(FindMode(modes, ModeKind::kPhugoid)->wn_rad_s, 0.1, 1e-12);
}

TEST(Modal, UnstableModesAreFlagged) {
  const auto modes = Modes(BlockDiag({Pair(0.3, -0.2), Pair(3.0, 0.5), Eigen::MatrixXd::Constant(1, 1, 0.7)}));
  const Mode* ph = FindMode(modes, ModeKind::kPhugoid);
  ASSERT_NE(ph, nullptr);
  EXPECT_TRUE(ph->unstable);
  EXPECT_NEAR(ph->zeta, -0.2, 1e-12);
  const Mode* dv = FindMode(modes, ModeKind::kDivergent);
  ASSERT_NE(dv, nullptr);
  EXPECT_TRUE(dv->unstable);
  EXPECT_NEAR(dv->zeta, -1.0, 1e-15);
  EXPECT_FALSE(FindMode(modes, ModeKind::kShortPeriod)->unstable);
  EXPECT_FALSE(IsStable(BlockDiag({Pair(0.3, -0.2)})));
  EXPECT_TRUE(IsStable(Pair(3.0, 0.5)));
  EXPECT_FALSE(IsStable(Pair(3.0, 0.5), 1.6));  // Re = -1.5
  EXPECT_NEAR(SpectralAbscissa(Pair(3.0, 0.5)), -1.5, 1e-14);
}

TEST(Modal, EigenvaluesAreSortedByMagnitude) {
  const Eigen::VectorXcd l = Eigenvalues(BlockDiag({Eigen::MatrixXd::Constant(1, 1, -5.0), Pair(1.0, 0.1),
                                                   Eigen::MatrixXd::Constant(1, 1, -0.5)}));
  ASSERT_EQ(l.size(), 4);
  EXPECT_NEAR(l(0).real(), -0.5, 1e-15);
  EXPECT_NEAR(std::abs(l(1)), 1.0, 1e-14);
  EXPECT_GT(l(1).imag(), 0.0);
  EXPECT_NEAR(l(3).real(), -5.0, 1e-14);
}

TEST(Modal, RejectsBadMatrices) {
  EXPECT_THROW(Eigenvalues(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, 2);
  a(0, 1) = std::nan("");
  EXPECT_THROW(Modes(a), std::invalid_argument);
  EXPECT_STREQ(ModeKindName(ModeKind::kPhugoid), "phugoid");
}

}  // namespace
}  // namespace clearance

namespace clearance {
namespace {

TEST(Modal, FixedSizePathMatchesDynamicPath) {
  Eigen::Matrix4d a;
  a << -0.02, 0.1, 0.0, -9.81,  //
      -0.3, -1.2, 30.0, 0.0,    //
      0.001, -0.05, -2.0, 0.0,  //
      0.0, 0.0, 1.0, 0.0;
  const auto fixed = ModesFixed<4>(a);
  const auto dynamic = Modes(Eigen::MatrixXd(a));
  ASSERT_EQ(dynamic.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(std::abs(fixed[i].eigenvalue - dynamic[i].eigenvalue), 0.0, 1e-12);
    EXPECT_EQ(fixed[i].kind, dynamic[i].kind);
    EXPECT_NEAR(fixed[i].zeta, dynamic[i].zeta, 1e-12);
  }
}

}  // namespace
}  // namespace clearance
