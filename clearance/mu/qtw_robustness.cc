#include "clearance/mu/qtw_robustness.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <stdexcept>

#include "clearance/lti/freq_response.h"
#include "clearance/lti/hinf.h"
#include "clearance/lti/interconnect.h"
#include "clearance/mu/skewed_mu.h"

namespace clearance::mu {
namespace {

using cd = std::complex<double>;

void CheckRate(const StateSpace& g, const char* what) {
  if (g.num_outputs() != 1 || g.num_inputs() != 2) {
    throw std::invalid_argument(std::string(what) + ": expected q from [d_flelv_CP, d_pwelv_CP] (1 x 2)");
  }
}

StateSpace SumInputs(const StateSpace& g) {  // G_q^S = G_q [1 1]^T (eq. 6)
  StateSpace s = g;
  s.b = g.b.col(0) + g.b.col(1);
  s.d = g.d.col(0) + g.d.col(1);
  s.input_names = {"u_cas"};
  return s;
}

// Removes the modes with A v = 0 and C v = 0 (unobservable at s = 0): with Q = [Q1 V] orthogonal,
// V spanning null([A; C]), Q^T A Q has a zero last block column and C Q = [C1 0], so
// (Q1^T A Q1, Q1^T B, C Q1, D) has the same transfer matrix and the remaining eigenvalues
// (Kalman observability decomposition restricted to the eigenvalue 0).
StateSpace RemoveHiddenZeroModes(const StateSpace& g) {
  const int n = g.num_states();
  if (n == 0) return g;
  Eigen::MatrixXd ac(n + g.num_outputs(), n);
  ac << g.a, g.c;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(ac, Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < sv.size(); ++i)
    if (sv(i) > 1e-12 * sv(0)) ++rank;
  if (rank == n) return g;
  const Eigen::MatrixXd q1 = svd.matrixV().leftCols(rank);  // orthonormal complement of the null space
  StateSpace r;
  r.a = q1.transpose() * g.a * q1;
  r.b = q1.transpose() * g.b;
  r.c = g.c * q1;
  r.d = g.d;
  r.input_names = g.input_names;
  r.output_names = g.output_names;
  r.Validate();
  return r;
}

}  // namespace

namespace {

// l(w) of eq. 8 at any frequency: max over the perturbed points of |(G_nom - G_p) / G_p|.
class RelativeError {
 public:
  RelativeError(const StateSpace& g_nom, const std::vector<StateSpace>& perturbed)
      : nominal_((CheckRate(g_nom, "QtwRelativeError.g_q_nominal"), SumInputs(g_nom))) {
    if (perturbed.empty()) throw std::invalid_argument("QtwRelativeError.perturbed: empty");
    for (const auto& g : perturbed) {
      CheckRate(g, "QtwRelativeError.perturbed");
      perturbed_.emplace_back(SumInputs(g));
    }
  }
  double operator()(double w) const {
    const cd gn = nominal_.EvalJw(w)(0, 0);
    double l2 = 0.0;
    for (const auto& f : perturbed_) {
      const cd gp = f.EvalJw(w)(0, 0);
      l2 = std::max(l2, std::norm(gn - gp) / std::norm(gp));
    }
    return std::sqrt(l2);
  }

