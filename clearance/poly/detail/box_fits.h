#pragma once
// Internal to the polynomial method: the affine least-squares fits of the characteristic-
// polynomial coefficients over boxes (seed 001, Procedure 1) and Procedure 2's cond() on them.

#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include "clearance/poly/affine_fit.h"
#include "clearance/poly/detail/box_grid.h"
#include "clearance/poly/detail/evaluation_cache.h"
#include "clearance/poly/polynomial_method.h"

namespace clearance::poly::detail {

/// Procedure 2's cond() on an affine fit over a box: zero exclusion per primitive, then the
/// centre roots. Plain value type.
struct FitVerdict {
  bool all_clear = true;     ///< every primitive passes zero exclusion
  bool not_cleared = false;  ///< a passing primitive misses a centre root
  double margin = 0.0;       ///< D margin of the fitted centre polynomial
  /// cond() decides the box (cleared or not cleared) on the fit.
  bool Decided() const { return all_clear || not_cleared; }
};

/// Every affine fit of one run, by index (a fit outlives the box it was made for: children
/// inherit it). Holds references to region, options and cache; not copyable.
class BoxFits {
 public:
  /// k is the number of parameters.
  BoxFits(const DRegion& region, const PolynomialOptions& options, EvaluationCache& cache, size_t k)
      : region_(region), opt_(options), cache_(cache), k_(k) {}
  BoxFits(const BoxFits&) = delete;
  BoxFits& operator=(const BoxFits&) = delete;

  /// Fits b from its vertices and centre (evaluating them under `purpose`) plus its edge
  /// midpoints that were already evaluated, least squares (seed 001 Procedure 1), and records
  /// the fit's estimated boundary shift. Returns the fit index, -1 when a point is undefined.
  int FitOwn(const IntBox& b, Purpose purpose);
  /// Rouche check of the fit (beyond seed): the largest, over the box's evaluated fit points,
  /// of max over the D boundary of |fit - true| / |true| (zero_exclusion.h RoucheRatio). Below
  /// 1 the fitted polynomial has the true number of roots in every primitive at those points.
  double Rouche(const IntBox& b, int fit) const;
  /// The fitted monic polynomial (descending) of fit `fit` at grid point g.
  Eigen::VectorXd FittedPoly(int fit, const GridPoint& g) const;
  /// The fit locates the D boundary to boundary_shift eps2 (estimated, see FitOwn).
  bool AccurateAtBoundary(int fit) const;
  /// Relative error of fit `fit` [-]; NaN for fit < 0.
  double Error(int fit) const;
  /// Procedure 2's cond() on fit `fit` over b: zero exclusion of the fitted family on the
  /// boundary of D per primitive (zero_exclusion.h), then the fitted roots at the centre.
  FitVerdict Classify(const IntBox& b, int fit) const;
  /// Fit `fit` (unchecked).
  const AffineFit& fit(int fit) const { return fits_[static_cast<size_t>(fit)]; }

 private:
  const DRegion& region_;
  const PolynomialOptions& opt_;
  EvaluationCache& cache_;
  size_t k_;
  std::vector<AffineFit> fits_;
  std::vector<double> fit_shift_;  // per fit, estimated boundary shift (normalised units)
};

}  // namespace clearance::poly::detail
