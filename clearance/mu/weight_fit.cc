#include "clearance/mu/weight_fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace clearance::mu {

double ZpkWeight::Magnitude(double w) const {
  double m = std::abs(gain);
  for (size_t i = 0; i < zeros.size(); ++i) m *= std::hypot(w, zeros[i]) / std::hypot(w, poles[i]);
  return m;
}

StateSpace ZpkWeight::ToStateSpace() const {
  const int n = static_cast<int>(poles.size());
  StateSpace g;
  g.a = Eigen::MatrixXd::Zero(n, n);
  g.b = Eigen::MatrixXd::Ones(n, 1);
  g.c = Eigen::MatrixXd::Zero(1, n);
  g.d = Eigen::MatrixXd::Constant(1, 1, gain);
  // Section i: x_i' = -p_i x_i + v_i, y_i = (z_i - p_i) x_i + v_i, v_i = y_{i-1}, v_0 = u.
  for (int i = 0; i < n; ++i) {
    g.a(i, i) = -poles[static_cast<size_t>(i)];
    for (int j = 0; j < i; ++j) g.a(i, j) = zeros[static_cast<size_t>(j)] - poles[static_cast<size_t>(j)];
    g.c(0, i) = gain * (zeros[static_cast<size_t>(i)] - poles[static_cast<size_t>(i)]);
  }
  g.input_names = {"y"};
  g.output_names = {"w_u"};
  g.Validate();
  return g;
}

ZpkWeight FitCoveringWeight(const std::vector<double>& w, const std::vector<double>& l, int order) {
  if (w.size() != l.size() || w.empty()) throw std::invalid_argument("FitCoveringWeight: w and l sizes differ or are empty");
  if (order < 1) throw std::invalid_argument("FitCoveringWeight: order < 1");
  double lmax = 0.0;
  for (double v : l) lmax = std::max(lmax, v);
  if (!(lmax > 0)) throw std::invalid_argument("FitCoveringWeight: l has no positive value");
  const int k = static_cast<int>(w.size());
  Eigen::VectorXd target(k);
  for (int i = 0; i < k; ++i) target(i) = std::log(std::max(l[static_cast<size_t>(i)], 1e-8 * lmax));
  // Parameters: [log gain, log z_1..n, log p_1..n]; start flat at the median level with the
  // zeros and poles spread over the grid.
  const int np = 1 + 2 * order;
  Eigen::VectorXd th(np);
  std::vector<double> sorted(target.data(), target.data() + k);
  std::nth_element(sorted.begin(), sorted.begin() + k / 2, sorted.end());
  th(0) = sorted[static_cast<size_t>(k / 2)];
  const double a = std::log(w.front()), b = std::log(w.back());
  for (int i = 0; i < order; ++i) {
    const double c = a + (b - a) * (i + 0.5) / order;
    th(1 + i) = c;
    th(1 + order + i) = c;
  }
  // Residual and its analytic Jacobian (d/d log z of 0.5 log(w^2 + z^2) is z^2 / (w^2 + z^2));
  // the corner values are exponentiated once per evaluation, not once per grid point.
  std::vector<double> w2(static_cast<size_t>(k));
  for (int i = 0; i < k; ++i) w2[static_cast<size_t>(i)] = w[static_cast<size_t>(i)] * w[static_cast<size_t>(i)];
  std::vector<double> c2(static_cast<size_t>(2 * order));
  auto residual = [&](const Eigen::VectorXd& t, Eigen::MatrixXd* jac_out) {
    for (int j = 0; j < 2 * order; ++j) c2[static_cast<size_t>(j)] = std::exp(2 * t(1 + j));
    Eigen::VectorXd r(k);
    if (jac_out) jac_out->resize(k, np);
    for (int i = 0; i < k; ++i) {
      const double wi2 = w2[static_cast<size_t>(i)];
      double lm = t(0);
      for (int j = 0; j < order; ++j) {
        lm += 0.5 * std::log(wi2 + c2[static_cast<size_t>(j)]) - 0.5 * std::log(wi2 + c2[static_cast<size_t>(order + j)]);
      }
      const double e = lm - target(i);
      const double slope = e < 0 ? 10.0 : 1.0;  // under-coverage weighted 10x
      r(i) = slope * e;
      if (jac_out) {
        (*jac_out)(i, 0) = slope;
        for (int j = 0; j < 2 * order; ++j) {
          const double cj = c2[static_cast<size_t>(j)];
          (*jac_out)(i, 1 + j) = (j < order ? slope : -slope) * cj / (wi2 + cj);
        }
      }
    }
    return r;
  };
  double lambda = 1e-2;
  Eigen::MatrixXd jac(k, np);
  Eigen::VectorXd r = residual(th, &jac);
  double cost = r.squaredNorm();
  for (int it = 0; it < 200; ++it) {
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd jtr = jac.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10; ++tries) {
      Eigen::MatrixXd lhs = jtj;
      lhs.diagonal() += lambda * (jtj.diagonal().array() + 1e-9).matrix();
      Eigen::VectorXd step = -lhs.ldlt().solve(jtr);
      Eigen::VectorXd tn = th + step;
      for (int p = 1; p < np; ++p) tn(p) = std::clamp(tn(p), a - 4.0, b + 4.0);  // keep corners near the grid
      Eigen::MatrixXd jn;
      const Eigen::VectorXd rn = residual(tn, &jn);
      const double cn = rn.squaredNorm();
      if (cn < cost) {
        const double rel = (cost - cn) / std::max(cost, 1e-300);
        th = tn; r = rn; cost = cn; jac = jn;
        lambda = std::max(lambda * 0.3, 1e-9);
        improved = true;
        if (rel < 1e-10) it = 1000;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) break;
  }
  ZpkWeight out;
  out.gain = std::exp(th(0));
  for (int j = 0; j < order; ++j) {
    out.zeros.push_back(std::exp(th(1 + j)));
    out.poles.push_back(std::exp(th(1 + order + j)));
  }
  // Enforce coverage on the grid exactly.
  double ratio = 0.0;
  for (int i = 0; i < k; ++i) ratio = std::max(ratio, l[static_cast<size_t>(i)] / out.Magnitude(w[static_cast<size_t>(i)]));
  out.gain *= ratio * (1.0 + 1e-9);
  return out;
}

}  // namespace clearance::mu
