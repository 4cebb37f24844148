#include "clearance/poly/detail/box_fits.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "clearance/poly/polynomial_roots.h"
#include "clearance/poly/zero_exclusion.h"

namespace clearance::poly::detail {

// Fit from the box's vertices and centre (evaluating them) plus its edge midpoints that were
// already evaluated; -1 when a point is undefined. Least squares, seed 001 Procedure 1.
int BoxFits::FitOwn(const IntBox& b, Purpose purpose) {
  std::vector<Eigen::VectorXd> xs, values;
  std::vector<GridPoint> at;
  std::vector<double> margins;
  bool all_defined = true;
  auto add = [&](const GridPoint& g) {
    const EvaluatedPoint p = cache_.Get(g, purpose);
    if (!p.defined) {
      all_defined = false;
      return;
    }
    at.push_back(g);
    margins.push_back(p.margin);
    xs.push_back(ToUnit(g));
    values.push_back(p.coefficients.tail(p.coefficients.size() - 1));
  };
  for (size_t v = 0; v < (size_t{1} << k_); ++v) add(Vertex(b, v));
  add(Centre(b));
  if (!all_defined) return -1;
  for (size_t i = 0; i < k_; ++i) {
    for (size_t v = 0; v < (size_t{1} << k_); ++v) {
      if (v & (size_t{1} << i)) continue;
      const GridPoint g = EdgeMidpoint(b, v, i);
      const EvaluatedPoint* p = cache_.Lookup(g);
      if (p == nullptr || !p->defined) continue;
      at.push_back(g);
      margins.push_back(p->margin);
      xs.push_back(ToUnit(g));
      values.push_back(p->coefficients.tail(p->coefficients.size() - 1));
    }
  }
  // Local coordinate z = (x - centre) / h with h the half of the longest side.
  const double half = 0.5 * Fraction(b.MaxSide());
  fits_.push_back(FitAffine(xs, values, ToUnit(Centre(b)), half));
  const int fit = static_cast<int>(fits_.size()) - 1;
  // Boundary shift of the fit (beyond seed): the D margin error of the fitted polynomial at
  // the fit points, divided by the margin's slope over the box (its range over those points
  // per longest side), estimates how far the fitted D boundary lies from the true one
  // [normalised units]. Infinite when the margin is flat over the box.
  double err = 0.0, lo = margins[0], hi = margins[0];
  for (size_t i = 0; i < at.size(); ++i) {
    err = std::max(err, std::abs(region_.WorstMargin(PolynomialRoots(FittedPoly(fit, at[i]))) - margins[i]));
    lo = std::min(lo, margins[i]);
    hi = std::max(hi, margins[i]);
  }
  fit_shift_.push_back(hi > lo ? err / (hi - lo) * Fraction(b.MaxSide())
                               : (err > 0.0 ? std::numeric_limits<double>::infinity() : 0.0));
  return fit;
}

// Rouche check of the fit (beyond seed): the largest, over the box's evaluated fit points, of
// max over the D boundary of |fit - true| / |true| (zero_exclusion.h RoucheRatio). Below 1 the
// fitted polynomial has the true number of roots in every primitive at each of those points.
double BoxFits::Rouche(const IntBox& b, int fit) const {
  double worst = 0.0;
  auto check = [&](const GridPoint& g) {
    const EvaluatedPoint* p = cache_.Lookup(g);
    if (p == nullptr || !p->defined) return;
    const Eigen::VectorXd dp = FittedPoly(fit, g) - p->coefficients;
    worst = std::max(worst, RoucheRatio(p->coefficients, dp, region_));
  };
  for (size_t v = 0; v < (size_t{1} << k_); ++v) check(Vertex(b, v));
  check(Centre(b));
  for (size_t i = 0; i < k_; ++i) {
    for (size_t v = 0; v < (size_t{1} << k_); ++v) {
      if (!(v & (size_t{1} << i))) check(EdgeMidpoint(b, v, i));
    }
  }
  return worst;
}

Eigen::VectorXd BoxFits::FittedPoly(int fit, const GridPoint& g) const {
  const AffineFit& f = fits_[static_cast<size_t>(fit)];
  Eigen::VectorXd p(f.offset.size() + 1);
  p[0] = 1.0;
  p.tail(f.offset.size()) = f.At(ToUnit(g));
  return p;
}

// The fit locates the D boundary to boundary_shift eps2 (estimated, see FitOwn).
bool BoxFits::AccurateAtBoundary(int fit) const {
  return fit_shift_[static_cast<size_t>(fit)] <= opt_.boundary_shift * opt_.eps2;
}

double BoxFits::Error(int fit) const {
  return fit >= 0 ? fits_[static_cast<size_t>(fit)].error : std::numeric_limits<double>::quiet_NaN();
}

FitVerdict BoxFits::Classify(const IntBox& b, int fit) const {
  std::vector<Eigen::VectorXd> vertex_polys;
  for (size_t v = 0; v < (size_t{1} << k_); ++v) vertex_polys.push_back(FittedPoly(fit, Vertex(b, v)));
  const std::vector<bool> clear = BoxZeroExclusion(vertex_polys, static_cast<int>(k_), region_);
  const Eigen::VectorXcd roots = PolynomialRoots(FittedPoly(fit, Centre(b)));
  FitVerdict out;
  out.margin = region_.WorstMargin(roots);
  const auto& prims = region_.primitives();
  for (size_t i = 0; i < prims.size(); ++i) {
    if (!clear[i]) {
      out.all_clear = false;
      continue;
    }
    for (Eigen::Index r = 0; r < roots.size(); ++r) {
      if (!prims[i].Contains(roots[r])) out.not_cleared = true;
    }
  }
  return out;
}

}  // namespace clearance::poly::detail
