#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "clearance/prob/modal_spec.h"
#include "clearance/prob/pole_placement.h"
#include "clearance/prob/rgs.h"

namespace clearance::prob {
namespace {

// Seed 000 Eq. 18: nominal MH1000 longitudinal model, x = [V alpha q theta], u = eta_e.
Eigen::MatrixXd Mh1000A() {
  Eigen::MatrixXd a(4, 4);
  a << -0.293, -0.486, -0.0002, -9.812, -0.113, -6.181, 0.914, -0.0003, 0.0, -64.83, -8.074, 0.0, 0.0, 0.0, 1.0, 0.0;
  return a;
}
Eigen::MatrixXd Mh1000B() {
  Eigen::MatrixXd b(4, 1);
  b << -0.7914, -3.925, -443.487, 0.0;
  return b;
}

// Independent check: eigenvalues by Eigen's general solver, matched to the targets.
void ExpectPolesAt(const Eigen::MatrixXd& acl, const Eigen::VectorXcd& want, double tol) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(acl, false);
  const Eigen::VectorXcd got = es.eigenvalues();
  for (Eigen::Index i = 0; i < want.size(); ++i) {
    double best = 1e300;
    for (Eigen::Index j = 0; j < got.size(); ++j) best = std::min(best, std::abs(got[j] - want[i]));
    EXPECT_LT(best, tol * std::abs(want[i])) << "pole " << want[i];
  }
}

TEST(PolePlacement, PlacesTheMh1000DesiredModesWhereAsked) {
  const Eigen::VectorXcd poles = PolesFromModes({{5.0, 0.7}, {1.25, 0.2}});
  const Eigen::RowVectorXd k = PlacePoles(Mh1000A(), Mh1000B(), poles);
  ExpectPolesAt(Mh1000A() - Mh1000B() * k, poles, 1e-9);
  // The closed loop has w_sp = 5, zeta_sp = 0.7, w_ph = 1.25, zeta_ph = 0.2.
  const TwoModes m = PairModes(Eigenvalues4(Mh1000A() - Mh1000B() * k));
  EXPECT_NEAR(m.wn_sp, 5.0, 1e-9);
  EXPECT_NEAR(m.zeta_sp, 0.7, 1e-9);
  EXPECT_NEAR(m.wn_ph, 1.25, 1e-9);
  EXPECT_NEAR(m.zeta_ph, 0.2, 1e-9);
}

TEST(PolePlacement, AgreesWithAckermann) {
  const Eigen::VectorXcd poles = PolesFromModes({{5.0, 0.7}, {1.25, 0.2}});
  const Eigen::RowVectorXd k = PlacePoles(Mh1000A(), Mh1000B(), poles);
  const Eigen::RowVectorXd ka = AckermannGain(Mh1000A(), Mh1000B(), poles);
  EXPECT_LT((k - ka).norm(), 1e-9 * k.norm());
  // (Table 4's K_PP is not reproduced: on the printed Eq. 18 matrices it gives w_sp = 5.69,
  // zeta_sp = 0.669, w_ph = 1.135, zeta_ph = 0.194, so the paper placed poles on a slightly
  // different nominal model; see docs/results/mh1000.md.)
}

TEST(PolePlacement, CharPolyMapIsExactForRandomGains) {
  const CharPolyGainMap map = MakeCharPolyGainMap(Mh1000A(), Mh1000B());
  Eigen::RowVectorXd k(4);
  k << 0.0004, 0.09, 0.016, -0.004;
  const Eigen::VectorXd c = map.Coefficients(k);
  // Compare with the coefficients of the eigenvalues of A - b k multiplied out.
  Eigen::EigenSolver<Eigen::MatrixXd> es(Mh1000A() - Mh1000B() * k, false);
  const Eigen::VectorXd want = CoefficientsFromPoles(es.eigenvalues());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(c[i], want[i], 1e-9 * std::max(1.0, std::abs(want[i])));
}

TEST(PolePlacement, RejectsUncontrollableSystemsAndUnpairedPoles) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, 2);
  a(0, 0) = -1.0;
  a(1, 1) = -2.0;
  Eigen::MatrixXd b(2, 1);
  b << 1.0, 0.0;  // the second mode is not reachable
  Eigen::VectorXcd p(2);
  p << -3.0, -4.0;
  EXPECT_THROW(PlacePoles(a, b, p), std::invalid_argument);
  Eigen::VectorXcd bad(4);
  bad << std::complex<double>(-1, 1), std::complex<double>(-1, 2), -3.0, -4.0;
  EXPECT_THROW(PlacePoles(Mh1000A(), Mh1000B(), bad), std::invalid_argument);
}

TEST(ModalSpec, PairsModesAndScoresMargins) {
  // Poles in scrambled order: phugoid first.
  const Eigen::VectorXcd p = PolesFromModes({{1.25, 0.2}, {5.0, 0.7}});
  Eigen::Vector4cd l = p;
  const TwoModes m = PairModes(l);
  EXPECT_NEAR(m.wn_sp, 5.0, 1e-12);
  EXPECT_NEAR(m.zeta_sp, 0.7, 1e-12);
  EXPECT_NEAR(m.wn_ph, 1.25, 1e-12);
  EXPECT_NEAR(m.zeta_ph, 0.2, 1e-12);
  const CriterionVerdict v = EvaluateModes(ModalSpec{}, m);
  EXPECT_TRUE(v.pass);
  EXPECT_NEAR(v.margin, 1.0, 1e-9);  // every quantity at the centre of its range
  // Two real phugoid roots: zeta > 1 fails the phugoid damping range.
  l[0] = -0.5;
  l[1] = -2.0;
  const TwoModes r = PairModes(l);
  EXPECT_NEAR(r.wn_ph, 1.0, 1e-12);
  EXPECT_NEAR(r.zeta_ph, 1.25, 1e-12);
  EXPECT_FALSE(EvaluateModes(ModalSpec{}, r).pass);
}

