#pragma once
// Generic quasi-Newton minimiser: BFGS with the inverse-Hessian update (Nocedal & Wright,
// Numerical Optimization, 2nd ed., eq. 6.17) and Armijo backtracking. It minimises a smooth
// objective f while keeping the iterate with the lowest *score*, a second value the objective
// reports (the mu upper bound minimises a smoothed lambda_max and keeps the best exact one).
// Nothing here knows about mu; it lives in mu/ because the mu upper bound is its only user.

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace clearance::mu {

/// Tuning of MinimiseBfgs. Plain config struct.
struct BfgsOptions {
  int iterations = 60;        ///< outer (quasi-Newton) iterations at most
  double tolerance = 1e-7;    ///< stop when |grad| <= tolerance * max(|f(x0)|, 1e-300)
  double stop_score = -1.0;   ///< stop as soon as the best score is below this
  double max_step = 3.0;      ///< largest change of any coordinate of x in one iteration
};

/// Minimises the smooth objective from *x; on return *x is the last accepted iterate.
/// `objective(x, &score, &grad)` returns f(x) (+inf or NaN where undefined), writes the score of
/// x and the gradient of f (sized like x). Every evaluated x whose score is below *best_score
/// replaces *best_score and *best_x. Stops after options.iterations, on a small gradient or
/// relative decrease (1e-13), when no Armijo step is found in 30 halvings, or when *best_score
/// drops below options.stop_score. Never throws (beyond what the objective throws).
template <class Objective>
void MinimiseBfgs(Objective&& objective, const BfgsOptions& options, Eigen::VectorXd* x, double* best_score,
                  Eigen::VectorXd* best_x) {
  using Eigen::VectorXd;
  const int p = static_cast<int>(x->size());
  VectorXd g(p), gn(p), hy(p);
  double ex = 0.0;
  double f = objective(*x, &ex, &g);
  if (ex < *best_score) {
    *best_score = ex;
    *best_x = *x;
  }
  Eigen::MatrixXd hinv = Eigen::MatrixXd::Identity(p, p);
  const double scale0 = std::max(std::abs(f), 1e-300);
  for (int k = 0; k < options.iterations; ++k) {
    if (g.norm() <= options.tolerance * scale0 || *best_score < options.stop_score) break;
    VectorXd dir = -hinv * g;
    if (dir.dot(g) >= 0) {
      hinv.setIdentity();
      dir = -g;
    }
    const double dn = dir.lpNorm<Eigen::Infinity>();
    double step = dn > options.max_step ? options.max_step / dn : 1.0;
    VectorXd tn;
    double fn = 0.0, exn = 0.0;
    bool ok = false;
    for (int ls = 0; ls < 30; ++ls) {
      tn = *x + step * dir;
      fn = objective(tn, &exn, &gn);
      if (std::isfinite(fn) && fn <= f + 1e-4 * step * g.dot(dir)) {
        ok = true;
        break;
      }
      step *= 0.5;
    }
    if (!ok) break;
    if (exn < *best_score) {
      *best_score = exn;
      *best_x = tn;
    }
    const VectorXd sv = tn - *x, y = gn - g;
    const double sy = sv.dot(y);
    if (sy > 1e-16 * sv.norm() * y.norm()) {
      // BFGS inverse update (Nocedal & Wright eq. 6.17) expanded as a rank-2 correction, O(p^2):
      // H+ = H - rho (s (Hy)^T + (Hy) s^T) + (rho + rho^2 y^T H y) s s^T.
      const double rho = 1.0 / sy;
      hy.noalias() = hinv * y;
      const double c = rho + rho * rho * y.dot(hy);
      hinv.noalias() -= rho * (sv * hy.transpose() + hy * sv.transpose());
      hinv.noalias() += c * (sv * sv.transpose());
    }
    const double df = f - fn;
    *x = tn;
    f = fn;
    g = gn;
    if (df <= 1e-13 * std::max(std::abs(f), 1e-300)) break;
  }
}

}  // namespace clearance::mu
