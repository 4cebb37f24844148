#include "clearance/poly/affine_fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace clearance::poly {

AffineFit FitAffine(const std::vector<Eigen::VectorXd>& xs, const std::vector<Eigen::VectorXd>& values,
                    const Eigen::VectorXd& centre, double half_width) {
  const Eigen::Index k = centre.size();
  if (xs.size() != values.size() || xs.empty()) {
    throw std::invalid_argument("FitAffine: xs and values must have the same nonzero length");
  }
  if (static_cast<Eigen::Index>(xs.size()) < k + 1) {
    throw std::invalid_argument("FitAffine: need at least k + 1 points");
  }
  if (!(half_width > 0.0)) throw std::invalid_argument("FitAffine: half_width must be > 0");
  const Eigen::Index m = values[0].size();
  const Eigen::Index np = static_cast<Eigen::Index>(xs.size());
  Eigen::MatrixXd design(np, k + 1);
  Eigen::MatrixXd rhs(np, m);
  for (Eigen::Index i = 0; i < np; ++i) {
    if (xs[i].size() != k || values[i].size() != m) {
      throw std::invalid_argument("FitAffine: point or value of the wrong size");
    }
    design(i, 0) = 1.0;
    design.row(i).tail(k) = ((xs[i] - centre) / half_width).transpose();
    rhs.row(i) = values[i].transpose();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  if (qr.rank() < k + 1) throw std::invalid_argument("FitAffine: points do not span the box");
  const Eigen::MatrixXd beta = qr.solve(rhs);
  AffineFit fit;
  fit.centre = centre;
  fit.half_width = half_width;
  fit.offset = beta.row(0).transpose();
  fit.gradient = beta.bottomRows(k).transpose();
  const Eigen::MatrixXd residual = design * beta - rhs;
  Eigen::VectorXd scale = rhs.cwiseAbs().colwise().maxCoeff().transpose();
  const double floor = std::max(1e-9 * (m ? scale.maxCoeff() : 0.0), 1e-300);
  fit.error = 0.0;
  for (Eigen::Index j = 0; j < m; ++j) {
    fit.error = std::max(fit.error, residual.col(j).cwiseAbs().maxCoeff() / std::max(scale[j], floor));
  }
  return fit;
}

}  // namespace clearance::poly
