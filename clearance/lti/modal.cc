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

std::vector<Mode> ClassifyModes(const Eigen::VectorXcd& lambda_in, const ModalOptions& options) {
  std::vector<std::complex<double>> lambda(lambda_in.data(), lambda_in.data() + lambda_in.size());
  std::sort(lambda.begin(), lambda.end(), ModeOrder);
  std::vector<Mode> modes(lambda.size());
  std::vector<size_t> upper;  // complex eigenvalues with Im > 0: one per oscillatory pair
  for (size_t i = 0; i < lambda.size(); ++i) {
    Mode& m = modes[i];
    m.eigenvalue = lambda[i];
    m.wn_rad_s = std::abs(lambda[i]);
    m.zeta = m.wn_rad_s > 0.0 ? -lambda[i].real() / m.wn_rad_s : 1.0;
    m.unstable = lambda[i].real() > 0.0;
    const bool is_real = std::abs(lambda[i].imag()) <= options.real_tol * std::max(1.0, m.wn_rad_s);
    if (m.wn_rad_s <= options.integrator_tol) {
      m.kind = ModeKind::kIntegrator;
      m.unstable = false;
      m.zeta = 1.0;
    } else if (is_real) {
      m.kind = m.unstable ? ModeKind::kDivergent : ModeKind::kAperiodic;
    } else {
      m.kind = ModeKind::kOscillatory;
      if (lambda[i].imag() > 0.0) upper.push_back(i);
    }
  }
  // Rank the pairs by natural frequency: highest = short period, lowest = phugoid.
  std::sort(upper.begin(), upper.end(),
            [&](size_t x, size_t y) { return modes[x].wn_rad_s > modes[y].wn_rad_s; });
  if (!upper.empty()) modes[upper.front()].kind = ModeKind::kShortPeriod;
  if (upper.size() >= 2) modes[upper.back()].kind = ModeKind::kPhugoid;
  // The lower member of each pair takes the kind of its nearest upper partner.
  for (size_t i = 0; i < modes.size(); ++i) {
    if (modes[i].kind != ModeKind::kOscillatory || modes[i].eigenvalue.imag() >= 0.0) continue;
    double best = std::numeric_limits<double>::infinity();
    for (size_t u : upper) {
      const double dist = std::abs(std::conj(modes[u].eigenvalue) - modes[i].eigenvalue);
      if (dist < best) {
        best = dist;
        modes[i].kind = modes[u].kind;
      }
    }
  }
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
