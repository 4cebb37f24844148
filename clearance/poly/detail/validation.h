#pragma once
// Internal to the polynomial method: validation of cleared candidates against the true
// coefficient function (beyond seed). Candidates sharing a whole face are united first; a
// union or box is cleared when none of its vertices, centre, interior points or any other
// evaluated point of the run in the closed box is outside D or undefined.

#include <cstddef>
#include <vector>

#include "clearance/poly/detail/box_fits.h"
#include "clearance/poly/detail/box_grid.h"
#include "clearance/poly/detail/box_outcomes.h"
#include "clearance/poly/detail/evaluation_cache.h"
#include "clearance/poly/polynomial_method.h"

namespace clearance::poly::detail {

/// Validates cleared candidates of one run. Holds references to its collaborators, to the
/// result (its validation_failures counter) and to Procedure 2's work stack, onto which a
/// rejected candidate is pushed again; not copyable.
class ClearedValidation {
 public:
  /// k is the number of parameters.
  ClearedValidation(const DRegion& region, const PolynomialOptions& options, size_t k, EvaluationCache& cache,
                    BoxFits& fits, BoxOutcomes& outcomes, PolynomialResult* result, std::vector<Work>* stack);
  ClearedValidation(const ClearedValidation&) = delete;
  ClearedValidation& operator=(const ClearedValidation&) = delete;

  /// Unites candidates that share a whole face, repeatedly (only when options.merge_cleared).
  std::vector<Group> Merge(std::vector<Work> cands) const;
  /// Validates a group: emits it cleared, or undetermined when it is small, or validates its
  /// parts one by one when the union fails.
  void ValidateGroup(const Group& g);
  /// A cleared candidate failed on the true model: refit it from its own points, else split it
  /// (both onto the stack), else (at eps2) emit it undetermined. Counts a validation failure.
  void RejectCleared(const Work& w);

 private:
  bool NeedsInterior(const IntBox& box, const std::vector<Work>& parts) const;
  bool Validate(const IntBox& box, bool interior, EvaluatedPoint* centre);
  void Cleared(const Work& w);

  const DRegion& region_;
  const PolynomialOptions& opt_;
  size_t k_;
  EvaluationCache& cache_;
  BoxFits& fits_;
  BoxOutcomes& outcomes_;
  PolynomialResult* result_;
  std::vector<Work>* stack_;
};

}  // namespace clearance::poly::detail
