#include "clearance/poly/polynomial_method.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "clearance/geometry/map_slice.h"
#include "clearance/poly/detail/box_fits.h"
#include "clearance/poly/detail/box_grid.h"
#include "clearance/poly/detail/box_outcomes.h"
#include "clearance/poly/detail/evaluation_cache.h"
#include "clearance/poly/detail/map_refinement.h"
#include "clearance/poly/detail/procedure1.h"
#include "clearance/poly/detail/procedure2.h"
#include "clearance/poly/detail/validation.h"

// The method's parts live in detail/: the grid and box geometry (box_grid), the evaluation cache
// (evaluation_cache), the affine fits and cond() (box_fits), Procedure 1 (procedure1), Procedure 2
// (procedure2), the validation of cleared boxes (validation), the emitted boxes (box_outcomes)
// and the map refinement of undetermined boxes (map_refinement). This file runs them in order.

namespace clearance::poly {
namespace {

// Procedure 1, then Procedure 2 with validation on all leaves at once, the re-examination of
// cleared boxes, and the map refinement; fills result->boxes and the counters.
void RunProcedures(const CoefficientFunction& f, const DRegion& region, const PolynomialOptions& opt,
                   PolynomialResult* result) {
  const size_t k = static_cast<size_t>(result->space.size());
  detail::EvaluationCache cache(f, region, opt.max_evaluations, result);
  detail::BoxFits fits(region, opt, cache, k);
  detail::BoxOutcomes outcomes(result->space, cache, fits);
  std::vector<detail::Work> stack;
  detail::ClearedValidation validation(region, opt, k, cache, fits, outcomes, result, &stack);
  detail::Procedure2 procedure2(opt, k, fits, outcomes, validation, &stack);

  // Procedure 1: adaptive partition (seed 001), splitting only the axes that need it.
  const std::vector<detail::PartitionLeaf> leaves = detail::PartitionUnitBox(opt, k, cache, fits);
  result->partition_boxes = static_cast<int>(leaves.size());
  // Procedure 2: D-stability of each box of the partition.
  for (const auto& leaf : leaves) {
    if (leaf.fit < 0) {
      outcomes.Emit(leaf.box, BoxLabel::kUndetermined, std::numeric_limits<double>::quiet_NaN(),
                    -std::numeric_limits<double>::infinity(), false, false, -1, true);
      continue;
    }
    stack.push_back({leaf.box, leaf.fit, true});
  }
  procedure2.ProcessStack();  // all leaves at once: cleared candidates of neighbouring leaves unite
  // Points evaluated after a box was cleared (by its neighbours) may lie on its closed
  // boundary: a cleared box that contains any evaluated point outside D is examined again.
  std::vector<detail::Emitted>& emitted = outcomes.emitted();
  for (bool again = opt.validate_cleared; again;) {
    again = false;
    for (size_t e = 0; e < emitted.size(); ++e) {
      if (emitted[e].removed || emitted[e].out.label != BoxLabel::kCleared) continue;
      if (!cache.BadPointIn(emitted[e].box)) continue;
      emitted[e].removed = true;
      again = true;
      validation.RejectCleared({emitted[e].box, emitted[e].fit, emitted[e].own});
    }
    procedure2.ProcessStack();
  }
  if (opt.local_map_refit) detail::RefineUndeterminedMargins(opt, region, k, cache, &emitted);
  for (auto& e : emitted) {
    if (!e.removed) result->boxes.push_back(std::move(e.out));
  }
}

}  // namespace


void ValidateBox(const results::ParameterSpace& space) {
  const int k = space.size();
  if (k < 1 || k > 10) throw std::invalid_argument("ParameterSpace: lower: need 1..10 parameters");
  const Eigen::VectorXd lower = space.BoxLower(), upper = space.BoxUpper();
  for (Eigen::Index i = 0; i < k; ++i) {
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || !(lower[i] < upper[i])) {
      throw std::invalid_argument("ParameterSpace: bounds of '" + space.parameter(static_cast<int>(i)).name +
                                  "' must be finite with lower < upper");
    }
  }
}

double PolynomialResult::Fraction(BoxLabel label) const {
  double f = 0.0;
  for (const auto& b : boxes) {
    if (b.label == label) f += b.VolumeFraction();
  }
  return f;
}

