// ComputeMu: both bounds of mu_bounds.h (the upper bound in mu_upper_bound.cc, the lower bound
// in mu_lower_bound.cc), and the input check they share.
#include "clearance/mu/mu_bounds.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "clearance/mu/mu_bounds_internal.h"

namespace clearance::mu {

namespace internal {

void CheckInput(const Eigen::MatrixXcd& m, const BlockStructure& s) {
  const int n = s.Dimension();
  if (m.rows() != n || m.cols() != n) {
    throw std::invalid_argument("mu: M must be " + std::to_string(n) + "x" + std::to_string(n) +
                                " for this block structure, got " + std::to_string(m.rows()) +
                                "x" + std::to_string(m.cols()));
  }
  if (!m.allFinite()) throw std::invalid_argument("mu: M has non-finite entries");
}

}  // namespace internal

MuResult ComputeMu(const Eigen::MatrixXcd& m, const BlockStructure& s, const MuOptions& opt,
                   const Eigen::VectorXd* warm) {
  MuResult r;
  r.upper_detail = MuUpperBound(m, s, opt, warm);
  r.upper = r.upper_detail.value;
  if (opt.compute_lower) {
    r.lower_detail = MuLowerBound(m, s, opt, &r.upper_detail);
    r.lower = std::min(r.lower_detail.value, r.upper);
  }
  return r;
}

}  // namespace clearance::mu
