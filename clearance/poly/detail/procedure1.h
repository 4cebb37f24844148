#pragma once
// Internal to the polynomial method: Procedure 1 of seed 001, the adaptive partition of the
// normalised box with affine least-squares fits of the characteristic-polynomial coefficients.

#include <cstddef>
#include <vector>

#include "clearance/poly/detail/box_fits.h"
#include "clearance/poly/detail/box_grid.h"
#include "clearance/poly/detail/evaluation_cache.h"
#include "clearance/poly/polynomial_method.h"

namespace clearance::poly::detail {

/// A leaf of the partition with its own fit (-1 when a fit point is undefined). Plain value.
struct PartitionLeaf {
  IntBox box;  ///< the leaf
  int fit;     ///< index into BoxFits, -1: no fit
};

/// Procedure 1 (seed 001) on the unit box of k parameters: fits each box, splits it where the
/// fit error exceeds d_eps (unless the Rouche check keeps it, beyond seed) until eps1, only
/// along the curved axes when options.anisotropic (beyond seed). Returns the leaves in the
/// order they were found. Exceptions of the cache propagate.
std::vector<PartitionLeaf> PartitionUnitBox(const PolynomialOptions& options, size_t k, EvaluationCache& cache,
                                            BoxFits& fits);

}  // namespace clearance::poly::detail
