#include "clearance/lti/hinf.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "clearance/lti/freq_response.h"

namespace clearance {
namespace {

using Eigen::MatrixXd;

double SigmaMax(const Eigen::MatrixXcd& h) {
  if (h.size() == 0) return 0.0;
  if (h.rows() == 1 || h.cols() == 1) return h.norm();
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(h).singularValues()(0);
}

double SigmaMaxReal(const MatrixXd& d) {
  if (d.size() == 0) return 0.0;
  return Eigen::JacobiSVD<MatrixXd>(d).singularValues()(0);
}

// Hamiltonian whose imaginary eigenvalues j w are the frequencies where gamma is a singular
// value of G(jw) (Bruinsma & Steinbuch 1990, eq. 3). Requires gamma > sigma_max(D).
MatrixXd Hamiltonian(const StateSpace& g, double gamma) {
  const Eigen::Index n = g.a.rows(), m = g.b.cols(), p = g.c.rows();
  const MatrixXd r = g.d.transpose() * g.d - gamma * gamma * MatrixXd::Identity(m, m);
  const MatrixXd s = g.d * g.d.transpose() - gamma * gamma * MatrixXd::Identity(p, p);
  const Eigen::LDLT<MatrixXd> r_ldlt(r), s_ldlt(s);  // both negative definite
  const MatrixXd rinv_dt_c = r_ldlt.solve(g.d.transpose() * g.c);
  const MatrixXd rinv_bt = r_ldlt.solve(g.b.transpose());
  MatrixXd h(2 * n, 2 * n);
  h.topLeftCorner(n, n) = g.a - g.b * rinv_dt_c;
  h.topRightCorner(n, n) = -gamma * g.b * rinv_bt;
  h.bottomLeftCorner(n, n) = gamma * g.c.transpose() * s_ldlt.solve(g.c);
  h.bottomRightCorner(n, n) = -g.a.transpose() + g.c.transpose() * g.d * rinv_bt;
  return h;
}

}  // namespace

HinfResult HinfNorm(const StateSpace& g, const HinfOptions& options) {
  if (!(options.rel_tol > 0.0) || !(options.imag_tol > 0.0) || options.max_iterations < 1)
    throw std::invalid_argument("HinfNorm: rel_tol, imag_tol must be > 0 and max_iterations >= 1");
  const FrequencyResponder fr(g);  // validates dimensions
  HinfResult result;
  const Eigen::Index n = g.a.rows();
  const double d_norm = SigmaMaxReal(g.d);
  if (n == 0 || g.b.cols() == 0 || g.c.rows() == 0) {
    result.value = d_norm;
    result.peak_rad_s = std::numeric_limits<double>::infinity();
    return result;
  }
  Eigen::EigenSolver<MatrixXd> es(g.a, false);
  const Eigen::VectorXcd poles = es.eigenvalues();
  const double a_norm = std::max(1.0, g.a.cwiseAbs().colwise().sum().maxCoeff());
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    if (poles(i).real() >= -1e-12 * a_norm) {
      result.value = std::numeric_limits<double>::infinity();
      result.peak_rad_s = std::numeric_limits<double>::quiet_NaN();
      result.stable = false;
      return result;
    }
  }

  // Initial lower bound: w = inf (D), w = 0, and the frequencies suggested by the poles
  // (|lambda| and Im lambda of each pole; Bruinsma & Steinbuch use the most resonant one).
  double gamma_lb = d_norm;
  double peak = std::numeric_limits<double>::infinity();
  auto try_w = [&](double w) {
    const double sv = SigmaMax(fr.EvalJw(w));
    if (sv > gamma_lb) {
      gamma_lb = sv;
      peak = w;
    }
  };
  try_w(0.0);
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    try_w(std::abs(poles(i)));
    if (poles(i).imag() > 0.0) try_w(poles(i).imag());
  }
  if (gamma_lb == 0.0) {  // G identically zero
    result.value = 0.0;
    result.peak_rad_s = 0.0;
    return result;
  }

  std::vector<double> w_axis;
  for (int it = 0; it < options.max_iterations; ++it) {
    const double gamma = (1.0 + 2.0 * options.rel_tol) * gamma_lb;
    Eigen::EigenSolver<MatrixXd> hs(Hamiltonian(g, gamma), false);
    ++result.iterations;
    const Eigen::VectorXcd lam = hs.eigenvalues();
    w_axis.clear();
    for (Eigen::Index i = 0; i < lam.size(); ++i) {
      if (std::abs(lam(i).real()) <= options.imag_tol * std::max(1.0, std::abs(lam(i))) && lam(i).imag() >= 0.0)
        w_axis.push_back(lam(i).imag());
    }
    if (w_axis.empty()) break;
    std::sort(w_axis.begin(), w_axis.end());
    // With a single crossing (e.g. a peak at w = 0) the interval is [0, w].
    if (w_axis.size() == 1) w_axis.insert(w_axis.begin(), 0.0);
    const double before = gamma_lb;
    for (size_t k = 0; k + 1 < w_axis.size(); ++k) try_w(0.5 * (w_axis[k] + w_axis[k + 1]));
    if (gamma_lb <= before * (1.0 + 0.5 * options.rel_tol)) break;  // stagnation: spurious crossings
  }
  result.value = gamma_lb;
  result.peak_rad_s = peak;
  return result;
}

}  // namespace clearance
