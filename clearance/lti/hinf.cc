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
// value of G(jw) (Bruinsma & Steinbuch 1990, eq. 3). Requires gamma not a singular value of D
// (R and S nonsingular; definite when gamma > sigma_max(D)).
MatrixXd Hamiltonian(const StateSpace& g, double gamma) {
  const Eigen::Index n = g.a.rows(), m = g.b.cols(), p = g.c.rows();
  const MatrixXd r = g.d.transpose() * g.d - gamma * gamma * MatrixXd::Identity(m, m);
  const MatrixXd s = g.d * g.d.transpose() - gamma * gamma * MatrixXd::Identity(p, p);
  const Eigen::LDLT<MatrixXd> r_ldlt(r), s_ldlt(s);  // negative definite above sigma_max(D)
  const MatrixXd rinv_dt_c = r_ldlt.solve(g.d.transpose() * g.c);
  const MatrixXd rinv_bt = r_ldlt.solve(g.b.transpose());
  MatrixXd h(2 * n, 2 * n);
  h.topLeftCorner(n, n) = g.a - g.b * rinv_dt_c;
  h.topRightCorner(n, n) = -gamma * g.b * rinv_bt;
  h.bottomLeftCorner(n, n) = gamma * g.c.transpose() * s_ldlt.solve(g.c);
  h.bottomRightCorner(n, n) = -g.a.transpose() + g.c.transpose() * g.d * rinv_bt;
  return h;
}

