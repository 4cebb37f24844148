#include "clearance/poly/zero_exclusion.h"

#include <random>

#include <gtest/gtest.h>

#include "clearance/poly/polynomial_roots.h"

namespace clearance::poly {
namespace {

using C = std::complex<double>;

Eigen::VectorXd FromRoots(const std::vector<C>& roots) {
  Eigen::VectorXcd p = Eigen::VectorXcd::Ones(1);
  for (const C& r : roots) {
    Eigen::VectorXcd q = Eigen::VectorXcd::Zero(p.size() + 1);
    q.head(p.size()) += p;
    q.tail(p.size()) -= r * p;
    p = q;
  }
  return p.real();
}

// Random real monic polynomial of the given degree from conjugate pairs and real roots.
Eigen::VectorXd RandomPoly(int degree, std::mt19937* rng) {
  std::uniform_real_distribution<double> re(-3.0, 1.0), im(0.0, 3.0);
  std::vector<C> roots;
  while (static_cast<int>(roots.size()) < degree) {
    if (degree - static_cast<int>(roots.size()) >= 2 && (*rng)() % 2) {
      const C r(re(*rng), im(*rng));
      roots.push_back(r);
      roots.push_back(std::conj(r));
    } else {
      roots.push_back(C(re(*rng), 0.0));
    }
  }
  return FromRoots(roots);
}

DPrimitive RandomPrimitive(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  switch ((*rng)() % 4) {
    case 0:
      return DPrimitive::HalfPlane(-0.5 + 1.5 * u(*rng));
    case 1:
      return DPrimitive::Sector(0.8 * u(*rng));
    case 2:
      return DPrimitive::Disk(0.5 + 2.5 * u(*rng), -2.0 + 2.5 * u(*rng));
    default: {
      const double w1 = (*rng)() % 4 == 0 ? 0.0 : 1.5 * u(*rng);
      return DPrimitive::Band(w1, w1 + 0.5 + 2.5 * u(*rng));
    }
  }
}

int CountInside(const Eigen::VectorXd& p, const DPrimitive& d) {
  const Eigen::VectorXcd r = PolynomialRoots(p);
  int n = 0;
  for (Eigen::Index i = 0; i < r.size(); ++i) n += d.Contains(r[i]) ? 1 : 0;
  return n;
}

double DistanceToNearestRoot(const Eigen::VectorXd& p, C s) {
  const Eigen::VectorXcd r = PolynomialRoots(p);
  double best = 1e300;
  for (Eigen::Index i = 0; i < r.size(); ++i) best = std::min(best, std::abs(r[i] - s));
  return best;
}

TEST(ZeroExclusion, ComposeOnPieceMatchesDirectEvaluation) {
  std::mt19937 rng(7);
  const Eigen::VectorXd p = RandomPoly(5, &rng);
  const C j(0.0, 1.0);
  for (const auto& prim : {DPrimitive::HalfPlane(0.3), DPrimitive::Sector(0.4),
                           DPrimitive::Disk(1.3, -0.7)}) {
    const BoundaryPiece piece = prim.Boundary().at(0);
    const Eigen::VectorXcd q = ComposeOnPiece(p, 5, piece);
    for (double w : {-1.3, 0.0, 0.4, 2.5}) {
      C value(0.0, 0.0);
      for (Eigen::Index i = q.size() - 1; i >= 0; --i) value = value * w + q[i];
      C direct = EvaluatePolynomial(p, piece.At(w));
      if (piece.kind == BoundaryPiece::Kind::kCircle) direct *= std::pow(1.0 - j * w, 5);
      EXPECT_NEAR(std::abs(value - direct), 0.0, 1e-10 * (1.0 + std::abs(direct)));
    }
  }
}

TEST(ZeroExclusion, SegmentThroughImaginaryAxisHasKnownWitness) {
  // s^2 + (1 - 2t) s + 1: roots on the imaginary axis (s = j) at t = 1/2.
  Eigen::VectorXd a(3), b(3);
  a << 1.0, 1.0, 1.0;
  b << 1.0, -1.0, 1.0;
  const SegmentCrossing c = SegmentCrossesBoundary(a, b, DPrimitive::HalfPlane(0.0));
  ASSERT_TRUE(c.found);
  EXPECT_FALSE(c.degenerate);
  EXPECT_NEAR(c.t, 0.5, 1e-12);
  EXPECT_NEAR(std::abs(c.s), 1.0, 1e-12);
  // The same segment restricted to t in [0, 0.4] stays stable.
  Eigen::VectorXd b2(3);
  b2 << 1.0, 0.2, 1.0;
  EXPECT_FALSE(SegmentCrossesBoundary(a, b2, DPrimitive::HalfPlane(0.0)).found);
}

TEST(ZeroExclusion, RealRootCrossingCircleAnchor) {
  // (s + 2 - 2t)(s + 5): the root 2t - 2 crosses the disk |s + 1| < 0.5 boundary at s = -1.5
  // (t = 0.25) and s = -0.5 (t = 0.75).
  Eigen::VectorXd a = FromRoots({C(-2.0, 0.0), C(-5.0, 0.0)});
  Eigen::VectorXd b = FromRoots({C(0.0, 0.0), C(-5.0, 0.0)});
  const SegmentCrossing c = SegmentCrossesBoundary(a, b, DPrimitive::Disk(0.5, -1.0));
  ASSERT_TRUE(c.found);
  EXPECT_NEAR(std::abs(c.s + 1.0), 0.5, 1e-9);
  EXPECT_NEAR(DistanceToNearestRoot(a + c.t * (b - a), c.s), 0.0, 1e-9);
}

TEST(ZeroExclusion, AgreesWithBruteForceRootTrackingOnRandomSegments) {
  std::mt19937 rng(20240501);
  int crossings = 0, clean = 0, found_between_samples = 0;
  constexpr int kCases = 400;
  constexpr int kSteps = 2000;
  for (int c = 0; c < kCases; ++c) {
    const int degree = 2 + static_cast<int>(rng() % 4);
    const Eigen::VectorXd a = RandomPoly(degree, &rng);
    const Eigen::VectorXd b = RandomPoly(degree, &rng);
    const DPrimitive d = RandomPrimitive(&rng);
    const SegmentCrossing exact = SegmentCrossesBoundary(a, b, d);
    bool changed = false;
    int last = CountInside(a, d);
    for (int i = 1; i <= kSteps && !changed; ++i) {
      const double t = static_cast<double>(i) / kSteps;
      const int now = CountInside(a + t * (b - a), d);
      changed = now != last;
      last = now;
    }
    SCOPED_TRACE(testing::Message() << "case " << c << " " << d.Describe() << " degree " << degree);
    if (changed) {
      EXPECT_TRUE(exact.found) << "brute force saw the root count change";
    }
    if (exact.found) {
      ++crossings;
      ASSERT_FALSE(exact.degenerate);
      EXPECT_GE(exact.t, 0.0);
      EXPECT_LE(exact.t, 1.0);
      EXPECT_NEAR(d.Margin(exact.s), 0.0, 1e-9);
      const double dist = DistanceToNearestRoot(a + exact.t * (b - a), exact.s);
      EXPECT_LT(dist, 1e-5 * (1.0 + std::abs(exact.s))) << "witness is not a root";
      if (!changed) ++found_between_samples;
    } else {
      ++clean;
    }
  }
  // Both outcomes must be well represented, or the test proves little.
  EXPECT_GT(crossings, kCases / 5);
  EXPECT_GT(clean, kCases / 5);
  EXPECT_LT(found_between_samples, kCases / 10);
}

TEST(ZeroExclusion, BoxFamilyAgreesWithDenseSampling) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int blocked = 0, passed = 0;
  for (int c = 0; c < 120; ++c) {
    const int degree = 3 + static_cast<int>(rng() % 2);
    const Eigen::VectorXd p0 = RandomPoly(degree, &rng);
    Eigen::VectorXd g0 = Eigen::VectorXd::Zero(degree + 1), g1 = g0;
    for (int i = 1; i <= degree; ++i) {
      g0[i] = 0.6 * u(rng) * (1.0 + std::abs(p0[i]));
      g1[i] = 0.6 * u(rng) * (1.0 + std::abs(p0[i]));
    }
    std::vector<Eigen::VectorXd> verts;
    for (int v = 0; v < 4; ++v) verts.push_back(p0 + (v & 1) * g0 + ((v >> 1) & 1) * g1);
    const DRegion region(RandomPrimitive(&rng));
    const bool clear = BoxZeroExclusion(verts, 2, region).at(0);
    int first = -1;
    bool constant = true;
    for (int i = 0; i <= 40 && constant; ++i) {
      for (int j = 0; j <= 40 && constant; ++j) {
        const int n = CountInside(p0 + (i / 40.0) * g0 + (j / 40.0) * g1, region.primitives()[0]);
        if (first < 0) first = n;
        constant = n == first;
      }
    }
    if (!constant) {
      EXPECT_FALSE(clear) << "case " << c << ": count changes inside the box";
    }
    (clear ? passed : blocked)++;
  }
  EXPECT_GT(blocked, 20);
  EXPECT_GT(passed, 20);
}

TEST(RoucheRatio, SmallRatioMeansTheSameRootCountInEveryPrimitive) {
  // GIVEN random polynomials and random perturbations of the lower coefficients WHEN the sampled
  // Rouche ratio on the boundary of D is below 1 THEN the perturbed polynomial has the same number
  // of roots in the primitive; and a perturbation that changes the count has a ratio >= 1.
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int small = 0, changed = 0;
  for (int c = 0; c < 300; ++c) {
    const int degree = 2 + static_cast<int>(rng() % 4);
    const Eigen::VectorXd p = RandomPoly(degree, &rng);
    Eigen::VectorXd dp = Eigen::VectorXd::Zero(degree + 1);
    const double size = std::pow(10.0, -3.0 + 3.0 * (u(rng) + 1.0) / 2.0);
    for (int i = 1; i <= degree; ++i) dp[i] = size * u(rng) * (1.0 + std::abs(p[i]));
    const DPrimitive d = RandomPrimitive(&rng);
    const double ratio = RoucheRatio(p, dp, DRegion(d));
    const bool same = CountInside(p, d) == CountInside(p + dp, d);
    SCOPED_TRACE(testing::Message() << "case " << c << " " << d.Describe() << " ratio " << ratio);
    if (ratio < 1.0) {
      ++small;
      EXPECT_TRUE(same);
    }
    if (!same) {
      ++changed;
      EXPECT_GE(ratio, 1.0);
    }
  }
  EXPECT_GT(small, 50);
  EXPECT_GT(changed, 20);
  EXPECT_EQ(RoucheRatio(FromRoots({C(-1.0, 0.0), C(-2.0, 0.0)}), Eigen::VectorXd::Zero(3),
                        DRegion::HalfPlane(0.0)),
            0.0);
}

}  // namespace
}  // namespace clearance::poly
