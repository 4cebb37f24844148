// Exact and brute-force cases for the mu bounds.
#include "clearance/mu/mu_bounds.h"

#include <cmath>
#include <complex>
#include <random>

#include <gtest/gtest.h>

namespace clearance::mu {
namespace {

using cd = std::complex<double>;
using Eigen::MatrixXcd;

MatrixXcd Random(int n, std::mt19937* rng) {
  std::normal_distribution<double> nd(0.0, 1.0);
  MatrixXcd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = cd(nd(*rng), nd(*rng));
  return m;
}

double SigmaMax(const MatrixXcd& m) { return Eigen::JacobiSVD<MatrixXcd>(m).singularValues()(0); }

MuOptions NoClosedForm() {
  MuOptions o;
  o.allow_closed_form = false;
  return o;
}

TEST(MuBounds, FullComplexBlockEqualsSigmaMax) {
  std::mt19937 rng(1);
  const MatrixXcd m = Random(4, &rng);
  BlockStructure s{{{BlockKind::kComplexFull, 4, ""}}};
  const MuResult r = ComputeMu(m, s);
  EXPECT_NEAR(r.upper, SigmaMax(m), 1e-10);
  EXPECT_NEAR(r.lower, SigmaMax(m), 1e-6);
}

TEST(MuBounds, RepeatedComplexScalarEqualsSpectralRadius) {
  std::mt19937 rng(2);
  const MatrixXcd m = Random(4, &rng);
  const double rho = Eigen::ComplexEigenSolver<MatrixXcd>(m).eigenvalues().cwiseAbs().maxCoeff();
  BlockStructure s{{{BlockKind::kComplexScalar, 4, ""}}};
  const MuResult r = ComputeMu(m, s);
  EXPECT_GT(SigmaMax(m), 1.2 * rho);  // the unscaled bound is far off, so the test can fail
  EXPECT_NEAR(r.upper, rho, 2e-3 * rho);
  EXPECT_NEAR(r.lower, rho, 1e-8 * rho);
}

TEST(MuBounds, DiagonalMatrixComplexAndReal) {
  MatrixXcd m = MatrixXcd::Zero(3, 3);
  m(0, 0) = 2.0;
  m(1, 1) = cd(0.0, 3.0);
  m(2, 2) = -1.0;
  const MuResult c = ComputeMu(m, ComplexScalars(3));
  EXPECT_NEAR(c.upper, 3.0, 1e-6);
  EXPECT_NEAR(c.lower, 3.0, 1e-9);
  // Real blocks: the imaginary entry 3j cannot be made singular by a real delta.
  const MuResult r = ComputeMu(m, RealScalars(3));
  EXPECT_NEAR(r.upper, 2.0, 1e-3);
  EXPECT_NEAR(r.lower, 2.0, 1e-9);
  EXPECT_NEAR(r.lower_detail.worst_real[0], 0.5, 1e-9);
}

TEST(MuBounds, RealScalarOfImaginaryNumberHasZeroMu) {
  MatrixXcd m(1, 1);
  m(0, 0) = cd(0.0, 1.0);
  const MuResult r = ComputeMu(m, RealScalars(1));
  EXPECT_LT(r.upper, 1e-2);
  EXPECT_EQ(r.lower, 0.0);
}

TEST(MuBounds, TwoComplexScalarBlocksExact) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const MatrixXcd m = Random(2, &rng);
    // Reference: dense scan of d in D = diag(d, 1), then a local golden refinement.
    auto f = [&](double ld) {
      MatrixXcd s = m;
      s(0, 1) *= std::exp(ld);
      s(1, 0) /= std::exp(ld);
      return SigmaMax(s);
    };
    double best = 1e300, bl = 0;
    for (int k = -4000; k <= 4000; ++k) {
      const double v = f(k * 1e-3);
      if (v < best) { best = v; bl = k * 1e-3; }
    }
    double a = bl - 1e-3, b = bl + 1e-3;
    for (int it = 0; it < 60; ++it) {
      const double c1 = a + 0.382 * (b - a), c2 = a + 0.618 * (b - a);
      if (f(c1) < f(c2)) b = c2; else a = c1;
    }
    best = f(0.5 * (a + b));
    const MuResult opt = ComputeMu(m, ComplexScalars(2), NoClosedForm());
    const MuResult closed = ComputeMu(m, ComplexScalars(2));
    EXPECT_NEAR(opt.upper, best, 1e-5 * best) << trial;
    EXPECT_NEAR(closed.upper, best, 1e-9 * best) << trial;
    EXPECT_NEAR(opt.lower, best, 1e-4 * best) << trial;
  }
}

