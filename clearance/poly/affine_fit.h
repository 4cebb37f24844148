#pragma once
// Least-squares affine fit of the characteristic-polynomial coefficients over a box (Procedure 1 of
// Corraro et al., seed 001): a(x) ~ c0 + G (x - centre) / half_width, fitted at the box vertices
// and centre by a column-pivoting QR solve.

#include <vector>

#include <Eigen/Dense>

namespace clearance::poly {

/// An affine map from normalised parameters to polynomial coefficients. Plain value type.
struct AffineFit {
  Eigen::VectorXd centre;      ///< k, normalised coordinates of the expansion point
  double half_width = 1.0;     ///< scaling of the local coordinate z = (x - centre) / half_width
  Eigen::VectorXd offset;      ///< m, coefficients at the centre
  Eigen::MatrixXd gradient;    ///< m x k, d coefficients / d z
  double error = 0.0;          ///< max over coefficients j of max |residual_j| / scale_j [-]

  /// Fitted coefficients at normalised point x (size k). No checks (hot path).
  Eigen::VectorXd At(const Eigen::VectorXd& x) const {
    return offset + gradient * ((x - centre) / half_width);
  }
};

/// Fits coefficients values[i] (size m each) at normalised points xs[i] (size k each) around
/// centre with the given half width. scale_j = max_i |values[i][j]|, floored at 1e-9 times the
/// largest of all scales, so error is relative per coefficient. Throws std::invalid_argument when
/// sizes disagree, there are fewer than k + 1 points, or the points do not span k dimensions.
AffineFit FitAffine(const std::vector<Eigen::VectorXd>& xs, const std::vector<Eigen::VectorXd>& values,
                    const Eigen::VectorXd& centre, double half_width);

}  // namespace clearance::poly
