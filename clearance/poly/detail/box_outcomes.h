#pragma once
// Internal to the polynomial method: the work items of Procedure 2 and the boxes it emits
// (the final boxes of PolynomialResult, in emission order, until a re-examination removes one).

#include <cstddef>
#include <vector>

#include "clearance/poly/detail/box_fits.h"
#include "clearance/poly/detail/box_grid.h"
#include "clearance/poly/detail/evaluation_cache.h"
#include "clearance/poly/polynomial_method.h"

namespace clearance::poly::detail {

/// A box waiting for Procedure 2 with the fit that decides it. Plain value type.
struct Work {
  IntBox box;     ///< the box
  int fit;        ///< index into BoxFits
  bool own;       ///< fit computed from this box's own vertices and centre
  int extra = 0;  ///< levels below eps2 (affine fit only, for the map verdict)
};

/// An emitted box: the result box and what produced it. Plain value type.
struct Emitted {
  ResultBox out;         ///< the box as reported
  IntBox box;            ///< its grid box
  int fit = -1;          ///< the fit that decided it (-1: none)
  bool own = false;      ///< that fit is the box's own
  bool removed = false;  ///< re-examined: not part of the result
};

/// Cleared candidates of one partition leaf united into one box before validation. Plain value.
struct Group {
  IntBox box;               ///< the union
  std::vector<Work> parts;  ///< the candidates it unites
};

/// Collects the emitted boxes of one run. Copies the box of `space`; holds references to cache
/// and fits; not copyable.
class BoxOutcomes {
 public:
  BoxOutcomes(const results::ParameterSpace& space, const EvaluationCache& cache, const BoxFits& fits)
      : lower_(space.BoxLower()), upper_(space.BoxUpper()), cache_(cache), fits_(fits),
        k_(static_cast<size_t>(space.size())) {}
  BoxOutcomes(const BoxOutcomes&) = delete;
  BoxOutcomes& operator=(const BoxOutcomes&) = delete;

  /// Emits b with `label`, `fit_error`, centre `margin` (true-model margin when margin_true).
  void Emit(const IntBox& b, BoxLabel label, double fit_error, double margin, bool margin_true,
            bool validated, int fit, bool own);
  /// Emits w with the true centre margin when its centre was evaluated, else `fit_margin`.
  void EmitWithCentre(const Work& w, BoxLabel label, double fit_margin);
  /// The emitted boxes in order (mutable: re-examination marks them removed).
  std::vector<Emitted>& emitted() { return emitted_; }

 private:
  Eigen::VectorXd lower_;  // the parameter box, original units
  Eigen::VectorXd upper_;
  const EvaluationCache& cache_;
  const BoxFits& fits_;
  size_t k_;
  std::vector<Emitted> emitted_;
};

}  // namespace clearance::poly::detail
