#include "clearance/lti/charpoly.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "clearance/lti/modal.h"

namespace clearance {
namespace {

// Diagonal similarity scaling by powers of two (Parlett & Reinsch 1969, as LAPACK dgebal).
void Balance(Eigen::MatrixXd* m) {
  const Eigen::Index n = m->rows();
  bool done = false;
  for (int sweep = 0; sweep < 100 && !done; ++sweep) {
    done = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = m->col(i).cwiseAbs().sum() - std::abs((*m)(i, i));
      double r = m->row(i).cwiseAbs().sum() - std::abs((*m)(i, i));
      if (c == 0.0 || r == 0.0) continue;
      const double s = c + r;
      double f = 1.0;
      while (c < r / 2.0) { c *= 2.0; r /= 2.0; f *= 2.0; }
      while (c >= r * 2.0) { c /= 2.0; r *= 2.0; f /= 2.0; }
      if (c + r < 0.95 * s) {
        done = false;
        m->row(i) /= f;
        m->col(i) *= f;
      }
    }
  }
}

}  // namespace

Eigen::VectorXd CharPoly(const Eigen::MatrixXd& a) {
  if (a.rows() != a.cols()) throw std::invalid_argument("CharPoly: matrix must be square");
  if (!a.allFinite()) throw std::invalid_argument("CharPoly: matrix has non-finite entries");
  const int n = static_cast<int>(a.rows());
  if (n == 0) return Eigen::VectorXd::Ones(1);
  Eigen::MatrixXd h = a;
  if (n > 2) {
    h = Eigen::HessenbergDecomposition<Eigen::MatrixXd>(a).matrixH();
  }
  // p[i]: ascending coefficients of det(sI - H_i), H_i the leading i x i block (La Budde).
  std::vector<Eigen::VectorXd> p(static_cast<size_t>(n + 1));
  p[0] = Eigen::VectorXd::Ones(1);
  for (int i = 1; i <= n; ++i) {
    const int k = i - 1;  // 0-based index of the new row/column
    Eigen::VectorXd pi = Eigen::VectorXd::Zero(i + 1);
    pi.tail(i) += p[static_cast<size_t>(i - 1)];             // s * p_{i-1}
    pi.head(i) -= h(k, k) * p[static_cast<size_t>(i - 1)];   // - h_ii p_{i-1}
    double beta = 1.0;
    for (int m = 1; m <= i - 1; ++m) {
      beta *= h(k - m + 1, k - m);  // product of subdiagonals beta_i ... beta_{i-m+1}
      const double coef = h(k - m, k) * beta;
      if (coef != 0.0) pi.head(i - m) -= coef * p[static_cast<size_t>(i - m - 1)];
    }
    p[static_cast<size_t>(i)] = std::move(pi);
  }
  return p[static_cast<size_t>(n)].reverse();
}

Eigen::VectorXd PolyFromRoots(const Eigen::VectorXcd& roots) {
  const Eigen::Index n = roots.size();
  std::vector<bool> used(static_cast<size_t>(n), false);
  Eigen::VectorXd out = Eigen::VectorXd::Ones(1);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (used[static_cast<size_t>(i)]) continue;
    used[static_cast<size_t>(i)] = true;
    const std::complex<double> r = roots(i);
    const double tol = 1e-12 * std::max(1.0, std::abs(r));
    if (std::abs(r.imag()) <= tol) {
      out = PolyMul(out, (Eigen::VectorXd(2) << 1.0, -r.real()).finished());
      continue;
    }
    Eigen::Index best = -1;
    double best_dist = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = i + 1; j < n; ++j) {
      if (used[static_cast<size_t>(j)]) continue;
      const double dist = std::abs(roots(j) - std::conj(r));
      if (dist < best_dist) {
        best_dist = dist;
        best = j;
      }
    }
    if (best >= 0 && best_dist <= 1e-6 * std::max(1.0, std::abs(r))) {
      used[static_cast<size_t>(best)] = true;
      const std::complex<double> rm = 0.5 * (r + std::conj(roots(best)));  // average the pair
      out = PolyMul(out, (Eigen::VectorXd(3) << 1.0, -2.0 * rm.real(), std::norm(rm)).finished());
    } else {
      out = PolyMul(out, (Eigen::VectorXd(2) << 1.0, -r.real()).finished());
    }
  }
  return out;
}

Eigen::VectorXcd PolyRoots(const Eigen::VectorXd& coeffs) {
  if (!coeffs.allFinite()) throw std::invalid_argument("PolyRoots: coefficients are not finite");
  Eigen::Index first = 0;
  while (first < coeffs.size() && coeffs(first) == 0.0) ++first;
  if (first == coeffs.size()) throw std::invalid_argument("PolyRoots: all coefficients are zero");
  Eigen::Index last = coeffs.size() - 1;
  Eigen::Index zeros = 0;
  while (last > first && coeffs(last) == 0.0) {
    --last;
    ++zeros;
  }
  const Eigen::Index deg = last - first;
  Eigen::VectorXcd roots(deg + zeros);
  roots.tail(zeros).setZero();
  if (deg > 0) {
    // Companion matrix with the normalised coefficients in the first row.
    Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(deg, deg);
    for (Eigen::Index j = 0; j < deg; ++j) comp(0, j) = -coeffs(first + 1 + j) / coeffs(first);
    for (Eigen::Index i = 1; i < deg; ++i) comp(i, i - 1) = 1.0;
    Balance(&comp);
    roots.head(deg) = Eigenvalues(comp);
  }
  // Same order as Eigenvalues(): ascending |r|, then real part, then positive imaginary first.
  std::sort(roots.data(), roots.data() + roots.size(), [](const std::complex<double>& x, const std::complex<double>& y) {
    const double ax = std::abs(x), ay = std::abs(y);
    if (ax != ay) return ax < ay;
    if (x.real() != y.real()) return x.real() < y.real();
    return x.imag() > y.imag();
  });
  return roots;
}

std::complex<double> PolyEval(const Eigen::VectorXd& coeffs, std::complex<double> s) {
  std::complex<double> acc = 0.0;
  for (Eigen::Index i = 0; i < coeffs.size(); ++i) acc = acc * s + coeffs(i);
  return acc;
}

double PolyEval(const Eigen::VectorXd& coeffs, double x) {
  double acc = 0.0;
  for (Eigen::Index i = 0; i < coeffs.size(); ++i) acc = acc * x + coeffs(i);
  return acc;
}

Eigen::VectorXd PolyMul(const Eigen::VectorXd& p, const Eigen::VectorXd& q) {
  if (p.size() == 0 || q.size() == 0) return Eigen::VectorXd();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(p.size() + q.size() - 1);
  for (Eigen::Index i = 0; i < p.size(); ++i) out.segment(i, q.size()) += p(i) * q;
  return out;
}

}  // namespace clearance
