#include "clearance/mu/qtw_robustness.h"

#include <cmath>
#include <complex>
#include <stdexcept>

#include "clearance/lti/freq_response.h"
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

std::vector<double> QtwRelativeError(const StateSpace& g_nom, const std::vector<StateSpace>& perturbed,
                                     const std::vector<double>& w) {
  CheckRate(g_nom, "QtwRelativeError.g_q_nominal");
  if (perturbed.empty()) throw std::invalid_argument("QtwRelativeError.perturbed: empty");
  const FrequencyResponder fn(SumInputs(g_nom));
  std::vector<FrequencyResponder> fp;
  for (const auto& g : perturbed) {
    CheckRate(g, "QtwRelativeError.perturbed");
    fp.emplace_back(SumInputs(g));
  }
  std::vector<double> l(w.size(), 0.0);
  for (size_t k = 0; k < w.size(); ++k) {
    const cd gn = fn.EvalJw(w[k])(0, 0);
    for (const auto& f : fp) {
      const cd gp = f.EvalJw(w[k])(0, 0);
      l[k] = std::max(l[k], std::abs((gn - gp) / gp));
    }
  }
  return l;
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

QtwRobustnessResult EvaluateQtwDesignPoint(const QtwPointInput& in) {
  QtwRobustnessResult r;
  r.point = in.point;
  QtwCurves& c = r.curves;
  c.w_rad_s = LogGrid(in.sweep);
  c.l = QtwRelativeError(in.g_q_nominal, in.g_q_perturbed, c.w_rad_s);
  r.w_u = FitCoveringWeight(c.w_rad_s, c.l, in.weight_order);
  const StateSpace n = QtwClosedLoop(in, r.w_u);
  const Eigen::VectorXcd poles = Eigen::EigenSolver<Eigen::MatrixXd>(n.a, false).eigenvalues();
  r.nominally_stable = poles.real().maxCoeff() < 0.0;
  const FrequencyResponder fr(n);
  const BlockStructure rp = ComplexScalars(2);  // diag(Delta, Delta_P), both 1x1 complex
  MuOptions mo = in.sweep.mu;
  auto wsm = [&](double w) { return in.ws_k_hf * std::hypot(w, in.ws_z) / std::hypot(w, in.ws_p); };
  for (double w : c.w_rad_s) {
    const Eigen::MatrixXcd nw = fr.EvalJw(w);
    c.w_u_mag.push_back(r.w_u.Magnitude(w));
    c.n11_mag.push_back(std::abs(nw(0, 0)));
    c.n22_mag.push_back(std::abs(nw(1, 1)));
    c.mu_rp.push_back(MuUpperBound(nw, rp, mo).value);
    c.w_s_inv.push_back(1.0 / wsm(w));
    c.s_nominal.push_back(std::abs(nw(1, 1)) / wsm(w));
    // Skewed mu with Delta fixed (|Delta| <= 1) and Delta_P free: mu^s = max |F_u(N, Delta)| (eq. 32).
    // For 1x1 blocks with |N11| < 1 this is the exact worst case of the Moebius map
    // Delta -> N22 + N12 N21 Delta / (1 - N11 Delta): the image of the unit disc is the disc with
    // centre N22 + b conj(a) / (1 - |a|^2), radius |b| / (1 - |a|^2) (a = N11, b = N12 N21);
    // otherwise the bisection of SkewedMu (tested equal: SkewedMu.EqualsWorstCaseGainOfMobiusMap).
    const cd a = nw(0, 0), b = nw(0, 1) * nw(1, 0);
    const double den = 1.0 - std::norm(a);
    const double nu = den > 1e-9 ? std::abs(nw(1, 1) + b * std::conj(a) / den) + std::abs(b) / den
                                 : SkewedMu(nw, rp, {false, true}, mo, false, 40).upper;
    c.s_wc.push_back(nu / wsm(w));
  }
  const int pk = in.sweep.max_peaks, it = in.sweep.refine_iterations;
  const Peak rs = RefinePeak([&](double w) { return std::abs(fr.EvalJw(w)(0, 0)); }, c.w_rad_s, c.n11_mag, pk, it);
  const Peak np = RefinePeak([&](double w) { return std::abs(fr.EvalJw(w)(1, 1)); }, c.w_rad_s, c.n22_mag, pk, it);
  const Peak rpk = RefinePeak([&](double w) { return MuUpperBound(fr.EvalJw(w), rp, mo).value; }, c.w_rad_s, c.mu_rp, pk, it);
  r.j_rs = rs.value;
  r.j_rs_peak_rad_s = rs.w_rad_s;
  r.j_np = np.value;
  r.j_np_peak_rad_s = np.w_rad_s;
  r.j_rp = rpk.value;
  r.j_rp_peak_rad_s = rpk.w_rad_s;
  if (in.sweep.lower_at_peak) r.j_rp_lower = std::min(MuLowerBound(fr.EvalJw(rpk.w_rad_s), rp, mo).value, r.j_rp);
  return r;
}

}  // namespace clearance::mu