TEST(ModalSpec, VertexSpreadLimitsApply) {
  // Spread = half range over mid range: w_ph 1.0 .. 1.5 is 0.5 / 2.5 = 20 %.
  EXPECT_NEAR(FrequencySpread(1.0, 1.5), 0.2, 1e-15);
  TwoModes a{4.1, 0.7, 1.02, 0.2};
  TwoModes b{5.9, 0.7, 1.49, 0.2};  // w_ph spread 0.47 / 2.51 = 18.7 % < 20 %
  EXPECT_TRUE(EvaluateModesOverVertices(ModalSpec{}, {a, b}).pass);
  ModalSpec tight;
  tight.max_spread_ph = 0.15;
  EXPECT_FALSE(EvaluateModesOverVertices(tight, {a, b}).pass);
  EXPECT_NEAR(EvaluateModesOverVertices(tight, {a, b}).margin, (0.15 - 0.47 / 2.51) / 0.15, 1e-12);
  // The short-period spread 1.8 / 10 = 18 % stays inside 45 %; at 15 % it fails.
  tight = ModalSpec{};
  tight.max_spread_sp = 0.15;
  EXPECT_FALSE(EvaluateModesOverVertices(tight, {a, b}).pass);
}

TEST(Rgs, CriticalVerticesFollowEquations12To15) {
  ParameterSpace s({{"v", Distribution::Uniform(36.25, 49.05, 42.65)},
                    {"h", Distribution::Uniform(0.0, 328.0, 164.0)},
                    {"m", Distribution::Uniform(2.98, 3.64, 3.31)},
                    {"c", Distribution::Gaussian(-0.3, 0.01)}});
  const auto v = CriticalVertices(s, {0, 3});
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0][0], 49.05);  // A_c^1: all upper
  EXPECT_NEAR(v[0][3], -0.27, 1e-12);
  EXPECT_EQ(v[1][0], 36.25);  // A_c^2: first lower
  EXPECT_EQ(v[3][0], 36.25);  // A_c^M: all lower
  EXPECT_NEAR(v[3][3], -0.33, 1e-12);
  for (const auto& p : v) {
    EXPECT_EQ(p[1], 164.0);
    EXPECT_EQ(p[2], 3.31);
  }
}

TEST(Rgs, FindsGainsInABoxWithKnownGoodFraction) {
  // GIVEN a 2-entry box [0,1]^2 and S = {k0 + k1 <= 0.5}: good volume fraction 1/8
  GainBox box{Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Ones(1, 2)};
  GainCriterion crit = [](const Eigen::MatrixXd& k) {
    const double m = 0.5 - k(0, 0) - k(0, 1);
    return CriterionVerdict{m >= 0.0, m};
  };
  RgsOptions o;
  o.fixed_n = 40000;
  o.seed = 9;
  const RgsResult r1 = RunRgs(box, o, crit);
  EXPECT_EQ(r1.num_samples, 40000);
  EXPECT_NEAR(static_cast<double>(r1.successes.size()) / 40000.0, 0.125, 0.006);
  for (const auto& s : r1.successes) EXPECT_LE(s.gain(0, 0) + s.gain(0, 1), 0.5);
  // AND the same successes for any jobs count
  o.jobs = 3;
  const RgsResult r3 = RunRgs(box, o, crit);
  ASSERT_EQ(r1.successes.size(), r3.successes.size());
  for (std::size_t i = 0; i < r1.successes.size(); ++i) {
    EXPECT_EQ(r1.successes[i].index, r3.successes[i].index);
    EXPECT_EQ(r1.successes[i].gain, r3.successes[i].gain);
  }
  // Log-over-log default
  o.fixed_n = 0;
  o.epsilon = 0.01;
  o.delta = 0.01;
  EXPECT_EQ(RunRgs(box, o, crit).num_samples, 459);
}

TEST(Rgs, ModalVertexCriterionAcceptsThePoles) {
  const Eigen::VectorXcd poles = PolesFromModes({{5.0, 0.7}, {1.25, 0.2}});
  const Eigen::MatrixXd k = PlacePoles(Mh1000A(), Mh1000B(), poles);
  const ModalVertexCriterion crit({Mh1000A()}, {Mh1000B()}, ModalSpec{});
  EXPECT_TRUE(crit(k).pass);
  EXPECT_NEAR(crit(k).margin, 1.0, 1e-6);
  EXPECT_FALSE(crit(Eigen::MatrixXd::Zero(1, 4)).pass);  // open loop: phugoid ~ 0.4 rad/s
  EXPECT_THROW(ModalVertexCriterion({Mh1000A()}, {}, ModalSpec{}), std::invalid_argument);
}

}  // namespace
}  // namespace clearance::prob