TEST(MuBounds, ThreeComplexScalarBlocksLowerMeetsUpper) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 10; ++trial) {
    const MatrixXcd m = Random(3, &rng);
    const MuResult r = ComputeMu(m, ComplexScalars(3));
    EXPECT_LE(r.upper, SigmaMax(m) + 1e-12);
    EXPECT_NEAR(r.lower, r.upper, 1e-3 * r.upper) << trial;
    // The returned perturbation is singular: det(I - M Delta) = 0.
    const cd det = (MatrixXcd::Identity(3, 3) - m * r.lower_detail.worst_delta).determinant();
    EXPECT_LT(std::abs(det), 1e-8);
  }
}

TEST(MuBounds, TwoFullBlocksLowerMeetsUpper) {
  std::mt19937 rng(5);
  BlockStructure s{{{BlockKind::kComplexFull, 2, ""}, {BlockKind::kComplexFull, 2, ""}}};
  for (int trial = 0; trial < 5; ++trial) {
    const MatrixXcd m = Random(4, &rng);
    const MuResult r = ComputeMu(m, s);
    EXPECT_NEAR(r.lower, r.upper, 1e-3 * r.upper) << trial;
  }
}

// Exact real mu of a 2x2 complex M with two real scalars: det(I - M diag(x, y)) = 0 is affine
// in y, so y(x) is explicit; the real solutions are where Im y(x) changes sign.
double RealMuBruteForce2(const MatrixXcd& m) {
  const cd dt = m.determinant();
  auto y_of = [&](double x) { return (1.0 - m(0, 0) * x) / (m(1, 1) - dt * x); };
  double best = 1e300;
  const int kN = 200000;
  const double r = 50.0;
  double xp = -r;
  cd yp = y_of(xp);
  for (int k = 1; k <= kN; ++k) {
    const double x = -r + 2.0 * r * k / kN;
    const cd y = y_of(x);
    if ((yp.imag() <= 0) != (y.imag() <= 0)) {
      double a = xp, b = x;
      for (int it = 0; it < 60; ++it) {
        const double c = 0.5 * (a + b);
        if ((y_of(a).imag() <= 0) == (y_of(c).imag() <= 0)) a = c; else b = c;
      }
      const cd ys = y_of(b);
      if (std::abs(ys.imag()) < 1e-6 * (1 + std::abs(ys))) best = std::min(best, std::max(std::abs(b), std::abs(ys.real())));
    }
    xp = x;
    yp = y;
  }
  return best > 1e299 ? 0.0 : 1.0 / best;
}

TEST(MuBounds, RealTwoParameterBracketsBruteForce) {
  std::mt19937 rng(6);
  int nonzero = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const MatrixXcd m = Random(2, &rng);
    const double truth = RealMuBruteForce2(m);
    const MuResult r = ComputeMu(m, RealScalars(2));
    if (truth > 0) ++nonzero;
    EXPECT_LE(r.lower, truth * (1 + 1e-6) + 1e-9) << trial;
    EXPECT_GE(r.upper, truth * (1 - 1e-6)) << trial;
    EXPECT_LE(r.upper, SigmaMax(m) * (1 + 1e-9)) << trial;
    // With two real scalars the line search is exact up to the vertex choice.
    EXPECT_NEAR(r.lower, truth, 1e-4 * truth + 1e-9) << trial;
  }
  EXPECT_GT(nonzero, 3);
}

