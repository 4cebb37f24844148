#include "clearance/poly/polynomial_method.h"

#include <cmath>
#include <random>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/unit/poly/analytic_families.h"

namespace clearance::poly {
namespace {

using testing::AnalyticFamily;

Eigen::VectorXd ToParams(const results::ParameterSpace& s, const Eigen::VectorXd& unit) {
  return s.BoxLower() + unit.cwiseProduct(s.BoxUpper() - s.BoxLower());
}

// True when the closed-form truth changes within `radius` (normalised, max-norm) of unit point u.
bool NearBoundary(const AnalyticFamily& f, const Eigen::Vector2d& u, double radius) {
  const bool here = f.truth(ToParams(f.space, u));
  constexpr int kRing = 16;
  for (int i = 0; i <= kRing; ++i) {
    for (int j = 0; j <= kRing; ++j) {
      const Eigen::Vector2d q =
          (u + radius * Eigen::Vector2d(2.0 * i / kRing - 1.0, 2.0 * j / kRing - 1.0))
              .cwiseMax(0.0)
              .cwiseMin(1.0);
      if (f.truth(ToParams(f.space, q)) != here) return true;
    }
  }
  return false;
}

class AnalyticFamilies : public ::testing::TestWithParam<int> {
 protected:
  AnalyticFamily family() const { return testing::AllFamilies2D().at(static_cast<size_t>(GetParam())); }
};

TEST_P(AnalyticFamilies, MisclassifiedPointsLieInTheEps2BandAroundTheTrueBoundary) {
  const AnalyticFamily f = family();
  const PolynomialOptions opt;
  const PolynomialResult r = RunPolynomialMethod(f.coefficients, f.space, f.region, opt);
  SCOPED_TRACE(f.name);
  // Both labels occur, so the family really has a boundary inside the box.
  EXPECT_GT(r.Fraction(BoxLabel::kCleared), 0.05);
  EXPECT_GT(r.Fraction(BoxLabel::kNotCleared), 0.05);
  constexpr int kN = 129;
  int wrong = 0, wrong_outside_band = 0, undetermined = 0;
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      const Eigen::Vector2d u((i + 0.5) / kN, (j + 0.5) / kN);
      const Eigen::VectorXd x = ToParams(f.space, u);
      const ResultBox* b = r.Find(x);
      ASSERT_NE(b, nullptr);
      const bool truth = f.truth(x);
      const bool said = b->label == BoxLabel::kCleared ||
                        (b->label == BoxLabel::kUndetermined && b->centre_margin > 0.0);
      if (b->label == BoxLabel::kUndetermined) ++undetermined;
      if (said != truth) {
        ++wrong;
        if (!NearBoundary(f, u, opt.eps2)) {
          ++wrong_outside_band;
          if (wrong_outside_band <= 3) {
            ADD_FAILURE() << "at (" << x.transpose() << ") label " << ToString(b->label)
                          << " margin " << b->centre_margin << " truth " << truth << " box ["
                          << b->lower.transpose() << "] - [" << b->upper.transpose() << "]";
          }
        }
      }
    }
  }
  EXPECT_EQ(wrong_outside_band, 0) << "misclassified far from the boundary";
  EXPECT_LT(wrong, kN * kN / 100);
  // Undetermined boxes are thin: a few eps2-wide strips (along D boundaries and along crossings
  // of primitive boundaries that do not change the verdict).
  EXPECT_LT(undetermined, kN * kN / 10);
}

TEST_P(AnalyticFamilies, DenseSamplingInsideClearedBoxesFindsNoPointOutsideD) {
  const AnalyticFamily f = family();
  const PolynomialResult r = RunPolynomialMethod(f.coefficients, f.space, f.region);
  SCOPED_TRACE(f.name);
  int cleared = 0;
  for (const auto& b : r.boxes) {
    if (b.label != BoxLabel::kCleared) continue;
    ++cleared;
    EXPECT_TRUE(b.validated);
    EXPECT_GT(b.centre_margin, 0.0);
    EXPECT_TRUE(b.centre_margin_true);
    constexpr int kS = 12;
    for (int i = 0; i <= kS; ++i) {
      for (int j = 0; j <= kS; ++j) {
        const Eigen::Vector2d w(static_cast<double>(i) / kS, static_cast<double>(j) / kS);
        const Eigen::VectorXd x = b.lower + w.cwiseProduct(b.upper - b.lower);
        ASSERT_TRUE(f.truth(x)) << "unstable point inside a cleared box at (" << x.transpose()
                                << ")";
      }
    }
  }
  EXPECT_GT(cleared, 0);
}

