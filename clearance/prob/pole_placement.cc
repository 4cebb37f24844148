#include "clearance/prob/pole_placement.h"

#include <cmath>
#include <complex>
#include <stdexcept>


namespace clearance::prob {
namespace {

void CheckSystem(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != a.cols() || a.rows() == 0) throw std::invalid_argument("pole placement: A must be square");
  if (b.rows() != a.rows() || b.cols() != 1) throw std::invalid_argument("pole placement: b must be n x 1");
  if (!a.allFinite() || !b.allFinite()) throw std::invalid_argument("pole placement: A, b must be finite");
}

}  // namespace

Eigen::VectorXd CharPolyGainMap::Coefficients(const Eigen::RowVectorXd& k) const {
  if (k.size() != c0.size()) throw std::invalid_argument("char-poly map: gain has the wrong size");
  return c0 + m * k.transpose();
}

CharPolyGainMap MakeCharPolyGainMap(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  CheckSystem(a, b);
  const Eigen::Index n = a.rows();
  // Leverrier-Faddeev: N_0 = I; c_k = -tr(A N_{k-1}) / k; N_k = A N_{k-1} + c_k I. Then
  // adj(sI - A) = sum_j s^(n-1-j) N_j, so row j of M is (N_j b)^T.
  CharPolyGainMap map;
  map.c0.resize(n);
  map.m.resize(n, n);
  Eigen::MatrixXd nk = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index k = 1; k <= n; ++k) {
    map.m.row(k - 1) = (nk * b.col(0)).transpose();
    const Eigen::MatrixXd an = a * nk;
    map.c0[k - 1] = -an.trace() / static_cast<double>(k);
    nk = an + map.c0[k - 1] * Eigen::MatrixXd::Identity(n, n);
  }
  return map;
}

Eigen::VectorXcd PolesFromModes(const std::vector<ModeTarget>& modes) {
  Eigen::VectorXcd p(static_cast<Eigen::Index>(2 * modes.size()));
  Eigen::Index i = 0;
  for (const ModeTarget& m : modes) {
    if (!(m.wn_rad_s > 0.0)) throw std::invalid_argument("pole placement: wn must be > 0");
    if (std::abs(m.zeta) < 1.0) {
      const double wd = m.wn_rad_s * std::sqrt(1.0 - m.zeta * m.zeta);
      p[i++] = {-m.zeta * m.wn_rad_s, wd};
      p[i++] = {-m.zeta * m.wn_rad_s, -wd};
    } else {
      const double r = m.wn_rad_s * std::sqrt(m.zeta * m.zeta - 1.0);
      p[i++] = {-m.zeta * m.wn_rad_s + r, 0.0};
      p[i++] = {-m.zeta * m.wn_rad_s - r, 0.0};
    }
  }
  return p;
}

Eigen::VectorXd CoefficientsFromPoles(const Eigen::VectorXcd& poles) {
  // Multiply out in complex arithmetic, then check the imaginary residue (conjugate closure).
  Eigen::VectorXcd c = Eigen::VectorXcd::Zero(poles.size() + 1);
  c[0] = 1.0;
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    for (Eigen::Index j = i + 1; j >= 1; --j) c[j] -= poles[i] * c[j - 1];
  }
  double scale = 1.0;
  for (Eigen::Index j = 0; j < c.size(); ++j) scale = std::max(scale, std::abs(c[j]));
  for (Eigen::Index j = 0; j < c.size(); ++j) {
    if (std::abs(c[j].imag()) > 1e-10 * scale) {
      throw std::invalid_argument("pole placement: complex poles must come in conjugate pairs");
    }
  }
  return c.real().tail(poles.size());
}

Eigen::RowVectorXd PlacePoles(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::VectorXcd& poles) {
  CheckSystem(a, b);
  if (poles.size() != a.rows()) throw std::invalid_argument("pole placement: need n poles");
  const CharPolyGainMap map = MakeCharPolyGainMap(a, b);
  const Eigen::VectorXd target = CoefficientsFromPoles(poles);
  // Column-equilibrate M so the condition test does not depend on state units.
  const Eigen::VectorXd colscale = map.m.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < colscale.size(); ++j) {
    if (!(colscale[j] > 0.0)) throw std::invalid_argument("pole placement: (A, b) is not controllable");
  }
  const Eigen::MatrixXd ms = map.m * colscale.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(ms, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  if (sv[sv.size() - 1] < 1e-13 * sv[0]) throw std::invalid_argument("pole placement: (A, b) is not controllable");
  const Eigen::VectorXd ks = svd.solve(target - map.c0);
  return ks.cwiseQuotient(colscale).transpose();
}

Eigen::RowVectorXd AckermannGain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::VectorXcd& poles) {
  CheckSystem(a, b);
  const Eigen::Index n = a.rows();
  if (poles.size() != n) throw std::invalid_argument("pole placement: need n poles");
  const Eigen::VectorXd alpha = CoefficientsFromPoles(poles);
  Eigen::MatrixXd ctrb(n, n);
  ctrb.col(0) = b.col(0);
  for (Eigen::Index j = 1; j < n; ++j) ctrb.col(j) = a * ctrb.col(j - 1);
  // phi(A) = A^n + alpha_1 A^(n-1) + ... + alpha_n I by Horner.
  Eigen::MatrixXd phi = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index j = 0; j < n; ++j) phi = phi * a + alpha[j] * Eigen::MatrixXd::Identity(n, n);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(ctrb);
  if (!lu.isInvertible()) throw std::invalid_argument("pole placement: (A, b) is not controllable");
  // e_n^T C^-1: the last row of the inverse.
  const Eigen::RowVectorXd row = lu.solve(Eigen::MatrixXd::Identity(n, n)).row(n - 1);
  return row * phi;
}

}  // namespace clearance::prob
