#pragma once
// Characteristic polynomials, polynomial roots and evaluation.
//
// CharPoly: orthogonal (Householder) reduction A = Q H Q^T to upper Hessenberg form, then
// La Budde's recursion on the leading principal submatrices of H (the Hessenberg determinant
// recursion, Wilkinson 1965; analysed in Rehman & Ipsen, "La Budde's method for computing
// characteristic polynomials", arXiv:1104.3769, 2011). Chosen over "eigenvalues, then multiply
// out (s - lambda)" because it never leaves real arithmetic, needs no pairing of conjugate roots,
// is exact for triangular/companion-like structure, and its coefficient errors are bounded by
// the (small) backward error of the orthogonal reduction instead of the eigenvalue condition
// numbers, which can be large for clustered or defective eigenvalues.
//
// Coefficient order everywhere in this header: DESCENDING powers (MATLAB poly()/roots()),
// p(s) = c[0] s^n + c[1] s^(n-1) + ... + c[n].

#include <complex>

#include <Eigen/Dense>

namespace clearance {

/// Monic characteristic polynomial det(sI - A), descending powers, size n+1 (c[0] = 1).
/// Throws std::invalid_argument when a is not square or not finite.
Eigen::VectorXd CharPoly(const Eigen::MatrixXd& a);

/// Real monic polynomial with the given roots, descending powers. Complex roots are paired with
/// their nearest conjugate and multiplied as real quadratics s^2 - 2 Re(r) s + |r|^2; an unpaired
/// complex root contributes (s - Re r). Never throws for finite input.
Eigen::VectorXd PolyFromRoots(const Eigen::VectorXcd& roots);

/// Roots of the polynomial (descending powers) as eigenvalues of its balanced companion matrix
/// (Edelman & Murakami, Math. Comp. 64, 1995). Leading zeros are dropped, trailing zeros give
/// exact zero roots. Result sorted as Eigenvalues() in modal.h.
/// Throws std::invalid_argument when all coefficients are zero or any is not finite.
Eigen::VectorXcd PolyRoots(const Eigen::VectorXd& coeffs);

/// p(s) by Horner's rule (descending powers). An empty vector evaluates to 0.
std::complex<double> PolyEval(const Eigen::VectorXd& coeffs, std::complex<double> s);
/// p(x) at a real point by Horner's rule (descending powers).
double PolyEval(const Eigen::VectorXd& coeffs, double x);

/// Product of two polynomials (descending powers).
Eigen::VectorXd PolyMul(const Eigen::VectorXd& p, const Eigen::VectorXd& q);

}  // namespace clearance