 private:
  FrequencyResponder nominal_;
  std::vector<FrequencyResponder> perturbed_;
};

}  // namespace

std::vector<double> QtwRelativeError(const StateSpace& g_nom, const std::vector<StateSpace>& perturbed,
                                     const std::vector<double>& w) {
  const RelativeError l(g_nom, perturbed);
  std::vector<double> out;
  out.reserve(w.size());
  for (double x : w) out.push_back(l(x));
  return out;
}

StateSpace QtwAugmentedPlant(const StateSpace& g, const StateSpace& wu, const StateSpace& ws) {
  CheckRate(g, "QtwAugmentedPlant.g_q_nominal");
  if (wu.num_inputs() != 1 || wu.num_outputs() != 1 || ws.num_inputs() != 1 || ws.num_outputs() != 1) {
    throw std::invalid_argument("QtwAugmentedPlant: W_U and W_S must be SISO");
  }
  const int ng = g.num_states(), nu = wu.num_states(), ns = ws.num_states();
  const int n = ng + nu + 1 + ns;
  const int ig = 0, iu = ng, it = ng + nu, is = ng + nu + 1;
  StateSpace p;
  p.a = Eigen::MatrixXd::Zero(n, n);
  p.b = Eigen::MatrixXd::Zero(n, 4);  // [u_delta, w, u1, u2]
  p.c = Eigen::MatrixXd::Zero(4, n);  // [y_delta, z, e_theta, q]
  p.d = Eigen::MatrixXd::Zero(4, 4);
  // q = Cg xg + Dg u - u_delta (eq. 44)
  Eigen::RowVectorXd q_x = Eigen::RowVectorXd::Zero(n);
  q_x.segment(ig, ng) = g.c.row(0);
  Eigen::RowVectorXd q_in(4);
  q_in << -1.0, 0.0, g.d(0, 0), g.d(0, 1);
  p.a.block(ig, ig, ng, ng) = g.a;
  p.b.block(ig, 2, ng, 2) = g.b;
  // W_U driven by q; y_delta = Cu xu + Du q (eq. 45)
  p.a.block(iu, iu, nu, nu) = wu.a;
  p.a.block(iu, 0, nu, n) += wu.b * q_x;
  p.b.block(iu, 0, nu, 4) += wu.b * q_in;
  // theta = int q (eq. 46)
  p.a.row(it) += q_x;
  p.b.row(it) += q_in;
  // e_theta = w - theta (eq. 47); W_S driven by e_theta, z = W_S e_theta (eq. 48)
  Eigen::RowVectorXd e_x = Eigen::RowVectorXd::Zero(n);
  e_x(it) = -1.0;
  Eigen::RowVectorXd e_in = Eigen::RowVectorXd::Zero(4);
  e_in(1) = 1.0;
  p.a.block(is, is, ns, ns) = ws.a;
  p.a.block(is, 0, ns, n) += ws.b * e_x;
  p.b.block(is, 0, ns, 4) += ws.b * e_in;
  p.c.row(0) = q_x * wu.d(0, 0);
  p.c.block(0, iu, 1, nu) += wu.c;
  p.d.row(0) = wu.d(0, 0) * q_in;
  p.c.row(1) = ws.d(0, 0) * e_x;
  p.c.block(1, is, 1, ns) += ws.c;
  p.d.row(1) = ws.d(0, 0) * e_in;
  p.c.row(2) = e_x;
  p.d.row(2) = e_in;
  p.c.row(3) = q_x;
  p.d.row(3) = q_in;
  p.input_names = {"u_delta", "w", "d_flelv_CP", "d_pwelv_CP"};
  p.output_names = {"y_delta", "z", "e_theta", "q"};
  p.Validate();
  return p;
}

StateSpace QtwController(const QtwScasGains& g) {
  StateSpace k;
  k.a = Eigen::MatrixXd::Zero(1, 1);
  k.b = Eigen::MatrixXd::Zero(1, 2);
  k.b(0, 0) = 1.0;
  k.c = Eigen::MatrixXd::Constant(2, 1, g.k_i);
  k.d.resize(2, 2);
  k.d << g.k_p, g.k_flelv, g.k_p, g.k_pwelv;
  k.input_names = {"e_theta", "q"};
  k.output_names = {"d_flelv_CP", "d_pwelv_CP"};
  k.state_names = {"xi_e_theta"};
  k.Validate();
  return k;
}

StateSpace QtwClosedLoop(const QtwPointInput& in, const ZpkWeight& w_u) {
  StateSpace ws;
  ws.a = Eigen::MatrixXd::Constant(1, 1, -in.ws_p);
  ws.b = Eigen::MatrixXd::Ones(1, 1);
  ws.c = Eigen::MatrixXd::Constant(1, 1, in.ws_k_hf * (in.ws_z - in.ws_p));
  ws.d = Eigen::MatrixXd::Constant(1, 1, in.ws_k_hf);
  ws.Validate();
  const StateSpace p = QtwAugmentedPlant(in.g_q_nominal, w_u.ToStateSpace(), ws);
  // theta = q / s (eq. 46) duplicates the plant's own theta state (theta' = q): the difference
  // theta_plant - theta is a mode at s = 0 that the outputs [y_delta, z] do not see. Left in, its
  // eigenvalue (+-1e-15) decides "nominal stability" by rounding; removed, the poles of N are those
  // of the models closed loop plus the weights' (test QtwLoop.PolesAgreeWithModelsClosedLoop).
  return RemoveHiddenZeroModes(LowerLft(p, QtwController(in.gains)));
}

namespace {

// mu of N (unit weight) with its uncertainty row scaled by c >= 0: the figure with |W_U(jw)| = c.
// W_U enters N only as the factor of the y_delta row, and with complex scalar blocks only its
// magnitude matters.
double RowScaledMu(const Eigen::MatrixXcd& n0, double c) {
  return MuTwoComplexScalars(c * n0(0, 0), c * n0(0, 1), n0(1, 0), n0(1, 1));
}

// The largest c with RowScaledMu(n0, c) <= gamma (mu is nondecreasing in c: the scaled set of
// perturbations grows), by bisection on log c from c_lo (known to satisfy it); capped at
// c_lo e^20.
double LargestRowScale(const Eigen::MatrixXcd& n0, double gamma, double c_lo) {
  double lo = std::log(c_lo), hi = lo + 20.0;
  if (RowScaledMu(n0, std::exp(hi)) <= gamma) return std::exp(hi);
  for (int i = 0; i < 50 && hi - lo > 1e-9; ++i) {
    const double mid = 0.5 * (lo + hi);
    (RowScaledMu(n0, std::exp(mid)) <= gamma ? lo : hi) = mid;
  }
  return std::exp(lo);
}

double SigmaMax2(const Eigen::MatrixXcd& m) { return Eigen::JacobiSVD<Eigen::MatrixXcd>(m).singularValues()(0); }

}  // namespace

double CertifiedMuUpperOnBand(const StateSpace& n, const std::vector<double>& grid, double target, int* checks) {
  if (n.num_inputs() != 2 || n.num_outputs() != 2) throw std::invalid_argument("CertifiedMuUpperOnBand: N must be 2 x 2");
  if (grid.size() < 2) throw std::invalid_argument("CertifiedMuUpperOnBand: the grid needs two frequencies");
  const FrequencyResponder fr(n);
  const HinfOptions ho;
  int count = 0;
  // D = diag(d, 1) balanced at w (there sigma_max(D N D^-1) = mu), as a scaled system.
  auto balanced = [&](double w, double* d_out) {
    const Eigen::MatrixXcd mm = fr.EvalJw(w);
    const double ab = std::abs(mm(0, 1)), ac = std::abs(mm(1, 0));
    const double d = ab > 0 && ac > 0 ? std::sqrt(ac / ab) : 1.0;
    StateSpace nd = n;
    nd.c.row(0) *= d;
    nd.d.row(0) *= d;
    nd.b.col(0) /= d;
    nd.d.col(0) /= d;
    *d_out = d;
    return nd;
  };
  auto scaled_sigma = [&](double w, double d) {
    Eigen::MatrixXcd m = fr.EvalJw(w);
    m.row(0) *= d;
    m.col(0) /= d;
    return SigmaMax2(m);
  };
  // The supremum bound of one interval: its own balanced D and the band H-infinity test; an
  // interval whose test did not conclude (checked_level infinite) is halved, up to 8 levels,
  // then +inf (not certified) rather than an unproven number.
  std::function<double(double, double, int)> interval = [&](double a, double b, int depth) {
    double d = 1.0;
    const StateSpace nd = balanced(std::sqrt(a * b), &d);
    const HinfResult h = HinfNormOnBand(nd, a, b, ho);
    count += h.iterations;
    if (std::isfinite(h.checked_level)) return h.checked_level;
    if (depth >= 8) return std::numeric_limits<double>::infinity();
    const double m = std::sqrt(a * b);
    return std::max(interval(a, m, depth + 1), interval(m, b, depth + 1));
  };
  double cert = 0.0;
  for (size_t i = 0; i + 1 < grid.size();) {
    const double wm = std::sqrt(grid[i] * grid[i + 1]);
    double d = 1.0;
    const StateSpace nd = balanced(wm, &d);
    size_t next = i + 1;
    bool covered = false;
    if (scaled_sigma(grid[i], d) < target && scaled_sigma(wm, d) < target && !IsSingularValueOfFeedthrough(nd, target)) {
      // sigma_max < target from grid[i] up to the first crossing of the level above it.
      const std::vector<double> cross = SingularValueCrossings(nd, target, ho);
      ++count;
      double reach = std::numeric_limits<double>::infinity();
      for (double w : cross) {
        if (w > grid[i]) {
          reach = w;
          break;
        }
      }
      // Each grid point and interval centre claimed is checked below the level too (a crossing
      // the eigenvalue test lost would show there); the claim stops before the first that is not.
      while (next < grid.size() && grid[next] < reach && scaled_sigma(grid[next], d) < target &&
             scaled_sigma(std::sqrt(grid[next - 1] * grid[next]), d) < target)
        ++next;
      --next;
      if (next > i) {
        covered = true;
        cert = std::max(cert, target);
      } else {
        next = i + 1;
      }
    }
    if (!covered) cert = std::max(cert, interval(grid[i], grid[i + 1], 0));
    i = next;
  }
  if (checks) *checks = count;
  return cert;
}

QtwRobustnessResult EvaluateQtwDesignPoint(const QtwPointInput& in) {
  if (in.coverage_density < 1) throw std::invalid_argument("QtwPointInput.coverage_density must be >= 1");
  if (!(in.fit_target_ratio > 1.0)) throw std::invalid_argument("QtwPointInput.fit_target_ratio must be > 1");
  QtwRobustnessResult r;
  r.point = in.point;
  QtwCurves& c = r.curves;
  c.w_rad_s = LogGrid(in.sweep);
  const RelativeError rel(in.g_q_nominal, in.g_q_perturbed);
  for (double w : c.w_rad_s) c.l.push_back(rel(w));
  const size_t k = c.w_rad_s.size();
  const BlockStructure rp = ComplexScalars(2);  // diag(Delta, Delta_P), both 1x1 complex
  const MuOptions& mo = in.sweep.mu;
  const int pk = in.sweep.max_peaks, it = in.sweep.refine_iterations;

  // N with a unit weight: every figure with a weight W_U is this N with its y_delta row times
  // W_U(jw); the exact-l figures scale it by l(w) instead (frequency-wise, as mu analysis is).
  const FrequencyResponder fr0(QtwClosedLoop(in, ZpkWeight{}));
  std::vector<Eigen::MatrixXcd> n0(k);
  for (size_t i = 0; i < k; ++i) n0[i] = fr0.EvalJw(c.w_rad_s[i]);
  for (size_t i = 0; i < k; ++i) {
    c.n11_exact_l.push_back(c.l[i] * std::abs(n0[i](0, 0)));
    c.mu_rp_exact_l.push_back(RowScaledMu(n0[i], c.l[i]));
  }
  const Peak rs_ex = RefinePeak([&](double w) { return rel(w) * std::abs(fr0.EvalJw(w)(0, 0)); }, c.w_rad_s,
                                c.n11_exact_l, pk, it);
  const Peak rp_ex = RefinePeak([&](double w) { return RowScaledMu(fr0.EvalJw(w), rel(w)); }, c.w_rad_s,
                                c.mu_rp_exact_l, pk, it);
  r.j_rs_exact_l = rs_ex.value;
  r.j_rs_exact_l_peak_rad_s = rs_ex.w_rad_s;
  r.j_rp_exact_l = rp_ex.value;
  r.j_rp_exact_l_peak_rad_s = rp_ex.w_rad_s;

  // The weight: inside the band where J_RS and J_RP stay within the target ratio of exact l.
  if (in.fit == QtwPointInput::WeightFit::kBand) {
    if (in.weight_order < 2 || in.weight_order % 2) throw std::invalid_argument("QtwPointInput.weight_order must be even for the band fit");
    const double g_rs = in.fit_target_ratio * r.j_rs_exact_l, g_rp = in.fit_target_ratio * r.j_rp_exact_l;
    auto band = [&](const Eigen::MatrixXcd& m, double l) {
      const double t = std::abs(m(0, 0));
      return std::min(t > 0 ? g_rs / t : std::numeric_limits<double>::infinity(), LargestRowScale(m, g_rp, l));
    };
    for (size_t i = 0; i < k; ++i) c.w_u_band.push_back(band(n0[i], c.l[i]));
    // The fit also sees two decades beyond each end of the sweep (kExtra points each, the same
    // band there), with its corners inside the sweep: J_RS is an H-infinity norm over all
    // frequencies, so W_U must not rise where the sweep does not look.
    constexpr int kExtra = 16;
    std::vector<double> fw, fl, fu;
    const double w0 = c.w_rad_s.front(), w1 = c.w_rad_s.back();
    // (Beyond the sweep the targets may be out of reach for any admissible weight -- exact l is
    // defined on the sweep only -- so the band there is at least 5 % wide: an empty band would
    // weigh 1e6 and dictate the fit.)
    auto extra = [&](double w) {
      fw.push_back(w);
      fl.push_back(rel(w));
      fu.push_back(std::max(band(fr0.EvalJw(w), fl.back()), 1.05 * fl.back()));
    };
    for (int i = kExtra; i >= 1; --i) extra(w0 * std::pow(100.0, -static_cast<double>(i) / kExtra));
    fw.insert(fw.end(), c.w_rad_s.begin(), c.w_rad_s.end());
    fl.insert(fl.end(), c.l.begin(), c.l.end());
    fu.insert(fu.end(), c.w_u_band.begin(), c.w_u_band.end());
    for (int i = 1; i <= kExtra; ++i) extra(w1 * std::pow(100.0, static_cast<double>(i) / kExtra));
    const BandFit fit = FitBandWeight(fw, fl, fu, in.weight_order / 2, w0, w1);
    r.w_u = fit.weight;
    r.w_u_band_position = fit.band_position;
  } else {
    r.w_u = FitCoveringWeight(c.w_rad_s, c.l, in.weight_order);
    c.w_u_band.assign(k, std::numeric_limits<double>::quiet_NaN());
  }
  // Coverage between the sweep's frequencies: the gain is raised until |W_U| >= l on a grid
  // coverage_density times denser, in every sweep interval where |W_U| / l < 1.05 at an end
  // (elsewhere l would have to rise 5 % within one interval, 3 % in frequency on the default
  // grid; the tests check a shifted 10x grid everywhere), to the vertex of the parabola through
  // each three consecutive dense values of log(l / |W_U|) (second order between them), plus 1e-6.
  {
    double worst = 0.0;
    for (size_t i = 0; i < k; ++i) worst = std::max(worst, c.l[i] / r.w_u.Magnitude(c.w_rad_s[i]));
    std::vector<double> lr;
    for (size_t i = 0; i + 1 < k; ++i) {
      const double w0 = c.w_rad_s[i], w1 = c.w_rad_s[i + 1];
      if (r.w_u.Magnitude(w0) > 1.05 * c.l[i] && r.w_u.Magnitude(w1) > 1.05 * c.l[i + 1]) continue;
      lr.assign(1, std::log(c.l[i] / r.w_u.Magnitude(w0)));
      for (int j = 1; j < in.coverage_density; ++j) {
        const double w = w0 * std::pow(w1 / w0, static_cast<double>(j) / in.coverage_density);
        lr.push_back(std::log(rel(w) / r.w_u.Magnitude(w)));
      }
      lr.push_back(std::log(c.l[i + 1] / r.w_u.Magnitude(w1)));
      for (size_t j = 0; j < lr.size(); ++j) worst = std::max(worst, std::exp(lr[j]));
      for (size_t j = 1; j + 1 < lr.size(); ++j) {
        const double curv = lr[j - 1] - 2.0 * lr[j] + lr[j + 1], slope = 0.5 * (lr[j + 1] - lr[j - 1]);
        if (curv < 0.0 && std::abs(slope / curv) <= 1.0) worst = std::max(worst, std::exp(lr[j] - 0.5 * slope * slope / curv));
      }
    }
    // 1e-6 more for the third-order rest of that interpolation (~(dense spacing)^3, 3e-8 on the
    // default grid); nothing when l stays below |W_U| by more than that.
    constexpr double kMargin = 1e-6;
    if (worst * (1.0 + kMargin) > 1.0) r.w_u.gain *= worst * (1.0 + kMargin);
    r.w_u_coverage = worst * (1.0 + kMargin) > 1.0 ? 1.0 + kMargin : 1.0 / worst;
  }

  const StateSpace n = QtwClosedLoop(in, r.w_u);
  const Eigen::VectorXcd poles = Eigen::EigenSolver<Eigen::MatrixXd>(n.a, false).eigenvalues();
  r.nominally_stable = poles.real().maxCoeff() < 0.0;
  auto wsm = [&](double w) { return in.ws_k_hf * std::hypot(w, in.ws_z) / std::hypot(w, in.ws_p); };
  for (size_t i = 0; i < k; ++i) {
    const double w = c.w_rad_s[i], wu = r.w_u.Magnitude(w);
    const Eigen::MatrixXcd& m = n0[i];
    c.w_u_mag.push_back(wu);
    c.n11_mag.push_back(wu * std::abs(m(0, 0)));
    c.n22_mag.push_back(std::abs(m(1, 1)));
    c.mu_rp.push_back(RowScaledMu(m, wu));
    c.w_s_inv.push_back(1.0 / wsm(w));
    c.s_nominal.push_back(std::abs(m(1, 1)) / wsm(w));
    // Skewed mu with Delta fixed (|Delta| <= 1) and Delta_P free: mu^s = max |F_u(N, Delta)| (eq. 32).
    // For 1x1 blocks with |N11| < 1 this is the exact worst case of the Moebius map
    // Delta -> N22 + N12 N21 Delta / (1 - N11 Delta): the image of the unit disc is the disc with
    // centre N22 + b conj(a) / (1 - |a|^2), radius |b| / (1 - |a|^2) (a = N11, b = N12 N21);
    // otherwise the bisection of SkewedMu (tested equal: SkewedMu.EqualsWorstCaseGainOfMobiusMap).
    // (|W_U| for W_U(jw): the disc's size does not depend on the phase of the y_delta row.)
    const cd a = wu * m(0, 0), b = wu * m(0, 1) * m(1, 0);
    const double den = 1.0 - std::norm(a);
    double nu = 0.0;
    if (den > 1e-9) {
      nu = std::abs(m(1, 1) + b * std::conj(a) / den) + std::abs(b) / den;
    } else {
      Eigen::MatrixXcd mw = m;
      mw.row(0) *= wu;
      nu = SkewedMu(mw, rp, {false, true}, mo, false, 40).upper;
    }
    c.s_wc.push_back(nu / wsm(w));
  }
  const Peak rs = RefinePeak([&](double w) { return r.w_u.Magnitude(w) * std::abs(fr0.EvalJw(w)(0, 0)); }, c.w_rad_s,
                             c.n11_mag, pk, it);
  const Peak np = RefinePeak([&](double w) { return std::abs(fr0.EvalJw(w)(1, 1)); }, c.w_rad_s, c.n22_mag, pk, it);
  const Peak rpk = RefinePeak([&](double w) { return RowScaledMu(fr0.EvalJw(w), r.w_u.Magnitude(w)); }, c.w_rad_s,
                              c.mu_rp, pk, it);
  r.j_rs = r.j_rs_grid = rs.value;
  r.j_rs_peak_rad_s = rs.w_rad_s;
  r.j_np = r.j_np_grid = np.value;
  r.j_np_peak_rad_s = np.w_rad_s;
  r.j_rp = rpk.value;
  r.j_rp_peak_rad_s = rpk.w_rad_s;
  r.j_rp_certified = std::numeric_limits<double>::infinity();
  if (r.nominally_stable) {
    // J_RS and J_NP over all frequencies (Bruinsma-Steinbuch); the grid can only be below.
    const HinfResult hs = HinfNorm(SelectChannels(n, {0}, {0})), hn = HinfNorm(SelectChannels(n, {1}, {1}));
    // The norms' stability margin (poles left of -1e-12 ||A||_1) is the stricter test.
    r.nominally_stable = hs.stable && hn.stable;
    constexpr double kSlack = 1e-6;
    if (r.nominally_stable && (r.j_rs_grid > hs.value * (1 + kSlack) || r.j_np_grid > hn.value * (1 + kSlack)))
      throw std::logic_error("EvaluateQtwDesignPoint: at point " + in.point + " a grid peak exceeds the H-infinity norm (J_RS " +
                             std::to_string(r.j_rs_grid) + " vs " + std::to_string(hs.value) + ", J_NP " +
                             std::to_string(r.j_np_grid) + " vs " + std::to_string(hn.value) + ")");
    if (r.nominally_stable) {
      r.j_rs = hs.value;
      r.j_rs_peak_rad_s = hs.peak_rad_s;
      r.j_np = hn.value;
      r.j_np_peak_rad_s = hn.peak_rad_s;
      r.j_rp_certified = CertifiedMuUpperOnBand(n, c.w_rad_s, r.j_rp * (1.0 + 1e-4), &r.j_rp_certificate_checks);
    }
  }
  if (in.sweep.lower_at_peak) {
    Eigen::MatrixXcd m = fr0.EvalJw(rpk.w_rad_s);
    m.row(0) *= r.w_u.Magnitude(rpk.w_rad_s);
    r.j_rp_lower = std::min(MuLowerBound(m, rp, mo).value, r.j_rp);
  }
  return r;
}

}  // namespace clearance::mu
