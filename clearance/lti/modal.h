#pragma once
// Eigenvalues with modal data (natural frequency, damping) and a mode classification.
// Eigenvalues: Eigen::EigenSolver (Hessenberg + shifted QR to real Schur form; LAPACK dgeev
// lineage, Golub & Van Loan, Matrix Computations, 4th ed., sec. 7.5). Complex pairs are made
// exact conjugates afterwards.

#include <array>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace clearance {

/// What a mode is. Oscillatory pairs are ranked by natural frequency: the highest is the short
/// period, the lowest (when there are at least two pairs) the phugoid, any in between kOscillatory.
enum class ModeKind {
  kShortPeriod,  ///< highest-frequency oscillatory pair (also a lone pair)
  kPhugoid,      ///< lowest-frequency oscillatory pair, when there are >= 2 pairs
  kOscillatory,  ///< any other oscillatory pair
  kAperiodic,    ///< stable real pole (Re < 0)
  kDivergent,    ///< unstable real pole (Re > 0)
  kIntegrator,   ///< pole at the origin (|lambda| <= integrator_tol)
};

/// Stable short name of a kind: "short_period", "phugoid", "oscillatory", "aperiodic",
/// "divergent", "integrator".
const char* ModeKindName(ModeKind kind);

/// One eigenvalue with its modal data. Both members of a complex pair appear, with equal data.
struct Mode {
  std::complex<double> eigenvalue;  ///< lambda (rad/s)
  double wn_rad_s = 0.0;            ///< natural frequency |lambda| (rad/s)
  double zeta = 0.0;                ///< damping ratio -Re(lambda)/|lambda|; 1 for lambda = 0
  ModeKind kind = ModeKind::kAperiodic;  ///< classification (see ModeKind)
  bool unstable = false;            ///< Re(lambda) > 0 (oscillatory pairs keep their kind)
};

/// Tolerances of the classification.
struct ModalOptions {
  double integrator_tol = 1e-9;  ///< |lambda| at or below this (rad/s) is an integrator
  double real_tol = 1e-10;       ///< |Im| <= real_tol * max(1, |lambda|) counts as real
};

/// Eigenvalues of square a; conjugate pairs exact, sorted by ascending |lambda|, then
/// ascending real part, then positive imaginary part first.
/// Throws std::invalid_argument when a is not square or not finite, std::runtime_error when
/// the QR iteration fails to converge.
Eigen::VectorXcd Eigenvalues(const Eigen::MatrixXd& a);

/// Modal data of the eigenvalues lambda (any order; pairs need not be exact conjugates).
/// Result sorted as Eigenvalues(). Never throws for finite input.
std::vector<Mode> ClassifyModes(const Eigen::VectorXcd& lambda, const ModalOptions& options = {});

/// Allocation-free form of ClassifyModes for hot paths: writes n modes to out (sorted as
/// Eigenvalues()). lambda and out must each hold n entries and must not overlap.
void ClassifyModes(const std::complex<double>* lambda, int n, Mode* out, const ModalOptions& options = {});

/// Modal data of a fixed-size N x N matrix without heap allocation (Eigen fixed-size EigenSolver).
/// Throws std::runtime_error when the QR iteration fails to converge.
template <int N>
std::array<Mode, N> ModesFixed(const Eigen::Matrix<double, N, N>& a, const ModalOptions& options = {}) {
  Eigen::EigenSolver<Eigen::Matrix<double, N, N>> es(a, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) throw std::runtime_error("ModesFixed: QR iteration did not converge");
  const Eigen::Matrix<std::complex<double>, N, 1> lambda = es.eigenvalues();
  std::array<Mode, N> out;
  ClassifyModes(lambda.data(), N, out.data(), options);
  return out;
}

/// Eigenvalues of a with their modal data. Throws as Eigenvalues().
std::vector<Mode> Modes(const Eigen::MatrixXd& a, const ModalOptions& options = {});

/// Largest real part of the eigenvalues of a (rad/s); -inf for an empty matrix. Throws as Eigenvalues().
double SpectralAbscissa(const Eigen::MatrixXd& a);

/// True when every eigenvalue of a has real part < -margin (margin >= 0, rad/s). Throws as Eigenvalues().
bool IsStable(const Eigen::MatrixXd& a, double margin = 0.0);

/// The first mode of the given kind (the member with Im >= 0), or nullptr.
const Mode* FindMode(const std::vector<Mode>& modes, ModeKind kind);

}  // namespace clearance