// The frequencies w >= 0 where gamma is a singular value of G(jw): imaginary-axis eigenvalues
// of H(gamma) (loose axis test, then the singular values of G there checked against gamma).
std::vector<double> Crossings(const StateSpace& g, const FrequencyResponder& fr, double gamma, const HinfOptions& o) {
  std::vector<double> out;
  const Eigen::VectorXcd lam = Eigen::EigenSolver<MatrixXd>(Hamiltonian(g, gamma), false).eigenvalues();
  for (Eigen::Index i = 0; i < lam.size(); ++i) {
    if (lam(i).imag() < 0.0 || std::abs(lam(i).real()) > o.imag_tol * std::max(1.0, std::abs(lam(i)))) continue;
    const double w = lam(i).imag();
    const Eigen::MatrixXcd gw = fr.EvalJw(w);
    const Eigen::VectorXd sv = gw.rows() == 1 || gw.cols() == 1 ? Eigen::VectorXd::Constant(1, gw.norm())
                                                                 : Eigen::JacobiSVD<Eigen::MatrixXcd>(gw).singularValues();
    if (((sv.array() - gamma).abs() <= o.verify_tol * gamma).any()) out.push_back(w);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Golden-section search of sigma_max on log w within 10 % of a finite peak: near the peak the
// two crossings of the last level almost coincide, and a nearly double eigenvalue of H leaves the
// axis by ~sqrt(its perturbation), so the iteration can stop short of the top (seen: 1.4e-5
// relative on a QTW N11). The polish only raises the attained value.
void PolishPeak(const FrequencyResponder& fr, double* value, double* peak) {
  if (!std::isfinite(*peak) || !(*peak > 0.0)) return;
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = std::log(*peak) - 0.1, b = std::log(*peak) + 0.1;
  auto f = [&](double x) {
    const double v = SigmaMax(fr.EvalJw(std::exp(x)));
    if (v > *value) {
      *value = v;
      *peak = std::exp(x);
    }
    return v;
  };
  double x1 = b - phi * (b - a), x2 = a + phi * (b - a), f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 40; ++i) {
    if (f1 >= f2) {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - phi * (b - a), f1 = f(x1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + phi * (b - a), f2 = f(x2);
    }
  }
}

}  // namespace

HinfResult HinfNorm(const StateSpace& g, const HinfOptions& options) {
  if (!(options.rel_tol > 0.0) || !(options.imag_tol > 0.0) || !(options.verify_tol > 0.0) || options.max_iterations < 1)
    throw std::invalid_argument("HinfNorm: rel_tol, imag_tol, verify_tol must be > 0 and max_iterations >= 1");
  const FrequencyResponder fr(g);  // validates dimensions
  HinfResult result;
  const Eigen::Index n = g.a.rows();
  const double d_norm = SigmaMaxReal(g.d);
  if (n == 0 || g.b.cols() == 0 || g.c.rows() == 0) {
    result.value = result.checked_level = d_norm;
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
  double p_min = std::numeric_limits<double>::infinity(), p_max = 0.0;
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    try_w(std::abs(poles(i)));
    if (poles(i).imag() > 0.0) try_w(poles(i).imag());
    p_min = std::min(p_min, std::abs(poles(i)));
    p_max = std::max(p_max, std::abs(poles(i)));
  }
  // And a coarse log grid over the poles' range (a decade beyond each end): when the norm is only
  // slightly above sigma_max(D) and no pole frequency shows it, starting from gamma ~ sigma_max(D)
  // would make H(gamma) so ill-conditioned that its crossings are lost (R nearly singular).
  if (p_max > 0.0) {
    const double lo = std::log(0.1 * std::max(p_min, 1e-12 * p_max)), hi = std::log(10.0 * p_max);
    constexpr int kProbe = 40;
    for (int i = 0; i <= kProbe; ++i) try_w(std::exp(lo + (hi - lo) * i / kProbe));
  }
  if (gamma_lb == 0.0) {  // G identically zero
    result.value = result.checked_level = 0.0;
    result.peak_rad_s = 0.0;
    return result;
  }

  std::vector<double> w_axis;
  for (int it = 0; it < options.max_iterations; ++it) {
    const double gamma = (1.0 + 2.0 * options.rel_tol) * gamma_lb;
    ++result.iterations;
    w_axis = Crossings(g, fr, gamma, options);
    if (w_axis.empty()) {
      result.checked_level = gamma;
      break;
    }
    // With a single crossing (e.g. a peak at w = 0) the interval is [0, w].
    if (w_axis.size() == 1) w_axis.insert(w_axis.begin(), 0.0);
    const double before = gamma_lb;
    for (size_t k = 0; k + 1 < w_axis.size(); ++k) try_w(0.5 * (w_axis[k] + w_axis[k + 1]));
    if (gamma_lb <= before * (1.0 + 0.5 * options.rel_tol)) break;  // stagnation: spurious crossings
  }
  PolishPeak(fr, &gamma_lb, &peak);
  result.value = gamma_lb;
  result.peak_rad_s = peak;
  return result;
}

std::vector<double> SingularValueCrossings(const StateSpace& g, double gamma, const HinfOptions& options) {
  const FrequencyResponder fr(g);  // validates dimensions
  if (!(gamma > 0.0) || IsSingularValueOfFeedthrough(g, gamma))
    throw std::invalid_argument("SingularValueCrossings: gamma must be > 0 and not a singular value of D");
  if (g.a.rows() == 0) return {};
  return Crossings(g, fr, gamma, options);
}

HinfResult HinfNormOnBand(const StateSpace& g, double w_lo, double w_hi, const HinfOptions& options) {
  if (!(options.rel_tol > 0.0) || !(options.imag_tol > 0.0) || !(options.verify_tol > 0.0) || options.max_iterations < 1)
    throw std::invalid_argument("HinfNormOnBand: rel_tol, imag_tol, verify_tol must be > 0 and max_iterations >= 1");
  if (!(w_lo >= 0.0) || !(w_hi >= w_lo) || !std::isfinite(w_hi))
    throw std::invalid_argument("HinfNormOnBand: need 0 <= w_lo <= w_hi < inf");
  const FrequencyResponder fr(g);
  HinfResult result;
  if (g.a.rows() > 0) {
    const Eigen::VectorXcd poles = Eigen::EigenSolver<MatrixXd>(g.a, false).eigenvalues();
    const double a_norm = std::max(1.0, g.a.cwiseAbs().colwise().sum().maxCoeff());
    for (Eigen::Index i = 0; i < poles.size(); ++i) result.stable = result.stable && poles(i).real() < -1e-12 * a_norm;
  }
  double gamma_lb = 0.0, peak = w_lo;
  auto try_w = [&](double w) {
    const double sv = SigmaMax(fr.EvalJw(w));
    if (sv > gamma_lb) {
      gamma_lb = sv;
      peak = w;
    }
  };
  try_w(w_lo);
  try_w(w_hi);
  try_w(w_lo > 0.0 ? std::sqrt(w_lo * w_hi) : 0.5 * w_hi);
  if (g.a.rows() == 0 || w_hi == w_lo) result.checked_level = gamma_lb;  // constant, or one frequency
  for (int it = 0; it < options.max_iterations && g.a.rows() > 0 && w_hi > w_lo && gamma_lb > 0.0; ++it) {
    double gamma = (1.0 + 2.0 * options.rel_tol) * gamma_lb;
    if (IsSingularValueOfFeedthrough(g, gamma)) gamma *= 1.0 + 4.0 * options.rel_tol;  // H(gamma) undefined there
    const std::vector<double> cross = Crossings(g, fr, gamma, options);
    ++result.iterations;
    std::vector<double> in_band = {w_lo};
    for (double w : cross)
      if (w > w_lo && w < w_hi) in_band.push_back(w);
    if (in_band.size() == 1) {  // no crossing inside: sigma_max < gamma on the whole band
      result.checked_level = gamma;
      break;
    }
    in_band.push_back(w_hi);
    const double before = gamma_lb;
    for (size_t k = 0; k + 1 < in_band.size(); ++k) try_w(0.5 * (in_band[k] + in_band[k + 1]));
    if (gamma_lb <= before * (1.0 + 0.5 * options.rel_tol)) break;  // stagnation: spurious crossings
  }
  if (peak > w_lo && peak < w_hi) {  // polish inside the band only
    double v = gamma_lb, p = peak;
    PolishPeak(fr, &v, &p);
    if (p >= w_lo && p <= w_hi) gamma_lb = v, peak = p;
  }
  result.value = gamma_lb;
  result.peak_rad_s = peak;
  return result;
}

bool IsSingularValueOfFeedthrough(const StateSpace& g, double gamma) {
  if (g.d.size() == 0) return false;
  const Eigen::VectorXd sv = Eigen::JacobiSVD<MatrixXd>(g.d).singularValues();
  return ((sv.array() - gamma).abs() <= 1e-9 * gamma).any();
}

}  // namespace clearance
