#pragma once
// Bounds on the structured singular value mu_Delta(M) of a complex matrix M:
//   upper bound by D (and, with real blocks, G) scalings (Fan, Tits & Doyle 1991, IEEE TAC 36(1)),
//   complex lower bound by power iteration (Packard & Doyle 1993, Automatica 29(1), sec. 9),
//   real lower bound by a vertex / line search rescaled so that det(I - M Delta) = 0.

#include <complex>
#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "clearance/mu/block_structure.h"

namespace clearance::mu {

/// Tuning of the bound computations. Plain config struct.
struct MuOptions {
  int bfgs_iterations = 60;        ///< BFGS iterations per smoothing stage (upper bound)
  double tolerance = 1e-7;         ///< relative gradient tolerance of the upper-bound optimiser
  int power_iterations = 300;      ///< power-iteration steps (complex lower bound)
  int lower_bound_starts = 3;      ///< extra random starts of the lower-bound searches
  bool compute_lower = true;       ///< false: ComputeMu returns lower = 0
  bool allow_closed_form = true;   ///< use the exact 2x2 formula for two 1x1 complex blocks
  std::uint32_t seed = 7;          ///< seed of the deterministic random starts
  /// Early exit: stop optimising as soon as a certified bound below this value is found (the
  /// result is still a valid upper bound, just not the tightest). 0: always optimise fully.
  double stop_below = 0.0;
};

/// Upper bound and its certificate. Plain value type.
struct UpperBound {
  double value = 0.0;          ///< beta with mu_Delta(M) <= beta (certified by the scalings)
  Eigen::VectorXd scalings;    ///< optimiser parameters (log D, T entries, G); reuse as warm start
};

/// Lower bound and the perturbation that attains it. Plain value type.
struct LowerBound {
  double value = 0.0;                ///< beta with mu_Delta(M) >= beta (0: nothing found)
  Eigen::MatrixXcd worst_delta;      ///< structured Delta, sigma_max = 1/value, det(I - M Delta) ~ 0
  std::vector<double> worst_real;    ///< the real scalar of each real block of worst_delta (others 0)
};

/// Both bounds. Plain value type.
struct MuResult {
  double upper = 0.0;          ///< upper bound
  double lower = 0.0;          ///< lower bound (<= upper)
  UpperBound upper_detail;     ///< scalings
  LowerBound lower_detail;     ///< worst perturbation
};

/// Upper bound on mu. `warm` (may be null) holds scalings from a previous call (same structure)
/// used as the starting point. Throws std::invalid_argument when M is not square of the
/// structure's dimension or not finite.
UpperBound MuUpperBound(const Eigen::MatrixXcd& m, const BlockStructure& s,
                        const MuOptions& opt = {}, const Eigen::VectorXd* warm = nullptr);

/// mu of [a b; c e] for two 1x1 complex blocks, exactly (the D-scaled bound is tight there):
/// min_d sigma_max([a d b; c/d e]), sigma^2 the larger root of s^2 - T s + |ae - bc|^2 with
/// T = |a|^2 + |e|^2 + 2 |b| |c| (minimised at |d b| = |c / d|). What MuUpperBound returns for
/// that structure.
double MuTwoComplexScalars(std::complex<double> a, std::complex<double> b, std::complex<double> c,
                           std::complex<double> e);

/// The bound certified by given scalings (no optimisation): sqrt(lambda_max(H)) of the
/// Fan-Tits-Doyle test at `scalings` (layout of UpperBound::scalings for this structure), one
/// Hermitian eigenvalue problem. +inf when the scalings are singular; throws std::invalid_argument
/// as MuUpperBound or when scalings has the wrong size.
double UpperBoundAt(const Eigen::MatrixXcd& m, const BlockStructure& s, const Eigen::VectorXd& scalings);

/// The matrices behind `scalings` (layout of UpperBound::scalings for this structure): T block
/// diagonal (D = T^* T), its inverse, and Gh block diagonal Hermitian (zero on complex blocks), so
/// that UpperBoundAt(M, s, scalings)^2 = max(lambda_max(Mh^* Mh + j (Gh Mh - Mh^* Gh)), 0) with
/// Mh = T M T^-1 (in the unscaled Fan-Tits-Doyle test D = T^* T and G = T^* Gh T). False (outputs
/// unspecified) when T is singular or scalings are not finite; throws std::invalid_argument when
/// scalings has the wrong size.
bool ScalingMatrices(const BlockStructure& s, const Eigen::VectorXd& scalings, Eigen::MatrixXcd* t,
                     Eigen::MatrixXcd* t_inv, Eigen::MatrixXcd* gh);

/// Osborne-balanced bound (no optimisation): D from Osborne balancing of the block norms of M,
/// G = 0, value = sigma_max(D M D^-1) >= mu. Throws std::invalid_argument as MuUpperBound.
UpperBound OsborneUpperBound(const Eigen::MatrixXcd& m, const BlockStructure& s);

/// Lower bound on mu with the perturbation that attains it. `hint` (may be null) is the upper-bound
/// certificate, used to seed the search. Throws std::invalid_argument as MuUpperBound.
LowerBound MuLowerBound(const Eigen::MatrixXcd& m, const BlockStructure& s,
                        const MuOptions& opt = {}, const UpperBound* hint = nullptr);

/// Upper and lower bound (lower clamped to <= upper). Throws as MuUpperBound.
MuResult ComputeMu(const Eigen::MatrixXcd& m, const BlockStructure& s, const MuOptions& opt = {},
                   const Eigen::VectorXd* warm = nullptr);

/// Largest |lambda| over the real eigenvalues of M * Delta (complex eigenvalues count only when
/// every block is complex, since then a common phase can rotate them onto the real axis).
/// This is the lower bound a given structured Delta with sigma_max(Delta) <= 1 certifies.
double CertifiedLowerBound(const Eigen::MatrixXcd& m, const BlockStructure& s,
                           const Eigen::MatrixXcd& delta);

/// sigma_max(Delta) computed blockwise (max over the blocks of their largest singular value).
double StructuredNorm(const Eigen::MatrixXcd& delta, const BlockStructure& s);

}  // namespace clearance::mu
