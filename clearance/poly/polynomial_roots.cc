#include "clearance/poly/polynomial_roots.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace clearance::poly {
namespace {

// Parlett-Reinsch balancing by powers of two (LAPACK dgebal without permutation).
void Balance(Eigen::MatrixXd* m) {
  const Eigen::Index n = m->rows();
  constexpr double kRadix = 2.0;
  bool converged = false;
  for (int sweep = 0; sweep < 100 && !converged; ++sweep) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0.0;
      double r = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        c += std::abs((*m)(j, i));
        r += std::abs((*m)(i, j));
      }
      if (c == 0.0 || r == 0.0) continue;
      double g = r / kRadix;
      double f = 1.0;
      const double s = c + r;
      while (c < g) {
        f *= kRadix;
        c *= kRadix * kRadix;
      }
      g = r * kRadix;
      while (c > g) {
        f /= kRadix;
        c /= kRadix * kRadix;
      }
      if ((c + r) / f < 0.95 * s) {
        converged = false;
        m->row(i) /= f;
        m->col(i) *= f;
      }
    }
  }
}

}  // namespace

std::complex<double> EvaluatePolynomial(const Eigen::VectorXd& descending, std::complex<double> s) {
  std::complex<double> v(0.0, 0.0);
  for (Eigen::Index i = 0; i < descending.size(); ++i) v = v * s + descending[i];
  return v;
}

Eigen::VectorXcd PolynomialRoots(const Eigen::VectorXd& descending) {
  if (!descending.allFinite()) {
    throw std::invalid_argument("PolynomialRoots: coefficients must be finite");
  }
  Eigen::Index first = 0;
  const Eigen::Index size = descending.size();
  while (first < size && descending[first] == 0.0) ++first;
  Eigen::Index last = size - 1;
  while (last > first && descending[last] == 0.0) --last;
  if (first >= size) return Eigen::VectorXcd();
  const Eigen::Index zeros = size - 1 - last;
  const Eigen::Index d = last - first;  // degree after removing the zero roots
  Eigen::VectorXcd roots(d + zeros);
  roots.setZero();
  if (d == 0) return roots;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(d, d);
  const double lead = descending[first];
  for (Eigen::Index j = 0; j < d; ++j) companion(0, j) = -descending[first + 1 + j] / lead;
  for (Eigen::Index i = 1; i < d; ++i) companion(i, i - 1) = 1.0;
  Balance(&companion);
  Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error("PolynomialRoots: eigenvalue iteration did not converge");
  }
  roots.head(d) = solver.eigenvalues();
  return roots;
}

std::vector<double> RealRoots(const Eigen::VectorXd& descending, double imag_tol) {
  const Eigen::VectorXcd all = PolynomialRoots(descending);
  const Eigen::Index size = descending.size();
  Eigen::VectorXd derivative(size > 1 ? size - 1 : 1);
  derivative.setZero();
  for (Eigen::Index i = 0; i + 1 < size; ++i) {
    derivative[i] = descending[i] * static_cast<double>(size - 1 - i);
  }
  std::vector<double> out;
  for (Eigen::Index i = 0; i < all.size(); ++i) {
    if (std::abs(all[i].imag()) > imag_tol * (1.0 + std::abs(all[i]))) continue;
    double x = all[i].real();
    for (int it = 0; it < 3; ++it) {  // Newton polish; keep the step only if it helps
      const double f = EvaluatePolynomial(descending, x).real();
      const double df = EvaluatePolynomial(derivative, x).real();
      if (df == 0.0 || !std::isfinite(f / df)) break;
      const double next = x - f / df;
      if (std::abs(EvaluatePolynomial(descending, next).real()) >= std::abs(f)) break;
      x = next;
    }
    out.push_back(x);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace clearance::poly
