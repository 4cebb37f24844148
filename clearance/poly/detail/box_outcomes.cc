#include "clearance/poly/detail/box_outcomes.h"

#include <algorithm>
#include <utility>

namespace clearance::poly::detail {

void BoxOutcomes::Emit(const IntBox& b, BoxLabel label, double fit_error, double margin,
                       bool margin_true, bool validated, int fit, bool own) {
  ResultBox out;
  GridPoint upper = b.lower;
  for (size_t i = 0; i < k_; ++i) upper[i] += b.Side(i);
  const Eigen::VectorXd range = upper_ - lower_;
  out.lower = lower_ + ToUnit(b.lower).cwiseProduct(range);
  out.upper = lower_ + ToUnit(upper).cwiseProduct(range);
  out.label = label;
  out.centre_margin = margin;
  out.centre_margin_true = margin_true;
  out.fit_error = fit_error;
  out.levels.clear();
  out.volume_fraction = 1.0;
  for (size_t i = 0; i < k_; ++i) {
    out.levels.push_back(LevelOf(b.side[i]));
    out.volume_fraction *= Fraction(b.side[i]);
  }
  out.depth = *std::max_element(out.levels.begin(), out.levels.end());
  out.validated = validated;
  emitted_.push_back({std::move(out), b, fit, own, false});
}

void BoxOutcomes::EmitWithCentre(const Work& w, BoxLabel label, double fit_margin) {
  const EvaluatedPoint* p = cache_.Lookup(Centre(w.box));
  if (p && p->defined) {
    Emit(w.box, label, fits_.Error(w.fit), p->margin, true, false, w.fit, w.own);
  } else {
    Emit(w.box, label, fits_.Error(w.fit), fit_margin, false, false, w.fit, w.own);
  }
}

}  // namespace clearance::poly::detail