TEST(MuBounds, CheapCertificatesNeverFallBelowTheTruth) {
  // The Osborne-balanced sigma_max and the value re-evaluated at returned scalings are upper
  // bounds too (the sweep skips frequencies with them), so they may not fall below brute force.
  std::mt19937 rng(12);
  for (int trial = 0; trial < 12; ++trial) {
    const MatrixXcd m = Random(2, &rng);
    const double truth = RealMuBruteForce2(m);
    const UpperBound osb = OsborneUpperBound(m, RealScalars(2));
    const UpperBound opt = MuUpperBound(m, RealScalars(2));
    EXPECT_GE(osb.value, truth * (1 - 1e-9)) << trial;
    EXPECT_GE(osb.value, opt.value * (1 - 1e-9)) << trial;  // optimisation starts from Osborne
    // Re-evaluating the certificate reproduces the bound.
    EXPECT_NEAR(UpperBoundAt(m, RealScalars(2), opt.scalings), opt.value, 1e-9 * opt.value + 1e-12) << trial;
    // Any scalings (here those of another matrix) certify a bound >= the truth.
    const MatrixXcd other = Random(2, &rng);
    EXPECT_GE(UpperBoundAt(m, RealScalars(2), MuUpperBound(other, RealScalars(2)).scalings), truth * (1 - 1e-9)) << trial;
  }
  // Complex scalars: the Osborne bound is sigma_max of the balanced matrix.
  const MatrixXcd m = Random(3, &rng);
  const UpperBound osb = OsborneUpperBound(m, ComplexScalars(3));
  EXPECT_GE(osb.value, MuUpperBound(m, ComplexScalars(3)).value * (1 - 1e-9));
  EXPECT_GE(osb.value, MuLowerBound(m, ComplexScalars(3)).value * (1 - 1e-9));
  EXPECT_THROW(UpperBoundAt(m, ComplexScalars(3), Eigen::VectorXd::Zero(7)), std::invalid_argument);
}

TEST(MuBounds, RealThreeParameterRealMatrixBracketsGrid) {
  std::mt19937 rng(7);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    MatrixXcd m(3, 3);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m(i, j) = nd(rng);
    // Brute force over a grid of the cube surface: max over d of the largest real eigenvalue
    // modulus of M diag(d) (a lower estimate of the truth, exact at the grid resolution).
    double grid = 0.0;
    const int g = 40;
    for (int a = 0; a <= g; ++a)
      for (int b = 0; b <= g; ++b)
        for (int face = 0; face < 6; ++face) {
          double d[3];
          const int fixed = face / 2;
          d[fixed] = face % 2 ? 1.0 : -1.0;
          d[(fixed + 1) % 3] = -1.0 + 2.0 * a / g;
          d[(fixed + 2) % 3] = -1.0 + 2.0 * b / g;
          MatrixXcd md = m;
          for (int j = 0; j < 3; ++j) md.col(j) *= d[j];
          Eigen::ComplexEigenSolver<MatrixXcd> es(md, false);
          for (int k = 0; k < 3; ++k)
            if (std::abs(es.eigenvalues()(k).imag()) < 1e-12) grid = std::max(grid, std::abs(es.eigenvalues()(k)));
        }
    const MuResult r = ComputeMu(m, RealScalars(3));
    EXPECT_GE(r.upper, grid * (1 - 1e-9)) << trial;
    EXPECT_GE(r.lower, grid * (1 - 2e-2)) << trial;  // grid is itself a lower estimate
    EXPECT_LE(r.lower, r.upper * (1 + 1e-9)) << trial;
  }
}

TEST(MuBounds, LowerNeverExceedsUpperOnRandomMixedProblems) {
  std::mt19937 rng(8);
  std::vector<BlockStructure> structures = {
      RealScalars(4),
      ComplexScalars(4),
      {{{BlockKind::kRealScalar, 1, ""}, {BlockKind::kComplexScalar, 1, ""}, {BlockKind::kComplexFull, 2, ""}}},
      {{{BlockKind::kRealScalar, 2, ""}, {BlockKind::kComplexScalar, 2, ""}}},
  };
  for (const auto& s : structures) {
    for (int trial = 0; trial < 8; ++trial) {
      const MatrixXcd m = Random(s.Dimension(), &rng);
      const MuResult r = ComputeMu(m, s);
      EXPECT_LE(r.lower_detail.value, r.upper * (1 + 1e-8));
      EXPECT_LE(r.upper, SigmaMax(m) * (1 + 1e-9));
      if (r.lower > 0) {
        const int n = s.Dimension();
        const Eigen::VectorXd sv =
            Eigen::JacobiSVD<MatrixXcd>(MatrixXcd::Identity(n, n) - m * r.lower_detail.worst_delta).singularValues();
        EXPECT_LT(sv(n - 1), 1e-7 * sv(0));
      }
    }
  }
}

TEST(MuBounds, RejectsWrongDimension) {
  EXPECT_THROW(MuUpperBound(MatrixXcd::Zero(2, 3), ComplexScalars(2)), std::invalid_argument);
  EXPECT_THROW(MuUpperBound(MatrixXcd::Zero(3, 3), ComplexScalars(2)), std::invalid_argument);
}

}  // namespace
}  // namespace clearance::mu