const ResultBox* PolynomialResult::Find(const Eigen::VectorXd& params) const {
  if (params.size() != space.size()) return nullptr;
  const Eigen::VectorXd lower = space.BoxLower(), upper = space.BoxUpper();
  for (Eigen::Index i = 0; i < params.size(); ++i) {
    if (params[i] < lower[i] || params[i] > upper[i]) return nullptr;
  }
  for (const auto& b : boxes) {
    bool in = true;
    for (Eigen::Index i = 0; i < params.size() && in; ++i) {
      const bool top = b.upper[i] >= upper[i];
      in = params[i] >= b.lower[i] && (params[i] < b.upper[i] || (top && params[i] <= b.upper[i]));
    }
    if (in) return &b;
  }
  return nullptr;
}

std::vector<ResultBox> PolynomialResult::Slice(int axis_x, int axis_y,
                                               const Eigen::VectorXd& at) const {
  const int k = space.size();
  if (axis_x < 0 || axis_x >= k || axis_y < 0 || axis_y >= k || axis_x == axis_y) {
    throw std::out_of_range("PolynomialResult::Slice: bad axis");
  }
  if (at.size() != k) throw std::invalid_argument("PolynomialResult::Slice: at has the wrong size");
  // Half-open faces: each value of a partition's box lies in exactly one box (map_slice.h).
  std::vector<std::size_t> others;
  for (int i = 0; i < k; ++i)
    if (i != axis_x && i != axis_y) others.push_back(static_cast<std::size_t>(i));
  const std::vector<double> values(at.data(), at.data() + k);
  const Eigen::VectorXd upper = space.BoxUpper();
  std::vector<ResultBox> out;
  for (const auto& b : boxes) {
    const auto lo = [&](std::size_t i) { return b.lower[static_cast<Eigen::Index>(i)]; };
    const auto hi = [&](std::size_t i) { return b.upper[static_cast<Eigen::Index>(i)]; };
    const auto top = [&](std::size_t i) { return upper[static_cast<Eigen::Index>(i)]; };
    if (geometry::HoldsSlice(others, values, lo, hi, geometry::Faces::kHalfOpen, top))
      out.push_back(b);
  }
  return out;
}

PolynomialResult RunPolynomialMethod(const CoefficientFunction& coefficients,
                                     const results::ParameterSpace& space, const DRegion& region,
                                     const PolynomialOptions& options) {
  ValidateBox(space);
  if (!coefficients) throw std::invalid_argument("polynomial method: coefficients: empty function");
  if (!(options.eps1 > 0.0 && options.eps1 <= 1.0)) {
    throw std::invalid_argument("polynomial method: eps1 must be in (0, 1]");
  }
  if (!(options.eps2 > 0.0 && options.eps2 <= 1.0)) {
    throw std::invalid_argument("polynomial method: eps2 must be in (0, 1]");
  }
  if (!(options.d_eps > 0.0)) throw std::invalid_argument("polynomial method: d_eps must be > 0");
  if (!(options.rouche_ratio >= 0.0 && options.rouche_ratio < 1.0)) {
    throw std::invalid_argument("polynomial method: rouche_ratio must be in [0, 1)");
  }
  if (!(options.min_cleared_side >= 0.0)) {
    throw std::invalid_argument("polynomial method: min_cleared_side must be >= 0");
  }
  if (!(options.boundary_shift > 0.0)) {
    throw std::invalid_argument("polynomial method: boundary_shift must be > 0");
  }
  if (options.undetermined_levels < 0 || options.undetermined_levels > 4) {
    throw std::invalid_argument("polynomial method: undetermined_levels must be in 0..4");
  }
  const int max_patterns = 1 << space.size();
  if (options.validation_interior_points < 0 || options.validation_interior_points > max_patterns) {
    throw std::invalid_argument("polynomial method: validation_interior_points must be in 0..2^k");
  }
  if (!(options.validation_affine_error >= 0.0)) {
    throw std::invalid_argument("polynomial method: validation_affine_error must be >= 0");
  }
  if (options.max_evaluations < 1) {
    throw std::invalid_argument("polynomial method: max_evaluations must be >= 1");
  }
  PolynomialResult result;
  result.space = space;
  RunProcedures(coefficients, region, options, &result);
  return result;
}

}  // namespace clearance::poly