TEST_P(AnalyticFamilies, NoEvaluatedPointOutsideDLiesInAClearedBox) {
  // The guarantee in its strong form: every model evaluation of the run, whichever box asked for
  // it, counts against every cleared box that contains it (closed boxes).
  const AnalyticFamily f = family();
  const PolynomialResult r = RunPolynomialMethod(f.coefficients, f.space, f.region);
  SCOPED_TRACE(f.name);
  for (const auto& p : r.points) {
    if (p.in_d) continue;
    for (const auto& b : r.boxes) {
      if (b.label != BoxLabel::kCleared) continue;
      const bool inside = (p.params.array() >= b.lower.array()).all() &&
                          (p.params.array() <= b.upper.array()).all();
      EXPECT_FALSE(inside) << "point (" << p.params.transpose() << ") outside D in cleared box ["
                           << b.lower.transpose() << "] - [" << b.upper.transpose() << "]";
    }
  }
}

TEST_P(AnalyticFamilies, EveryPointIsEvaluatedOnceAndCounted) {
  const AnalyticFamily f = family();
  int calls = 0;
  std::set<std::pair<double, double>> seen;
  bool repeated = false;
  auto counted = [&](const Eigen::VectorXd& x) {
    ++calls;
    repeated = !seen.insert({x[0], x[1]}).second || repeated;
    return f.coefficients(x);
  };
  const PolynomialResult r = RunPolynomialMethod(counted, f.space, f.region);
  EXPECT_FALSE(repeated);
  EXPECT_EQ(calls, r.evaluations);
  EXPECT_EQ(static_cast<int>(r.points.size()), r.evaluations);
  EXPECT_EQ(r.fit_evaluations + r.validation_evaluations, r.evaluations);
  // Each stored verdict agrees with the closed form away from the boundary itself.
  for (const auto& p : r.points) {
    ASSERT_TRUE(p.defined);
    EXPECT_EQ(p.coefficients.size(), f.coefficients(p.params).size());
    if (std::abs(p.margin) > 1e-9) {
      EXPECT_EQ(p.in_d, f.truth(p.params)) << p.params.transpose();
    }
  }
  double area = 0.0;
  for (const auto& b : r.boxes) area += b.VolumeFraction();
  EXPECT_NEAR(area, 1.0, 1e-12) << "boxes must tile the space";
}

INSTANTIATE_TEST_SUITE_P(Poly, AnalyticFamilies,
                         ::testing::Range(0, static_cast<int>(testing::AllFamilies2D().size())));

TEST(PolynomialMethod, ThreeAndFourParametersClearOnlyStablePoints) {
  for (int k : {3, 4}) {
    const AnalyticFamily f = testing::Hurwitz3K(k);
    PolynomialOptions opt;
    opt.eps2 = 1.0 / 16;  // keep the 4-D run small
    const PolynomialResult r = RunPolynomialMethod(f.coefficients, f.space, f.region, opt);
    std::mt19937 rng(static_cast<unsigned>(k));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double true_fraction = 0.0;
    constexpr int kSamples = 4000;
    for (int s = 0; s < kSamples; ++s) {
      Eigen::VectorXd w(k);
      for (int i = 0; i < k; ++i) w[i] = u(rng);
      const Eigen::VectorXd x = ToParams(f.space, w);
      const bool truth = f.truth(x);
      true_fraction += truth ? 1.0 / kSamples : 0.0;
      const ResultBox* b = r.Find(x);
      ASSERT_NE(b, nullptr);
      if (b->label == BoxLabel::kCleared) {
        EXPECT_TRUE(truth) << "k=" << k << " x=" << x.transpose();
      }
      if (b->label == BoxLabel::kNotCleared) {
        EXPECT_FALSE(truth) << "k=" << k << " x=" << x.transpose();
      }
    }
    EXPECT_NEAR(r.Fraction(BoxLabel::kCleared), true_fraction, 0.12) << "k=" << k;
    // A slice through the middle of the extra axes tiles the (p, q) plane.
    const Eigen::VectorXd at = ToParams(f.space, Eigen::VectorXd::Constant(k, 0.3));
    double area = 0.0;
    const Eigen::VectorXd range = f.space.BoxUpper() - f.space.BoxLower();
    for (const auto& b : r.Slice(0, 1, at)) {
      area += (b.upper[0] - b.lower[0]) / range[0] * (b.upper[1] - b.lower[1]) / range[1];
    }
    EXPECT_NEAR(area, 1.0, 1e-12);
  }
}

