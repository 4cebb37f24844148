#pragma once
// Skewed mu nu (Newlin & Smith 1998; seed 002 eq. 30-31, seed 004 Def. II.2) and
// mu-sensitivities (Braatz & Morari 1991; seed 004 eq. 4-5).

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/mu/mu_bounds.h"
#include "clearance/mu/sweep.h"

namespace clearance::mu {

/// Bounds on skewed mu nu = 1 / k*, k* = min { k : det(I - M Delta) = 0, fixed blocks of norm
/// <= 1, free blocks of norm <= k }. Plain value type.
struct SkewedMuResult {
  double upper = 0.0;   ///< nu <= upper (certified by mu upper bounds); +inf when fixed blocks alone destabilise
  double lower = 0.0;   ///< nu >= lower (a singular Delta was found); 0 when none
  Eigen::MatrixXcd worst_delta;  ///< singular Delta: fixed blocks norm <= 1, free blocks norm 1/lower
  std::vector<double> worst_real;  ///< real scalar of each real block of worst_delta (others 0)
};

/// Skewed mu of M; free[i] marks block i as free (scaled), the others are fixed at norm <= 1.
/// Bisection on k with mu(diag(I_fixed, k I_free) M): upper bound from MuUpperBound, lower bound
/// from MuLowerBound (compute_lower false: lower = 0). Throws std::invalid_argument when free has
/// the wrong length or no block is free.
SkewedMuResult SkewedMu(const Eigen::MatrixXcd& m, const BlockStructure& s, const std::vector<bool>& free,
                        const MuOptions& opt = {}, bool compute_lower = true, int bisection_steps = 40);

/// M with the rows of block j scaled by alpha (seed 004 eq. 5: Delta_j -> alpha Delta_j).
Eigen::MatrixXcd ScaleBlockRows(const Eigen::MatrixXcd& m, const BlockStructure& s, int j, double alpha);

/// mu-sensitivity of each block (seed 004 eq. 4): |peak mu_ub(M_eps) - peak mu_ub(M)| / eps, with
/// block j's channel scaled by 1 + eps, peaks over the sweep grid (refined). Returns one value per
/// block. Throws as MuSweep.
std::vector<double> MuSensitivities(const MatrixOfFrequency& m, const BlockStructure& s, double eps,
                                    const SweepOptions& opt);

}  // namespace clearance::mu
