#pragma once
// Helpers for the models tests: eigenvalues and an independent Routh-Hurwitz count.

#include <complex>
#include <vector>

#include <Eigen/Dense>

namespace clearance::models::testing {

/// Eigenvalues of a square matrix (Eigen's real Schur).
inline Eigen::VectorXcd Poles(const Eigen::MatrixXd& a) { return Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues(); }

/// Characteristic polynomial det(sI - A), highest power first, by Faddeev-LeVerrier
/// (c_k = -trace(A M_k)/k, M_{k+1} = A M_k + c_k I). Independent of the eigen-solver.
inline std::vector<double> CharPoly(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  std::vector<double> c(static_cast<std::size_t>(n + 1), 0.0);
  c[0] = 1.0;
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n);
  for (int k = 1; k <= n; ++k) {
    const Eigen::MatrixXd am = a * m;
    c[static_cast<std::size_t>(k)] = -am.trace() / k;
    m = am + c[static_cast<std::size_t>(k)] * Eigen::MatrixXd::Identity(n, n);
  }
  return c;
}

/// Number of roots with positive real part: sign changes in the first column of the Routh array
/// (Routh 1877). Returns -1 when a first-column zero makes the test singular.
inline int RouthUnstableCount(const std::vector<double>& poly) {
  const std::size_t n = poly.size();
  const std::size_t cols = (n + 1) / 2;
  std::vector<std::vector<double>> r(n, std::vector<double>(cols + 1, 0.0));
  for (std::size_t i = 0; i < n; ++i) r[i % 2][i / 2] = poly[i];
  for (std::size_t i = 2; i < n; ++i) {
    if (r[i - 1][0] == 0.0) return -1;
    for (std::size_t j = 0; j < cols; ++j) {
      r[i][j] = (r[i - 1][0] * r[i - 2][j + 1] - r[i - 2][0] * r[i - 1][j + 1]) / r[i - 1][0];
    }
  }
  int changes = 0;
  for (std::size_t i = 1; i < n; ++i) {
    if (r[i][0] == 0.0) return -1;
    if ((r[i][0] > 0) != (r[i - 1][0] > 0)) ++changes;
  }
  return changes;
}

}  // namespace clearance::models::testing
