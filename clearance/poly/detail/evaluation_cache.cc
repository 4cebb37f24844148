#include "clearance/poly/detail/evaluation_cache.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

#include "clearance/poly/polynomial_roots.h"

namespace clearance::poly::detail {

EvaluatedPoint EvaluationCache::Get(const GridPoint& g, Purpose purpose) {
  const bool for_validation = purpose == Purpose::kValidation || purpose == Purpose::kValidationInterior;
  auto it = cache_.find(g);
  if (it != cache_.end()) return result_->points[it->second];
  EvaluatedPoint p;
  p.params = lower_ + ToUnit(g).cwiseProduct(upper_ - lower_);
  p.for_validation = for_validation;
  p.margin = -std::numeric_limits<double>::infinity();
  if (result_->evaluations >= budget_) {
    result_->budget_exhausted = true;
    return Store(g, std::move(p), /*counted=*/false, purpose);
  }
  Eigen::VectorXd c;
  bool ok = true;
  try {
    c = f_(p.params);
  } catch (const std::domain_error&) {
    ok = false;
  }
  if (ok && (c.size() < 2 || !c.allFinite() || c[0] == 0.0)) ok = false;
  if (ok) {
    c /= c[0];
    if (degree_ < 0) degree_ = static_cast<int>(c.size()) - 1;
    if (c.size() != degree_ + 1) {
      throw std::runtime_error("polynomial method: coefficient function changed degree");
    }
    p.coefficients = c;
    p.defined = true;
    const Eigen::VectorXcd roots = PolynomialRoots(c);
    p.in_d = region_.ContainsAll(roots);
    p.margin = region_.WorstMargin(roots);
  }
  return Store(g, std::move(p), /*counted=*/true, purpose);
}

EvaluatedPoint EvaluationCache::Store(const GridPoint& g, EvaluatedPoint p, bool counted, Purpose purpose) {
  if (counted) {
    ++result_->evaluations;
    if (p.for_validation) {
      ++result_->validation_evaluations;
      if (purpose == Purpose::kValidationInterior) ++result_->validation_interior_evaluations;
    } else {
      ++result_->fit_evaluations;
      if (purpose == Purpose::kRefit) ++result_->refit_evaluations;
    }
    if (!p.in_d) bad_.push_back(g);
    result_->points.push_back(std::move(p));
    cache_[g] = static_cast<int>(result_->points.size()) - 1;
    return result_->points.back();
  }
  return p;  // budget exhausted: undefined, not stored in the result
}

}  // namespace clearance::poly::detail
