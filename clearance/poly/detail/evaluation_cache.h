#pragma once
// Internal to the polynomial method: the evaluation cache. Evaluates the coefficient function at
// most once per grid point, records every evaluation in PolynomialResult::points (in order) and
// keeps its counters; knows which evaluated points are outside D or undefined.

#include <algorithm>
#include <map>
#include <vector>

#include <Eigen/Dense>

#include "clearance/poly/detail/box_grid.h"
#include "clearance/poly/polynomial_method.h"

namespace clearance::poly::detail {

/// Why a point is first asked for (the evaluation counters of PolynomialResult).
enum class Purpose { kPartition, kRefit, kValidation, kValidationInterior };

/// Evaluates the coefficient function at most once per grid point. Holds references to f,
/// region and result, which must outlive it; not copyable.
class EvaluationCache {
 public:
  /// `budget` is PolynomialOptions::max_evaluations; the box of `result->space` (set before)
  /// maps grid to parameters.
  EvaluationCache(const CoefficientFunction& f, const DRegion& region, int budget,
                  PolynomialResult* result)
      : f_(f), region_(region), budget_(budget), result_(result), lower_(result->space.BoxLower()),
        upper_(result->space.BoxUpper()) {}
  EvaluationCache(const EvaluationCache&) = delete;
  EvaluationCache& operator=(const EvaluationCache&) = delete;

  /// The point at g, evaluated now when not cached (counted under `purpose`). Beyond the budget
  /// an undefined point that is not stored. Throws std::runtime_error when the degree changes;
  /// other exceptions of f than std::domain_error propagate.
  EvaluatedPoint Get(const GridPoint& g, Purpose purpose);

  /// True when an evaluated point in the closed box b is outside D or undefined.
  bool BadPointIn(const IntBox& b) const {
    return std::any_of(bad_.begin(), bad_.end(), [&](const GridPoint& g) { return Contains(b, g); });
  }

  /// Normalised coordinates of every defined evaluated point.
  std::vector<Eigen::VectorXd> DefinedUnitPoints() const {
    std::vector<Eigen::VectorXd> out;
    for (const auto& [g, index] : cache_) {
      if (result_->points[static_cast<size_t>(index)].defined) out.push_back(ToUnit(g));
    }
    return out;
  }
  /// Coefficients of every defined evaluated point (same order as DefinedUnitPoints).
  std::vector<Eigen::VectorXd> DefinedCoefficients() const {
    std::vector<Eigen::VectorXd> out;
    for (const auto& [g, index] : cache_) {
      const EvaluatedPoint& p = result_->points[static_cast<size_t>(index)];
      if (p.defined) out.push_back(p.coefficients);
    }
    return out;
  }

  /// Number of evaluated points strictly inside box b.
  int CountStrictlyInside(const IntBox& b) const {
    int n = 0;
    for (const auto& [g, index] : cache_) {
      bool in = true;
      for (size_t i = 0; i < g.size() && in; ++i) in = g[i] > b.lower[i] && g[i] < b.lower[i] + b.side[i];
      n += in ? 1 : 0;
    }
    return n;
  }

  /// The cached point at g, or nullptr when g was not evaluated (pointer valid until the next Get).
  const EvaluatedPoint* Lookup(const GridPoint& g) const {
    auto it = cache_.find(g);
    return it == cache_.end() ? nullptr : &result_->points[it->second];
  }

  /// Degree of the polynomial (-1 before the first defined point).
  int degree() const { return degree_; }

 private:
  EvaluatedPoint Store(const GridPoint& g, EvaluatedPoint p, bool counted, Purpose purpose);

  const CoefficientFunction& f_;
  const DRegion& region_;
  int budget_;
  PolynomialResult* result_;
  Eigen::VectorXd lower_;  // the parameter box, original units
  Eigen::VectorXd upper_;
  std::map<GridPoint, int> cache_;
  std::vector<GridPoint> bad_;  // evaluated points outside D or undefined
  int degree_ = -1;
};

}  // namespace clearance::poly::detail
