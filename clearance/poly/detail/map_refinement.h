#pragma once
// Internal to the polynomial method: the map margins of undetermined boxes (beyond seed).

#include <cstddef>
#include <vector>

#include "clearance/poly/detail/box_outcomes.h"
#include "clearance/poly/detail/evaluation_cache.h"
#include "clearance/poly/polynomial_method.h"

namespace clearance::poly::detail {

/// Map verdict of undetermined boxes (beyond seed; no evaluations): the centre margin of an
/// undetermined box without a true centre evaluation is recomputed from a local least-squares
/// affine fit (seed 001's regression) to every evaluated point within eps1 of its centre in
/// each normalised axis, when there are at least 2^k + 1 of them spanning k dimensions. Those
/// points (refits, validation of the neighbouring cleared boxes) lie closer to the box than the
/// points of the fit that decided it. Changes only centre_margin of the boxes in *emitted.
void RefineUndeterminedMargins(const PolynomialOptions& options, const DRegion& region, size_t k,
                               const EvaluationCache& evaluations, std::vector<Emitted>* emitted);

}  // namespace clearance::poly::detail
