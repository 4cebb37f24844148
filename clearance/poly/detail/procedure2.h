#pragma once
// Internal to the polynomial method: Procedure 2 of seed 001 on the leaves of Procedure 1. Per
// box, cond() on its affine fit (zero exclusion on the boundary of D, then the centre roots)
// decides cleared / not cleared; an undecided box is refitted, sliced at the fitted boundary or
// bisected until eps2, below which it is undetermined. Cleared candidates go to validation.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "clearance/poly/detail/box_fits.h"
#include "clearance/poly/detail/box_grid.h"
#include "clearance/poly/detail/box_outcomes.h"
#include "clearance/poly/detail/validation.h"
#include "clearance/poly/polynomial_method.h"

namespace clearance::poly::detail {

/// Works off the Procedure 2 stack of one run. Holds references to its collaborators and to the
/// work stack it shares with validation (which requeues rejected candidates); not copyable.
class Procedure2 {
 public:
  /// k is the number of parameters.
  Procedure2(const PolynomialOptions& options, size_t k, BoxFits& fits, BoxOutcomes& outcomes,
             ClearedValidation& validation, std::vector<Work>* stack);
  Procedure2(const Procedure2&) = delete;
  Procedure2& operator=(const Procedure2&) = delete;

  /// Examines the stack until it is empty; cleared candidates are united (Merge) and validated,
  /// which may push more work, until no candidate is left.
  void ProcessStack();

 private:
  // The widest slab of b along `axis`, from its lower (or upper) face, that cond() decides.
  int64_t DecidedSlab(const IntBox& b, int fit, size_t axis, bool from_lower) const;
  // Boundary slicing (beyond seed): decided slabs and the undecided rest; empty when none.
  std::vector<IntBox> SliceAtBoundary(const IntBox& b, int fit) const;
  // One box: emit it, make it a cleared candidate, refit, slice or split it.
  void Examine(const Work& w);

  const PolynomialOptions& opt_;
  size_t k_;
  BoxFits& fits_;
  BoxOutcomes& outcomes_;
  ClearedValidation& validation_;
  std::vector<Work>* stack_;
  int extra_levels_;
  int64_t grain_;  // boundary slicing cuts at multiples of this many grid cells
  std::vector<Work> candidates_;
};

}  // namespace clearance::poly::detail
