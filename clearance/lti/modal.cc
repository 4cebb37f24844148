#include "clearance/lti/modal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace clearance {
namespace {

bool ModeOrder(const std::complex<double>& x, const std::complex<double>& y) {
  const double ax = std::abs(x), ay = std::abs(y);
  if (ax != ay) return ax < ay;
  if (x.real() != y.real()) return x.real() < y.real();
  return x.imag() > y.imag();
}

}  // namespace

const char* ModeKindName(ModeKind kind) {
  switch (kind) {
    case ModeKind::kShortPeriod: return "short_period";
    case ModeKind::kPhugoid: return "phugoid";
    case ModeKind::kOscillatory: return "oscillatory";
    case ModeKind::kAperiodic: return "aperiodic";
    case ModeKind::kDivergent: return "divergent";
    case ModeKind::kIntegrator: return "integrator";
  }
  return "unknown";
}

Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& a) {
  if (a.rows() != a.cols()) throw std::invalid_argument("Eigenvalues: matrix must be square");
  if (!a.allFinite()) throw std::invalid_argument("Eigenvalues: matrix has non-finite entries");
  if (a.rows() == 0) return Eigen::VectorXcd();
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) throw std::runtime_error("Eigenvalues: QR iteration did not converge");
  Eigen::VectorXcd lambda = es.eigenvalues();
  std::sort(lambda.data(), lambda.data() + lambda.size(), ModeOrder);
  return lambda;
}

void ClassifyModes(const std::complex<double>* lambda, int n, Mode* out, const ModalOptions& options) {
  for (int i = 0; i < n; ++i) out[i] = Mode{lambda[i]};
  std::sort(out, out + n, [](const Mode& x, const Mode& y) { return ModeOrder(x.eigenvalue, y.eigenvalue); });
  int highest = -1, lowest = -1, pairs = 0;  // upper members (Im > 0) of the oscillatory pairs
  for (int i = 0; i < n; ++i) {
    Mode& m = out[i];
    const std::complex<double> l = m.eigenvalue;
    m.wn_rad_s = std::abs(l);
    m.zeta = m.wn_rad_s > 0.0 ? -l.real() / m.wn_rad_s : 1.0;
    m.unstable = l.real() > 0.0;
    const bool is_real = std::abs(l.imag()) <= options.real_tol * std::max(1.0, m.wn_rad_s);
    if (m.wn_rad_s <= options.integrator_tol) {
      m.kind = ModeKind::kIntegrator;
      m.unstable = false;
      m.zeta = 1.0;
    } else if (is_real) {
      m.kind = m.unstable ? ModeKind::kDivergent : ModeKind::kAperiodic;
    } else {
      m.kind = ModeKind::kOscillatory;
      if (l.imag() > 0.0) {
        ++pairs;
        // Sorted by ascending wn, so the last upper member seen is the highest.
        if (lowest < 0) lowest = i;
        highest = i;
      }
    }
  }
  // Highest-frequency pair = short period; lowest (when there are >= 2 pairs) = phugoid.
  if (pairs >= 1) out[highest].kind = ModeKind::kShortPeriod;
  if (pairs >= 2) out[lowest].kind = ModeKind::kPhugoid;
  // The lower member of each pair takes the kind of its nearest upper partner.
  for (int i = 0; i < n; ++i) {
    if (out[i].kind != ModeKind::kOscillatory || out[i].eigenvalue.imag() >= 0.0) continue;
    double best = std::numeric_limits<double>::infinity();
    ModeKind kind = ModeKind::kOscillatory;
    for (int u = 0; u < n; ++u) {
      if (out[u].eigenvalue.imag() <= 0.0 || out[u].kind == ModeKind::kAperiodic ||
          out[u].kind == ModeKind::kDivergent || out[u].kind == ModeKind::kIntegrator)
        continue;
      const double dist = std::abs(std::conj(out[u].eigenvalue) - out[i].eigenvalue);
      if (dist < best) {
        best = dist;
        kind = out[u].kind;
      }
    }
    out[i].kind = kind;
  }
}

std::vector<Mode> ClassifyModes(const Eigen::VectorXcd& lambda, const ModalOptions& options) {
  std::vector<Mode> modes(static_cast<size_t>(lambda.size()));
  ClassifyModes(lambda.data(), static_cast<int>(lambda.size()), modes.data(), options);
  return modes;
}

std::vector<Mode> Modes(const Eigen::MatrixXd& a, const ModalOptions& options) {
  return ClassifyModes(Eigenvalues(a), options);
}

double SpectralAbscissa(const Eigen::MatrixXd& a) {
  const Eigen::VectorXcd lambda = Eigenvalues(a);
  double out = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < lambda.size(); ++i) out = std::max(out, lambda(i).real());
  return out;
}

bool IsStable(const Eigen::MatrixXd& a, double margin) { return SpectralAbscissa(a) < -margin; }

const Mode* FindMode(const std::vector<Mode>& modes, ModeKind kind) {
  for (const Mode& m : modes)
    if (m.kind == kind && m.eigenvalue.imag() >= 0.0) return &m;
  return nullptr;
}

}  // namespace clearance
