#pragma once
// Roots of real polynomials from the eigenvalues of the balanced companion matrix
// (Edelman & Murakami, "Polynomial roots from companion matrix eigenvalues", Math. Comp. 1995).

#include <complex>
#include <vector>

#include <Eigen/Dense>

namespace clearance::poly {

/// All complex roots of the real polynomial c[0] s^d + c[1] s^(d-1) + ... + c[d] (descending
/// powers). Leading zeros are dropped; trailing zeros give exact zero roots. Returns an empty
/// vector for a constant. Throws std::invalid_argument for non-finite coefficients.
Eigen::VectorXcd PolynomialRoots(const Eigen::VectorXd& descending);

/// Real roots of the same polynomial: eigenvalues with |Im| <= imag_tol (1 + |root|), each
/// polished by Newton steps, sorted ascending. Near-real complex pairs (tangencies) count once
/// per eigenvalue, so the result may hold near-duplicates. Throws as PolynomialRoots.
std::vector<double> RealRoots(const Eigen::VectorXd& descending, double imag_tol = 1e-6);

/// Value of the descending-power real polynomial at complex s (Horner).
std::complex<double> EvaluatePolynomial(const Eigen::VectorXd& descending, std::complex<double> s);

}  // namespace clearance::poly