TEST(PolynomialMethod, AnisotropicPartitionSplitsOnlyTheCurvedAxis) {
  // GIVEN coefficients curved along p only (additively affine in q) and no D constraint, so Procedure 2
  // keeps the partition as it is. WHEN partitioning with and without the split-axis choice THEN
  // the anisotropic partition never splits q, and needs far fewer evaluations.
  auto coeffs = [](const Eigen::VectorXd& x) {
    Eigen::VectorXd c(4);
    c << 1.0, 2.0 + std::sin(4.0 * x[0]), 3.0 + x[1], 1.0 + std::exp(x[0]) + 0.5 * x[1];
    return c;
  };
  const results::ParameterSpace box = testing::Box2("p", 0.0, 2.0, "q", 0.0, 2.0);
  PolynomialOptions opt;
  opt.merge_cleared = false;
  opt.validate_cleared = false;
  opt.rouche_ratio = 0.0;  // no D boundary: only the seed's d_eps test drives the partition
  const PolynomialResult aniso = RunPolynomialMethod(coeffs, box, DRegion(), opt);
  opt.anisotropic = false;
  const PolynomialResult iso = RunPolynomialMethod(coeffs, box, DRegion(), opt);
  ASSERT_GT(aniso.partition_boxes, 4);
  int q_split = 0;
  for (const auto& b : aniso.boxes) q_split += b.levels[1] > 0 ? 1 : 0;
  EXPECT_EQ(q_split, 0);
  EXPECT_LT(aniso.evaluations * 2, iso.evaluations);
  double area = 0.0;
  for (const auto& b : aniso.boxes) area += b.VolumeFraction();
  EXPECT_NEAR(area, 1.0, 1e-12);
}

TEST(PolynomialMethod, MergingSiblingClearedBoxesSavesValidationEvaluations) {
  const AnalyticFamily f = testing::Hurwitz3();
  PolynomialOptions opt;
  opt.min_cleared_side = 0.0;  // validate every candidate, so only the merging differs
  const PolynomialResult merged = RunPolynomialMethod(f.coefficients, f.space, f.region, opt);
  opt.merge_cleared = false;
  const PolynomialResult separate = RunPolynomialMethod(f.coefficients, f.space, f.region, opt);
  EXPECT_LT(merged.validation_evaluations, separate.validation_evaluations);
  EXPECT_LT(merged.boxes.size(), separate.boxes.size());
  EXPECT_NEAR(merged.Fraction(BoxLabel::kCleared), separate.Fraction(BoxLabel::kCleared), 0.01);
}

TEST(PolynomialMethod, RoucheCheckKeepsPartitionBoxesFarFromTheBoundary) {
  // GIVEN hurwitz3 WHEN Procedure 1 may keep boxes whose fit cannot move a root across the D
  // boundary (Rouche) THEN it needs fewer boxes and evaluations, with the same cleared area.
  const AnalyticFamily f = testing::Hurwitz3();
  PolynomialOptions opt;
  const PolynomialResult with = RunPolynomialMethod(f.coefficients, f.space, f.region, opt);
  opt.rouche_ratio = 0.0;
  const PolynomialResult without = RunPolynomialMethod(f.coefficients, f.space, f.region, opt);
  EXPECT_LT(with.partition_boxes, without.partition_boxes);
  EXPECT_LT(with.fit_evaluations - with.refit_evaluations, without.fit_evaluations - without.refit_evaluations);
  EXPECT_NEAR(with.Fraction(BoxLabel::kCleared), without.Fraction(BoxLabel::kCleared), 0.02);
}

TEST(PolynomialMethod, BoundarySlicingCutsBoxesAtTheFittedBoundary) {
  // GIVEN a straddling box on an accurate fit WHEN slicing is on THEN some boxes are cut at
  // non-dyadic positions, the boxes still tile the space, and less area is left undetermined.
  const AnalyticFamily f = testing::Hurwitz4Shifted();
  PolynomialOptions opt;
  const PolynomialResult sliced = RunPolynomialMethod(f.coefficients, f.space, f.region, opt);
  opt.boundary_slicing = false;
  const PolynomialResult bisected = RunPolynomialMethod(f.coefficients, f.space, f.region, opt);
  int non_dyadic = 0;
  double area = 0.0;
  for (const auto& b : sliced.boxes) {
    area += b.VolumeFraction();
    double dyadic = 1.0;
    for (int l : b.levels) dyadic *= std::ldexp(1.0, -l);
    non_dyadic += std::abs(dyadic - b.VolumeFraction()) > 1e-15 ? 1 : 0;
  }
  EXPECT_GT(non_dyadic, 0);
  EXPECT_NEAR(area, 1.0, 1e-12);
  EXPECT_LT(sliced.Fraction(BoxLabel::kUndetermined), bisected.Fraction(BoxLabel::kUndetermined));
}

