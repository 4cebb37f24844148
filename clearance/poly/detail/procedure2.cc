#include "clearance/poly/detail/procedure2.h"

#include <algorithm>
#include <utility>

namespace clearance::poly::detail {

Procedure2::Procedure2(const PolynomialOptions& options, size_t k, BoxFits& fits, BoxOutcomes& outcomes,
                       ClearedValidation& validation, std::vector<Work>* stack)
    : opt_(options),
      k_(k),
      fits_(fits),
      outcomes_(outcomes),
      validation_(validation),
      stack_(stack),
      // 2^(k * levels) sub-boxes per undetermined box: keep the map refinement for maps (k <= 2)
      // and one level for k = 3.
      extra_levels_(k <= 2 ? options.undetermined_levels : (k == 3 ? std::min(1, options.undetermined_levels) : 0)),
      grain_(SlicingGrain(options.eps2)) {}

// Examines the stack; cleared candidates are united (ClearedValidation::Merge) and validated.
void Procedure2::ProcessStack() {
  while (true) {
    while (!stack_->empty()) {
      Work w = stack_->back();
      stack_->pop_back();
      Examine(w);
    }
    if (candidates_.empty()) break;
    std::vector<Group> groups = validation_.Merge(std::move(candidates_));
    candidates_.clear();
    for (const auto& g : groups) validation_.ValidateGroup(g);
  }
}

// The widest slab of b along `axis`, from its lower (or upper) face, that cond() decides on
// the fit, as a multiple of the slicing grain (0 when none). Being decided is inherited by
// sub-boxes (zero exclusion on a box covers its sub-boxes), so a bisection search finds it.
int64_t Procedure2::DecidedSlab(const IntBox& b, int fit, size_t axis, bool from_lower) const {
  int64_t lo = 0, hi = b.side[axis] / grain_;  // slab of lo grains decided, of hi grains not
  while (hi - lo > 1) {
    const int64_t mid = lo + (hi - lo) / 2;
    IntBox slab = b;
    slab.side[axis] = mid * grain_;
    if (!from_lower) slab.lower[axis] += b.side[axis] - slab.side[axis];
    (fits_.Classify(slab, fit).Decided() ? lo : hi) = mid;
  }
  return lo * grain_;
}

// Boundary slicing (beyond seed): where a box straddles the boundary of D and its fit is
// accurate, locate the fitted boundary with cond() itself and cut the box at it along the axis
// that separates best (the largest decided fraction), into decided slabs (multiples of the
// slicing grain, eps2 / 2) and the undecided rest, instead of bisecting. Empty when no axis
// gives such a slab.
std::vector<IntBox> Procedure2::SliceAtBoundary(const IntBox& b, int fit) const {
  size_t best = k_;
  double best_score = 0.0;
  int64_t best_lo = 0, best_hi = 0;
  for (size_t i = 0; i < k_; ++i) {
    const int64_t side = b.side[i];
    if (AxisAtResolution(side, opt_.eps2) || side % grain_ != 0) continue;
    const int64_t lo = DecidedSlab(b, fit, i, true);
    int64_t hi = DecidedSlab(b, fit, i, false);
    if (lo + hi > side) hi = side - lo;  // both ends decided: one cut between them
    const double score = static_cast<double>(lo + hi) / static_cast<double>(side);
    if (score > best_score) {
      best = i;
      best_score = score;
      best_lo = lo;
      best_hi = hi;
    }
  }
  if (best == k_) return {};
  std::vector<IntBox> out;
  IntBox rest = b;
  if (best_lo > 0) {
    IntBox slab = b;
    slab.side[best] = best_lo;
    out.push_back(slab);
    rest.lower[best] += best_lo;
    rest.side[best] -= best_lo;
  }
  if (best_hi > 0) {
    IntBox slab = rest;
    slab.side[best] = best_hi;
    slab.lower[best] = rest.lower[best] + rest.side[best] - best_hi;
    out.push_back(slab);
    rest.side[best] -= best_hi;
  }
  if (rest.side[best] > 0) out.push_back(rest);
  return out;
}

void Procedure2::Examine(const Work& w) {
  const FitVerdict verdict = fits_.Classify(w.box, w.fit);
  const bool all_clear = verdict.all_clear;
  const bool not_cleared = verdict.not_cleared;
  const double fit_margin = verdict.margin;
  if (w.extra > 0) {  // below eps2: the affine fit only refines the map verdict
    if (all_clear || not_cleared || w.extra >= extra_levels_) {
      outcomes_.Emit(w.box, BoxLabel::kUndetermined, fits_.Error(w.fit), fit_margin, false, false, w.fit, w.own);
    } else {
      for (auto& c : Split(w.box, AllAxes(k_))) stack_->push_back({c, w.fit, false, w.extra + 1});
    }
  } else if (all_clear && !not_cleared) {
    if (opt_.validate_cleared) {
      candidates_.push_back(w);
    } else {
      outcomes_.EmitWithCentre(w, BoxLabel::kCleared, fit_margin);
    }
  } else if (not_cleared) {
    outcomes_.EmitWithCentre(w, BoxLabel::kNotCleared, fit_margin);
  } else if (!w.own && !fits_.AccurateAtBoundary(w.fit) && LongestSideAtLeast(w.box, opt_.eps1)) {
    const int refit = fits_.FitOwn(w.box, Purpose::kRefit);  // the box straddles the boundary: refine its fit
    if (refit >= 0) {
      stack_->push_back({w.box, refit, true});
    } else {
      for (auto& c : Split(w.box, LongestAxes(w.box, opt_.eps2))) stack_->push_back({c, w.fit, false});
    }
  } else if (!AtResolution(w.box, opt_.eps2)) {
    // Slice only on an accurate fit (a box that would be refitted is bisected: dyadic children
    // share their refit points).
    std::vector<IntBox> pieces;
    if (opt_.boundary_slicing &&
        (fits_.AccurateAtBoundary(w.fit) || !LongestSideAtLeast(w.box, opt_.eps1))) {
      pieces = SliceAtBoundary(w.box, w.fit);
    }
    if (pieces.empty()) pieces = Split(w.box, LongestAxes(w.box, opt_.eps2));
    for (auto& c : pieces) stack_->push_back({c, w.fit, false});
  } else if (extra_levels_ > 0) {
    for (auto& c : Split(w.box, AllAxes(k_))) stack_->push_back({c, w.fit, false, 1});
  } else {
    outcomes_.EmitWithCentre(w, BoxLabel::kUndetermined, fit_margin);
  }
}

}  // namespace clearance::poly::detail
