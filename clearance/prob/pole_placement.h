#pragma once
// Single-input pole placement (seed 000 Algorithm 2) through the affine dependence of the
// closed-loop characteristic polynomial on the gain.

#include <vector>

#include <Eigen/Dense>

namespace clearance::prob {

/// det(sI - A + b k) = a(s) + k adj(sI - A) b is affine in the row gain k. With descending
/// coefficients without the leading 1, c(k) = c0 + M k^T, where c0 are the coefficients of
/// det(sI - A) and row j of M is (N_j b)^T, both from the Leverrier-Faddeev recursion for
/// adj(sI - A) = sum_j s^(n-1-j) N_j (Kailath, Linear Systems, 1980, sec. 2.3; fine for the
/// small n of a rigid-body model, not meant for n >> 10). Copyable value type.
struct CharPolyGainMap {
  Eigen::VectorXd c0;  ///< open-loop coefficients c0_1..c0_n (descending powers, leading 1 dropped)
  Eigen::MatrixXd m;   ///< n x n sensitivity of the coefficients to k
  /// Closed-loop coefficients c(k) (descending, leading 1 dropped). Throws std::invalid_argument
  /// when k has the wrong size.
  Eigen::VectorXd Coefficients(const Eigen::RowVectorXd& k) const;
};

/// Builds the map for square A (n x n) and b (n x 1). Throws std::invalid_argument on sizes or
/// non-finite entries.
CharPolyGainMap MakeCharPolyGainMap(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

/// A desired second-order mode.
struct ModeTarget {
  double wn_rad_s = 0.0;  ///< natural frequency (rad/s), > 0
  double zeta = 0.0;      ///< damping ratio, in (-1, 1) for a complex pair, >= 1 for two real poles
};

/// The 2 poles of each target: -zeta wn +/- j wn sqrt(1 - zeta^2) (or the two real roots when
/// zeta >= 1). Throws std::invalid_argument for wn <= 0.
Eigen::VectorXcd PolesFromModes(const std::vector<ModeTarget>& modes);

/// Monic real polynomial (descending, leading 1 dropped) with the given roots; complex roots
/// must come in conjugate pairs. Throws std::invalid_argument otherwise.
Eigen::VectorXd CoefficientsFromPoles(const Eigen::VectorXcd& poles);

/// Gain k (1 x n) with eig(A - b k) = poles, by solving M k^T = c_des - c0 (an exact linear
/// system equivalent to the controllable-canonical-form construction of Algorithm 2).
/// Throws std::invalid_argument when sizes disagree, poles are not conjugate-closed, or (A, b)
/// is numerically uncontrollable (reciprocal condition number of M below 1e-13).
Eigen::RowVectorXd PlacePoles(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::VectorXcd& poles);

/// Ackermann's formula k = e_n^T C^-1 phi(A), C = [b, Ab, ..., A^(n-1) b] (Ogata 1995), kept as an
/// independent reference for PlacePoles. Throws as PlacePoles.
Eigen::RowVectorXd AckermannGain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::VectorXcd& poles);

}  // namespace clearance::prob