TEST(PolynomialMethod, SmallCertifiedBoxesAreUndeterminedUnlessTheyAreValidated) {
  // GIVEN min_cleared_side = 1 (default) THEN no cleared box has its longest side <= eps1, and
  // the boxes given up carry a positive fit margin; with 0 THEN such small boxes are cleared.
  const AnalyticFamily f = testing::Hurwitz3();
  PolynomialOptions opt;
  auto longest = [&](const ResultBox& b) {
    return ((b.upper - b.lower).cwiseQuotient(f.space.BoxUpper() - f.space.BoxLower())).maxCoeff();
  };
  const PolynomialResult r = RunPolynomialMethod(f.coefficients, f.space, f.region, opt);
  for (const auto& b : r.boxes) {
    if (b.label == BoxLabel::kCleared) {
      EXPECT_GT(longest(b), opt.eps1 * 1.01);
    }
  }
  opt.min_cleared_side = 0.0;
  const PolynomialResult all = RunPolynomialMethod(f.coefficients, f.space, f.region, opt);
  int small = 0;
  for (const auto& b : all.boxes) small += b.label == BoxLabel::kCleared && longest(b) <= opt.eps1 * 1.01 ? 1 : 0;
  EXPECT_GT(small, 0);
  EXPECT_GT(all.Fraction(BoxLabel::kCleared), r.Fraction(BoxLabel::kCleared));
  EXPECT_GT(all.validation_evaluations, r.validation_evaluations);
}

TEST(PolynomialMethod, UndefinedPointsBecomeUndeterminedBoxes) {
  AnalyticFamily f = testing::Hurwitz3();
  auto partial = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    if (x[0] > 1.5 && x[1] > 1.5) throw std::domain_error("no trim");
    return f.coefficients(x);
  };
  const PolynomialResult r = RunPolynomialMethod(partial, f.space, f.region);
  const ResultBox* corner = r.Find(Eigen::Vector2d(1.9, 1.9));
  ASSERT_NE(corner, nullptr);
  EXPECT_EQ(corner->label, BoxLabel::kUndetermined);
  const ResultBox* stable = r.Find(Eigen::Vector2d(1.9, 0.5));
  ASSERT_NE(stable, nullptr);
  EXPECT_EQ(stable->label, BoxLabel::kCleared);
  int undefined = 0;
  for (const auto& p : r.points) undefined += p.defined ? 0 : 1;
  EXPECT_GT(undefined, 0);
}

TEST(PolynomialMethod, LargeFitErrorIsCaughtByValidation) {
  // Exponential coefficient dependence: with a huge d_eps the seed's Procedure 1 keeps one coarse
  // fit, so only the validation on the true model protects the cleared label.
  AnalyticFamily f = testing::Hurwitz3();
  PolynomialOptions opt;
  opt.d_eps = 10.0;
  const PolynomialResult r = RunPolynomialMethod(f.coefficients, f.space, f.region, opt);
  EXPECT_EQ(r.partition_boxes, 1);
  for (const auto& b : r.boxes) {
    if (b.label != BoxLabel::kCleared) continue;
    for (int i = 0; i <= 8; ++i) {
      for (int j = 0; j <= 8; ++j) {
        const Eigen::Vector2d w(i / 8.0, j / 8.0);
        EXPECT_TRUE(f.truth(b.lower + w.cwiseProduct(b.upper - b.lower)));
      }
    }
  }
}

TEST(PolynomialMethod, BadInputThrows) {
  const AnalyticFamily f = testing::Hurwitz3();
  // A flat axis (lower = upper) and an empty space are rejected, naming the field.
  const results::ParameterSpace bad = f.space.WithDistribution(1, results::Distribution::Uniform(0.0, 0.0, 0.0));
  try {
    RunPolynomialMethod(f.coefficients, bad, f.region);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ParameterSpace: bounds of 'q' must be finite with lower < upper");
  }
  EXPECT_THROW(RunPolynomialMethod(f.coefficients, results::ParameterSpace(), f.region), std::invalid_argument);
  PolynomialOptions opt;
  opt.eps2 = 0.0;
  EXPECT_THROW(RunPolynomialMethod(f.coefficients, f.space, f.region, opt), std::invalid_argument);
  auto changing = [](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return x[0] > 1.0 ? Eigen::VectorXd::Ones(3) : Eigen::VectorXd::Ones(4);
  };
  EXPECT_THROW(RunPolynomialMethod(changing, f.space, f.region), std::runtime_error);
}

}  // namespace
}  // namespace clearance::poly
